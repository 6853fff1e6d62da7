"""certnav: certified multi-robot navigation, from Python.

The same C++ library as the ``certnav`` command line, so the same request gives the same numbers:

* scenes and ROS maps: :func:`load_scene`, :func:`scene_from_map` (a :class:`Scene`), :class:`World` (its
  exact obstacle geometry: :meth:`World.distance`, :meth:`World.disc_clearance`), :class:`PreparedScene`;
* certified disc covers: :func:`build_cover` (a :class:`DiscCover`), :func:`certify_cover` (a
  :class:`CoverCertificate`), discs and bounds as NumPy arrays;
* exact tube certificates of escape paths: :func:`certify_tube` (a :class:`TubeCertificate`);
* closed-loop runs: :func:`simulate` (of a scene file or a :class:`Scene`) writes the run directory
  ``certnav simulate`` writes and returns a :class:`Run` (its summary as a dict, its :class:`Trace` as NumPy
  arrays); :func:`check` is ``certnav check``, a :class:`CheckReport` of :class:`Verdict` s, true when it
  passed.

A wrong argument raises ``TypeError`` (its type) or :class:`InputError` (its value), naming the argument.
Bad input raises :class:`InputError` (a ``ValueError``) with the command line's message, naming the file,
the field and what was expected (also as its attributes ``file``, ``field`` and ``expected``).
"""
from __future__ import annotations

import json
import math
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from collections.abc import Callable

try:
    import numpy as np
except ImportError as missing:  # (before the native module, which needs NumPy only once it makes an array)
    raise ImportError("certnav needs NumPy (Debian: apt-get install python3-numpy; pip: numpy), which this Python "
                      "cannot import: " + str(missing)) from missing

from . import _arguments, _certnav
from ._certnav import (  # noqa: F401  (the public API)
    CoverCertificate,
    DiscCover,
    InputError,
    PreparedScene,
    Scene,
    TubeCertificate,
    World,
    __version__,
)

__all__ = [
    # scenes, maps and their geometry
    "Scene", "World", "PreparedScene", "load_scene", "scene_from_map", "scenes_dir",
    # certified disc covers and tube certificates
    "DiscCover", "CoverCertificate", "TubeCertificate", "build_cover", "certify_cover", "certify_tube",
    # runs and their check
    "simulate", "scene_copy_path", "Run", "Trace", "check", "CheckReport", "Verdict",
    "summary_without_costs", "summary_keys",
    # errors and names
    "InputError", "METHODS", "LAWS", "PLANNERS", "__version__",
]

#: simulate's methods: the potential field alone, the paper's hybrid, the centralized baseline
METHODS = ("field", "hybrid", "centralized")
#: simulate's control laws: DESIGN's corrected law, the paper's printed (wrong) one
LAWS = ("corrected", "printed")
#: simulate's planners ("" is the method's default: the hybrid's portfolio, the centralized baseline's est)
PLANNERS = ("portfolio", "est", "rrt-connect")


def load_scene(path, parameter_defaults: int | None = None) -> Scene:
    """Reads and checks a scene file (docs/scene-format.md); :class:`InputError` names the file and the field.
    The parameters the file leaves out take the defaults of edition ``parameter_defaults`` (1 to today's, the
    default; the command line's ``--parameter-defaults``)."""
    if parameter_defaults is None:
        return _certnav.load_scene(_arguments.path(path, "path"))
    edition = _arguments.whole(parameter_defaults, "parameter_defaults", 1, _certnav._parameter_defaults,
                               "an edition of the parameters' defaults")
    return _certnav.load_scene(_arguments.path(path, "path"), edition)


def scene_from_map(yaml) -> Scene:
    """A scene that is just a ROS ``map_server`` map (its ``.yaml``): no robots, no crop."""
    return _certnav.scene_from_map(_arguments.path(yaml, "yaml"))


def build_cover(world: World, epsilon_m: float = 0.05, max_depth_m: float = 1.0, wide_discs: bool = True) -> DiscCover:
    """Places discs covering every boundary segment of ``world``'s obstacles with a one-sided Hausdorff error
    of at most ``epsilon_m`` metres, centres at most ``max_depth_m`` inside the obstacles; certify the result
    with :func:`certify_cover`."""
    _arguments.instance(world, "world", World, "a certnav.World (certnav.World(scene))")
    return _certnav.build_cover(
        world,
        _arguments.positive(epsilon_m, "epsilon_m", "metres"),
        _arguments.positive(max_depth_m, "max_depth_m", "metres"),
        _arguments.flag(wide_discs, "wide_discs"),
    )


