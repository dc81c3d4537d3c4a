#!/usr/bin/env bash
# Tests of scripts/plot (issue 5): the pictures of a run folder and of a sweep folder, and the
# one-line errors. Usage: tests/plots/test_plot.sh <path-to-quadmpc-binary>
# Exit 0: all passed; 1: a check failed; 77: skipped (no matplotlib for /usr/bin/python3).
set -uo pipefail

if [ $# -ne 1 ]; then
  echo "usage: $0 <path-to-quadmpc-binary>" >&2
  exit 2
fi
BIN=$(realpath "$1")
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
PLOT="$ROOT/scripts/plot"
SCEN="$ROOT/scenarios"

if ! /usr/bin/python3 -c "import matplotlib, numpy" 2>/dev/null; then
  echo "SKIP: /usr/bin/python3 cannot import matplotlib and numpy (install python3-matplotlib)"
  exit 77
fi
[ -x "$BIN" ] || { echo "FAIL: $BIN is not an executable"; exit 1; }

TMP=$(mktemp -d "${TMPDIR:-/tmp}/quadmpc-plot-test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failures=0
checks=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { checks=$((checks + 1)); }

# width x height of a PNG, from the IHDR chunk (bytes 16-23, big-endian).
png_size() {
  local b
  read -r -a b < <(od -An -tu1 -j16 -N8 "$1")
  [ ${#b[@]} -eq 8 ] || { echo "?"; return; }
  echo "$(( (b[0] << 24) | (b[1] << 16) | (b[2] << 8) | b[3] ))x$(( (b[4] << 24) | (b[5] << 16) | (b[6] << 8) | b[7] ))"
}

declare -A SIZE=(
  [trajectory]=1440x720 [states]=1440x960 [disturbance]=1200x720 [position_estimate]=1200x720
  [solve_times]=1200x720 [terminal_set]=1440x900 [sweep_states]=1200x960 [sweep_wall_time]=1200x720
)
RUN_IMAGES=(trajectory states disturbance position_estimate solve_times terminal_set)
SWEEP_IMAGES=(sweep_states sweep_wall_time)

check_png() {  # dir name
  local f="$1/$2.png"
  if [ ! -s "$f" ]; then fail "$f missing or empty"; return; fi
  if [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]; then fail "$f is not a PNG"; return; fi
  local got; got=$(png_size "$f")
  if [ "$got" != "${SIZE[$2]}" ]; then fail "$f is $got pixels, expected ${SIZE[$2]}"; return; fi
  pass
}

# run_plot OUT ERR args...: runs scripts/plot, returns its status.
run_plot() {
  local out=$1 err=$2; shift 2
  "$PLOT" "$@" >"$out" 2>"$err"
}

# expect_error WHAT PATTERN args...: exit 2, exactly one stderr line "plot: ...PATTERN...", no traceback.
expect_error() {
  local what=$1 pattern=$2; shift 2
  run_plot "$TMP/e.out" "$TMP/e.err" "$@"
  local rc=$?
  local lines; lines=$(wc -l <"$TMP/e.err")
  if [ $rc -ne 2 ]; then fail "$what: exit $rc, expected 2 (stderr: $(head -c 300 "$TMP/e.err"))"; return; fi
  if [ "$lines" -ne 1 ]; then fail "$what: $lines stderr lines, expected 1: $(head -c 600 "$TMP/e.err")"; return; fi
  if grep -q Traceback "$TMP/e.err"; then fail "$what: traceback"; return; fi
  if ! grep -q "^plot: .*$pattern" "$TMP/e.err"; then fail "$what: stderr '$(cat "$TMP/e.err")' does not match 'plot: ...$pattern'"; return; fi
  pass
}

# ---------------------------------------------------------------------------------------------
# A run folder: the paper forest under wind and noise, long enough to enter stage 2 (13.1 s).
echo "== run folder"
"$BIN" run "$SCEN/paper_wind_noise.yaml" --set duration=16 --out "$TMP/run" >"$TMP/run.txt" 2>&1 \
  || { echo "FAIL: quadmpc run failed: $(cat "$TMP/run.txt")"; exit 1; }
if run_plot "$TMP/plot.out" "$TMP/plot.err" "$TMP/run" --quadmpc "$BIN"; then
  for n in "${RUN_IMAGES[@]}"; do
    check_png "$TMP/run" "$n"
    grep -qx "$TMP/run/$n.png" "$TMP/plot.out" || fail "stdout does not list $TMP/run/$n.png"
  done
  [ -s "$TMP/plot.err" ] && fail "run folder: unexpected stderr: $(cat "$TMP/plot.err")"
else
  fail "scripts/plot on a run folder: exit $? ($(cat "$TMP/plot.err"))"
fi

# A short run (5 s, never reaches stage 2) into --out, with chosen steps; SVG on request.
echo "== short run, --out, --steps, --format svg"
"$BIN" run "$SCEN/paper.yaml" --set duration=5 --out "$TMP/short" >"$TMP/short.txt" 2>&1 \
  || { echo "FAIL: quadmpc run failed: $(cat "$TMP/short.txt")"; exit 1; }
if run_plot "$TMP/plot.out" "$TMP/plot.err" "$TMP/short" --out "$TMP/short-img" --steps 0,10,49 --quadmpc "$BIN"; then
  for n in "${RUN_IMAGES[@]}"; do check_png "$TMP/short-img" "$n"; done
  ls "$TMP/short"/*.png >/dev/null 2>&1 && fail "--out: images were also written into the run folder"
else
  fail "scripts/plot --out --steps: exit $? ($(cat "$TMP/plot.err"))"
fi
if run_plot "$TMP/plot.out" "$TMP/plot.err" "$TMP/short" --out "$TMP/svg" --format svg --quadmpc "$BIN"; then
  for n in "${RUN_IMAGES[@]}"; do
    if [ -s "$TMP/svg/$n.svg" ] && grep -q "<svg" "$TMP/svg/$n.svg"; then pass; else fail "$TMP/svg/$n.svg missing or not SVG"; fi
  done
else
  fail "scripts/plot --format svg: exit $? ($(cat "$TMP/plot.err"))"
fi

# ---------------------------------------------------------------------------------------------
# A sweep folder: the real `quadmpc sweep` when this binary has it, else one built the same way
# from `quadmpc run`s (runs/<run_id>/ and a sweep.csv in the sweep's format).
echo "== sweep folder"
if "$BIN" sweep --help >/dev/null 2>&1; then
  echo "   (quadmpc sweep)"
  "$BIN" sweep "$SCEN/paper.yaml" --set duration=6 --set controller.stage1.horizon=5,10,15 --jobs 2 --quiet \
    --out "$TMP/sweep" >"$TMP/sweep.txt" 2>&1 || { echo "FAIL: quadmpc sweep failed: $(cat "$TMP/sweep.txt")"; exit 1; }
else
  echo "   (no quadmpc sweep: built from quadmpc run)"
  for h in 5 10 15; do
    "$BIN" run "$SCEN/paper.yaml" --set duration=6 --set controller.stage1.horizon=$h --out "$TMP/sweep/runs/h$h" \
      >"$TMP/sweep.txt" 2>&1 || { echo "FAIL: quadmpc run failed: $(cat "$TMP/sweep.txt")"; exit 1; }
  done
  /usr/bin/python3 "$HERE/make_sweep_csv.py" "$TMP/sweep" controller.stage1.horizon h5=5 h10=10 h15=15
fi
if run_plot "$TMP/plot.out" "$TMP/plot.err" "$TMP/sweep"; then
  for n in "${SWEEP_IMAGES[@]}"; do check_png "$TMP/sweep" "$n"; done
else
  fail "scripts/plot on a sweep folder: exit $? ($(cat "$TMP/plot.err"))"
fi

# ---------------------------------------------------------------------------------------------
echo "== errors: one line, exit 2"
R="$TMP/run"
copy() { rm -rf "$TMP/$1"; mkdir -p "$TMP/$1"; cp "$R/log.csv" "$R/summary.json" "$R/scenario.resolved.yaml" "$TMP/$1/"; }

expect_error "missing dir" "$TMP/nope: no such directory" "$TMP/nope"
touch "$TMP/afile"
expect_error "a file, not a dir" "not a directory" "$TMP/afile"
mkdir -p "$TMP/emptydir"
expect_error "empty dir" "neither a run folder" "$TMP/emptydir"

copy nolog; rm "$TMP/nolog/log.csv"
expect_error "missing log.csv" "nolog/log.csv: no such file" "$TMP/nolog"
copy nosummary; rm "$TMP/nosummary/summary.json"
expect_error "missing summary.json" "nosummary/summary.json: no such file" "$TMP/nosummary"
copy noscenario; rm "$TMP/noscenario/scenario.resolved.yaml"
expect_error "missing scenario" "noscenario/scenario.resolved.yaml: no such file" "$TMP/noscenario"

copy emptylog; : >"$TMP/emptylog/log.csv"
expect_error "empty log.csv" "emptylog/log.csv: empty file" "$TMP/emptylog"
copy headeronly; head -1 "$R/log.csv" >"$TMP/headeronly/log.csv"
expect_error "header-only log.csv" "headeronly/log.csv: no data rows" "$TMP/headeronly"
copy badcells; { head -3 "$R/log.csv"; echo "1,2,3"; } >"$TMP/badcells/log.csv"
expect_error "short row" "badcells/log.csv: line 4: 3 cells" "$TMP/badcells"
copy nan; { head -2 "$R/log.csv"; sed -n 3p "$R/log.csv" | sed 's/^[^,]*,/oops,/'; } >"$TMP/nan/log.csv"
expect_error "not a number" "nan/log.csv: line 3, column t: not a number 'oops'" "$TMP/nan"
copy nocol; /usr/bin/python3 - "$R/log.csv" "$TMP/nocol/log.csv" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
k = rows[0].index("stage")
with open(sys.argv[2], "w", newline="") as f:
    csv.writer(f, lineterminator="\n").writerows([r[:k] + r[k + 1:] for r in rows])
EOF
expect_error "missing column" "nocol/log.csv: missing column stage" "$TMP/nocol"
copy binary; printf '\x89PNG\r\n\x1a\n\x00\x00\xff\xfe' >"$TMP/binary/log.csv"
expect_error "binary log.csv" "binary/log.csv: not a text file" "$TMP/binary"
copy nul; { head -2 "$R/log.csv"; printf '1,\x00,2\n'; } >"$TMP/nul/log.csv"
expect_error "NUL in log.csv" "nul/log.csv: not a text file" "$TMP/nul"

copy badjson; echo '{"steps": 3,' >"$TMP/badjson/summary.json"
expect_error "malformed summary.json" "badjson/summary.json: not valid JSON" "$TMP/badjson"
copy arrayjson; echo '[1, 2]' >"$TMP/arrayjson/summary.json"
expect_error "summary.json not an object" "arrayjson/summary.json: not a JSON object" "$TMP/arrayjson"
copy badyaml; sed -i 's/^gravity: .*/gravity: [1, 2/' "$TMP/badyaml/scenario.resolved.yaml"
expect_error "malformed scenario" "badyaml/scenario.resolved.yaml: line [0-9]*: " "$TMP/badyaml"
copy nokey; sed -i '/^  max_tilt:/d' "$TMP/nokey/scenario.resolved.yaml"
expect_error "scenario key missing" "nokey/scenario.resolved.yaml: missing key controller.max_tilt" "$TMP/nokey"

copy steps
expect_error "--steps out of range" "--steps: step 9999 out of range" "$TMP/steps" --steps 0,9999
expect_error "--steps not numbers" "--steps: expected comma-separated" "$TMP/steps" --steps a,b
expect_error "bad --format" "argument --format" "$TMP/steps" --format jpg
expect_error "explicit --quadmpc missing" "cannot run quadmpc analyze" "$TMP/steps" --quadmpc "$TMP/no-such-binary"

rm -rf "$TMP/sw"; mkdir -p "$TMP/sw"; cp "$TMP/sweep/sweep.csv" "$TMP/sw/"
expect_error "sweep without runs" "sw/runs/[0-9a-zA-Z]*: no such run folder" "$TMP/sw"
echo "run_id,index" >"$TMP/sw/sweep.csv"
expect_error "sweep.csv missing columns" "sw/sweep.csv: missing column seed" "$TMP/sw"
: >"$TMP/sw/sweep.csv"
expect_error "empty sweep.csv" "sw/sweep.csv: empty file" "$TMP/sw"

echo "$checks checks passed, $failures failed"
[ $failures -eq 0 ]
