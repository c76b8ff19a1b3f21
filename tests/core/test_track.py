"""Track: evaluation, extrapolation, derivatives, editing and round trips, against oracles.

Oracles: scipy's CubicHermiteSpline (a Bézier with handles at thirds is the Hermite cubic), an
independent bisection + de Casteljau solve of every Bézier segment, numeric differentiation,
``core.easing.ease_value`` for the presets, and hand-worked cases.
"""

import copy
import itertools
import json
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from core.easing import ease_value
from core.handles import compute_handles, correct_segment
from core.track import (
    EXTRAPOLATIONS,
    INTERPOLATIONS,
    KEY_COLUMNS,
    KEY_SNAP,
    SMOOTHINGS,
    TANGENT_MODES,
    Key,
    KeyClipboard,
    Track,
    TrackDelta,
)

# --- helpers -----------------------------------------------------------------------------------


def _free_track(frames, values, left_reach, left_rise, right_reach, right_rise, **kwargs):
    """Free handles given as reach (fraction of the neighbouring gap) and rise (value offset)."""
    frames = np.asarray(frames, dtype=float)
    gaps = np.diff(frames)
    before = np.concatenate([[gaps[0]], gaps]) * np.asarray(left_reach)
    after = np.concatenate([gaps, [gaps[-1]]]) * np.asarray(right_reach)
    left = np.column_stack([frames - before, np.asarray(values) - np.asarray(left_rise)])
    right = np.column_stack([frames + after, np.asarray(values) + np.asarray(right_rise)])
    return Track.from_keys(frames, values, tangent="free", left=left, right=right, **kwargs)


