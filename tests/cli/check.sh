# Sourced by the CLI tests: a temporary folder removed on exit, a failure count, and
#   fail MESSAGE                          counts a failure
#   expect_error NAME NEEDLE COMMAND...   COMMAND must exit non-zero (not by a signal) naming NEEDLE
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
expect_error() {
  local name="$1" needle="$2"; shift 2
  local msg rc
  msg="$("$@" 2>&1)"; rc=$?
  if [ "$rc" -eq 0 ] || [ "$rc" -ge 128 ]; then fail "$name: exit code $rc"; return; fi
  grep -qF -- "$needle" <<<"$msg" || fail "$name: message does not name '$needle': $(tail -1 <<<"$msg")"
}
