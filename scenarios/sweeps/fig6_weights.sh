#!/usr/bin/env bash
# The paper's Fig. 6: the x-y position weight Q_xy = 1, 10, 100 (controller.weights.position_xy)
# on the paper forest; prints per weight whether and when the goal was reached, the solver
# failures and fallbacks (the paper reports trouble at 100), the closest approach and tilt.
#
#   scenarios/sweeps/fig6_weights.sh [OUT] [more sweep options]   # OUT default runs/fig6
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
quadmpc=${QUADMPC:-$root/build/quadmpc}
out=${1:-runs/fig6}
shift || true
"$quadmpc" sweep "$root/scenarios/paper.yaml" --set controller.weights.position_xy=1,10,100 --out "$out" "$@"
echo
echo "Fig. 6: x-y weight, goal, solver failures, fallbacks, min clearance, max tilt"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
         { printf "  Q_xy = %-4s goal %-5s at %-6s s  solver failures %-3s fallbacks %-3s min clearance %.3f m  max tilt %.3f rad  %s\n",
                  $c["controller.weights.position_xy"], $c["reached_goal"], ($c["time_to_goal"] == "" ? "-" : $c["time_to_goal"]),
                  $c["solver_failures"], $c["fallbacks"], $c["min_clearance"], $c["max_tilt"], $c["status"] }' "$out/sweep.csv"
