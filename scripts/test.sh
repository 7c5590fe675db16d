#!/usr/bin/env bash
# Installs, builds and runs every test (ctest). Used by .ci/run.
#   scripts/test.sh                   the Release build in build/
#   scripts/test.sh --sanitize        the sanitizer build (scripts/sanitize_build.sh: clang, ASan +
#                                     UBSan), the same tests; any sanitizer report fails its test
#                                     (ctest -R/-E may follow)
#   scripts/test.sh --sanitize --ci   the same but the tests tests/sanitize/ci_skip.txt names (those
#                                     over 20 s under the sanitizers), as CI runs it
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if [[ "${1:-}" == "--sanitize" ]]; then
  shift
  skip=()
  if [[ "${1:-}" == "--ci" ]]; then
    shift
    pattern="$(grep -v '^#' "$root/tests/sanitize/ci_skip.txt" | grep -v '^$' | paste -sd'|')"
    skip=(-E "$pattern")
  fi
  build="$("$root/scripts/sanitize_build.sh")"
  # Leaks in the uninstrumented libraries (Mesa, fontconfig, libtorch's registries) are theirs.
  export ASAN_OPTIONS="abort_on_error=0:detect_leaks=1:strict_string_checks=1"
  export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  cd "$build"
  ctest --output-on-failure -j"${JOBS:-2}" "${skip[@]}" "$@"
  exit
fi
"$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j"${JOBS:-2}"
