"""``core.retiming.timing_through``: the timing re-solved so the object is at a fraction of its
path at a frame. Checked by evaluating the result, against scipy's constrained minimiser for the
least change, and by hand for the kinds and the refusals. ``fraction_nearest`` (where a dragged
tick lands) against exact cases and a brute-force search of the polyline."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from core.paths import make_path
from core.retiming import fraction_nearest, timing_through
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming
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


def _motion(points) -> PathMotion:
    return PathMotion(make_path("catmull-rom", points), EaseTiming("linear", 0.0, 10.0))


def _drawn(motion: PathMotion, count: int = 300):
    u0, u1 = motion.path.domain
    u = np.linspace(u0, u1, count)
    return u, np.asarray(motion.path.evaluate(u))[:, :2]


def test_fraction_nearest_by_hand_on_a_straight_path():
    # (0, 0) → (1, 0) → (2, 1): length 1 + √2; (0.5, −3) is nearest (0.5, 0).
    motion = PathMotion(
        make_path("linear", [[0.0, 0.0], [1.0, 0.0], [2.0, 1.0]]), EaseTiming("linear", 0, 10)
    )
    u, xy = _drawn(motion, 41)
    length = 1.0 + np.sqrt(2.0)
    assert fraction_nearest(motion, u, xy, (0.5, -3.0)) == pytest.approx(0.5 / length, abs=1e-9)
    # past the last point: the end; (2, 0) is nearest (1.5, 0.5) on the slanted segment
    assert fraction_nearest(motion, u, xy, (9.0, 9.0)) == pytest.approx(1.0)
    assert fraction_nearest(motion, u, xy, (-4.0, 0.0)) == 0.0
    expected = (1.0 + np.sqrt(0.5)) / length
    assert fraction_nearest(motion, u, xy, (2.0, 0.0)) == pytest.approx(expected, abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(-3.0, 3.0), min_size=8, max_size=8),
    st.floats(-5.0, 5.0),
    st.floats(-5.0, 5.0),
)
def test_fraction_nearest_is_the_nearest_point_of_the_drawn_path(coords, px, py):
    points = np.array(coords).reshape(4, 2) + np.arange(4)[:, None] * [2.0, 0.0]
    motion = _motion(points)
    u, xy = _drawn(motion)
    fraction = fraction_nearest(motion, u, xy, (px, py))
    back = float(motion.table.u_at_length(fraction * motion.length))
    found = np.array([np.interp(back, u, xy[:, 0]), np.interp(back, u, xy[:, 1])])
    # brute force: every segment cut into 400 pieces
    t = np.linspace(0.0, 1.0, 401)[None, :, None]
    dense = (xy[:-1, None, :] + t * (xy[1:, None, :] - xy[:-1, None, :])).reshape(-1, 2)
    best = float(np.min(np.hypot(*(dense - [px, py]).T)))
    found_distance = float(np.hypot(*(found - [px, py])))
    assert found_distance <= best + 1e-7
    assert found_distance >= best - 2e-3 * float(np.max(np.hypot(*np.diff(xy, axis=0).T)))


def test_fraction_nearest_leaves_out_samples_behind_the_eye():
    motion = _motion([[0.0, 0.0], [2.0, 1.0], [4.0, -1.0], [6.0, 0.0]])
    u, xy = _drawn(motion)
    target = xy[200] + [0.0, 0.01]
    whole = fraction_nearest(motion, u, xy, target)
    hidden = xy.copy()
    hidden[:120] = np.nan  # the first part of the path is behind the eye
    hidden[250] = np.nan
    assert fraction_nearest(motion, u, hidden, target) == pytest.approx(whole, abs=1e-12)
    # a point nearest a hidden part lands on the nearest drawn one
    assert (
        fraction_nearest(motion, u, hidden, xy[0])
        >= float(motion.table.length_at(u[120]) / motion.length) - 1e-12
    )


def test_fraction_nearest_refuses_bad_input_with_the_reason():
    motion = _motion([[0.0, 0.0], [2.0, 1.0], [4.0, -1.0], [6.0, 0.0]])
    u, xy = _drawn(motion, 20)
    with pytest.raises(ValueError, match=r"samples_xy: expected \(20, 2\)"):
        fraction_nearest(motion, u, xy[:5], (0.0, 0.0))
    with pytest.raises(ValueError, match="point: expected 2 finite"):
        fraction_nearest(motion, u, xy, (np.nan, 0.0))
    with pytest.raises(ValueError, match="behind the eye"):
        fraction_nearest(motion, u, np.full_like(xy, np.nan), (0.0, 0.0))
