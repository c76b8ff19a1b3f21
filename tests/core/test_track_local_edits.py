"""A key moved on a long track recomputes handles and evaluation tables next to it alone: the
result must be bit for bit what recomputing the whole track gives (the drawn curve, the played
one and an undone one agree), whatever the tangent modes, interpolations, extrapolation and
smoothing around it."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from core.track import EXTRAPOLATIONS, INTERPOLATIONS, TANGENT_MODES, Track, _Segments


def _whole(track: Track) -> Track:
    """The same stored keys with handles and tables computed from scratch."""
    fresh = track.copy()
    fresh._local = None
    fresh._dirty = True
    fresh._segments = None
    fresh._ensure()
    return fresh


def _assert_same(track: Track) -> None:
    fresh = _whole(track)
    np.testing.assert_array_equal(track.left_handles, fresh.left_handles)
    np.testing.assert_array_equal(track.right_handles, fresh.right_handles)
    tables, fresh_tables = track._tables(), _Segments(fresh)
    mine, theirs = vars(tables), vars(fresh_tables)
    assert mine.keys() == theirs.keys()
    for name, value in theirs.items():
        # the lazy inverse table and bucket grid: built when a call needs them (the grid below)
        if name in ("cells", "tabled", "_grid", "_grid_built"):
            continue
        np.testing.assert_array_equal(mine[name], value, err_msg=name)
    grid, fresh_grid = tables.grid, fresh_tables.grid
    assert (grid is None) == (fresh_grid is None)
    if fresh_grid is not None:
        for a, b in zip(grid, fresh_grid, strict=True):
            np.testing.assert_array_equal(a, b)
    frames = np.linspace(track.frames[0] - 3.0, track.frames[-1] + 3.0, 5_001)
    np.testing.assert_array_equal(track.evaluate(frames), fresh.evaluate(frames))


@st.composite
def long_tracks(draw, plain: bool = False):
    k = draw(st.integers(64, 160))
    gaps = draw(st.lists(st.floats(0.25, 4.0), min_size=k - 1, max_size=k - 1))
    frames = np.concatenate([[0.0], np.cumsum(gaps)])
    values = np.array(draw(st.lists(st.floats(-50.0, 50.0), min_size=k, max_size=k)))
    modes = [m for m in TANGENT_MODES if m != "natural"] if plain else list(TANGENT_MODES)
    tangent = draw(st.lists(st.sampled_from(modes), min_size=k, max_size=k))
    interpolation = draw(
        st.lists(st.sampled_from(["bezier"] * 6 + list(INTERPOLATIONS)), min_size=k, max_size=k)
    )
    extrapolation = draw(st.tuples(*[st.sampled_from(EXTRAPOLATIONS)] * 2))
    smoothing = "none" if plain else draw(st.sampled_from(["none", "continuous-acceleration"]))
    offsets = np.array(draw(st.lists(st.floats(0.1, 3.0), min_size=k, max_size=k)))
    left = np.column_stack([frames - offsets, values + 2.0])
    right = np.column_stack([frames + offsets[::-1], values - 1.0])
    return Track.from_keys(
        frames,
        values,
        interpolation=interpolation,
        tangent=tangent,
        extrapolation=list(extrapolation),
        left=left,
        right=right,
        smoothing=smoothing,
    )


moves = st.lists(
    st.tuples(
        st.lists(st.integers(0, 10_000), min_size=1, max_size=3),
        st.sampled_from([0.0, 0.0, 0.01, -0.05, 2.5]),
        st.floats(-20.0, 20.0),
    ),
    min_size=1,
    max_size=4,
)


@settings(deadline=None, max_examples=80)
@given(long_tracks(), moves)
def test_moved_keys_recompute_as_the_whole_track(track, steps):
    track.evaluate(0.0)  # tables built, as a drawn track has them
    for picks, dframe, dvalue in steps:
        keys = sorted({p % len(track) for p in picks})
        try:
            track.move_keys(keys, dframe, dvalue)
        except ValueError:
            continue  # keys made to share a frame: refused, the track unchanged
        _assert_same(track)


@settings(deadline=None, max_examples=40)
@given(long_tracks(plain=True), moves)
def test_a_drag_restored_and_moved_each_step_matches_the_whole_track(track, steps):
    """A live drag's pattern: the before-state put back, then the total move, every step; then
    the before-state itself (a cancel) is the original bit for bit."""
    track.evaluate(0.0)
    before = track.copy()
    keys = sorted({p % len(track) for p in steps[0][0]})
    for _, _, dvalue in steps:
        track.restore(before)
        track.move_keys(keys, 0.0, dvalue)
        _assert_same(track)
        track.evaluate(np.linspace(0.0, 10.0, 7))
    track.restore(before)
    _assert_same(track)
    np.testing.assert_array_equal(track.values, before.values)


def test_a_local_move_is_used_on_a_long_plain_track():
    """The shortcut is taken (tables spliced, not rebuilt) where it applies, so the test above
    checks it and not only the whole recomputation."""
    frames = np.arange(1_000.0)
    track = Track.from_keys(frames, np.sin(frames / 9.0))
    track.evaluate(3.0)
    old = track._tables()
    track.move_keys([500], 0.0, 2.0)
    assert track._local is not None and track._local.segments is old
    assert track._local.rows.tolist() == [499, 500, 501]  # the moved key and its neighbours
    new = track._tables()
    assert new is not old and new.grid is old.grid
    np.testing.assert_array_equal(new.ay[:498], old.ay[:498])
    assert not np.array_equal(new.ay[498:501], old.ay[498:501])
    _assert_same(track)


@settings(deadline=None, max_examples=60)
@given(long_tracks(), st.lists(st.integers(0, 10_000), min_size=1, max_size=8), st.data())
def test_a_few_samples_snap_to_keys_as_many_do(track, picks, data):
    """Frames within KEY_SNAP of a key give its value: found per sample when the samples are
    few, per key when they are many; both ways agree bit for bit."""
    near = [-2e-4, -1e-4, -0.99e-4, -1e-6, 0.0, 1e-6, 0.99e-4, 1e-4, 2e-4]
    frames = track.frames
    few = np.sort(
        [frames[p % len(track)] + data.draw(st.sampled_from(near)) for p in picks]
        + [frames[0] - 5.0, frames[-1] + 5.0, 0.5 * (frames[3] + frames[4])]
    )
    many = np.sort(np.concatenate([few, np.linspace(frames[0], frames[-1], 4 * len(track))]))
    at = np.searchsorted(many, few)
    np.testing.assert_array_equal(track.evaluate(few), track.evaluate(many)[at])


@settings(deadline=None, max_examples=60)
@given(
    long_tracks(),
    st.lists(st.floats(0.0, 1.0), max_size=8),
    st.lists(st.integers(0, 10_000), min_size=1, max_size=4),
    st.integers(0, 2),
)
def test_a_few_sorted_frames_on_many_keys_evaluate_as_among_many(track, shares, picks, n):
    """A few sorted frames on many keys find their segments by a search each (not by where
    every key falls among them); value and derivatives agree bit for bit with the same frames
    among a dense sorted query, for every interpolation kind on the track, on keys too (a key's
    frame belongs to the segment it starts)."""
    frames = track.frames
    on_keys = frames[np.asarray(picks) % len(track)]
    few = np.sort(np.concatenate([frames[0] + np.asarray(shares) * np.ptp(frames), on_keys]))
    assert 4 * few.size < len(track)  # the per-frame search, which the dense query does not take
    many = np.sort(np.concatenate([few, np.linspace(frames[0], frames[-1], 4 * len(track))]))
    at = np.searchsorted(many, few)
    np.testing.assert_array_equal(track.evaluate(few, n), track.evaluate(many, n)[at])


@settings(deadline=None, max_examples=40)
@given(long_tracks(), st.lists(st.tuples(st.integers(0, 10_000), st.integers(1, 200)), max_size=4))
def test_values_set_on_few_or_many_keys_recompute_as_the_whole_track(track, runs):
    """``set_keys`` of values (a slider tool's step): a few keys take the local way, many the
    whole one (the bucket grid of the unchanged frames kept); both as a whole recomputation."""
    track.evaluate(0.0)
    for first, count in runs:
        start = first % len(track)
        keys = np.arange(start, min(start + count, len(track)))
        track.set_keys(keys, values=track.values[keys] * 0.5 + 1.0)
        _assert_same(track)


def test_many_values_set_keep_the_grid_of_unchanged_frames():
    frames = np.arange(1_000.0)
    track = Track.from_keys(frames, np.sin(frames / 9.0))
    grid = track._tables().grid
    track.set_keys(range(100, 900), values=np.zeros(800))
    assert track._tables().grid is grid
    _assert_same(track)


@settings(deadline=None, max_examples=40)
@given(long_tracks(), st.data())
def test_values_set_carry_the_stored_handles_of_free_and_aligned_keys(track, data):
    """``set_keys`` of values (and tangent modes) moves each given key's stored handles with
    it: what a rebuild of the keys gives with every given key's handles shifted by hand (the
    computed ones are computed again, whatever was stored)."""
    k = len(track)
    start = data.draw(st.integers(0, k - 1))
    keys = np.arange(start, min(k, start + data.draw(st.integers(1, k))))
    values = np.array(data.draw(st.lists(st.floats(-50.0, 50.0), min_size=keys.size,
                                         max_size=keys.size)))  # fmt: skip
    columns = track.to_columns()
    left, right = np.array(columns["left"]), np.array(columns["right"])
    shift = values - track.values[keys]
    left[keys, 1] += shift
    right[keys, 1] += shift
    given = {"values": values}
    if data.draw(st.booleans()):
        given["tangent"] = data.draw(st.sampled_from(TANGENT_MODES))
        for i in keys.tolist():
            columns["tangent"][i] = given["tangent"]
    track.set_keys(keys, **given)
    columns["values"] = np.array(columns["values"])
    columns["values"][keys] = values
    columns.update(left=left, right=right)
    expected = Track.from_columns(columns)
    np.testing.assert_array_equal(track.left_handles, expected.left_handles)
    np.testing.assert_array_equal(track.right_handles, expected.right_handles)
    _assert_same(track)


def test_the_bucket_grid_is_built_for_the_first_unsorted_lookup_and_follows_moved_frames():
    """Sorted lookups never need the grid (it is not built for them); an edit that moves key
    frames, whole or local, leaves it to be built again from the new frames."""
    frames = np.arange(200.0)
    for keys in ([7], range(0, 200, 3)):  # a local edit (spliced tables) and a whole one
        track = Track.from_keys(frames, np.cos(frames / 7.0))
        track.evaluate(np.linspace(0.0, 199.0, 500))
        assert not track._tables()._grid_built
        shuffled = np.random.default_rng(1).permutation(np.linspace(-1.0, 201.0, 3_000))
        track.evaluate(shuffled)
        assert track._tables()._grid_built
        track.move_keys(list(keys), 0.4, 0.0)
        assert not track._tables()._grid_built
        got = track.evaluate(shuffled)
        np.testing.assert_array_equal(got, _whole(track).evaluate(shuffled))
        _assert_same(track)
