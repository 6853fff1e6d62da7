#!/usr/bin/env bash
# Benchmark of `certnav approx`: wall time and disc count against the naive cover (one disc
# per boundary pixel) on the bundled floor plans at epsilon = 0.05 m. Wall time is the median of 5
# runs on an idle machine. Usage: bash bench/approx.sh [BUILD_DIR]. Results: docs/benchmarks.md.
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 - "${1:-build}" <<'PY'
import json, os, statistics, subprocess, sys, tempfile, time
certnav = os.path.join(sys.argv[1], "cli", "certnav")
if not os.access(certnav, os.X_OK):
    sys.exit("build certnav first (bash scripts/test.sh)")
inputs = ["scenes/maps/willow-garage/willow-full.yaml", "scenes/willow-garage.json", "scenes/mit-building31.json",
          "scenes/mit-stata-basement.json", "scenes/ut-gdc-3ne.json", "scenes/scene1.json"]
print("| input | epsilon [m] | median wall [s] | discs | naive | ratio | certified bound [m] | coverage |")
print("|---|---|---|---|---|---|---|---|")
with tempfile.TemporaryDirectory() as out:
    for path in inputs:
        if not os.path.exists(path):
            continue
        walls = []
        for _ in range(5):
            t0 = time.perf_counter()
            subprocess.run([certnav, "-q", "approx", path, "--epsilon", "0.05", "--out", out], check=False,
                           stdout=subprocess.DEVNULL)
            walls.append(time.perf_counter() - t0)
        a = json.load(open(os.path.join(out, "approx.json")))
        ratio = a["naive_disc_count"] / max(1, a["disc_count"])
        print(f"| {path} | {a['epsilon_m']} | {statistics.median(walls):.2f} | {a['disc_count']} | "
              f"{a['naive_disc_count']} | {ratio:.1f}x | {a['hausdorff_bound_m']:.4g} | {a['coverage']} |")
PY
