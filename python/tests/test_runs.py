"""simulate, the trace as arrays and check through the Python module, against the command line."""
import hashlib
import json
import subprocess
import warnings

import numpy as np
import pytest

import certnav

def without_machine(summary: dict) -> dict:
    """summary.json without what measures the machine (its costs, the one list certnav.summary_keys()
    holds) and the library versions of the caller (the command line also reports TBB, which the module
    does not link)."""
    s = certnav.summary_without_costs(summary)
    s.get("versions", {}).pop("tbb", None)
    return s


def digest(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def files(run) -> list:
    """Every file of a run directory, relative to it."""
    return sorted(str(p.relative_to(run)) for p in run.rglob("*") if p.is_file())


@pytest.mark.parametrize("method,extra", [
    ("field", {}),
    ("hybrid", {}),
    ("centralized", {"planner": "rrt-connect", "planning_budget_s": 5.0}),
])
def test_simulate_writes_the_command_lines_run(tmp_path, scenes, binary, method, extra):
    scene = scenes / "scene1.json"
    run = certnav.simulate(scene, tmp_path / "py", method=method, robots=4, seed=3, **extra)
    argv = [binary, "-q", "simulate", str(scene), "--robots", "4", "--seed", "3", "--method", method, "--out", str(tmp_path / "cli")]
    if "planner" in extra:
        argv += ["--planner", extra["planner"], "--planning-budget", str(extra["planning_budget_s"])]
    cli = subprocess.run(argv, capture_output=True, text=True)
    assert run.exit_code == cli.returncode
    # What README says is equal, exactly: every file the same bytes but summary.json and manifest.json;
    # summary.json the same but for its costs and versions.tbb; manifest.json the same but for summary.json's
    # digest.
    assert files(run.path) == files(tmp_path / "cli")
    for name in files(run.path):
        if name not in ("summary.json", "manifest.json"):
            assert digest(run.path / name) == digest(tmp_path / "cli" / name), name
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert "tbb" in cli_summary["versions"] and "tbb" not in run.summary["versions"]
    assert without_machine(run.summary) == without_machine(cli_summary)
    manifest, cli_manifest = run.manifest, json.loads((tmp_path / "cli" / "manifest.json").read_text())
    assert manifest["outputs"].pop("summary.json") != cli_manifest["outputs"].pop("summary.json")
    assert manifest == cli_manifest  # inputs, invocation, version and every other output's digest


def test_trace_arrays_and_check(tmp_path, scenes):
    run = certnav.simulate(scenes / "scene1.json", tmp_path / "run", method="hybrid", robots=4, seed=1)
    assert run.status == "success" and run.exit_code == 0
    trace = run.trace()
    rows = len(trace.t)
    assert trace.robots == 4 and trace.x.shape == (rows, 4, 2) and trace.v.shape == (rows, 4, 2)
    assert np.all(np.diff(trace.t) >= 0.0)
    np.testing.assert_array_equal(trace.x[0], certnav.load_scene(str(scenes / "scene1.json")).starts[:4])
    assert set(trace.phase) == {"field", "escape"}  # the hybrid escaped at least once
    assert any(e["type"] == "escape_certified" for e in run.events())
    report = run.check()
    assert report.passed and report.status == "success" and not report.failing()
    # The export re-reads to the trace's positions, to the last digit, and is the command line's.
    exported = json.loads(run.export("json"))
    samples = exported["robots"][2]["samples"]
    np.testing.assert_array_equal(np.array(samples["x"]), trace.x[:, 2, 0])
    np.testing.assert_array_equal(np.array(samples["y"]), trace.x[:, 2, 1])
    assert len(exported["escapes"]) == run.summary["escapes"]
    with pytest.raises(certnav.InputError, match="format"):
        run.export("xml")
    # yaml is resampled at 10 Hz unless told otherwise (every=1: every row); the same as Trace.resample.
    resampled = json.loads(run.export("json", rate=10.0))["robots"][2]["samples"]
    fixed = trace.resample(0.1)
    np.testing.assert_allclose(np.array(resampled["x"][:-1]), fixed.x[:, 2, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.array(resampled["t"][:-1]), fixed.t, rtol=0, atol=1e-12)
    assert resampled["t"][-1] == trace.t[-1]  # and the last row
    poses = run.export("yaml").count("pose: ")
    assert poses == run.export("yaml", rate=10.0).count("pose: ")
    assert 2 * poses < run.export("yaml", every=1).count("pose: ")
    assert any(v.claim.startswith("summary.") for v in report.verdicts)


def test_check_rejects_an_edited_claim(tmp_path, scenes):
    run = certnav.simulate(scenes / "scene1.json", tmp_path / "run", method="field", robots=4, seed=1, timeout_s=3.0)
    assert run.check().all_hold
    summary = run.summary
    summary["min_clearance_obstacle_m"] = summary["min_clearance_obstacle_m"] + 0.25
    (run.path / "summary.json").write_text(json.dumps(summary, indent=2))
    report = certnav.check(run.path)
    assert not report.all_hold and not report.passed
    assert report.failing()


def test_a_check_report_is_true_only_when_it_passed(tmp_path, scenes):
    # Scene 1's field alone deadlocks: every claim holds, the run did not succeed.
    stuck = certnav.simulate(scenes / "scene1.json", tmp_path / "stuck", method="field", robots=4, seed=1)
    report = certnav.check(stuck.path)
    assert stuck.status == "deadlock" and report.all_hold and not report.passed
    assert not report and bool(report) is False
    assert repr(report).startswith(f"<certnav.CheckReport: FAILED, status deadlock, {len(report.verdicts)} verdicts, ")
    trace = stuck.trace()
    assert repr(trace) == f"<certnav.Trace: {len(trace.t)} rows, 4 robots, t 0 to {trace.t[-1]:.6g} s, phases field>"
    solved = certnav.simulate(scenes / "scene1.json", tmp_path / "solved", method="hybrid", robots=4, seed=1)
    assert certnav.check(solved.path) and solved.check().passed


def test_bad_requests_are_input_errors(tmp_path, scenes):
    with pytest.raises(certnav.InputError, match="method"):
        certnav.simulate(scenes / "scene1.json", tmp_path / "a", method="teleport")
    with pytest.raises(certnav.InputError, match="robots"):
        certnav.simulate(scenes / "scene1.json", tmp_path / "b", robots=13)
    with pytest.raises(certnav.InputError, match="timeout"):
        certnav.simulate(scenes / "scene1.json", tmp_path / "c", timeout_s=-1.0)
    with pytest.raises(certnav.InputError):
        certnav.Run(tmp_path)  # not a run directory
    assert not (tmp_path / "a").exists()  # nothing was written


def test_progress_lines_reach_python(tmp_path, scenes):
    lines = []
    certnav.simulate(scenes / "scene1.json", tmp_path / "run", robots=1, timeout_s=1.0, progress=lines.append)
    assert any("simulating 1 robots" in line for line in lines)


def test_a_scene_object_runs_as_its_copy(tmp_path, scenes, binary):
    scene = certnav.load_scene(str(scenes / "scene1.json"))
    scene.keep_first_robots(4)
    run = certnav.simulate(scene, tmp_path / "run", method="hybrid")
    assert run.exit_code == 0
    # The run's scene input is the copy it wrote beside it, holding what ran: four robots.
    copy = certnav.scene_copy_path(tmp_path / "run")
    assert copy == tmp_path / "run.scene.json"
    assert run.manifest["inputs"] == [{"role": "scene", "path": str(copy), "sha256": digest(copy)}]
    assert run.manifest["invocation"]["robots"] == 0
    assert len(json.loads((run.path / "scene.resolved.json").read_text())["robots"]) == 4
    assert certnav.load_scene(str(copy)).robot_count == 4
    assert certnav.check(run.path).passed
    # ... and the run is the command line's run of that file.
    cli = subprocess.run([binary, "-q", "simulate", str(copy), "--method", "hybrid", "--out", str(tmp_path / "cli")],
                         capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    for name in ("trace.csv.gz", "events.jsonl", "scene.resolved.json"):
        assert digest(run.path / name) == digest(tmp_path / "cli" / name), name


def test_a_scene_objects_copy_holds_every_value_so_it_reads_back_the_same_at_any_edition(tmp_path, scenes, binary):
    # The paper's gains (edition 2): the goal pull unbounded, goal_speed_m_s at its neutral value 0, which
    # today's edition would read as its bound of 0.5 m/s were the copy to leave it out.
    scene = certnav.load_scene(str(scenes / "scene1.json"), parameter_defaults=2)
    scene.keep_first_robots(2)
    run = certnav.simulate(scene, tmp_path / "run", method="field", timeout_s=2.0)
    copy = certnav.scene_copy_path(run.path)
    assert json.loads(copy.read_text())["parameters"]["field"]["goal_speed_m_s"] == 0.0
    assert certnav.check(run.path).all_hold  # (the copy re-read at the run's edition is the resolved scene)
    cli = subprocess.run([binary, "-q", "simulate", str(copy), "--method", "field", "--timeout", "2",
                          "--out", str(tmp_path / "cli")], capture_output=True, text=True)
    assert cli.returncode == run.exit_code, cli.stderr  # (1: a timeout, as the Python run's)
    assert digest(run.path / "trace.csv.gz") == digest(tmp_path / "cli" / "trace.csv.gz")


def test_a_scene_objects_copy_replaces_only_its_runs(tmp_path, scenes):
    scene = certnav.load_scene(str(scenes / "scene1.json"))
    scene.keep_first_robots(2)
    first = certnav.simulate(scene, tmp_path / "run", method="field", timeout_s=2.0)
    copy = certnav.scene_copy_path(first.path)
    before = digest(copy)
    with pytest.raises(certnav.InputError):  # refused: the previous run and its copy stay whole
        certnav.simulate(scene, tmp_path / "run", robots=3)
    assert digest(copy) == before and certnav.check(first.path).all_hold
    scene.keep_first_robots(1)  # the previous run's copy is this run's to replace
    again = certnav.simulate(scene, tmp_path / "run", method="field", timeout_s=2.0)
    assert certnav.load_scene(str(copy)).robot_count == 1 and again.check().all_hold
    notes = tmp_path / "notes.json"
    notes.write_text("{}\n")
    with pytest.raises(certnav.InputError, match="notes.json"):
        certnav.simulate(scene, tmp_path / "other", scene_file=notes)
    assert notes.read_text() == "{}\n" and not (tmp_path / "other").exists()
    with pytest.raises(TypeError, match="scene_file"):
        certnav.simulate(scenes / "scene1.json", tmp_path / "other", scene_file=notes)


def test_scene_ones_open_edge_is_one_warning_of_one_line(tmp_path, scenes):
    # Every warning shown (not only the first at a place): a run says it once, whatever its phases.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        certnav.simulate(scenes / "scene1.json", tmp_path / "run", method="hybrid", robots=4, seed=1, timeout_s=60.0)
    said = [w for w in caught if "free space reaches the workspace's edge" in str(w.message)]
    assert len(said) == 1, [str(w.message) for w in caught]
    assert said[0].category is UserWarning and "\n" not in str(said[0].message)
    assert said[0].filename == __file__  # (at the caller's line)


def test_arrival_times_makespan_and_flowtime(tmp_path, scenes):
    """A success's makespan is its end and its flowtime the sum of the first arrivals, each the time of the
    robot's arrival event; a run that did not succeed has neither, and a robot that never arrived no time."""
    run = certnav.simulate(scenes / "scene1.json", tmp_path / "run", method="hybrid", robots=4, seed=1)
    assert run.status == "success"
    first = {}
    for e in run.events():
        if e["type"] == "arrival":
            first.setdefault(e["robots"][0], e["t"])
    assert run.arrival_times == [first[i] for i in range(4)]
    assert run.makespan_s == run.summary["sim_time_s"] >= max(run.arrival_times)
    assert run.flowtime_s == sum(run.arrival_times)
    assert run.check()

    stopped = certnav.simulate(scenes / "scene1.json", tmp_path / "stopped", method="hybrid", robots=4, seed=1,
                               timeout_s=6.0)
    assert stopped.status == "timeout"
    assert stopped.makespan_s is None and stopped.flowtime_s is None
    assert None in stopped.arrival_times
    arrived = {e["robots"][0]: e["t"] for e in stopped.events() if e["type"] == "arrival"}
    assert stopped.arrival_times == [arrived.get(i) for i in range(4)]
    verdicts = {v.claim: v for v in stopped.check().verdicts}
    for claim in ("summary.arrival_t_s", "summary.makespan_s", "summary.flowtime_s"):
        assert verdicts[claim].holds and verdicts[claim].checked, verdicts[claim]
