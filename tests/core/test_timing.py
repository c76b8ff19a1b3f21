"""Timings and motion along a path: the lecture's 22→34→67 problem, finite differences, scipy's
quad for segment lengths and PchipInterpolator for the smooth pairs."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.typing import ArrayLike
from scipy.integrate import quad
from scipy.interpolate import PchipInterpolator

from core import ease
from core.bezier import Bezier
from core.paths import insert_point, make_path, move_point, remove_point
from core.scene import Scene
from core.splines import bezier_chain, catmull_rom, linear, natural_cubic
from core.timing import (
    EASE_KINDS,
    EaseTiming,
    PairTiming,
    PathMotion,
    Timing,
    TrackTiming,
    convert_timing,
    moved_timing_key,
    timing_parameters,
    with_parameter,
)

LECTURE_PATH = linear([[-5.0, 0.0, 0.0], [5.0, 0.0, 0.0]])
CURVY_POINTS = [[0, 0, 0], [2, 1, 0], [3, 3, 1], [1, 4, 2], [-1, 3, 2], [-2, 0, 1]]

EASES = [
    EaseTiming("linear", 10, 50),
    EaseTiming("sine", 10, 50),
    EaseTiming("sine_cruise", 10, 50, k1=0.25, k2=0.625),
    EaseTiming("constant_acceleration", 10, 50, t1=0.25, t2=0.625),
]


class PiecewiseLinearTrack:
    """Stand-in for core.track.Track: keys joined by straight lines, evaluate(frames, n)."""

    def __init__(self, frames: ArrayLike, values: ArrayLike) -> None:
        self.frames = np.asarray(frames, dtype=np.float64)
        self.values = np.asarray(values, dtype=np.float64)

    @property
    def frame_range(self) -> tuple[float, float]:
        return float(self.frames[0]), float(self.frames[-1])

    def evaluate(self, frames: ArrayLike, n: int = 0):
        f = np.asarray(frames, dtype=np.float64)
        if n == 0:
            out = np.interp(f, self.frames, self.values)
        elif n == 1:
            index = np.searchsorted(self.frames, f, side="right") - 1
            index = np.clip(index, 0, self.frames.size - 2)
            out = (np.diff(self.values) / np.diff(self.frames))[index]
        else:
            out = np.zeros_like(f)
        return float(out) if np.ndim(out) == 0 else out

    def to_columns(self) -> dict:
        return {"frames": self.frames, "values": self.values, "extrapolation": ("constant",) * 2}

    @classmethod
    def from_columns(cls, columns: dict) -> PiecewiseLinearTrack:
        return cls(columns["frames"], columns["values"])


def _segment_length(path, u0: float, u1: float) -> float:
    """Arc length between two parameters by scipy's quad (the independent oracle)."""

    def speed(u: float) -> float:
        return float(np.linalg.norm(path.evaluate(u, 1)))

    joints = [k for k in range(math.ceil(u0), math.floor(u1) + 1) if u0 < k < u1]
    return quad(speed, u0, u1, points=joints or None, epsabs=1e-13, epsrel=1e-13, limit=200)[0]


def _central(function, frames: np.ndarray, h: float) -> np.ndarray:
    return (np.asarray(function(frames + h)) - np.asarray(function(frames - h))) / (2.0 * h)


def _five_point(function, frames: np.ndarray, h: float) -> np.ndarray:
    """Derivative by the five-point stencil (error ~h⁴): for paths with tight turns."""
    near = np.asarray(function(frames + h)) - np.asarray(function(frames - h))
    far = np.asarray(function(frames + 2 * h)) - np.asarray(function(frames - 2 * h))
    return (8.0 * near - far) / (12.0 * h)


# --- the lecture's problem ----------------------------------------------------------------------


def test_lecture_problem_is_one_line_and_ends_at_the_given_positions() -> None:
    motion = PathMotion(LECTURE_PATH, EaseTiming.from_speed_constraints(22, 34, 67))
    np.testing.assert_allclose(motion.position(22), [-5, 0, 0], atol=1e-12)
    np.testing.assert_allclose(motion.position(67), [5, 0, 0], atol=1e-12)
    # held before the start and after the end
    np.testing.assert_allclose(motion.position([0.0, 21.5]), [[-5, 0, 0]] * 2, atol=1e-12)
    np.testing.assert_allclose(motion.position([67.5, 100.0]), [[5, 0, 0]] * 2, atol=1e-12)
    assert motion.frame_range == (22.0, 67.0)


def test_lecture_problem_is_at_rest_at_22_and_67() -> None:
    motion = PathMotion(LECTURE_PATH, EaseTiming.from_speed_constraints(22, 34, 67))
    assert motion.speed(22) == pytest.approx(0.0, abs=1e-15)
    assert motion.speed(67) == pytest.approx(0.0, abs=1e-15)
    np.testing.assert_allclose(
        motion.velocity(np.array([22.0, 67.0])), np.zeros((2, 3)), atol=1e-15
    )


