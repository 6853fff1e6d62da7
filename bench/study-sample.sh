#!/usr/bin/env bash
# The study's re-checkable sample: one seed of each of its 30 configurations (the scenes x robot
# counts x methods of bench/paper-study.sh) as run directories in results/paper-study/sample/, each
# with its manifest (SHA-256 of every input and output), summary, events, certificates and resolved
# scene. Traces larger than KEEP_TRACE_BYTES (default 1 MB gzip) are left out to keep the repository
# small: their digests stay in the manifests, and `certnav check --rerun` regenerates them, compares
# them with those digests and checks the completed run (bench/recheck-study-sample.sh does all 30).
# Usage: bash bench/study-sample.sh [WORK_DIR]   (default: study-sample/; BUILD=build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
work=${1:-study-sample}
keep=${KEEP_TRACE_BYTES:-1000000}
certnav="$build/cli/certnav"
dest=results/paper-study/sample
# (edition 2 of the parameters' defaults, as the committed study's records: bench/paper-study.sh)
"$certnav" bench --seeds 1 --jobs 2 --keep-traces --parameter-defaults "${DEFAULTS:-2}" --out "$work"
rm -rf "$dest"
mkdir -p "$dest"
{
  echo "# One seed of every study configuration, re-checkable"
  echo
  echo "Written by \`bash bench/study-sample.sh\` (certnav $(git rev-parse --short HEAD), $(date -u +%Y-%m-%d)); the records are"
  echo "\`runs.jsonl\` here and the seed-1 lines of ../runs.jsonl. Re-check one run, or all of them:"
  echo
  echo '    certnav check results/paper-study/sample/RUN --scenes scenes            # runs that kept their trace'
  echo '    certnav check results/paper-study/sample/RUN --scenes scenes --rerun    # any run: regenerates what was left out'
  echo '    bash bench/recheck-study-sample.sh                                       # every run, --rerun; writes recheck.md'
  echo
  echo "\`--scenes scenes\` finds the scene and map files under this clone's scenes/ by the SHA-256 the manifest"
  echo "records (the runs were written elsewhere). Exit code 0 needs every claim recomputed and holding and the run"
  echo "a success; the centralized baseline's unsolved runs exit 1 with every claim holding (status deadlock)."
  echo
  echo "| run | status | trace | directory |"
  echo "|---|---|---|---|"
} > "$dest/README.md"
for run in "$work"/runs/*/; do
  id=$(basename "$run")
  cp -r "$run" "$dest/$id"
  trace="$dest/$id/trace.csv.gz"
  size=$(stat -c %s "$trace")
  if [ "$size" -gt "$keep" ]; then
    rm "$trace"
    kept="left out ($((size / 1000)) kB; --rerun regenerates it)"
  else
    kept="kept ($((size / 1000)) kB)"
  fi
  status=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$dest/$id/summary.json")
  echo "| $id | $status | $kept | $(du -sk "$dest/$id" | cut -f1) kB |" >> "$dest/README.md"
done
cp "$work/runs.jsonl" "$dest/runs.jsonl"
echo "wrote $dest ($(du -sh "$dest" | cut -f1))"