def _blender_correction(p0, h0, h1, p1):
    """BKE_fcurve_correct_bezpart written out again: each over-long handle scaled to the span."""
    span = (p1[:, 0] - p0[:, 0])[:, None]
    reach0 = (h0[:, 0] - p0[:, 0])[:, None]
    reach1 = (p1[:, 0] - h1[:, 0])[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        h0 = np.where(reach0 > span, p0 + (h0 - p0) * span / reach0, h0)
        h1 = np.where(reach1 > span, p1 + (h1 - p1) * span / reach1, h1)
    return h0, h1


def _reference(track, t):
    """Bézier values by 200 halvings of x(u) = t and de Casteljau in y, per sample."""
    f, v = track.frames, track.values
    t = np.atleast_1d(np.asarray(t, dtype=float))
    i = np.clip(np.searchsorted(f, t, side="right") - 1, 0, f.size - 2)
    p0 = np.column_stack([f[i], v[i]])
    p1 = np.column_stack([f[i + 1], v[i + 1]])
    h0, h1 = _blender_correction(p0, track.right_handles[i], track.left_handles[i + 1], p1)

    def point(u):
        w = u[:, None]
        a, b, c = p0 + w * (h0 - p0), h0 + w * (h1 - h0), h1 + w * (p1 - h1)
        d, e = a + w * (b - a), b + w * (c - b)
        return d + w * (e - d)

    low, high = np.zeros_like(t), np.ones_like(t)
    for _ in range(200):
        middle = 0.5 * (low + high)
        below = point(middle)[:, 0] < t
        low, high = np.where(below, middle, low), np.where(below, high, middle)
    return point(0.5 * (low + high))[:, 1]


def _off_keys(track, t, margin=KEY_SNAP):
    """Frames at least margin away from every key (nearer ones snap to the key's value)."""
    f = track.frames
    at = np.clip(np.searchsorted(f, t), 1, max(f.size - 1, 1))
    gap = np.minimum(np.abs(t - f[at - 1]), np.abs(t - f[np.minimum(at, f.size - 1)]))
    return t[gap >= margin]


def _x_monotone(p0, h0, h1, p1):
    """Whether x(u) of the corrected segment never decreases (Bernstein form of x′(u) ≥ 0)."""
    (h0c,), (h1c,) = correct_segment(p0[None], np.asarray(h0)[None], np.asarray(h1)[None], p1[None])
    span = p1[0] - p0[0]
    a = (h0c[0] - p0[0]) / span
    c = (h1c[0] - p0[0]) / span
    u = np.linspace(0.0, 1.0, 2001)
    derivative = a * (1 - u) ** 2 + 2 * (c - a) * u * (1 - u) + (1 - c) * u**2
    return a >= 0.0 and c <= 1.0 and bool(np.all(derivative >= -1e-12))


gaps = st.lists(st.floats(0.5, 5.0), min_size=2, max_size=7)


@st.composite
def key_columns(draw, min_keys=2, max_keys=7):
    count = draw(st.integers(min_keys, max_keys))
    frame_gaps = draw(st.lists(st.floats(0.5, 5.0), min_size=count - 1, max_size=count - 1))
    frames = np.concatenate([[draw(st.floats(-20.0, 20.0))], np.zeros(count - 1)])
    frames[1:] = frames[0] + np.cumsum(frame_gaps)
    values = np.array(draw(st.lists(st.floats(-10.0, 10.0), min_size=count, max_size=count)))
    return frames, values


@st.composite
def free_tracks(draw, max_reach=0.95, tiny=True):
    """Free handles with reaches up to max_reach of the gap, some nearly vertical."""
    frames, values = draw(key_columns())
    k = frames.size
    reach = st.one_of(st.floats(0.0, max_reach), st.sampled_from([0.0, 1e-9, 1e-6]))
    reach = reach if tiny else st.floats(0.05, max_reach)
    rise = st.floats(-10.0, 10.0)
    lists = [draw(st.lists(strategy, min_size=k, max_size=k)) for strategy in (reach, rise) * 2]
    return _free_track(frames, values, *lists)


# --- hand cases ----------------------------------------------------------------------------------


def test_linear_segments_interpolate_linearly():
    track = Track.from_keys([0, 10, 20], [0, 10, 30], interpolation="linear")
    assert track.evaluate(2.5) == pytest.approx(2.5)
    assert track.evaluate(15.0) == pytest.approx(20.0)
    np.testing.assert_allclose(track.evaluate([5.0, 15.0], n=1), [1.0, 2.0])
    np.testing.assert_array_equal(track.evaluate([5.0, 15.0], n=2), [0.0, 0.0])


def test_constant_segments_hold_the_left_key_value():
    track = Track.from_keys([0, 10, 20], [1, 5, -2], interpolation="constant")
    np.testing.assert_array_equal(track.evaluate([0.0, 3.0, 9.99, 10.0, 19.0]), [1, 1, 1, 5, 5])
    np.testing.assert_array_equal(track.evaluate([3.0, 15.0], n=1), [0.0, 0.0])


def test_bezier_with_handles_at_thirds_is_the_hermite_cubic():
    frames = np.array([0.0, 2.0, 7.0, 8.0, 12.0])
    values = np.array([1.0, -2.0, 4.0, 0.5, 3.0])
    slopes = np.array([0.5, -1.0, 2.0, 0.0, 3.0])
    gaps = np.diff(frames)
    before = np.concatenate([[gaps[0]], gaps]) / 3
    after = np.concatenate([gaps, [gaps[-1]]]) / 3
    left = np.column_stack([frames - before, values - slopes * before])
    right = np.column_stack([frames + after, values + slopes * after])
    track = Track.from_keys(frames, values, tangent="free", left=left, right=right)
    hermite = CubicHermiteSpline(frames, values, slopes)
    t = np.linspace(0.0, 12.0, 1001)
    np.testing.assert_allclose(track.evaluate(t), hermite(t), atol=1e-12)
    np.testing.assert_allclose(track.evaluate(t, n=1), hermite(t, 1), atol=1e-10)
    np.testing.assert_allclose(track.evaluate(t, n=2), hermite(t, 2), atol=1e-8)


def test_two_auto_clamped_keys_ease_symmetrically():
    track = Track.from_keys([0, 10], [0, 1])
    left, right = track.keys[0], track.keys[1]
    assert left.right[1] == 0.0 and right.left[1] == 1.0  # flattened under constant extrapolation
    assert track.evaluate(5.0) == pytest.approx(0.5)
    t = np.linspace(0.5, 4.5, 9)
    np.testing.assert_allclose(track.evaluate(t) + track.evaluate(10.0 - t), 1.0, atol=1e-12)
    assert track.evaluate(0.5, n=1) < track.evaluate(5.0, n=1)


def test_handles_are_those_of_core_handles():
    frames, values = [0.0, 3.0, 5.0, 11.0], [0.0, 2.0, -1.0, 4.0]
    modes = ["auto", "auto-clamped", "natural", "linear"]
    track = Track.from_keys(frames, values, tangent=modes, extrapolation="linear")
    zeros = np.zeros((4, 2))
    left, right = compute_handles(frames, values, modes, ["bezier"] * 4, zeros, zeros, "linear")
    np.testing.assert_array_equal(track.left_handles, left)
    np.testing.assert_array_equal(track.right_handles, right)


def test_easing_segments_follow_core_easing_with_the_left_keys_parameters():
    track = Track.from_keys(
        [0, 8, 20],
        [1, 6, 2],
        interpolation=["back-out", "elastic-in-out", "linear"],
        back=[2.5, 1.0, 1.0],
        amplitude=[0.0, 3.0, 0.0],
        period=[1.0, 2.5, 1.0],
    )
    t = np.array([0.5, 3.0, 7.5])
    expected = ease_value("back", "out", t, 1.0, 5.0, back=2.5, duration=8.0)
    np.testing.assert_allclose(track.evaluate(t), expected, atol=1e-14)
    t2 = np.array([9.0, 13.0, 19.5])
    expected2 = ease_value(
        "elastic", "in-out", t2 - 8.0, 6.0, -4.0, amplitude=3.0, period=2.5, duration=12.0
    )
    np.testing.assert_allclose(track.evaluate(t2), expected2, atol=1e-14)
    slope = ease_value("elastic", "in-out", t2 - 8.0, 6.0, -4.0, 1.70158, 3.0, 2.5, 12.0, n=1)
    np.testing.assert_allclose(track.evaluate(t2, n=1), slope, atol=1e-12)


def test_every_interpolation_name_evaluates():
    for name in INTERPOLATIONS:
        track = Track.from_keys([0, 4, 10], [0, 3, -1], interpolation=name)
        out = track.evaluate(np.linspace(-1, 11, 50))
        assert np.all(np.isfinite(out)), name
        assert track.evaluate(4.0) == 3.0


def test_scalar_frames_give_floats_and_arrays_give_arrays():
    track = Track.from_keys([0, 10], [0, 1])
    assert isinstance(track.evaluate(3), float)
    assert track.evaluate(np.array([1.0, 2.0])).shape == (2,)
    assert track.evaluate(np.array([])).shape == (0,)


@settings(deadline=None, max_examples=40)
@given(
    st.lists(st.floats(1e-3, 5.0), min_size=1, max_size=40),
    st.lists(st.floats(-0.1, 1.1), min_size=1, max_size=60),
    st.booleans(),
)
def test_unsorted_frames_evaluate_like_sorted_ones(gaps, fractions, clustered):
    if clustered:  # many keys packed together: the lookup falls back to a binary search
        gaps = [*gaps, *([1e-3] * 12), 50.0]
    frames = np.concatenate([[0.0], np.cumsum(gaps)])
    values = np.sin(frames)
    track = Track.from_keys(frames, values, tangent="auto", extrapolation="cycle")
    t = np.concatenate([frames[0] + np.array(fractions) * (frames[-1] - frames[0]), frames])
    t = np.random.default_rng(len(t)).permutation(t)
    order = np.argsort(t, kind="stable")
    np.testing.assert_array_equal(track.evaluate(t)[order], track.evaluate(t[order]))
    np.testing.assert_array_equal(track.evaluate(frames), values)


# --- key snap ----------------------------------------------------------------------------------


def test_a_frame_within_1e_4_of_a_key_returns_its_value_exactly():
    track = _free_track([0, 10, 20], [0, 3, 1], [0.3] * 3, [4, -4, 0], [0.3] * 3, [4, -4, 0])
    t = np.array([10.0 - 0.9e-4, 10.0 + 0.9e-4, 10.0, 20.0 - 0.5e-4, 0.5e-4])
    np.testing.assert_array_equal(track.evaluate(t), [3.0, 3.0, 3.0, 1.0, 0.0])
    order = np.argsort(t)
    np.testing.assert_array_equal(track.evaluate(t[order]), track.evaluate(t)[order])
    assert track.evaluate(10.0 + 2e-4) != 3.0


# --- Bézier solve --------------------------------------------------------------------------------


@settings(deadline=None, max_examples=60)
@given(free_tracks(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20))
def test_bezier_solve_matches_bisection_to_1e_9(track, fractions):
    first, last = track.frame_range
    t = _off_keys(track, first + np.array(fractions) * (last - first))
    assume(t.size)
    np.testing.assert_allclose(track.evaluate(t), _reference(track, t), rtol=0, atol=1e-9)
    np.testing.assert_allclose(track.evaluate(np.sort(t)), _reference(track, np.sort(t)), atol=1e-9)


@settings(deadline=None, max_examples=40)
@given(free_tracks(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20))
def test_few_samples_after_an_edit_solve_as_a_big_batch_does(track, fractions):
    # A few samples right after an edit start the solve without the inverse table; after a big
    # batch they use it. Both must be the bisection root.
    first, last = track.frame_range
    t = _off_keys(track, first + np.array(fractions) * (last - first))
    assume(t.size)
    fresh = Track.from_columns(track.to_columns())
    warm = Track.from_columns(track.to_columns())
    warm.evaluate(np.linspace(first, last, 50_000))
    reference = _reference(track, t)
    np.testing.assert_allclose(fresh.evaluate(t), reference, rtol=0, atol=1e-9)
    np.testing.assert_allclose(warm.evaluate(t), reference, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fresh.evaluate(t, n=1), warm.evaluate(t, n=1), rtol=1e-6, atol=1e-6)


def test_a_copy_evaluates_as_its_original_and_edits_stay_apart():
    track = Track.from_keys([0.0, 1.0, 3.0, 4.0], [0.0, 2.0, -1.0, 1.0])
    track.set_handles(1, (0.2, 4.0), (2.9, -3.0))
    t = np.linspace(0.0, 4.0, 101)
    before = track.evaluate(t)
    other = track.copy()
    # Equal up to rounding: whether the inverse table is built yet changes the Newton start.
    np.testing.assert_allclose(other.evaluate(t), before, rtol=0, atol=1e-12)
    other.move_keys([2], 0.5, 1.0)
    np.testing.assert_allclose(track.evaluate(t), before, rtol=0, atol=1e-12)
    assert np.abs(other.evaluate(t) - before).max() > 0.1
    track.restore(other)
    np.testing.assert_allclose(track.evaluate(t), other.evaluate(t), rtol=0, atol=1e-12)


@settings(deadline=None, max_examples=40)
@given(key_columns(), st.data())
def test_over_long_handles_are_shortened_as_blender_does(columns, data):
    frames, values = columns
    k = frames.size
    long_side = data.draw(st.lists(st.floats(1.0, 4.0), min_size=k, max_size=k))
    short_side = data.draw(st.lists(st.floats(0.05, 0.9), min_size=k, max_size=k))
    rises = data.draw(st.lists(st.floats(-5.0, 5.0), min_size=k, max_size=k))
    track = _free_track(frames, values, long_side, rises, short_side, rises)
    t = _off_keys(track, np.linspace(frames[0], frames[-1], 97))
    np.testing.assert_allclose(track.evaluate(t), _reference(track, t), atol=1e-9)


def test_a_large_sorted_batch_matches_bisection():
    rng = np.random.default_rng(7)
    frames = np.cumsum(rng.uniform(0.5, 2.0, 40))
    k = frames.size
    track = _free_track(
        frames,
        rng.normal(size=k),
        rng.uniform(0, 1, k),
        rng.normal(scale=3, size=k),
        rng.uniform(0, 1, k),
        rng.normal(scale=3, size=k),
    )
    t = np.sort(rng.uniform(frames[0], frames[-1], 200_000))
    out = track.evaluate(t)
    check = _off_keys(track, t[::397])
    np.testing.assert_allclose(track.evaluate(check), _reference(track, check), atol=1e-9)
    # A small call starts Newton from halvings, a big one from the inverse table: the same root,
    # equal to the solve accuracy; the same call always gives the same bits, whatever ran before.
    small = track.evaluate(check)
    np.testing.assert_allclose(out[::397][np.isin(t[::397], check)], small, rtol=0, atol=1e-10)
    np.testing.assert_array_equal(track.evaluate(t), out)
    np.testing.assert_array_equal(track.evaluate(check), small)


@pytest.mark.parametrize("keys", [40, 3000])
def test_a_big_sorted_batch_gives_the_bits_of_the_same_frames_unsorted(keys):
    # Sorted frames copy each segment's coefficients by np.repeat, unsorted ones gather them: the
    # numbers are the same, so are the results, with the inverse table (40 keys) or without it and
    # with blocks spread over many segments (3000 keys, 20 frames each), n = 0, 1, 2.
    rng = np.random.default_rng(keys)
    frames = np.cumsum(rng.uniform(0.5, 2.0, keys))
    track = _free_track(
        frames,
        rng.normal(size=keys),
        rng.choice([0.0, 1e-6, 0.3, 0.9, 1.0], keys),
        rng.normal(scale=3, size=keys),
        rng.choice([0.0, 1e-6, 0.3, 0.9, 1.0], keys),
        rng.normal(scale=3, size=keys),
    )
    track.set_interpolation(np.arange(0, keys, 7), "linear")  # several kinds: chosen subsets
    t = np.sort(np.concatenate([rng.uniform(frames[0] - 3, frames[-1] + 3, 60_000), frames]))
    shuffled = rng.permutation(t.size)
    for n in (0, 1, 2):
        expected = track.evaluate(t, n=n)
        np.testing.assert_array_equal(track.evaluate(t[shuffled], n=n), expected[shuffled])
    check = _off_keys(track, t[(t > frames[0]) & (t < frames[-1])][::50])
    bezier = np.isin(np.searchsorted(frames, check) - 1, np.flatnonzero(np.arange(keys) % 7))
    np.testing.assert_allclose(
        track.evaluate(check[bezier]), _reference(track, check[bezier]), rtol=0, atol=1e-9
    )


# --- derivatives -------------------------------------------------------------------------------


@settings(deadline=None, max_examples=40)
@given(free_tracks(tiny=False), st.lists(st.floats(0.05, 0.95), min_size=1, max_size=8))
def test_bezier_derivatives_match_finite_differences(track, fractions):
    f = track.frames
    i = np.arange(len(fractions)) % (f.size - 1)
    t = f[i] + np.array(fractions) * np.diff(f)[i]
    h = 1e-6
    slope = track.evaluate(t, n=1)
    numeric = (track.evaluate(t + h) - track.evaluate(t - h)) / (2 * h)
    np.testing.assert_allclose(slope, numeric, rtol=1e-5, atol=1e-5 * (1 + np.abs(slope).max()))
    curvature = track.evaluate(t, n=2)
    numeric2 = (track.evaluate(t + h, n=1) - track.evaluate(t - h, n=1)) / (2 * h)
    scale = 1 + np.abs(curvature).max()
    np.testing.assert_allclose(curvature, numeric2, rtol=1e-4, atol=1e-4 * scale)


@pytest.mark.parametrize("name", ["linear", "sine-in-out", "back-in", "quad-out", "bounce-out"])
def test_preset_derivatives_match_finite_differences(name):
    track = Track.from_keys([0, 7, 15], [2, -3, 4], interpolation=name)
    t = np.array([1.3, 3.1, 5.9, 8.2, 11.0, 14.1])
    h = 1e-6
    numeric = (track.evaluate(t + h) - track.evaluate(t - h)) / (2 * h)
    np.testing.assert_allclose(track.evaluate(t, n=1), numeric, rtol=1e-6, atol=1e-6)
    numeric2 = (track.evaluate(t + h, n=1) - track.evaluate(t - h, n=1)) / (2 * h)
    np.testing.assert_allclose(track.evaluate(t, n=2), numeric2, rtol=1e-5, atol=1e-5)


def test_a_zero_length_handle_has_a_finite_slope_at_its_key():
    track = Track.from_keys(
        [0, 10], [0, 5], tangent="free", left=[[-1, 0], [9, 5]], right=[[0, 0], [11, 5]]
    )
    assert math.isfinite(track.evaluate(0.0, n=1))
    assert track.evaluate(0.0, n=1) == pytest.approx(track.evaluate(1e-7, n=1), rel=1e-2, abs=1e-3)


def test_a_vertical_handle_gives_an_infinite_slope_at_its_key():
    track = Track.from_keys(
        [0, 10], [0, 5], tangent="free", left=[[-1, 0], [9, 5]], right=[[0, 3], [11, 5]]
    )
    assert track.evaluate(0.0, n=1) == math.inf


# --- extrapolation -------------------------------------------------------------------------------


def test_constant_extrapolation_holds_the_end_values():
    track = Track.from_keys([2, 5, 9], [1, 4, -3], extrapolation="constant")
    np.testing.assert_array_equal(track.evaluate([-10.0, 1.9, 9.1, 50.0]), [1, 1, -3, -3])
    np.testing.assert_array_equal(track.evaluate([-10.0, 50.0], n=1), [0.0, 0.0])


def test_linear_extrapolation_of_a_bezier_end_follows_its_outer_handle():
    track = Track.from_keys(
        [0, 10],
        [1, 2],
        tangent="free",
        extrapolation="linear",
        left=[[-2, 0], [8, 2]],
        right=[[3, 1], [12, 5]],
    )
    assert track.evaluate(-4.0) == pytest.approx(1 - 4 * 0.5)
    assert track.evaluate(14.0) == pytest.approx(2 + 4 * 1.5)
    np.testing.assert_allclose(track.evaluate([-4.0, 14.0], n=1), [0.5, 1.5])


def test_linear_extrapolation_of_a_linear_end_follows_the_neighbour_key():
    track = Track.from_keys(
        [0, 10, 12], [1, 2, 6], interpolation="linear", extrapolation="linear", tangent="free"
    )
    assert track.evaluate(-10.0) == pytest.approx(0.0)
    assert track.evaluate(13.0) == pytest.approx(8.0)


def test_linear_extrapolation_of_a_constant_end_or_flat_handle_is_constant():
    track = Track.from_keys(
        [0, 10], [1, 2], interpolation="constant", extrapolation=("linear", "linear")
    )
    np.testing.assert_array_equal(track.evaluate([-5.0, 15.0]), [1.0, 2.0])
    vertical = Track.from_keys(
        [0, 10],
        [1, 2],
        tangent="free",
        extrapolation="linear",
        left=[[0, 5], [10, 2]],
        right=[[3, 1], [10, 2]],
    )
    np.testing.assert_array_equal(vertical.evaluate([-5.0, 15.0]), [1.0, 2.0])


def test_a_single_key_is_constant_unless_linear_follows_its_handle():
    lone = Track.from_keys([5], [2])
    np.testing.assert_array_equal(lone.evaluate([-1.0, 5.0, 9.0]), [2.0, 2.0, 2.0])
    sloped = Track.from_keys(
        [5], [2], tangent="free", extrapolation="linear", left=[[4, 1]], right=[[7, 6]]
    )
    np.testing.assert_allclose(sloped.evaluate([3.0, 5.0, 6.0]), [0.0, 2.0, 4.0])
    linear_key = Track.from_keys(
        [5], [2], interpolation="linear", extrapolation="linear", tangent="free",
        left=[[4, 1]], right=[[7, 6]],
    )  # fmt: skip
    np.testing.assert_array_equal(linear_key.evaluate([0.0, 9.0]), [2.0, 2.0])
    for mode in ("cycle", "cycle-offset", "oscillate"):
        assert Track.from_keys([5], [2], extrapolation=mode).evaluate(100.0) == 2.0


@settings(deadline=None, max_examples=40)
@given(key_columns(), st.lists(st.floats(-30.0, 30.0), min_size=1, max_size=10))
def test_cycle_repeats_the_keyed_range(columns, offsets):
    frames, values = columns
    track = Track.from_keys(frames, values, extrapolation="cycle", tangent="auto")
    first, last = track.frame_range
    span = last - first
    inside = _off_keys(track, first + np.mod(np.array(offsets), span), margin=1e-3)
    assume(inside.size)
    for repeat in (-2, -1, 1, 3):
        np.testing.assert_allclose(
            track.evaluate(inside + repeat * span), track.evaluate(inside), atol=1e-9
        )
        np.testing.assert_allclose(
            track.evaluate(inside + repeat * span, n=1), track.evaluate(inside, n=1), atol=1e-6
        )


@settings(deadline=None, max_examples=40)
@given(key_columns(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=10))
def test_cycle_offset_shifts_each_repeat_by_the_keyed_change(columns, fractions):
    frames, values = columns
    track = Track.from_keys(frames, values, extrapolation="cycle-offset")
    first, last = track.frame_range
    span, change = last - first, values[-1] - values[0]
    inside = _off_keys(track, first + np.array(fractions) * span, margin=1e-3)
    assume(inside.size)
    for repeat in (-2, -1, 1, 2):
        np.testing.assert_allclose(
            track.evaluate(inside + repeat * span),
            track.evaluate(inside) + repeat * change,
            atol=1e-9,
        )


@settings(deadline=None, max_examples=40)
@given(key_columns(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=10))
def test_oscillate_mirrors_time_at_each_end(columns, fractions):
    frames, values = columns
    track = Track.from_keys(frames, values, extrapolation="oscillate")
    first, last = track.frame_range
    span = last - first
    d = _off_keys(track, first + np.array(fractions) * span, margin=1e-3) - first
    assume(d.size)
    np.testing.assert_allclose(track.evaluate(first - d), track.evaluate(first + d), atol=1e-9)
    np.testing.assert_allclose(track.evaluate(last + d), track.evaluate(last - d), atol=1e-9)
    np.testing.assert_allclose(
        track.evaluate(last + d, n=1), -track.evaluate(last - d, n=1), atol=1e-6
    )
    np.testing.assert_allclose(
        track.evaluate(first + d + 2 * span), track.evaluate(first + d), atol=1e-9
    )


def _blender_cycles_time(t, first, last, change, mode):
    """fcm_cycles_time + fcm_cycles_evaluate for a frame outside [first, last], infinite cycles of
    one mode on both sides: (the frame the keys are evaluated at, the value offset added)."""
    side, ofs = (-1, first) if t < first else (1, last)
    period = last - first
    cycle = side * (t - ofs) / period
    cyct = math.fmod(t - ofs, period)
    offset = 0.0
    if mode == "cycle-offset":
        offset = (math.floor if side < 0 else math.ceil)((t - ofs) / period) * change
    if cyct == 0.0:
        evaltime = last if side == 1 else first
        if mode == "oscillate" and int(cycle) % 2:
            evaltime = first if side == 1 else last
    elif mode == "oscillate" and int(cycle + 1) % 2:
        evaltime = (first if side < 0 else last) - cyct
    else:
        evaltime = first + cyct
    if evaltime < first:
        evaltime += period
    return evaltime, offset


def test_a_whole_number_of_periods_past_the_last_key_is_the_last_key_like_blender():
    track = Track.from_keys([0, 10, 20], [1, 4, -2], interpolation="linear", extrapolation="cycle")
    t = np.array([-40.0, -20.0, 40.0, 60.0])
    np.testing.assert_array_equal(track.evaluate(t), [1.0, 1.0, -2.0, -2.0])
    # the left limit after the keys (incoming slope), the right limit before them
    np.testing.assert_allclose(track.evaluate(t, n=1), [0.3, 0.3, -0.6, -0.6], rtol=1e-15)
    track.set_extrapolation("cycle-offset")  # each repeat shifted by −3
    np.testing.assert_array_equal(track.evaluate(t), [7.0, 4.0, -5.0, -8.0])
    track.set_extrapolation("cycle", "linear")  # one side only: counted from the first key there
    assert track.evaluate(-20.0) == 1.0 and track.evaluate(40.0) == pytest.approx(-14.0)


@pytest.mark.parametrize("mode", ["cycle", "cycle-offset", "oscillate"])
def test_cycles_map_frames_as_blenders_cycles_modifier_does(mode):
    frames = [1.5, 2.75, 5.0, 8.25]
    track = Track.from_keys(frames, [0.5, 3.0, -1.25, 2.0], extrapolation=mode)
    first, last, period = 1.5, 8.25, 6.75
    boundaries = [end + n * period for end in (first, last) for n in (-3, -2, -1, 1, 2, 3)]
    between = [first - 7.3, first - 0.6, last + 0.8, last + 9.1, last + 2 * period + 3.5]
    t = np.array([x for x in boundaries + between if not first <= x <= last])
    mapped = [_blender_cycles_time(x, first, last, 2.0 - 0.5, mode) for x in t]
    local = np.array([m[0] for m in mapped])
    offset = np.array([m[1] for m in mapped])
    np.testing.assert_allclose(track.evaluate(t), track.evaluate(local) + offset, atol=1e-12)
    at_boundaries = np.isin(t, boundaries)
    assert np.all(np.isin(local[at_boundaries], [first, last]))


def test_each_side_extrapolates_on_its_own():
    track = Track.from_keys(
        [0, 10], [0, 10], interpolation="linear", extrapolation=("cycle", "linear")
    )
    assert track.extrapolation == ("cycle", "linear")
    assert track.evaluate(-3.0) == pytest.approx(7.0)
    assert track.evaluate(13.0) == pytest.approx(13.0)
    track.set_extrapolation("constant")
    assert track.extrapolation == ("constant", "constant")
    track.extrapolation = ("oscillate", "cycle-offset")
    assert track.evaluate(-3.0) == pytest.approx(3.0)
    assert track.evaluate(13.0) == pytest.approx(13.0)


# --- handle limits and auto-clamped ------------------------------------------------------------


drags = st.lists(
    st.tuples(
        st.integers(0, 6),
        st.sampled_from(["left", "right"]),
        st.floats(-40.0, 40.0),
        st.floats(-20.0, 20.0),
        st.booleans(),
    ),
    min_size=1,
    max_size=12,
)


@settings(deadline=None, max_examples=60)
@given(key_columns(), st.sampled_from(TANGENT_MODES), drags)
def test_no_bezier_segment_runs_backwards_after_any_drag(columns, mode, moves):
    frames, values = columns
    track = Track.from_keys(frames, values, tangent=mode)
    for index, side, x, y, both in moves:
        i = index % len(track)
        if both:
            track.set_handles(i, left=(x, y)) if side == "left" else track.set_handles(
                i, right=(x, y)
            )
        else:
            track.set_handle(i, side, (x, y))
        f = track.frames
        key = track.keys[i]
        handle = key.left if side == "left" else key.right
        # Stored as given on its own side of the key (Blender); evaluation corrects a copy.
        if side == "left":
            assert handle[0] <= f[i]
        else:
            assert handle[0] >= f[i]
        if key.tangent == "free":
            assert handle == (max(x, f[i]) if side == "right" else min(x, f[i]), y)
    keys = track.keys
    for a, b in itertools.pairwise(keys):
        p0, p1 = np.array([a.frame, a.value]), np.array([b.frame, b.value])
        assert _x_monotone(p0, a.right, b.left, p1)
    t = np.linspace(frames[0] - 1, frames[-1] + 1, 301)
    assert np.all(np.isfinite(track.evaluate(t)))


@settings(deadline=None, max_examples=60)
@given(key_columns(min_keys=2, max_keys=8), st.sampled_from(["constant", "linear"]))
def test_auto_clamped_never_overshoots_its_keys(columns, extrapolation):
    frames, values = columns
    track = Track.from_keys(frames, values, extrapolation=extrapolation)
    for i in range(frames.size - 1):
        t = np.linspace(frames[i], frames[i + 1], 201)
        out = track.evaluate(t)
        low, high = sorted((values[i], values[i + 1]))
        assert np.all(out >= low - 1e-9) and np.all(out <= high + 1e-9)


def test_dragging_an_auto_handle_makes_the_key_aligned():
    track = Track.from_keys([0, 10, 20], [0, 5, 0], tangent="auto")
    length = np.hypot(*(np.array(track.keys[1].right) - (10, 5)))
    track.set_handle(1, "right", (13, 8))
    key = track.keys[1]
    assert key.tangent == "aligned"
    assert key.right == (13.0, 8.0)
    opposite = np.array(key.left) - (10, 5)
    np.testing.assert_allclose(opposite / np.hypot(*opposite), -np.array([3, 3]) / np.hypot(3, 3))
    assert np.hypot(*opposite) == pytest.approx(length)


def test_dragging_a_free_handle_moves_only_that_handle():
    track = Track.from_keys([0, 10, 20], [0, 5, 0], tangent="free")
    before = track.keys[1].left
    track.set_handle(1, "right", (14, 9))
    assert track.keys[1].left == before and track.keys[1].right == (14.0, 9.0)
    assert track.keys[1].tangent == "free"


def test_dragging_a_vector_handle_makes_the_key_free_as_blender_does():
    track = Track.from_keys([0, 10, 20], [0, 5, 0], tangent="linear")
    before = track.keys[1].left
    track.set_handle(1, "right", (12, 1))
    assert track.keys[1].tangent == "free" and track.keys[1].left == before


def _blender_segment(p0, h0, h1, p1, t):
    """One Bézier key segment at frames t as Blender evaluates it: BKE_fcurve_correct_bezpart on
    copies of the handles (each one longer in frame than the segment scaled towards its key along
    its own direction, by span / its frame extent), then x(u) = t by 200 halvings and y(u)."""
    p0, h0, h1, p1 = (np.asarray(p, dtype=float) for p in (p0, h0, h1, p1))
    span, reach0, reach1 = p1[0] - p0[0], abs(p0[0] - h0[0]), abs(p1[0] - h1[0])
    if reach0 > span:
        h0 = p0 - (span / reach0) * (p0 - h0)
    if reach1 > span:
        h1 = p1 - (span / reach1) * (p1 - h1)
    out = []
    for frame in np.atleast_1d(t):
        low, high = 0.0, 1.0
        for _ in range(200):
            u = 0.5 * (low + high)
            x = (1 - u) ** 3 * p0[0] + 3 * (1 - u) ** 2 * u * h0[0]
            x += 3 * (1 - u) * u**2 * h1[0] + u**3 * p1[0]
            low, high = (u, high) if x < frame else (low, u)
        u = 0.5 * (low + high)
        y = (1 - u) ** 3 * p0[1] + 3 * (1 - u) ** 2 * u * h0[1]
        out.append(y + 3 * (1 - u) * u**2 * h1[1] + u**3 * p1[1])
    return np.array(out)


def test_a_dragged_handle_is_stored_as_given_on_its_own_side_like_blender():
    left = [[-3.0, 0.0], [7.0, 5.0], [17.0, 0.0]]
    right = [[3.0, 2.0], [13.0, 5.0], [23.0, 0.0]]
    track = Track.from_keys([0, 10, 20], [0, 5, 0], tangent="free", left=left, right=right)
    track.set_handle(1, "right", (5, 9))  # wrong side: onto the key's frame, value kept
    assert track.keys[1].right == (10.0, 9.0)
    track.set_handle(1, "right", (35, 9))  # past the next key: stored as given
    assert track.keys[1].right == (35.0, 9.0) and track.keys[1].left == (7.0, 5.0)
    np.testing.assert_array_equal(track.right_handles[1], [35.0, 9.0])
    # Evaluation shortens a copy along the handle's own direction to the segment's length:
    # (10, 5) + 0.4 · (25, 4) = (20, 6.6); the old neighbour clamp (20, 9) gave another curve.
    t = np.array([10.5, 12.0, 15.0, 18.0, 19.5])
    want = _blender_segment((10, 5), (35, 9), (17, 0), (20, 0), t)
    np.testing.assert_allclose(track.evaluate(t), want, rtol=0, atol=1e-12)
    np.testing.assert_allclose(want, _blender_segment((10, 5), (20, 6.6), (17, 0), (20, 0), t))
    assert np.abs(want - _blender_segment((10, 5), (20, 9), (17, 0), (20, 0), t)).max() > 0.5
    track.set_handles(1, left=(-30, 1))
    assert track.keys[1].left == (-30.0, 1.0) and track.keys[1].tangent == "free"
    t = np.array([0.5, 3.0, 6.0, 9.5])
    want = _blender_segment((0, 0), (3, 2), (-30, 1), (10, 5), t)
    np.testing.assert_allclose(track.evaluate(t), want, rtol=0, atol=1e-12)


def test_an_aligned_drag_past_the_neighbour_keeps_the_opposite_handle_collinear():
    track = Track.from_keys([0, 10, 20], [0, 5, 0], tangent="auto-clamped")
    before = np.array(track.keys[1].left) - (10, 5)
    track.set_handle(1, "right", (40, 11))
    key = track.keys[1]
    assert key.tangent == "aligned" and key.right == (40.0, 11.0)
    opposite = np.array(key.left) - (10, 5)
    np.testing.assert_allclose(opposite / np.hypot(*opposite), -np.array([30, 6]) / np.hypot(30, 6))
    assert np.hypot(*opposite) == pytest.approx(np.hypot(*before))
    t = np.array([11.0, 14.0, 17.0])
    left_of_2 = track.keys[2].left
    want = _blender_segment((10, 5), (40, 11), left_of_2, (20, 0), t)
    np.testing.assert_allclose(track.evaluate(t), want, rtol=0, atol=1e-12)


# --- editing -------------------------------------------------------------------------------------


@st.composite
def editable_tracks(draw):
    """Tracks of mixed tangent modes and interpolations, handles reaching at most 0.8 of a gap."""
    frames, values = draw(key_columns(min_keys=2, max_keys=6))
    k = frames.size
    modes = draw(st.lists(st.sampled_from(TANGENT_MODES), min_size=k, max_size=k))
    interps = draw(
        st.lists(
            st.sampled_from(["bezier", "bezier", "linear", "constant"]), min_size=k, max_size=k
        )
    )
    extrapolation = draw(st.sampled_from(EXTRAPOLATIONS))
    smoothing = draw(st.sampled_from(SMOOTHINGS))
    gaps = np.diff(frames)
    reach = draw(st.lists(st.floats(0.05, 0.8), min_size=2 * k, max_size=2 * k))
    rise = draw(st.lists(st.floats(-5.0, 5.0), min_size=2 * k, max_size=2 * k))
    before = np.concatenate([[gaps[0]], gaps]) * reach[:k]
    after = np.concatenate([gaps, [gaps[-1]]]) * reach[k:]
    left = np.column_stack([frames - before, values - np.array(rise[:k])])
    right = np.column_stack([frames + after, values + np.array(rise[k:])])
    return Track.from_keys(
        frames,
        values,
        interpolation=interps,
        tangent=modes,
        extrapolation=extrapolation,
        left=left,
        right=right,
        smoothing=smoothing,
    )


@settings(deadline=None, max_examples=80)
@given(editable_tracks(), st.floats(0.001, 0.999))
def test_inserting_a_key_keeps_the_curve(track, fraction):
    first, last = track.frame_range
    frame = first + fraction * (last - first)
    assume(np.abs(track.frames - frame).min() > 1e-3)
    # Blender's rule: a linear last key extrapolates along the line to its neighbour, which moves.
    ends_on_a_line = track.extrapolation[1] == "linear" and track.interpolations[-1] == "linear"
    assume(not (ends_on_a_line and frame > track.frames[-2]))
    t = np.linspace(first - 5, last + 5, 2001)
    span = last - first
    n = np.arange(-math.ceil(6 / span) - 1, math.ceil(6 / span) + 2)
    images = np.concatenate([frame + n * span, 2 * first - frame + n * span])  # cycle repeats
    t = t[np.abs(t[:, None] - images).min(axis=1) >= 2 * KEY_SNAP]
    before = track.evaluate(t)
    count = len(track)
    index = track.insert_key(frame).target
    assert len(track) == count + 1 and track.frames[index] == frame
    np.testing.assert_allclose(track.evaluate(t), before, atol=1e-9)


def test_inserting_into_an_easing_segment_keeps_the_curve_outside_it_and_at_the_key():
    track = Track.from_keys([0, 5, 12, 20], [0, 4, -2, 1], interpolation="bezier")
    track.set_interpolation(1, "sine-in-out")
    t = np.concatenate([np.linspace(-2, 4.99, 50), np.linspace(12.01, 22, 50)])
    before, at = track.evaluate(t), track.evaluate(8.0)
    index = track.insert_key(8.0).target
    assert track.interpolations[index] == "sine-in-out"
    assert track.values[index] == at
    np.testing.assert_allclose(track.evaluate(t), before, atol=1e-12)


def test_inserting_on_an_existing_key_updates_it_and_a_value_adds_a_plain_key():
    track = Track.from_keys([0, 10, 20], [0, 5, 0])
    assert track.insert_key(10.0 + 1e-7).target == 1 and len(track) == 3
    assert track.insert_key(10.0, value=7.0).target == 1 and track.values[1] == 7.0
    index = track.insert_key(15.0, value=-3.0).target
    assert index == 2 and track.values[2] == -3.0 and track.tangents[2] == "auto-clamped"
    assert track.insert_key(-5.0).target == 0 and track.values[0] == 0.0
    assert track.insert_key(30.0, value=2.0).target == len(track) - 1


def test_moving_keys_keeps_them_sorted_and_a_landing_key_replaces_the_other():
    track = Track.from_keys(
        [0, 10, 20, 30], [0, 1, 2, 3], interpolation=["linear", "constant", "bezier", "linear"]
    )
    moved = track.move_keys([0], 25.0, 10.0).targets.tolist()
    np.testing.assert_array_equal(track.frames, [10, 20, 25, 30])
    np.testing.assert_array_equal(track.values, [1, 2, 10, 3])
    assert moved == [2] and track.interpolations[2] == "linear"
    moved = track.move_keys([2], 5.0 + 5e-7, 0.0).targets.tolist()
    np.testing.assert_array_equal(track.values, [1, 2, 10])
    assert moved == [2] and track.frames[2] == pytest.approx(30.0)


def test_moving_free_keys_moves_their_handles_with_them():
    track = Track.from_keys([0, 10, 20], [0, 5, 0], tangent="free")
    left, right = track.keys[1].left, track.keys[1].right
    track.move_keys([1], 2.0, -1.0)
    assert track.keys[1].left == (left[0] + 2.0, left[1] - 1.0)
    assert track.keys[1].right == (right[0] + 2.0, right[1] - 1.0)


def test_deleting_keys_recomputes_handles_and_keeps_at_least_one():
    track = Track.from_keys([0, 10, 20], [0, 5, 0])
    track.delete_keys([1])
    np.testing.assert_array_equal(track.frames, [0, 20])
    assert track.evaluate(10.0) == pytest.approx(0.0)
    with pytest.raises(ValueError, match="indices: cannot delete every key"):
        track.delete_keys([0, 1])


def test_set_interpolation_and_set_tangent_change_the_named_keys():
    track = Track.from_keys([0, 10, 20], [0, 5, 0], tangent="auto")
    track.set_interpolation([0], "linear")
    assert track.interpolations == ("linear", "bezier", "bezier")
    assert track.evaluate(5.0) == pytest.approx(2.5)
    handles = track.keys[1].left, track.keys[1].right
    track.set_tangent(1, "free")
    assert (track.keys[1].left, track.keys[1].right) == handles
    track.set_handles(1, left=(8, 0), right=(13, 0))
    track.set_tangent(1, "aligned")
    key = track.keys[1]
    assert key.left == (8.0, 0.0)
    direction = np.array([2.0, 5.0]) / math.hypot(2.0, 5.0)  # away from the left handle
    np.testing.assert_allclose(key.right, (10, 5) + math.hypot(3.0, 5.0) * direction)
    track.set_tangent([0, 1, 2], "flat")
    assert all(k.left[1] == k.value == k.right[1] for k in track.keys)


def test_copy_and_paste_keys_at_a_frame():
    track = Track.from_keys([0, 10, 20, 30], [0, 5, 2, 1], tangent=["auto", "free", "free", "auto"])
    clip = track.copy_keys([1, 2])
    assert isinstance(clip, KeyClipboard) and len(clip) == 2 and clip.offsets == (0.0, 10.0)
    source = track.keys[1], track.keys[2]
    pasted = track.paste_keys(clip, 35.0).targets.tolist()
    assert pasted == [4, 5]
    np.testing.assert_array_equal(track.frames, [0, 10, 20, 30, 35, 45])
    for index, original in zip(pasted, source, strict=True):
        key = track.keys[index]
        shift = key.frame - original.frame
        assert key.value == original.value and key.tangent == original.tangent
        assert key.left == pytest.approx((original.left[0] + shift, original.left[1]))
    replaced = track.paste_keys(clip, 20.0).targets.tolist()
    assert replaced == [2, 3]
    np.testing.assert_array_equal(track.frames, [0, 10, 20, 30, 35, 45])
    np.testing.assert_array_equal(track.values, [0, 5, 5, 2, 5, 2])


# --- columns, equality, views --------------------------------------------------------------------


@settings(deadline=None, max_examples=60)
@given(
    st.one_of(editable_tracks(), free_tracks(max_reach=3.0)),
    st.lists(st.floats(-1.5, 2.5), min_size=1, max_size=30),
)
def test_evaluation_never_changes_a_stored_column(track, fractions):
    # Over-long handles are shortened on copies (BKE_fcurve_correct_bezpart): never in the track.
    stored = {column.name: track.column(column.name).tobytes() for column in KEY_COLUMNS}
    plain = track.to_columns()
    first, last = track.frame_range
    t = first + np.array(fractions) * (last - first)
    for n in (0, 1, 2):
        track.evaluate(t, n=n)
        track.evaluate(np.sort(t), n=n)
    track.evaluate(np.linspace(first - 3.0, last + 3.0, 80 * len(track) + 500))  # with the table
    track.bounds()
    for column in KEY_COLUMNS:
        assert track.column(column.name).tobytes() == stored[column.name], column.name
    assert track.to_columns() == plain


@settings(deadline=None, max_examples=40)
@given(editable_tracks())
def test_columns_round_trip_exactly_through_json(track):
    columns = track.to_columns()
    again = Track.from_columns(json.loads(json.dumps(columns)))
    assert again == track
    assert again.to_columns() == columns


def test_continuous_acceleration_tracks_evaluate_as_the_natural_spline_through_their_keys():
    rng = np.random.default_rng(11)
    frames = np.cumsum(rng.uniform(0.5, 3.0, 12))
    values = rng.normal(scale=4.0, size=12)
    track = Track.from_keys(
        frames, values, tangent="auto", extrapolation="linear", smoothing="continuous-acceleration"
    )
    assert track.smoothing == "continuous-acceleration"
    t = _off_keys(track, np.linspace(frames[0], frames[-1], 3001))
    spline = CubicSpline(frames, values, bc_type="natural")
    np.testing.assert_allclose(track.evaluate(t), spline(t), rtol=0, atol=1e-11)
    np.testing.assert_allclose(track.evaluate(t, n=1), spline(t, 1), rtol=0, atol=1e-9)
    classic = Track.from_keys(frames, values, tangent="auto", extrapolation="linear")
    assert classic.smoothing == "none"
    assert np.abs(classic.evaluate(t) - spline(t)).max() > 1e-3


def test_smoothing_is_kept_by_copies_columns_and_equality_and_set_like_extrapolation():
    track = Track.from_keys([0, 2, 5, 6, 9], [0, 3, 1, 2, 0], smoothing="continuous-acceleration")
    for other in (track.copy(), copy.deepcopy(track), Track.from_columns(track.to_columns())):
        assert other.smoothing == "continuous-acceleration" and other == track
    assert track.to_columns()["smoothing"] == "continuous-acceleration"
    assert "smoothing='continuous-acceleration'" in repr(track)
    classic = Track.from_keys([0, 2, 5, 6, 9], [0, 3, 1, 2, 0])
    assert classic != track and classic.to_columns()["smoothing"] == "none"
    before = classic.copy()
    record = classic.set_smoothing("continuous-acceleration")
    assert classic == track
    # every auto handle moves (the end keys' reach becomes a third of the gap): all changed
    assert record.changed.tolist() == [0, 1, 2, 3, 4] and record.span == (-np.inf, np.inf)
    assert record.targets.size == 0 and record.mapping is None
    again = classic.set_smoothing("continuous-acceleration")
    assert again.span is None and again.changed.size == 0
    classic.smoothing = "none"
    assert classic == before
    free = Track.from_keys([0, 2, 5], [0, 3, 1], tangent="free")
    assert free.set_smoothing("continuous-acceleration").span is None  # no auto handle to solve
    with pytest.raises(ValueError, match="name: expected one of"):
        classic.set_smoothing("cubic")


@pytest.mark.parametrize("duplicate", [Track.copy, copy.deepcopy])
def test_copy_is_deep_and_equality_is_exact(duplicate):
    track = Track.from_keys([0, 10, 20], [0, 5, 0])
    other = duplicate(track)
    assert other == track and other is not track
    assert not other.frames.flags.writeable
    other.move_keys([1], 0.0, 1e-12)
    assert other != track and track.values[1] == 5.0
    assert track != "not a track"


def test_keys_view_and_columns_are_read_only():
    track = Track.from_keys([0, 10, 20], [0, 5, 0], interpolation="linear")
    keys = track.keys
    assert len(keys) == 3 and isinstance(keys[0], Key)
    assert keys[-1].frame == 20.0 and [k.value for k in keys] == [0.0, 5.0, 0.0]
    assert [k.frame for k in keys[1:]] == [10.0, 20.0]
    with pytest.raises(IndexError):
        keys[3]
    for column in (track.frames, track.values, track.left_handles, track.right_handles):
        with pytest.raises(ValueError):
            column[0] = 1.0
    with pytest.raises(AttributeError):
        keys[0].value = 3.0  # type: ignore[misc]
    assert track.frame_range == (0.0, 20.0)
    assert track.backs.shape == track.amplitudes.shape == track.periods.shape == (3,)


# --- bad input -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"frames": [0, 2, 1], "values": [0, 0, 0]},
         r"frames\[2\]: frame 1 comes after frame 2: keys go in frame order"),
        ({"frames": [0, 2, 2], "values": [0, 0, 0]},
         r"frames\[2\]: two keys at frame 2 \(frames\[1\] and frames\[2\]\)"),
        ({"frames": [0, 1e-9], "values": [0, 5], "interpolation": "circ-in"},
         r"frames\[1\]: frame 1e-09 is 1e-09 frames after frame 0: keys closer than 1e-06"),
        ({"frames": [0, 1e10], "values": [0, 0]}, r"frames\[1\]: 1e\+10 is outside ±1e\+09"),
        ({"frames": [0, 1], "values": [0, 1e200]}, r"values\[1\]: 1e\+200 is outside ±1e\+12"),
        ({"frames": [0, 1], "values": [0, float("nan")]},
         r"values\[1\]: expected a finite number, got nan"),
        ({"frames": [], "values": []}, "frames: expected at least one key"),
        ({"frames": [0, float("inf")], "values": [0, 1]}, r"frames\[1\]: expected a finite"),
        ({"frames": [0, 1], "values": [0]}, "values: expected 2 numbers"),
        ({"frames": [0, 1], "values": [0, 1], "interpolation": ["linear", "cubic"]},
         r"interpolation\[1\]: expected one of"),
        ({"frames": [0, 1], "values": [0, 1], "tangent": "smooth"}, "tangent: expected one of"),
        ({"frames": [0, 1], "values": [0, 1], "extrapolation": "repeat"},
         r"extrapolation\[0\]: expected one of"),
        ({"frames": [0, 1], "values": [0, 1], "extrapolation": ["cycle"]},
         "extrapolation: expected a name or a"),
        ({"frames": [0, 1], "values": [0, 1], "smoothing": "smooth"},
         "smoothing: expected one of"),
        ({"frames": [0, 1], "values": [0, 1], "amplitude": [0.5, -1]}, r"amplitude\[1\]"),
        ({"frames": [0, 1], "values": [0, 1], "back": [1, 2, 3]}, "back: expected 2 numbers"),
        ({"frames": [0, 1], "values": [0, 1], "left": [[0, 0]]}, r"left: expected shape \(2, 2\)"),
        ({"frames": [0, 1], "values": [0, 1], "right": [[0, 0], [1, float("nan")]]},
         r"right\[1\]: expected finite"),
    ],
)  # fmt: skip
def test_bad_keys_raise_naming_the_argument_and_index(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Track.from_keys(**kwargs)


def test_bad_edits_and_queries_raise_value_errors():
    track = Track.from_keys([0, 10, 20], [0, 5, 0])
    with pytest.raises(ValueError, match="n: expected 0"):
        track.evaluate(1.0, n=3)
    with pytest.raises(ValueError, match="frames: expected finite"):
        track.evaluate([1.0, float("nan")])
    with pytest.raises(ValueError, match=r"indices\[1\]: expected 0 ≤ index < 3, got 5"):
        track.delete_keys([0, 5])
    with pytest.raises(ValueError, match="i: expected an integer index, got True"):
        track.set_handle(True, "left", (1, 1))
    with pytest.raises(ValueError, match=r"i: expected an integer index, got 1\.0"):
        track.set_handle(1.0, "left", (1, 1))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="frame: expected a finite number, got '5'"):
        track.insert_key("5")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="dvalue: expected a finite number, got '1'"):
        track.move_keys([0], 0.0, "1")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="values: expected numbers, got"):
        Track.from_keys([0, 1], ["0", "1"])
    with pytest.raises(ValueError, match="point: expected a finite"):
        track.set_handle(1, "left", ("1", "1"))
    with pytest.raises(ValueError, match="side: expected one of left, right, got 'up'"):
        track.set_handle(1, "up", (1, 1))
    with pytest.raises(ValueError, match="point: expected a finite"):
        track.set_handle(1, "left", (1, float("nan")))
    with pytest.raises(ValueError, match="name: expected one of"):
        track.set_interpolation([0], "cubic")
    with pytest.raises(ValueError, match="mode: expected one of"):
        track.set_tangent([0], "smooth")
    with pytest.raises(ValueError, match="frame: expected a finite number"):
        track.insert_key(float("inf"))
    with pytest.raises(ValueError, match="clipboard: expected a KeyClipboard"):
        track.paste_keys([1, 2], 3.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="columns: missing 'values'"):
        Track.from_columns({"frames": [0.0]})
    with pytest.raises(ValueError, match="columns: unknown column 'colour'"):
        Track.from_columns({"frames": [0.0], "values": [1.0], "colour": "red"})
    assert track == Track.from_keys([0, 10, 20], [0, 5, 0])  # failed edits changed nothing