def certify_cover(world: World, cover: DiscCover) -> CoverCertificate:
    """Proves with exact arithmetic that ``cover`` covers every boundary segment of ``world``'s obstacles and
    bounds its one-sided Hausdorff error, independently of how the discs were placed."""
    _arguments.instance(world, "world", World, "a certnav.World (certnav.World(scene))")
    _arguments.instance(cover, "cover", DiscCover, "a certnav.DiscCover (certnav.build_cover(world))")
    return _certnav.certify_cover(world, cover)


def _array(value, name: str, expected: str):
    if value is None:
        return None
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise _arguments.wrong_type(name, expected, value) from None


def certify_tube(world: World, moving, path, radii, rho_m: float, tau_m: float | None = None, stationary=(),
                 stationary_positions=None, workspace=None) -> TubeCertificate:
    """Certifies a joint polygonal path of the robots ``moving`` (indices into ``radii``) with exact arithmetic:
    ``path`` has shape (waypoints, len(moving), 2) in metres; ``radii`` is every robot's radius [m], by robot
    index; ``rho_m`` the funnel half-width and ``tau_m`` the tube's clearance requirement (default
    sqrt(2) rho_m, DESIGN 1.4); the robots ``stationary`` stand at ``stationary_positions`` (len(stationary), 2);
    ``workspace`` [[min x, min y], [max x, max y]] defaults to the world's."""
    _arguments.instance(world, "world", World, "a certnav.World (certnav.World(scene))")
    radii = _array(radii, "radii", "an array of radii in metres, one per robot")
    count = len(radii) if radii.ndim == 1 else None
    moving = _arguments.indices(moving, "moving", count)
    stationary = _arguments.indices(stationary, "stationary", count)
    if set(moving) & set(stationary):
        raise _arguments.bad_value("stationary", "robots that are not moving", sorted(set(moving) & set(stationary)))
    return _certnav.certify_tube(
        world, moving, _array(path, "path", "an array of shape (waypoints, len(moving), 2)"), radii,
        _arguments.positive(rho_m, "rho_m", "metres"), _arguments.optional_positive(tau_m, "tau_m", "metres"),
        stationary, _array(stationary_positions, "stationary_positions", "an array of shape (len(stationary), 2)"),
        _array(workspace, "workspace", "[[min x, min y], [max x, max y]]"),
    )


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
    """A run's trace (trace.csv or trace.csv.gz, docs/run-format.md) as NumPy arrays: one row per accepted
    integrator step and per root the integrator located, so the rows are **not** evenly spaced in time
    (:meth:`resample` gives a fixed step). Row 0 is the starts at rest at t = 0; ``t`` increases.

    * ``t``: float64, shape (rows,), seconds since the start;
    * ``phase``: str, shape (rows,), ``"field"`` (the potential field drives every robot) or ``"escape"``
      (robots track a certified escape path), the phase of the step ending at the row;
    * ``x``: float64, shape (rows, robots, 2), each robot's position (x, y) in metres, in the scene's frame;
    * ``v``: float64, shape (rows, robots, 2), each robot's velocity in m/s.
    """

    t: np.ndarray
    phase: np.ndarray
    x: np.ndarray
    v: np.ndarray

    @property
    def robots(self) -> int:
        """The number of robots."""
        return self.x.shape[1]

    def resample(self, dt: float) -> "Trace":
        """The trace at t = 0, dt, 2 dt, ... up to its last row (never past it), as a :class:`Trace` of the same
        robots, by the interpolant ``certnav check`` replays between two rows: per step, the cubic Hermite
        polynomial of the rows' positions and velocities (x and v matched at both ends). The velocities
        returned are that polynomial's derivative (a quadratic per step), so ``v`` is dx/dt of the ``x``
        returned and equals the trace's v at a row. A sample at a row's time is that row (its x, v and phase
        exactly); any other has the phase of the step it lies in (its end row's). ``dt`` in seconds, > 0."""
        dt = _arguments.positive(dt, "dt", "seconds")
        t = np.asarray(self.t, dtype=float)
        if len(t) < 2:
            keep = t == 0.0
            return Trace(t[keep], np.asarray(self.phase)[keep], self.x[keep], self.v[keep])
        k = np.arange(math.ceil(t[0] / dt), math.floor(t[-1] / dt) + 1)
        samples = k * dt
        samples = samples[(samples >= t[0]) & (samples <= t[-1])]
        # The step [t_a, t_b] of each sample: t_a <= s < t_b, the last step for s = t[-1].
        b = np.clip(np.searchsorted(t, samples, side="right"), 1, len(t) - 1)
        a = b - 1
        h = t[b] - t[a]
        tau = np.divide(samples - t[a], h, out=np.ones_like(h), where=h > 0.0)[:, None, None]
        hh = h[:, None, None]
        xa, xb, va, vb = self.x[a], self.x[b], self.v[a], self.v[b]
        # Hermite basis in tau = (s - t_a) / h; at tau 0 and 1 every term but the row's vanishes exactly.
        x = ((2 * tau - 3) * tau * tau + 1) * xa + ((tau - 2) * tau + 1) * tau * hh * va \
            + (3 - 2 * tau) * tau * tau * xb + (tau - 1) * tau * tau * hh * vb
        v = np.divide(6 * tau * (tau - 1), hh, out=np.zeros_like(tau), where=hh > 0.0) * (xa - xb) \
            + ((3 * tau - 4) * tau + 1) * va + (3 * tau - 2) * tau * vb
        row = np.where(tau[:, 0, 0] == 0.0, a, b)  # (the row a sample at a row's time is)
        return Trace(samples, np.asarray(self.phase)[row], x, v)

    def __repr__(self) -> str:
        span = f", t {self.t[0]:.6g} to {self.t[-1]:.6g} s" if len(self.t) else ""
        phases = ", ".join(dict.fromkeys(str(p) for p in self.phase))
        return f"<certnav.Trace: {len(self.t)} rows, {self.robots} robots{span}, phases {phases or 'none'}>"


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
    status: str | None
    verdicts: list = field(default_factory=list)

    def __bool__(self) -> bool:
        """``passed``: true only when every claim holds and the run succeeded."""
        return self.passed

    def __repr__(self) -> str:
        failing = self.failing()
        claims = ("every claim holds" if not failing else
                  f"{len(failing)} failing or not checked: " + ", ".join(v.claim for v in failing[:4])
                  + (", ..." if len(failing) > 4 else ""))
        return (f"<certnav.CheckReport: {'passed' if self.passed else 'FAILED'}, status {self.status}, "
                f"{len(self.verdicts)} verdicts, {claims}>")

    def failing(self) -> list:
        """The claims that fail or were not checked."""
        return [v for v in self.verdicts if not (v.holds and v.checked)]


