#!/usr/bin/env bash
# The scale table: one hybrid run (seed 1) of a floor plan with N = 10, 25, 50, 100 robots
# (the first N robots of a scene with 100 generated starts and goals), each re-verified by `certnav
# check`, with its wall time, real-time factor, integrator steps, right-hand-side (RHS) cost and
# planning time. Writes results/scale/README.md and results/scale/scale.csv.
# Usage: bash bench/scale.sh [SCENE]   (default scenes/scale/mit-stata-basement-100.json; BUILD=build,
#        NS="10 25 50 100", SEED=1, TIMEOUT=simulated-time cap [s] (default 20000: while an escape runs
#        everyone else holds station, so 100 robots need more than the study's 3000 s: seed 1 took
#        15009 s with escapes one at a time, 6542 s with concurrent escapes),
#        PLANNING_BUDGET=the run's planning budget [s] (default 600; the study's 120 s ran out at 100
#        robots after 44 escapes), OUT=a directory to keep the runs in, TABLE_ONLY=1 to only tabulate OUT)
# The scene was made with
#   certnav scene sample SCENE_WITHOUT_ROBOTS --robots 100 --seed 1 --out scenes/scale/NAME-100.json
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
certnav="$build/cli/certnav"
scene=${1:-scenes/scale/mit-stata-basement-100.json}
ns=${NS:-10 25 50 100}
seed=${SEED:-1}
timeout_s=${TIMEOUT:-20000}
budget_s=${PLANNING_BUDGET:-600}
out=${OUT:-$(mktemp -d)}
[ -n "${OUT:-}" ] || trap 'rm -rf "$out"' EXIT
dest=results/scale
mkdir -p "$dest" "$out"
for n in $ns; do
  [ -z "${TABLE_ONLY:-}" ] || break
  dir="$out/n$n"
  meta="$out/n$n.meta"  # the bench's own files, beside the run (a file inside it is not the run's: check fails)
  echo "scale: $n robots ($scene, seed $seed) -> $dir" >&2
  rm -rf "$dir" "$meta"  # (simulate refuses a directory holding files that are not a run's)
  mkdir -p "$meta"
  start=$(date +%s.%N)
  "$certnav" -q simulate "$scene" --method hybrid --robots "$n" --seed "$seed" --timeout "$timeout_s" --planning-budget "$budget_s" --out "$dir" > /dev/null 2>&1 || true
  python3 -c "import time,sys; print('%.2f' % (time.time() - float(sys.argv[1])))" "$start" > "$meta/process_wall_s"
  if "$certnav" -q check "$dir" > "$meta/check.txt" 2>&1; then echo holds > "$meta/verdict"; else echo FAILS > "$meta/verdict"; fi
  rm -f "$dir/trace.csv.gz"  # tens of MB at 100 robots; check has read it
done
python3 - "$out" "$dest" "$scene" "$seed" "$timeout_s" "$budget_s" $ns <<'PY'
import csv, json, os, sys
out, dest, scene, seed, timeout_s, budget_s, ns = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6], sys.argv[7:]
rows = []
for n in ns:
    d = os.path.join(out, f"n{n}")
    s = json.load(open(os.path.join(d, "summary.json")))
    it = s["integrator"]
    violations = sum(s[k] for k in ("lyapunov_violations", "safety_violations", "disturbance_violations", "funnel_violations"))
    steps = it["steps"]
    rows.append({
        "robots": int(n), "status": s["status"], "escapes": s.get("escapes", 0), "sim_time_s": round(s["sim_time_s"], 1),
        "sim_cap_s": s["parameters"]["executive"]["timeout_s"], "planning_budget_s": s["parameters"]["executive"]["planning_budget_s"],
        "wall_time_s": round(float(open(os.path.join(d + ".meta", "process_wall_s")).read()), 1),
        "integration_wall_s": round(s["integration_wall_time_s"], 1), "real_time_factor": round(s["real_time_factor"], 1),
        "steps": steps, "rhs_calls": it["rhs_calls"], "rhs_cost_us": round(it["rhs_cost_us"], 2),
        "rhs_cost_per_robot_us": round(it["rhs_cost_us"] / int(n), 3),
        "wall_per_step_us": round(1e6 * (s["integration_wall_time_s"] - s.get("planning_time_s", 0.0)) / steps, 1) if steps else 0,
        "planning_time_s": round(s.get("planning_time_s", 0.0), 2), "violations": violations,
        "check": open(os.path.join(d + ".meta", "verdict")).read().strip()})
with open(os.path.join(dest, "scale.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
head = ["robots", "status", "escapes", "sim [s]", "sim cap [s]", "planning budget [s]", "wall [s]", "RTF", "steps", "RHS calls", "RHS cost [µs]",
        "RHS cost / robot [µs]", "wall / step [µs]", "planning [s]", "violations", "check"]
keys = ["robots", "status", "escapes", "sim_time_s", "sim_cap_s", "planning_budget_s", "wall_time_s", "real_time_factor", "steps", "rhs_calls", "rhs_cost_us",
        "rhs_cost_per_robot_us", "wall_per_step_us", "planning_time_s", "violations", "check"]
table = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
for r in rows:
    table.append("| " + " | ".join(str(r[k]) for k in keys) + " |")
s0 = json.load(open(os.path.join(out, f"n{ns[0]}", "summary.json")))
versions = ", ".join(f"{k} {v}" for k, v in s0.get("versions", {}).items())
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
with open(os.path.join(dest, "README.md"), "w") as f:
    f.write("# Scale: hybrid runs with 10 to 100 robots\n\n")
    f.write(f"Generated by `TIMEOUT={timeout_s} PLANNING_BUDGET={budget_s} bash bench/scale.sh {scene}` (seed {seed}): one\n")
    f.write("`certnav simulate --method hybrid` run per\n")
    f.write("robot count, the first N robots of the scene, each re-verified by `certnav check` (every certificate\n")
    f.write("included). \"wall\" is the whole process (cover, integration, planning, outputs); RTF = simulated time /\n")
    f.write("integration wall time; RHS cost = wall time per call of the right-hand side (the field control law\n")
    f.write("with its automatic derivative, or PPC during escapes; the integrator's and its linear solver's calls);\n")
    f.write("wall / step = integration wall time without the planner calls (RHS, Krylov solves, monitors, root\n")
    f.write("finding, certificates, trace) per accepted step. Simulated-time cap TIMEOUT, planning budget\n")
    f.write("PLANNING_BUDGET (the study's caps, 3000 s and 120 s, are too small for 100 robots: while an escape\n")
    f.write("runs, every robot not in it holds station, and 100 robots need thousands of seconds of escapes even\n")
    f.write("when those that keep apart run at once); the caps each run had are in its row. The trace is written\n")
    f.write("while the run goes, by a second thread: its share of the cores shows in the integration's wall time.\n\n")
    f.write(f"- machine: {os.cpu_count()} cores, {cpu}\n- versions: {versions}\n\n")
    f.write("\n".join(table) + "\n")
print("\n".join(table))
PY
echo "scale: wrote $dest/README.md and $dest/scale.csv" >&2
