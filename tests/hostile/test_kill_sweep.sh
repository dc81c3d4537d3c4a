#!/usr/bin/env bash
# "Nothing lost" (issue 7): SIGKILL a running `quadmpc sweep` at random moments, at least 20
# times, resuming each time with the same command; the final sweep.csv must equal an
# uninterrupted sweep's (wall-clock columns wall_time_s and solve_time_* aside), and no run
# folder may be half-written: after every kill each runs/<run_id>/ holds its three files, and
# after the final resume no .tmp-* is left.
#   tests/hostile/test_kill_sweep.sh QUADMPC_BINARY [KILLS]
# Even kills hit the sweep process alone (its children die with it, PR_SET_PDEATHSIG); odd kills
# hit the whole process group at once (parent and children), like a crashed machine.
set -euo pipefail
# Any command that fails outside an explicit check says where, instead of ending the test silently.
trap 'echo "FAIL: line $LINENO: \"$BASH_COMMAND\" exited with $?" >&2' ERR
bin=$(realpath "$1")
kills=${2:-20}
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/quadmpc_kill.XXXXXX")
trap '[ -n "${QUADMPC_KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
RANDOM=7  # the kill moments are random but the same on every run of the test

# 6 runs of about a second each: two forests (seeds) x three horizons.
args=(sweep "$src/scenarios/random_forest.yaml" --set duration=4 --set controller.stage1.horizon=8,10,12
      --seeds 1..2 --jobs 2 --quiet)

ms() { echo $(( $(date +%s%N) / 1000000 )); }
start=$(ms)
"$bin" "${args[@]}" --out "$work/reference" >/dev/null
reference_ms=$(( $(ms) - start ))
echo "uninterrupted sweep: ${reference_ms} ms"

check_run_folders() {  # every finished run folder of $1 is complete
  local d
  for d in "$1/runs"/*/; do
    [ -d "$d" ] || continue
    case "$(basename "$d")" in .tmp-*) continue ;; esac
    for f in log.csv summary.json scenario.resolved.yaml; do
      if [ ! -s "$d/$f" ]; then echo "FAIL: half-written run folder $d (no $f)" >&2; exit 1; fi
    done
  done
}

strip() {  # sweep.csv without the wall-clock columns
  /usr/bin/env python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
keep = [i for i, c in enumerate(rows[0]) if c != "wall_time_s" and not c.startswith("solve_time_")]
for r in rows:
    print(",".join(r[i] for i in keep))
PY
}

# Rounds: in each, start the sweep into a fresh folder and kill it after a random delay (up
# to 0.6 x the uninterrupted time, so most kills land mid-sweep and some runs finish in
# between), again and again with the same command, until one invocation finishes before its
# kill; then check the round's sweep.csv. Rounds go on until KILLS kills have landed.
max_ms=$(( reference_ms * 6 / 10 ))
done_kills=0 attempts=0 round=0
finish_round() {
  local dir=$1
  check_run_folders "$dir"
  leftovers=$(find "$dir" -name '.tmp-*' | wc -l)
  [ "$leftovers" -eq 0 ] || { echo "FAIL: $leftovers .tmp-* left after the final resume" >&2; exit 1; }
  [ "$(find "$dir/runs" -mindepth 1 -maxdepth 1 -type d | wc -l)" -eq 6 ] || { echo "FAIL: not 6 run folders" >&2; exit 1; }
  if ! diff <(strip "$work/reference/sweep.csv") <(strip "$dir/sweep.csv") >"$work/diff.txt"; then
    echo "FAIL: $dir/sweep.csv differs from the uninterrupted sweep's:" >&2; head -20 "$work/diff.txt" >&2; exit 1
  fi
  [ "$(wc -l <"$dir/sweep.csv")" -eq 7 ] || { echo "FAIL: sweep.csv has not 6 rows" >&2; exit 1; }
  if tail -n +2 "$dir/sweep.csv" | grep -q ',error,'; then echo "FAIL: a run failed" >&2; exit 1; fi
}
while [ "$done_kills" -lt "$kills" ]; do
  round=$((round + 1))
  dir=$work/killed-$round
  while :; do
    attempts=$((attempts + 1))
    if [ "$attempts" -gt $((kills * 10)) ]; then echo "FAIL: only $done_kills kills in $attempts attempts" >&2; exit 1; fi
    setsid "$bin" "${args[@]}" --out "$dir" >/dev/null 2>"$work/stderr" &
    pid=$!
    delay_ms=$(( (RANDOM * 32768 + RANDOM) % max_ms + 20 ))
    sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
    if ! kill -0 "$pid" 2>/dev/null; then  # finished before the kill: the round is complete
      wait "$pid" || { echo "FAIL: the resumed sweep exited with $?:" >&2; cat "$work/stderr" >&2; exit 1; }
      break
    fi
    pgid=$(ps -o pgid= -p "$pid" | tr -d ' ' || true)
    [ -z "$pgid" ] || [ "$pgid" = "$pid" ] || { echo "FAIL: sweep $pid is not a group leader" >&2; exit 1; }
    # (a sweep that ends just now makes the kill a no-op; the next invocation then finishes)
    if [ $((done_kills % 2)) -eq 0 ]; then kill -KILL "$pid" 2>/dev/null || true; else kill -KILL -- "-$pid" 2>/dev/null || true; fi
    done_kills=$((done_kills + 1))
    wait "$pid" 2>/dev/null || true
    # The children go with the parent; wait until the whole group has gone (no lock held then).
    for _ in $(seq 1 500); do kill -0 -- "-$pid" 2>/dev/null || break; sleep 0.01; done
    if kill -0 -- "-$pid" 2>/dev/null; then echo "FAIL: children of the killed sweep $pid still run" >&2; exit 1; fi
    check_run_folders "$dir"
    # (a kill before the sweep made its runs/ folder leaves none: 0 finished, not an error)
    finished=0
    [ ! -d "$dir/runs" ] || finished=$(find "$dir/runs" -mindepth 1 -maxdepth 1 -type d ! -name '.tmp-*' | wc -l)
    echo "round $round, kill $done_kills after ${delay_ms} ms: $finished of 6 runs finished"
  done
  finish_round "$dir"
  echo "round $round: complete, sweep.csv identical to the uninterrupted one"
done
echo "PASS: $done_kills kills in $round rounds; every round's sweep.csv identical to the uninterrupted one (wall clock aside)"
