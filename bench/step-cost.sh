#!/usr/bin/env bash
# Per-step cost of the simulation loop, `certnav simulate --method field` at the current defaults:
# (1) the four bundled floor plans with their 15 robots (seed 1): real-time factor (simulated time over
# the integration loop's wall time, every monitor included), steps and wall per step per robot;
# (2) wall per step per robot with 10, 25, 50 and 100 robots (the first N of SCALE_SCENE, default
# scenes/scale/mit-stata-basement-100.json; simulated time capped at SCALE_TIMEOUT s, default 20, so
# that the 100-robot run stays short). Each figure is the best of REPEAT runs (default 2): the other
# runs measure the machine's other load, not the loop. The loop's wall time comes from summary.json
# (`integration_wall_time_s`), as in bench/simulate.sh.
# Usage: bash bench/step-cost.sh [BUILD_DIR or install prefix]   (REPEAT, SCALE_SCENE, SCALE_TIMEOUT, NS="10 25 50 100")
# Results: docs/benchmarks.md.
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 - "${1:-build}" <<'PY'
import json, os, subprocess, sys, tempfile
# a build tree (cli/certnav) or an installed prefix (bin/certnav), such as the binary before a change
certnav = next((c for c in (os.path.join(sys.argv[1], d, "certnav") for d in ("cli", "bin")) if os.access(c, os.X_OK)), None)
if certnav is None:
    sys.exit(f"build certnav first (no cli/certnav or bin/certnav in {sys.argv[1]})")
repeat = int(os.environ.get("REPEAT", "2"))
scale_scene = os.environ.get("SCALE_SCENE", "scenes/scale/mit-stata-basement-100.json")
scale_timeout = os.environ.get("SCALE_TIMEOUT", "20")
ns = [int(n) for n in os.environ.get("NS", "10 25 50 100").split()]
work = tempfile.mkdtemp()

def best_run(args):
    """The run's summary with the smallest loop wall time of `repeat` runs (the rest is identical)."""
    best = None
    for _ in range(repeat):
        out = os.path.join(work, "run")
        subprocess.run([certnav, "-q", "simulate", *args, "--method", "field", "--out", out],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        s = json.load(open(os.path.join(out, "summary.json")))
        if best is None or s["integration_wall_time_s"] < best["integration_wall_time_s"]:
            best = s
    return best

def per_step_per_robot_us(s):
    return 1e6 * s["integration_wall_time_s"] / max(1, s["integrator"]["steps"]) / len(s["robots"])

print(f"certnav {certnav}, field method, current defaults, seed 1, best of {repeat}\n")
print("| scene | robots | status | simulated [s] | loop wall [s] | real-time factor | steps | wall per step per robot [us] |")
print("|---|---|---|---|---|---|---|---|")
for scene in ["mit-building31", "mit-stata-basement", "ut-gdc-3ne", "willow-garage"]:
    s = best_run([f"scenes/{scene}.json"])
    print(f"| {scene} | {len(s['robots'])} | {s['status']} | {s['sim_time_s']:.1f} | {s['integration_wall_time_s']:.3f} | "
          f"{s['real_time_factor']:.0f}x | {s['integrator']['steps']} | {per_step_per_robot_us(s):.2f} |")
print(f"\n{scale_scene}, first N robots, --timeout {scale_timeout}\n")
print("| robots | status | simulated [s] | loop wall [s] | steps | wall per step [us] | wall per step per robot [us] |")
print("|---|---|---|---|---|---|---|")
for n in ns:
    s = best_run([scale_scene, "--robots", str(n), "--timeout", scale_timeout])
    steps = s["integrator"]["steps"]
    print(f"| {n} | {s['status']} | {s['sim_time_s']:.1f} | {s['integration_wall_time_s']:.3f} | {steps} | "
          f"{1e6 * s['integration_wall_time_s'] / max(1, steps):.1f} | {per_step_per_robot_us(s):.2f} |")
PY
