#!/bin/bash
# A vessel-sim sweep as a Slurm job array: task I of N runs `--shard I/N` (the runs with
# id % N == I - 1) and writes summary-I-of-N.csv; `vessel-sim sweep merge` of the N tables
# is the summary one machine would write, byte for byte. tests/cluster/test_slurm_array.sh
# submits this very file to a single-node Slurm it starts, requeues a task part-way and
# checks the merge against a one-machine run.
#
#   sbatch --array=1-8 --export=ALL,SWEEP=examples/sweeps/otter_thruster_failure.yaml,OUT=$PWD/failure-runs \
#       examples/cluster/sweep_array.sbatch
#   # when every task is done:
#   vessel-sim sweep merge failure-runs/summary-*-of-8.csv --out failure-runs/summary.csv
#
# On a real cluster: put vessel-sim on the PATH of the compute nodes (or VESSEL_SIM=path), OUT
# on a file system every node sees (the tasks' files do not collide: run-ID.* are the task's
# own ids, progress-I-of-N.csv and summary-I-of-N.csv its own shard's), and set the partition,
# time and memory of your site. One task uses --cpus-per-task threads.
#SBATCH --job-name=vessel-sim-sweep
# Task ids 1..N are the shards' numbers: give --array=1-N (not 0-based).
#SBATCH --array=1-4
#SBATCH --cpus-per-task=1
# Preempted or requeued (`scontrol requeue`, a node lost), a task starts again from the top:
# --resume goes on from its progress file, so only the runs not done run again. The log of
# every start goes on in one file.
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=vessel-sim-sweep-%A_%a.out
# Slurm's SIGTERM before the kill (preemption, scancel, the time limit) stops the sweep
# cleanly: no new run starts, the running ones are stopped, the rows done are kept.
set -euo pipefail
: "${SWEEP:?set SWEEP to the sweep file (sbatch --export=ALL,SWEEP=...)}"
OUT="${OUT:-vessel-sim-sweep-runs}"
echo "task ${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT} of job ${SLURM_ARRAY_JOB_ID} on $(hostname), start $((${SLURM_RESTART_COUNT:-0} + 1))"
# exec: the signals Slurm sends reach the sweep itself. --resume starts the shard when
# nothing of it is done yet.
exec "${VESSEL_SIM:-vessel-sim}" sweep "$SWEEP" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --resume "$OUT" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}"
