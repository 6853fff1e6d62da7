"""A closed-loop run from Python, plotted: the hybrid method on the paper's Scene 1 with 4 robots.

    PYTHONPATH=build/python python3 examples/python/plot_run.py [OUT_DIR]

Runs ``certnav.simulate`` (the same run directory ``certnav simulate scenes/scene1.json --robots 4
--method hybrid --seed 1`` writes), re-checks it with ``certnav.check``, and draws the obstacles, each
robot's path (escape stretches thicker) and its speed over time into OUT_DIR/run.png.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import certnav  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "certnav-python-example")
scene_file = certnav.scenes_dir() / "scene1.json"
run = certnav.simulate(scene_file, out / "run", method="hybrid", robots=4, seed=1)
summary = run.summary
print(f"{run.path}: {summary['status']} after {summary['sim_time_s']:.2f} s simulated, "
      f"{summary['escapes']} escapes, min clearance {summary['min_clearance_obstacle_m']:.4f} m")
report = run.check()
print(f"certnav check: {'passed' if report.passed else 'FAILED'} "
      f"({len(report.verdicts)} claims, {len(report.failing())} failing or not checked)")

scene = certnav.load_scene(str(scene_file))
world = certnav.World(scene)
trace = run.trace()
fig, (ax, speed_ax) = plt.subplots(1, 2, figsize=(11, 5))
for a, b in zip(world.segments[:, :2], world.segments[:, 2:]):
    ax.plot([a[0], b[0]], [a[1], b[1]], color="black", lw=1)
for c in scene.to_json()["obstacles"].get("circles", []):
    ax.add_patch(plt.Circle(c["center"], c["radius_m"], color="grey"))
escape = trace.phase == "escape"
for i in range(trace.robots):
    line, = ax.plot(trace.x[:, i, 0], trace.x[:, i, 1], lw=1, label=f"robot {i}")
    ax.plot(np.where(escape, trace.x[:, i, 0], np.nan), np.where(escape, trace.x[:, i, 1], np.nan), lw=3, color=line.get_color())
    ax.plot(*scene.goals[i], marker="x", color=line.get_color())
    speed_ax.plot(trace.t, np.linalg.norm(trace.v[:, i, :], axis=1), lw=1, color=line.get_color())
ax.set_aspect("equal")
ax.set_xlim(*world.workspace[:, 0])
ax.set_ylim(*world.workspace[:, 1])
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title(f"{scene.name}: paths (thick: certified escapes)")
ax.legend(loc="lower right", fontsize=8)
speed_ax.set_xlabel("t [s]")
speed_ax.set_ylabel("speed [m/s]")
speed_ax.set_title("speed")
fig.tight_layout()
fig.savefig(out / "run.png", dpi=110)
print(f"wrote {out / 'run.png'}")
sys.exit(0 if report.passed else 1)
