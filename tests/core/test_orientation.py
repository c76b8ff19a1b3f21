from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.typing import ArrayLike
from scipy.spatial.transform import Rotation

from core.frames import frenet_frames, rotation_minimizing_frames
from core.orientation import (
    LOCAL_FORWARD,
    LOCAL_RIGHT,
    LOCAL_UP,
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    OrientationContext,
    PathOrientation,
    _matrices_to_quaternions,
    apply_bank,
    frame_orientations,
    orientation_from_axes,
    world_axes,
)
from core.quaternion import Quaternion, angular_distance, rotate_vectors, slerp, squad
from core.splines import catmull_rom
from core.timing import EaseTiming, PathMotion

# -- a smooth stand-in Track (polynomial, any degree), and motions from core.timing ----------


class PolynomialTrack:
    """A smooth stand-in Track: value(f) = Σ c_k f^k, with exact derivatives."""

    def __init__(self, *coefficients: float):
        self.poly = np.polynomial.Polynomial(coefficients)

    def evaluate(self, frames: ArrayLike, n: int = 0):
        return self.poly.deriv(n)(np.asarray(frames, dtype=np.float64)) if n else self.poly(frames)


def linear_motion(path, start: float, end: float) -> PathMotion:
    """Constant speed along the path's arc length from frame start to frame end."""
    return PathMotion(path, EaseTiming("linear", start, end))


class Helix:
    """(r cos u, r sin u, c u) with closed-form Frenet frame."""

    domain = (0.0, 6.0)

    def __init__(self, r: float = 2.0, c: float = 0.5):
        self.r, self.c = r, c

    def evaluate(self, u, n=0):
        u = np.asarray(u, dtype=np.float64)
        phase = u + n * np.pi / 2
        z = {0: self.c * u, 1: self.c + 0 * u}.get(n, 0 * u)
        return np.stack([self.r * np.cos(phase), self.r * np.sin(phase), z], axis=-1)

    def normal(self, u):
        return np.stack([-np.cos(u), -np.sin(u), 0 * u], axis=-1)


def q(*wxyz: float) -> Quaternion:
    return Quaternion(*wxyz).normalized()


def same_rotation(a, b, atol=1e-12) -> bool:
    return bool(np.all(np.asarray(angular_distance(a, b)) <= atol))


unit_floats = st.floats(-1.0, 1.0)
vectors = st.tuples(unit_floats, unit_floats, unit_floats).map(np.array)
quaternions = st.tuples(unit_floats, unit_floats, unit_floats, unit_floats).filter(
    lambda v: np.linalg.norm(v) > 0.2
)


def _angle(a, b) -> float:
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    return float(2 * np.arctan2(np.linalg.norm(a - b), np.linalg.norm(a + b)))


# -- local axes ---------------------------------------------------------------------------------


def test_local_axes_are_right_handed_with_forward_minus_z():
    assert np.array_equal(np.cross(LOCAL_RIGHT, LOCAL_UP), -np.asarray(LOCAL_FORWARD))
    assert LOCAL_FORWARD == (0.0, 0.0, -1.0)


def test_identity_orientation_looks_down_minus_z_with_up_y():
    assert np.allclose(orientation_from_axes((0, 0, -1), (0, 1, 0)).as_array(), [1, 0, 0, 0])


@settings(deadline=None)
@given(vectors, vectors)
def test_orientation_from_axes_turns_local_forward_onto_forward(forward, up):
    assume(np.linalg.norm(forward) > 0.1 and np.linalg.norm(up) > 0.1)
    assume(0.1 < _angle(forward, up) < np.pi - 0.1)
    o = orientation_from_axes(forward, up)
    f = forward / np.linalg.norm(forward)
    assert np.allclose(o.rotate(LOCAL_FORWARD), f, atol=1e-12)
    world_up = o.rotate(LOCAL_UP)
    assert abs(world_up @ f) < 1e-12
    assert world_up @ up > 0
    right = np.cross(f, up)
    assert np.allclose(o.rotate(LOCAL_RIGHT), right / np.linalg.norm(right), atol=1e-12)


