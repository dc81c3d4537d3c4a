#!/usr/bin/env bash
# Tests of scripts/plot (issue 5): the pictures of a run folder and of a sweep folder, and the
# one-line errors; --animate and the moving obstacles' files obstacles.csv and halfplanes.csv
# (issue 18). Usage: tests/plots/test_plot.sh <path-to-quadmpc-binary>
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

if ! /usr/bin/python3 -c "import matplotlib, numpy, PIL" 2>/dev/null; then
  echo "SKIP: /usr/bin/python3 cannot import matplotlib, numpy and PIL (install python3-matplotlib)"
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

# run_plot OUT ERR args...: runs scripts/plot, returns its status. With PLOT_PATH set, scripts/plot
# runs with that PATH (and only it: the checks around it keep theirs).
run_plot() {
  local out=$1 err=$2; shift 2
  if [ -n "${PLOT_PATH:-}" ]; then
    PATH=$PLOT_PATH "$PLOT" "$@" >"$out" 2>"$err"
  else
    "$PLOT" "$@" >"$out" 2>"$err"
  fi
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
# Moving obstacles (issue 18): obstacles.csv and halfplanes.csv next to the short run's log.csv,
# written by make_moving_csv.py from its t column, the scenario's obstacles (two of them given a
# velocity, also written into scenario.resolved.yaml) and its estimated positions.
echo "== moving obstacles: --animate, obstacles.csv, halfplanes.csv"
MOV="$TMP/moving"
mkdir -p "$MOV"
cp "$TMP/short/log.csv" "$TMP/short/summary.json" "$TMP/short/scenario.resolved.yaml" "$MOV/"
/usr/bin/python3 "$HERE/make_moving_csv.py" "$MOV" --velocity 3=0,0.2 --velocity 4=-0.1,-0.1 \
  || { echo "FAIL: make_moving_csv.py failed"; exit 1; }
STEPS=$(( $(wc -l <"$MOV/log.csv") - 1 ))
[ "$(wc -l <"$MOV/obstacles.csv")" -eq $(( STEPS * 6 + 1 )) ] || fail "fixture: obstacles.csv has $(wc -l <"$MOV/obstacles.csv") lines"

# no_animation WHAT DIR: neither an animation nor a temporary file of one in DIR.
no_animation() {
  local left; left=$(cd "$2" && ls -A | grep -E '^(animation\.|\.animation\.)' | tr '\n' ' ')
  if [ -n "$left" ]; then fail "$1: left behind in $2: $left"; else pass; fi
}

# check_gif WHAT FILE FRAMES WxH MS: a GIF of FRAMES frames of WxH pixels, MS ms each, looping.
check_gif() {
  local msg
  msg=$(/usr/bin/python3 -c '
import sys
from PIL import Image
path, frames, size, ms = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
try:
    im = Image.open(path)
except Exception as e:
    sys.exit(f"cannot open: {e}")
got = f"{im.size[0]}x{im.size[1]}"
if im.format != "GIF":
    sys.exit(f"format {im.format}, expected GIF")
if got != size:
    sys.exit(f"{got} pixels, expected {size}")
if im.n_frames != frames:
    sys.exit(f"{im.n_frames} frames, expected {frames} (one per log.csv row)")
duration, loop = im.info.get("duration"), im.info.get("loop")
if duration != ms or loop != 0:
    sys.exit(f"frame duration {duration} ms, loop {loop}; expected {ms} ms, loop 0")
im.seek(frames - 1)
im.convert("RGB")  # the last frame decodes
' "$2" "$3" "$4" "$5" 2>&1) || { fail "$1: $2: $msg"; return; }
  pass
}

# --animate: only the animation, its path on stdout, one frame per control step.
if run_plot "$TMP/plot.out" "$TMP/plot.err" "$MOV" --animate --animate-format gif --fps 20; then
  check_gif "--animate gif" "$MOV/animation.gif" "$STEPS" 960x540 50
  if [ "$(cat "$TMP/plot.out")" = "$MOV/animation.gif" ]; then pass
  else fail "--animate: stdout '$(cat "$TMP/plot.out")', expected $MOV/animation.gif"; fi
  [ -s "$TMP/plot.err" ] && fail "--animate: unexpected stderr: $(cat "$TMP/plot.err")"
  ls "$MOV"/*.png >/dev/null 2>&1 && fail "--animate: images were written too"
  ls -A "$MOV" | grep -q '^\.animation\.' && fail "--animate: a temporary file is left: $(ls -A "$MOV")"
else
  fail "scripts/plot --animate: exit $? ($(cat "$TMP/plot.err"))"
fi
# The default format: mp4 with ffmpeg on PATH, else gif; --out.
if command -v ffmpeg >/dev/null 2>&1; then DEFAULT_ANIM=mp4; else DEFAULT_ANIM=gif; fi
echo "   (default format here: $DEFAULT_ANIM)"
if run_plot "$TMP/plot.out" "$TMP/plot.err" "$MOV" --animate --out "$TMP/anim-out"; then
  f="$TMP/anim-out/animation.$DEFAULT_ANIM"
  if [ ! -s "$f" ]; then
    fail "--animate (default format): $f missing"
  elif [ $DEFAULT_ANIM = gif ]; then
    check_gif "--animate (default format)" "$f" "$STEPS" 960x540 100
  elif command -v ffprobe >/dev/null 2>&1; then
    got=$(ffprobe -v error -select_streams v:0 -count_frames \
      -show_entries stream=codec_name,width,height,nb_read_frames -of csv=p=0 "$f")
    if [ "$got" = "h264,960,540,$STEPS" ]; then pass
    else fail "--animate mp4: ffprobe says '$got', expected h264,960,540,$STEPS"; fi
  else
    pass
  fi
else
  fail "scripts/plot --animate (default format): exit $? ($(cat "$TMP/plot.err"))"
fi
mkdir -p "$TMP/nopath"
PLOT_PATH="$TMP/nopath" expect_error "--animate-format mp4 without ffmpeg" \
  "--animate-format mp4: ffmpeg is not on PATH" "$MOV" --animate --animate-format mp4
# A run folder without halfplanes.csv (an older quadmpc): the animation, and one warning.
mkdir -p "$TMP/old"
cp "$TMP/short/log.csv" "$TMP/short/summary.json" "$TMP/short/scenario.resolved.yaml" "$TMP/old/"
if run_plot "$TMP/plot.out" "$TMP/plot.err" "$TMP/old" --animate --animate-format gif --out "$TMP/anim-old"; then
  check_gif "--animate without halfplanes.csv" "$TMP/anim-old/animation.gif" "$STEPS" 960x540 100
  if [ "$(wc -l <"$TMP/plot.err")" -eq 1 ] && grep -q "^plot: warning: .*halfplanes.csv: no such file" "$TMP/plot.err"; then pass
  else fail "--animate without halfplanes.csv: stderr '$(cat "$TMP/plot.err")', expected one warning"; fi
else
  fail "scripts/plot --animate without halfplanes.csv: exit $? ($(cat "$TMP/plot.err"))"
fi

# The images with obstacles.csv and halfplanes.csv (the trajectory figure draws the tracks and
# the logged halfplanes), and with obstacles.csv only. A quadmpc that does not read
# obstacles[i].velocity yet cannot analyze the scenario (terminal_set): then the images are of a
# scenario without the velocities (obstacles.csv still moves the two obstacles).
if ! "$BIN" analyze "$MOV/scenario.resolved.yaml" --json >/dev/null 2>&1; then
  echo "   (this quadmpc does not read obstacles[i].velocity: the images use a scenario without it)"
  NOVEL=1
else
  NOVEL=0
fi
for variant in both obstacles-only; do
  V="$TMP/moving-$variant"
  rm -rf "$V"; mkdir -p "$V"; cp "$MOV"/*.csv "$MOV/summary.json" "$MOV/scenario.resolved.yaml" "$V/"
  [ $NOVEL = 1 ] && sed -i 's/, velocity: \[[^]]*\]}/}/' "$V/scenario.resolved.yaml"
  [ $variant = obstacles-only ] && rm "$V/halfplanes.csv"
  if run_plot "$TMP/plot.out" "$TMP/plot.err" "$V" --quadmpc "$BIN"; then
    for n in "${RUN_IMAGES[@]}"; do check_png "$V" "$n"; done
    [ -s "$TMP/plot.err" ] && fail "images with obstacles.csv ($variant): unexpected stderr: $(cat "$TMP/plot.err")"
  else
    fail "scripts/plot with obstacles.csv ($variant): exit $? ($(cat "$TMP/plot.err"))"
  fi
done

# Malformed obstacles.csv / halfplanes.csv: one located line, exit 2, no animation left behind.
mcopy() { rm -rf "$TMP/$1"; mkdir -p "$TMP/$1"; cp "$MOV"/*.csv "$MOV/summary.json" "$MOV/scenario.resolved.yaml" "$TMP/$1/"; }
anim_error() {  # WHAT FOLDER PATTERN
  expect_error "$1" "$3" "$TMP/$2" --animate --animate-format gif
  no_animation "$1" "$TMP/$2"
}
HP_LINES=$(wc -l <"$MOV/halfplanes.csv")
mcopy ob-header; sed -i '1s/.*/t,id,x,y/' "$TMP/ob-header/obstacles.csv"
anim_error "obstacles.csv header" ob-header "ob-header/obstacles.csv:1: expected the header t,id,x,y,radius, got 't,id,x,y'"
mcopy ob-cell; sed -i '5s/^\([^,]*\),\([^,]*\),[^,]*,/\1,\2,abc,/' "$TMP/ob-cell/obstacles.csv"
anim_error "obstacles.csv not a number" ob-cell "ob-cell/obstacles.csv:5: x: expected a finite number, got 'abc'"
mcopy ob-id; sed -i '5s/^\([^,]*\),[^,]*,/\1,6,/' "$TMP/ob-id/obstacles.csv"
anim_error "obstacles.csv unknown id" ob-id \
  "ob-id/obstacles.csv:5: id: expected an obstacle id 0..5 (scenario.resolved.yaml has 6 obstacles), got '6'"
mcopy ob-t; sed -i '9s/^[^,]*,/0.05,/' "$TMP/ob-t/obstacles.csv"
anim_error "obstacles.csv t not in log.csv" ob-t "ob-t/obstacles.csv:9: t: expected a t of log.csv (a control step), got '0.05'"
mcopy ob-short; sed -i '$d' "$TMP/ob-short/obstacles.csv"
anim_error "obstacles.csv a row short" ob-short \
  "ob-short/obstacles.csv:$(( STEPS * 6 + 1 )): expected the row of t = .*, id 5 .*got the end of the file"
mcopy ob-order; sed -i '3d' "$TMP/ob-order/obstacles.csv"
anim_error "obstacles.csv a row missing" ob-order "ob-order/obstacles.csv:3: expected the row of t = 0 (log.csv line 2), id 1 "
mcopy hp-header; sed -i '1s/.*/t,id,nx,ny,offset/' "$TMP/hp-header/halfplanes.csv"
anim_error "halfplanes.csv header" hp-header "hp-header/halfplanes.csv:1: expected the header t,id,normal_x,normal_y,offset"
mcopy hp-cell; sed -i '4s/^\([^,]*\),\([^,]*\),[^,]*,/\1,\2,1e,/' "$TMP/hp-cell/halfplanes.csv"
anim_error "halfplanes.csv not a number" hp-cell "hp-cell/halfplanes.csv:4: normal_x: expected a finite number, got '1e'"
mcopy hp-id; sed -i '4s/^\([^,]*\),[^,]*,/\1,-1,/' "$TMP/hp-id/halfplanes.csv"
anim_error "halfplanes.csv unknown id" hp-id "hp-id/halfplanes.csv:4: id: expected an obstacle id 0..5 .*got '-1'"
mcopy hp-t; echo "99.5,0,1,0,1" >>"$TMP/hp-t/halfplanes.csv"
anim_error "halfplanes.csv t not in log.csv" hp-t "hp-t/halfplanes.csv:$(( HP_LINES + 1 )): t: expected a t of log.csv"
mcopy hp-cells; sed -i '2s/$/,7/' "$TMP/hp-cells/halfplanes.csv"
anim_error "halfplanes.csv a cell too many" hp-cells "hp-cells/halfplanes.csv:2: expected 5 cells (t,id,normal_x,normal_y,offset), got 6"
mcopy hp-empty; : >"$TMP/hp-empty/halfplanes.csv"
anim_error "empty halfplanes.csv" hp-empty \
  "hp-empty/halfplanes.csv:1: expected the header t,id,normal_x,normal_y,offset, got an empty file"
mcopy an-nolog; rm "$TMP/an-nolog/log.csv"
anim_error "--animate without log.csv" an-nolog "an-nolog/log.csv: no such file"
# The images read halfplanes.csv too.
expect_error "images with a malformed halfplanes.csv" "hp-id/halfplanes.csv:4: id: expected" "$TMP/hp-id" --quadmpc "$BIN"
expect_error "--fps 0" "argument --fps: expected a positive number" "$MOV" --animate --fps 0
expect_error "--fps without --animate" "--fps needs --animate" "$MOV" --fps 5
expect_error "--animate with --format" "--format: for the images, not --animate" "$MOV" --animate --format svg
expect_error "--animate on a sweep folder" "--animate draws a run folder" "$TMP/sweep" --animate

# A real moving run of the binary: its own obstacles.csv and halfplanes.csv, animated and drawn.
REAL="$TMP/real-moving"
if "$BIN" run "$SCEN/moving_crossing.yaml" --set duration=3 --out "$REAL" >"$TMP/real.txt" 2>&1; then
  for f in obstacles.csv halfplanes.csv; do [ -s "$REAL/$f" ] || fail "quadmpc run moving_crossing wrote no $f"; done
  REAL_STEPS=$(( $(wc -l <"$REAL/log.csv") - 1 ))
  if run_plot "$TMP/plot.out" "$TMP/plot.err" "$REAL" --animate --animate-format gif; then
    check_gif "--animate of a real moving run" "$REAL/animation.gif" "$REAL_STEPS" 960x540 100
  else
    fail "scripts/plot --animate on a real moving run: exit $? ($(cat "$TMP/plot.err"))"
  fi
  if run_plot "$TMP/plot.out" "$TMP/plot.err" "$REAL" --quadmpc "$BIN"; then
    [ -s "$REAL/trajectory.png" ] && pass || fail "real moving run: no trajectory.png"
  else
    fail "scripts/plot on a real moving run: exit $? ($(cat "$TMP/plot.err"))"
  fi
else
  fail "quadmpc run moving_crossing: $(cat "$TMP/real.txt")"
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