def test_lecture_problem_is_fastest_at_frame_34() -> None:
    timing = EaseTiming.from_speed_constraints(22, 34, 67)
    assert timing.params == pytest.approx({"t1": 12 / 45, "t2": 12 / 45})
    motion = PathMotion(LECTURE_PATH, timing)
    grid = np.linspace(22.0, 67.0, 4501)
    speed = np.asarray(motion.speed(grid))
    assert abs(grid[np.argmax(speed)] - 34.0) <= 1.0
    # analytically: v0 = 2 / (1 − t1 + t2) = 2 over 45 frames, times the length 10, reached at 34
    assert motion.speed(34) == pytest.approx(10.0 * 2.0 / 45.0, rel=1e-14)
    assert np.all(speed <= motion.speed(34) * (1 + 1e-14))
    assert np.all(np.diff(speed[grid <= 34]) > 0) and np.all(np.diff(speed[grid >= 34]) < 0)
    # uniform acceleration, then uniform deceleration (the lecture's v formulas)
    assert motion.acceleration(28) == pytest.approx(10 * (2 / 45) / 12, rel=1e-12)
    assert motion.acceleration(50) == pytest.approx(-10 * (2 / 45) / 33, rel=1e-12)


def test_speed_constraints_with_a_fastest_interval_cruise_between_them() -> None:
    timing = EaseTiming.from_speed_constraints(10, (20, 30), 50)
    assert timing.kind == "constant_acceleration"
    assert timing.params == pytest.approx({"t1": 0.25, "t2": 0.5})
    cruise = np.asarray(timing.evaluate(np.linspace(20, 30, 11), 1))
    np.testing.assert_allclose(cruise, cruise[0], rtol=1e-14)
    assert timing.evaluate(19.0, 1) < cruise[0] and timing.evaluate(31.0, 1) < cruise[0]
    assert timing.speed_constraints == (10.0, (20.0, 30.0), 50.0)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((22, 34, 22), "rest, stop: expected rest < stop"),
        ((22, 70, 67), "fastest: expected rest ≤ fastest"),
        ((22, (40, 30), 67), "fastest: expected rest ≤ fastest"),
        ((22, (30, 40, 50), 67), "fastest: expected a frame or a"),
        ((22, "34", 67), "fastest: expected a frame"),
        (("22", 34, 67), "rest: expected a finite number"),
        ((22, 34, math.inf), "stop: expected a finite number"),
        ((22, (30, math.nan), 67), r"fastest\[1\]: expected a finite number"),
        ((22, 22, 67), "fastest: an object at rest at frame 22 cannot be fastest there"),
        ((22, (22, 40), 67), "fastest: an object at rest at frame 22 cannot be fastest there"),
        ((22, 67, 67), "fastest: an object stopped at frame 67 cannot be fastest there"),
    ],
)
def test_speed_constraints_reject_bad_frames_naming_them(args, message) -> None:
    with pytest.raises(ValueError, match=message):
        EaseTiming.from_speed_constraints(*args)


# --- eases over frames --------------------------------------------------------------------------


@pytest.mark.parametrize("timing", EASES, ids=lambda t: t.kind)
def test_ease_timing_is_the_ease_stretched_over_the_frames(timing: EaseTiming) -> None:
    frames = np.linspace(10, 50, 41)
    t = (frames - 10) / 40
    function = {
        "linear": lambda t, v: ease.linear(t, v),
        "sine": lambda t, v: ease.sine(t, v),
        "sine_cruise": lambda t, v: ease.sine_cruise(t, 0.25, 0.625, v),
        "constant_acceleration": lambda t, v: ease.constant_acceleration(t, 0.25, 0.625, v),
    }[timing.kind]
    np.testing.assert_allclose(timing.evaluate(frames), function(t, False), atol=1e-15)
    np.testing.assert_allclose(timing.evaluate(frames, 1), function(t, True) / 40, atol=1e-15)
    assert timing.evaluate(10) == 0.0 and timing.evaluate(50) == 1.0


@pytest.mark.parametrize("timing", EASES, ids=lambda t: t.kind)
def test_ease_timing_derivatives_match_finite_differences(timing: EaseTiming) -> None:
    frames = np.linspace(10.5, 49.5, 79)
    breaks = [10 + 40 * x for x in timing.params.values()]
    frames = frames[[all(abs(f - b) > 0.01 for b in breaks) for f in frames]]
    h = 1e-4
    np.testing.assert_allclose(
        timing.evaluate(frames, 1), _central(timing.evaluate, frames, h), atol=1e-10
    )
    np.testing.assert_allclose(
        timing.evaluate(frames, 2),
        _central(lambda f: timing.evaluate(f, 1), frames, h),
        atol=1e-9,
    )


@pytest.mark.parametrize("timing", EASES, ids=lambda t: t.kind)
def test_ease_timing_holds_still_outside_its_frames(timing: EaseTiming) -> None:
    before, after = np.array([-100.0, 9.999]), np.array([50.001, 1e6])
    np.testing.assert_array_equal(timing.evaluate(before), [0.0, 0.0])
    np.testing.assert_array_equal(timing.evaluate(after), [1.0, 1.0])
    for n in (1, 2):
        np.testing.assert_array_equal(timing.evaluate(np.r_[before, after], n), np.zeros(4))


