#!/usr/bin/env bash
# Writes a fixed sample of run directories (every method, Scene 1 and every floor plan, the printed law;
# the hybrid as the paper's Alg. 2 with EST, whose committed records must stay reproducible, and with its
# default planner, the portfolio, on Scene 1, two floor plans and five tight scenes)
# with the certnav binary BIN into OUT; `compare` then diffs two such sets file by file, wall-clock
# fields aside. A restructured program must reproduce a previous build's set exactly:
#   bash bench/reference-runs.sh write OLD_BIN old/ && bash bench/reference-runs.sh write NEW_BIN new/
#   bash bench/reference-runs.sh compare old/ new/
set -euo pipefail
cd "$(dirname "$0")/.."

runs=(
  "scene1-4-field|scenes/scene1.json --robots 4 --method field"
  "scene1-4-printed|scenes/scene1.json --robots 4 --method field --law printed --timeout 200"
  "scene1-8-hybrid|scenes/scene1.json --robots 8 --method hybrid --planner est --seed 3"
  "scene1-12-hybrid|scenes/scene1.json --robots 12 --method hybrid --planner est"
  "scene1-4-centralized|scenes/scene1.json --robots 4 --method centralized --planning-budget 2"
  "scene1-4-rrt|scenes/scene1.json --robots 4 --method centralized --planner rrt-connect --planning-budget 5"
  "willow-15-hybrid|scenes/willow-garage.json --robots 15 --method hybrid --planner est --seed 2"
  "willow-5-centralized|scenes/willow-garage.json --robots 5 --method centralized --planning-budget 2"
  "building31-10-hybrid|scenes/mit-building31.json --robots 10 --method hybrid --planner est"
  "stata-5-hybrid|scenes/mit-stata-basement.json --robots 5 --method hybrid --planner est --seed 4"
  "gdc-10-hybrid|scenes/ut-gdc-3ne.json --robots 10 --method hybrid --planner est"
  "gdc-5-field|scenes/ut-gdc-3ne.json --robots 5 --method field"
  # the default planner, the portfolio: routes, make-way, side-steps, concurrent escapes, the clusters
  "scene1-8-portfolio|scenes/scene1.json --robots 8 --method hybrid --seed 3"
  "willow-15-portfolio|scenes/willow-garage.json --robots 15 --method hybrid --seed 2"
  "building31-10-portfolio|scenes/mit-building31.json --robots 10 --method hybrid"
  "corridor-4-portfolio|scenes/tight/corridor-4.json --method hybrid"
  "zigzag-6-portfolio|scenes/tight/zigzag-6.json --method hybrid"
  "zigzag-4-portfolio|scenes/tight/zigzag-4.json --method hybrid"
  "aisles-6-portfolio|scenes/tight/aisles-6.json --method hybrid"
  "junction-4-portfolio|scenes/tight/junction-4.json --method hybrid"
)

# The fields that measure the machine or the solver's work, not the run.
normalize() {
  python3 - "$1" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
for k in ("wall_time_s", "integration_wall_time_s", "real_time_factor", "planning_time_s"):
    s.pop(k, None)
for k in ("rhs_wall_time_s", "rhs_cost_us", "rhs_calls"):  # (rhs_calls: the linear solver's work, see summary_without_costs)
    s.get("integrator", {}).pop(k, None)
for c in s.get("planner_calls", []):
    c.pop("planning_time_s", None)
s.get("trace", {}).pop("file", None)  # trace.csv or trace.csv.gz: the same rows either way
print(json.dumps(s, indent=1, sort_keys=True))
PY
}

# The manifest without the trace's entry (its bytes depend on compression; the rows are compared apart)
# and the summary's (wall clocks; the summary is compared apart).
normalize_manifest() {
  python3 - "$1" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
m["outputs"] = {f: d for f, d in m.get("outputs", {}).items() if not f.startswith("trace.csv") and f != "summary.json"}  # (the summary holds wall clocks)
print(json.dumps(m, indent=1, sort_keys=True))
PY
}

# A run's trace rows, plain or gzip.
trace_rows() { if [ -e "$1/trace.csv.gz" ]; then zcat "$1/trace.csv.gz"; else cat "$1/trace.csv"; fi; }

case "${1:-}" in
  write)
    bin=$2 out=$3
    mkdir -p "$out"
    for r in "${runs[@]}"; do
      name=${r%%|*} args=${r#*|}
      # shellcheck disable=SC2086
      "$bin" --quiet simulate $args --out "$out/$name" >/dev/null 2>&1 || true
      echo "$name: $(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$out/$name/summary.json")"
    done
    ;;
  compare)
    a=$2 b=$3 failed=0
    for r in "${runs[@]}"; do
      name=${r%%|*}
      cmp -s <(trace_rows "$a/$name") <(trace_rows "$b/$name") || { echo "DIFFERS $name/trace rows"; failed=1; }
      for f in $(cd "$a/$name" && find . -type f ! -name 'trace.csv*' | sort); do
        if [ "$f" = "./manifest.json" ]; then
          cmp -s <(normalize_manifest "$a/$name/$f") <(normalize_manifest "$b/$name/$f") || { echo "DIFFERS $name/$f"; failed=1; }
        elif [ "$f" = "./summary.json" ]; then
          cmp -s <(normalize "$a/$name/$f") <(normalize "$b/$name/$f") || { echo "DIFFERS $name/$f"; failed=1; }
        else
          cmp -s "$a/$name/$f" "$b/$name/$f" || { echo "DIFFERS $name/$f"; failed=1; }
        fi
      done
      # (files new in B, such as a manifest a newer certnav writes, are listed, not counted as differences)
      for f in $(cd "$b/$name" && find . -type f ! -name 'trace.csv*' | sort); do [ -e "$a/$name/$f" ] || echo "new in $b: $name/$f"; done
    done
    [ $failed = 0 ] && echo "every file of every run is the same"
    exit $failed
    ;;
  *) echo "usage: $0 write BIN OUT | compare A B" >&2; exit 2 ;;
esac
