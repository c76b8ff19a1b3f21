"""Evaluating many tracks together (``core.track.evaluate_tracks``, the scene's block pass) gives
each track's own ``evaluate`` bit for bit, and the joint pass is really the one taken."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.arclength import LECTURE_TABLE, ArcLengthTable, u_at_lengths
from core.orientation import (
    OrientationContext,
    PathOrientation,
    apply_bank,
    bank_rotations,
    path_orientations,
)
from core.quaternion import multiply_rows
from core.scene import TRACKS_AT_ONCE, Scene, SceneObject
from core.splines import bezier_chain, catmull_rom, natural_cubic
from core.timing import EaseTiming, PathMotion, path_parameters
from core.track import KEY_SNAP, Track, _Segments, evaluate_tracks
from tests.core._steps import run_steps
from tests.core.test_track import editable_tracks, free_tracks


@st.composite
def query_frames(draw, tracks):
    """Sorted frames over (and past) the tracks' keys, some on keys or within KEY_SNAP of one,
    or the same frames shuffled."""
    keys = np.concatenate([t.frames for t in tracks])
    low, high = keys.min() - draw(st.floats(0.0, 5.0)), keys.max() + draw(st.floats(0.0, 5.0))
    count = draw(st.integers(1, 400))
    frames = np.linspace(low, high, count)
    near = draw(st.lists(st.sampled_from(keys.tolist()), max_size=6))
    jitter = draw(st.sampled_from([0.0, 0.5 * KEY_SNAP, -0.5 * KEY_SNAP, 2.0 * KEY_SNAP]))
    frames = np.sort(np.concatenate([frames, np.array(near) + jitter]))
    if draw(st.booleans()):
        frames = np.random.default_rng(draw(st.integers(0, 99))).permutation(frames)
    return frames


@st.composite
def tracks_and_frames(draw):
    tracks = draw(st.lists(st.one_of(editable_tracks(), free_tracks()), min_size=1, max_size=6))
    return tracks, draw(query_frames(tracks))


@settings(deadline=None, max_examples=150)
@given(tracks_and_frames())
def test_tracks_evaluated_together_give_each_tracks_own_values_bit_for_bit(case):
    tracks, frames = case
    together = evaluate_tracks(tracks, frames)
    assert len(together) == len(tracks)
    for track, values in zip(tracks, together, strict=True):
        alone = track.evaluate(frames)
        assert values.shape == alone.shape
        assert values.tobytes() == alone.tobytes()


@st.composite
def tracks_and_few_frames(draw):
    """Tracks of many keys and a few frames (one frame scrubbed, a few scripted): each track's
    samples fewer than its keys, as a single frame of a scene asks."""
    tracks = draw(st.lists(st.one_of(editable_tracks(), free_tracks()), min_size=1, max_size=8))
    keys = np.concatenate([t.frames for t in tracks])
    picks = draw(st.lists(st.sampled_from(keys.tolist()), min_size=1, max_size=4))
    shifts = draw(
        st.lists(
            st.sampled_from([0.0, 0.5 * KEY_SNAP, -2.0 * KEY_SNAP, 0.37, -1.5, 40.0]),
            min_size=len(picks),
            max_size=len(picks),
        )
    )
    frames = np.sort(np.array(picks) + np.array(shifts))
    return tracks, frames


@settings(deadline=None, max_examples=300)
@given(tracks_and_few_frames())
def test_a_few_frames_evaluated_together_are_each_tracks_own_bit_for_bit(case):
    tracks, frames = case
    for track, values in zip(tracks, evaluate_tracks(tracks, frames), strict=True):
        assert values.tobytes() == track.evaluate(frames).tobytes()


def _walker_tracks(count=40, keys=12, seed=5):
    rng = np.random.default_rng(seed)
    frames = np.linspace(1.0, 240.0, keys)
    return [Track.from_keys(frames, rng.uniform(-20, 20, keys)) for _ in range(count)]


def test_the_joint_pass_solves_every_track_without_evaluating_any_alone(monkeypatch):
    tracks = _walker_tracks()
    frames = np.arange(-3.0, 256.0)  # past both ends: extrapolated parts too
    expected = [t.evaluate(frames) for t in tracks]

    def alone(*args, **kwargs):
        raise AssertionError("a track was evaluated alone")

    monkeypatch.setattr(Track, "_inside", alone)
    got = evaluate_tracks(tracks, frames)
    for a, b in zip(got, expected, strict=True):
        assert a.tobytes() == b.tobytes()


@pytest.mark.parametrize("frame", [1.0, 37.25, 120.0, 240.0])
def test_one_frame_of_many_tracks_is_one_joint_pass(monkeypatch, frame):
    """A scrubbed frame of a crowd: its hundreds of one-sample solves done together."""
    tracks = _walker_tracks(keys=30)
    frames = np.array([frame])
    expected = [t.evaluate(frames) for t in tracks]

    def alone(*args, **kwargs):
        raise AssertionError("a track was evaluated alone")

    monkeypatch.setattr(Track, "_inside", alone)
    for a, b in zip(evaluate_tracks(tracks, frames), expected, strict=True):
        assert a.tobytes() == b.tobytes()


def test_tracks_a_joint_pass_does_not_fit_are_evaluated_alone_among_the_others():
    tracks = [
        *_walker_tracks(3),
        Track.from_keys([0.0], [4.0]),  # a single key
        Track.from_keys([0.0, 10.0, 20.0], [0.0, 5.0, 1.0], interpolation="linear"),
        Track.from_keys([0.0, 10.0, 20.0], [0.0, 5.0, 1.0], interpolation="sine-in-out"),
        Track.from_keys([0.0, 3.0], [0.0, 1.0], extrapolation="cycle"),
    ]
    frames = np.linspace(-10.0, 250.0, 300)
    for track, values in zip(tracks, evaluate_tracks(tracks, frames), strict=True):
        assert values.tobytes() == track.evaluate(frames).tobytes()


def test_evaluating_tracks_together_names_bad_frames():
    tracks = _walker_tracks(2)
    with pytest.raises(ValueError, match="frames: expected finite numbers"):
        evaluate_tracks(tracks, [1.0, np.nan])
    with pytest.raises(ValueError, match="frames: expected a 1-D array of frames, got a scalar"):
        evaluate_tracks(tracks, 3.0)
    assert evaluate_tracks([], [1.0, 2.0]) == []
    assert [v.size for v in evaluate_tracks(tracks, [])] == [0, 0]


def test_a_scene_block_evaluates_its_tracks_together_a_step_per_chunk(monkeypatch):
    tracks = _walker_tracks(2 * TRACKS_AT_ONCE)
    objects = [
        SceneObject(f"w{i}", tracks={"x": tracks[2 * i], "bank": tracks[2 * i + 1]})
        for i in range(TRACKS_AT_ONCE)
    ]
    scene = Scene(objects=objects)
    frames = np.arange(1.0, 100.0)
    expected = {f: scene.evaluate(f) for f in frames[::7]}
    calls = []
    original = evaluate_tracks

    def counting(chunk, f):
        calls.append(len(chunk))
        return original(chunk, f)

    monkeypatch.setattr("core.scene.evaluate_tracks", counting)
    count, states = run_steps(scene.world_states_in_steps(frames))
    assert calls == [TRACKS_AT_ONCE, TRACKS_AT_ONCE]
    assert count == len(scene._graph()[0]) + 2 + 1  # the track chunks, the bank rotations
    by_frame = {s.frame: s for s in states}
    for frame, poses in expected.items():
        got = by_frame[frame].poses()
        for name, (position, orientation) in poses.items():
            assert got[name][0].tobytes() == position.tobytes()
            assert got[name][1] == orientation


@settings(deadline=None, max_examples=60)
@given(st.lists(st.one_of(editable_tracks(), free_tracks()), min_size=1, max_size=6))
def test_tables_built_together_are_each_tracks_own_tables(tracks):
    for track in tracks:
        track._ensure()
    for track, together in zip(tracks, _Segments.many(tracks), strict=True):
        alone = _Segments(track)
        mine, theirs = vars(together), vars(alone)
        assert mine.keys() == theirs.keys()
        for name, value in theirs.items():
            if isinstance(value, np.ndarray):
                assert mine[name].tobytes() == value.tobytes(), name
                assert mine[name].shape == value.shape, name
            else:
                assert mine[name] == value, name


def test_fresh_tracks_get_their_tables_built_together_and_edits_still_rebuild_them(monkeypatch):
    tracks = _walker_tracks(5)
    frames = np.arange(1.0, 250.0)
    copies = [t.copy() for t in tracks]
    expected = [t.evaluate(frames) for t in copies]
    built_alone = []
    original = _Segments.__init__

    def alone(self, track, before=None):
        built_alone.append(track)
        original(self, track, before)

    monkeypatch.setattr(_Segments, "__init__", alone)
    got = evaluate_tracks(tracks, frames)
    assert built_alone == []
    assert [g.tobytes() for g in got] == [e.tobytes() for e in expected]
    tracks[2].move_keys([4], 3.0, 7.5)  # the tables built together go stale for this track
    copies[2].move_keys([4], 3.0, 7.5)
    again = evaluate_tracks(tracks, frames)
    assert again[2].tobytes() == copies[2].evaluate(frames).tobytes()
    assert again[2].tobytes() != got[2].tobytes()
    assert [a.tobytes() for a in again[:2]] == [g.tobytes() for g in got[:2]]


def _random_path(seed, kind):
    rng = np.random.default_rng(seed)
    points = rng.uniform(-10.0, 10.0, (int(rng.integers(4, 9)), 3))
    if kind == "stop":  # a point repeated: speed zero where the path stands still
        points[2] = points[1]
        return bezier_chain(points[:4])
    return {"catmull": catmull_rom, "natural": natural_cubic, "bezier": bezier_chain}[kind](
        points[: 3 * ((len(points) - 1) // 3) + 1] if kind == "bezier" else points
    )


@settings(deadline=None, max_examples=60)
@given(
    st.lists(
        st.tuples(
            st.integers(0, 10_000),
            st.sampled_from(["catmull", "natural", "bezier", "stop", "samples"]),
            st.sampled_from([1e-9, 1e-6]),
            st.integers(0, 300),
        ),
        min_size=1,
        max_size=6,
    )
)
def test_lengths_inverted_together_give_each_tables_own_parameters_bit_for_bit(cases):
    tables, lengths = [], []
    for seed, kind, tolerance, count in cases:
        if kind == "samples":
            table = ArcLengthTable(*LECTURE_TABLE)
        else:
            table = ArcLengthTable.from_curve(_random_path(seed, kind), tolerance)
        rng = np.random.default_rng(seed)
        # past both ends too (clamped), and on the table's own entries
        s = rng.uniform(-0.1, 1.1, count) * table.total_length
        s[: min(count, 3)] = table.cumulative_lengths[: min(count, 3)]
        tables.append(table)
        lengths.append(s)
    together = u_at_lengths(tables, lengths)
    for table, s, u in zip(tables, lengths, together, strict=True):
        assert u.tobytes() == np.asarray(table.u_at_length(s)).tobytes()


def test_lengths_inverted_together_are_one_newton_pass_and_checked(monkeypatch):
    tables = [ArcLengthTable.from_curve(_random_path(i, "catmull")) for i in range(4)]
    lengths = [np.linspace(0.0, t.total_length, 300) for t in tables]
    expected = [t.u_at_length(s) for t, s in zip(tables, lengths, strict=True)]

    def alone(self, s):
        raise AssertionError("a table was inverted alone")

    monkeypatch.setattr(ArcLengthTable, "_invert_newton", alone)
    got = u_at_lengths(tables, lengths)
    assert [g.tobytes() for g in got] == [e.tobytes() for e in expected]
    with pytest.raises(ValueError, match=r"lengths: expected 4 arrays \(one a table\), got 1"):
        u_at_lengths(tables, lengths[:1])
    with pytest.raises(ValueError, match=r"lengths\[1\]: expected a 1-D array of lengths"):
        u_at_lengths(tables[:2], [lengths[0], 3.0])
    with pytest.raises(ValueError, match=r"lengths\[0\]"):
        u_at_lengths(tables[:1], [[np.nan, 1.0]])


def test_path_parameters_are_each_motions_own_and_remembered_as_u_at_remembers_them():
    motions = [
        PathMotion(_random_path(i, "catmull"), EaseTiming("sine", 1.0 + i, 90.0)) for i in range(5)
    ]
    frames = np.arange(-5.0, 100.0)  # ≥ the remembered size: u_at keeps these
    alone = [PathMotion(m.path, m.timing) for m in motions]
    motions[3].u_at(frames)  # one has them remembered already
    got = path_parameters(motions, frames)
    for motion, twin, u in zip(motions, alone, got, strict=True):
        assert u.tobytes() == twin.u_at(frames).tobytes()
        assert motion._last_u is not None and motion._last_u[1].tobytes() == u.tobytes()
    few = np.array([3.0, 7.5])  # fewer: not remembered, as u_at does not
    for motion, twin, u in zip(motions, alone, path_parameters(motions, few), strict=True):
        assert u.tobytes() == twin.u_at(few).tobytes()
        assert motion._last_u[0].tobytes() == frames.tobytes()
    with pytest.raises(ValueError, match="frames: expected a 1-D array of frames, got a scalar"):
        path_parameters(motions, 4.0)


_ups = st.sampled_from([(0.0, 1.0, 0.0), (0.0, 0.0, 2.0), (1.0, -3.0, 0.5), (1e-9, 1.0, 0.0)])


@settings(deadline=None, max_examples=60)
@given(
    st.lists(
        st.tuples(st.integers(0, 10_000), st.sampled_from(["catmull", "bezier", "stop"]), _ups),
        min_size=1,
        max_size=5,
    )
)
def test_upright_path_orientations_together_are_each_modes_own_bit_for_bit(cases):
    modes, motions, us, frames_of = [], [], [], []
    for seed, kind, up in cases:
        path = _random_path(seed, kind)
        if seed % 3 == 0:  # a path straight up: the tangent parallel to the up vector somewhere
            path = bezier_chain([[0, 0, 0], [0, 1, 0], [0, 2, 0], [0, 3, 0]])
        count = 1 + seed % 200
        motion = PathMotion(path, EaseTiming("sine", 1.0, 50.0))
        frames = np.linspace(0.0, 51.0, count)
        modes.append(PathOrientation("frenet", up=up))
        motions.append(motion)
        us.append(motion.u_at(frames))
        frames_of.append(frames)
    together = path_orientations(modes, [m.path for m in motions], us)
    for mode, motion, u, frames, q in zip(modes, motions, us, frames_of, together, strict=True):
        alone = mode.orientations(frames, OrientationContext(motion=motion, u=u))
        assert q.tobytes() == np.asarray(alone).tobytes()


def test_only_upright_modes_are_oriented_together():
    path = _random_path(1, "catmull")
    u = np.linspace(*path.domain, 20)
    for mode in (PathOrientation("frenet"), PathOrientation("rotation-minimizing", up=(0, 1, 0))):
        assert not mode.upright
        with pytest.raises(ValueError, match=r"modes\[0\]: expected a frenet path orientation"):
            path_orientations([mode], [path], [u])
    banked = PathOrientation("frenet", up=(0, 1, 0), bank=Track.from_keys([0.0, 9.0], [0.0, 5.0]))
    assert not banked.upright
    assert PathOrientation("frenet", up=(0, 1, 0)).upright
    assert path_orientations([], [], []) == []


def test_a_scene_block_orients_its_upright_path_objects_together(monkeypatch):
    objects = [
        SceneObject(
            f"flyer{i}",
            position=PathMotion(_random_path(i, "catmull"), EaseTiming("sine", 1.0, 80.0)),
            orientation=PathOrientation("frenet", up=(0.0, 1.0, 0.0)),
            tracks={"bank": Track.from_keys([1.0, 40.0, 80.0], [0.0, 20.0 * i, 5.0])},
        )
        for i in range(6)
    ]
    scene = Scene(objects=objects)
    frames = np.arange(1.0, 90.0)
    expected = {f: scene.evaluate(f) for f in frames[::11]}

    def alone(self, f, context):
        raise AssertionError("an upright mode was evaluated alone")

    monkeypatch.setattr(PathOrientation, "_orientations", alone)
    by_frame = {s.frame: s for s in scene.world_states(frames)}
    for frame, poses in expected.items():
        got = by_frame[frame].poses()
        for name, (position, orientation) in poses.items():
            assert got[name][0].tobytes() == position.tobytes()
            assert got[name][1] == orientation


_angles = st.lists(
    st.one_of(
        st.floats(-1e4, 1e4), st.sampled_from([0.0, -0.0, 90.0, -180.0, 360.0, 1e-300, 7.5e15])
    ),
    max_size=70,
)


@settings(deadline=None, max_examples=100)
@given(st.lists(_angles, min_size=1, max_size=6))
def test_bank_rotations_together_are_each_banks_own_bit_for_bit(banks):
    arrays = [np.array(b, dtype=np.float64) for b in banks]
    together = bank_rotations(np.concatenate(arrays))
    start = 0
    for angles in arrays:
        alone = bank_rotations(angles)
        assert together[start : start + angles.size].tobytes() == alone.tobytes()
        start += angles.size
        q = np.random.default_rng(angles.size).normal(size=(angles.size, 4))
        assert apply_bank(q, angles).tobytes() == multiply_rows(alone, q).tobytes()
    with pytest.raises(ValueError, match="degrees: expected finite bank angles"):
        bank_rotations([1.0, np.inf])
