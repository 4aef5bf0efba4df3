#!/bin/bash
# sweep_slurm.sh HIL SRC: `owt-hil sweep --slurm` on a real Slurm (issue 17). A one-node
# cluster is started on this machine from a temporary folder (munged with its own key and
# socket, slurmctld and slurmd with a slurm.conf written here, private ports; nothing outside
# the folder is written, every daemon is stopped by its pid at the end); the 12-case table
# (tests/app/sweep12.yaml) is submitted as an sbatch job array with a dependent (afterok)
# aggregation job, and its metrics.csv and lifetime.csv are compared byte for byte with those
# of `--jobs 2`. Skipped (exit 77) with the reason when the Slurm or MUNGE programs are
# missing or the cluster does not come up.
set -uo pipefail
hil=$1 src=$2
skip() { echo "SKIP: $*"; cleanup; exit 77; }
fail() { echo "FAIL: $*" >&2; tail -n 20 "$t"/*.log 2>/dev/null >&2; cleanup; exit 1; }
t=$(mktemp -d /tmp/owt_slurm.XXXXXX)
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 100); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  rm -rf "$t"
}
for p in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$p" >/dev/null || [[ -x /usr/sbin/$p ]] ||
    skip "$p not installed (Debian packages munge and slurm-wlm: tools/ensure-deps)"
done
export PATH=$PATH:/usr/sbin
[[ $(id -u) == 0 ]] || skip "a private slurmd needs root here (it runs the jobs as their user)"
# slurmd reads its node's cgroup hierarchy at start even with proctrack/linuxproc: without
# it (a chroot that did not mount /sys) it never registers, and waiting for it costs minutes
[[ -r /sys/fs/cgroup/cgroup.controllers || -d /sys/fs/cgroup/cpu ]] ||
  skip "no cgroup hierarchy at /sys/fs/cgroup (slurmd needs it; a chroot without /sys?)"

# MUNGE: a key of our own, socket and state in the folder
head -c 1024 /dev/urandom >"$t/munge.key"
chmod 400 "$t/munge.key"
chmod 700 "$t"
munged -F -f --key-file="$t/munge.key" --socket="$t/munge.sock" --pid-file="$t/munged.pid" \
  --log-file="$t/munged.log" --seed-file="$t/munge.seed" >"$t/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [[ -S $t/munge.sock ]] && break; sleep 0.1; done
[[ -S $t/munge.sock ]] || skip "munged did not start: $(tail -n 3 "$t/munged.log" "$t/munged.out" 2>/dev/null | tr '\n' ' ')"

# ports nobody listens on
read -r p1 p2 < <(python3 -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
mkdir -p "$t/state" "$t/spool"
cat >"$t/slurm.conf" <<CONF
ClusterName=owt$$
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$p1
SlurmdPort=$p2
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$t/munge.sock
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
PlugStackConfig=$t/plugstack.conf
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=owt Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
: >"$t/plugstack.conf"
export SLURM_CONF=$t/slurm.conf
slurmctld -D -i -f "$t/slurm.conf" >"$t/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$t/slurm.conf" -N "$host" >"$t/slurmd.out" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 300); do
  if sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then up=1; break; fi
  sleep 0.2
done
[[ $up == 1 ]] || skip "the one-node cluster did not come up: $(tail -n 3 "$t/slurmctld.log" "$t/slurmd.log" 2>/dev/null | tr '\n' ' ')"
echo "cluster up: node $host, ports $p1/$p2"

"$hil" sweep "$src/tests/app/sweep12.yaml" --slurm --partition owt --time 10 --array-max 2 \
  --out "$t/s" >"$t/submit.out" 2>&1 || fail "submit: $(cat "$t/submit.out")"
cat "$t/submit.out"
agg=$(awk '/^aggregate: job/ { print $3 }' "$t/submit.out")
[[ -n $agg ]] || fail "no aggregate job id"
"$hil" sweep "$src/tests/app/sweep12.yaml" --jobs 2 --out "$t/j2" >/dev/null 2>"$t/j2.log" ||
  fail "--jobs 2"
for _ in $(seq 1200); do
  [[ -z $(squeue -h -j "$agg" 2>/dev/null) ]] && break
  sleep 0.5
done
[[ -z $(squeue -h -j "$agg" 2>/dev/null) ]] || fail "aggregate job $agg still queued after 600 s"
[[ -s $t/s/metrics.csv ]] || fail "the aggregate job wrote no metrics.csv: $(cat "$t"/s/slurm/*.out 2>/dev/null | tail -n 5)"
n=$(ls "$t"/s/slurm/case-*.out | wc -l)
[[ $n == 12 ]] || fail "$n array task logs, want 12"
cmp "$t/s/metrics.csv" "$t/j2/metrics.csv" || fail "metrics.csv: Slurm differs from --jobs 2"
cmp "$t/s/lifetime.csv" "$t/j2/lifetime.csv" || fail "lifetime.csv: Slurm differs from --jobs 2"
echo "ok: Slurm array (12 tasks) + afterok aggregation = --jobs 2, byte for byte ($(wc -l <"$t/s/metrics.csv") lines)"
cleanup
exit 0
