#!/usr/bin/env bash
# The paper's Table I (Sec. V.A): the paper forest without noise, flown with stage-1 horizons
# N1 = 5, 10, 15 steps; prints per horizon the whole-run wall time and the steps to the goal.
# Stage 2 keeps its own horizon (N2 = 30, controller.stage2.horizon): the paper's experiment
# varies the horizon of the obstacle-avoiding stage, and a stage-2 horizon of 5 cannot reach the
# terminal set from where the switch happens. Runs one at a time (--jobs 1) so the wall times
# are not inflated by runs competing for cores.
#
#   scenarios/sweeps/table1_horizons.sh [OUT] [more sweep options]   # OUT default runs/table1
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
quadmpc=${QUADMPC:-$root/build/quadmpc}
out=${1:-runs/table1}
shift || true
"$quadmpc" sweep "$root/scenarios/paper.yaml" --set controller.stage1.horizon=5,10,15 --jobs 1 --out "$out" "$@"
echo
echo "Table I: stage-1 horizon, whole-run wall time, steps to the goal"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
         { printf "  N1 = %-3s wall time %7.2f s  steps to goal %-4s  mean solve %6.1f ms  p95 %6.1f ms  %s\n",
                  $c["controller.stage1.horizon"], $c["wall_time_s"], ($c["steps_to_goal"] == "" ? "never" : $c["steps_to_goal"]),
                  $c["solve_time_mean_ms"], $c["solve_time_p95_ms"], $c["status"] }' "$out/sweep.csv"