def check(run_dir, scenes=None) -> CheckReport:
    """Re-checks a run directory, trusting none of its claims (``certnav check RUN [--scenes DIR]``); ``run_dir``
    is a path or a :class:`Run`."""
    if isinstance(run_dir, Run):
        run_dir = run_dir.path
    report = _certnav._check(Path(_arguments.path(run_dir, "run_dir")),
                             None if scenes is None else Path(_arguments.path(scenes, "scenes")))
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
    """A run directory (docs/run-format.md): :func:`simulate` returns one, ``Run(path)`` opens one (an
    :class:`InputError` when ``path`` holds no summary.json). ``path`` is the directory, ``exit_code`` the
    run's exit code when this process ran it (else None)."""

    def __init__(self, path, exit_code: int | None = None):
        self.path = Path(_arguments.path(path, "path"))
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
        """manifest.json: the invocation, and the SHA-256 of every input read and every output written."""
        return self._json("manifest.json")

    @property
    def status(self) -> str:
        """How the run ended (summary.json's status): success, deadlock, timeout, unsafe or integrator_failure
        (docs/run-format.md)."""
        return self.summary["status"]

    @property
    def arrival_times(self) -> list:
        """Each robot's arrival_t_s, in robot order: the simulated time it first came within its goal tolerance
        (its ``arrival`` event), ``None`` for a robot that never arrived (docs/run-format.md)."""
        return [robot["arrival_t_s"] for robot in self.summary["robots"]]

    @property
    def makespan_s(self) -> float | None:
        """The simulated time the run succeeded, every robot within its goal tolerance at once (summary.json's
        makespan_s: not the last first arrival, since a robot may be pushed out again); ``None`` unless the
        status is success."""
        return self.summary["makespan_s"]

    @property
    def flowtime_s(self) -> float | None:
        """The sum of the robots' arrival times (summary.json's flowtime_s); ``None`` unless the run succeeded."""
        return self.summary["flowtime_s"]

    def events(self) -> list:
        """events.jsonl, one dict an event."""
        with open(self.path / "events.jsonl", encoding="utf-8") as f:
            return [json.loads(line) for line in f if line.strip()]

    def trace(self) -> Trace:
        """The trace as NumPy arrays (the same doubles ``certnav check`` reads)."""
        return Trace(**_certnav._read_trace(self.path))

    def check(self, scenes=None) -> CheckReport:
        """:func:`check` of this run directory."""
        return check(self.path, scenes)

    def export(self, format: str = "json", robots=(), every: int | None = None, rate: float | None = None) -> str:
        """``certnav export RUN --format csv|json|yaml``'s text (docs/export-format.md): per robot the
        time-stamped poses and velocities, each executed escape as a timed path; every number re-reads
        to the trace's double. Which samples, as on the command line: ``rate`` (Hz) resamples the trace
        at t = k / rate and its last row (the cubic Hermite interpolant of the rows, as
        :meth:`Trace.resample`); ``every`` keeps rows 0, K, 2K, ... and the last (``every=1``: every row,
        the full resolution); with neither, csv and json keep every row and yaml is resampled at 10 Hz."""
        format = _arguments.text(format, "format", "a format's name, one of csv, json, yaml")
        robots = _arguments.indices(robots, "robots")
        every = None if every is None else _arguments.whole(every, "every", 1, what="a whole number of rows")
        rate = _arguments.optional_positive(rate, "rate", "samples per second")
        if every is not None and rate is not None:
            raise _arguments.bad_value("rate", "either every or rate, not both", rate)
        return _certnav._export(self.path, format, robots, every, rate)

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
    timeout_s: float | None = None,
    planning_budget_s: float | None = None,
    law: str = "corrected",
    planner: str = "",
    plain_trace: bool = False,
    progress: Callable[[str], None] | None = None,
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
    out = _arguments.path(out, "out")
    method = _arguments.text(method, "method", "a method name, one of " + ", ".join(METHODS))
    robots = _arguments.whole(robots, "robots", 0, what="a robot count (0 keeps all the scene's robots)")
    seed = _arguments.whole(seed, "seed", 0, 2**64 - 1, what="a seed")
    timeout_s = _arguments.optional_positive(timeout_s, "timeout_s", "seconds")
    planning_budget_s = _arguments.optional_positive(planning_budget_s, "planning_budget_s", "seconds")
    law = _arguments.text(law, "law", "a control law's name, one of " + ", ".join(LAWS))
    planner = _arguments.text(planner, "planner", "a planner's name, one of \"\" (the method's default), " + ", ".join(PLANNERS))
    plain_trace = _arguments.flag(plain_trace, "plain_trace")
    progress = _arguments.optional_callable(progress, "progress", "a callable taking one str, or None")
    if isinstance(scene, Scene):
        if robots > scene.robot_count:
            raise _arguments.bad_value(
                "robots", f"a robot count in [0, {scene.robot_count}] (0 keeps all the scene's robots)", robots)
        copy = scene_copy_path(out) if scene_file is None else _arguments.path(scene_file, "scene_file")
        scene_path, scene_value = str(copy), scene
    elif isinstance(scene, (str, os.PathLike)):
        if scene_file is not None:
            raise TypeError("scene_file: only for a Scene object (a scene file is its own input), got a path as scene")
        scene_path, scene_value = _arguments.path(scene, "scene"), None
    else:
        raise _arguments.wrong_type("scene", "a scene file (str or os.PathLike) or a certnav.Scene", scene)
    try:
        result = _certnav._simulate(
            scene_path, scene_value, out, method, robots, seed, timeout_s, planning_budget_s, law, planner,
            plain_trace, progress, lambda line: warnings.warn(line, stacklevel=3),
        )
    except InputError as error:
        renamed = _arguments.renamed(error)
        if renamed is error:
            raise
        raise renamed from None
    return Run(out, result["exit_code"])
