#!/usr/bin/env bash
# A single-node Slurm cluster on loopback, as plain processes (no systemd), for tests and for
# trying the cluster path on one machine:
#   tools/slurm_local.sh up DIR     start munged, slurmctld and slurmd with all state under DIR
#   tools/slurm_local.sh down DIR   cancel every job, stop the daemons (state stays in DIR)
#   tools/slurm_local.sh env DIR    print the exports that point Slurm's clients at DIR
# Needs Debian's slurm-wlm and munge (tools/bootstrap.sh install slurm-wlm munge). Settings are
# those known to work in containers with Slurm 22.05: cgroup plugins fail there while jobs still
# show COMPLETED, so process tracking is linuxproc and task/none.
set -euo pipefail

usage() { echo "usage: tools/slurm_local.sh up|down|env DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
dir=$(mkdir -p "$2" && cd "$2" && pwd)
conf="$dir/slurm.conf"

print_env() { echo "export SLURM_CONF=$conf"; }

write_config() {
  local cpus mem_mb user
  cpus=$(nproc)
  mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
  user=$(id -un)
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 0711 "$dir/munge"  # munged wants a private directory whose socket others can reach
  if [ ! -f "$dir/munge/munge.key" ]; then
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chmod 0600 "$dir/munge/munge.key"
  fi
  cat > "$conf" <<EOF
# Written by tools/slurm_local.sh: a one-node cluster on loopback.
ClusterName=adtbench-local
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmctldPort=$((6817 + (RANDOM % 200) * 2))
SlurmdPort=$((7217 + (RANDOM % 200) * 2))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=batch_sched_delay=0
DependencyParameters=kill_invalid_depend
MinJobAge=600
ReturnToService=2
MpiDefault=none
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local limit=$1 what=$2
  shift 2
  for _ in $(seq $((limit * 10))); do
    "$@" >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  echo "slurm_local: $what did not come up within ${limit} s (logs in $dir/log)" >&2
  return 1
}

case "$cmd" in
  up)
    write_config
    export SLURM_CONF=$conf
    munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/seed"
    wait_for 10 munged munge -n -S "$dir/munge/munge.socket"
    slurmctld -f "$conf"
    wait_for 20 slurmctld scontrol ping
    slurmd -f "$conf" -N localhost
    # The node must be idle before anything can be scheduled.
    wait_for 30 "the node" bash -c "sinfo -h -N -o %T | grep -qE '^(idle|mixed)'"
    echo "slurm_local: cluster up in $dir ($(sinfo -h -o '%D node, %c CPUs, partition %P'))"
    ;;
  down)
    export SLURM_CONF=$conf
    scancel --user="$(id -un)" 2>/dev/null || true
    for pidfile in slurmd.pid slurmctld.pid munge/munged.pid; do
      if [ -f "$dir/$pidfile" ]; then
        pid=$(cat "$dir/$pidfile")
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null || true
        rm -f "$dir/$pidfile"
      fi
    done
    echo "slurm_local: cluster in $dir stopped"
    ;;
  env) print_env ;;
  *) usage ;;
esac
