#!/usr/bin/env bash
# Monte Carlo among moving cylinders (issue 18): N moving random forests
# (scenarios/moving_forest.yaml: random_forest.yaml with each cylinder at 0 to 0.3 m/s in a
# random direction), summaries only; then every flight that collided or missed the goal is flown
# again with its full logs (the same log: same scenario and seed) and explained, one line each.
#   scripts/monte_carlo_moving.sh [-n FLIGHTS] [-j JOBS] [-b BINARY] [-f SCENARIO] [-s 'KEY=V ...'] [OUT]
# defaults: 1000 flights, 2 jobs, build/quadmpc, scenarios/moving_forest.yaml,
# OUT=runs/monte_carlo_moving. For the nonlinear
# MPC: -s 'controller.type=nmpc controller.model=full'. Prints the sweep's wall time, the goal
# rate, collisions, solver failures and fallbacks, then per collision its time, the cylinder,
# its speed and the closing speed, and the cause:
#   no escape in the plan  the step's QP could not keep every predicted inflated disk out
#                          (a halfplane slack > 1 mm in the plan): the forest left no way out
#                          within the horizon;
#   solver                 a solver failure or a fallback input in the second before;
#   tracking               the plan kept out but the flown (true) vehicle did not: estimation
#                          error, wind, or the model's error.
# and per missed goal (an allowed outcome: a cylinder may cross the goal late): whether a
# cylinder's inflated disk is within 0.5 m of the goal at the end or was in the last 5 s.
set -euo pipefail
cd "$(dirname "$0")/.."
n=1000 jobs=2 bin=build/quadmpc scenario=scenarios/moving_forest.yaml extra=()
while getopts "n:j:b:f:s:" opt; do
  case "$opt" in
    n) n=$OPTARG ;; j) jobs=$OPTARG ;; b) bin=$OPTARG ;; f) scenario=$OPTARG ;;
    s) for kv in $OPTARG; do extra+=(--set "$kv"); done ;;
    *) echo "usage: scripts/monte_carlo_moving.sh [-n FLIGHTS] [-j JOBS] [-b BINARY] [-f SCENARIO] [-s 'KEY=V ...'] [OUT]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
out=${1:-runs/monte_carlo_moving}
mkdir -p "$out"
cmd=("$bin" sweep "$scenario" "${extra[@]}" --seeds "1..$n" --jobs "$jobs" --logs none --quiet --out "$out")
echo "== ${cmd[*]}"
start=$(date +%s.%N)
"${cmd[@]}" > "$out/sweep_table.txt"
end=$(date +%s.%N)
tail -1 "$out/sweep_table.txt"
/usr/bin/env python3 - "$out" "$bin" "$start" "$end" <<'PY'
import csv, math, os, subprocess, sys
out, binary, t0, t1 = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
rows = list(csv.DictReader(open(os.path.join(out, "sweep.csv"), newline="")))
ok = [r for r in rows if r["status"] == "ok"]
goals = sum(r["reached_goal"] == "true" for r in ok)
collided = [r for r in ok if int(r["collisions"]) > 0]
missed = [r for r in ok if r["reached_goal"] != "true"]
print(f"flights {len(rows)}: {len(ok)} ok, {len(rows) - len(ok)} errors; sweep wall time {t1 - t0:.1f} s")
print(f"goal reached {goals} of {len(rows)} ({100.0 * goals / max(1, len(rows)):.2f} %); "
      f"collisions {sum(int(r['collisions']) for r in ok)} (in {len(collided)} flights); "
      f"solver failures {sum(int(r['solver_failures']) for r in ok)}, fallbacks {sum(int(r['fallbacks']) for r in ok)}; "
      f"min clearance {min((float(r['min_clearance']) for r in ok), default=float('nan')):.3f} m")


def scenario_facts(path):
    """The vehicle radius, obstacle margin and goal [m] of a resolved scenario (the plain
    `key: value` lines quadmpc's to_yaml writes)."""
    vehicle_radius, margin, goal, section = 0.0, 0.0, None, ""
    for line in open(path):
        s = line.strip()
        if not line.startswith(" ") and s.endswith(":"):
            section = s[:-1]
        elif section == "vehicle" and s.startswith("radius:"):
            vehicle_radius = float(s.split(":")[1])
        elif section == "controller" and s.startswith("obstacle_margin:"):
            margin = float(s.split(":")[1])
        elif section == "goal" and s.startswith("position:"):
            goal = [float(x) for x in s.split(":", 1)[1].strip().strip("[]").split(",")]
    return vehicle_radius, margin, goal


