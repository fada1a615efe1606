#!/usr/bin/env bash
# A single-node Slurm cluster for the tests, in one folder, without systemd or cgroups (Debian's
# slurmctld, slurmd and munge, as root):
#   slurm_cluster.sh start DIR [PORT_BASE]   starts munged, slurmctld and slurmd; prints SLURM_CONF=...
#   slurm_cluster.sh stop DIR                cancels every job, shuts the cluster down, stops munged
#   slurm_cluster.sh kill-slurmd DIR         kills slurmd with -9 (a node that dies mid-job)
#   slurm_cluster.sh start-slurmd DIR        starts it again
#   slurm_cluster.sh restart-slurmctld DIR [DOWN_S]   stops the controller (SIGTERM: it saves its
#                                            state, as for an upgrade) and starts it again after
#                                            DOWN_S seconds (3); its jobs run on meanwhile
# DIR must be short (socket paths stay under 108 characters). Ports PORT_BASE (slurmctld) and
# PORT_BASE + 1 (slurmd); default 16817.
set -euo pipefail
cmd=$1 dir=$2 base=${3:-16817}
host=$(hostname -s)
conf=$dir/slurm.conf
export SLURM_CONF=$conf

wait_for() {  # seconds command...
  local t=$1; shift
  for _ in $(seq $((t * 10))); do "$@" > /dev/null 2>&1 && return 0; sleep 0.1; done
  return 1
}

start_slurmctld() {
  slurmctld -D -f "$conf" >> "$dir/slurmctld.out" 2>&1 &
  echo $! > "$dir/slurmctld.pid"
}

start_slurmd() {
  slurmd -D -f "$conf" > "$dir/slurmd.out" 2>&1 &
  echo $! > "$dir/slurmd.pid"
}

case "$cmd" in
  start)
    mkdir -p "$dir"/{state,spool,log,munge}
    chmod 755 "$dir"
    mungekey --create --keyfile="$dir/munge/key" --force > /dev/null 2>&1
    chmod 400 "$dir/munge/key"
    munged -F --key-file="$dir/munge/key" --socket="$dir/munge/sock" --pid-file="$dir/munge/pid" \
      --log-file="$dir/munge/log" --seed-file="$dir/munge/seed" --force > /dev/null 2>&1 &
    echo $! > "$dir/munged.pid"
    wait_for 10 munge -n -S "$dir/munge/sock" || { echo "munged did not start: $(cat "$dir/munge/log" 2>/dev/null)" >&2; exit 1; }
    node=$(slurmd -C | head -1 | sed -e "s/NodeName=[^ ]*/NodeName=$host NodeAddr=127.0.0.1/" -e 's/RealMemory=[0-9]*/RealMemory=1000/')
    cat > "$conf" <<EOF
ClusterName=phenorig-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pidfile
SlurmdPidFile=$dir/slurmd.pidfile
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=600
KillWait=2
SlurmdTimeout=30
$node
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    start_slurmctld
    start_slurmd
    wait_for 30 sh -c "sinfo -h -n $host -o %T | grep -q idle" || {
      echo "the node did not come up: $(sinfo -h -o '%N %T' 2>&1) $(tail -3 "$dir/log/slurmctld.log" 2>/dev/null)" >&2
      exit 1
    }
    echo "SLURM_CONF=$conf"
    ;;
  stop)
    [ -f "$conf" ] || exit 0
    scancel --full --user=root > /dev/null 2>&1 || true
    wait_for 15 sh -c '[ -z "$(squeue -h 2>/dev/null)" ]' || true
    scontrol shutdown > /dev/null 2>&1 || true
    for p in slurmd slurmctld munged; do
      pid=$(cat "$dir/$p.pid" 2> /dev/null || true)
      [ -n "$pid" ] || continue
      # A slurmd that lost its controller ignores SIGTERM.
      wait_for 5 sh -c "! kill -0 $pid" || kill -9 "$pid" 2> /dev/null || true
      [ "$p" = munged ] && kill "$pid" 2> /dev/null || true
    done
    ;;
  kill-slurmd)
    kill -9 "$(cat "$dir/slurmd.pid")" 2> /dev/null || true
    ;;
  start-slurmd)
    start_slurmd
    ;;
  restart-slurmctld)
    pid=$(cat "$dir/slurmctld.pid")
    kill "$pid" 2> /dev/null || true
    wait_for 20 sh -c "! kill -0 $pid" || kill -9 "$pid" 2> /dev/null || true
    sleep "${3:-3}"
    start_slurmctld
    wait_for 30 scontrol ping || { echo "slurmctld did not come back: $(tail -3 "$dir/log/slurmctld.log")" >&2; exit 1; }
    ;;
  *)
    echo "usage: $0 start|stop|kill-slurmd|start-slurmd|restart-slurmctld DIR [PORT_BASE|DOWN_S]" >&2
    exit 2
    ;;
esac
