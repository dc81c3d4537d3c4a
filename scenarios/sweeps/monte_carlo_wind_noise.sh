#!/usr/bin/env bash
# Monte Carlo: the wind and noise scenario with seeds 1..100 (noise draws and halfplane tilts);
# prints the success rate, collisions and the spread of the time to the goal. On one machine it
# uses every core (--jobs default); for more seeds, shard it (scripts/batch/parallel_sweep.sh,
# scripts/batch/slurm_sweep.sh).
#
#   scenarios/sweeps/monte_carlo_wind_noise.sh [OUT] [more sweep options]   # OUT default runs/monte_carlo
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
quadmpc=${QUADMPC:-$root/build/quadmpc}
out=${1:-runs/monte_carlo}
shift || true
"$quadmpc" sweep "$root/scenarios/paper_wind_noise.yaml" --seeds 1..100 --out "$out" "$@" >/dev/null
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
         { n++; if ($c["status"] != "ok") { err++; next }
           if ($c["reached_goal"] == "true") { ok++; t = $c["time_to_goal"]; s += t; ss += t * t; if (min == "" || t < min) min = t; if (t > max) max = t }
           if ($c["collisions"] > 0) col++; fail += $c["solver_failures"]; fb += $c["fallbacks"] }
         END { printf "Monte Carlo (%s): %d runs, %d errors, goal reached in %d, runs with a collision %d, solver failures %d, fallbacks %d\n",
                      FILENAME, n, err, ok, col, fail, fb
               if (ok) printf "  time to goal: mean %.2f s, std %.2f s, min %s s, max %s s\n", s / ok, sqrt(ss / ok - (s / ok) ^ 2), min, max }' "$out/sweep.csv"
