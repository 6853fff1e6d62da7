"""Scenes, maps, exact clearance, certified covers and tube certificates through the Python module."""
import json
import math
import subprocess

import numpy as np
import pytest

import certnav


def test_version_is_the_command_lines(binary):
    out = subprocess.run([binary, "--version"], capture_output=True, text=True, check=True).stdout
    assert out.strip() == certnav.__version__


def test_scene_arrays(scenes):
    scene = certnav.load_scene(str(scenes / "scene1.json"))
    assert scene.name == "scene1"
    assert scene.robot_count == 12
    assert scene.starts.shape == (12, 2) and scene.goals.shape == (12, 2)
    np.testing.assert_array_equal(scene.radii, np.full(12, 0.3))
    # Each robot goes to the diametrically opposite point.
    np.testing.assert_allclose(scene.goals, -scene.starts, atol=1e-15)
    scene.keep_first_robots(4)
    assert scene.robot_count == 4
    assert scene.to_json()["robots"][0]["radius_m"] == 0.3


def test_bad_scene_is_an_input_error_naming_file_and_field(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "certnav-scene/1", "name": "x", "workspace": {"min": [0, 0], "max": [1, 1]},
                               "robots": [{"radius_m": -1, "start": [0.5, 0.5], "goal": [0.5, 0.5]}]}))
    with pytest.raises(certnav.InputError) as caught:
        certnav.load_scene(str(bad))
    assert isinstance(caught.value, ValueError)
    assert str(bad) in str(caught.value) and "radius_m" in str(caught.value)
    assert caught.value.file == str(bad)
    assert "radius_m" in caught.value.field


def test_missing_map_is_an_input_error(tmp_path):
    with pytest.raises(certnav.InputError, match="nowhere.yaml"):
        certnav.World(certnav.scene_from_map(str(tmp_path / "nowhere.yaml")))


def test_exact_clearance_of_points_and_discs(square_scene):
    world = certnav.World(certnav.load_scene(str(square_scene)))
    np.testing.assert_array_equal(world.workspace, [[-5, -5], [5, 5]])
    assert world.contains(0.0, 0.0) and not world.contains(2.0, 0.0)
    lower, upper = world.distance(np.array([[3.0, 0.0], [0.0, 0.0], [4.0, 5.0]]))
    # dist((3, 0), square) = 2 and dist((4, 5), square) = 5 exactly; inside the obstacle the distance is 0.
    assert lower[0] <= 2.0 <= upper[0] and upper[0] - lower[0] < 1e-12
    assert lower[1] == 0.0 and upper[1] == 0.0
    assert lower[2] <= 5.0 <= upper[2]
    lo, up = world.disc_clearance(np.array([[3.0, 0.0], [1.2, 0.0]]), np.array([0.5, 0.5]))
    assert lo[0] <= 1.5 <= up[0]
    assert up[1] < 0.0  # a disc overlapping the obstacle has a negative clearance
    with pytest.raises(ValueError, match="radii"):
        world.disc_clearance(np.array([[3.0, 0.0]]), np.array([0.5, 0.5]))


def test_certified_cover_of_a_ros_map(scenes):
    yaml = sorted((scenes / "maps" / "willow-garage").glob("*.yaml"))[0]
    world = certnav.World(certnav.scene_from_map(str(yaml)))
    assert world.segments.shape[1] == 4 and len(world.segments) > 100
    cover = certnav.build_cover(world, epsilon_m=0.1)
    assert len(cover) > 0 and cover.centers.shape == (len(cover), 2) and cover.radii.shape == (len(cover),)
    certificate = certnav.certify_cover(world, cover)
    assert certificate.certified and certificate.failure is None
    assert 0.0 < certificate.hausdorff_bound_m <= 0.1 + 1e-12
    assert certificate.disc_bounds.max() == certificate.hausdorff_bound_m


