"""The key tools, each checked against an independent computation.

Oracles: hand cases (a breakdown at 0.5 is the mean of the neighbours), numpy written out here
(Blender's formulas), scipy (``gaussian_filter1d``, ``butter`` + ``sosfiltfilt``) in the tests
only, the track itself evaluated densely (decimate, bake, clean, pin), ``core.quaternion`` for
the Euler filter, and hypothesis properties: every tool's record is exact (a key it does not
name as changed is bit-identical to the key it maps from) and a blend's neutral factor changes
nothing.
"""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy import signal
from scipy.ndimage import gaussian_filter1d

from core import keytools as kt
from core.quaternion import Quaternion
from core.track import KEY_COLUMNS, Track
from tests.core.test_track import editable_tracks


def _row(track, i):
    return [np.asarray(track.column(column.name)[i]).tolist() for column in KEY_COLUMNS]


def _assert_record_exact(before, after, record):
    assert record.old_count == len(before) and record.count == len(after)
    changed = set(record.changed.tolist())
    kept = record.index_map[record.index_map >= 0]
    assert set(record.added.tolist()) == set(range(len(after))) - set(kept.tolist())
    for j, i in enumerate(record.index_map.tolist()):
        if i >= 0 and i not in changed:
            assert _row(before, j) == _row(after, i), (j, i)


def _wavy(count=9, spacing=10.0, **kwargs):
    frames = np.arange(count) * spacing
    return Track.from_keys(frames, np.sin(frames / 7.0) * 3.0 + 0.1 * frames, **kwargs)


# --- slider tools: hand cases and Blender's formulas written out ---------------------------------


def test_breakdown_half_is_the_mean_of_the_neighbours_and_outside_overshoots():
    track = _wavy()
    v = track.values.copy()
    kt.breakdown(track, [3, 4], 0.5)
    assert track.values[3] == track.values[4] == pytest.approx(0.5 * (v[2] + v[5]))
    again = _wavy()
    kt.breakdown(again, [4], 1.25)
    assert again.values[4] == pytest.approx(v[3] + 1.25 * (v[5] - v[3]))
    zero = _wavy()
    kt.breakdown(zero, [4], 0.0)
    assert zero.values[4] == v[3]


def test_a_run_at_an_end_keeps_its_end_key_as_the_missing_neighbour():
    track = _wavy()
    v = track.values.copy()
    record = kt.breakdown(track, [0, 1, 2], 0.5)
    assert track.values[0] == v[0]  # the stand-in stays
    assert track.values[1] == track.values[2] == pytest.approx(0.5 * (v[0] + v[3]))
    lonely = _wavy()
    assert kt.breakdown(lonely, [8], 0.3).changed.size == 0
    assert lonely == _wavy()
    assert record.targets.tolist() == [1, 2]


def test_insert_breakdown_adds_a_key_between_its_neighbours():
    track = _wavy()
    v = track.values.copy()
    record = kt.insert_breakdown(track, 25.0, 0.25)
    assert len(track) == 10 and track.frames[record.target] == 25.0
    assert track.values[record.target] == pytest.approx(v[2] + 0.25 * (v[3] - v[2]))
    on_key = kt.insert_breakdown(track, 40.0 + 1e-8, 0.5)
    assert len(track) == 10 and on_key.target == 5
    with pytest.raises(ValueError, match="between two keys"):
        kt.insert_breakdown(track, -3.0, 0.5)


def test_blends_reach_their_targets_at_full_factor():
    v = _wavy().values.copy()
    track = _wavy()
    kt.blend_to_neighbour(track, [4, 5], -1.0)
    assert track.values[4] == track.values[5] == v[3]
    track = _wavy()
    kt.blend_to_neighbour(track, [4], 0.25)
    assert track.values[4] == pytest.approx(v[4] + 0.25 * (v[5] - v[4]))
    track = _wavy()
    kt.blend_to_default(track, [1, 6], 1.0, default=2.5)
    assert track.values[1] == track.values[6] == 2.5
    track = _wavy()
    kt.scale_average(track, [2, 3, 4], 0.0)
    np.testing.assert_allclose(track.values[2:5], v[2:5].mean())
    track = _wavy()
    kt.push_pull(track, [3, 4, 5], 0.0)
    line = v[2] + (v[6] - v[2]) * (track.frames[3:6] - 20.0) / 40.0
    np.testing.assert_allclose(track.values[3:6], line)
    track = _wavy()
    kt.push_pull(track, [3, 4, 5], 2.0)
    np.testing.assert_allclose(track.values[3:6], line + 2.0 * (v[3:6] - line))


