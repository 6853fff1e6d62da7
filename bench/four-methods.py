#!/usr/bin/env python3
"""The study's four methods side by side on the same seeds, from `certnav bench` records (runs.jsonl lines).

Each argument is METHOD=FILE: the name the table gives the method, and a runs.jsonl whose lines are that
method's runs (other methods in the file are left out when the file holds several: METHOD=FILE:BENCH_METHOD
keeps only the lines whose "method" is BENCH_METHOD). Per scene and robot count: solved out of the seeds
present, the median planning time of the solved runs (of all runs in brackets when none solved), and the
median makespan and flowtime of the solved runs (summary.json's makespan_s and flowtime_s, simulated
seconds, which `certnav bench` records since it measures them; "–" when a solved run's record has none,
as the records written before have not, or when none solved). Only the seeds that every method has are
counted, so a column never compares other seeds.

Usage:
  python3 bench/four-methods.py \\
    "hybrid (portfolio)=results/escape-portfolio/study-hybrid-concurrent-runs.jsonl" \\
    "hybrid (EST, paper)=results/paper-study/runs.jsonl:hybrid-est" \\
    "centralized EST (paper)=results/paper-study/runs.jsonl:centralized" \\
    "centralized RRT-Connect 60 s=results/escape-portfolio/study-centralized-rrt-connect-runs.jsonl"
Results: results/escape-portfolio/README.md, docs/benchmarks.md.
"""
import collections
import json
import statistics
import sys


def load(spec):
    name, _, source = spec.partition("=")
    path, _, only = source.partition(":")
    runs = {}
    for line in open(path):
        r = json.loads(line)
        if only and r["method"] != only:
            continue
        runs[(r["scene"], r["robots"], r["seed"])] = r
    return name, runs


def median_of(runs, key):
    """The median of `key` over `runs`, "–" when there is none or a record lacks it (or has null)."""
    values = [r.get(key) for r in runs]
    if not values or any(v is None for v in values):
        return "–"
    return f"{statistics.median(values):.2f}"


def cell(runs):
    solved = [r for r in runs if r["solved"]]
    times = f"{median_of(solved, 'makespan_s')}, {median_of(solved, 'flowtime_s')}"
    if solved:
        return f"{len(solved)}/{len(runs)}, {statistics.median(r['planning_time_s'] for r in solved):.2f}, {times}"
    return f"0/{len(runs)} ({statistics.median(r['planning_time_s'] for r in runs):.2f}), {times}"


def main(specs):
    if not specs:
        sys.exit(__doc__)
    methods = [load(s) for s in specs]
    common = set.intersection(*(set(runs) for _, runs in methods))
    configurations = sorted({(scene, robots) for scene, robots, _ in common})
    seeds = collections.Counter((scene, robots) for scene, robots, _ in common)
    print("| scene | robots | seeds | "
          + " | ".join(f"{name}: solved, median planning [s], median makespan [s], median flowtime [s]"
                       for name, _ in methods) + " |")
    print("|---|---|---|" + "---|" * len(methods))
    for scene, robots in configurations:
        keys = sorted(k for k in common if k[:2] == (scene, robots))
        cells = [cell([runs[k] for k in keys]) for _, runs in methods]
        print(f"| {scene} | {robots} | {seeds[(scene, robots)]} | " + " | ".join(cells) + " |")
    totals = [sum(runs[k]["solved"] for k in common) for _, runs in methods]
    print(f"| all | | {len(common)} | " + " | ".join(f"{t}/{len(common)}" for t in totals) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
