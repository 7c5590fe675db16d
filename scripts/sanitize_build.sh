#!/usr/bin/env bash
# The one sanitizer build, shared by scripts/test.sh --sanitize and scripts/fuzz.sh: clang with
# AddressSanitizer and UndefinedBehaviorSanitizer, -O1 with the asserts on, and libFuzzer's
# coverage in every object (the fuzz targets link it; the tests ignore it).
#   scripts/sanitize_build.sh [TARGET...]     builds the targets (default: all) and prints the folder
# The folder is build-sanitize/ (SANITIZE_BUILD_DIR overrides it).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SANITIZE_BUILD_DIR:-$root/build-sanitize}"
"$root/scripts/setup.sh" --fuzz >&2
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DDUALPICK_SANITIZE=ON -DDUALPICK_FUZZ=ON -DDUALPICK_WERROR="${DUALPICK_WERROR:-ON}" >&2
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$build" -j"${JOBS:-2}" "${targets[@]}" >&2
echo "$build"