def test_blend_offset_shifts_the_run_as_a_block():
    v = _wavy().values.copy()
    track = _wavy()
    kt.blend_offset(track, [3, 4, 5], 1.0)
    np.testing.assert_allclose(track.values[3:6], v[3:6] + (v[6] - v[5]))
    track = _wavy()
    kt.blend_offset(track, [3, 4, 5], -0.5)
    np.testing.assert_allclose(track.values[3:6], v[3:6] + 0.5 * (v[2] - v[3]))


def test_ease_keys_follow_blenders_sigmoid_between_the_neighbours():
    track = _wavy()
    f, v = track.frames.copy(), track.values.copy()
    factor, width = 0.4, 3.0
    kt.ease_keys(track, [2, 3, 4, 5], factor, sharpness=width)

    def sigmoid(x):
        s = (x + factor) * width
        return (s / math.sqrt(1 + s * s) + 1) / 2

    for i in range(2, 6):
        x = 2 * (f[i] - f[1]) / (f[6] - f[1]) - 1
        blend = (sigmoid(x) - sigmoid(-1)) / (sigmoid(1) - sigmoid(-1))
        assert track.values[i] == pytest.approx(v[1] + (v[6] - v[1]) * blend, abs=1e-12)


def test_time_offset_reads_the_curve_cycled_with_offset():
    track = _wavy(extrapolation="constant")
    reference = track.copy()
    reference.extrapolation = "cycle-offset"
    keys = [2, 3, 4, 5]
    shift = 13.0
    kt.time_offset(track, keys, shift)
    np.testing.assert_allclose(
        track.values[keys], reference.evaluate(reference.frames[keys] + shift), atol=1e-12
    )
    back = _wavy()
    kt.time_offset(back, keys, -57.0)
    np.testing.assert_allclose(
        back.values[keys], reference.evaluate(reference.frames[keys] - 57.0), atol=1e-12
    )


def test_aligned_and_free_handles_move_with_the_value():
    track = _wavy(tangent="free")
    left = track.left_handles.copy()
    kt.blend_to_default(track, [4], 1.0, default=10.0)
    shift = 10.0 - _wavy().values[4]
    np.testing.assert_allclose(track.left_handles[4], left[4] + (0.0, shift))


# --- smoothing against scipy ---------------------------------------------------------------------


def _noisy(count=120, seed=3):
    rng = np.random.default_rng(seed)
    frames = np.arange(count, dtype=float) * 1.5
    return Track.from_keys(frames, np.sin(frames / 9.0) + 0.2 * rng.normal(size=count))


def _run_grid(track, start, end, per_frame, margin):
    first, last = track.frames[start], track.frames[end]
    inner = math.ceil((last - first) * per_frame - 1e-9)
    return first + (np.arange(inner + 1 + 2 * margin) - margin) / per_frame


@pytest.mark.parametrize(("sigma", "per_frame"), [(2.0, 1), (0.7, 4), (6.0, 2)])
def test_smooth_is_scipys_gaussian_filter_of_the_sampled_curve(sigma, per_frame):
    track = _noisy()
    before = track.copy()
    keys = np.arange(10, 90)
    kt.smooth(track, keys, sigma, samples_per_frame=per_frame)
    radius = int(4.0 * sigma * per_frame + 0.5)
    t = _run_grid(before, 10, 89, per_frame, radius)
    expected = gaussian_filter1d(before.evaluate(t), sigma * per_frame, mode="constant")
    inner = keys[1:-1]
    np.testing.assert_allclose(
        track.values[inner], np.interp(before.frames[inner], t, expected), atol=1e-12
    )
    assert track.values[10] == before.values[10] and track.values[89] == before.values[89]
    assert np.array_equal(track.values[:10], before.values[:10])