def test_evaluate_returns_a_float_for_a_scalar_and_an_array_for_an_array() -> None:
    timing = EaseTiming("sine", 0, 10)
    for n in (0, 1, 2):
        assert isinstance(timing.evaluate(3.0, n), float)
        assert timing.evaluate(np.array([1.0, 2.0, 3.0]), n).shape == (3,)
        assert timing.evaluate([], n).shape == (0,)


def test_linear_ease_moves_at_constant_speed_along_the_path() -> None:
    path = catmull_rom(CURVY_POINTS)
    motion = PathMotion(path, EaseTiming("linear", 0, 24))
    frames = np.arange(0.0, 25.0)
    u = np.asarray(motion.u_at(frames))
    steps = np.diff(np.asarray(motion.table.length_at(u)))
    np.testing.assert_allclose(steps, motion.length / 24, rtol=1e-10)
    by_quad = [_segment_length(path, a, b) for a, b in itertools.pairwise(u)]
    np.testing.assert_allclose(by_quad, motion.length / 24, rtol=1e-8)
    np.testing.assert_allclose(motion.speed(frames), motion.length / 24, rtol=1e-14)
    np.testing.assert_allclose(motion.acceleration(frames), 0.0, atol=0.0)


@pytest.mark.parametrize(
    ("kind", "start", "end", "params", "message"),
    [
        ("cubic", 0, 10, {}, "kind: expected one of linear, sine"),
        ("sine", 10, 10, {}, "start, end: expected start < end"),
        ("sine", 10, 0, {}, "start, end: expected start < end"),
        ("sine", math.nan, 10, {}, "start: expected a finite number"),
        ("sine", 0, "10", {}, "end: expected a finite number"),
        ("sine", 0, 10, {"k1": 0.2}, "k1: not a parameter of the 'sine' ease"),
        ("sine_cruise", 0, 10, {"k1": 0.2}, "k2: the 'sine_cruise' ease needs k1 and k2"),
        ("sine_cruise", 0, 10, {"k1": 0.6, "k2": 0.4}, "k1, k2: expected 0 ≤ k1 ≤ k2 ≤ 1"),
        ("constant_acceleration", 0, 10, {"t1": -0.1, "t2": 0.4}, "t1, t2: expected 0 ≤ t1"),
        ("constant_acceleration", 0, 10, {"t1": True, "t2": 1}, "t1: expected a finite number"),
        ("constant_acceleration", 0, 10, {"k1": 0, "k2": 1}, "k1: not a parameter"),
    ],
)
def test_ease_timing_rejects_bad_arguments_naming_them(kind, start, end, params, message) -> None:
    with pytest.raises(ValueError, match=message):
        EaseTiming(kind, start, end, **params)


def test_evaluate_rejects_bad_frames_and_orders() -> None:
    timing = EaseTiming("sine", 0, 10)
    with pytest.raises(ValueError, match="frames: expected finite"):
        timing.evaluate([1.0, math.nan])
    with pytest.raises(ValueError, match="frames: expected a scalar or a 1-D array"):
        timing.evaluate(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="n: expected 0"):
        timing.evaluate(1.0, 3)
    with pytest.raises(ValueError, match="n: expected an integer"):
        timing.evaluate(1.0, 1.0)


# --- distance-time tracks -------------------------------------------------------------------------


def test_track_timing_follows_the_track_inside_and_holds_outside_its_keys() -> None:
    track = PiecewiseLinearTrack([5, 15, 25], [0.0, 0.2, 1.0])
    timing = TrackTiming(track)
    assert isinstance(timing, Timing)
    assert timing.frame_range == (5.0, 25.0)
    np.testing.assert_allclose(
        timing.evaluate([0, 5, 10, 15, 20, 25, 30]), [0, 0, 0.1, 0.2, 0.6, 1, 1]
    )
    np.testing.assert_allclose(timing.evaluate([0, 10, 20, 30], 1), [0, 0.02, 0.08, 0])
    assert timing.evaluate(12.0) == pytest.approx(0.14)
    # the track is referenced: an edit shows at once
    track.values = np.array([0.0, 0.5, 1.0])
    assert timing.evaluate(15.0) == pytest.approx(0.5)


def test_track_timing_drives_a_path_motion() -> None:
    timing = TrackTiming(PiecewiseLinearTrack([0, 10, 30], [0.0, 0.5, 1.0]))
    motion = PathMotion(LECTURE_PATH, timing)
    np.testing.assert_allclose(
        motion.position([0.0, 10.0, 30.0]), [[-5, 0, 0], [0, 0, 0], [5, 0, 0]], atol=1e-12
    )
    np.testing.assert_allclose(motion.speed([5.0, 20.0]), [0.5, 0.25])


