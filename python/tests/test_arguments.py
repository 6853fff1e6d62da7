"""A wrong argument is a TypeError (wrong type) or an InputError, a ValueError (wrong value), naming the Python
argument and what it expects: never pybind11's dump of every parameter, never the command line's flag."""
import numpy as np
import pytest

import certnav


def assert_names(error, argument: str):
    text = str(error)
    assert text.split(": ")[1 if isinstance(error, certnav.InputError) else 0] == argument, text
    assert "incompatible" not in text and "Invoked with" not in text, text
    assert " --" not in text, text  # (a command-line flag)


@pytest.mark.parametrize("arguments,error,argument", [
    ({"seed": -1}, ValueError, "seed"),
    ({"seed": 2**64}, ValueError, "seed"),
    ({"seed": 1.5}, TypeError, "seed"),
    ({"robots": "4"}, TypeError, "robots"),
    ({"robots": True}, TypeError, "robots"),
    ({"robots": -1}, ValueError, "robots"),
    ({"robots": 13}, ValueError, "robots"),  # (Scene 1 has 12: the library's check, renamed)
    ({"timeout_s": -1.0}, ValueError, "timeout_s"),
    ({"timeout_s": 0}, ValueError, "timeout_s"),
    ({"timeout_s": float("nan")}, ValueError, "timeout_s"),
    ({"timeout_s": "3"}, TypeError, "timeout_s"),
    ({"planning_budget_s": -2.0}, ValueError, "planning_budget_s"),
    ({"method": 3}, TypeError, "method"),
    ({"method": "teleport"}, ValueError, "method"),
    ({"law": None}, TypeError, "law"),
    ({"planner": "dijkstra", "method": "hybrid"}, ValueError, "planner"),
    ({"plain_trace": "yes"}, TypeError, "plain_trace"),
    ({"progress": "print"}, TypeError, "progress"),
])
def test_a_bad_simulate_argument_is_named(tmp_path, scenes, arguments, error, argument):
    with pytest.raises(error) as caught:
        certnav.simulate(scenes / "scene1.json", tmp_path / "run", **arguments)
    assert_names(caught.value, argument)
    if isinstance(caught.value, certnav.InputError):
        assert caught.value.field == argument
    assert not (tmp_path / "run").exists()


def test_bad_scene_and_out_arguments_are_named(tmp_path, scenes):
    with pytest.raises(TypeError) as caught:
        certnav.simulate(3, tmp_path / "run")
    assert_names(caught.value, "scene")
    with pytest.raises(TypeError) as caught:
        certnav.simulate(scenes / "scene1.json", 4)
    assert_names(caught.value, "out")
    (tmp_path / "file").write_text("x")
    with pytest.raises(certnav.InputError) as caught:
        certnav.simulate(scenes / "scene1.json", tmp_path / "file")
    assert_names(caught.value, "out")
    scene = certnav.load_scene(scenes / "scene1.json")  # (a pathlib.Path)
    scene.keep_first_robots(2)
    with pytest.raises(certnav.InputError) as caught:
        certnav.simulate(scene, tmp_path / "run", robots=3)
    assert_names(caught.value, "robots")


def test_bad_arguments_of_the_geometry_are_named(square_scene):
    with pytest.raises(TypeError) as caught:
        certnav.World(str(square_scene))  # a path where a Scene goes
    assert_names(caught.value, "scene")
    assert "load_scene" in str(caught.value)
    with pytest.raises(TypeError) as caught:
        certnav.PreparedScene(None)
    assert_names(caught.value, "scene")
    scene = certnav.load_scene(square_scene)
    for n, error in (("2", TypeError), (2.0, TypeError), (0, ValueError), (-1, ValueError), (3, ValueError)):
        with pytest.raises(error) as caught:
            scene.keep_first_robots(n)
        assert_names(caught.value, "n")
    scene.keep_first_robots(np.int64(1))
    assert scene.robot_count == 1
    world = certnav.World(certnav.load_scene(square_scene))
    with pytest.raises(TypeError) as caught:
        certnav.build_cover(square_scene)
    assert_names(caught.value, "world")
    with pytest.raises(ValueError) as caught:
        certnav.build_cover(world, epsilon_m=0.0)
    assert_names(caught.value, "epsilon_m")
    with pytest.raises(TypeError) as caught:
        certnav.certify_cover(world, [])
    assert_names(caught.value, "cover")
    path = np.array([[[-3.0, -3.0]], [[3.0, -3.0]]])
    radii = np.array([0.3, 0.3])
    for arguments, error, argument in (
        ({"moving": [2]}, ValueError, "moving[0]"),
        ({"moving": "0"}, TypeError, "moving"),
        ({"moving": [0], "stationary": [0]}, ValueError, "stationary"),
        ({"moving": [0], "rho_m": -0.05}, ValueError, "rho_m"),
        ({"moving": [0], "path": "straight"}, TypeError, "path"),
    ):
        call = {"path": path, "radii": radii, "rho_m": 0.05, **arguments}
        with pytest.raises(error) as caught:
            certnav.certify_tube(world, **call)
        assert_names(caught.value, argument)
    # The native function refuses an index outside the radii itself (it would read past them).
    with pytest.raises(ValueError, match="moving: expected indices into radii"):
        certnav._certnav.certify_tube(world, [2], path, radii, rho_m=0.05)


def test_bad_arguments_of_runs_are_named(tmp_path, scenes):
    run = certnav.simulate(scenes / "scene1.json", tmp_path / "run", robots=1, timeout_s=1.0)
    with pytest.raises(TypeError) as caught:
        certnav.check(3)
    assert_names(caught.value, "run_dir")
    assert certnav.check(run).all_hold  # (a Run is a run directory)
    with pytest.raises(TypeError) as caught:
        certnav.load_scene(None)
    assert_names(caught.value, "path")
    for edition in (0, 99):  # (an edition of the defaults that does not exist)
        with pytest.raises(ValueError) as caught:
            certnav.load_scene(scenes / "scene1.json", parameter_defaults=edition)
        assert_names(caught.value, "parameter_defaults")
    with pytest.raises(ValueError) as caught:
        run.export("json", every=0)
    assert_names(caught.value, "every")
    for rate in (0, -1.0, float("nan")):
        with pytest.raises(ValueError) as caught:
            run.export("yaml", rate=rate)
        assert_names(caught.value, "rate")
    with pytest.raises(ValueError) as caught:
        run.export("yaml", every=2, rate=5.0)
    assert_names(caught.value, "rate")
    with pytest.raises(TypeError) as caught:
        run.export(format=None)
    assert_names(caught.value, "format")
