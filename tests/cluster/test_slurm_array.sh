#!/usr/bin/env bash
# A sweep on a real Slurm: a single-node cluster (slurmctld, slurmd and munge from Debian's
# packages, installed when missing) started here in a temporary folder, inside a private
# network namespace that has only loopback; the sweep submitted as a job array of 3 shards
# with examples/cluster/sweep_array.sbatch; one task requeued while it runs (a preemption:
# Slurm's SIGTERM, then the task starts again and --resume goes on from its progress file);
# the shards merged and compared, byte for byte, with the same sweep run on one machine.
# Every daemon it started is stopped and its files removed at the end. Needs root.
#   bash tests/cluster/test_slurm_array.sh
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="${VESSEL_SIM_BIN:-$repo/target/release/vessel-sim}"
tasks=3

if [ "$(id -u)" -ne 0 ]; then
  echo "test_slurm_array: needs root (the daemons, unshare -n)" >&2
  exit 1
fi
# Inside a network namespace of its own: the daemons' TCP stays on this loopback.
if [ -z "${VESSEL_SIM_SLURM_NETNS:-}" ]; then
  export VESSEL_SIM_SLURM_NETNS=1
  exec bash "$repo/tests/netns.sh" bash "$0" "$@"
fi
# getaddrinfo (AI_ADDRCONFIG, as Slurm calls it) finds no IPv4 address where 127.0.0.1 is the
# only one: a second loopback address, on lo too, makes it resolve 127.0.0.1.
ip addr add 127.0.0.2/8 dev lo
[ -x "$bin" ] || { echo "test_slurm_array: no $bin (cargo build --release)" >&2; exit 1; }
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
  || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    slurmctld slurmd slurm-client munge >/dev/null
fi

