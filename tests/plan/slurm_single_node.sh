#!/usr/bin/env bash
# Starts a single-node Slurm (munged, slurmctld, slurmd, all in DIR, on ports of its own) and runs
# examples/scale-out/plan_slurm.sh on it, waiting for the merge job; stops every daemon it started
# on exit. Used by PlanCli.SlurmJobArrayScriptOnASingleNodeSlurm (plan_cli_test.cpp).
#
#   slurm_single_node.sh DIR SCRIPT N OUT DESIGN OBJECTS_LIST [plan flags...]
#
# Exit 0: DIR/OUT/merged/summary.json was written. Exit 77: cannot run here (the reason on stdout).
set -uo pipefail
dir=$1 script=$2
shift 2
skip() {
  echo "SKIP: $*"
  exit 77
}
for tool in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$tool" > /dev/null 2>&1 || skip "$tool not installed (Debian: slurm-wlm and munge)"
done
# munged and a single-node Slurm whose SlurmUser is the caller need root here (no systemd, no slurm user).
[[ $(id -u) -eq 0 ]] || skip "a single-node Slurm started by the test needs root (munged, SlurmUser)"

# The daemons' Unix sockets (munged's, slurmstepd's in the spool) must fit in 108 bytes, which a
# build tree's path need not: they live in a short folder of their own under /tmp.
run=$(mktemp -d /tmp/tfslurm.XXXXXX) || skip "cannot create a folder under /tmp"
mkdir -p "$run/munge" "$dir/state" "$run/spool"
chmod 700 "$run/munge"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null; done
  for pid in "${pids[@]}"; do wait "$pid" 2> /dev/null; done
  cp "$run/munge/munged.log" "$dir/" 2> /dev/null
  rm -rf "$run"
}
trap cleanup EXIT
head -c 1024 /dev/urandom > "$run/munge/munge.key"
chmod 600 "$run/munge/munge.key"
munged -F -f --socket="$run/munge/socket" --key-file="$run/munge/munge.key" --log-file="$run/munge/munged.log" \
  --pid-file="$run/munge/munged.pid" --seed-file="$run/munge/munged.seed" > "$dir/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -S $run/munge/socket ]] && break; sleep 0.1; done
[[ -S $run/munge/socket ]] || skip "munged did not start: $(tail -n 3 "$run/munge/munged.log" 2> /dev/null)"

host=$(hostname -s)
port=$((20000 + $$ % 20000))
cat > "$dir/slurm.conf" << CONF
ClusterName=tipforge
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$run/munge/socket
CredType=cred/munge
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$run/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
# A failed shard makes the merge's afterok dependency impossible: cancel it instead of waiting.
SchedulerParameters=kill_invalid_depend
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=tipforge Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -D -i > "$dir/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D > "$dir/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  [[ $(sinfo -h -o %T 2> /dev/null) == idle* ]] && break
  sleep 0.2
done
[[ $(sinfo -h -o %T 2> /dev/null) == idle* ]] ||
  skip "the node did not come up: $(tail -n 3 "$dir/slurmctld.log" "$dir/slurmd.log" 2> /dev/null | tr '\n' ' ')"

cd "$dir" || exit 1
ids=$("$script" "$@") || {
  echo "plan_slurm.sh failed: $ids"
  exit 1
}
echo "jobs: $ids"
merge=${ids##* }
# Wait for the merge job to leave the queue (at most 5 minutes; a job Slurm cannot launch is
# requeued for ever, so the deadline is what ends that case).
deadline=$((SECONDS + 300))
while ((SECONDS < deadline)); do
  state=$(squeue -h -j "$merge" -o %T 2> /dev/null)
  [[ -z $state ]] && break
  sleep 0.2
done
out=$2
[[ -f $out/merged/summary.json ]] || {
  echo "no merged summary; logs:"
  tail -n 20 tipforge-*.log slurmctld.log slurmd.log 2> /dev/null
  exit 1
}
echo "merged: $out/merged/summary.json"
exit 0
