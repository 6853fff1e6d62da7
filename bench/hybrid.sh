#!/usr/bin/env bash
# Hybrid runs: `certnav simulate --method hybrid` on Scene 1 (4/8/12 robots) and the floor plans
# (5/10/15), for the given seeds (default: seed 1 only; the 20-seed study is bench/paper-study.sh),
# each with a wall-clock cap. Prints one table row per run and `certnav check`'s verdict.
# Usage: bash bench/hybrid.sh [BUILD_DIR] [SEEDS...] ; CAP_S=120 by default.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
seeds=("${@:-1}")
[ ${#seeds[@]} -gt 0 ] || seeds=(1)
cap=${CAP_S:-120}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| scene | robots | seed | status | arrived | escapes | planning [s] | sim [s] | wall [s] | min clearance obst/robot [m] | funnel margin [m] | violations L/S/D/F | check |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for case in scene1:4 scene1:8 scene1:12 willow-garage:5 willow-garage:10 willow-garage:15 mit-building31:5 mit-building31:10 \
            mit-building31:15 mit-stata-basement:5 mit-stata-basement:10 mit-stata-basement:15 ut-gdc-3ne:5 ut-gdc-3ne:10 ut-gdc-3ne:15; do
  scene=${case%%:*}; robots=${case##*:}
  for seed in "${seeds[@]}"; do
    dir="$out/$scene-$robots-$seed"
    start=$(date +%s.%N)
    if ! timeout "$cap" "$build/cli/certnav" -q simulate "scenes/$scene.json" --robots "$robots" --seed "$seed" \
         --method hybrid --out "$dir" > /dev/null 2>&1 && [ ! -f "$dir/summary.json" ]; then
      echo "| $scene | $robots | $seed | cap ${cap}s hit | | | | | | | | | |"; continue
    fi
    [ -f "$dir/summary.json" ] || { echo "| $scene | $robots | $seed | cap ${cap}s hit | | | | | | | | | |"; continue; }
    wall=$(python3 -c "import time,sys; print('%.1f' % (time.time() - float(sys.argv[1])))" "$start")
    verdict=$("$build/cli/certnav" check "$dir" > /dev/null 2>&1 && echo holds || echo FAILS)
    python3 - "$dir/summary.json" "$scene" "$robots" "$seed" "$wall" "$verdict" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); scene, robots, seed, wall, verdict = sys.argv[2:]
arrived = sum(r["arrived"] for r in s["robots"])
margin = s["min_funnel_margin"]
print(f"| {scene} | {robots} | {seed} | {s['status']} | {arrived}/{len(s['robots'])} | {s['escapes']} | {s['planning_time_s']:.2f} | "
      f"{s['sim_time_s']:.0f} | {wall} | {s['min_clearance_obstacle_m']:.4f} / {s['min_clearance_robot_m']:.4f} | "
      f"{'-' if margin is None else f'{margin:.4f}'} | {s['lyapunov_violations']}/{s['safety_violations']}/{s['disturbance_violations']}/{s['funnel_violations']} | {verdict} |")
PY
  done
done
