#!/usr/bin/env bash
# quadmpc set-up on Debian 12: installs what is missing (apt-get, idempotent), builds Release
# into build/, then either runs the default scenario or the whole test suite.
#   scripts/setup.sh run     # install, build, run the paper forest (build/quadmpc run)
#   scripts/setup.sh test    # install, build, run every test (ctest)
#   scripts/setup.sh build   # install and build only
#   scripts/setup.sh sanitize  # install, build with ASan + UBSan into build-asan/, run every test
#   scripts/setup.sh fuzz [SECONDS]  # install (with clang), then scripts/fuzz.sh SECONDS
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config gfortran
  libeigen3-dev libyaml-cpp-dev coinor-libipopt-dev libcli11-dev libgtest-dev
  libslicot-dev liblapack-dev libblas-dev nlohmann-json3-dev libbenchmark-dev
  python3-matplotlib python3-numpy python3-jsonschema python3-yaml
  parallel
)

# The fuzzer's extra packages (libFuzzer ships with clang's runtime).
FUZZ_PACKAGES=(clang libclang-rt-14-dev)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all $((${#PACKAGES[@]} + $#)) packages present"
    return
  fi
  echo "setup: installing ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@"
  cmake --build build -j"$(nproc)"
}

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer (QUADMPC_SANITIZE) in its
# own folder: -O1 -g without NDEBUG, so Eigen's size and range assertions are on as well. Any
# report aborts the test that hit it (-fno-sanitize-recover, halt_on_error); LeakSanitizer is on
# with no suppressions.
sanitize() {
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  cmake -S . -B build-asan -DQUADMPC_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g"
  cmake --build build-asan -j"$(nproc)"
  (cd build-asan && ctest --output-on-failure -j"$(nproc)")
}

mode=${1:-run}
case "$mode" in
  run)
    install_missing
    build
    ./build/quadmpc run --out build/runs/paper
    ;;
  test)
    install_missing
    build
    (cd build && ctest --output-on-failure -j"$(nproc)")
    ;;
  build)
    install_missing
    build
    ;;
  sanitize)
    install_missing
    sanitize
    ;;
  fuzz)
    install_missing "${FUZZ_PACKAGES[@]}"
    shift
    exec bash scripts/fuzz.sh "$@"
    ;;
  *)
    echo "usage: scripts/setup.sh [run|test|build|sanitize|fuzz [SECONDS]]" >&2
    exit 2
    ;;
esac