def test_orientation_matrix_columns_are_right_up_back():
    o = orientation_from_axes((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))  # facing +x: right is +z
    m = o.to_matrix()
    assert np.allclose(m[:, 0], [0, 0, 1]) and np.allclose(m[:, 1], [0, 1, 0])
    assert np.allclose(m[:, 2], [-1, 0, 0])  # back = −forward
    assert np.allclose(m @ np.asarray(LOCAL_FORWARD), o.rotate(LOCAL_FORWARD))


def test_orientation_from_axes_agrees_with_scipy_in_the_active_convention():
    rng = np.random.default_rng(3)
    forward, up = rng.normal(size=(20, 3)), rng.normal(size=(20, 3))
    ours = orientation_from_axes(forward, up)
    for row, f, u in zip(ours, forward, up, strict=True):
        f = f / np.linalg.norm(f)
        right = np.cross(f, u) / np.linalg.norm(np.cross(f, u))
        columns = np.stack([right, np.cross(right, f), -f], axis=1)
        x, y, z, w = Rotation.from_matrix(columns).as_quat()
        expected = Quaternion.from_active(w, x, y, z)
        assert same_rotation(row, expected, atol=1e-10)


def test_vectorised_orientation_from_axes_matches_the_single_one():
    rng = np.random.default_rng(4)
    forward = rng.normal(size=(10, 3))
    rows = orientation_from_axes(forward, (0.0, 1.0, 0.0))
    assert rows.shape == (10, 4)
    for row, f in zip(rows, forward, strict=True):
        assert np.allclose(row, orientation_from_axes(f).as_array(), atol=1e-15)


def test_orientation_from_axes_falls_back_when_up_is_parallel():
    o = orientation_from_axes((0.0, 2.0, 0.0), (0.0, 1.0, 0.0))
    assert np.allclose(o.rotate(LOCAL_FORWARD), [0, 1, 0])
    assert np.allclose(o.rotate(LOCAL_RIGHT), [1, 0, 0])


def test_orientation_from_axes_rejects_zero_vectors():
    with pytest.raises(ValueError, match="forward"):
        orientation_from_axes((0, 0, 0))
    with pytest.raises(ValueError, match="up"):
        orientation_from_axes((1, 0, 0), (0, 0, 0))


def test_matrix_conversion_matches_quaternion_from_matrix_on_every_branch():
    rng = np.random.default_rng(5)
    turns = [Rotation.from_rotvec(np.pi * 0.999 * axis) for axis in np.eye(3)]
    matrices = np.concatenate(
        [Rotation.random(50, random_state=rng).as_matrix(), [t.as_matrix() for t in turns]]
    )
    ours = _matrices_to_quaternions(matrices)
    expected = np.array([Quaternion.from_matrix(m).as_array() for m in matrices])
    assert np.allclose(ours, expected, atol=1e-14)


def test_world_axes_are_the_rotated_local_axes():
    o = q(0.3, -0.2, 0.9, 0.1)
    right, up, forward = world_axes(o)
    assert np.allclose(right, o.rotate(LOCAL_RIGHT))
    assert np.allclose(up, o.rotate(LOCAL_UP))
    assert np.allclose(forward, o.rotate(LOCAL_FORWARD))


def test_frame_rows_map_tangent_to_forward_normal_to_up_binormal_to_right():
    frames = frenet_frames(Helix(), np.linspace(0.0, 5.0, 7))
    rows = frame_orientations(frames)
    assert np.allclose(rotate_vectors(rows, LOCAL_FORWARD), frames[:, 0])
    assert np.allclose(rotate_vectors(rows, LOCAL_UP), frames[:, 1])
    assert np.allclose(rotate_vectors(rows, LOCAL_RIGHT), frames[:, 2])


# -- bank ---------------------------------------------------------------------------------------


