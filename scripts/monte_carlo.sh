#!/usr/bin/env bash
# Monte Carlo over random forests (issue 7, "Safety at scale"), and the wind limit.
#   scripts/monte_carlo.sh [-n FORESTS] [-w SEEDS_PER_WIND] [-j JOBS] [-b BINARY] [-s 'KEY=V ...'] [OUT]
# defaults: 500 forests, 5 seeds per wind level, 2 jobs, build/quadmpc, OUT=runs/monte_carlo.
#  1. quadmpc sweep scenarios/random_forest.yaml --seeds 1..FORESTS --jobs JOBS --out OUT/forests
#     (one random forest per seed, paper noise, horizontal wind 0 to 2 m/s^2 in a random
#     direction) and prints collisions, goal-reached rate, solver failures, fallbacks.
#  2. The wind limit: the same forests with a fixed wind magnitude (forest.wind=[w,w], random
#     direction), and without obstacles with a pure cross wind wind.acceleration=[0,w,0]; per
#     level the share of steps whose target is exact (target_exact), the largest tilt against
#     controller.max_tilt, collisions, goal reached, solver failures and fallbacks.
# -s adds fixed overrides to every sweep, e.g. -s 'controller.solver=riccati'.
# Both sweeps resume: run the same command again after an interruption.
set -euo pipefail
cd "$(dirname "$0")/.."
n=500 wind_seeds=5 jobs=2 bin=build/quadmpc extra=()
while getopts "n:w:j:b:s:" opt; do
  case "$opt" in
    n) n=$OPTARG ;; w) wind_seeds=$OPTARG ;; j) jobs=$OPTARG ;; b) bin=$OPTARG ;;
    s) for kv in $OPTARG; do extra+=(--set "$kv"); done ;;
    *) echo "usage: scripts/monte_carlo.sh [-n FORESTS] [-w SEEDS_PER_WIND] [-j JOBS] [-b BINARY] [-s 'KEY=V ...'] [OUT]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
out=${1:-runs/monte_carlo}
mkdir -p "$out"
levels="0,1,2,3,4,4.5,4.75,4.85,4.9,4.95,5,5.25,5.5,6,7"

report() {  # report SWEEP_DIR [AXIS]: per axis value (or overall) outcome counts
  /usr/bin/env python3 - "$@" <<'PY'
import csv, os, sys
sweep, axis = sys.argv[1], (sys.argv[2] if len(sys.argv) > 2 else None)
rows = list(csv.DictReader(open(os.path.join(sweep, "sweep.csv"), newline="")))
groups = {}
for r in rows:
    groups.setdefault(r[axis] if axis else "all", []).append(r)
def log_stats(run_id):
    path = os.path.join(sweep, "runs", run_id, "log.csv")
    exact = steps = 0
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            steps += 1
            exact += row["target_exact"] == "1"
    return exact, steps
head = "%-14s %5s %6s %8s %10s %9s %9s %9s %8s %8s %8s" % (
    axis or "forests", "runs", "errors", "reached", "collisions", "coll.runs", "failures", "fallbacks",
    "exact%", "max_tilt", "min_clr")
print(head)
for key, rs in groups.items():
    ok = [r for r in rs if r["status"] == "ok"]
    reached = sum(r["reached_goal"] == "true" for r in ok)
    collisions = sum(int(r["collisions"]) for r in ok)
    coll_runs = sum(int(r["collisions"]) > 0 for r in ok)
    failures = sum(int(r["solver_failures"]) for r in ok)
    fallbacks = sum(int(r["fallbacks"]) for r in ok)
    exact = steps = 0
    for r in ok:
        e, s = log_stats(r["run_id"])
        exact += e; steps += s
    def num(v):  # an empty cell is null: no obstacles (min_clearance), or a non-finite value
        return float(v) if v != "" else float("nan")
    max_tilt = max((num(r["max_tilt"]) for r in ok), default=float("nan"))
    clearances = [num(r["min_clearance"]) for r in ok if r["min_clearance"] != ""]
    min_clr = min(clearances, default=float("nan"))
    print("%-14s %5d %6d %7.1f%% %10d %9d %9d %9d %7.1f%% %8.4f %8.3f" % (
        key, len(rs), len(rs) - len(ok), 100.0 * reached / max(1, len(ok)), collisions, coll_runs,
        failures, fallbacks, 100.0 * exact / max(1, steps), max_tilt, min_clr))
    for r in rs:
        if r["status"] != "ok":
            print("  error in run %s (seed %s): %s" % (r["run_id"], r["seed"], r["error"]))
        elif r["reached_goal"] != "true" or int(r["collisions"]) > 0:
            print("  seed %s: reached_goal=%s collisions=%s min_clearance=%s final_error=%s" % (
                r["seed"], r["reached_goal"], r["collisions"], r["min_clearance"], r["final_position_error"]))
PY
}

t0=$(date +%s)
echo "== 1. random forests: $bin sweep scenarios/random_forest.yaml --seeds 1..$n --jobs $jobs ${extra[*]} --out $out/forests"
"$bin" sweep scenarios/random_forest.yaml "${extra[@]}" --seeds "1..$n" --jobs "$jobs" --quiet --out "$out/forests" | tail -1
t1=$(date +%s)
report "$out/forests"
echo "wall time: $((t1 - t0)) s"

echo "== 2a. wind limit in random forests: --set forest.wind=[w,w] for w in $levels, --seeds 1..$wind_seeds"
winds=$(echo "$levels" | sed 's/\([0-9.][0-9.]*\)/[\1,\1]/g')
"$bin" sweep scenarios/random_forest.yaml "${extra[@]}" --set "forest.wind=$winds" --seeds "1..$wind_seeds" \
  --jobs "$jobs" --quiet --out "$out/wind_forests" | tail -1
report "$out/wind_forests" forest.wind
echo "== 2b. wind limit, no obstacles, cross wind: --set forest.enabled=false --set wind.acceleration=[0,w,0]"
cross=$(echo "$levels" | sed 's/\([0-9.][0-9.]*\)/[0,\1,0]/g')
"$bin" sweep scenarios/random_forest.yaml "${extra[@]}" --set forest.enabled=false --set "wind.acceleration=$cross" \
  --seeds "1..$wind_seeds" --jobs "$jobs" --quiet --out "$out/wind_cross" | tail -1
report "$out/wind_cross" wind.acceleration
echo "total wall time: $(( $(date +%s) - t0 )) s"
