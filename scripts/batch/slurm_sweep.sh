#!/usr/bin/env bash
# A quadmpc sweep as a Slurm job array of N shards (scripts/batch/slurm_array.sh) and a merge job
# that runs after all of them (afterany: a failed shard leaves no sweep.csv and the merge says
# which one). Prints the two job ids.
#
#   scripts/batch/slurm_sweep.sh [-n SHARDS] [-c CPUS_PER_SHARD] [-w] [-- SBATCH_OPTIONS...] OUT -- SWEEP_ARGS...
#
#   -n  shards = array tasks (default 4)
#   -c  CPUs per task = child processes per shard (default 1)
#   -w  wait until the merge job ends (sbatch --wait); exit with its status
#   SBATCH_EXTRA  more sbatch options for both jobs, e.g. "--partition=short --time=2:00:00"
#   QUADMPC       the binary (default: quadmpc on the PATH), exported to the jobs
#
# Example (the Monte Carlo batch on 10 nodes' worth of tasks):
#   scripts/batch/slurm_sweep.sh -n 10 -c 4 runs/mc -- scenarios/paper_wind_noise.yaml --seeds 1..1000
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
shards=4 cpus=1 wait=0
while getopts "n:c:wh" opt; do
  case $opt in
    n) shards=$OPTARG ;;
    c) cpus=$OPTARG ;;
    w) wait=1 ;;
    *) sed -n '2,17p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { sed -n '2,17p' "$0" >&2; exit 2; }
out=$1
shift
[ "${1:-}" = "--" ] && shift
quadmpc=${QUADMPC:-$(command -v quadmpc || true)}
[ -n "$quadmpc" ] || { echo "slurm_sweep: no quadmpc binary (set QUADMPC)" >&2; exit 2; }
export QUADMPC=$quadmpc
mkdir -p "$out"
out=$(cd "$out" && pwd)
read -r -a extra <<<"${SBATCH_EXTRA:-}"

array=$(sbatch --parsable "${extra[@]}" --array="1-$shards" --cpus-per-task="$cpus" \
  --output="$out/slurm-%A_%a.out" "$here/slurm_array.sh" "$out" "$@")
array=${array%%;*}
dirs=""
for k in $(seq "$shards"); do dirs+=" '$out/shard-$k'"; done
waitopt=()
[ "$wait" = 1 ] && waitopt=(--wait)
merge=$(sbatch --parsable "${extra[@]}" "${waitopt[@]}" --dependency="afterany:$array" --job-name=quadmpc-merge \
  --output="$out/slurm-merge-%j.out" --wrap "'$quadmpc' merge$dirs --out '$out'")
echo "slurm_sweep: array job ${array} ($shards shards), merge job ${merge%%;*} -> $out/sweep.csv"
