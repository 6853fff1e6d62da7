"""The trace's arrays and their resampling to a fixed time step by the check's own interpolant."""
import numpy as np
import pytest

import certnav


def cubic_trace(times, phases=None) -> certnav.Trace:
    """Two robots moving along cubics (their own Hermite interpolants), rows at the given times."""
    t = np.asarray(times, dtype=float)
    c = np.array([[[1.0, -2.0], [0.5, 3.0]], [[0.3, 0.1], [-1.0, 0.2]],
                  [[-0.05, 0.02], [0.1, -0.3]], [[0.004, -0.001], [-0.02, 0.03]]])  # (power, robot, axis)
    x = sum(c[p] * t[:, None, None] ** p for p in range(4))
    v = sum(p * c[p] * t[:, None, None] ** (p - 1) for p in range(1, 4))
    phase = np.array(phases if phases is not None else ["field"] * len(t))
    return certnav.Trace(t, phase, x, v), c


def test_resample_is_the_hermite_interpolant_at_a_fixed_step():
    trace, c = cubic_trace([0.0, 0.013, 0.4, 0.41, 1.7, 2.9, 3.05])  # uneven, as an integrator steps
    fixed = trace.resample(0.25)
    np.testing.assert_allclose(fixed.t, np.arange(13) * 0.25)  # 0, 0.25, ..., 3.0 <= 3.05
    assert fixed.x.shape == (13, 2, 2) and fixed.v.shape == (13, 2, 2) and fixed.robots == 2
    s = fixed.t[:, None, None]
    # A cubic is its own cubic Hermite interpolant: positions and velocities are the cubic's.
    np.testing.assert_allclose(fixed.x, sum(c[p] * s ** p for p in range(4)), rtol=0, atol=1e-12)
    np.testing.assert_allclose(fixed.v, sum(p * c[p] * s ** (p - 1) for p in range(1, 4)), rtol=0, atol=1e-12)


def test_resample_keeps_rows_exactly_and_the_steps_phase():
    trace, _ = cubic_trace([0.0, 0.5, 1.0, 1.5], ["field", "field", "escape", "field"])
    fixed = trace.resample(0.5)
    np.testing.assert_array_equal(fixed.x, trace.x)  # every sample is a row: the row, bit for bit
    np.testing.assert_array_equal(fixed.v, trace.v)
    half = trace.resample(0.25)
    # (0.5, 1.0] was integrated in the escape (its end row's phase); a sample at a row's time has the row's.
    assert list(half.phase) == ["field", "field", "field", "escape", "escape", "field", "field"]


def test_resample_of_a_run(tmp_path, scenes):
    run = certnav.simulate(scenes / "scene1.json", tmp_path / "run", method="hybrid", robots=4, seed=1)
    trace = run.trace()
    assert trace.t.dtype == np.float64 and trace.x.dtype == np.float64 and trace.phase.dtype.kind == "U"
    fixed = trace.resample(0.1)
    assert fixed.t[0] == 0.0 and fixed.t[-1] <= trace.t[-1] < fixed.t[-1] + 0.1
    np.testing.assert_allclose(np.diff(fixed.t), 0.1, rtol=1e-9)
    np.testing.assert_array_equal(fixed.x[0], trace.x[0])
    assert set(fixed.phase) == {"field", "escape"}
    # Between rows the positions stay within the span of the neighbouring rows' motion (no overshoot of
    # the steps' size): each sample within max step length of its step's start row.
    b = np.searchsorted(trace.t, fixed.t, side="right").clip(1, len(trace.t) - 1)
    step = np.linalg.norm(trace.x[b] - trace.x[b - 1], axis=2).max()
    assert np.linalg.norm(fixed.x - trace.x[b - 1], axis=2).max() <= 2 * step
    for bad, error in ((0.0, ValueError), (-1.0, ValueError), ("0.1", TypeError)):
        with pytest.raises(error, match="dt"):
            trace.resample(bad)


def test_the_trace_documents_its_arrays():
    doc = certnav.Trace.__doc__
    for words in ("(rows,)", "(rows, robots, 2)", "seconds", "metres", "m/s", "resample"):
        assert words in doc, words
    assert "cubic Hermite" in certnav.Trace.resample.__doc__
