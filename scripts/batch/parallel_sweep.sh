#!/usr/bin/env bash
# A quadmpc sweep split into N shards run by GNU parallel (on this machine, or on several over
# ssh), then merged: OUT/shard-K/ holds shard K's runs, OUT/sweep.csv the whole table, the same
# rows in the same order as one unsharded `quadmpc sweep` gives.
#
#   scripts/batch/parallel_sweep.sh [-n SHARDS] [-j JOBS_PER_SHARD] [-P SHARDS_AT_ONCE] [-S LOGINS] OUT -- SWEEP_ARGS...
#
#   -n  number of shards (default 2)
#   -j  child processes per shard, `quadmpc sweep --jobs` (default 1)
#   -P  shards running at once per machine (default: all of them)
#   -S  GNU parallel's --sshlogin, e.g. "2/node1,2/node2" or ":" for this machine too. Over ssh,
#       every machine needs the same quadmpc binary path ($QUADMPC) and scenario path, and OUT must
#       be on a shared file system (otherwise copy OUT/shard-* back before the merge).
#   QUADMPC  the binary (default: build/quadmpc of this checkout, else quadmpc on the PATH)
#
# Example: the Monte Carlo batch in 8 shards of 2 processes each:
#   scripts/batch/parallel_sweep.sh -n 8 -j 2 runs/mc -- scenarios/paper_wind_noise.yaml --seeds 1..100
# Shards are resumable: run the same command again after an interruption.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
usage() { sed -n '2,20p' "$0" >&2; exit 2; }

shards=2 jobs=1 at_once="" logins=""
while getopts "n:j:P:S:h" opt; do
  case $opt in
    n) shards=$OPTARG ;;
    j) jobs=$OPTARG ;;
    P) at_once=$OPTARG ;;
    S) logins=$OPTARG ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || usage
out=$1
shift
[ "${1:-}" = "--" ] && shift

quadmpc=${QUADMPC:-}
if [ -z "$quadmpc" ]; then
  if [ -x "$here/../../build/quadmpc" ]; then quadmpc=$(cd "$here/../../build" && pwd)/quadmpc
  else quadmpc=$(command -v quadmpc) || { echo "parallel_sweep: no quadmpc binary (set QUADMPC)" >&2; exit 2; }
  fi
fi
command -v parallel >/dev/null || { echo "parallel_sweep: GNU parallel is not installed (apt-get install parallel)" >&2; exit 2; }

mkdir -p "$out"
opts=(--will-cite --halt never -j "${at_once:-$shards}")
[ -n "$logins" ] && opts+=(-S "$logins" --workdir "$PWD")
# -q: the sweep arguments reach quadmpc as given (spaces, brackets, quotes), locally or over ssh.
parallel "${opts[@]}" -q "$quadmpc" sweep "$@" --shard "{}/$shards" --out "$out/shard-{}" --jobs "$jobs" --quiet \
  ::: $(seq "$shards") >/dev/null
dirs=()
for k in $(seq "$shards"); do dirs+=("$out/shard-$k"); done
"$quadmpc" merge "${dirs[@]}" --out "$out"