@settings(deadline=None)
@given(quaternions, st.floats(-720.0, 720.0))
def test_bank_rotates_about_forward_by_the_angle(base, degrees):
    banked = Quaternion(*apply_bank(np.array([base]), [degrees])[0])
    base = Quaternion(*base)
    forward = base.rotate(LOCAL_FORWARD)
    turn = Rotation.from_rotvec(np.radians(degrees) * forward)  # right-handed about forward
    assert np.allclose(banked.rotate(LOCAL_FORWARD), forward, atol=1e-12)
    assert np.allclose(banked.rotate(LOCAL_UP), turn.apply(base.rotate(LOCAL_UP)), atol=1e-12)


def test_positive_bank_tilts_up_towards_right():
    banked = Quaternion(*apply_bank(np.array([[1.0, 0, 0, 0]]), [90.0])[0])
    assert np.allclose(banked.rotate(LOCAL_UP), LOCAL_RIGHT)


def test_every_mode_applies_its_bank_track_in_degrees():
    bank = PolynomialTrack(0.0, 3.0)  # 3° per frame
    frames = np.array([0.0, 10.0, 30.0])
    mode = FixedOrientation(q(1, 0, 1, 0), bank=bank)
    plain = FixedOrientation(q(1, 0, 1, 0)).orientations(frames)
    got = mode.orientations(frames)
    angles = angular_distance(got, plain)
    assert np.allclose(angles, np.radians(3.0 * frames))
    assert np.allclose(rotate_vectors(got, LOCAL_FORWARD), rotate_vectors(plain, LOCAL_FORWARD))


# -- fixed and keyed ----------------------------------------------------------------------------


def test_fixed_orientation_is_the_same_at_every_frame_and_scalar_gives_a_quaternion():
    mode = FixedOrientation(Quaternion(0.0, 0.0, 2.0, 0.0))
    assert mode.orientations(7.0) == Quaternion(0.0, 0.0, 1.0, 0.0)
    assert np.array_equal(mode.orientations([1.0, 2.0]), [[0, 0, 1, 0], [0, 0, 1, 0]])
    with pytest.raises(ValueError, match="zero quaternion"):
        FixedOrientation((0, 0, 0, 0))


KEYS = [q(1, 0, 0, 0), q(0.8, 0.1, 0.5, 0), q(-0.2, 0.9, 0.1, 0.3), q(0.5, 0.5, -0.5, 0.5)]
KEY_FRAMES = [1.0, 10.0, 14.0, 30.0]


@pytest.mark.parametrize("method", ["slerp", "squad"])
def test_keyed_orientation_hits_its_keys_and_clamps_outside(method):
    mode = KeyedOrientation(KEY_FRAMES, KEYS, method)
    got = mode.orientations(KEY_FRAMES)
    assert same_rotation(got, np.array([k.as_array() for k in KEYS]), atol=1e-7)
    outside = mode.orientations([-5.0, 0.0, 31.0, 100.0])
    assert same_rotation(outside[:2], np.array([KEYS[0].as_array()] * 2), atol=1e-7)
    assert same_rotation(outside[2:], np.array([KEYS[-1].as_array()] * 2), atol=1e-7)


def test_keyed_slerp_runs_at_constant_angular_speed_the_short_way():
    mode = KeyedOrientation(KEY_FRAMES, KEYS)
    t = np.linspace(0.0, 1.0, 9)
    got = mode.orientations(10.0 + 4.0 * t)
    expected = slerp(KEYS[1], KEYS[2], t)
    assert np.allclose(got, expected, atol=1e-12) or np.allclose(got, -expected, atol=1e-12)
    theta = angular_distance(KEYS[1], KEYS[2])
    assert theta < np.pi
    assert np.allclose(angular_distance(np.array([KEYS[1].as_array()] * 9), got), t * theta)