@pytest.mark.parametrize(
    ("order", "cutoff", "per_frame"), [(4, 0.08, 1), (2, 0.2, 2), (5, 0.05, 1)]
)
def test_butterworth_is_scipys_sosfiltfilt_of_the_sampled_curve(order, cutoff, per_frame):
    track = _noisy()
    before = track.copy()
    keys = np.arange(5, 110)
    kt.butterworth(track, keys, cutoff, order, samples_per_frame=per_frame)
    margin = max(math.ceil(per_frame / cutoff), 3 * (order + 1))
    t = _run_grid(before, 5, 109, per_frame, margin)
    sos = signal.butter(order, cutoff / per_frame * 2.0, output="sos")
    expected = signal.sosfiltfilt(sos, before.evaluate(t))
    inner = keys[1:-1]
    np.testing.assert_allclose(
        track.values[inner], np.interp(before.frames[inner], t, expected), atol=1e-10
    )
    assert track.values[5] == before.values[5]


@pytest.mark.parametrize("order", [1, 2, 3, 6])
def test_the_butterworth_design_has_scipys_frequency_response(order):
    mine = kt.butterworth_sections(order, 0.12)
    theirs = signal.butter(order, 0.24, output="sos")
    w = np.linspace(0.01, np.pi - 0.01, 64)
    _, h_mine = signal.sosfreqz(mine, worN=w)
    _, h_theirs = signal.sosfreqz(theirs, worN=w)
    np.testing.assert_allclose(h_mine, h_theirs, rtol=1e-9, atol=1e-12)


# --- bake, decimate, clean ------------------------------------------------------------------------


def _gentle(extrapolation="constant"):
    """A smooth source whose per-frame bake is within 1e-3 of it (a baked curve of a curvier
    source ripples between its keys by more than that, which no decimation can remove)."""
    frames = np.arange(25) * 10.0
    return Track.from_keys(
        frames, 3.0 * np.sin(frames / 40.0) + 0.01 * frames, extrapolation=extrapolation
    )


def _dense(track, per_frame=10):
    first, last = track.frame_range
    return np.linspace(first, last, round((last - first) * per_frame) + 1)


def test_bake_keys_puts_a_key_per_step_on_the_curve_and_leaves_the_rest():
    track = _wavy()
    before = track.copy()
    record = kt.bake_keys(track, 15.0, 55.0, 2.0)
    grid = 15.0 + 2.0 * np.arange(21)
    np.testing.assert_array_equal(track.frames[record.targets], grid)
    np.testing.assert_allclose(track.values[record.targets], before.evaluate(grid), atol=1e-12)
    assert np.array_equal(track.frames[track.frames < 15], before.frames[before.frames < 15])
    assert not np.any(
        (track.frames > 15) & (track.frames < 55) & (np.mod(track.frames - 15, 2) != 0)
    )
    _assert_record_exact(before, track, record)
    linear = _wavy()
    kt.bake_keys(linear, 0.0, 80.0, 1.0, handles="linear")
    assert set(linear.interpolations) == {"linear"}


@pytest.mark.parametrize("extrapolation", ["constant", "linear"])
def test_decimate_stays_within_tolerance_with_fewer_keys_than_the_bake(extrapolation):
    source = _gentle(extrapolation)
    baked = source.copy()
    kt.bake_keys(baked, *baked.frame_range, 1.0)
    original = baked.copy()
    record = kt.decimate(baked, tolerance=1e-3)
    assert len(baked) < len(original) / 3
    t = _dense(original)
    assert np.abs(baked.evaluate(t) - original.evaluate(t)).max() <= 1e-3
    first, last = original.frame_range
    outside = np.concatenate(
        [np.linspace(first - 40, first - 0.01, 50), np.linspace(last + 0.01, last + 40, 50)]
    )
    np.testing.assert_array_equal(baked.evaluate(outside), original.evaluate(outside))
    _assert_record_exact(original, baked, record)


def test_decimate_keeps_a_ratio_and_tighter_tolerances_keep_more():
    baked = _gentle()
    kt.bake_keys(baked, *baked.frame_range, 0.5)
    counts = []
    for tolerance in (1e-2, 1e-4):
        copy = baked.copy()
        kt.decimate(copy, tolerance=tolerance)
        counts.append(len(copy))
    assert counts[0] < counts[1] < len(baked)
    fraction = baked.copy()
    kt.decimate(fraction, ratio=0.25)
    assert len(fraction) == math.ceil(0.25 * len(baked))
    with pytest.raises(ValueError, match="exactly one"):
        kt.decimate(baked, tolerance=1e-3, ratio=0.5)


