"""Edit records: every Track edit says exactly what it did, checked against the track itself.

The oracle is the track before and after the edit: a key the record calls unchanged has every
column equal to the key it maps from, a key it does not call new comes from an old key, and the
curve outside the record's span evaluates as before. Records compose and invert like the maps
they hold.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.edits import PathEdit, TrackEdit, union_span
from core.track import (
    EXTRAPOLATIONS,
    INTERPOLATIONS,
    KEY_COLUMNS,
    KEY_SNAP,
    SMOOTHINGS,
    TANGENT_MODES,
    Track,
    TrackDelta,
)
from tests.core.test_track import editable_tracks

EDITS = (
    "insert",
    "insert_value",
    "delete",
    "move",
    "interpolation",
    "tangent",
    "handle",
    "handles",
    "paste",
    "extrapolation",
    "smoothing",
    "parameters",
    "set_keys",
)


@st.composite
def edited(draw):
    """(track before, track after, the record, the edit's name and arguments)."""
    track = draw(editable_tracks())
    before = track.copy()
    k = len(track)
    kind = draw(st.sampled_from(EDITS))
    first, last = track.frame_range
    frame = draw(st.floats(first - 5.0, last + 5.0))
    subset = sorted(draw(st.sets(st.integers(0, k - 1), min_size=1, max_size=k)))
    one = draw(st.integers(0, k - 1))
    if kind == "insert":
        record = track.insert_key(frame)
        args = (frame,)
    elif kind == "insert_value":
        value = draw(st.floats(-10.0, 10.0))
        record = track.insert_key(frame, value)
        args = (frame, value)
    elif kind == "delete":
        if len(subset) == k:
            subset = subset[1:]
        if not subset:
            subset = [0] if k > 1 else []
        if not subset:
            record = track.set_extrapolation(*track.extrapolation)
            kind, args = "extrapolation", track.extrapolation
        else:
            record = track.delete_keys(subset)
            args = (subset,)
    elif kind == "move":
        shift = (draw(st.floats(-12.0, 12.0)), draw(st.floats(-5.0, 5.0)))
        try:
            record = track.move_keys(subset, *shift)
        except ValueError:  # two moved keys would share a frame
            record = track.move_keys([one], *shift)
            subset = [one]
        args = (subset, *shift)
    elif kind == "interpolation":
        name = draw(st.sampled_from(INTERPOLATIONS))
        record = track.set_interpolation(subset, name)
        args = (subset, name)
    elif kind == "tangent":
        mode = draw(st.sampled_from(TANGENT_MODES))
        record = track.set_tangent(subset, mode)
        args = (subset, mode)
    elif kind == "handle":
        side = draw(st.sampled_from(["left", "right"]))
        point = (frame, draw(st.floats(-10.0, 10.0)))
        record = track.set_handle(one, side, point)
        args = (one, side, point)
    elif kind == "handles":
        point = (frame, draw(st.floats(-10.0, 10.0)))
        record = track.set_handles(one, left=point, right=(point[0] + 1.0, point[1]))
        args = (one, point)
    elif kind == "paste":
        clipboard = track.copy_keys(subset)
        try:
            record = track.paste_keys(clipboard, frame)
        except ValueError:  # a pasted key would land within the merge distance of another
            record = track.set_tangent(subset, track.tangents[subset[0]])
            kind = "tangent"
        args = (subset, frame)
    elif kind == "extrapolation":
        pair = (draw(st.sampled_from(EXTRAPOLATIONS)), draw(st.sampled_from(EXTRAPOLATIONS)))
        record = track.set_extrapolation(*pair)
        args = pair
    elif kind == "set_keys":
        n = len(subset)
        columns = {}
        if draw(st.booleans()):
            columns["values"] = draw(st.lists(st.floats(-10.0, 10.0), min_size=n, max_size=n))
        if draw(st.booleans()):
            columns["frames"] = draw(
                st.lists(st.floats(first - 5, last + 5), min_size=n, max_size=n)
            )
        if draw(st.booleans()):
            columns["tangent"] = draw(st.sampled_from(TANGENT_MODES))
        if draw(st.booleans()):
            columns["right"] = (frame, draw(st.floats(-10.0, 10.0)))
        try:
            record = track.set_keys(subset, **columns)
        except ValueError:  # two of the given keys would share a frame
            columns.pop("frames")
            record = track.set_keys(subset, **columns)
        args = (subset, columns)
    elif kind == "smoothing":
        name = draw(st.sampled_from(SMOOTHINGS))
        record = track.set_smoothing(name)
        args = (name,)
    else:
        record = track.set_parameters(subset, back=2.5, period=3.0)
        args = (subset,)
    return before, track, record, (kind, *args)


def _key_row(track, i):
    return [np.asarray(track.column(column.name)[i]).tolist() for column in KEY_COLUMNS]


@settings(deadline=None, max_examples=300)
@given(edited())
def test_a_record_names_every_key_it_changed_and_maps_the_others(case):
    before, after, record, what = case
    assert record.old_count == len(before) and record.count == len(after), what
    assert np.all((record.index_map >= -1) & (record.index_map < len(after)))
    kept = record.index_map[record.index_map >= 0]
    assert np.unique(kept).size == kept.size, "two old keys cannot become one key"
    from_old = set(kept.tolist())
    assert set(record.added.tolist()) == set(range(len(after))) - from_old, what
    changed = set(record.changed.tolist())
    assert not changed & set(record.added.tolist())
    for j, i in enumerate(record.index_map.tolist()):
        if i >= 0 and i not in changed:
            assert _key_row(before, j) == _key_row(after, i), (what, j, i)


@settings(deadline=None, max_examples=300)
@given(edited())
def test_outside_the_span_the_curve_is_unchanged(case):
    before, after, record, what = case
    first = min(before.frame_range[0], after.frame_range[0]) - 20.0
    last = max(before.frame_range[1], after.frame_range[1]) + 20.0
    t = np.linspace(first, last, 1201)
    keys = np.concatenate([before.frames, after.frames])
    t = t[np.abs(t[:, None] - keys).min(axis=1) > 2 * KEY_SNAP]
    if record.span is not None:
        lo, hi = record.span
        t = t[(t < lo) | (t > hi)]
    np.testing.assert_allclose(after.evaluate(t), before.evaluate(t), atol=1e-9, err_msg=str(what))


@settings(deadline=None, max_examples=200)
@given(edited())
def test_targets_are_the_keys_the_edit_acted_on(case):
    before, after, record, (kind, *args) = case
    if kind in ("insert", "insert_value"):
        assert after.frames[record.target] == pytest.approx(args[0], abs=1e-6)
    elif kind == "move":
        subset, dframe, _ = args
        np.testing.assert_allclose(after.frames[record.targets], before.frames[subset] + dframe)
    elif kind == "paste":
        subset, frame = args
        offsets = before.frames[subset] - before.frames[subset[0]]
        np.testing.assert_allclose(after.frames[record.targets], frame + offsets)
    elif kind in ("interpolation", "tangent", "parameters"):
        assert record.targets.tolist() == args[0]
    elif kind == "set_keys":
        subset, columns = args
        if "frames" in columns:
            np.testing.assert_allclose(
                np.sort(after.frames[record.targets]), np.sort(columns["frames"])
            )
        else:
            assert record.targets.tolist() == subset
        if "values" in columns:
            order = np.argsort(columns.get("frames", subset), kind="stable")
            np.testing.assert_array_equal(
                after.values[record.targets], np.asarray(columns["values"])[order]
            )
    elif kind in ("handle", "handles"):
        assert record.targets.tolist() == [args[0]]
    else:
        assert record.targets.size == 0


@settings(deadline=None, max_examples=200)
@given(edited(), st.data())
def test_records_compose_and_invert_like_their_maps(case, data):
    _, after, record, _ = case
    again = after.copy()
    second = again.insert_key(data.draw(st.floats(-30.0, 30.0)))
    both = record.then(second)
    for j, i in enumerate(record.index_map.tolist()):
        expected = -1 if i < 0 else int(second.index_map[i])
        assert both.index_map[j] == expected
    assert set(both.added.tolist()) >= set(second.added.tolist())
    inverse = record.inverse()
    assert inverse.inverse() == TrackEdit.make(
        record.index_map,
        record.count,
        record.added,
        record.changed,
        inverse.inverse().targets,
        record.span,
    )
    round_trip = record.then(inverse)
    kept = np.flatnonzero(record.index_map >= 0)
    assert round_trip.index_map[kept].tolist() == kept.tolist()
    assert round_trip.index_map[record.index_map < 0].tolist() == [-1] * record.removed.size


def test_remap_follows_moved_keys_and_drops_deleted_ones():
    track = Track.from_keys([0, 10, 20, 30], [0, 1, 2, 3])
    moved = track.move_keys([0], 25.0, 0.0)
    assert moved.remap({0, 1}) == {2, 0}
    assert moved.targets.tolist() == [2]
    deleted = track.delete_keys([1])
    assert deleted.remap({0, 1, 2, 3}) == {0, 1, 2}
    assert deleted.removed.tolist() == [1]


def test_an_edit_in_place_keeps_a_selection_that_is_all_still_there_as_it_is():
    """A value edit keeps every key in place: a frozen selection inside the track comes back
    as the same set (not rebuilt), one naming keys that do not exist loses those."""
    track = Track.from_keys(np.arange(0.0, 50.0, 10.0), [0, 1, 2, 3, 4])
    record = track.move_keys([2], 0.0, 0.5)
    assert record.mapping is None
    keys = frozenset({1, 2, 4})
    assert record.remap(keys) is keys
    assert record.remap(frozenset({1, 5, -1})) == {1}
    assert record.remap([4, 0]) == {0, 4}


def test_a_value_edit_spans_the_neighbouring_keys_and_an_end_key_reaches_infinity():
    track = Track.from_keys(np.arange(0.0, 60.0, 10.0), [0, 1, 2, 3, 4, 5])
    inner = track.move_keys([3], 0.0, 0.5)
    # The auto-clamped handles of keys 2 and 4 follow key 3, so segments 1 … 4 change.
    assert inner.span == (10.0, 50.0)
    assert inner.changed.tolist() == [2, 3, 4]
    flat = Track.from_keys(np.arange(0.0, 60.0, 10.0), [0, 1, 0, 1, 0, 1])
    # Keys 2 and 4 are extremes: flat handles, which key 3 does not move.
    assert flat.move_keys([3], 0.0, 0.5).span == (20.0, 40.0)
    end = track.move_keys([5], 0.0, 1.0)
    assert end.span[1] == np.inf
    modes_only = track.set_tangent([3], "free")
    assert modes_only.span is None and modes_only.changed.tolist() == [3]


def test_a_cycled_track_changes_everywhere_and_nothing_changes_nothing():
    track = Track.from_keys([0, 10, 20], [0, 1, 0], extrapolation="cycle")
    assert track.move_keys([1], 0.0, 1.0).span == (-np.inf, np.inf)
    same = track.set_interpolation([0], "bezier")
    assert same.span is None and same.is_identity


def test_restore_reports_every_key_replaced():
    live = Track.from_keys([0, 10, 20], [0, 5, 1])
    record = live.restore(Track.from_keys([0, 5], [1, 1]))
    assert record.old_count == 3 and record.count == 2
    assert record.added.tolist() == [0, 1] and record.removed.tolist() == [0, 1, 2]


def test_union_span_and_path_edit_basics():
    assert union_span(None, None) is None
    assert union_span((1.0, 2.0), None) == (1.0, 2.0)
    assert union_span((1.0, 2.0), (0.0, 1.5)) == (0.0, 2.0)
    edit = PathEdit.make([0, 2, 3], [0, 2, 3], [1], 4, 4)
    assert edit.remap({0, 1, 2}) == {0, 2, 3} and not edit.joints_kept
    assert PathEdit.unchanged(4, 4).joints_kept
    back = edit.inverse()
    assert back.point_map.tolist() == [0, -1, 1, 2] and back.changed.tolist() == []
    assert edit.then(back).point_map.tolist() == [0, 1, 2]


def test_then_through_no_keys_keeps_no_key_of_before():
    """A track removed, then made again (a live step undone and redone): the keys of before are
    gone, the new ones added."""
    removed = TrackEdit.replaced(1, 0)
    made = TrackEdit.replaced(0, 1, np.arange(1))
    both = removed.then(made)
    assert both.old_count == 1 and both.count == 1
    assert both.removed.tolist() == [0] and both.added.tolist() == [0]
    assert both.remap({0}) == set()


def test_then_refuses_records_that_do_not_meet():
    a = TrackEdit.unchanged(3)
    with pytest.raises(ValueError, match="later: starts from 2 keys, this edit leaves 3"):
        a.then(TrackEdit.unchanged(2))


# --- deltas: an edit as data, redone and undone exactly ------------------------------------------


@settings(deadline=None, max_examples=300)
@given(edited())
def test_a_delta_redoes_and_undoes_an_edit_exactly(case):
    before, after, record, what = case
    delta = TrackDelta.between(before, after, record)
    forward = before.copy()
    assert forward.apply_delta(delta) == record
    assert forward == after, what
    backward = after.copy()
    backward.apply_delta(delta, forward=False)
    assert backward == before, what
    # the handles a delta puts back are the computed ones: evaluation agrees with the original
    t = np.linspace(before.frame_range[0] - 3.0, before.frame_range[1] + 3.0, 101)
    np.testing.assert_array_equal(backward.evaluate(t), before.evaluate(t))


def test_a_delta_of_one_key_on_a_long_track_holds_only_that_key_and_its_neighbours():
    frames = np.arange(200_000, dtype=float)
    track = Track.from_keys(frames, np.sin(frames / 50.0))
    before = track.copy()
    record = track.move_keys([100_000], 0.0, 0.5)
    delta = TrackDelta.between(before, track, record)
    assert record.mapping is None  # no key changed place: no map stored
    assert delta.before_rows.tolist() == delta.after_rows.tolist() == [99_999, 100_000, 100_001]
    assert delta.nbytes < 2_000  # two copies of the track would be ~15 MB
    before.apply_delta(delta)
    assert before == track
    with pytest.raises(ValueError, match="delta: expects a track of 200000 keys"):
        Track.from_keys([0.0, 1.0], [0.0, 1.0]).apply_delta(delta)
