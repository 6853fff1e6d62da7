#!/usr/bin/env bash
# bench/slurm/ on a real Slurm: Debian's munged, slurmctld and slurmd, started here as root for one node
# on localhost in a temporary directory (bench/slurm/local-slurm.sh: its own munge key, state, spool, logs
# and free ports) and stopped on exit whatever happens. A small sweep (Scene 1, 2 and 3 robots, 8 seeds,
# hybrid: 16 runs) is submitted by bench/slurm/submit.sh as 4 shards and a merge job; shard 1 is
# requeued (`scontrol requeue`) once it has recorded a run, so its second attempt must resume its
# runs.jsonl. The merged records must be those of the same sweep in one `certnav bench` process, run by
# run, timing fields aside (bench/slurm/compare_sweeps.py): nothing lost, nothing repeated.
# The program submitted is a copy of the build's, deleted as soon as the jobs are queued: the jobs must
# run submit.sh's own copy (which is what keeps a rebuild during a sweep from reaching them).
# Exit 77 (ctest's SKIP_RETURN_CODE) when the daemons cannot be started here: not root, the packages
# missing (bash scripts/install-deps.sh), munged or slurmctld/slurmd not coming up (a port taken).
# Usage: bash tests/slurm/slurm_sweep_test.sh CERTNAV_BINARY SOURCE_DIR
set -euo pipefail
certnav="${1:?usage: slurm_sweep_test.sh CERTNAV_BINARY SOURCE_DIR}"
source_dir="${2:?usage: slurm_sweep_test.sh CERTNAV_BINARY SOURCE_DIR}"
# shellcheck source=../../bench/slurm/local-slurm.sh
. "$source_dir/bench/slurm/local-slurm.sh"

fail() {
  echo "FAILED: $*" >&2
  exit 1
}