def test_keyed_squad_matches_core_squad_and_is_c1_at_a_key():
    frames = [0.0, 10.0, 20.0, 30.0]
    mode = KeyedOrientation(frames, KEYS, "squad")
    f = np.array([3.0, 17.5, 29.0])
    assert same_rotation(mode.orientations(f), squad(KEYS, f / 10.0), atol=1e-12)

    def jump(m: KeyedOrientation, h: float) -> float:
        """Relative change of the one-sided angular speeds at the key at frame 10."""
        before = angular_distance(*m.orientations([10.0 - h, 10.0])) / h
        after = angular_distance(*m.orientations([10.0, 10.0 + h])) / h
        return abs(after - before) / before

    assert jump(KeyedOrientation(frames, KEYS), 1e-4) > 0.5  # slerp's angular speed jumps
    assert jump(mode, 1e-4) < 1e-3
    assert jump(mode, 1e-5) < 0.2 * jump(mode, 1e-4)  # and squad's difference vanishes with h


def test_a_single_key_is_constant():
    mode = KeyedOrientation([5.0], [KEYS[1]])
    assert same_rotation(mode.orientations([0.0, 5.0, 9.0]), np.array([KEYS[1].as_array()] * 3))


@pytest.mark.parametrize(
    ("frames", "keys", "method", "message"),
    [
        ([1.0, 1.0], KEYS[:2], "slerp", "strictly increasing"),
        ([2.0, 1.0], KEYS[:2], "slerp", "strictly increasing"),
        ([1.0, 2.0], KEYS[:3], "slerp", "one per frame"),
        ([1.0, 2.0], KEYS[:2], "cubic", "method"),
        ([1.0, 2.0], [(1, 0, 0, 0), (0, 0, 0, 0)], "slerp", r"quaternions\[1\]: the zero"),
        ([], [], "slerp", "at least one"),
        ([1.0, np.nan], KEYS[:2], "slerp", "finite"),
    ],
)
def test_keyed_orientation_rejects_bad_keys(frames, keys, method, message):
    with pytest.raises(ValueError, match=message):
        KeyedOrientation(frames, keys, method)


# -- path modes ---------------------------------------------------------------------------------


def _tangents(motion, frames):
    d = motion.path.evaluate(motion.u_at(frames), 1)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


HELIX = linear_motion(Helix(), 0.0, 50.0)
FLIGHT = linear_motion(
    catmull_rom([[0, 0, 0], [4, 1, 2], [6, 3, -2], [10, 2, 0], [12, 5, 4], [16, 4, 4]]), 1.0, 60.0
)
FRAMES = np.linspace(1.0, 59.0, 40)


def test_frenet_points_forward_along_the_tangent_with_up_the_normal():
    mode = PathOrientation("frenet")
    got = mode.orientations(FRAMES, OrientationContext(motion=HELIX))
    u = HELIX.u_at(FRAMES)
    assert np.allclose(rotate_vectors(got, LOCAL_FORWARD), _tangents(HELIX, FRAMES), atol=1e-12)
    assert np.allclose(rotate_vectors(got, LOCAL_UP), Helix().normal(u), atol=1e-12)


def test_frenet_with_a_world_up_stays_upright():
    up = np.array([0.0, 0.0, 1.0])
    mode = PathOrientation("frenet", up=up)
    got = mode.orientations(FRAMES, OrientationContext(motion=FLIGHT))
    tangent = _tangents(FLIGHT, FRAMES)
    assert np.allclose(rotate_vectors(got, LOCAL_FORWARD), tangent, atol=1e-12)
    assert np.allclose(rotate_vectors(got, LOCAL_RIGHT) @ up, 0.0, atol=1e-12)  # no roll
    assert np.all(rotate_vectors(got, LOCAL_UP) @ up > 0.0)


