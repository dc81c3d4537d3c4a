#!/usr/bin/python3
"""Writes SWEEP/sweep.csv for runs already in SWEEP/runs/<run_id>/, in quadmpc sweep's format
(run_id,index,<KEY>,seed,status,error,<metrics from summary.json>), for testing scripts/plot
when `quadmpc sweep` is not available.

    make_sweep_csv.py SWEEP KEY RUN_ID=VALUE [RUN_ID=VALUE ...]
"""
import csv
import json
import os
import sys

METRICS = ["reached_goal", "time_to_goal", "steps_to_goal", "final_position_error", "steady_state_error",
           "min_clearance", "collisions", "max_tilt", "max_yaw", "solver_failures", "fallbacks",
           "solve_time_mean_ms", "solve_time_p50_ms", "solve_time_p95_ms", "solve_time_max_ms",
           "wall_time_s", "steps", "stage2_start_time", "disturbance_estimate_error", "state_estimate_rmse",
           "hover_position_error_rms", "wind_estimate_error_rms", "tracking_cost"]


def cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(v) if isinstance(v, float) else str(v)


def main():
    sweep, key, pairs = sys.argv[1], sys.argv[2], sys.argv[3:]
    with open(os.path.join(sweep, "sweep.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["run_id", "index", key, "seed", "status", "error"] + METRICS)
        for index, pair in enumerate(pairs):
            run_id, value = pair.split("=", 1)
            with open(os.path.join(sweep, "runs", run_id, "summary.json")) as s:
                summary = json.load(s)
            row = [run_id, index, value, summary.get("seed", 1), "ok", ""]
            for m in METRICS:
                if m.startswith("solve_time_") and m.endswith("_ms"):
                    row.append(cell(summary.get("solve_time_ms", {}).get(m[len("solve_time_"):-3])))
                else:
                    row.append(cell(summary.get(m)))
            w.writerow(row)


if __name__ == "__main__":
    main()
