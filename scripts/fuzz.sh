#!/usr/bin/env bash
# Fuzz the scenario loader and the --set parser with libFuzzer for a bounded time.
#   scripts/fuzz.sh [SECONDS]      # default 60
# Builds target fuzz_scenario with clang++ (-fsanitize=fuzzer,address,undefined; CMake option
# QUADMPC_FUZZ) into build-fuzz/ (or $QUADMPC_FUZZ_BUILD), seeds the corpus with the hostile
# corpus (tests/hostile/) and the shipped scenarios, runs the fuzzer, and copies every crash,
# timeout or out-of-memory input into tests/hostile/fuzz/ as a regression case (replayed by
# ctest: test_hostile, HostileFuzz.*). Needs Debian's clang and libclang-rt-14-dev.
# Exit status: 0 nothing found, 1 a finding (its input is in tests/hostile/fuzz/), 2 usage.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
case "$seconds" in ''|*[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS]" >&2; exit 2 ;; esac
build=${QUADMPC_FUZZ_BUILD:-build-fuzz}

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_COMPILER=clang -DQUADMPC_FUZZ=ON -DQUADMPC_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target fuzz_scenario -j2

corpus=$build/corpus        # grows across runs: the fuzzer keeps what found new coverage
seeds=$build/seeds
artifacts=$build/artifacts/
mkdir -p "$corpus" "$seeds" "$artifacts"
rm -f "$seeds"/* "$artifacts"*
# Seeds: every hostile file and shipped scenario; files above 64 KiB would be truncated to
# -max_len anyway, so only their first 64 KiB is kept.
n=0
for f in tests/hostile/*.yaml tests/hostile/fuzz/* scenarios/*.yaml; do
  [ -f "$f" ] || continue
  head -c 65536 "$f" >"$seeds/$n"
  n=$((n + 1))
done
echo "fuzz: $n seed files, corpus $corpus, ${seconds} s"

set +e
# -timeout: a load taking more than 10 s is a finding (an alias bomb, a quadratic scan).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$build/fuzz_scenario" "$corpus" "$seeds" -dict=tests/fuzz/scenario.dict \
  -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$artifacts" -print_final_stats=1
status=$?
set -e

found=0
for f in "$artifacts"*; do
  [ -f "$f" ] || continue
  mkdir -p tests/hostile/fuzz
  cp "$f" "tests/hostile/fuzz/$(basename "$f")"
  echo "fuzz: FINDING $(basename "$f") -> tests/hostile/fuzz/$(basename "$f")"
  found=1
done
if [ "$found" -eq 0 ] && [ "$status" -ne 0 ]; then
  echo "fuzz: the fuzzer exited with status $status and left no input" >&2
  exit 1
fi
[ "$found" -eq 0 ] && echo "fuzz: no findings in ${seconds} s"
exit "$found"