def test_decimate_keeps_constant_segments_and_smooth_keys_stay_aligned():
    track = _gentle()
    kt.bake_keys(track, *track.frame_range, 1.0)
    track.set_interpolation([40], "constant")
    original = track.copy()
    kt.decimate(track, tolerance=1e-3)
    assert 40.0 in track.frames and 41.0 in track.frames
    t = _dense(original)
    t = t[np.abs(t - 41.0) > 1e-3]
    assert np.abs(track.evaluate(t) - original.evaluate(t)).max() <= 1e-3
    assert set(track.tangents) <= {"aligned", "auto-clamped", "free"}


def test_clean_removes_only_what_changes_nothing():
    frames = np.arange(14.0)
    values = [0, 0, 0, 0, 1, 2, 3, 3, 3, 3.0004, 3, 3, 3, 7]
    track = Track.from_keys(frames, values, tangent="auto-clamped")
    original = track.copy()
    record = kt.clean(track, 1e-3)
    assert len(track) < len(original)
    t = np.linspace(-5, 20, 5001)
    assert np.abs(track.evaluate(t) - original.evaluate(t)).max() <= 1e-3
    _assert_record_exact(original, track, record)
    busy = _noisy(30)
    assert kt.clean(busy, 1e-6).is_identity


# --- Euler filter against quaternions -------------------------------------------------------------


def _rotation(angles, order):
    q = Quaternion.identity()
    for axis in order:  # the first axis of the order turns first: q_first · q_second · …
        unit = np.eye(3)["xyz".index(axis)]
        q = q * Quaternion.from_axis_angle(unit, math.radians(angles["xyz".index(axis)]))
    return q


@settings(deadline=None, max_examples=60)
@given(st.integers(0, 10_000), st.sampled_from(kt.EULER_ORDERS))
def test_euler_filter_keeps_each_rotation_and_never_jumps_half_a_turn(seed, order):
    rng = np.random.default_rng(seed)
    k = 25
    smooth = np.cumsum(rng.normal(0.0, 25.0, size=(k, 3)), axis=0)
    # Wrap each angle anywhere and flip some keys to the other equivalent triple.
    angles = smooth + 360.0 * rng.integers(-2, 3, size=(k, 3))
    flip = rng.random(k) < 0.3
    middle = "xyz".index(order[1])
    flipped = angles[flip] + 180.0
    flipped[:, middle] = 180.0 - angles[flip, middle]
    angles[flip] = flipped
    tracks = [Track.from_keys(np.arange(k) * 5.0, angles[:, axis]) for axis in range(3)]
    before = [t.copy() for t in tracks]
    records = kt.euler_filter(tracks, order)
    out = np.column_stack([t.values for t in tracks])
    assert np.all(np.abs(np.diff(out, axis=0)) <= 180.0 + 1e-9)
    np.testing.assert_array_equal(out[0], angles[0])
    for i in range(k):
        a = _rotation(angles[i], order).as_array()
        b = _rotation(out[i], order).as_array()
        assert min(np.abs(a - b).max(), np.abs(a + b).max()) < 1e-9
    for old, new, record in zip(before, tracks, records, strict=True):
        _assert_record_exact(old, new, record)


def test_euler_filter_picks_the_flipped_triple_when_it_is_closer():
    x = Track.from_keys([0, 1], [10.0, 190.0])
    y = Track.from_keys([0, 1], [20.0, 160.0])
    z = Track.from_keys([0, 1], [30.0, 210.0])
    kt.euler_filter([x, y, z])
    np.testing.assert_allclose([x.values[1], y.values[1], z.values[1]], [10.0, 20.0, 30.0])
    with pytest.raises(ValueError, match="same frames"):
        kt.euler_filter([x, y, Track.from_keys([0, 2], [0.0, 0.0])])


# --- values and time ------------------------------------------------------------------------------


def test_mirror_values_mirrors_the_curve_of_the_selected_keys():
    track = _wavy(tangent="free")
    before = track.copy()
    kt.mirror_values(track, range(9), about=1.5)
    t = np.linspace(-10, 90, 401)
    np.testing.assert_allclose(track.evaluate(t), 3.0 - before.evaluate(t), atol=1e-12)


