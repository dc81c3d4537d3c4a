#!/usr/bin/env bash
# Monte Carlo at scale (issue 16): N random forests (scenarios/random_forest.yaml: the paper's
# noise, a random horizontal wind of 0 to 2 m/s^2, 6 to 12 cylinders), summaries only, then the
# one-page report; prints the figures the issue's targets name.
#   scripts/monte_carlo_scale.sh [-n FLIGHTS] [-j JOBS] [-b BINARY] [-s 'KEY=V ...'] [OUT]
# defaults: 10000 flights, 2 jobs, build/quadmpc, OUT=runs/monte_carlo_scale. Prints:
#   wall time [s] of the sweep (planning included), the sum of the flights' wall_time_s, the
#   overhead ratio  wall x jobs / sum of wall_time_s,  peak RSS [MB] of the sweep (GNU time),
#   collisions, goal rate, solver failures, fallbacks, and the report's wall time.
# The sweep's per-run table goes to OUT/sweep_table.txt. A rerun with the same OUT resumes (only the missing flights fly): use a fresh OUT to time it.
set -euo pipefail
cd "$(dirname "$0")/.."
n=10000 jobs=2 bin=build/quadmpc extra=()
while getopts "n:j:b:s:" opt; do
  case "$opt" in
    n) n=$OPTARG ;; j) jobs=$OPTARG ;; b) bin=$OPTARG ;;
    s) for kv in $OPTARG; do extra+=(--set "$kv"); done ;;
    *) echo "usage: scripts/monte_carlo_scale.sh [-n FLIGHTS] [-j JOBS] [-b BINARY] [-s 'KEY=V ...'] [OUT]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
out=${1:-runs/monte_carlo_scale}
mkdir -p "$out"
cmd=("$bin" sweep scenarios/random_forest.yaml "${extra[@]}" --seeds "1..$n" --jobs "$jobs" --logs none --quiet --out "$out")
echo "== ${cmd[*]}"
timing=$(mktemp)
trap 'rm -f "$timing"' EXIT
start=$(date +%s.%N)
if [ -x /usr/bin/time ]; then
  /usr/bin/time -f "%M" -o "$timing" "${cmd[@]}" > "$out/sweep_table.txt"
else
  "${cmd[@]}" > "$out/sweep_table.txt"; echo "" > "$timing"
fi
end=$(date +%s.%N)
tail -1 "$out/sweep_table.txt"
rstart=$(date +%s.%N)
"$bin" report "$out" | tail -1
rend=$(date +%s.%N)
/usr/bin/env python3 - "$out" "$jobs" "$start" "$end" "$rstart" "$rend" "$(cat "$timing")" <<'PY'
import csv, os, sys
out, jobs, t0, t1, r0, r1, rss = sys.argv[1], int(sys.argv[2]), *map(float, sys.argv[3:7]), sys.argv[7].strip()
rows = list(csv.DictReader(open(os.path.join(out, "sweep.csv"), newline="")))
ok = [r for r in rows if r["status"] == "ok"]
wall = t1 - t0
flights = sum(float(r["wall_time_s"]) for r in ok)
print(f"flights {len(rows)}: {len(ok)} ok, {len(rows) - len(ok)} errors")
print(f"sweep wall time {wall:.1f} s at --jobs {jobs}; flights' own wall_time_s add up to {flights:.1f} s; "
      f"overhead ratio wall x jobs / sum = {wall * jobs / flights:.3f}" if flights > 0 else f"sweep wall time {wall:.1f} s")
if rss:
    print(f"peak RSS of the sweep {int(rss) / 1024:.1f} MB")
print(f"collisions {sum(int(r['collisions']) for r in ok)} (in {sum(int(r['collisions']) > 0 for r in ok)} flights); "
      f"goal reached {sum(r['reached_goal'] == 'true' for r in ok)} of {len(rows)} "
      f"({100.0 * sum(r['reached_goal'] == 'true' for r in ok) / max(1, len(rows)):.2f} %); "
      f"solver failures {sum(int(r['solver_failures']) for r in ok)}, fallbacks {sum(int(r['fallbacks']) for r in ok)}")
print(f"quadmpc report: {r1 - r0:.1f} s (page: {os.path.join(out, 'report', 'report.md')})")
PY