work="$(mktemp -d "${TMPDIR:-/tmp}/certnav-slurm.XXXXXX")"
chmod 755 "$work"  # munged wants every directory above its socket searchable by all
cleanup() {
  local status=$?
  set +e
  if [ "$status" -ne 0 ] && [ "$status" -ne 77 ]; then
    for log in "$work"/slurm/*.out "$work"/slurm/*.log "$work"/sweep/logs/*.log; do
      [ -f "$log" ] && { echo "--- $log (last 25 lines)" >&2; tail -n 25 "$log" >&2; }
    done
  fi
  local_slurm_stop
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 143' TERM  # (so that the cleanup runs when ctest's timeout or a user stops the test)
trap 'exit 130' INT

if ! local_slurm_start "$work/slurm"; then
  echo "SKIPPED: the Slurm sweep test needs munged, slurmctld and slurmd started here (above)" >&2
  exit 77
fi
mkdir "$work/tmp"  # TMPDIR of the jobs and of the one-process sweep: the program copies `certnav bench` makes

records() { if [ -f "$1" ]; then grep -c . "$1" || true; else echo 0; fi; }
sweep=(--scene scene1 --robots 2 --robots 3 --method hybrid --seeds 8)

# The build's binary and its certnav libraries, copied aside and submitted from there.
mkdir "$work/build-copy"
cp "$certnav" "$work/build-copy/certnav"
ldd "$certnav" | awk '$1 ~ /^libcertnav_/ && $2 == "=>" { print $1, $3 }' | while read -r name path; do
  cp -L "$path" "$work/build-copy/$name"
done
t0=$(date +%s.%N)
env "$LOCAL_SLURM_MARKER" TMPDIR="$work/tmp" LD_LIBRARY_PATH="$work/build-copy" \
  bash "$source_dir/bench/slurm/submit.sh" --out "$work/sweep" --shards 4 --binary "$work/build-copy/certnav" \
  -- "${sweep[@]}" > /dev/null
rm -rf "$work/build-copy"
ARRAY_JOB="" MERGE_JOB=""
# shellcheck source=/dev/null
. "$work/sweep/jobs.env"
[ -n "$ARRAY_JOB" ] && [ -n "$MERGE_JOB" ] || fail "submit.sh wrote no job ids"
if LD_LIBRARY_PATH="$work/sweep/program/lib" ldd "$work/sweep/program/certnav" | grep libcertnav_ |
  grep -v -- "=> $work/sweep/program/lib/"; then
  fail "the submitted copy loads certnav libraries from outside $work/sweep/program/lib (above)"
fi

# Requeue shard 1 in the middle of its sweep: as soon as it has recorded the first of its 4 runs.
target="${ARRAY_JOB}_1"
for _ in $(seq 1 1200); do  # at most 60 s
  [ "$(records "$work/sweep/shard-1/runs.jsonl")" -ge 1 ] && break
  sleep 0.05
done
[ "$(records "$work/sweep/shard-1/runs.jsonl")" -ge 1 ] || fail "shard 1 recorded no run in 60 s"
scontrol requeue "$target" || fail "scontrol requeue $target refused"
echo "slurm: requeued $target with $(records "$work/sweep/shard-1/runs.jsonl") of its runs recorded" >&2
# slurmctld holds a requeued job back for two minutes (its BeginTime, against requeue loops); let it go
# as soon as it is pending again.
for _ in $(seq 1 300); do
  [ "$(local_slurm_field "$target" JobState)" = "PENDING" ] && break
  sleep 0.1
done
[ "$(local_slurm_field "$target" JobState)" = "PENDING" ] ||
  fail "$target is $(local_slurm_field "$target" JobState) after the requeue, not PENDING"
scontrol update JobId="$target" StartTime=now

local_slurm_wait "$MERGE_JOB" 180 || fail "the merge job did not complete"
t1=$(date +%s.%N)
for k in 1 2 3 4; do
  [ "$(local_slurm_field "${ARRAY_JOB}_$k" JobState)" = "COMPLETED" ] ||
    fail "shard $k ended $(local_slurm_field "${ARRAY_JOB}_$k" JobState)"
done
[ "$(local_slurm_field "$target" Restarts)" = "1" ] ||
  fail "$target restarted $(local_slurm_field "$target" Restarts) times, not once"
# Shard 1's second attempt resumed what its first had recorded, and the first was killed mid-sweep.
log="$work/sweep/logs/shard-1.log"
[ "$(grep -c '^shard 1/4: .* attempt [12],' "$log")" -eq 2 ] || fail "shard 1's log does not show two attempts"
resumed="$(grep -o '[0-9]* runs in the sweep, [0-9]* already done' "$log" | sed -n 2p)"
read -r total _ _ _ _ already _ <<< "$resumed"
[ -n "$already" ] && [ "$already" -ge 1 ] && [ "$already" -lt "$total" ] ||
  fail "shard 1's second attempt began with '$resumed': not a requeue mid-sweep"
echo "slurm: shard 1's second attempt resumed with $already of its $total runs already recorded" >&2
# The requeue killed shard 1's `certnav bench` before it could remove its copy of the program; its second
# attempt removed it (an orphan, its owner dead), and every other shard its own.
leftover="$(find "$work/tmp" -maxdepth 1 -name 'certnav-program-*')"
[ -z "$leftover" ] || fail "copies of the program left behind: $leftover"

# The same sweep in one process.
TMPDIR="$work/tmp" "$certnav" -q bench "${sweep[@]}" --jobs 2 --out "$work/whole" > /dev/null ||
  fail "the one-process sweep failed"
t2=$(date +%s.%N)
python3 "$source_dir/bench/slurm/compare_sweeps.py" "$work/sweep/merged" "$work/whole" "$work"/sweep/shard-{1,2,3,4} ||
  fail "the merged sweep differs from the one-process sweep (above)"
[ "$(records "$work/whole/runs.jsonl")" -eq 16 ] || fail "the one-process sweep has $(records "$work/whole/runs.jsonl") runs, not 16"
! grep -q '"solved":false' "$work/whole/runs.jsonl" || fail "a run of the sweep was not solved"
awk -v t0="$t0" -v t1="$t1" -v t2="$t2" 'BEGIN {
  printf "slurm: passed; the Slurm sweep took %.1f s (with the requeue), the one-process sweep %.1f s\n", t1 - t0, t2 - t1 }' >&2