@pytest.mark.parametrize("tangent", ["auto-clamped", "free", "natural"])
def test_reverse_time_plays_a_whole_track_backwards(tangent):
    track = _wavy(tangent=tangent, interpolation=["bezier"] * 4 + ["sine-in"] + ["bezier"] * 4)
    before = track.copy()
    kt.reverse_time(track, range(9))
    t = np.linspace(0.0, 80.0, 801)
    np.testing.assert_allclose(track.evaluate(t), before.evaluate(80.0 - t), atol=1e-9)
    kt.reverse_time(track, range(9))
    np.testing.assert_allclose(track.evaluate(t), before.evaluate(t), atol=1e-9)


def test_retime_and_ripple_edits_move_frames_only():
    track = _wavy()
    before = track.copy()
    record = kt.retime(track, [2, 3, 4], pivot=20.0, scale=1.5)
    np.testing.assert_allclose(track.frames[record.targets], [20.0, 35.0, 50.0])
    assert len(track) == 8  # the key at 50 was replaced by the scaled one
    track = before.copy()
    kt.insert_time(track, 35.0, 5.0)
    np.testing.assert_array_equal(track.frames, [0, 10, 20, 30, 45, 55, 65, 75, 85])
    np.testing.assert_array_equal(track.values, before.values)
    kt.remove_time(track, 35.0, 40.0)
    assert track == before
    cut = before.copy()
    kt.remove_time(cut, 15.0, 35.0)
    np.testing.assert_array_equal(cut.frames, [0, 10, 20, 30, 40, 50, 60])
    with pytest.raises(ValueError, match="holds every key"):
        kt.remove_time(cut, -1.0, 100.0)


# --- paste with value offsets ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("mode", "expected_first"),
    [
        ("none", 4.0),
        ("cursor", 9.0),
        ("current-frame", None),
        ("left-key", 2.0),
        ("right-key", None),
    ],
)
def test_paste_value_offsets_follow_blenders_modes(mode, expected_first):
    source = Track.from_keys([0, 5, 10], [4.0, 6.0, 5.0])
    clipboard = source.copy_keys([0, 1, 2])
    target = Track.from_keys([0, 20, 40], [1.0, 2.0, 3.0])
    frame = 25.0
    record = kt.paste_with_offset(target.copy(), clipboard, frame, mode, cursor_value=9.0)
    pasted = target.copy()
    kt.paste_with_offset(pasted, clipboard, frame, mode, cursor_value=9.0)
    values = pasted.values[record.targets]
    np.testing.assert_allclose(np.diff(values), [2.0, -1.0])
    if mode == "current-frame":
        expected_first = float(target.evaluate(frame))
    if mode == "right-key":
        expected_first = 3.0 - (5.0 - 4.0)  # the last pasted key lands on the key right of 25
    assert values[0] == pytest.approx(expected_first)


def test_left_key_of_a_frame_on_a_key_is_the_one_before():
    clipboard = Track.from_keys([0, 5], [4.0, 6.0]).copy_keys([0, 1])
    target = Track.from_keys([0, 20, 40], [1.0, 2.0, 3.0])
    record = kt.paste_with_offset(target, clipboard, 20.0, "left-key")
    assert target.values[record.targets[0]] == 1.0


def test_channels_match_by_name_then_by_last_part():
    assert kt.match_channels(["x"], ["bank"]) == {"bank": "x"}
    assert kt.match_channels(["x", "y"], ["y", "z"]) == {"y": "y"}
    assert kt.match_channels(["arm.x", "arm.y"], ["leg.x", "leg.z"]) == {"leg.x": "arm.x"}
    assert kt.match_channels(["a.x", "b.x"], ["c.x", "c.y"]) == {}


