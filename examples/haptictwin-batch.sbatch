#!/bin/bash
# examples/haptictwin-batch.sbatch: each task of a Slurm job array runs one shard of a manifest.
#   sbatch [--array=0-K] [--cpus-per-task=C] examples/haptictwin-batch.sbatch \
#          MANIFEST REPORT_DIR [haptictwin-batch options...]
# Task i of K+1 runs `haptictwin-batch --manifest MANIFEST --shard i/K+1` on C threads and
# writes REPORT_DIR/shard-i.json; merge them with --merge-reports REPORT_DIR (docs/batch.md).
# Relative paths are relative to the directory sbatch ran in. Environment (--export=ALL,...):
#   HAPTICTWIN_BIN     the directory of haptictwin-batch (default: build/bin)
#   HAPTICTWIN_SHARDS  the shard count, to re-run some tasks of an array (default: its tasks),
#                      e.g. task 2 of 4: sbatch --array=2 --export=ALL,HAPTICTWIN_SHARDS=4 ...
# Exit status: haptictwin-batch's (0 all jobs ok, 1 a job failed, 2 bad input), 2 for bad usage.
#SBATCH --job-name=haptictwin-batch
#SBATCH --cpus-per-task=1
set -euo pipefail

fail() {
  echo "haptictwin-batch.sbatch: $*" >&2
  exit 2
}

[ $# -ge 2 ] || fail "usage: sbatch [--array=0-K] [--cpus-per-task=C]" \
  "examples/haptictwin-batch.sbatch MANIFEST REPORT_DIR [haptictwin-batch options...]"
manifest=$1
reports=$2
shift 2

task=${SLURM_ARRAY_TASK_ID:-0} # not an array: the whole manifest, as shard 0/1
if [ -n "${HAPTICTWIN_SHARDS:-}" ]; then
  shards=$HAPTICTWIN_SHARDS
elif [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  # Shard i/N must be task i of the tasks 0..N-1; another array (1-4, 0,2) needs the count.
  shards=$SLURM_ARRAY_TASK_COUNT
  first=$SLURM_ARRAY_TASK_MIN last=$SLURM_ARRAY_TASK_MAX
  if [ "$first" != 0 ] || [ "$last" != $((shards - 1)) ]; then
    fail "the array's tasks are $first-$last, not 0-$((shards - 1)): submit --array=0-K," \
      "or set the shard count: --export=ALL,HAPTICTWIN_SHARDS=N"
  fi
else
  shards=1
fi

batch=${HAPTICTWIN_BIN:-build/bin}/haptictwin-batch
[ -x "$batch" ] || fail "$batch: not found or not executable: run sbatch in the directory that" \
  "holds build/bin, or set HAPTICTWIN_BIN to the directory of haptictwin-batch"

run=()
if [ -n "${SLURM_JOB_ID:-}" ] && command -v srun >/dev/null; then
  # A job step: Slurm accounts for it and signals it. Slurm 22.05's srun no longer takes
  # --cpus-per-task from the allocation, so it is passed on.
  run=(srun --ntasks=1 --cpus-per-task="${SLURM_CPUS_PER_TASK:-1}")
fi
# ${run[@]+...}: bash before 4.4 (RHEL 7) calls an empty array unbound under set -u.
exec ${run[@]+"${run[@]}"} "$batch" --manifest "$manifest" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$task/$shards" --report "$reports/shard-$task.json" "$@"
