#!/usr/bin/env python3
"""Compares a merged sharded sweep with the same sweep run in one `certnav bench` process.

Usage: python3 bench/slurm/compare_sweeps.py MERGED WHOLE [SHARD...]

MERGED and WHOLE are bench directories (runs.jsonl, tables.csv); SHARD the shard directories MERGED was
merged from. They agree when every run's record is the same, its wall-clock measurements aside
(planning_time_s, wall_time_s, verification_time_s: tests/cli/bench_command_test.cpp leaves out the
same fields), no run is recorded twice in any of them, the shards hold exactly the merged runs, and
tables.csv is the same but for its medians of those times. Prints what differs; exit 1 if anything does.
"""
import csv
import json
import sys
from pathlib import Path

TIMING = ("planning_time_s", "wall_time_s", "verification_time_s")
TIMING_COLUMNS = ("median_planning_s", "median_wall_s")


def records(directory, errors):
    """runs.jsonl as id -> record without its timing fields."""
    out = {}
    path = Path(directory) / "runs.jsonl"
    for line in path.read_text().splitlines():
        if not line:
            continue
        record = json.loads(line)
        for key in TIMING:
            record.pop(key)
        if record["id"] in out:
            errors.append(f"{path}: {record['id']} recorded twice")
        out[record["id"]] = record
    return out


def table(directory):
    with open(Path(directory) / "tables.csv", newline="") as f:
        return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in csv.DictReader(f)]


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    merged_dir, whole_dir, shard_dirs = argv[1], argv[2], argv[3:]
    errors = []
    merged = records(merged_dir, errors)
    whole = records(whole_dir, errors)
    if shard_dirs:
        in_shards = sorted(run for d in shard_dirs for run in records(d, errors))
        if in_shards != sorted(merged):
            errors.append("the merged runs are not the shards' runs, each once")
    for run in sorted(set(merged) | set(whole)):
        if run not in merged:
            errors.append(f"{run}: missing from {merged_dir}")
        elif run not in whole:
            errors.append(f"{run}: missing from {whole_dir}")
        elif merged[run] != whole[run]:
            differ = sorted(k for k in set(merged[run]) | set(whole[run]) if merged[run].get(k) != whole[run].get(k))
            errors.append(f"{run}: {', '.join(differ)} differ")
    if table(merged_dir) != table(whole_dir):
        errors.append("tables.csv differs beyond its timing columns")
    for error in errors:
        print(error, file=sys.stderr)
    solved = sum(r["solved"] for r in whole.values())
    print(f"{len(merged)} runs merged, {len(whole)} in one process ({solved} solved): "
          + ("the same records and tables" if not errors else f"{len(errors)} differences"))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