def test_paste_channels_shifts_every_channel_by_the_same_frames():
    x = Track.from_keys([10, 20], [1.0, 2.0])
    y = Track.from_keys([14, 24], [5.0, 6.0])
    clipboards = {"x": (x.copy_keys([0, 1]), 10.0), "y": (y.copy_keys([0, 1]), 14.0)}
    targets = {"x": Track.from_keys([0.0], [0.0]), "y": Track.from_keys([0.0], [0.0])}
    records = kt.paste_channels(clipboards, targets, 100.0, "cursor", cursor_value=0.0)
    np.testing.assert_array_equal(targets["x"].frames, [0, 100, 110])
    np.testing.assert_array_equal(targets["y"].frames, [0, 104, 114])
    np.testing.assert_array_equal(targets["y"].values, [0, 0, 1])
    assert set(records) == {"x", "y"}


# --- pin_curve ------------------------------------------------------------------------------------


@settings(deadline=None, max_examples=120)
@given(
    st.sampled_from(["auto-clamped", "auto", "aligned", "free", "natural", "linear", "flat"]),
    st.integers(1, 6),
    st.floats(0.05, 0.95),
    st.floats(-4.0, 4.0),
)
def test_pin_curve_passes_through_the_point_and_touches_two_keys(tangent, segment, where, lift):
    track = _wavy(tangent=tangent)
    before = track.copy()
    frame = float(track.frames[segment] + where * 10.0)
    value = float(track.evaluate(frame)) + lift
    record = kt.pin_curve(track, frame, value)
    assert abs(track.evaluate(frame) - value) <= 1e-9
    np.testing.assert_array_equal(track.frames, before.frames)
    np.testing.assert_array_equal(track.values, before.values)
    _assert_record_exact(before, track, record)
    a, b = segment, segment + 1
    for side in range(9):
        if side < a - 1 or side > b:  # segments touching neither key a nor key b
            t = (
                np.linspace(before.frames[side], before.frames[side + 1], 41)[1:-1]
                if side < 8
                else []
            )
            np.testing.assert_array_equal(
                track.evaluate(np.asarray(t)), before.evaluate(np.asarray(t))
            )
    for i in (a, b):
        if track.tangents[i] == "aligned":
            key = np.array([track.frames[i], track.values[i]])
            u, w = track.left_handles[i] - key, track.right_handles[i] - key
            assert abs(u[0] * w[1] - u[1] * w[0]) <= 1e-9 * (np.hypot(*u) * np.hypot(*w) + 1e-300)


def test_pin_curve_refuses_keys_and_other_interpolations():
    track = _wavy()
    with pytest.raises(ValueError, match="on a key"):
        kt.pin_curve(track, 20.0, 1.0)
    with pytest.raises(ValueError, match="not between"):
        kt.pin_curve(track, 90.0, 1.0)
    track.set_interpolation([2], "linear")
    with pytest.raises(ValueError, match="pin needs 'bezier'"):
        kt.pin_curve(track, 25.0, 1.0)


# --- properties: exact records, neutral factors ---------------------------------------------

SLIDERS = {
    "breakdown": (kt.breakdown, None),
    "blend_to_neighbour": (kt.blend_to_neighbour, 0.0),
    "blend_to_default": (kt.blend_to_default, 0.0),
    "ease_keys": (kt.ease_keys, None),
    "push_pull": (kt.push_pull, 1.0),
    "blend_offset": (kt.blend_offset, 0.0),
    "scale_average": (kt.scale_average, 1.0),
    "time_offset": (kt.time_offset, None),
}


@st.composite
def tool_cases(draw):
    track = draw(editable_tracks())
    k = len(track)
    keys = sorted(draw(st.sets(st.integers(0, k - 1), min_size=1, max_size=k)))
    name = draw(
        st.sampled_from([*SLIDERS, "mirror", "reverse", "retime", "smooth", "butterworth", "euler"])
    )
    return track, keys, name, draw(st.floats(-1.5, 1.5))


@settings(deadline=None, max_examples=300)
@given(tool_cases())
def test_every_tool_records_exactly_what_it_changed(case):
    track, keys, name, factor = case
    before = track.copy()
    if name in SLIDERS:
        record = SLIDERS[name][0](track, keys, factor)
    elif name == "mirror":
        record = kt.mirror_values(track, keys, factor)
    elif name == "reverse":
        try:
            record = kt.reverse_time(track, keys)
        except ValueError:
            assume(False)
    elif name == "retime":
        try:
            record = kt.retime(track, keys, track.frames[keys[0]], 1.0 + abs(factor))
        except ValueError:
            assume(False)
    elif name == "smooth":
        record = kt.smooth(track, keys, 1.0 + abs(factor))
    elif name == "butterworth":
        record = kt.butterworth(track, keys, 0.1 + 0.1 * abs(factor), 2)
    else:
        others = [Track.from_keys(track.frames, track.values * 0.5) for _ in range(2)]
        record = kt.euler_filter([track, *others])[0]
    _assert_record_exact(before, track, record)