def test_restore_makes_the_track_an_independent_copy_in_place() -> None:
    live = Track.from_keys([0, 10, 20], [0, 5, 1])
    before = live.copy()
    holder = live
    live.move_keys([1], 2.0, 3.0)
    live.restore(before)
    assert holder is live and live == before
    live.move_keys([0], 1.0, 0.0)
    assert before.frames[0] == 0.0


def test_shaping_handles_are_those_of_bezier_segments_and_linear_ends() -> None:
    track = Track.from_keys(
        [0, 10, 20, 30],
        [0, 5, 1, 2],
        interpolation=["bezier", "linear", "bezier", "bezier"],
        extrapolation=("constant", "linear"),
    )
    left, right = track.shaping_handles()
    assert left.tolist() == [False, True, False, True]
    assert right.tolist() == [True, False, True, True]


def test_frames_at_keys_are_solved_without_the_bisection_fallback(monkeypatch):
    import core.track as track_module

    rng = np.random.default_rng(4)
    frames = np.arange(1.0, 201.0)
    track = Track.from_keys(frames, 30 * np.sin(frames / 40) + rng.normal(scale=4, size=200))
    expected = track.evaluate(frames)
    bisected = []
    original = track_module._bisect
    monkeypatch.setattr(
        track_module, "_bisect", lambda a, b, c, s: bisected.append(s.size) or original(a, b, c, s)
    )
    got = track.copy().evaluate(frames)
    assert bisected == []
    np.testing.assert_allclose(got, track.values, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


@settings(max_examples=300, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0)),
        min_size=1,
        max_size=16,
    ),
    st.booleans(),
)
def test_a_few_samples_get_the_guess_of_the_halvings_by_counting_grid_points(rows, on_grid):
    """``_halve`` counts grid points below s for a few samples: the same guess as halving."""
    import core.track as track_module

    h1, h2, s = (np.array(column) for column in zip(*rows, strict=True))
    if on_grid:  # a sample exactly on a grid point: the halvings' ties go left
        s = np.round(s * 128.0) / 128.0
    c, b, a = 3.0 * h1, 3.0 * h2 - 6.0 * h1, 1.0 - 3.0 * h2 + 3.0 * h1  # x(0) = 0, x(1) = 1
    counted = track_module._halve(a, b, c, s)
    halved = np.full_like(s, 0.5)
    step = 0.25
    for _ in range(track_module._GUESS_HALVINGS):
        x = ((a * halved + b) * halved + c) * halved
        halved += np.where(x < s, step, -step)
        step *= 0.5
    np.testing.assert_array_equal(counted, halved)


