#!/usr/bin/env bash
# The paper's study: Scene 1 with 4/8/12 robots and the four floor plans with 5/10/15,
# 20 seeds, the paper's hybrid (Alg. 2 with EST: bench method hybrid-est) and the centralized baseline (EST, 2 s
# MPTimeout = 2e5 iterations cap), on this machine; then the
# merged tables, the report with the cactus plots, and the summary committed under results/paper-study/.
# It runs the hybrid sweep first and the centralized one second (their merge equals one default
# `certnav bench` sweep; tests/cli/bench_command_test.cpp checks that merging works that way), so the
# hybrid figures are available early. Each sweep resumes if interrupted.
# Usage: bash bench/paper-study.sh [WORK_DIR]   (default: study/; BUILD=build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
work=${1:-study}
certnav="$build/cli/certnav"
mkdir -p "$work"
t0=$(date +%s)
# Edition 2 of the parameters' defaults, as the committed records: the paper's gains (k_goal 0.01, no bound on
# the goal pull) at integrator.rtol 1e-9, whose rows `certnav check` proves on every floor plan (at edition 1's
# 1e-8 it refused three Stata runs of the sample); DEFAULTS=1 for the first edition, DEFAULTS=3 for today's.
defaults=${DEFAULTS:-2}
"$certnav" bench --method hybrid-est --jobs 2 --parameter-defaults "$defaults" --out "$work/hybrid"
t1=$(date +%s)
"$certnav" bench --method centralized --jobs 2 --parameter-defaults "$defaults" --out "$work/centralized"
t2=$(date +%s)
echo "$((t1 - t0)) $((t2 - t1))" > "$work/wall-seconds.txt"
WALL="$((t1 - t0)) $((t2 - t1))" bash bench/publish-study.sh "$work/hybrid" "$work/centralized"
