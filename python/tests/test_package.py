"""What the package declares: its version and its one Python dependency, NumPy, which it asks for by name."""
import importlib.metadata
import os
import subprocess
import sys

import certnav


def test_the_distribution_declares_numpy():
    assert importlib.metadata.version("certnav") == certnav.__version__
    assert importlib.metadata.requires("certnav") == ["numpy"]
    # (the dist-info that describes this very package, beside it)
    here = importlib.metadata.distribution("certnav").locate_file("certnav/__init__.py")
    assert os.path.samefile(here, certnav.__file__)


def test_without_numpy_the_import_says_what_is_missing():
    code = "import sys; sys.modules['numpy'] = None\nimport certnav"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=os.environ)
    assert result.returncode != 0
    assert "certnav needs NumPy" in result.stderr and "python3-numpy" in result.stderr
