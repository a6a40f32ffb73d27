#!/usr/bin/env bash
# A single-node Slurm cluster on loopback (Debian's slurm-wlm and munge): munged, slurmctld and
# slurmd in DIR, as the current user (root in CI), on free ports, with no accounting database.
# For the tests of the Slurm back end and for trying `fast aero test run --backend slurm` by hand.
#   bash scripts/slurm/local_cluster.sh start DIR   # waits (≤ 30 s) until the node is idle, then
#                                                   # prints SLURM_CONF=DIR/slurm.conf
#   bash scripts/slurm/local_cluster.sh stop DIR    # stops the daemons by their PID files (≤ 10 s)
# Exit 77 when a daemon is not installed (the tests then skip).
set -euo pipefail
cmd=${1:?start|stop} dir=${2:?folder}
pids=(slurmd.pid slurmctld.pid munge/munged.pid)

stop() {
  for p in "${pids[@]}"; do
    [ -f "$dir/$p" ] && kill "$(cat "$dir/$p")" 2>/dev/null || true
  done
  for _ in $(seq 100); do
    alive=0
    for p in "${pids[@]}"; do [ -f "$dir/$p" ] && kill -0 "$(cat "$dir/$p")" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && return 0
    sleep 0.1
  done
  for p in "${pids[@]}"; do [ -f "$dir/$p" ] && kill -9 "$(cat "$dir/$p")" 2>/dev/null || true; done
}

case $cmd in
stop) stop ;;
start)
  for t in munged slurmctld slurmd sinfo sbatch; do
    command -v "$t" >/dev/null 2>&1 || PATH=$PATH:/usr/sbin command -v "$t" >/dev/null 2>&1 ||
      { echo "local_cluster: $t not found (apt install slurm-wlm munge)" >&2; exit 77; }
  done
  export PATH=$PATH:/usr/sbin
  dir=$(mkdir -p "$dir" && cd "$dir" && pwd)
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir/munge"
  [ -f "$dir/munge/munge.key" ] || { head -c 1024 /dev/urandom > "$dir/munge/munge.key"; chmod 400 "$dir/munge/munge.key"; }
  munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munge.seed" --force
  read -r p1 p2 < <(python3 -c 'import socket
s=[socket.socket() for _ in range(2)]
[x.bind(("127.0.0.1", 0)) for x in s]
print(*[x.getsockname()[1] for x in s])')
  user=$(id -un)
  cat > "$dir/slurm.conf" <<CONF
ClusterName=fastlocal
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$p1
SlurmdPort=$p2
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmUser=$user
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF" -N localhost
  for _ in $(seq 300); do
    [ "$(sinfo -h -o %t 2>/dev/null)" = idle ] && { echo "SLURM_CONF=$SLURM_CONF"; exit 0; }
    sleep 0.1
  done
  echo "local_cluster: the node did not become idle in 30 s (see $dir/slurmctld.log, $dir/slurmd.log)" >&2
  stop
  exit 1
  ;;
*) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
