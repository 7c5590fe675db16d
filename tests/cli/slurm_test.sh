#!/usr/bin/env bash
# scripts/slurm on a real Slurm: starts munged, slurmctld and slurmd for this machine alone
# (loopback, private ports, state in a temporary folder), submits a scenario as a job array of
# shards with a dependent merge, and checks that the merged batch equals one local run; then
# kills and re-queues a running shard and checks that --resume gives the same totals.
# Skips (77) without root or Debian's slurmctld, slurmd and munge.
# Usage: slurm_test.sh DUALPICK SOURCE_DIR
set -u
bin="$(realpath "$1")" src="$2"
for tool in munged slurmctld slurmd sbatch scontrol sinfo; do
  command -v "$tool" >/dev/null || { echo "skip: no $tool (apt-get install slurmctld slurmd slurm-client munge)"; exit 77; }
done
[[ "$(id -u)" -eq 0 ]] || { echo "skip: slurmd runs jobs as their users only when it runs as root"; exit 77; }
tmp="$(mktemp -d)"
chmod 755 "$tmp"
export SLURM_CONF="$tmp/slurm.conf"
stop() {
  for d in slurmd slurmctld munged; do [[ -f "$tmp/$d.pid" ]] && kill "$(cat "$tmp/$d.pid")" 2>/dev/null; done
  sleep 1
  rm -rf "$tmp"
}
trap stop EXIT
failures=0
fail() { echo "FAIL $1"; failures=$((failures + 1)); }
die() { echo "FAIL $1"; for f in "$tmp"/*.log; do echo "== $f"; tail -n 20 "$f"; done; exit 1; }

read -r p1 p2 < <(python3 -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 2>/dev/null
chmod 600 "$tmp/munge.key"
munged --force -S "$tmp/munge.socket" --key-file="$tmp/munge.key" --log-file="$tmp/munged.log" \
  --pid-file="$tmp/munged.pid" --seed-file="$tmp/munged.seed" || die "munged did not start"
mkdir -p "$tmp/state" "$tmp/spool"
cat >"$SLURM_CONF" <<CONF
ClusterName=dualpick-test
SlurmctldHost=localhost
SlurmctldPort=$p1
SlurmdPort=$p2
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -c || die "slurmctld did not start"
slurmd -N localhost || die "slurmd did not start"
for _ in $(seq 60); do [[ "$(sinfo -h -o %t 2>/dev/null)" == "idle" ]] && break; sleep 0.5; done
[[ "$(sinfo -h -o %t)" == "idle" ]] || die "the node did not come up: $(sinfo 2>&1)"
echo "ok   single-node Slurm up (ports $p1, $p2)"

scenario="$src/scenarios/ci_cans.yaml"
trials=9 shards=3
state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2; }
wait_done() {  # JOBID SECONDS: until it has left the queue's active states
  local s
  for _ in $(seq $((2 * $2))); do
    s="$(state "$1")"
    [[ "$s" == COMPLETED || "$s" == FAILED || "$s" == CANCELLED || "$s" == TIMEOUT ]] && { echo "$s"; return; }
    sleep 0.5
  done
  echo "still ${s:-unknown}"
}
outcome() { python3 "$(dirname "$0")/batch_outcome.py" "$1"; }

"$bin" run "$scenario" --trials "$trials" --jobs 2 --out "$tmp/local" >"$tmp/local.log" 2>&1 || die "the local run failed"
outcome "$tmp/local" >"$tmp/local.txt"

ids="$(DUALPICK="$bin" "$src/scripts/slurm/submit.sh" "$scenario" "$tmp/array" "$shards" --run "--trials $trials")" ||
  die "submit.sh: $ids"
read -r _ array _ merge <<<"$ids"
s="$(wait_done "$merge" 300)"
[[ "$s" == COMPLETED ]] || die "the merge job $merge ended $s"
if [[ "$(outcome "$tmp/array/merged")" == "$(cat "$tmp/local.txt")" ]]; then
  echo "ok   $shards shards as a job array, merged by the dependent job, equal one local run"
else fail "the merged batch differs from the local run: $(diff <(outcome "$tmp/array/merged") "$tmp/local.txt")"; fi

# A shard killed while it runs and re-queued: --resume goes on from its trials.jsonl.
ids="$(DUALPICK="$bin" "$src/scripts/slurm/submit.sh" "$scenario" "$tmp/requeue" "$shards" --run "--trials $trials")" ||
  die "submit.sh: $ids"
read -r _ array _ merge <<<"$ids"
task="${array}_1"
for _ in $(seq 600); do
  [[ "$(state "$task")" == RUNNING && -s "$tmp/requeue/shard_1/trials.jsonl" ]] && break
  sleep 0.2
done
before="$(wc -l <"$tmp/requeue/shard_1/trials.jsonl" 2>/dev/null || echo 0)"
scontrol requeue "$task" || fail "scontrol requeue $task"
s="$(wait_done "$merge" 400)"
restarts="$(scontrol show job "$task" | grep -o 'Restarts=[0-9]*' | cut -d= -f2)"
if [[ "$s" == COMPLETED && "${restarts:-0}" -ge 1 && "$before" -ge 1 ]] &&
   [[ "$(outcome "$tmp/requeue/merged")" == "$(cat "$tmp/local.txt")" ]]; then
  echo "ok   shard 1 killed after $before trial(s) and re-queued ($restarts restart): the same totals as one run"
else
  fail "re-queued shard: merge $s, restarts ${restarts:-?}, $before trials before the kill; $(diff <(outcome "$tmp/requeue/merged") "$tmp/local.txt" 2>&1 | head -n 5)"
fi
exit $((failures > 0))
