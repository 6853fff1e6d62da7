#!/usr/bin/env bash
# certnav falsify against uniform random search over the same admissible disturbances, with the same
# budget: runs to the first violation on must-find cases over several seeds, and the wall time of a
# 200-run search on Scene 1 with 4 robots (hybrid, both cores). Figures go to docs/benchmarks.md.
#   bash bench/falsify.sh [BIN] [OUT]     (BIN default build/cli/certnav, OUT default /tmp/certnav-falsify-bench)
# CASES="name ..." runs only the named cases; WALL=0 skips the 200-run wall-time figure.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/cli/certnav}
out=${2:-/tmp/certnav-falsify-bench}
seeds=${SEEDS:-"1 2 3 4 5"}
budget=${BUDGET:-40}
mkdir -p "$out"

# Each case: name|scene|options, the scene "open" (scenes/scene1.json, no walls round its box, so a robot
# can be pushed out of the workspace, a clearance violation) or "walled" (the same with workspace.walls).
# Rare cases first: lambda = 9.5 just below k_v = 10, where only pushes near full strength in some
# directions carry a robot across the open box's edge; lambda = 16 just above k_v, where such pushes run
# robots away; the same inside walls; then the common ones (a violation in most of the space).
cases=(
  "lambda-9.5-field-2|open|--robots 2 --method field --lambda 9.5 --harmonics 0 --timeout 60"
  "lambda-9.5-field-4|open|--robots 4 --method field --lambda 9.5 --harmonics 0 --timeout 60"
  "lambda-16-field-2|open|--robots 2 --method field --lambda 16 --harmonics 0 --timeout 60"
  "lambda-16-field-3|open|--robots 3 --method field --lambda 16 --harmonics 0 --timeout 60"
  "lambda-16-field-4|open|--robots 4 --method field --lambda 16 --harmonics 0 --timeout 60"
  "lambda-16-field-2-h1|open|--robots 2 --method field --lambda 16 --harmonics 1 --timeout 60"
  "walled-lambda-16-field-2|walled|--robots 2 --method field --lambda 16 --harmonics 0 --timeout 60"
  "walled-lambda-25-field-4|walled|--robots 4 --method field --lambda 25 --harmonics 0 --timeout 60"
  "printed-law|open|--robots 1 --method field --law printed --objective lyapunov --timeout 20"
  "lambda-25-field|open|--robots 4 --method field --lambda 25 --harmonics 0 --timeout 60"
  "lambda-25-hybrid|open|--robots 4 --method hybrid --lambda 25 --harmonics 0 --timeout 120"
  # the law's funnel wider than the certified one (a labelled stress mode, admissible inputs): at 80 x
  # only well-aimed pushes carry an escaping robot out of the certified rho; at 90 x most strong ones do
  "stress-funnel-80|open|--method hybrid --objective funnel --stress-funnel 80 --harmonics 0"
  "stress-funnel-90|open|--method hybrid --objective funnel --stress-funnel 90 --harmonics 0"
)
walled="$out/scene1-walled.json"
python3 -c "import json,sys; s=json.load(open('scenes/scene1.json')); s['workspace']['walls']=True; json.dump(s, open(sys.argv[1], 'w'), indent=2)" "$walled"

# runs to the first violation (budget + 1 written as ">budget" when none)
first() { python3 -c "import json,sys; f=json.load(open(sys.argv[1])); v=f['first_violation_run']; print(v+1 if v is not None else '>'+str(f['budget_runs']))" "$1"; }

echo "| case | search | runs to first violation, seeds $seeds (budget $budget) |"
echo "|---|---|---|"
for c in "${cases[@]}"; do
  name=${c%%|*}; rest=${c#*|}; scene=${rest%%|*}; args=${rest#*|}
  if [ "$scene" = walled ]; then scene_file=$walled; else scene_file=scenes/scene1.json; fi
  if [ -n "${CASES:-}" ] && [[ " $CASES " != *" $name "* ]]; then continue; fi
  for search in falsify random; do
    row=""
    for s in $seeds; do
      dir="$out/$name-$search-$s"
      # shellcheck disable=SC2086
      "$bin" -q falsify "$scene_file" $args --search "$search" --budget-runs "$budget" --seed "$s" --jobs 2 --out "$dir" > /dev/null || true
      row="$row $(first "$dir/falsify.json")"
    done
    echo "| $name | $search |$row |"
  done
done

# wall time of 200 runs on Scene 1, 4 robots, hybrid, certified defaults (2 jobs)
if [ "${WALL:-1}" = "0" ]; then exit 0; fi
dir="$out/scene1-4-hybrid-200"
start=$(date +%s.%N)
"$bin" -q falsify scenes/scene1.json --robots 4 --method hybrid --budget-runs 200 --jobs 2 --out "$dir" || true
end=$(date +%s.%N)
python3 -c "import json,sys; f=json.load(open(sys.argv[1])); print(f'scene1 4 robots hybrid, 200 runs: {float(sys.argv[2]):.1f} s wall, verdict {f[\"verdict\"]}, worst margin {f[\"worst\"][\"margin\"]} (run {f[\"worst\"][\"run\"]}, {f[\"worst\"][\"status\"]}), its between-steps bound {f[\"worst\"][\"between_steps_bound\"]}')" "$dir/falsify.json" "$(echo "$end - $start" | bc)"
