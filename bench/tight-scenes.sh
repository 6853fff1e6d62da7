#!/usr/bin/env bash
# The small tight scenes (scenes/tight/: door swaps, a junction, a corridor, a field of posts), 20 seeds
# each, the hybrid's default (the portfolio) against the tuned centralized RRT-Connect (60 s budget);
# with PAPER=1 also the paper-faithful hybrid (EST) and the paper-style centralized EST. Tables in
# WORK_DIR/tables.md (planning time: median over the seeds; "solved": success, no violation, check).
# Usage: bash bench/tight-scenes.sh [WORK_DIR]   (default: tight-bench/; BUILD=build, JOBS=2)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
work=${1:-tight-bench}
methods=(--method hybrid --method centralized-rrt-connect)
if [ "${PAPER:-0}" = 1 ]; then methods+=(--method hybrid-est --method centralized); fi
scenes=()
for s in scenes/tight/*.json; do scenes+=(--scene "$s"); done
"$build/cli/certnav" bench "${scenes[@]}" "${methods[@]}" --seeds "${SEEDS:-20}" --jobs "${JOBS:-2}" --out "$work"
