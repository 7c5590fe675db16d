#!/usr/bin/env bash
# Fuzzes every parser of outside input (tests/fuzz) with libFuzzer, ASan and UBSan: builds the
# targets into the sanitizer build (scripts/sanitize_build.sh), replays the committed corpus, then fuzzes each target for
# a bounded time starting from it.
#   scripts/fuzz.sh                    every target, 60 s each
#   scripts/fuzz.sh --time 20          20 s each (what CI runs)
#   scripts/fuzz.sh --time 900 pcd     the named targets only
# Inputs that reach new code are kept in build-sanitize/corpus/<target>/ (the committed corpus is
# not touched). A finding (crash, sanitizer report, error that does not name its file, leak,
# timeout, out of memory) is written to build-sanitize/findings/<target>/ and fails the script:
# fix it, then commit the input under tests/fuzz/corpus/<target>/ as its regression test.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds=60
if [[ "${1:-}" == "--time" ]]; then
  seconds="${2:?--time needs seconds}"
  shift 2
fi
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: --time '$seconds' is not a whole number of seconds" >&2; exit 2; }

build="$("$root/scripts/sanitize_build.sh" dualpick_fuzzers)"

targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  for dir in "$root"/tests/fuzz/corpus/*/; do targets+=("$(basename "$dir")"); done
fi
# Leaks inside the uninstrumented libraries (yaml-cpp's, assimp's registries) are theirs.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for t in "${targets[@]}"; do
  binary="$build/tests/fuzz/fuzz_$t"
  [[ -x "$binary" ]] || { echo "fuzz.sh: no target '$t' (tests/fuzz/${t}_fuzz.cc)" >&2; exit 2; }
  mkdir -p "$build/corpus/$t" "$build/findings/$t"
  echo "== fuzz_$t: ${seconds} s"
  if ! "$binary" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -print_final_stats=1 \
       -artifact_prefix="$build/findings/$t/" "$build/corpus/$t" "$root/tests/fuzz/corpus/$t" \
       >"$build/findings/$t.log" 2>&1; then
    failed+=("$t")
    tail -n 60 "$build/findings/$t.log"
  else
    grep -E "^stat::(number_of_executed_units|new_units_added)" "$build/findings/$t.log" | tr '\n' ' '; echo
  fi
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz.sh: findings in ${failed[*]} (inputs under $build/findings/)" >&2
  exit 1
fi
echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each, no finding"
