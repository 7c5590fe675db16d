#!/usr/bin/env bash
# Installs, builds and runs every test (ctest). Used by .ci/run.
#   scripts/test.sh              the Release build in build/
#   scripts/test.sh --sanitize   an ASan + UBSan build in build-sanitize/, the same tests; any
#                                sanitizer report fails its test (ctest -R/-E may follow).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if [[ "${1:-}" == "--sanitize" ]]; then
  shift
  "$root/scripts/setup.sh"
  # -O1 with the asserts on: Eigen's and the project's internal checks run too.
  cmake -S "$root" -B "$root/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDUALPICK_SANITIZE=ON \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DDUALPICK_WERROR="${DUALPICK_WERROR:-ON}" >/dev/null
  cmake --build "$root/build-sanitize" -j"${JOBS:-2}"
  # Leaks in the uninstrumented libraries (Mesa, fontconfig, libtorch's registries) are theirs.
  export ASAN_OPTIONS="abort_on_error=0:detect_leaks=1:strict_string_checks=1"
  export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  cd "$root/build-sanitize"
  ctest --output-on-failure -j"${JOBS:-2}" "$@"
  exit
fi
"$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j"${JOBS:-2}"
