#!/usr/bin/env bash
# The Kalman hover figures of the windy noisy forest (scenarios/kalman_wind_noise.yaml) over
# seeds, beside what the position sensor allows: prints, per seed, the hover position error RMS
# and the wind estimate error RMS of summary.json (the last 5 s of the flight), and the
# averaging floor, |mean of the position measurement errors over the whole flight| [m]: what is
# left to an estimator that knew the vehicle's motion between samples exactly and averaged every
# position measurement (the only absolute position the vehicle has; 0.05 m each). Then the median,
# the RMS over seeds and the count within the target, for both.
#   scripts/kalman_hover.sh [-n SEEDS] [-j JOBS] [-b BINARY] [-s 'KEY=V ...'] [-t TARGET_M] [OUT]
# defaults: 20 seeds, 2 jobs, build/quadmpc, target 0.006 m, OUT=runs/kalman_hover (logs kept:
# about 100 KB per seed). A rerun with the same OUT resumes the sweep.
set -euo pipefail
cd "$(dirname "$0")/.."
n=20 jobs=2 bin=build/quadmpc target=0.006 extra=()
while getopts "n:j:b:s:t:" opt; do
  case "$opt" in
    n) n=$OPTARG ;; j) jobs=$OPTARG ;; b) bin=$OPTARG ;; t) target=$OPTARG ;;
    s) for kv in $OPTARG; do extra+=(--set "$kv"); done ;;
    *) echo "usage: scripts/kalman_hover.sh [-n SEEDS] [-j JOBS] [-b BINARY] [-s 'KEY=V ...'] [-t TARGET_M] [OUT]" >&2
       exit 2 ;;
  esac
done
shift $((OPTIND - 1))
out=${1:-runs/kalman_hover}
cmd=("$bin" sweep scenarios/kalman_wind_noise.yaml "${extra[@]}" --seeds "1..$n" --jobs "$jobs" --quiet --out "$out")
echo "== ${cmd[*]}"
"${cmd[@]}" > /dev/null
python3 - "$out" "$target" <<'EOF'
import csv, json, math, os, statistics, sys

out, target = sys.argv[1], float(sys.argv[2])
rows = list(csv.DictReader(open(os.path.join(out, "sweep.csv"))))
table = []
for r in rows:
    if r["status"] != "ok":
        print("seed %s: %s %s" % (r["seed"], r["status"], r["error"]))
        continue
    run = os.path.join(out, "runs", r["run_id"])
    summary = json.load(open(os.path.join(run, "summary.json")))
    log = list(csv.DictReader(open(os.path.join(run, "log.csv"))))
    mean = [sum(float(x["meas_" + a]) - float(x[a]) for x in log) / len(log) for a in "xyz"]
    table.append((int(r["seed"]), summary["hover_position_error_rms"], summary["wind_estimate_error_rms"],
                  math.sqrt(sum(m * m for m in mean)), len(log), summary["reached_goal"]))
if not table:
    sys.exit("kalman_hover: no run finished")
print("%6s %14s %16s %14s" % ("seed", "hover RMS [m]", "wind RMS [m/s^2]", "floor [m]"))
for seed, hover, wind, floor, steps, reached in sorted(table):
    print("%6d %14.5f %16.5f %14.5f%s" % (seed, hover, wind, floor, "" if reached else "  goal NOT reached"))
def figures(values):
    return (statistics.median(values), math.sqrt(sum(v * v for v in values) / len(values)),
            sum(v <= target for v in values), len(values))
for name, column in (("hover position error", 1), ("averaging floor", 3)):
    med, rms, within, count = figures([t[column] for t in table])
    print("%s: median %.5f m, RMS over seeds %.5f m, %d of %d seeds <= %g m" % (name, med, rms, within, count, target))
wind = [t[2] for t in table]
print("wind estimate error: median %.5f m/s^2, largest %.5f m/s^2" % (statistics.median(wind), max(wind)))
print("goal reached: %d of %d" % (sum(t[5] for t in table), len(table)))
EOF
