"""``core.retiming.timing_through``: the timing re-solved so the object is at a fraction of its
path at a frame. Checked by evaluating the result, against scipy's constrained minimiser for the
least change, and by hand for the kinds and the refusals."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from core.paths import make_path
from core.retiming import timing_through
from core.timing import EaseTiming, PairTiming, TrackTiming
from core.track import Track

FAMILIES = {"sine_cruise": ("k1", "k2"), "constant_acceleration": ("t1", "t2")}


def _oracle(kind: str, start: float, end: float, p0, frame: float, target: float):
    """The least change of the two parameters (scipy SLSQP): min |p − p0|² with s(frame) on the
    target and 0 ≤ p1 ≤ p2 ≤ 1."""
    names = FAMILIES[kind]

    def s(p):
        a, b = np.clip(p, 0.0, 1.0)
        b = max(a, b)
        return float(
            EaseTiming(kind, start, end, **dict(zip(names, (a, b), strict=True))).evaluate(frame)
        )

    result = minimize(
        lambda p: float(np.sum((p - p0) ** 2)),
        np.asarray(p0, dtype=float),
        method="SLSQP",
        bounds=[(0.0, 1.0), (0.0, 1.0)],
        constraints=[
            {"type": "eq", "fun": lambda p: s(p) - target},
            {"type": "ineq", "fun": lambda p: p[1] - p[0]},
        ],
        options={"ftol": 1e-14, "maxiter": 200},
    )
    return result.x if result.success and abs(s(result.x) - target) < 1e-7 else None


@settings(max_examples=40)
@given(
    st.sampled_from(sorted(FAMILIES)),
    st.floats(0.1, 0.45),
    st.floats(0.55, 0.9),
    st.floats(0.15, 0.85),
    st.floats(-0.08, 0.08),
)
@example("constant_acceleration", 0.375, 0.75, 0.15625, 0.03125)  # a full step overshoots
def test_two_parameter_eases_keep_their_kind_and_change_least(kind, a, b, t, push):
    start, end = 10.0, 50.0
    names = FAMILIES[kind]
    ease = EaseTiming(kind, start, end, **dict(zip(names, (a, b), strict=True)))
    frame = start + t * (end - start)
    target = float(np.clip(ease.evaluate(frame) + push, 0.02, 0.98))
    new = timing_through(ease, frame, target)
    oracle = _oracle(kind, start, end, np.array([a, b]), frame, target)
    if isinstance(new, TrackTiming):  # out of the family's reach: the oracle finds none either
        assert oracle is None
        assert new.evaluate(frame) == pytest.approx(target, abs=1e-12)
        return
    assert new.kind == kind and new.frame_range == (start, end)
    assert new.evaluate(frame) == pytest.approx(target, abs=1e-8)
    if oracle is not None:
        change = np.hypot(*(np.array(list(new.params.values())) - [a, b]))
        best = np.hypot(*(oracle - [a, b]))
        assert change <= best + 1e-4  # a ten-thousandth of the ease, as SLSQP finds it


def test_linear_and_sine_become_their_two_parameter_kinds_from_the_same_curve():
    frames = np.linspace(0.0, 40.0, 81)
    same = EaseTiming("constant_acceleration", 0.0, 40.0, t1=0.0, t2=1.0)
    np.testing.assert_allclose(same.evaluate(frames), EaseTiming("linear", 0, 40).evaluate(frames))
    cruise = EaseTiming("sine_cruise", 0.0, 40.0, k1=0.5, k2=0.5)
    np.testing.assert_allclose(
        cruise.evaluate(frames), EaseTiming("sine", 0, 40).evaluate(frames), atol=1e-12
    )
    new = timing_through(EaseTiming("linear", 0.0, 40.0), 10.0, 0.1)
    assert new.kind == "constant_acceleration"
    assert new.evaluate(10.0) == pytest.approx(0.1, abs=1e-9)
    new = timing_through(EaseTiming("sine", 0.0, 40.0), 20.0, 0.6)
    assert new.kind == "sine_cruise"
    assert new.evaluate(20.0) == pytest.approx(0.6, abs=1e-9)


def test_a_fraction_out_of_the_eases_reach_makes_a_track_through_the_point():
    ease = EaseTiming("constant_acceleration", 0.0, 40.0, t1=0.3, t2=0.6)
    # at t = 0.25 constant acceleration reaches at most 2t − t² = 0.4375
    new = timing_through(ease, 10.0, 0.8)
    assert isinstance(new, TrackTiming)
    assert new.evaluate(10.0) == 0.8
    assert new.frame_range == (0.0, 40.0)
    assert (new.evaluate(0.0), new.evaluate(40.0)) == (0.0, 1.0)


def test_a_distance_time_track_gets_its_key_moved_or_one_added_on_a_copy():
    track = Track.from_keys([0.0, 12.0, 30.0], [0.0, 0.4, 1.0])
    timing = TrackTiming(track)
    moved = timing_through(timing, 12.0, 0.6)
    assert len(moved.track) == 3 and moved.track.values[1] == 0.6
    added = timing_through(timing, 20.0, 0.7)
    assert len(added.track) == 4 and added.evaluate(20.0) == 0.7
    assert track == Track.from_keys([0.0, 12.0, 30.0], [0.0, 0.4, 1.0])  # untouched


def test_refusals_name_the_reason():
    ease = EaseTiming("sine", 0.0, 40.0)
    with pytest.raises(ValueError, match="not inside the ease"):
        timing_through(ease, 40.0, 0.5)
    with pytest.raises(ValueError, match="fraction: expected 0"):
        timing_through(ease, 10.0, 1.5)
    with pytest.raises(ValueError, match="frame"):
        timing_through(ease, float("nan"), 0.5)
    path = make_path("linear", [[0.0, 0.0], [1.0, 0.0], [2.0, 1.0]])
    with pytest.raises(ValueError, match="position-time pairs"):
        timing_through(PairTiming(path, [0.0, 10.0, 20.0]), 5.0, 0.3)