# --- bounds remembered (a copy keeps them; every change forgets them) ------------------------


def _fresh_bounds(track: Track, **options) -> np.ndarray:
    """The oracle: bounds of an independent track rebuilt from the plain columns (nothing
    remembered)."""
    return Track.from_columns(track.to_columns()).bounds(**options)


_BOUNDS_EDITS = [
    ("move", lambda t: t.move_keys([1, 2], 0.25, 3.0)),
    ("set value", lambda t: t.set_keys([len(t) - 1], values=[-7.5])),
    ("insert", lambda t: t.insert_key(float(t.frames[-1]) + 4.0, 12.0)),
    ("delete", lambda t: t.delete_keys([len(t) - 1])),
    ("handle", lambda t: t.set_handle(1, "right", (float(t.frames[1]) + 0.5, 40.0))),
    ("interpolation", lambda t: t.set_interpolation([2], "linear")),  # key 3's handle goes
    ("tangent", lambda t: t.set_tangent([3], "flat")),
    ("parameters", lambda t: t.set_parameters([3], amplitude=20.0)),
    ("extrapolation", lambda t: t.set_extrapolation("linear")),
    ("smoothing", lambda t: t.set_smoothing("continuous-acceleration")),
]


@pytest.mark.parametrize(("name", "edit"), _BOUNDS_EDITS, ids=[e[0] for e in _BOUNDS_EDITS])
def test_remembered_bounds_are_forgotten_by_every_edit_and_its_undo(name, edit):
    track = Track.from_keys([0, 10, 20, 30, 40], [0.0, 5.0, 6.0, 8.0, 1.0], tangent="auto")
    track.set_interpolation([3], "elastic-out")  # bounds from the keys, handles and samples
    before = track.bounds()
    assert np.array_equal(track.bounds(), before)
    snapshot = track.copy()
    record = edit(track)
    after = track.bounds()
    assert not np.array_equal(after, before), f"{name}: the edit moves the bounds"
    assert np.array_equal(after, _fresh_bounds(track))
    assert np.array_equal(track.bounds(handles=False), _fresh_bounds(track, handles=False))
    delta = TrackDelta.between(snapshot, track, record)
    track.apply_delta(delta, forward=False)
    assert np.array_equal(track.bounds(), before)
    track.apply_delta(delta, forward=True)
    assert np.array_equal(track.bounds(), after)
    track.restore(snapshot)
    assert np.array_equal(track.bounds(), before)


def test_a_copy_keeps_the_remembered_bounds_until_either_is_edited(monkeypatch):
    track = Track.from_keys(np.arange(1.0, 2001.0), np.sin(np.arange(2000) / 40.0))
    corners = track.bounds()
    corners[:] = 0.0  # the caller's array: the remembered corners are not it
    before = track.bounds()
    assert np.array_equal(before, _fresh_bounds(track))
    evaluations = []
    original = Track._evaluate
    monkeypatch.setattr(
        Track, "_evaluate", lambda self, *a: evaluations.append(1) or original(self, *a)
    )
    twin = copy.deepcopy(track)
    assert np.array_equal(twin.bounds(), before) and evaluations == []  # not sampled again
    twin.move_keys([5], 0.0, 50.0)
    assert np.array_equal(twin.bounds(), _fresh_bounds(twin))
    assert twin.bounds()[1, 1] == pytest.approx(50.0 + math.sin(5 / 40.0))
    assert np.array_equal(track.bounds(), before)  # the original is not the copy
    track.move_keys([7], 0.0, -60.0)
    assert np.array_equal(track.bounds(), _fresh_bounds(track))
    assert np.array_equal(twin.bounds(), _fresh_bounds(twin))
