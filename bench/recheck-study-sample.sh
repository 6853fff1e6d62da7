#!/usr/bin/env bash
# Re-checks every run of results/paper-study/sample/ with `certnav check --rerun --scenes scenes` (the
# run again from its manifest, every byte compared, left-out traces regenerated against their digests,
# every claim recomputed) and writes the verdicts to results/paper-study/sample/recheck.md.
# Usage: bash bench/recheck-study-sample.sh   (BUILD=build; JOBS=2 runs in parallel)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
certnav="$(pwd)/$build/cli/certnav"
sample=results/paper-study/sample
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
ls -d "$sample"/*/ | xargs -P "${JOBS:-2}" -I{} sh -c \
  'd={}; id=$(basename "$d"); start=$(date +%s.%N); "$1" -q check "$d" --scenes scenes --rerun > "$2/$id.txt" 2>&1; echo $? > "$2/$id.rc"; echo "$start $(date +%s.%N)" > "$2/$id.time"' _ "$certnav" "$logs"
{
  echo "# Re-check of the sample"
  echo
  echo "\`bash bench/recheck-study-sample.sh\` at certnav $(git rev-parse --short HEAD), $(date -u +%Y-%m-%d): \`certnav check RUN --scenes scenes --rerun\`."
  echo
  echo "| run | exit | claims | failing | not checked | closed-loop proof | f* admissible, field / escapes [% of robot-time] | λ* where moving, field / escapes (the scenes' λ: 0.5) | re-run | wall [s] |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for f in "$logs"/*.txt; do
    id=$(basename "$f" .txt)
    claims=$(grep -cE '  (holds|FAILS|NOT CHECKED)  ' "$f" || true)
    failing=$(grep -cE '  FAILS  ' "$f" || true)
    unchecked=$(grep -cE '  NOT CHECKED  ' "$f" || true)
    rerun=$(grep -E '^rerun ' "$f" | sed -E 's/^rerun +//' | cut -c1-90)
    # the proof's verdict, the rows' largest distance from X, and where a refused proof stopped
    proof=$(grep -E '^closed_loop.solution ' "$f" | sed -E 's/^closed_loop.solution +//' | grep -oE '^(holds|FAILS|NOT CHECKED)' || true)
    rows=$(grep -oE 'every row within [0-9.e+-]+ m' "$f" | head -1 | sed 's/every row within /rows within /' || true)
    stopped=$(grep -oE 'the proof stopped there, at t = [0-9.]+ s' "$f" | head -1 | sed 's/the proof stopped there, //' || true)
    proof="$proof${rows:+, $rows}${stopped:+, stopped $stopped}"
    # the share of robot-time on which f* = f_seed + e is proven admissible (||f*_i|| <= lambda ||v_i||), and lambda*
    share() { grep -E "closed loop, $1:" "$f" | grep -oE 'on [0-9.]+% of the robot-time' | grep -oE '[0-9.]+' || echo "–"; }
    star() { grep -E "closed loop, $1:" "$f" | grep -oE 'lambda\* = [0-9.e+-]+' | grep -oE '[0-9.e+-]+$' || echo "–"; }
    admissible="$(share 'field phases') / $(share escapes)"
    lambda_star="$(star 'field phases') / $(star escapes)"
    wall=$(awk '{printf "%.1f", $2 - $1}' "$logs/$id.time")
    echo "| $id | $(cat "$logs/$id.rc") | $claims | $failing | $unchecked | $proof | $admissible | $lambda_star | $rerun | $wall |"
  done
} > "$sample/recheck.md"
cat "$sample/recheck.md"
