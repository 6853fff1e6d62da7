"""Fixtures of the Python suite: the bundled scenes, the certnav binary to compare with, small scenes."""
import json
import os
from pathlib import Path

import pytest

import certnav


@pytest.fixture(scope="session")
def scenes() -> Path:
    return certnav.scenes_dir()


@pytest.fixture(scope="session")
def binary() -> str:
    """The certnav executable the module's results are compared with (ctest passes the build's)."""
    path = os.environ.get("CERTNAV_BINARY")
    if not path:
        pytest.skip("CERTNAV_BINARY is not set")
    return path


@pytest.fixture
def square_scene(tmp_path) -> Path:
    """A 10 m box with one 2 m square obstacle at the centre and two robots on either side of it."""
    scene = {
        "format": "certnav-scene/1",
        "name": "square",
        "workspace": {"min": [-5, -5], "max": [5, 5]},
        "obstacles": {"polygons": [{"outer": [[-1, -1], [1, -1], [1, 1], [-1, 1]]}]},
        "robots": [
            {"radius_m": 0.3, "start": [-3, 0], "goal": [3, 0.5]},
            {"radius_m": 0.3, "start": [3, -2], "goal": [-3, -2.5]},
        ],
    }
    path = tmp_path / "square.json"
    path.write_text(json.dumps(scene))
    return path