def tracks(path):
    """obstacles.csv as {t (text): [(x, y, radius), ...] by id}."""
    by_t = {}
    for row in csv.DictReader(open(path, newline="")):
        by_t.setdefault(row["t"], []).append((float(row["x"]), float(row["y"]), float(row["radius"])))
    return by_t


def replay(r):
    run_dir = os.path.join(out, "runs", r["run_id"])
    replay_dir = os.path.join(out, "replays", r["run_id"])
    if not os.path.exists(os.path.join(replay_dir, "log.csv")):
        subprocess.run([binary, "run", os.path.join(run_dir, "scenario.resolved.yaml"), "--out", replay_dir, "--quiet"],
                       check=True)
    log = list(csv.DictReader(open(os.path.join(replay_dir, "log.csv"), newline="")))
    return (log, tracks(os.path.join(replay_dir, "obstacles.csv")),
            scenario_facts(os.path.join(replay_dir, "scenario.resolved.yaml")))


for r in collided:
    log, at, (vr, margin, goal) = replay(r)
    k = next(i for i, row in enumerate(log) if float(row["clearance"]) < 0.0)
    row, t = log[k], float(log[k]["t"])
    p = (float(row["x"]), float(row["y"]))
    v = (float(row["vx"]), float(row["vy"]))
    now, before = at[row["t"]], at[log[max(k - 1, 0)]["t"]]
    dist = [math.hypot(p[0] - x, p[1] - y) - rad for x, y, rad in now]
    i = min(range(len(now)), key=lambda j: dist[j])
    dt = t - float(log[max(k - 1, 0)]["t"]) or 1.0
    vel = ((now[i][0] - before[i][0]) / dt, (now[i][1] - before[i][1]) / dt)
    d = max(1e-12, dist[i] + now[i][2])
    u = ((p[0] - now[i][0]) / d, (p[1] - now[i][1]) / d)
    closing = (vel[0] - v[0]) * u[0] + (vel[1] - v[1]) * u[1]
    window = [q for q in log if t - 1.0 <= float(q["t"]) <= t]
    if any(q["input_source"] != "optimal" or q["solver_status"] != "solved" for q in window):
        cause = "solver"
    elif float(row["soft_violation"]) > 1e-3:
        cause = "no escape in the plan"
    else:
        cause = "tracking"
    print(f"collision: seed {r['seed']} (run {r['run_id']}) at t = {t:.1f} s with cylinder {i} "
          f"(speed {math.hypot(*vel):.2f} m/s, closing at {closing:.2f} m/s, vehicle at {math.hypot(*v):.2f} m/s), "
          f"{r['collisions']} steps inside; cause: {cause}")
for r in missed:
    log, at, (vr, margin, goal) = replay(r)
    def gap(row):  # (distance of the nearest inflated disk to the goal [m], its id) at a log row
        return min(((math.hypot(goal[0] - x, goal[1] - y) - rad - vr - margin, j)
                    for j, (x, y, rad) in enumerate(at[row["t"]])), default=(math.inf, -1))
    end, j = gap(log[-1])
    t_end = float(log[-1]["t"])
    recent, jr = min(gap(q) for q in log if float(q["t"]) >= t_end - 5.0)
    # and over the next 3 s, the motion extrapolated from the last two rows (the planner's
    # horizon looks that far ahead)
    last, prev = at[log[-1]["t"]], at[log[-2]["t"]]
    step = t_end - float(log[-2]["t"])
    ahead = min(((math.hypot(goal[0] - (x + (x - px) / step * tau), goal[1] - (y + (y - py) / step * tau))
                  - rad - vr - margin, j) for j, ((x, y, rad), (px, py, _)) in enumerate(zip(last, prev))
                 for tau in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0)), default=(math.inf, -1))
    if end < 0.5:
        why = f"cylinder {j} over the goal at the end (its inflated disk {max(end, 0.0):.2f} m from the goal)"
    elif recent < 0.5:
        why = f"cylinder {jr} crossed the goal in the last 5 s (its inflated disk came {max(recent, 0.0):.2f} m from it): still coming back"
    elif ahead[0] < 0.5:
        why = (f"cylinder {ahead[1]} will cross the goal within 3 s (its inflated disk {max(ahead[0], 0.0):.2f} m "
               f"from it): the target is already moved aside")
    else:
        why = f"no cylinder within 0.5 m of the goal in the last 5 s or the next 3 s (nearest inflated disk {recent:.2f} m)"
    stage2 = f"stage 2 from t = {float(r['stage2_start_time']):.1f} s" if r["stage2_start_time"] else "stage 2 never"
    print(f"goal missed: seed {r['seed']} (run {r['run_id']}), final distance {float(r['final_position_error']):.2f} m, "
          f"{stage2}; {why}")
PY
