"""Euler angles of keyed rotations: conversions (scipy, by hand), the filter, the curves."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from core.euler import (
    EULER_ORDERS,
    continuous_euler,
    euler_curves,
    euler_to_quaternions,
    quaternions_to_euler,
    with_key_angles,
    with_key_inserted,
    without_key,
)
from core.orientation import FixedOrientation, KeyedOrientation
from core.quaternion import Quaternion, slerp


def _same_rotation(a, b):
    """Largest difference between quaternion rows, up to sign."""
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    return float(np.minimum(np.abs(a - b).max(axis=1), np.abs(a + b).max(axis=1)).max())


def _scipy(angles, order):
    """scipy's rotation of (x, y, z) degree columns, extrinsic in ``order``."""
    columns = np.atleast_2d(angles)
    in_order = np.stack([columns[:, "xyz".index(c)] for c in order], axis=1)
    return Rotation.from_euler(order, in_order, degrees=True)


@pytest.mark.parametrize("axis", range(3))
def test_a_quarter_turn_about_each_axis_by_hand(axis):
    angles = np.zeros(3)
    angles[axis] = 90.0
    q = euler_to_quaternions(angles, "xyz")
    expected = Quaternion.from_axis_angle(np.eye(3)[axis], math.pi / 2).as_array()
    np.testing.assert_allclose(q, expected, atol=1e-15)
    # +90° about z turns x onto y; about x turns y onto z; about y turns z onto x.
    start, end = np.eye(3)[(axis + 1) % 3], np.eye(3)[(axis + 2) % 3]
    np.testing.assert_allclose(Quaternion(*q).rotate(start), end, atol=1e-15)
    for order in EULER_ORDERS:
        np.testing.assert_allclose(quaternions_to_euler(q, order), angles, atol=1e-12)


def test_the_first_axis_of_the_order_turns_first():
    q = euler_to_quaternions([90.0, 90.0, 0.0], "xyz")
    # x first: z → −y, then y: −y stays −y.
    np.testing.assert_allclose(Quaternion(*q).rotate([0.0, 0.0, 1.0]), [0.0, -1.0, 0.0], atol=1e-15)
    q = euler_to_quaternions([90.0, 90.0, 0.0], "yxz")
    # y first: z → x, then x: x stays x.
    np.testing.assert_allclose(Quaternion(*q).rotate([0.0, 0.0, 1.0]), [1.0, 0.0, 0.0], atol=1e-15)


@settings(deadline=None, max_examples=80)
@given(
    st.sampled_from(EULER_ORDERS),
    st.lists(
        st.tuples(st.floats(-180.0, 180.0), st.floats(-89.5, 89.5), st.floats(-180.0, 180.0)),
        min_size=1,
        max_size=20,
    ),
)
def test_conversions_agree_with_scipy_and_round_trip(order, rows):
    middle = "xyz".index(order[1])
    others = [a for a in range(3) if a != middle]
    angles = np.zeros((len(rows), 3))
    for n, (first, mid, last) in enumerate(rows):
        angles[n, others[0]], angles[n, middle], angles[n, others[1]] = first, mid, last
    ours = euler_to_quaternions(angles, order)
    reference = _scipy(angles, order)
    # scipy's quaternions are active (v' = p v p⁻¹): ours is their conjugate.
    theirs = np.array([Quaternion.from_active(*row).as_array() for row in
                       reference.as_quat(scalar_first=True)])  # fmt: skip
    assert _same_rotation(ours, theirs) < 1e-12
    np.testing.assert_allclose(
        [Quaternion(*row).to_matrix() for row in ours], reference.as_matrix(), atol=1e-12
    )
    back = quaternions_to_euler(ours, order)
    np.testing.assert_allclose(back, angles, atol=1e-9)
    scipy_back = reference.as_euler(order, degrees=True)
    np.testing.assert_allclose(back[:, ["xyz".index(c) for c in order]], scipy_back, atol=1e-9)


