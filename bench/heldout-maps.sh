#!/usr/bin/env bash
# certnav on floor plans it was never tuned on: procedural office and warehouse maps
# (bench/make_floorplan.py, one per map seed), each with seeded random robots (certnav scene sample, the
# map's seed), the hybrid's default planner with the first 5, 10 and 15 of them (COUNTS), SEEDS seeds
# each; every run re-checked by the bench. SWAP=K (offices only): instead, the scene of K robots in each of
# two rooms swapping them (make_floorplan.py's SWAP), all its robots, against the tuned centralized
# RRT-Connect as well (METHODS default then "hybrid centralized-rrt-connect"). Choose map seeds you have
# not looked at before (MAPS). Tables in WORK_DIR/tables.md.
# Usage: bash bench/heldout-maps.sh [WORK_DIR]   (default heldout-bench/; BUILD=build, JOBS=2, SEEDS=10,
#        MAPS="office:1 office:2 office:3 warehouse:4 warehouse:5", COUNTS="5 10 15", METHODS="hybrid",
#        DEFAULTS=3: the edition of the parameters' defaults, 2 for the paper's gains)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
work=${1:-heldout-bench}
maps=${MAPS:-"office:1 office:2 office:3 warehouse:4 warehouse:5"}
counts=${COUNTS:-"5 10 15"}
most=$(printf '%s\n' $counts | sort -n | tail -1)
mkdir -p "$work/scenes"
scenes=()
for m in $maps; do
  kind=${m%%:*}; seed=${m#*:}
  if [ -n "${SWAP:-}" ]; then
    name=$(python3 bench/make_floorplan.py "$kind" "$seed" "$work/scenes" "$SWAP")
    scenes+=(--scene "$work/scenes/$name-swap-$SWAP.json")
    continue
  fi
  name=$(python3 bench/make_floorplan.py "$kind" "$seed" "$work/scenes")
  "$build/cli/certnav" -q scene sample "$work/scenes/$name.json" --robots "$most" --seed "$seed" --out "$work/scenes/$name-$most.json"
  scenes+=(--scene "$work/scenes/$name-$most.json")
done
robots=()
if [ -z "${SWAP:-}" ]; then for n in $counts; do robots+=(--robots "$n"); done; fi
methods=()
default_methods=hybrid
if [ -n "${SWAP:-}" ]; then default_methods="hybrid centralized-rrt-connect"; fi
for m in ${METHODS:-$default_methods}; do methods+=(--method "$m"); done
"$build/cli/certnav" bench "${scenes[@]}" "${robots[@]}" "${methods[@]}" --seeds "${SEEDS:-10}" \
  --jobs "${JOBS:-2}" --parameter-defaults "${DEFAULTS:-3}" --out "$work"
