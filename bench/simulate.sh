#!/usr/bin/env bash
# Benchmark of `certnav simulate --method field`: real-time factor (simulated seconds per wall
# second of the integration loop with all its monitors), steps and RHS evaluations per step, for the
# bundled floor plans with 15 robots and for 50 robots sampled on the GDC floor (seed 50), at rtol 1e-6,
# for each CVODES solver. Usage: bash bench/simulate.sh [BUILD_DIR]. Results: docs/benchmarks.md.
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 - "${1:-build}" <<'PY'
import json, os, subprocess, sys, tempfile
certnav = os.path.join(sys.argv[1], "cli", "certnav")
if not os.access(certnav, os.X_OK):
    sys.exit("build certnav first (bash scripts/test.sh)")
work = tempfile.mkdtemp()
def scene_with(path, solver, robots=None):
    s = json.load(open(path))
    s["map"]["yaml"] = os.path.abspath(os.path.join(os.path.dirname(path), s["map"]["yaml"]))
    s.setdefault("parameters", {}).setdefault("integrator", {})["solver"] = solver
    s["parameters"]["integrator"]["rtol"] = 1e-6
    if robots is not None:
        s["robots"] = robots
    out = os.path.join(work, f"{os.path.basename(path)}-{solver}-{len(s['robots'])}.json")
    json.dump(s, open(out, "w"))
    return out
# 50 robots on the GDC floor: the scene's 15, then 35 seeded random ones.
sampled = os.path.join(work, "gdc50.json")
subprocess.run([certnav, "-q", "scene", "sample", "scenes/ut-gdc-3ne.json", "--robots", "50", "--seed", "50",
                "--radius", "0.2", "--min-travel", "10", "--out", sampled], check=True)
gdc50 = json.load(open(sampled))["robots"]
cases = [("scenes/willow-garage.json", None), ("scenes/mit-building31.json", None),
         ("scenes/mit-stata-basement.json", None), ("scenes/ut-gdc-3ne.json", None), ("scenes/ut-gdc-3ne.json", gdc50)]
print("| scene | robots | solver | status | simulated [s] | loop wall [s] | real-time factor | steps | RHS/step | wall per step [us] |")
print("|---|---|---|---|---|---|---|---|---|---|")
for path, robots in cases:
    for solver in ["bdf-spgmr", "bdf-dense", "adams"]:
        scene = scene_with(path, solver, robots)
        out = os.path.join(work, "run")
        subprocess.run([certnav, "-q", "simulate", scene, "--out", out], stdout=subprocess.DEVNULL, check=False)
        s = json.load(open(os.path.join(out, "summary.json")))
        steps = s["integrator"]["steps"]
        print(f"| {os.path.basename(path)} | {len(s['robots'])} | {solver} | {s['status']} | {s['sim_time_s']:.1f} | "
              f"{s['integration_wall_time_s']:.3f} | {s['real_time_factor']:.0f}x | {steps} | "
              f"{s['integrator']['rhs_per_step']:.2f} | {1e6 * s['integration_wall_time_s'] / max(1, steps):.1f} |")
PY
