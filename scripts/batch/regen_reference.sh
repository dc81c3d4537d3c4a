#!/usr/bin/env bash
# Regenerates the reference logs tests/reference/<name>/ (log.csv, summary.json,
# scenario.resolved.yaml) of every shipped scenario scenarios/<name>.yaml, from the build at
# build/ (or $QUADMPC). The test suite (tests/batch/test_reference.cpp) re-runs each scenario
# the same way and compares with `quadmpc compare`. Run this only when a change of behaviour is
# intended (new default solver, a model fix), and say so in the commit.
#
#   scripts/batch/regen_reference.sh            # every scenarios/*.yaml
#   scripts/batch/regen_reference.sh NAME...    # only scenarios/NAME.yaml (a new scenario)
#
# Each run is cut to REFERENCE_DURATION seconds of flight (10 s: about 110 KB of log each; the
# forest scenarios are in stage 1, constant_wind and aligned reach stage 2) and otherwise uses
# whatever the scenario resolves to (solver included).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
quadmpc=${QUADMPC:-$root/build/quadmpc}
duration=10  # keep equal to kReferenceDuration in tests/batch/test_reference.cpp
[ -x "$quadmpc" ] || { echo "regen_reference: no binary at $quadmpc (build first, or set QUADMPC)" >&2; exit 2; }

ref=$root/tests/reference
if [ $# -gt 0 ]; then
  scenarios=()
  for name in "$@"; do scenarios+=("$root/scenarios/$name.yaml"); done
else
  scenarios=("$root"/scenarios/*.yaml)
fi
for scenario in "${scenarios[@]}"; do
  [ -f "$scenario" ] || { echo "regen_reference: no $scenario" >&2; exit 2; }
  name=$(basename "$scenario" .yaml)
  tmp=$ref/.tmp-$name
  rm -rf "$tmp"
  "$quadmpc" run "$scenario" --set duration=$duration --out "$tmp" --quiet
  rm -rf "${ref:?}/$name"
  mv "$tmp" "$ref/$name"
  echo "regen_reference: $name ($(wc -l <"$ref/$name/log.csv") lines)"
done
for dir in "$ref"/*/; do
  name=$(basename "$dir")
  [ -f "$root/scenarios/$name.yaml" ] || echo "regen_reference: note: $dir has no scenario any more (remove it?)" >&2
done
