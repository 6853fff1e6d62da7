#!/usr/bin/env bash
# One shard of a `certnav bench` sweep: task K of an array job of N tasks runs
# `certnav bench --shard K/N --out DIR/shard-K`. Submitted by bench/slurm/submit.sh, which copied the
# program into DIR/program/ first; arguments DIR N [BENCH_OPTION...].
#
# --requeue: a task that is requeued (by `scontrol requeue`, a node failure or preemption) starts this
# script again, and `certnav bench` resumes DIR/shard-K/runs.jsonl: the runs recorded before the kill are
# kept, the ones in flight start afresh, none is recorded twice. --open-mode=append keeps each attempt's
# lines in the same log.
#SBATCH --job-name=certnav-shard
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
dir="${1:?usage: shard.sbatch DIR N [BENCH_OPTION...]}"
shards="${2:?usage: shard.sbatch DIR N [BENCH_OPTION...]}"
shift 2
: "${SLURM_ARRAY_TASK_ID:?shard.sbatch runs as a task of an array job (sbatch --array=1-N)}"
program="$dir/program"
# The copy's libraries before the binary's RUNPATH (which names the build tree it was linked in), and its
# scenes whatever CERTNAV_SCENES the submitting shell exported.
export LD_LIBRARY_PATH="$program/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export CERTNAV_SCENES="$program/scenes"
echo "shard $SLURM_ARRAY_TASK_ID/$shards: job ${SLURM_ARRAY_JOB_ID}_$SLURM_ARRAY_TASK_ID on $(hostname)," \
  "attempt $((${SLURM_RESTART_COUNT:-0} + 1)), $(date -u +%Y-%m-%dT%H:%M:%SZ)"
exec "$program/certnav" bench --shard "$SLURM_ARRAY_TASK_ID/$shards" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$dir/shard-$SLURM_ARRAY_TASK_ID" "$@"
