#!/usr/bin/env bash
# Submits a `certnav bench` sweep to Slurm: an array job of N shards (bench/slurm/shard.sbatch, task K
# runs `certnav bench --shard K/N --out DIR/shard-K`) and a merge job that starts when every shard has
# ended with exit code 0 (--dependency=afterok; bench/slurm/merge.sbatch writes DIR/merged/).
#
# Before submitting it copies the certnav binary, the certnav shared libraries it loads (ldd) and the
# bundled scenes into DIR/program/, and the jobs run only that copy: a task may start hours after the
# submission, or start again after a requeue, and a rebuild or `git checkout` in between must not reach
# it (what ProgramSnapshot in cli/child_process.cpp does for a sweep's children, done once for the whole
# array). DIR must be on a file system the compute nodes see.
#
# Usage: bash bench/slurm/submit.sh --out DIR [--shards N] [--cpus-per-task C] [--binary BIN] [-- BENCH_OPTION...]
#   BENCH_OPTION: certnav bench's sweep options (--scene, --robots, --method, --seeds, ...; none: the
#   paper's study); --shard, --out, --jobs and --merge are this script's. Each task runs C runs at a
#   time (--jobs C). Partition, account, time limit: sbatch's own SBATCH_PARTITION, SBATCH_ACCOUNT,
#   SBATCH_TIMELIMIT variables (they apply to both jobs).
# Submitting again to the same DIR resumes the sweep with the copy made the first time (the shards
# resume their runs.jsonl); remove DIR/program to take another build, which mixes two builds' records.
# Prints the two job ids; writes them to DIR/jobs.env (ARRAY_JOB=..., MERGE_JOB=...).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"

usage() {
  sed -n '/^# Usage:/,/^# Prints/p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

out="" shards=4 cpus=1 binary=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    --shards) shards="${2:?--shards needs a number}"; shift 2 ;;
    --cpus-per-task) cpus="${2:?--cpus-per-task needs a number}"; shift 2 ;;
    --binary) binary="${2:?--binary needs a path}"; shift 2 ;;
    --) shift; break ;;
    -h | --help) usage ;;
    *) echo "submit.sh: unknown option $1 (bench options go after --)" >&2; usage ;;
  esac
done
[ -n "$out" ] || { echo "submit.sh: --out DIR is required" >&2; usage; }
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards must be a positive integer, got $shards" >&2; exit 2; }
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --cpus-per-task must be a positive integer, got $cpus" >&2; exit 2; }
for arg in "$@"; do
  case "$arg" in
    --shard | --shard=* | --out | --out=* | --jobs | --jobs=* | --merge | --merge=*)
      echo "submit.sh: $arg is set by this script (--shards, --out, --cpus-per-task)" >&2
      exit 2
      ;;
  esac
done
command -v sbatch > /dev/null || { echo "submit.sh: sbatch not found (is this a Slurm submit host?)" >&2; exit 2; }

mkdir -p "$out"
out="$(cd "$out" && pwd)"  # the jobs may start in another working directory
program="$out/program"

if [ -d "$program" ]; then
  echo "submit.sh: $program exists: the sweep goes on with the program copied when it was first submitted" >&2
else
  if [ -z "$binary" ]; then
    if [ -x "$repo/build/cli/certnav" ]; then binary="$repo/build/cli/certnav"; else binary="$(command -v certnav || true)"; fi
  fi
  [ -n "$binary" ] && [ -x "$binary" ] || { echo "submit.sh: no certnav binary (give --binary BIN)" >&2; exit 2; }
  # The scenes the binary would read: $CERTNAV_SCENES, an installed binary's PREFIX/share/certnav/scenes,
  # else this repository's (a build tree's binary reads its source tree's) — cli/common.cpp's scenes_dir().
  scenes="${CERTNAV_SCENES:-}"
  if [ -z "$scenes" ]; then
    installed="$(dirname "$(readlink -f "$binary")")/../share/certnav/scenes"
    if [ -d "$installed" ]; then scenes="$installed"; else scenes="$repo/scenes"; fi
  fi
  staging="$out/.program.$$"
  mkdir "$staging"
  trap 'rm -rf "$staging"' EXIT  # a half-made copy is never taken for the program
  mkdir -p "$staging/lib"
  cp "$(readlink -f "$binary")" "$staging/certnav"
  # Every certnav library the loader resolves for the binary, under the name it asks for (its soname).
  libraries=0
  while read -r name arrow path _; do
    [ "$arrow" = "=>" ] || continue
    case "$name" in libcertnav_*) ;; *) continue ;; esac
    [ -f "$path" ] || { echo "submit.sh: $binary needs $name, which the loader does not find" >&2; exit 2; }
    cp "$(readlink -f "$path")" "$staging/lib/$name"
    libraries=$((libraries + 1))
  done < <(ldd "$binary")
  cp -r "$(readlink -f "$scenes")" "$staging/scenes"
  # The copy must load nothing of the build tree: with LD_LIBRARY_PATH naming the copy's lib/ (searched
  # before the binary's RUNPATH) every certnav library resolves inside it.
  if LD_LIBRARY_PATH="$staging/lib" ldd "$staging/certnav" | grep 'libcertnav_' | grep -v -- "=> $staging/lib/"; then
    echo "submit.sh: the copy in $staging still loads a library from elsewhere (above)" >&2
    exit 2
  fi
  {
    echo "binary: $(readlink -f "$binary")"
    echo "version: $(LD_LIBRARY_PATH="$staging/lib" "$staging/certnav" --version)"
    echo "libraries: $libraries"
    echo "scenes: $(readlink -f "$scenes")"
    echo "copied: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  } > "$staging/SOURCE"
  mv "$staging" "$program"
  trap - EXIT
  echo "submit.sh: copied $binary, $libraries certnav libraries and the scenes into $program" >&2
fi

mkdir -p "$out/logs"
# (--parsable prints "jobid" or "jobid;cluster")
array_job="$(sbatch --parsable --array="1-$shards" --cpus-per-task="$cpus" --output="$out/logs/shard-%a.log" \
  "$here/shard.sbatch" "$out" "$shards" "$@")"
array_job="${array_job%%;*}"
merge_job="$(sbatch --parsable --dependency="afterok:$array_job" --output="$out/logs/merge.log" \
  "$here/merge.sbatch" "$out" "$shards")"
merge_job="${merge_job%%;*}"
printf 'ARRAY_JOB=%s\nMERGE_JOB=%s\n' "$array_job" "$merge_job" > "$out/jobs.env"
echo "submit.sh: array job $array_job ($shards shards, logs in $out/logs/), merge job $merge_job" >&2
echo "submit.sh: squeue -j $array_job,$merge_job; merged tables in $out/merged/tables.md" >&2
echo "$array_job $merge_job"