started=$SECONDS
work="$(mktemp -d /tmp/vessel_sim_slurm.XXXXXX)"
chmod 0755 "$work"
# Every process started here carries this in its environment (the daemons, the job steps
# they start, the jobs): the cleanup ends those and no other.
export VESSEL_SIM_SLURM_TEST="$work"
export SLURM_CONF="$work/slurm.conf"
ours() {
  local p
  for p in /proc/[0-9]*; do
    [ "${p#/proc/}" = "$$" ] && continue
    if grep -qzx "VESSEL_SIM_SLURM_TEST=$work" "$p/environ" 2>/dev/null; then
      echo "${p#/proc/}"
    fi
  done
}
cleanup() {
  local rc=$?
  scancel --quiet --user=root 2>/dev/null || true
  local pids
  pids="$(ours)"
  [ -n "$pids" ] && kill $pids 2>/dev/null || true
  for _ in $(seq 50); do
    pids="$(ours)"
    [ -z "$pids" ] && break
    sleep 0.1
  done
  [ -n "$pids" ] && kill -9 $pids 2>/dev/null || true
  if [ "$rc" -ne 0 ]; then
    for f in "$work"/log/* "$work"/out/*.out; do
      [ -f "$f" ] && { echo "--- $f"; tail -n 30 "$f"; } >&2
    done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
mkdir -p "$work"/{munge,state,spool,log,out}

# munge: a key of our own, its socket in the folder.
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 0400 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" \
  --seed-file="$work/munge/munged.seed"

host="$(hostname -s)"
cpus=2
cat >"$SLURM_CONF" <<EOF
# One node on loopback, no cgroups, everything under $work.
ClusterName=vesselsim
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ReturnToService=2
JobRequeue=1
KillWait=10
MinJobAge=600
SchedulerParameters=sched_interval=1
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -c >"$work/log/slurmctld.out" 2>&1 &
slurmd -D >"$work/log/slurmd.out" 2>&1 &
deadline=$((SECONDS + 60))
state=
while [ $SECONDS -lt $deadline ]; do
  state="$(sinfo -h -o %t 2>/dev/null || true)"
  [ "$state" = idle ] && break
  kill -0 %1 2>/dev/null || { echo "test_slurm_array: slurmctld ended" >&2; exit 1; }
  kill -0 %2 2>/dev/null || { echo "test_slurm_array: slurmd ended" >&2; exit 1; }
  sleep 0.2
done
[ "$state" = idle ] || { echo "test_slurm_array: the node is not idle: '$state'" >&2; exit 1; }
echo "test_slurm_array: Slurm up in $((SECONDS - started)) s ($(sinfo -V))"

# The example sweep, smaller: 3 sea states x 4 directions x 3 seeds, 36 runs of 60 s.
sweep="$work/sweep.yaml"
sed -e 's/^seeds: 20 .*/seeds: 3/' \
  "$repo/examples/sweeps/otter_thruster_failure.yaml" >"$sweep"
grep -q '^seeds: 3$' "$sweep"
runs=36

# The job array: task I is --shard I/3 (examples/cluster/sweep_array.sbatch).
out="$work/out"
job="$(cd "$work/out" && sbatch --parsable --array=1-$tasks --cpus-per-task=1 \
  --output="$out/slurm-%A_%a.out" \
  --export=ALL,SWEEP="$sweep",OUT="$out",VESSEL_SIM="$bin" \
  "$repo/examples/cluster/sweep_array.sbatch")"
echo "test_slurm_array: job array $job submitted"

# Task 2 requeued while it runs, with part of its runs done: a preemption.
rows() { [ -f "$1" ] && echo $(($(wc -l <"$1") - 2)) || echo 0; }
progress="$out/progress-2-of-$tasks.csv"
for _ in $(seq 1200); do
  [ "$(rows "$progress")" -ge 2 ] && break
  sleep 0.05
done
before="$(rows "$progress")"
[ "$before" -ge 2 ] || { echo "test_slurm_array: task 2 wrote no rows" >&2; exit 1; }
scontrol requeue "${job}_2"
echo "test_slurm_array: task ${job}_2 requeued with $before of its 12 runs done"

# Every task to its end (a requeued job may wait for its begin time: released at once).
for _ in $(seq 1800); do
  left="$(squeue -h -j "$job" -o '%i %T %r' 2>/dev/null || true)"
  [ -z "$left" ] && break
  if echo "$left" | grep -q BeginTime; then
    scontrol update jobid="${job}_2" StartTime=now 2>/dev/null || true
  fi
  sleep 0.1
done
[ -z "$left" ] || { echo "test_slurm_array: the tasks did not end: $left" >&2; exit 1; }
for i in $(seq $tasks); do
  info="$(scontrol -o show job "${job}_$i")"
  echo "$info" | grep -q 'JobState=COMPLETED' \
    || { echo "test_slurm_array: task $i: $info" >&2; exit 1; }
  echo "$info" | grep -q 'ExitCode=0:0' \
    || { echo "test_slurm_array: task $i: $info" >&2; exit 1; }
done
log2="$(ls "$out"/slurm-*_2.out)"
grep -q 'stopped by SIGTERM' "$log2" \
  || { echo "test_slurm_array: task 2 was not stopped part-way" >&2; cat "$log2" >&2; exit 1; }
resumed="$(grep -o 'resuming: [0-9]* of the 12 runs done already' "$log2" | grep -o "[0-9]*" | head -1 || true)"
[ -n "$resumed" ] && [ "$resumed" -ge "$before" ] && [ "$resumed" -lt 12 ] \
  || { echo "test_slurm_array: task 2 did not resume part-way" >&2; cat "$log2" >&2; exit 1; }
grep -q 'start 2$' "$log2"
echo "test_slurm_array: task 2 stopped by SIGTERM, started again, resumed with $resumed of 12 runs done:"
grep -E '^task |stopped by|resuming|runs done in' "$log2" | sed 's/^/  | /' 
# Each run's row once in the requeued shard's progress.
[ "$(tail -n +3 "$progress" | cut -d, -f1 | sort -n | uniq | wc -l)" -eq 12 ]
[ "$(rows "$progress")" -eq 12 ]

# The shards merged: the one machine's summary, byte for byte, and every run's files too.
"$bin" sweep merge "$out"/summary-{1,2,3}-of-$tasks.csv --out "$work/merged.csv"
"$bin" sweep "$sweep" --out "$work/one" --quiet --jobs $cpus
cmp "$work/merged.csv" "$work/one/summary.csv"
[ "$(wc -l <"$work/merged.csv")" -eq $((runs + 1)) ]
for f in "$work"/one/run-*; do
  cmp "$f" "$out/$(basename "$f")"
done
echo "test_slurm_array: merged summary of $tasks shards = one machine's ($runs runs), run files identical"
echo "test_slurm_array: passed in $((SECONDS - started)) s"
