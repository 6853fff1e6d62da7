#!/usr/bin/env python3
"""The makespan table of results/makespan/README.md from two `certnav bench` record files (runs.jsonl lines).

Per scene and robot count: runs solved by each method, the median makespan of each over its solved runs (simulated s, the
last arrival), and over the seeds both solve the median per-seed ratio of the makespans (and its largest) and
of the flowtimes; last, the median of the hybrid's makespan over its makespan bound (`makespan_bound_s`: no
robot arrives sooner than its grid route at its top speed), "–" where a record has none.

Usage: python3 bench/makespan-table.py HYBRID_RUNS CENTRALIZED_RUNS
  e.g. python3 bench/makespan-table.py results/makespan/tight-hybrid-runs.jsonl \\
         results/makespan/tight-centralized-rrt-connect-runs.jsonl
"""
import json
import statistics
import sys


def load(path):
    runs = {}
    for line in open(path):
        r = json.loads(line)
        runs[(r["scene"], r["robots"], r["seed"])] = r
    return runs


def median(values, digits):
    return f"{statistics.median(values):.{digits}f}" if values else "–"


def main(hybrid_path, centralized_path):
    hybrid, centralized = load(hybrid_path), load(centralized_path)
    print("| scene | robots | hybrid solved | centralized solved | hybrid median makespan [s] | centralized [s] "
          "| hybrid / centralized (median, largest) | flowtime ratio | hybrid / bound |")
    print("|---|---|---|---|---|---|---|---|---|")
    every = []
    for scene, robots in sorted({(s, n) for s, n, _ in hybrid}):
        keys = sorted(k for k in hybrid if k[:2] == (scene, robots))
        h = [hybrid[k] for k in keys]
        c = [centralized[k] for k in keys if k in centralized]
        both = [(hybrid[k], centralized[k]) for k in keys
                if k in centralized and hybrid[k]["solved"] and centralized[k]["solved"]]
        ratios = [a["makespan_s"] / b["makespan_s"] for a, b in both]
        every += ratios
        flow = [a["flowtime_s"] / b["flowtime_s"] for a, b in both]
        bound = [r["makespan_s"] / r["makespan_bound_s"] for r in h if r["solved"] and r.get("makespan_bound_s")]
        ratio = f"{median(ratios, 2)}, {max(ratios):.2f} ({len(ratios)} seeds)" if ratios else "–"
        solved_c = f"{sum(r['solved'] for r in c)}/{len(c)}" if c else "–"
        print(f"| {scene} | {robots} | {sum(r['solved'] for r in h)}/{len(h)} | {solved_c} "
              f"| {median([r['makespan_s'] for r in h if r['solved']], 0)} "
              f"| {median([r['makespan_s'] for r in c if r['solved']], 0)} | {ratio} | {median(flow, 2)} "
              f"| {median(bound, 1)} |")
    if every:
        print(f"\nOver the {len(every)} runs both solve: hybrid / centralized median {statistics.median(every):.2f}, "
              f"largest {max(every):.2f}.")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
