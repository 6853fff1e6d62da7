#!/usr/bin/env python3
"""bench/four-methods.py on records with and without makespan_s and flowtime_s: the medians of the solved runs
where every solved record has them, "–" where a record predates them (the committed ones of results/) or has
null, or none solved; the planning column as before.

Usage: python3 tests/bench/four_methods_test.py SOURCE_DIR (ctest's bench.four_methods)."""
import json
import subprocess
import sys
import tempfile
from pathlib import Path


def record(seed, solved, planning, makespan=None, flowtime=None, new=True):
    r = {"scene": "scene1", "robots": 4, "method": "hybrid", "seed": seed, "solved": solved,
         "planning_time_s": planning}
    if new:
        r["makespan_s"], r["flowtime_s"] = makespan, flowtime
    return r


def table(script, *specs):
    out = subprocess.run([sys.executable, str(script), *specs], capture_output=True, text=True, check=True).stdout
    return out.splitlines()


def main(source):
    script = Path(source) / "bench" / "four-methods.py"
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        files = {
            "new": [record(1, True, 0.1, 40.0, 100.0), record(2, True, 0.3, 60.0, 150.0),
                    record(3, True, 0.2, 50.0, 120.0), record(4, False, 9.0)],
            "old": [record(s, True, 0.1 * s, new=False) for s in (1, 2, 3)] + [record(4, False, 5.0, new=False)],
            "none": [record(s, False, float(s)) for s in (1, 2, 3, 4)],
        }
        for name, records in files.items():
            (work / f"{name}.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
        lines = table(script, f"new={work / 'new.jsonl'}", f"old={work / 'old.jsonl'}", f"none={work / 'none.jsonl'}")
        header, row = lines[0], lines[2]
        assert "new: solved, median planning [s], median makespan [s], median flowtime [s]" in header, header
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[:3] == ["scene1", "4", "4"], cells
        assert cells[3] == "3/4, 0.20, 50.00, 120.00", cells[3]  # the solved runs' medians
        assert cells[4] == "3/4, 0.20, –, –", cells[4]  # records written before the fields
        assert cells[5] == "0/4 (2.50), –, –", cells[5]  # none solved
        assert lines[-1].split("|")[4].strip() == "3/4", lines[-1]
    # The committed records (which predate the fields) still make the table.
    committed = table(script, f"portfolio={Path(source) / 'results/escape-portfolio/study-hybrid-runs.jsonl'}")
    assert len(committed) > 3 and all(line.endswith("–, – |") for line in committed[2:-1]), committed[:4]
    print("four-methods.py: medians where the records have them, – where they do not")


if __name__ == "__main__":
    main(sys.argv[1])