@pytest.mark.parametrize("up", [None, (0.0, 1.0, 0.0)])
def test_rotation_minimizing_points_forward_along_the_tangent_without_twist(up):
    mode = PathOrientation("rotation-minimizing", up=up)
    context = OrientationContext(motion=FLIGHT)
    got = mode.orientations(FRAMES, context)
    tangent = _tangents(FLIGHT, FRAMES)
    assert np.allclose(rotate_vectors(got, LOCAL_FORWARD), tangent, atol=1e-10)
    frames = rotation_minimizing_frames(FLIGHT.path, FLIGHT.u_at(FRAMES), initial_normal=up)
    assert np.allclose(rotate_vectors(got, LOCAL_UP), frames[:, 1], atol=1e-12)
    # No twist: the angular velocity has no component along the tangent (numeric derivative).
    h = 1e-3
    before, after = mode.orientations(FRAMES - h, context), mode.orientations(FRAMES + h, context)
    relative = np.array(
        [
            (Quaternion(*a).conjugate() * Quaternion(*b)).as_array()
            for a, b in zip(before, after, strict=True)
        ]
    )
    # relative = before⁻¹·after in the seed order is the world rotation from before to after.
    axis_angle = Rotation.from_quat(np.roll(relative * [1, -1, -1, -1], -1)).as_rotvec()
    twist = np.einsum("ij,ij->i", axis_angle, tangent) / (2 * h)
    turn = np.linalg.norm(axis_angle, axis=1) / (2 * h)
    assert np.all(np.abs(twist) < 1e-4 * (1.0 + turn.max()))
    assert turn.max() > 0.01  # the path does turn


def test_rotation_minimizing_starts_with_up_projected_on_the_start_plane():
    up = np.array([0.0, 1.0, 0.0])
    got = PathOrientation("rotation-minimizing", up=up).orientations(
        1.0, OrientationContext(motion=FLIGHT)
    )
    t = _tangents(FLIGHT, np.array([1.0]))[0]
    projected = up - (up @ t) * t
    assert np.allclose(got.rotate(LOCAL_UP), projected / np.linalg.norm(projected), atol=1e-12)


@pytest.mark.parametrize("mode", ["frenet", "rotation-minimizing"])
def test_path_modes_use_the_path_parameters_the_context_already_has(mode):
    orientation = PathOrientation(mode)
    u = FLIGHT.u_at(FRAMES)
    known = orientation.orientations(FRAMES, OrientationContext(motion=FLIGHT, u=u))
    np.testing.assert_array_equal(
        known, orientation.orientations(FRAMES, OrientationContext(motion=FLIGHT))
    )
    moved = orientation.orientations(FRAMES, OrientationContext(motion=FLIGHT, u=u[::-1]))
    assert not np.allclose(moved, known)  # the given u is the one used
    with pytest.raises(ValueError, match=r"context\.u: expected 40 values"):
        orientation.orientations(FRAMES, OrientationContext(motion=FLIGHT, u=u[:3]))


def test_path_modes_need_a_path_motion():
    with pytest.raises(ValueError, match="path motion"):
        PathOrientation("frenet").orientations([1.0, 2.0])
    with pytest.raises(ValueError, match="mode"):
        PathOrientation("banana")
    with pytest.raises(ValueError, match="up"):
        PathOrientation("frenet", up=(0, 0, 0))


def test_rotation_minimizing_up_along_the_start_tangent_falls_back_to_a_world_axis():
    start = float(FLIGHT.path.domain[0])
    t = _tangents(FLIGHT, np.array([1.0]))[0]
    first = FLIGHT.u_at(1.0)
    assert first == pytest.approx(start)
    mode = PathOrientation("rotation-minimizing", up=t)
    q = mode.orientations(np.arange(1.0, 49.0), OrientationContext(motion=FLIGHT))
    assert np.all(np.isfinite(q)) and np.allclose(np.linalg.norm(q, axis=1), 1.0)
    axis = np.eye(3)[np.argmin(np.abs(t))]
    expected = PathOrientation("rotation-minimizing", up=axis).orientations(
        np.arange(1.0, 49.0), OrientationContext(motion=FLIGHT)
    )
    np.testing.assert_allclose(np.abs(np.sum(q * expected, axis=1)), 1.0, atol=1e-9)


