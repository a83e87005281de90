#!/usr/bin/env bash
# A single-node SLURM cluster on localhost for testing cluster execution for real
# (docs/pipeline.md). Needs root and the Debian packages slurm-wlm and munge (make deps-slurm).
# No systemd: munged, slurmctld and slurmd are started by hand with all state under one folder
# and stopped by the PIDs in their pid files (never by process name).
#   local_cluster.sh start <folder>   prints the SLURM_CONF to export
#   local_cluster.sh stop <folder>
set -euo pipefail
cmd=${1:-} B=${2:-}
if [ -z "$cmd" ] || [ -z "$B" ]; then echo "usage: $0 start|stop <state folder>" >&2; exit 2; fi
B=$(mkdir -p "$B" && cd "$B" && pwd)
conf=$B/slurm.conf sock=$B/munge/run/munge.socket.2

stop_pid() {  # SIGTERM, wait up to 10 s, then SIGKILL
  local f=$1 pid
  [ -f "$f" ] || return 0
  pid=$(cat "$f" 2>/dev/null || true)
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

case $cmd in
start)
  for exe in munged slurmctld slurmd srun; do
    command -v "$exe" > /dev/null || { echo "local_cluster: $exe not found (make deps-slurm)" >&2; exit 2; }
  done
  [ "$(id -u)" -eq 0 ] || { echo "local_cluster: must run as root (SlurmUser=root)" >&2; exit 2; }
  mkdir -p "$B/munge/etc" "$B/munge/run" "$B/munge/log" "$B/munge/lib" "$B/spool/ctld" "$B/spool/d" "$B/log" "$B/run"
  chmod 0700 "$B/munge/etc" "$B/munge/log" "$B/munge/lib"
  chmod 0755 "$B/munge/run" "$B/munge"   # munged wants execute permission for all on the socket path
  if [ ! -s "$B/munge/etc/munge.key" ]; then
    head -c 1024 /dev/urandom > "$B/munge/etc/munge.key"; chmod 0400 "$B/munge/etc/munge.key"
  fi
  munged --key-file="$B/munge/etc/munge.key" --socket="$sock" --pid-file="$B/munge/run/munged.pid" \
    --log-file="$B/munge/log/munged.log" --seed-file="$B/munge/lib/munge.seed" --force
  cat > "$conf" <<CONF
ClusterName=granbeamtest
SlurmctldHost=localhost
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$B/spool/ctld
SlurmdSpoolDir=$B/spool/d
SlurmctldPidFile=$B/run/slurmctld.pid
SlurmdPidFile=$B/run/slurmd.pid
SlurmctldLogFile=$B/log/slurmctld.log
SlurmdLogFile=$B/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
MinJobAge=4
KillWait=30
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$conf
  slurmctld -f "$conf" -i
  slurmd -f "$conf" -N localhost
  for _ in $(seq 100); do
    state=$(sinfo -h -o %T 2>/dev/null || true)
    [ "$state" = idle ] && { echo "SLURM_CONF=$conf"; exit 0; }
    sleep 0.2
  done
  echo "local_cluster: node did not come up (state '${state:-none}'); logs in $B/log" >&2
  exit 1 ;;
stop)
  stop_pid "$B/run/slurmd.pid"
  stop_pid "$B/run/slurmctld.pid"
  stop_pid "$B/munge/run/munged.pid" ;;
*) echo "usage: $0 start|stop <state folder>" >&2; exit 2 ;;
esac
