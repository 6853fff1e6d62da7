"""certnav: certified multi-robot navigation, from Python.

The same C++ library as the ``certnav`` command line, so the same request gives the same numbers:

* scenes and ROS maps: :func:`load_scene`, :func:`scene_from_map`, :class:`World` (exact obstacle
  geometry: :meth:`World.distance`, :meth:`World.disc_clearance`);
* certified disc covers: :func:`build_cover`, :func:`certify_cover` (discs and bounds as NumPy arrays);
* exact tube certificates of escape paths: :func:`certify_tube`;
* closed-loop runs: :func:`simulate` writes the run directory ``certnav simulate`` writes and returns a
  :class:`Run` (its summary as a dict, its trace as NumPy arrays); :func:`check` is ``certnav check``.

Bad input raises :class:`InputError` (a ``ValueError``) with the command line's message, naming the file,
the field and what was expected (also as its attributes ``file``, ``field`` and ``expected``).
"""
from __future__ import annotations

import json
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

from . import _certnav
from ._certnav import (  # noqa: F401  (the public API)
    CoverCertificate,
    DiscCover,
    InputError,
    PreparedScene,
    Scene,
    TubeCertificate,
    World,
    __version__,
    build_cover,
    certify_cover,
    certify_tube,
    load_scene,
    scene_from_map,
)

METHODS = ("field", "hybrid", "centralized")


def scenes_dir() -> Path:
    """The bundled scenes: $CERTNAV_SCENES, else an installed prefix's share/certnav/scenes, else the
    source tree's scenes/ (as the command line looks for them)."""
    env = os.environ.get("CERTNAV_SCENES")
    if env:
        return Path(env)
    installed = Path(__file__).resolve().parents[4] / "share" / "certnav" / "scenes"
    if installed.is_dir():
        return installed
    return Path(_certnav._source_scenes_dir)


@dataclass
class Trace:
    """trace.csv(.gz) of a run: one row per accepted integrator step and per located root."""

    t: "numpy.ndarray"  # (rows,) seconds
    phase: "numpy.ndarray"  # (rows,) "field" or "escape"
    x: "numpy.ndarray"  # (rows, robots, 2) positions [m]
    v: "numpy.ndarray"  # (rows, robots, 2) velocities [m/s]

    @property
    def robots(self) -> int:
        return self.x.shape[1]


@dataclass
class Verdict:
    """One claim of a run as ``certnav check`` recomputed it; ``checked`` False means "not checked"."""

    claim: str
    holds: bool
    checked: bool
    detail: str


@dataclass
class CheckReport:
    """``certnav check``'s verdicts: ``passed`` is its exit code 0 (every claim holds and the run succeeded),
    and so is the report's truth value: ``assert certnav.check(run)`` fails for a run that failed, even when
    every claim holds (``all_hold``: a sound run that did not reach its goals, ``status`` says how it ended)."""

    passed: bool
    all_hold: bool
    status: Optional[str]
    verdicts: list = field(default_factory=list)

    def __bool__(self) -> bool:
        return self.passed

    def failing(self) -> list:
        """The claims that fail or were not checked."""
        return [v for v in self.verdicts if not (v.holds and v.checked)]


def check(run_dir, scenes=None) -> CheckReport:
    """Re-checks a run directory, trusting none of its claims (``certnav check RUN [--scenes DIR]``)."""
    report = _certnav._check(Path(run_dir), None if scenes is None else Path(scenes))
    verdicts = [Verdict(**v) for v in report["verdicts"]]
    return CheckReport(report["passed"], report["all_hold"], report["status"], verdicts)


def summary_without_costs(summary: dict) -> dict:
    """``summary`` without its costs (wall clocks, the right-hand-side call count): what two runs of one
    invocation must agree on byte for byte (the C++ ``summary_without_costs``, one list of cost keys)."""
    return json.loads(_certnav._summary_without_costs(json.dumps(summary)))


def summary_keys() -> list:
    """Every key summary.json may hold, as ``(path, role, checked_by)``: role ``"claim"`` (recomputed by
    ``certnav check``, by the verdict ``checked_by``), ``"measurement"``, ``"cost"`` (a measurement that differs
    between two runs of one invocation) or ``"schema"``."""
    return list(_certnav._summary_keys())