@settings(deadline=None, max_examples=200)
@given(editable_tracks(), st.data())
def test_a_neutral_factor_changes_nothing(track, data):
    k = len(track)
    keys = sorted(data.draw(st.sets(st.integers(0, k - 1), min_size=1, max_size=k)))
    name = data.draw(
        st.sampled_from([n for n, (_, neutral) in SLIDERS.items() if neutral is not None])
    )
    tool, neutral = SLIDERS[name]
    before = track.copy()
    record = tool(track, keys, neutral)
    assert track == before
    assert record.changed.size == 0 and record.span is None


@settings(deadline=None, max_examples=150)
@given(editable_tracks(), st.floats(1e-4, 1e-1))
def test_decimate_and_clean_records_are_exact_and_stay_within_tolerance(track, tolerance):
    first, last = track.frame_range
    assume(last - first < 200)
    t = np.linspace(first, last, int((last - first) * 10) + 2)
    t = t[np.abs(t[:, None] - track.frames).min(axis=1) > 1e-3]  # steps of constant segments
    for tool in (kt.decimate, kt.clean):
        copy = track.copy()
        record = tool(copy, tolerance=tolerance)
        _assert_record_exact(track, copy, record)
        assert np.abs(copy.evaluate(t) - track.evaluate(t)).max() <= tolerance


def test_decimate_of_linear_keys_keeps_a_linear_extrapolation():
    baked = _gentle("linear")
    kt.bake_keys(baked, *baked.frame_range, 1.0, handles="linear")
    original = baked.copy()
    kt.decimate(baked, tolerance=1e-3)
    assert len(baked) < len(original) / 3
    first, last = original.frame_range
    outside = np.array([first - 30.0, first - 1.0, last + 1.0, last + 30.0])
    np.testing.assert_allclose(baked.evaluate(outside), original.evaluate(outside), atol=1e-9)
    t = _dense(original)
    assert np.abs(baked.evaluate(t) - original.evaluate(t)).max() <= 1e-3


def test_reverse_time_of_a_run_mirrors_the_curve_inside_it():
    names = [
        "bezier",
        "quad-in",
        "bezier",
        "linear",
        "bezier",
        "cubic-out",
        "bezier",
        "bezier",
        "bezier",
    ]
    track = _wavy(tangent="free", interpolation=names)
    before = track.copy()
    kt.reverse_time(track, [2, 3, 4, 5, 6])
    t = np.linspace(20.0, 60.0, 401)[1:-1]
    np.testing.assert_allclose(track.evaluate(t), before.evaluate(80.0 - t), atol=1e-9)
    assert track.interpolations[2:7] == ("cubic-in", "bezier", "linear", "bezier", "bezier")
    outside = np.concatenate([np.linspace(-5.0, 10.0, 31), np.linspace(70.0, 85.0, 31)])
    np.testing.assert_array_equal(track.evaluate(outside), before.evaluate(outside))


def test_handle_tools_keep_aligned_keys_aligned_and_leave_flat_keys():
    track = Track.from_keys([0.0, 10.0, 30.0, 40.0], [0.0, 5.0, 1.0, 3.0])
    track.set_tangent([2], "flat")
    flat_before = (track.left_handles[2].copy(), track.right_handles[2].copy())
    kt.equalize_handles(track, [1, 2])
    assert track.tangents[1] == "aligned"
    left, right = track.left_handles[1], track.right_handles[1]
    (ax, ay), (bx, by) = np.array([10.0, 5.0]) - left, right - np.array([10.0, 5.0])
    assert abs(ax * by - ay * bx) < 1e-9  # still one straight line through the key
    np.testing.assert_array_equal(track.left_handles[2], flat_before[0])
    np.testing.assert_array_equal(track.right_handles[2], flat_before[1])
    record = kt.flatten_handles(track, [2])
    assert record.changed.size == 0