# -- look-at ------------------------------------------------------------------------------------


def test_look_at_points_forward_to_the_target_with_up_upright():
    positions = np.array([[0.0, 0.0, 5.0], [3.0, 1.0, 0.0], [-2.0, 4.0, -1.0]])
    target = np.array([1.0, 2.0, 3.0])
    got = LookAtOrientation(target).orientations(
        [1.0, 2.0, 3.0], OrientationContext(positions=positions)
    )
    view = (target - positions) / np.linalg.norm(target - positions, axis=1, keepdims=True)
    assert np.allclose(rotate_vectors(got, LOCAL_FORWARD), view, atol=1e-12)
    assert np.allclose(rotate_vectors(got, LOCAL_RIGHT)[:, 1], 0.0, atol=1e-12)  # no roll
    assert np.all(rotate_vectors(got, LOCAL_UP)[:, 1] > 0.0)


def test_look_at_a_named_object_uses_its_context_position():
    positions = np.zeros((2, 3))
    targets = {"ball": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])}
    got = LookAtOrientation("ball").orientations(
        [1.0, 2.0], OrientationContext(positions=positions, targets=targets)
    )
    assert np.allclose(rotate_vectors(got, LOCAL_FORWARD), targets["ball"], atol=1e-12)
    with pytest.raises(ValueError, match="'cube'"):
        LookAtOrientation("cube").orientations(
            [1.0, 2.0], OrientationContext(positions=positions, targets=targets)
        )
    with pytest.raises(ValueError, match=r"context\.positions"):
        LookAtOrientation("ball").orientations([1.0], OrientationContext(targets=targets))


def test_look_at_of_a_child_is_given_in_its_parents_space():
    parent = np.array([q(0.9, 0.1, -0.3, 0.2).as_array()] * 2)
    context = OrientationContext(positions=np.zeros((2, 3)), parent_orientations=parent)
    local = LookAtOrientation((4.0, 1.0, -2.0)).orientations([1.0, 2.0], context)
    world = Quaternion(*local[0]) * Quaternion(*parent[0])
    expected = np.array([4.0, 1.0, -2.0]) / np.linalg.norm([4.0, 1.0, -2.0])
    assert np.allclose(world.rotate(LOCAL_FORWARD), expected, atol=1e-12)


def test_look_at_keeps_the_previous_view_where_the_object_reaches_its_target():
    positions = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]])
    got = LookAtOrientation((1.0, 0.0, 0.0)).orientations(
        [4.0, 1.0, 2.0, 3.0], OrientationContext(positions=positions)
    )
    forward = rotate_vectors(got, LOCAL_FORWARD)
    # Frame 1 sits on the target and comes first in frame order: it takes frame 2's view.
    assert np.allclose(forward[0], [1.0, 0.0, 0.0])  # frame 4, at the origin: looks at +x
    assert np.allclose(forward[1], [-1.0, 0.0, 0.0])
    assert np.allclose(forward[2], [-1.0, 0.0, 0.0])


def test_huge_and_tiny_key_quaternions_are_rotations_not_zero():
    """|q|² of these overflows or underflows; normalising keeps their direction."""
    fixed = FixedOrientation(q(1e200, 0, 0, 1e200))
    assert np.allclose(fixed.quaternion.as_array(), [0.5**0.5, 0, 0, 0.5**0.5], atol=0)
    keyed = KeyedOrientation([1.0, 2.0], [[1e-300, 0, 0, 0], [0, 0, 3e-320, 0]])
    assert keyed.quaternions.tolist() == [[1.0, 0, 0, 0], [0, 0, 1.0, 0]]
    with pytest.raises(ValueError, match=r"quaternions\[1\]: the zero quaternion"):
        KeyedOrientation([1.0, 2.0], [[1, 0, 0, 0], [0, 0, 0, 0]])