class Run:
    """A run directory (docs/run-format.md)."""

    def __init__(self, path, exit_code: Optional[int] = None):
        self.path = Path(path)
        if not (self.path / "summary.json").is_file():
            error = InputError(f"{self.path}: summary.json: expected a run directory")
            error.file, error.field, error.expected = str(self.path), "summary.json", "a run directory"
            raise error
        #: DESIGN §5's exit code of the run, when this process ran it
        self.exit_code = exit_code

    def _json(self, name: str) -> dict:
        with open(self.path / name, encoding="utf-8") as f:
            return json.load(f)

    @property
    def summary(self) -> dict:
        """summary.json (status, clearances, monitors, escapes, ...), read through the typed run record:
        a missing, mistyped or unknown field raises :class:`InputError` naming it."""
        return json.loads(_certnav._read_summary(self.path))

    @property
    def manifest(self) -> dict:
        return self._json("manifest.json")

    @property
    def status(self) -> str:
        return self.summary["status"]

    def events(self) -> list:
        """events.jsonl, one dict an event."""
        with open(self.path / "events.jsonl", encoding="utf-8") as f:
            return [json.loads(line) for line in f if line.strip()]

    def trace(self) -> Trace:
        """The trace as NumPy arrays (the same doubles ``certnav check`` reads)."""
        return Trace(**_certnav._read_trace(self.path))

    def check(self, scenes=None) -> CheckReport:
        return check(self.path, scenes)

    def export(self, format: str = "json", robots=(), every: int = 1) -> str:
        """``certnav export RUN --format csv|json|yaml``'s text (docs/export-format.md): per robot the
        time-stamped poses and velocities, each executed escape as a timed path; every number re-reads
        to the trace's double."""
        return _certnav._export(self.path, format, list(robots), every)

    def __repr__(self) -> str:
        return f"certnav.Run({str(self.path)!r})"


def scene_copy_path(out) -> Path:
    """Where :func:`simulate` writes a :class:`Scene` object's copy for the run directory ``out`` (unless
    given ``scene_file``): ``OUT.scene.json`` beside it, absolute."""
    out = Path(os.path.abspath(os.fspath(out)))
    return out.with_name(out.name + ".scene.json")


def simulate(
    scene,
    out,
    method: str = "field",
    robots: int = 0,
    seed: int = 1,
    timeout_s: Optional[float] = None,
    planning_budget_s: Optional[float] = None,
    law: str = "corrected",
    planner: str = "",
    plain_trace: bool = False,
    progress: Optional[Callable[[str], None]] = None,
    scene_file=None,
) -> Run:
    """One closed-loop run, as ``certnav simulate SCENE --out OUT --method ... --seed ...``: writes the
    same run directory (same seed, same bytes) and returns it. ``robots`` 0 keeps all the scene's robots;
    ``planner`` "" is the method's default (hybrid: "portfolio", centralized: "est"); "est" with the hybrid
    is the paper's Alg. 2. A map's warnings become Python warnings; ``progress`` hears the command line's progress lines.

    ``scene`` is a scene file (a path) or a :class:`Scene` object (say cut with ``keep_first_robots``). A
    Scene object is run as it is and written, when the run's outputs are, to ``scene_file`` (default
    :func:`scene_copy_path`: ``OUT.scene.json`` beside the run directory) as scene.resolved.json writes a
    scene (every value explicit, a map by absolute path): that file is the run's scene input in
    manifest.json, so ``certnav check`` verifies the run like any other, and the run is the one
    ``certnav simulate SCENE_FILE`` makes. ``scene_file`` may replace only the copy of the run
    directory ``out`` replaces or a file with the same bytes; any other file there is refused before any work."""
    if isinstance(scene, Scene):
        copy = scene_copy_path(out) if scene_file is None else Path(os.fspath(scene_file))
        scene_path, scene_value = str(copy), scene
    else:
        if scene_file is not None:
            raise TypeError("scene_file: only for a Scene object (a scene file is its own input), got a path as scene")
        scene_path, scene_value = os.fspath(scene), None
    result = _certnav._simulate(
        scene_path, scene_value, os.fspath(out), method, robots, seed, timeout_s, planning_budget_s, law, planner,
        plain_trace, progress, lambda line: warnings.warn(line, stacklevel=3),
    )
    return Run(out, result["exit_code"])
