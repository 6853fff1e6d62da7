#!/usr/bin/env python3
"""Where a run's integrator steps go: its step sizes, the episodes of tiny steps, and how many of them begin
where the field's right-hand side is not smooth.

The field's barriers have compact support: b = 1/β(d) with β(d) = β̄(1 − (1 − d/y)³) for d < y (DESIGN §1.1),
so the acceleration u = v̇_r + v_r − k_v e_v, which contains v̇_r = Dv_r[v], has a jump in its first
derivative wherever a robot–disc margin crosses y = sensing_obstacle_m2 or a robot–robot margin crosses
y = sensing_m2. A BDF method of order q assumes q + 1 continuous derivatives; at such a crossing its
error test fails, the step collapses and has to grow back. This script marks, row by row, the set of
(robot, disc) and (robot, robot) pairs within sensing range — recomputed from the run's trace, the disc cover
of `certnav approx` and the run's parameters — and reports how many tiny-step episodes start at a change
of that set.

Usage: python3 bench/step-sizes.py RUN_DIR APPROX_DIR [--tiny S]   (APPROX_DIR: `certnav approx SCENE --out DIR`)
Results: docs/benchmarks.md, section "Where the field phases' steps go".
"""
import argparse
import bisect
import collections
import gzip
import json
import math
import os
import statistics
import sys


def read_trace(run):
    """Rows of (t, [x0, y0, vx0, vy0, x1, ...])."""
    with gzip.open(os.path.join(run, "trace.csv.gz"), "rt") as f:
        header = f.readline().strip().split(",")
        n = (len(header) - 2) // 4
        rows = []
        for line in f:
            p = line.split(",")
            rows.append((float(p[0]), [float(v) for v in p[2:2 + 4 * n]]))
    return n, rows


class DiscGrid:
    """The cover's discs hashed by cell, each in every cell its sensing reach touches."""

    def __init__(self, discs, r_max, reach_m2, cell=0.5):
        self.discs, self.cell, self.cells = discs, cell, collections.defaultdict(list)
        for k, (cx, cy, r) in enumerate(discs):
            s = r_max + r
            reach = math.sqrt(s * s + reach_m2)
            for i in range(math.floor((cx - reach) / cell), math.floor((cx + reach) / cell) + 1):
                for j in range(math.floor((cy - reach) / cell), math.floor((cy + reach) / cell) + 1):
                    self.cells[(i, j)].append(k)

    def near(self, x, y):
        return self.cells.get((math.floor(x / self.cell), math.floor(y / self.cell)), ())


def sensing_set(state, n, radii, grid, field):
    """The (robot, disc) and (robot, robot) pairs whose margin d lies below the sensing level y."""
    inside = set()
    for i in range(n):
        x, y = state[4 * i], state[4 * i + 1]
        for k in grid.near(x, y):
            cx, cy, r = grid.discs[k]
            s = radii[i] + r
            if (x - cx) ** 2 + (y - cy) ** 2 - s * s - field["sigma_o_m2"] < field["sensing_obstacle_m2"]:
                inside.add((i, k))
        for j in range(i + 1, n):
            s = radii[i] + radii[j]
            d = (x - state[4 * j]) ** 2 + (y - state[4 * j + 1]) ** 2 - s * s - field["sigma_m2"]
            if d < field["sensing_m2"]:
                inside.add((i, -1 - j))
    return frozenset(inside)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("approx")
    ap.add_argument("--tiny", type=float, default=5e-4, help="a step shorter than this [s] is tiny (default 5e-4)")
    args = ap.parse_args()
    scene = json.load(open(os.path.join(args.run, "scene.resolved.json")))
    field = scene["parameters"]["field"]
    radii = [r.get("radius_m", r.get("radius")) for r in json.load(open(os.path.join(args.run, "summary.json")))["robots"]]
    discs = json.load(open(os.path.join(args.approx, "approx.json")))["discs"]
    n, rows = read_trace(args.run)
    grid = DiscGrid(discs, max(radii), field["sensing_obstacle_m2"] + field["sigma_o_m2"])
    t = [r[0] for r in rows]
    h = [t[k] - t[k - 1] for k in range(1, len(t))]
    sets = [sensing_set(r[1], n, radii, grid, field) for r in rows]
    changes = [k for k in range(1, len(rows)) if sets[k] != sets[k - 1]]  # row k: the step ending there crossed
    tiny = [k for k in range(1, len(rows)) if h[k - 1] < args.tiny]
    episodes = []
    for k in tiny:
        if episodes and k == episodes[-1][1] + 1:
            episodes[-1][1] = k
        else:
            episodes.append([k, k])
    # an episode starts at a crossing when a set change lies within its first rows or the few rows before it
    at_change = 0
    for a, b in episodes:
        i = bisect.bisect_left(changes, a - 5)
        at_change += i < len(changes) and changes[i] <= b
    print(f"{args.run}: {len(h)} steps over {t[-1]:.1f} s simulated, median step {statistics.median(h) * 1e3:.3f} ms")
    print(f"tiny steps (< {args.tiny * 1e3:g} ms): {len(tiny)} ({100.0 * len(tiny) / len(h):.0f} % of the steps), "
          f"in {len(episodes)} episodes, {len(tiny) / max(1, len(episodes)):.0f} steps each on average")
    print(f"changes of the set of pairs in sensing range: {len(changes)}; episodes that contain one or begin "
          f"within 5 rows after one: {at_change} of {len(episodes)}")
    after = [h[k + j - 1] for k in changes for j in range(1, 11) if k + j < len(rows)]
    if after:
        print(f"median step over the 10 steps after a change: {statistics.median(after) * 1e3:.4f} ms")


if __name__ == "__main__":
    sys.exit(main())