def test_track_timing_rejects_what_is_not_a_track() -> None:
    with pytest.raises(ValueError, match="track: expected an object with evaluate"):
        TrackTiming([0, 1])

    class BadRange(PiecewiseLinearTrack):
        frame_range = (10.0, 0.0)

    with pytest.raises(ValueError, match=r"track\.frame_range: expected first ≤ last"):
        TrackTiming(BadRange([0, 1], [0, 1]))


# --- position-time pairs --------------------------------------------------------------------------


def test_pairs_at_constant_speed_are_the_lecture_method() -> None:
    path = catmull_rom(CURVY_POINTS)
    frames = [0, 8, 20, 26, 40, 48]
    timing = PairTiming(path, frames)
    motion = PathMotion(path, timing)
    lengths = np.array([_segment_length(path, i, i + 1) for i in range(5)])
    durations = np.diff(frames)
    np.testing.assert_allclose(timing.interval_speeds, lengths / durations, rtol=1e-9)
    for i in range(5):
        inside = np.linspace(frames[i], frames[i + 1], 7)[:-1]
        np.testing.assert_allclose(motion.speed(inside), lengths[i] / durations[i], rtol=1e-9)
        np.testing.assert_array_equal(motion.acceleration(inside), 0.0)
    # the object is at each control point at its frame
    np.testing.assert_allclose(motion.position(np.array(frames, float)), CURVY_POINTS, atol=1e-9)
    np.testing.assert_allclose(timing.pair_distances, np.r_[0, np.cumsum(lengths)] / lengths.sum())


def test_pairs_may_leave_joints_without_a_frame() -> None:
    path = catmull_rom(CURVY_POINTS)
    timing = PairTiming(path, [0, None, 20, math.nan, None, 48])
    assert timing.frames == [0.0, None, 20.0, None, None, 48.0]
    np.testing.assert_array_equal(timing.pair_frames, [0.0, 20.0, 48.0])
    first, second = _segment_length(path, 0, 2), _segment_length(path, 2, 5)
    np.testing.assert_allclose(timing.interval_speeds, [first / 20, second / 28], rtol=1e-9)
    motion = PathMotion(path, timing)
    np.testing.assert_allclose(motion.position(20.0), CURVY_POINTS[2], atol=1e-9)
    assert motion.table is timing.table  # the pairs' table is reused for the same path


def test_pairs_on_a_bezier_chain_give_a_frame_per_segment_end() -> None:
    control = [[0, 0], [1, 2], [3, 2], [4, 0], [5, -2], [7, -1], [8, 0]]
    path = bezier_chain(control)
    motion = PathMotion(path, PairTiming(path, [0, 10, 30]))
    np.testing.assert_allclose(
        motion.position(np.array([0.0, 10.0, 30.0])),
        [control[0], control[3], control[6]],
        atol=1e-9,
    )
    assert motion.position(5.0).shape == (2,)


def test_pairs_on_a_single_bezier_have_two_joints() -> None:
    path = Bezier([[0, 0, 0], [1, 2, 0], [2, -1, 1], [3, 0, 0], [4, 1, 1]])
    timing = PairTiming(path, [12, 36])
    assert timing.interval_speeds[0] == pytest.approx(_segment_length(path, 0, 1) / 24, rel=1e-9)
    with pytest.raises(ValueError, match=r"frames: expected one entry per path joint \(2\)"):
        PairTiming(path, [0, 10, 20])


def test_smooth_pairs_are_scipys_monotone_pchip_through_the_pairs() -> None:
    path = catmull_rom(CURVY_POINTS)
    timing = PairTiming(path, [0, 8, None, 26, 40, 48], smooth=True)
    oracle = PchipInterpolator(timing.pair_frames, timing.pair_distances)
    grid = np.linspace(0, 48, 481)
    np.testing.assert_allclose(timing.evaluate(grid), oracle(grid), atol=1e-14)
    np.testing.assert_allclose(timing.evaluate(grid, 1), oracle(grid, 1), atol=1e-14)
    np.testing.assert_allclose(timing.evaluate(grid, 2), oracle(grid, 2), atol=1e-13)


def test_smooth_pairs_with_a_pause_stay_put_and_never_go_back() -> None:
    path = linear([[0, 0], [4, 0], [4, 0], [7, 0]])  # the middle segment has zero length
    timing = PairTiming(path, [0, 10, 30, 40], smooth=True)
    np.testing.assert_allclose(timing.pair_distances, [0, 4 / 7, 4 / 7, 1])
    pause = np.linspace(10, 30, 41)
    np.testing.assert_array_equal(timing.evaluate(pause), 4 / 7)
    np.testing.assert_array_equal(timing.evaluate(pause, 1), 0.0)
    grid = np.linspace(0, 40, 4001)
    assert np.all(np.diff(timing.evaluate(grid)) >= 0) and np.all(timing.evaluate(grid, 1) >= 0)


