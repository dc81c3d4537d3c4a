#!/usr/bin/env bash
# The linear MPC against the nonlinear MPC (controller.type: nmpc, real-time iteration) on the same
# scenarios, plant and logs (docs/model.md, "Nonlinear MPC"). Three parts, each printed:
#   1. every shipped scenario flown as shipped (linear) and by nmpc: goal, collisions, final error,
#      max tilt, median solve;
#   2. random forests (seeds 1..N) with the default winds and with strong ones (3 to 4.5 m/s^2),
#      both controllers: `quadmpc report` per sweep (goal rate, min clearance, time to goal,
#      tracking cost, solve time);
#   3. a cross wind of 5, 7 and 9 m/s^2 on scenarios/constant_wind.yaml at max_tilt 0.9 rad.
# The linear variant keeps tilt compensation (its best), the nonlinear one cannot use it (its model
# tilts the thrust itself); both use the 12-state model, so they share observer, DARE and
# terminal set. Solve times are the QP's (the nonlinear MPC's linearisation is outside them:
# `quadmpc bench --controller nmpc` times whole steps).
#
#   scenarios/sweeps/compare_mpc_nmpc.sh [-n SEEDS] [-j JOBS] [OUT]   # SEEDS 200, JOBS the cores, OUT runs/compare_nmpc
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
quadmpc=${QUADMPC:-$root/build/quadmpc}
seeds=200
jobs=$(nproc)
while getopts "n:j:" opt; do
  case $opt in
    n) seeds=$OPTARG ;;
    j) jobs=$OPTARG ;;
    *) echo "usage: $0 [-n SEEDS] [-j JOBS] [OUT]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
out=${1:-runs/compare_nmpc}
mkdir -p "$out"
linear='{model: full, type: mpc, tilt_compensation: true}'
nonlinear='{model: full, type: nmpc, tilt_compensation: false, attitude_compensation: false}'

echo "1. Shipped scenarios: linear MPC (as shipped; the nmpc_* ones with tilt compensation) | nonlinear MPC"
printf "  %-22s %-44s %s\n" scenario "mpc: goal, collisions, final error, max tilt" "nmpc: goal, collisions, final error, max tilt, p50 solve"
for f in "$root"/scenarios/*.yaml; do
  name=$(basename "$f" .yaml)
  as_linear=(--set controller.type=mpc)
  grep -q '^  type: nmpc' "$f" && as_linear+=(--set controller.tilt_compensation=true)
  "$quadmpc" run "$f" --quiet --logs none --out "$out/shipped/$name-mpc" "${as_linear[@]}"
  "$quadmpc" run "$f" --quiet --logs none --out "$out/shipped/$name-nmpc" \
    --set controller.model=full --set controller.type=nmpc --set controller.tilt_compensation=false \
    --set controller.attitude_compensation=false
  /usr/bin/env python3 - "$name" "$out/shipped/$name-mpc/summary.json" "$out/shipped/$name-nmpc/summary.json" <<'EOF'
import json, sys
def line(p):
    s = json.load(open(p))
    return "%-4s %3d  %.2e m  %.3f rad  %.3f ms" % ("yes" if s["reached_goal"] else "NO", s["collisions"],
                                                 s["final_position_error"], s["max_tilt"], s["solve_time_ms"]["p50"])
print("  %-22s %-44s %s" % (sys.argv[1], line(sys.argv[2]), line(sys.argv[3])))
EOF
done

sweep_and_report() {  # NAME SCENARIO [sweep options]
  local name=$1 scenario=$2
  shift 2
  "$quadmpc" sweep "$scenario" --jobs "$jobs" --logs none --quiet --out "$out/$name" "$@" >/dev/null
  "$quadmpc" report "$out/$name" --no-figures >/dev/null
  grep '^| ' "$out/$name/report/report.md" | sed 's/^/  /'
  echo "  (page: $out/$name/report/report.md; figures: quadmpc report $out/$name)"
}

echo
echo "2. Random forests, seeds 1..$seeds, default winds (0 to 2 m/s^2) and strong ones (3 to 4.5 m/s^2)"
sweep_and_report forests "$root/scenarios/random_forest.yaml" --seeds "1..$seeds" \
  --set "controller=$linear,$nonlinear" --set "forest.wind=[0,2],[3,4.5]"

echo
echo "3. Cross wind [0, a, 0] m/s^2 at max_tilt 0.9 rad (holding it needs atan(a / g) of roll; the linear model asks a / g)"
sweep_and_report cross_wind "$root/scenarios/constant_wind.yaml" \
  --set "controller=$linear,$nonlinear" --set controller.max_tilt=0.9 --set "wind.acceleration=[0,5,0],[0,7,0],[0,9,0]"
