# Sourced by the tests that drive the fake robot (tests/hardware/fake_robot.cc): a scratch
# folder $tmp, the repository root $root, and an exit trap that stops the fake ($fake_pid, set
# by the test when it starts one) and removes $tmp.
tmp="$(mktemp -d)"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
fake_pid=""
cleanup() {
  [ -n "$fake_pid" ] && kill "$fake_pid" 2>/dev/null && wait "$fake_pid" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