def test_pairs_hold_still_outside_their_frames() -> None:
    path = catmull_rom(CURVY_POINTS)
    for smooth in (False, True):
        timing = PairTiming(path, [2, 8, 20, 26, 40, 48], smooth=smooth)
        np.testing.assert_array_equal(timing.evaluate([-1.0, 1.9, 48.1, 99.0]), [0, 0, 1, 1])
        for n in (1, 2):
            np.testing.assert_array_equal(timing.evaluate([-1.0, 1.9, 48.1, 99.0], n), 0.0)
        assert timing.evaluate(2) == 0.0 and timing.evaluate(48) == 1.0


_durations = st.lists(st.floats(0.5, 20.0), min_size=1, max_size=7)
_lengths = st.floats(0.0, 10.0)


@settings(deadline=None, max_examples=60)
@given(_durations, st.data())
def test_smooth_pairs_never_go_backwards_and_keep_velocity_continuous(durations, data) -> None:
    segments = len(durations)
    lengths = data.draw(st.lists(_lengths, min_size=segments, max_size=segments))
    assume(sum(lengths) > 0.1)
    points = np.zeros((segments + 1, 2))
    points[1:, 0] = np.cumsum(lengths)  # a straight polyline: distances known exactly
    frames = np.r_[0.0, np.cumsum(durations)]
    drop = data.draw(st.lists(st.booleans(), min_size=segments + 1, max_size=segments + 1))
    given_frames = [
        None if (d and 0 < i < segments) else f
        for i, (d, f) in enumerate(zip(drop, frames, strict=True))
    ]
    timing = PairTiming(linear(points), given_frames, smooth=True)
    keep = np.array([f is not None for f in given_frames])
    np.testing.assert_allclose(timing.pair_distances, points[keep, 0] / points[-1, 0], atol=1e-12)
    grid = np.linspace(-1.0, frames[-1] + 1.0, 5001)
    s = np.asarray(timing.evaluate(grid))
    # non-decreasing up to one rounding of s ≤ 1 (a rise of 1e-12 over a frame is below an ulp
    # per grid step); the velocity is exactly non-negative
    assert np.all(np.diff(s) >= -2.0 * np.finfo(float).eps)
    assert np.all(timing.evaluate(grid, 1) >= 0.0)
    assert s.min() >= 0.0 and s.max() <= 1.0
    np.testing.assert_allclose(
        timing.evaluate(timing.pair_frames), timing.pair_distances, atol=1e-15
    )
    inner = timing.pair_frames[1:-1]
    if inner.size:
        left = np.asarray(timing.evaluate(inner - 1e-9, 1))
        right = np.asarray(timing.evaluate(inner + 1e-9, 1))
        curvature = np.abs(np.asarray(timing.evaluate(np.r_[inner - 1e-9, inner + 1e-9], 2))).max()
        np.testing.assert_allclose(left, right, atol=4e-9 * curvature + 1e-15)


@settings(deadline=None, max_examples=40)
@given(_durations, st.data())
def test_constant_speed_pairs_are_piecewise_linear_and_non_decreasing(durations, data) -> None:
    segments = len(durations)
    lengths = data.draw(st.lists(st.floats(0.1, 10.0), min_size=segments, max_size=segments))
    points = np.zeros((segments + 1, 3))
    points[1:, 1] = np.cumsum(lengths)
    frames = np.r_[0.0, np.cumsum(durations)]
    timing = PairTiming(linear(points), frames)
    grid = np.linspace(-1.0, frames[-1] + 1.0, 2001)
    expected = np.interp(grid, frames, points[:, 1] / points[-1, 1])
    np.testing.assert_allclose(timing.evaluate(grid), expected, atol=1e-12)
    np.testing.assert_allclose(timing.interval_speeds, np.array(lengths) / durations, rtol=1e-9)


@pytest.mark.parametrize(
    ("frames", "message"),
    [
        ([0, 10, 20], r"frames: expected one entry per path joint \(6\), got 3"),
        ([None, 8, 20, 26, 40, 48], r"frames\[0\]: the first joint needs a frame"),
        ([0, 8, 20, 26, 40, math.nan], r"frames\[5\]: the last joint needs a frame"),
        ([0, 8, 8, 26, 40, 48], r"frames\[2\]: expected given frames to increase strictly"),
        ([0, 30, None, 26, 40, 48], r"frames\[3\]: expected given frames to increase strictly"),
        ([0, 8, "x", 26, 40, 48], r"frames\[2\]: expected a frame number or None"),
        ([0, 8, math.inf, 26, 40, 48], r"frames\[2\]: expected a finite frame number"),
        (12, "frames: expected a sequence"),
    ],
)
def test_pairs_reject_bad_frames_naming_them(frames, message) -> None:
    with pytest.raises(ValueError, match=message):
        PairTiming(catmull_rom(CURVY_POINTS), frames)


def test_pairs_reject_a_zero_length_path_and_non_curves() -> None:
    with pytest.raises(ValueError, match="path: expected a path of positive length"):
        PairTiming(linear([[1, 1], [1, 1]]), [0, 10])
    with pytest.raises(ValueError, match="path: expected a Curve"):
        PairTiming([[0, 0], [1, 1]], [0, 10])
    with pytest.raises(ValueError, match="smooth: expected True or False"):
        PairTiming(LECTURE_PATH, [0, 10], smooth="yes")


