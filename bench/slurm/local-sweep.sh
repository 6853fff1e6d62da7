#!/usr/bin/env bash
# One sweep run two ways on this machine, for docs/benchmarks.md: as N shards under a one-node Slurm
# (bench/slurm/local-slurm.sh: one task per CPU, each task `--jobs 1`), submitted by submit.sh and merged
# by its merge job, and as one `certnav bench --jobs $(nproc)` process; the wall time of each (Slurm's
# from the submission to the merge job's end), each shard's from Slurm's start and end times, and
# compare_sweeps.py on the two results. Needs root (it starts the daemons; they are stopped on exit).
# Usage: bash bench/slurm/local-sweep.sh WORK [--shards N] [-- BENCH_OPTION...]   (BUILD=build)
#   writes WORK/slurm-sweep/ (the sharded sweep), WORK/one-process/, WORK/measure.txt
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${BUILD:-$repo/build}"
certnav="$build/cli/certnav"
work="${1:?usage: local-sweep.sh WORK [--shards N] [-- BENCH_OPTION...]}"
shift
shards=4
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="${2:?--shards needs a number}"; shift 2 ;;
    --) shift; break ;;
    *) echo "local-sweep.sh: unknown option $1 (bench options go after --)" >&2; exit 2 ;;
  esac
done
[ ! -e "$work/slurm-sweep" ] && [ ! -e "$work/one-process" ] ||
  { echo "local-sweep.sh: $work already holds a measurement" >&2; exit 2; }
mkdir -p "$work"
work="$(cd "$work" && pwd)"
chmod 755 "$work"  # (munged: every directory above its socket searchable by all)
# shellcheck source=local-slurm.sh
. "$here/local-slurm.sh"
trap local_slurm_stop EXIT
trap 'exit 143' TERM
trap 'exit 130' INT
local_slurm_start "$work/slurm"

now() { date +%s.%N; }
load() { cut -d' ' -f1-3 /proc/loadavg; }
load0="$(load)"
t0="$(now)"
env "$LOCAL_SLURM_MARKER" bash "$here/submit.sh" --out "$work/slurm-sweep" --shards "$shards" --binary "$certnav" \
  -- "$@" > /dev/null
# shellcheck source=/dev/null
. "$work/slurm-sweep/jobs.env"
local_slurm_wait "$MERGE_JOB" 86400
t1="$(now)"
load1="$(load)"
shard_times=()
for ((k = 1; k <= shards; ++k)); do
  start="$(local_slurm_field "${ARRAY_JOB}_$k" StartTime)" end="$(local_slurm_field "${ARRAY_JOB}_$k" EndTime)"
  if [ -n "$start" ] && [ -n "$end" ]; then
    shard_times+=("$(($(date -d "$end" +%s) - $(date -d "$start" +%s)))")
  else
    shard_times+=("?")
  fi
done
"$certnav" -q bench "$@" --jobs "$(nproc)" --out "$work/one-process" > /dev/null
t2="$(now)"
load2="$(load)"
compared="$(python3 "$here/compare_sweeps.py" "$work/slurm-sweep/merged" "$work/one-process" \
  "$work"/slurm-sweep/shard-* 2>&1)" || compared="DIFFERENT: $compared"
{
  echo "sweep: certnav bench $*"
  echo "commit: $(git -C "$repo" rev-parse --short HEAD), $(date -u +%Y-%m-%d), $(nproc) CPUs"
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v n="$shards" -v j="$(nproc)" 'BEGIN {
    printf "slurm, %d shards: %.0f s wall (submission to the merge job'"'"'s end)\n", n, b - a
    printf "one process, --jobs %d: %.0f s wall\n", j, c - b }'
  echo "shards (Slurm's start to end, s): ${shard_times[*]}"
  # What the runs themselves took (each record's wall_time_s + verification_time_s), summed: against
  # the wall time and the CPUs it tells how well the runs were packed, whatever else loads the machine.
  python3 - "$work" << 'PY'
import json, sys
from pathlib import Path
work = Path(sys.argv[1])
def busy(d):
    return sum(r["wall_time_s"] + r["verification_time_s"]
               for r in map(json.loads, (d / "runs.jsonl").read_text().split("\n")[:-1]))
shards = sorted((work / "slurm-sweep").glob("shard-*"), key=lambda d: int(d.name.split("-")[1]))
print("runs' own time per shard (s):", " ".join(f"{busy(d):.0f}" for d in shards))
print(f"runs' own time in all (s): slurm {sum(busy(d) for d in shards):.0f}, one process {busy(work / 'one-process'):.0f}")
PY
  echo "load average (1, 5, 15 min) at the start, between, at the end: $load0 / $load1 / $load2"
  echo "compared: $compared"
} | tee "$work/measure.txt"
