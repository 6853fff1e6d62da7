#!/usr/bin/env bash
# Joins the N shards of a sweep submitted by bench/slurm/submit.sh: `certnav bench --merge DIR/shard-1
# ... --merge DIR/shard-N --out DIR/merged` (runs.jsonl, tables.md, tables.csv, ompl/). Submitted with
# --dependency=afterok on the array job, so it runs once every shard has ended with exit code 0.
# Arguments: DIR N. Also runs by hand, outside Slurm (`bash bench/slurm/merge.sbatch DIR N`): a shard
# whose sweep found a violation, a crash or a failed check exits 1 with its records complete, and the
# merge job then never starts (squeue: DependencyNeverSatisfied).
#SBATCH --job-name=certnav-merge
set -euo pipefail
dir="${1:?usage: merge.sbatch DIR N}"
shards="${2:?usage: merge.sbatch DIR N}"
program="$dir/program"
export LD_LIBRARY_PATH="$program/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export CERTNAV_SCENES="$program/scenes"
merge=()
for ((k = 1; k <= shards; ++k)); do merge+=(--merge "$dir/shard-$k"); done
exec "$program/certnav" bench "${merge[@]}" --out "$dir/merged"