# --- motion along a path --------------------------------------------------------------------------


@pytest.mark.parametrize("timing", EASES, ids=lambda t: t.kind)
def test_speed_is_the_velocitys_length_and_the_rate_of_arc_length(timing: EaseTiming) -> None:
    path = natural_cubic(CURVY_POINTS)
    motion = PathMotion(path, timing)
    frames = np.linspace(10.25, 49.75, 80)
    breaks = [10 + 40 * x for x in timing.params.values()]
    frames = frames[[all(abs(f - b) > 0.01 for b in breaks) for f in frames]]
    speed = np.asarray(motion.speed(frames))
    np.testing.assert_allclose(np.linalg.norm(motion.velocity(frames), axis=1), speed, rtol=1e-12)

    def travelled(f: np.ndarray) -> np.ndarray:
        return np.asarray(motion.table.length_at(motion.u_at(f)))

    np.testing.assert_allclose(_central(travelled, frames, 1e-3), speed, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(motion.distance(frames), travelled(frames), atol=1e-10)


@pytest.mark.parametrize("timing", EASES, ids=lambda t: t.kind)
def test_velocity_and_acceleration_vectors_match_finite_differences(timing: EaseTiming) -> None:
    path = natural_cubic(CURVY_POINTS)  # C2: the acceleration is continuous across joints
    motion = PathMotion(path, timing)
    frames = np.linspace(10.25, 49.75, 80)
    breaks = [10 + 40 * x for x in timing.params.values()]
    frames = frames[[all(abs(f - b) > 0.01 for b in breaks) for f in frames]]
    h = 1e-3
    velocity = motion.velocity(frames)
    np.testing.assert_allclose(velocity, _central(motion.position, frames, h), atol=1e-6)
    acceleration = motion.acceleration_vector(frames)
    np.testing.assert_allclose(acceleration, _central(motion.velocity, frames, h), atol=1e-6)
    # its tangential part is the scalar acceleration
    tangent = velocity / np.linalg.norm(velocity, axis=1)[:, None]
    along = np.einsum("ij,ij->i", acceleration, tangent)
    np.testing.assert_allclose(along, motion.acceleration(frames), atol=1e-12)


def test_motion_shapes_follow_the_frames() -> None:
    motion = PathMotion(catmull_rom(CURVY_POINTS), EaseTiming("sine", 0, 10))
    for method in (motion.position, motion.velocity, motion.acceleration_vector):
        assert method(3.0).shape == (3,)
        assert method(np.array([1.0, 2.0])).shape == (2, 3)
    for method in (motion.speed, motion.acceleration, motion.u_at, motion.distance):
        assert isinstance(method(3.0), float)
        assert method(np.array([1.0, 2.0])).shape == (2,)
    assert motion.u_at(0) == 0.0 and motion.u_at(10) == pytest.approx(5.0, abs=1e-12)


def test_a_path_with_a_zero_derivative_moves_along_its_second_derivative() -> None:
    # p0 = p1: P'(0) = 0, the path leaves along P''(0) ∝ p2 − p0
    path = bezier_chain([[0, 0, 0], [0, 0, 0], [1, 0, 0], [2, 1, 0]])
    motion = PathMotion(path, EaseTiming("linear", 0, 10))
    speed = motion.speed(0.0)
    np.testing.assert_allclose(motion.velocity(0.0), [speed, 0, 0], rtol=1e-14)
    assert np.all(np.isfinite(motion.acceleration_vector(0.0)))
    np.testing.assert_allclose(motion.acceleration_vector(0.0), [0, 0, 0], atol=0)


def test_motion_rejects_what_is_not_a_path_or_a_timing() -> None:
    with pytest.raises(ValueError, match="path: expected a Curve"):
        PathMotion("path", EaseTiming("sine", 0, 1))
    with pytest.raises(ValueError, match="timing: expected a timing"):
        PathMotion(LECTURE_PATH, lambda f: f)
    motion = PathMotion(LECTURE_PATH, EaseTiming("sine", 0, 1))
    with pytest.raises(ValueError, match="frames: expected finite"):
        motion.position(math.inf)


_coordinate = st.floats(-5.0, 5.0)
_point = st.tuples(_coordinate, _coordinate, _coordinate)


@settings(deadline=None, max_examples=40)
@given(
    st.lists(_point, min_size=3, max_size=6),
    st.sampled_from(["linear", "sine", "sine_cruise"]),
    st.floats(-20.0, 20.0),
    st.floats(10.0, 100.0),
)
def test_motion_on_random_paths_matches_finite_differences(points, kind, start, duration) -> None:
    points = np.array(points)
    chords = np.diff(points, axis=0)
    lengths = np.linalg.norm(chords, axis=1)
    assume(np.all(lengths > 1.0))
    # no hairpins: their curvature (100s) makes finite differences, not the motion, inaccurate
    turns = np.einsum("ij,ij->i", chords[:-1], chords[1:]) / (lengths[:-1] * lengths[1:])
    assume(np.all(turns > -0.9))
    path = catmull_rom(points, alpha=0.5)  # centripetal: no cusps within a segment
    params = {"k1": 0.2, "k2": 0.7} if kind == "sine_cruise" else {}
    motion = PathMotion(path, EaseTiming(kind, start, start + duration, **params))
    frames = start + duration * np.linspace(0.01, 0.99, 40)
    h = 1e-4 * duration / 10
    # Centripetal Catmull-Rom is only G1 at joints (the curvature jumps): keep the stencil off them.
    joints = np.asarray(motion.table.length_at(np.arange(1.0, len(points) - 1)))
    reach = 3.0 * h * 2.0 * motion.length / duration  # 2h each side at up to twice the mean speed
    gap = np.abs(np.asarray(motion.distance(frames))[:, None] - joints[None, :]).min(axis=1)
    frames = frames[gap > reach]
    speed = np.asarray(motion.speed(frames))
    velocity = motion.velocity(frames)
    np.testing.assert_allclose(np.linalg.norm(velocity, axis=1), speed, rtol=1e-12)
    scale = motion.length / duration
    np.testing.assert_allclose(velocity, _five_point(motion.position, frames, h), atol=1e-5 * scale)
    ends = motion.position(np.array([start - 1.0, start + duration + 1.0]))
    np.testing.assert_allclose(ends, points[[0, -1]], atol=1e-9)


def test_every_ease_kind_is_listed() -> None:
    assert EASE_KINDS == ("linear", "sine", "sine_cruise", "constant_acceleration")


# --- parameters an editor drags, conversions between kinds ---------------------------------------

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"


def _puck_scene() -> Scene:
    return Scene.load(EXAMPLES / "accelerate_then_stop.json")


def test_converting_to_pairs_keeps_the_joint_frames_of_the_ease():
    scene = _puck_scene()
    motion = scene.objects["puck"].position
    pairs = convert_timing(motion, "pairs_smooth", scene.frame_range)
    assert pairs.frames == [22.0, 67.0]
    glider = Scene.load(EXAMPLES / "showcase.json").objects["glider"].position
    pairs = convert_timing(glider, "pairs", (1.0, 240.0))
    given = [f for f in pairs.frames if f is not None]
    assert len(given) == len(pairs.frames) and np.all(np.diff(given) > 0)
    retimed = PathMotion(glider.path, pairs)
    for j, frame in enumerate(given):
        joint = glider.path.evaluate(float(j))
        np.testing.assert_allclose(retimed.position(frame), joint, atol=1e-6)
        # the original ease reaches joint j at about the same frame (rounded to whole frames)
        reached = glider.distance(frame) / glider.length
        assert reached == pytest.approx(glider.table.length_at(float(j)) / glider.length, abs=0.01)


def test_conversions_carry_parameters_over():
    motion = _puck_scene().objects["puck"].position
    cruise = convert_timing(motion, "sine_cruise", (1.0, 90.0))
    assert (cruise.start, cruise.end, cruise.params) == (
        22.0,
        67.0,
        {"k1": 12.0 / 45.0, "k2": 12.0 / 45.0},
    )
    back = convert_timing(PathMotion(motion.path, cruise), "constant_acceleration", (1.0, 90.0))
    assert back.params == {"t1": 12.0 / 45.0, "t2": 12.0 / 45.0}
    track = convert_timing(motion, "track", (1.0, 90.0))
    assert isinstance(track, TrackTiming)
    np.testing.assert_allclose(track.track.frames, [22.0, 34.0, 67.0])
    assert track.evaluate(22.0) == 0.0 and track.evaluate(67.0) == 1.0
    assert track.evaluate(34.0) == pytest.approx(motion.timing.evaluate(34.0))


def test_with_parameter_pushes_parameters_along_and_keeps_frames():
    timing = EaseTiming("sine_cruise", 10.0, 50.0, k1=0.25, k2=0.75)  # k1 at 20, k2 at 40
    moved = with_parameter(timing, "start", 30.0)
    assert [h.frame for h in timing_parameters(moved)] == [30.0, 30.0, 40.0, 50.0]
    moved = with_parameter(timing, "end", 35.0)
    assert [h.frame for h in timing_parameters(moved)] == pytest.approx([10.0, 20.0, 35.0, 35.0])
    moved = with_parameter(timing, "a", 45.0)
    assert [h.frame for h in timing_parameters(moved)] == pytest.approx([10.0, 40.0, 40.0, 50.0])


def test_a_track_key_stays_between_its_neighbours():
    track = convert_timing(_puck_scene().objects["puck"].position, "track", (1.0, 90.0)).track

    moved = moved_timing_key(track, 1, 100.0, 5.0, free=False)
    np.testing.assert_array_equal(moved.frames, [22.0, 66.0, 67.0])
    assert moved.values[1] == 1.0
    free = moved_timing_key(track, 1, -100.0, -5.0, free=True)
    assert free.frames[1] == pytest.approx(22.01) and free.values[1] == 0.0


# --- a timing follows its edited path ---------------------------------------------------------


def test_on_path_keeps_the_arc_length_tolerance_and_moves_pairs_with_their_joints():
    path = make_path("linear", [[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    timing = PairTiming(path, [0.0, 10.0, None, 30.0], tolerance=1e-6)
    motion = PathMotion(path, timing, tolerance=1e-6)
    moved, edit = move_point(path, 1, [1.0, 1.0, 0.0])
    again = motion.on_path(moved, edit.joint_map)
    assert again.table.tolerance == 1e-6 and again.timing.frames == [0.0, 10.0, None, 30.0]
    inserted, edit = insert_point(path, 1, [0.5, 0.0, 0.0])
    assert motion.on_path(inserted, edit.joint_map).timing.frames == [0.0, None, 10.0, None, 30.0]
    first, edit = insert_point(path, 0, [-1.0, 0.0, 0.0])
    # the new end takes the end's frame; the old end, now inside, has none
    assert motion.on_path(first, edit.joint_map).timing.frames == [0.0, None, 10.0, None, 30.0]
    removed, edit = remove_point(path, 3)
    assert motion.on_path(removed, edit.joint_map).timing.frames == [0.0, 10.0, 30.0]
    removed, edit = remove_point(path, 0)
    assert motion.on_path(removed, edit.joint_map).timing.frames == [0.0, None, 30.0]
    ease = PathMotion(path, EaseTiming("sine", 0, 10), tolerance=1e-7)
    assert ease.on_path(moved).table.tolerance == 1e-7


def test_a_motion_asked_the_same_many_frames_again_answers_the_same_and_its_copy_is_its_own():
    frames = np.arange(1.0, 301.0)
    first = PathMotion(LECTURE_PATH, EaseTiming.from_speed_constraints(22, 34, 67))
    fresh = PathMotion(LECTURE_PATH, EaseTiming.from_speed_constraints(22, 34, 67))
    u = first.u_at(frames)
    u[:] = -1.0  # the caller's array: the remembered one is not touched
    again = first.u_at(frames)
    np.testing.assert_array_equal(again, fresh.u_at(frames))
    np.testing.assert_array_equal(first.u_at(frames + 0.5), fresh.u_at(frames + 0.5))
    np.testing.assert_array_equal(first.position(frames), fresh.position(frames))


def test_a_motion_remembers_the_positions_of_its_remembered_frames_and_forgets_them_with_them():
    frames = np.arange(1.0, 301.0)
    motion = PathMotion(LECTURE_PATH, EaseTiming.from_speed_constraints(22, 34, 67))
    fresh = PathMotion(LECTURE_PATH, EaseTiming.from_speed_constraints(22, 34, 67))
    expected = np.asarray(LECTURE_PATH.evaluate(fresh.u_at(frames)))
    first = motion.position(frames)
    np.testing.assert_array_equal(first, expected)
    first[:] = -1.0  # the caller's array: the remembered one is not touched
    np.testing.assert_array_equal(motion.position(frames), expected)
    # other many frames replace the remembered u, and the positions with it
    np.testing.assert_array_equal(motion.u_at(frames + 0.5), fresh.u_at(frames + 0.5))
    np.testing.assert_array_equal(
        motion.position(frames + 0.5), np.asarray(LECTURE_PATH.evaluate(fresh.u_at(frames + 0.5)))
    )
    np.testing.assert_array_equal(
        motion.position(frames), np.asarray(LECTURE_PATH.evaluate(fresh.u_at(frames)))
    )
    np.testing.assert_array_equal(
        motion.position(frames + 0.25),
        np.asarray(LECTURE_PATH.evaluate(fresh.u_at(frames + 0.25))),
    )
    # u asked first, positions after: the positions are those of that u
    other = PathMotion(LECTURE_PATH, EaseTiming.from_speed_constraints(22, 34, 67))
    other.u_at(frames)
    np.testing.assert_array_equal(other.position(frames), expected)
    np.testing.assert_array_equal(other.position(frames[:1]), expected[:1])
    assert other.position(float(frames[0])).shape == expected[0].shape


def test_a_motion_remembers_its_last_single_frame_and_answers_another_afresh():
    motion = PathMotion(LECTURE_PATH, EaseTiming.from_speed_constraints(22, 34, 67))
    fresh = PathMotion(LECTURE_PATH, EaseTiming.from_speed_constraints(22, 34, 67))
    frames = np.arange(1.0, 301.0)
    expected = fresh.u_at(frames)
    for i in (10, 10, 11, 10, 250):
        assert motion.u_at(float(frames[i])) == expected[i]
        np.testing.assert_array_equal(motion.u_at(frames[i : i + 1]), expected[i : i + 1])
        np.testing.assert_array_equal(
            motion.position(float(frames[i])), np.asarray(LECTURE_PATH.evaluate(expected[i]))
        )
    answer = motion.u_at(frames[250:251])
    answer[:] = -1.0  # the caller's array: the remembered u is not touched
    assert motion.u_at(float(frames[250])) == expected[250]
