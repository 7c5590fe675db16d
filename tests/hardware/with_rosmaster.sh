#!/usr/bin/env bash
# Runs CMD with a private ROS master on a free loopback port (ROS_MASTER_URI, ROS_IP and
# ROS_HOME set for it), then stops the master. Every ctest test that talks ROS goes through
# this, so tests need no running master and never share one. Usage: with_rosmaster.sh CMD...
set -u
home="$(mktemp -d)"
master_pid=""
cleanup() {
  if [ -n "$master_pid" ]; then
    kill "$master_pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$master_pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$master_pid" 2>/dev/null
  fi
  rm -rf "$home"
}
trap cleanup EXIT

# A free port: bind port 0 and read what the kernel chose (released again at once). Another
# process (a ROS node of a test running beside this one) may take it before the master binds
# it; then the master dies with "Address already in use" and a fresh port is tried.
unset ROS_NAMESPACE
up=0
for attempt in 1 2 3 4 5; do
  port="$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
  export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 ROS_HOME="$home"
  rosmaster --core -p "$port" -w 3 >"$home/master.log" 2>&1 &
  master_pid=$!
  # Wait (at most 10 s) until the master answers.
  for _ in $(seq 100); do
    if /usr/bin/python3 -c "import xmlrpc.client, sys; xmlrpc.client.ServerProxy('$ROS_MASTER_URI').getPid('/with_rosmaster')" 2>/dev/null; then
      up=1; break
    fi
    kill -0 "$master_pid" 2>/dev/null || break
    sleep 0.1
  done
  [ "$up" -eq 1 ] && break
  kill "$master_pid" 2>/dev/null
  wait "$master_pid" 2>/dev/null
  master_pid=""
  echo "with_rosmaster: attempt $attempt: no ROS master came up on port $port" >&2
done
if [ "$up" -ne 1 ]; then
  echo "with_rosmaster: no ROS master came up after 5 ports" >&2
  cat "$home/master.log" >&2
  exit 1
fi
"$@"
