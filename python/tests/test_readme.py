"""Every Python snippet of README.md runs as written, from a folder that holds the scenes where the
repository root does (the installed scenes under the package test), so the README cannot use a variable
it never defines or an argument the API does not take."""
import re
from pathlib import Path

import pytest

import certnav

README = Path(__file__).resolve().parents[2] / "README.md"


def snippets() -> list:
    """(first line, code) of every ```python block."""
    text = README.read_text(encoding="utf-8")
    return [(text[:m.start()].count("\n") + 2, m.group(1)) for m in re.finditer(r"```python\n(.*?)```", text, re.S)]


def test_the_readme_has_python_snippets():
    assert snippets(), f"{README} has no ```python block"


@pytest.mark.parametrize("line,code", snippets(), ids=[f"README.md:{line}" for line, _ in snippets()])
def test_a_readme_snippet_runs_as_written(tmp_path, monkeypatch, line, code):
    (tmp_path / "scenes").symlink_to(certnav.scenes_dir(), target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    # (compiled at its own line of README.md, so that a failure's traceback points there)
    exec(compile("\n" * (line - 1) + code, str(README), "exec"), {"__name__": "readme"})