@settings(deadline=None, max_examples=60)
@given(st.sampled_from(EULER_ORDERS), st.integers(0, 2**32 - 1))
def test_any_rotation_reads_back_as_itself_even_at_gimbal_lock(order, seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(30, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    locked = rng.uniform(-180.0, 180.0, size=(10, 3))
    locked[:, "xyz".index(order[1])] = rng.choice([-90.0, 90.0], size=10)
    near = rng.uniform(-180.0, 180.0, size=(20, 3))  # within 1e-12° … 1e-3° of the lock
    near[:, "xyz".index(order[1])] = rng.choice([-1.0, 1.0], 20) * (
        90.0 - 10 ** rng.uniform(-12, -3, 20)
    )
    q = np.concatenate([q, euler_to_quaternions(locked, order), euler_to_quaternions(near, order)])
    angles = quaternions_to_euler(q, order)
    middle = angles[:, "xyz".index(order[1])]
    assert np.all(np.abs(middle) <= 90.0) and np.all(np.abs(angles) <= 180.0)
    assert _same_rotation(euler_to_quaternions(angles, order), q) < 5e-8


def test_bad_input_is_refused_by_name():
    with pytest.raises(ValueError, match="order: expected one of"):
        euler_to_quaternions([0, 0, 0], "xyx")
    with pytest.raises(ValueError, match=r"angles: expected shape \(3,\)"):
        euler_to_quaternions([0, 0], "xyz")
    with pytest.raises(ValueError, match="angles: expected finite"):
        continuous_euler([[0, math.nan, 0]])
    with pytest.raises(ValueError, match="q: the zero quaternion"):
        quaternions_to_euler([0, 0, 0, 0])


@settings(deadline=None, max_examples=60)
@given(st.integers(0, 2**32 - 1), st.sampled_from(EULER_ORDERS))
def test_the_filter_keeps_each_rotation_and_never_jumps_half_a_turn(seed, order):
    rng = np.random.default_rng(seed)
    smooth = np.cumsum(rng.normal(0.0, 25.0, size=(40, 3)), axis=0)
    q = euler_to_quaternions(smooth, order)
    raw = quaternions_to_euler(q, order)  # wrapped into ±180°, sometimes flipped
    out = continuous_euler(raw, order)
    assert np.all(np.abs(np.diff(out, axis=0)) <= 180.0 + 1e-9)
    np.testing.assert_array_equal(out[0], raw[0])
    assert _same_rotation(euler_to_quaternions(out, order), q) < 1e-9


def test_a_spin_past_half_a_turn_reads_as_one_rising_curve():
    frames = np.array([0.0, 10.0, 20.0, 30.0])
    keys = euler_to_quaternions([[0, 0, a] for a in (0.0, 150.0, 300.0, 450.0)], "xyz")
    _, angles, at_keys = euler_curves(KeyedOrientation(frames, keys), "xyz")
    np.testing.assert_allclose(at_keys[:, 2], [0.0, 150.0, 300.0, 450.0], atol=1e-9)
    assert np.all(np.diff(angles[:, 2]) > 0.0)
    np.testing.assert_allclose(angles[:, :2], 0.0, atol=1e-9)


@pytest.mark.parametrize("method", ["slerp", "squad"])
def test_the_curves_are_what_plays(method):
    rng = np.random.default_rng(4)
    frames = np.array([1.0, 9.0, 20.0, 24.0, 40.0])
    keys = rng.normal(size=(5, 4))
    orientation = KeyedOrientation(frames, keys, method)
    sampled, angles, at_keys = euler_curves(orientation, "zxy", samples=8)
    assert sampled[0] == 1.0 and sampled[-1] == 40.0 and sampled.shape == (4 * 8 + 1,)
    np.testing.assert_array_equal(sampled[::8], frames)
    played = np.asarray(orientation.orientations(sampled))
    assert _same_rotation(euler_to_quaternions(angles, "zxy"), played) < 1e-9
    np.testing.assert_array_equal(at_keys, angles[::8])
    assert np.all(np.abs(np.diff(angles, axis=0)) < 180.0)
    if method == "slerp":  # an independent in-between: the free slerp function
        middle = slerp(Quaternion(*orientation.quaternions[1]),
                       Quaternion(*orientation.quaternions[2]), 0.5)  # fmt: skip
        drawn = euler_to_quaternions(angles[8 + 4], "zxy")
        assert _same_rotation(drawn, middle.as_array()) < 1e-9


def test_a_single_key_is_one_sample_and_the_bank_is_left_out():
    class Bank:
        def evaluate(self, frames, n=0):
            return np.full(np.shape(frames), 30.0)

    q = euler_to_quaternions([10.0, 20.0, 30.0], "xyz")
    frames, _, at_keys = euler_curves(KeyedOrientation([5.0], [q], bank=Bank()), "xyz")
    np.testing.assert_array_equal(frames, [5.0])
    np.testing.assert_allclose(at_keys, [[10.0, 20.0, 30.0]], atol=1e-12)
    with pytest.raises(ValueError, match="orientation: expected a KeyedOrientation"):
        euler_curves(None)
    with pytest.raises(ValueError, match="samples: expected a whole number"):
        euler_curves(KeyedOrientation([5.0], [q]), samples=0)


def test_a_key_rebuilt_from_angles_keeps_the_rest():
    frames = np.array([0.0, 10.0, 20.0])
    keys = euler_to_quaternions([[0, 0, 0], [0, 45, 0], [0, 90, 0]], "xyz")
    original = KeyedOrientation(frames, keys, "squad")
    edited = with_key_angles(original, 1, [30.0, 45.0, 0.0], "xyz", frame=12.0)
    np.testing.assert_array_equal(edited.frames, [0.0, 12.0, 20.0])
    assert edited.method == "squad"
    np.testing.assert_array_equal(edited.quaternions[[0, 2]], original.quaternions[[0, 2]])
    np.testing.assert_allclose(
        quaternions_to_euler(edited.quaternions[1]), [30.0, 45.0, 0.0], atol=1e-12
    )
    assert np.dot(edited.quaternions[1], original.quaternions[1]) > 0.0
    with pytest.raises(ValueError, match=r"frame: key 1 must stay between its neighbours"):
        with_key_angles(original, 1, [0, 0, 0], frame=20.0)
    with pytest.raises(ValueError, match="index: expected 0 ≤ index < 3"):
        with_key_angles(original, 3, [0, 0, 0])
    with pytest.raises(ValueError, match="angles: expected 3 angles"):
        with_key_angles(original, 0, [[0, 0, 0], [0, 0, 0]])


def test_inserting_a_key_keeps_what_slerp_plays_and_removing_the_last_keeps_the_pose():
    rng = np.random.default_rng(7)
    original = KeyedOrientation([0.0, 10.0, 30.0], rng.normal(size=(3, 4)))
    edited, at = with_key_inserted(original, 17.5)
    assert at == 2
    np.testing.assert_array_equal(edited.frames, [0.0, 10.0, 17.5, 30.0])
    frames = np.linspace(-5.0, 35.0, 401)
    assert _same_rotation(edited.orientations(frames), original.orientations(frames)) < 1e-12
    same, at = with_key_inserted(original, 10.0 + 1e-9)
    assert same is original and at == 1
    squad = KeyedOrientation(original.frames, original.quaternions, "squad")
    split, at = with_key_inserted(squad, 17.5)
    assert _same_rotation(split.quaternions[at], squad.orientations(17.5).as_array()) < 1e-12
    fewer = without_key(original, 1)
    assert isinstance(fewer, KeyedOrientation)
    np.testing.assert_array_equal(fewer.frames, [0.0, 30.0])
    single = KeyedOrientation([4.0], [original.quaternions[2]])
    fixed = without_key(single, 0)
    assert isinstance(fixed, FixedOrientation)
    np.testing.assert_allclose(fixed.quaternion.as_array(), original.quaternions[2])
    with pytest.raises(ValueError, match="index: expected 0 ≤ index < 1"):
        without_key(single, 1)
