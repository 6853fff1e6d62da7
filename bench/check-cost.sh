#!/usr/bin/env bash
# What `certnav check` costs beside the run it checks: each configuration simulated at today's defaults
# (seed 1), then checked with the closed-loop proof on one thread and on two (`--jobs`). Prints a Markdown
# table: the run's wall time (the `simulate` process, and summary.json's wall_time_s), each check's, the
# ratio, and the check's last line (its verdict and the run's status).
# Usage: bash bench/check-cost.sh [OUT_DIR]   (BUILD=build; the runs are kept in OUT_DIR, default a temporary one)
set -euo pipefail
cd "$(dirname "$0")/.."
certnav="$(pwd)/${BUILD:-build}/cli/certnav"
out=${1:-$(mktemp -d)}
mkdir -p "$out"
configs=(
  "scene1 4 hybrid"
  "scene1 12 hybrid"
  "willow-garage 5 field"
  "mit-building31 5 hybrid"
  "mit-stata-basement 5 hybrid"
  "ut-gdc-3ne 5 hybrid"
  "willow-garage 15 hybrid"
)
# (the wall time of a command, whatever its exit code: a field run that deadlocks exits 1)
seconds() { /usr/bin/time -f %e -o "$out/.time" "$@" >/dev/null 2>&1 || true; tail -1 "$out/.time"; }
echo "| run | simulate [s] | wall_time_s | check, 1 thread [s] | check, 2 threads [s] | 2 threads / simulate | verdict |"
echo "|---|---|---|---|---|---|---|"
for c in "${configs[@]}"; do
  read -r scene robots method <<< "$c"
  dir="$out/$scene-$robots-$method"
  run=$(seconds "$certnav" -q simulate "$scene" --robots "$robots" --method "$method" --seed 1 --out "$dir")
  wall=$(python3 -c "import json,sys; print(round(json.load(open(sys.argv[1]))['wall_time_s'], 2))" "$dir/summary.json")
  one=$(seconds "$certnav" -q check "$dir" --jobs 1)
  two=$(seconds "$certnav" -q check "$dir" --jobs 2)
  verdict=$("$certnav" check "$dir" --jobs 2 2>/dev/null | tail -1 || true)
  ratio=$(python3 -c "print(f'{$two / $run:.1f}x')")
  echo "| $scene, $robots robots, $method | $run | $wall | $one | $two | $ratio | $verdict |"
done