def test_an_uncertifiable_cover_is_reported(square_scene):
    world = certnav.World(certnav.load_scene(str(square_scene)))
    good = certnav.build_cover(world, epsilon_m=0.05)
    # The same discs against a bigger obstacle: they no longer cover its boundary.
    bigger = square_scene.parent / "bigger.json"
    scene = json.loads(square_scene.read_text())
    scene["obstacles"]["polygons"][0]["outer"] = [[-1.5, -1.5], [1.5, -1.5], [1.5, 1.5], [-1.5, 1.5]]
    scene["robots"] = []
    bigger.write_text(json.dumps(scene))
    certificate = certnav.certify_cover(certnav.World(certnav.load_scene(str(bigger))), good)
    assert not certificate.certified and certificate.failure is not None


def test_tube_certificate(square_scene):
    world = certnav.World(certnav.load_scene(str(square_scene)))
    radii = np.array([0.3, 0.3])
    clear = np.array([[[-3.0, -3.0]], [[3.0, -3.0]]])  # below the square: 2 m of room
    ok = certnav.certify_tube(world, [0], clear, radii, rho_m=0.05, stationary=[1], stationary_positions=np.array([[3.0, 3.0]]))
    assert ok.certified and ok.min_margin_m > 0.0 and ok.segment_count == 1
    assert ok.to_json()["verdict"] == "certified"
    through = np.array([[[-3.0, 0.0]], [[3.0, 0.0]]])  # straight through the obstacle
    bad = certnav.certify_tube(world, [0], through, radii, rho_m=0.05, stationary=[1], stationary_positions=np.array([[3.0, 3.0]]))
    assert not bad.certified and bad.worst["kind"] == "obstacle" and bad.min_margin_m < 0.0
    assert float(bad.to_json()["tau_m"]) == math.sqrt(2) * 0.05  # (an exact decimal string)
    with pytest.raises(ValueError, match="path"):
        certnav.certify_tube(world, [0, 1], clear, radii, rho_m=0.05)


def test_reprs_say_what_each_object_is(square_scene, scenes):
    scene = certnav.load_scene(square_scene)
    assert repr(scene) == (f"<certnav.Scene 'square': 2 robots, workspace [-5, -5] to [5, 5] m, 1 polygon, "
                           f"from {str(square_scene)!r}>")
    scene.keep_first_robots(1)
    assert "'square': 1 robot," in repr(scene)
    world = certnav.World(scene)
    assert repr(world) == "<certnav.World: workspace [-5, -5] to [5, 5] m, 4 boundary segments>"
    mapped = certnav.scene_from_map(str(scenes / "maps" / "willow-garage" / "willow-full.yaml"))
    assert "0 robots, ROS map '" in repr(mapped) and "willow-full.yaml" in repr(mapped)
    cover = certnav.build_cover(world, epsilon_m=0.05)
    assert repr(cover) == f"<certnav.DiscCover: {len(cover)} discs (0 exact circles), epsilon 0.05 m>"
    proof = certnav.certify_cover(world, cover)
    assert repr(proof).startswith("<certnav.CoverCertificate: certified, Hausdorff error <= ")
    radii = np.array([0.3, 0.3])
    ok = certnav.certify_tube(world, [0], np.array([[[-3.0, -3.0]], [[3.0, -3.0]]]), radii, rho_m=0.05)
    assert repr(ok).startswith("<certnav.TubeCertificate: certified, 1 segment, 1 robot moving, min margin ")
    bad = certnav.certify_tube(world, [0], np.array([[[-3.0, 0.0]], [[3.0, 0.0]]]), radii, rho_m=0.05)
    assert repr(bad).startswith("<certnav.TubeCertificate: REJECTED,") and "(obstacle, robot 0, segment " in repr(bad)
    prepared = certnav.PreparedScene(certnav.load_scene(square_scene))
    assert repr(prepared).startswith("<certnav.PreparedScene 'square': 2 robots, cover of ")
    assert "object at 0x" not in repr(prepared.world) and "object at 0x" not in repr(prepared.scene)
