from __future__ import annotations

import copy
import math
import pickle
from itertools import pairwise

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

from core.quaternion import (
    Quaternion,
    _squad_controls,
    angular_distance,
    multiply_rows,
    normalized_rows,
    quaternion_exp,
    quaternion_log,
    rotate_vectors,
    slerp,
    squad,
)

RNG = np.random.default_rng(20240612)
X, Y, Z = np.eye(3)

coordinate = st.floats(-1, 1, allow_nan=False, width=64)


@st.composite
def unit_quaternions(draw):
    q = np.array([draw(coordinate) for _ in range(4)])
    assume(np.linalg.norm(q) > 0.1)
    return Quaternion(*q).normalized()


@st.composite
def axes(draw):
    a = np.array([draw(coordinate) for _ in range(3)])
    assume(np.linalg.norm(a) > 0.1)
    return a / np.linalg.norm(a)


angles = st.floats(-2 * math.pi, 2 * math.pi, allow_nan=False)
vectors = st.lists(st.floats(-10, 10, allow_nan=False), min_size=3, max_size=3).map(np.array)
scales = st.floats(0.2, 5.0)


def by_definition(q, v):
    """The seed's formula, literally: q⁻¹ · (0, v) · q with the Hamilton product."""
    r = q.inverse() * Quaternion(0.0, *v) * q
    assert abs(r.w) < 1e-9 * (1 + np.linalg.norm(v))
    return np.array([r.x, r.y, r.z])


def rodrigues(axis, angle, v):
    """Right-handed rotation of v by angle about the unit axis."""
    k = np.asarray(axis)
    return (
        v * math.cos(angle)
        + np.cross(k, v) * math.sin(angle)
        + k * np.dot(k, v) * (1 - math.cos(angle))
    )


def same_rotation(p, q, atol=1e-12):
    return angular_distance(p, q) <= atol


def random_unit(count):
    q = RNG.normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=1)[:, None]


# -- rotation convention ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("axis", "v", "expected"),
    [(Z, X, Y), (Z, Y, -X), (X, Y, Z), (X, Z, -Y), (Y, Z, X), (Y, X, -Z)],
)
def test_a_quarter_turn_is_counter_clockwise_about_the_axis(axis, v, expected):
    q = Quaternion.from_axis_angle(axis, math.pi / 2)
    np.testing.assert_allclose(q.rotate(v), expected, atol=1e-15)
    np.testing.assert_allclose(by_definition(q, v), expected, atol=1e-15)


def test_from_axis_angle_carries_minus_sine_in_the_vector_part():
    q = Quaternion.from_axis_angle([0, 0, 2], math.pi / 2)  # the axis need not be unit
    s = math.sqrt(0.5)
    np.testing.assert_allclose(q.as_array(), [s, 0, 0, -s], atol=1e-16)
    np.testing.assert_allclose(Quaternion.from_axis_angle(Z, math.pi).rotate(X), -X, atol=1e-15)


@settings(deadline=None)
@given(axes(), angles, vectors)
def test_from_axis_angle_rotates_like_rodrigues(axis, angle, v):
    q = Quaternion.from_axis_angle(axis, angle)
    np.testing.assert_allclose(q.rotate(v), rodrigues(axis, angle, v), atol=1e-12)


@settings(deadline=None)
@given(unit_quaternions(), scales, vectors)
def test_rotate_is_q_inverse_v_q(q, scale, v):
    np.testing.assert_allclose((q * scale).rotate(v), by_definition(q * scale, v), atol=1e-12)


@settings(deadline=None)
@given(unit_quaternions(), unit_quaternions(), scales, vectors)
def test_composition_reads_left_to_right(p, q, scale, v):
    p = p * scale
    np.testing.assert_allclose((p * q).rotate(v), q.rotate(p.rotate(v)), atol=1e-11)


@settings(deadline=None)
@given(unit_quaternions(), scales, vectors)
def test_the_inverse_undoes_the_rotation(q, scale, v):
    q = q * scale
    np.testing.assert_allclose(q.inverse().rotate(q.rotate(v)), v, atol=1e-11)
    np.testing.assert_allclose((q * q.inverse()).as_array(), [1, 0, 0, 0], atol=1e-15)


@settings(deadline=None)
@given(unit_quaternions(), scales, vectors)
def test_a_non_unit_quaternion_is_the_same_rotation(q, scale, v):
    rotated = (q * scale).rotate(v)
    np.testing.assert_allclose(rotated, q.rotate(v), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(rotated), np.linalg.norm(v), atol=1e-12)


def test_rotating_many_vectors_matches_one_at_a_time():
    q = Quaternion(0.3, -0.2, 0.9, 0.1)
    v = RNG.normal(size=(50, 3))
    many = q.rotate(v)
    assert many.shape == (50, 3)
    np.testing.assert_allclose(many, [by_definition(q, row) for row in v], atol=1e-13)


def test_rotate_vectors_pairs_rows_and_broadcasts_a_single_side():
    qs = random_unit(20)
    v = RNG.normal(size=(20, 3))
    expected = np.array([Quaternion(*q).rotate(w) for q, w in zip(qs, v, strict=True)])
    np.testing.assert_allclose(rotate_vectors(qs, v), expected, atol=1e-14)
    np.testing.assert_allclose(
        rotate_vectors(qs, v[0]), [Quaternion(*q).rotate(v[0]) for q in qs], atol=1e-14
    )
    assert rotate_vectors(qs[0], v[0]).shape == (3,)
    with pytest.raises(ValueError, match="q, v"):
        rotate_vectors(qs, v[:5])
    with pytest.raises(ValueError, match=r"^v"):
        rotate_vectors(qs[0], [1.0, 2.0])
    with pytest.raises(ValueError, match="zero quaternion"):
        rotate_vectors([0, 0, 0, 0], X)


# -- matrices ---------------------------------------------------------------------------------


@settings(deadline=None)
@given(unit_quaternions(), scales, vectors)
def test_to_matrix_agrees_with_rotate(q, scale, v):
    m = (q * scale).to_matrix()
    np.testing.assert_allclose(m @ v, by_definition(q, v), atol=1e-12)
    np.testing.assert_allclose(m.T @ m, np.eye(3), atol=1e-14)
    assert np.linalg.det(m) == pytest.approx(1.0, abs=1e-14)


@settings(deadline=None)
@given(unit_quaternions(), unit_quaternions())
def test_the_matrix_of_a_product_applies_the_left_factor_first(p, q):
    np.testing.assert_allclose((p * q).to_matrix(), q.to_matrix() @ p.to_matrix(), atol=1e-14)


@settings(deadline=None)
@given(unit_quaternions())
def test_from_matrix_recovers_the_quaternion_up_to_sign(q):
    back = Quaternion.from_matrix(q.to_matrix())
    assert back.w >= 0
    a, b = back.as_array(), q.as_array()
    assert min(np.max(np.abs(a - b)), np.max(np.abs(a + b))) < 1e-14


@settings(deadline=None)
@given(axes(), st.sampled_from([0.0, 1e-12, 1e-8, 1e-4, 1e-2]))
def test_from_matrix_is_accurate_near_half_turns(axis, gap):
    q = Quaternion.from_axis_angle(axis, math.pi - gap)
    back = Quaternion.from_matrix(q.to_matrix())
    assert angular_distance(q, back) < 1e-14
    assert abs(back.norm() - 1.0) < 1e-15


def test_from_matrix_of_a_hand_made_quarter_turn():
    m = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # takes x to y
    q = Quaternion.from_matrix(m)
    s = math.sqrt(0.5)
    np.testing.assert_allclose(q.as_array(), [s, 0, 0, -s], atol=1e-16)
    assert Quaternion.from_matrix(np.eye(3)) == Quaternion.identity()


@pytest.mark.parametrize(
    ("matrix", "reason"),
    [
        (np.diag([1.0, 1.0, -1.0]), "not a rotation"),
        (-np.eye(3), "not a rotation"),
        (2 * np.eye(3), "not orthonormal"),
        (np.array([[1.0, 0.1, 0], [0, 1, 0], [0, 0, 1]]), "not orthonormal"),
        (np.eye(4), "shape"),
        (np.full((3, 3), np.nan), "finite"),
    ],
)
def test_from_matrix_rejects_what_is_not_a_rotation(matrix, reason):
    with pytest.raises(ValueError, match=f"matrix: .*{reason}"):
        Quaternion.from_matrix(matrix)


# -- the active convention (scipy) ------------------------------------------------------------


def test_from_active_agrees_with_scipy_rotation():
    rotations = Rotation.from_quat(random_unit(30))
    v = RNG.normal(size=3)
    for r in rotations:
        x, y, z, w = r.as_quat()  # scipy's default order is scalar last
        q = Quaternion.from_active(w, x, y, z)
        np.testing.assert_allclose(q.rotate(v), r.apply(v), atol=1e-14)
        np.testing.assert_allclose(q.to_matrix(), r.as_matrix(), atol=1e-14)
        assert Quaternion.from_active(*r.as_quat(scalar_first=True)) == q


@settings(deadline=None)
@given(unit_quaternions(), vectors)
def test_to_active_feeds_scipy_the_same_rotation(q, v):
    r = Rotation.from_quat(q.to_active(), scalar_first=True)
    np.testing.assert_allclose(r.apply(v), q.rotate(v), atol=1e-12)
    assert Quaternion.from_active(*q.to_active()) == q


@settings(deadline=None)
@given(axes(), st.floats(-3, 3))
def test_from_axis_angle_matches_scipy_rotvec(axis, angle):
    r = Rotation.from_rotvec(axis * angle)
    np.testing.assert_allclose(
        Quaternion.from_axis_angle(axis, angle).to_matrix(), r.as_matrix(), atol=1e-14
    )


# -- value type -------------------------------------------------------------------------------


def test_quaternions_are_immutable_values():
    q = Quaternion(1.0, 2.0, 3.0, 4.0)
    with pytest.raises(AttributeError):
        q.w = 5.0  # type: ignore[misc]
    with pytest.raises(AttributeError):
        q._w = 5.0  # type: ignore[misc]
    with pytest.raises(AttributeError):
        q.extra = 1  # type: ignore[attr-defined]
    assert q == Quaternion(1, 2, 3, 4) and hash(q) == hash(Quaternion(1, 2, 3, 4))
    assert q != -q and q != (1.0, 2.0, 3.0, 4.0)
    assert len({q, Quaternion(1, 2, 3, 4), -q}) == 2
    assert eval(repr(q)) == q
    assert pickle.loads(pickle.dumps(q)) == q and copy.deepcopy(q) == q
    assert (q.w, q.x, q.y, q.z) == tuple(q) == (1.0, 2.0, 3.0, 4.0)
    assert isinstance(q.as_array(), np.ndarray) and q.as_array().tolist() == [1, 2, 3, 4]


def test_scalar_multiplication_negation_and_conjugate():
    q = Quaternion(1.0, -2.0, 3.0, 0.5)
    assert 2 * q == q * 2 == np.float64(2) * q == Quaternion(2, -4, 6, 1)
    assert -q == Quaternion(-1, 2, -3, -0.5)
    assert q.conjugate() == Quaternion(1, 2, -3, -0.5)
    n2 = q.norm() ** 2
    np.testing.assert_allclose((q * q.conjugate()).as_array(), [n2, 0, 0, 0], atol=1e-14)
    assert q.dot(Quaternion(1, 1, 1, 1)) == 2.5
    with pytest.raises(TypeError):
        q * "2"  # type: ignore[operator]


def test_hamilton_product_of_basis_units():
    one, i, j, k = (Quaternion(*row) for row in np.eye(4))
    assert i * j == k and j * k == i and k * i == j
    assert j * i == -k and i * i == j * j == k * k == -one
    assert i * j * k == -one


@settings(deadline=None)
@given(unit_quaternions(), unit_quaternions(), scales, scales)
def test_norm_is_multiplicative_and_normalized_is_unit(p, q, a, b):
    assert (p * a * (q * b)).norm() == pytest.approx(a * b, rel=1e-14)
    assert (q * a).normalized().norm() == pytest.approx(1.0, abs=1e-15)


def test_bad_components_and_the_zero_quaternion_are_rejected():
    with pytest.raises(ValueError, match=r"^x: .*finite"):
        Quaternion(1.0, math.nan, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"^z: .*real"):
        Quaternion(1.0, 0.0, 0.0, "0")  # type: ignore[arg-type]
    zero = Quaternion(0, 0, 0, 0)
    for method in (zero.normalized, zero.inverse, lambda: zero.rotate(X), zero.to_matrix):
        with pytest.raises(ValueError, match="zero quaternion"):
            method()
    with pytest.raises(ValueError, match=r"axis: .*zero"):
        Quaternion.from_axis_angle([0, 0, 0], 1.0)
    with pytest.raises(ValueError, match=r"^array: .*shape"):
        Quaternion.from_array([1, 0, 0])


@settings(deadline=None)
@given(axes(), st.floats(0, math.pi))
def test_angle_and_axis_give_back_the_rotation(axis, angle):
    q = Quaternion.from_axis_angle(axis, angle)
    assert q.angle == pytest.approx(angle, abs=1e-12)
    assert same_rotation(Quaternion.from_axis_angle(q.axis, q.angle), q)
    assert same_rotation(Quaternion.from_axis_angle((-q).axis, (-q).angle), q)


def test_angle_and_axis_by_hand():
    q = Quaternion.from_axis_angle([0, 0, 3], 3 * math.pi / 2)  # the same as −90° about z
    assert q.angle == pytest.approx(math.pi / 2)
    np.testing.assert_allclose(q.axis, [0, 0, -1], atol=1e-15)
    assert Quaternion.identity().angle == 0.0
    assert Quaternion.identity().axis.tolist() == [1.0, 0.0, 0.0]


@settings(deadline=None)
@given(axes(), st.floats(0, 3.1), st.floats(-2, 2))
def test_log_and_exp_are_inverse(axis, half_angle, log_norm):
    pure = Quaternion(log_norm, *(half_angle * axis))
    q = quaternion_exp(pure)
    assert q.norm() == pytest.approx(math.exp(log_norm), rel=1e-14)
    np.testing.assert_allclose(q.normalized().as_array()[0], math.cos(half_angle), atol=1e-14)
    np.testing.assert_allclose(quaternion_log(q).as_array(), pure.as_array(), atol=1e-12)


def test_log_and_exp_special_cases_and_rows():
    assert quaternion_log(Quaternion.identity()) == Quaternion(0, 0, 0, 0)
    assert quaternion_exp(Quaternion(0, 0, 0, 0)) == Quaternion.identity()
    np.testing.assert_allclose(
        quaternion_log(Quaternion(-2, 0, 0, 0)).as_array(), [math.log(2), math.pi, 0, 0]
    )
    rows = random_unit(10)
    np.testing.assert_allclose(quaternion_exp(quaternion_log(rows)), rows, atol=1e-14)
    with pytest.raises(ValueError, match="zero"):
        quaternion_log([0, 0, 0, 0])


def test_angular_distance_is_sign_blind_and_exact_by_hand():
    q = Quaternion.from_axis_angle(Z, math.pi / 2)
    assert angular_distance(Quaternion.identity(), q) == pytest.approx(math.pi / 2, abs=1e-15)
    assert angular_distance(q, -q) == 0.0
    tiny = Quaternion.from_axis_angle(X, 1e-13)
    assert angular_distance(Quaternion.identity(), tiny) == pytest.approx(1e-13, rel=1e-6)
    rows = random_unit(5)
    assert angular_distance(rows, -rows).shape == (5,)


# -- slerp ------------------------------------------------------------------------------------


def scipy_slerp(p, q, u):
    """scipy's Slerp between our p and q (through the active convention), back in ours."""
    keys = Rotation.from_quat(np.array([p.to_active(), q.to_active()]), scalar_first=True)
    active = Slerp([0.0, 1.0], keys)(u).as_quat(scalar_first=True)
    return active * np.array([1.0, -1.0, -1.0, -1.0])


@settings(deadline=None)
@given(unit_quaternions(), unit_quaternions())
def test_slerp_matches_scipy_as_rotations(p, q):
    u = np.linspace(0, 1, 33)
    ours = slerp(p, q, u)
    assert ours.shape == (33, 4)
    assert np.max(angular_distance(ours, scipy_slerp(p, q, u))) < 1e-9


@settings(deadline=None)
@given(unit_quaternions(), unit_quaternions())
@example(Quaternion(0.0, 0.0, 0.0, 1.0), Quaternion(0.0, 0.0, 1.0, 0.0))  # p·q = 0 exactly
def test_slerp_takes_the_short_way(p, q):
    u = np.linspace(0, 1, 9)
    if p.dot(q) != 0.0:  # at exactly 180° of rotation both ways are equally short
        np.testing.assert_array_equal(slerp(p, q, u), slerp(p, -q, u))
    middle = slerp(p, q, 0.5)
    half = angular_distance(p, q) / 2  # never more than π/2
    assert angular_distance(p, middle) == pytest.approx(half, abs=1e-10)
    assert angular_distance(middle, q) == pytest.approx(half, abs=1e-10)


def test_slerp_half_a_turn_apart_goes_either_way_at_equal_length():
    p, q = Quaternion(0.0, 0.0, 0.0, 1.0), Quaternion(0.0, 0.0, 1.0, 0.0)  # p·q = 0: 180°
    for target in (q, -q):
        path = slerp(p, target, np.linspace(0, 1, 9))
        steps = [angular_distance(Quaternion(*a), Quaternion(*b)) for a, b in pairwise(path)]
        np.testing.assert_allclose(steps, np.pi / 8, atol=1e-12)  # π in 8 equal steps
        assert Quaternion(*path[-1]) == target


@settings(deadline=None)
@given(unit_quaternions(), unit_quaternions())
def test_slerp_is_exact_at_the_ends(p, q):
    assert slerp(p, q, 0.0) == p
    assert slerp(p, q, 1.0) == (q if p.dot(q) >= 0 else -q)
    ends = slerp(p, q, np.array([1.0, 0.5, 0.0]))
    assert Quaternion(*ends[2]) == p and Quaternion(*ends[0]) == slerp(p, q, 1.0)


@settings(deadline=None)
@given(unit_quaternions(), unit_quaternions(), st.floats(-1, 2))
def test_slerp_gives_unit_quaternions(p, q, u):
    assert slerp(p, q, u).norm() == pytest.approx(1.0, abs=1e-15)
    samples = slerp(p, q, np.linspace(-1, 2, 31))
    np.testing.assert_allclose(np.linalg.norm(samples, axis=1), 1.0, atol=1e-15)


@settings(deadline=None)
@given(unit_quaternions(), unit_quaternions())
def test_slerp_turns_at_constant_angular_speed(p, q):
    total = angular_distance(p, q)
    assume(total > 1e-3)
    u = np.linspace(0, 1, 65)
    samples = slerp(p, q, u)
    steps = angular_distance(samples[:-1], samples[1:])
    np.testing.assert_allclose(steps, total / 64, atol=1e-12)
    np.testing.assert_allclose(
        angular_distance(np.tile(p.as_array(), (65, 1)), samples), u * total, atol=1e-12
    )


@pytest.mark.parametrize("gap", [0.0, 1e-300, 1e-15, 1e-12, 1e-9, 1e-7, 1e-6, 2e-6, 1e-4])
@pytest.mark.parametrize("flip", [1.0, -1.0])
def test_slerp_between_nearly_equal_quaternions_is_finite_and_unit(gap, flip):
    p = Quaternion.from_axis_angle([1, 2, 3], 0.8)
    q = (p * Quaternion.from_axis_angle([3, -1, 0.5], gap)) * flip
    u = np.linspace(0, 1, 11)
    samples = slerp(p, q, u)
    assert np.all(np.isfinite(samples))
    np.testing.assert_allclose(np.linalg.norm(samples, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(
        angular_distance(np.tile(p.as_array(), (11, 1)), samples),
        u * angular_distance(p, q),
        atol=1e-15,
    )


def test_slerp_by_hand_a_quarter_turn_halves_to_an_eighth():
    p = Quaternion.identity()
    q = Quaternion.from_axis_angle(Z, math.pi / 2)
    middle = slerp(p, q, 0.5)
    np.testing.assert_allclose(middle.rotate(X), [math.sqrt(0.5), math.sqrt(0.5), 0], atol=1e-15)
    beyond = slerp(p, q, 2.0)  # extrapolation keeps turning
    np.testing.assert_allclose(beyond.rotate(X), -X, atol=1e-15)


def test_slerp_accepts_arrays_and_non_unit_quaternions():
    p = Quaternion.from_axis_angle([1, 0, 1], 0.4)
    q = Quaternion.from_axis_angle([0, 1, 1], 2.0)
    u = np.linspace(0, 1, 7)
    np.testing.assert_allclose(slerp(p.as_array() * 3, q * 0.5, u), slerp(p, q, u), atol=1e-15)
    assert isinstance(slerp(p, q, 0.3), Quaternion)


@pytest.mark.parametrize(
    ("args", "name"),
    [
        ((Quaternion(0, 0, 0, 0), Quaternion.identity(), 0.5), "q1"),
        ((Quaternion.identity(), [1, 0, 0], 0.5), "q2"),
        ((Quaternion.identity(), np.eye(4), 0.5), "q1, q2"),
        ((Quaternion.identity(), Quaternion.identity(), math.nan), "u"),
        ((Quaternion.identity(), Quaternion.identity(), np.zeros((2, 2))), "u"),
    ],
)
def test_slerp_rejects_bad_arguments(args, name):
    with pytest.raises(ValueError, match=f"^{name}: "):
        slerp(*args)


# -- squad ------------------------------------------------------------------------------------


@st.composite
def key_sequences(draw, min_size=3, max_size=6):
    count = draw(st.integers(min_size, max_size))
    keys = [draw(unit_quaternions())]
    for _ in range(count - 1):
        step = Quaternion.from_axis_angle(draw(axes()), draw(st.floats(0.05, 2.0)))
        keys.append(keys[-1] * step * draw(st.sampled_from([1.0, -1.0])))
    return keys


def velocity_jumps(curve, count, h=1e-4):
    """|ω(u⁺) − ω(u⁻)| at each interior key u = 1 … count − 2, where R'(u) Rᵀ(u) = [ω]× and R'
    is a second-order one-sided difference; curve maps an (N,) array to (N, 4) quaternions."""
    keys = np.arange(1, count - 1, dtype=float)
    steps = np.array([-2, -1, 0, 1, 2]) * h
    samples = curve((keys[:, None] + steps).ravel()).reshape(len(keys), 5, 4)
    jumps = []
    for row in samples:
        m = [Quaternion(*q).to_matrix() for q in row]
        right = (-3 * m[2] + 4 * m[3] - m[4]) / (2 * h) @ m[2].T
        left = (3 * m[2] - 4 * m[1] + m[0]) / (2 * h) @ m[2].T
        jumps.append(np.linalg.norm((right - left)[[2, 0, 1], [1, 2, 0]]))
    return jumps


@settings(deadline=None, max_examples=40)
@given(key_sequences())
def test_squad_is_c1_in_the_rotation(keys):
    jumps = velocity_jumps(lambda u: squad(keys, u), len(keys))
    assert max(jumps) < 1e-5


def test_piecewise_slerp_is_not_c1_so_the_c1_check_can_fail():
    keys = [Quaternion.from_axis_angle(axis, 1.0) for axis in (X, Y, Z, X)]

    def piecewise(u):
        i = np.minimum(u.astype(int), len(keys) - 2)
        return np.array(
            [slerp(keys[j], keys[j + 1], t - j).as_array() for j, t in zip(i, u, strict=True)]
        )

    assert min(velocity_jumps(piecewise, len(keys))) > 0.1
    assert max(velocity_jumps(lambda u: squad(keys, u), len(keys))) < 1e-6


@settings(deadline=None, max_examples=40)
@given(key_sequences(min_size=2))
def test_squad_passes_through_the_keys(keys):
    at_keys = squad(keys, np.arange(len(keys), dtype=float))
    for key, q in zip(keys, at_keys, strict=True):
        assert Quaternion(*q) in (key, -key)
    assert squad(keys, 1.0) in (keys[1], -keys[1])


@settings(deadline=None, max_examples=40)
@given(key_sequences(min_size=2))
def test_squad_gives_unit_quaternions_without_sign_jumps(keys):
    samples = squad(keys, np.linspace(0, len(keys) - 1, 200))
    np.testing.assert_allclose(np.linalg.norm(samples, axis=1), 1.0, atol=1e-14)
    assert np.all(np.einsum("ij,ij->i", samples[:-1], samples[1:]) > 0)


def test_squad_of_two_keys_is_slerp():
    p = Quaternion.from_axis_angle([1, 2, 0], 0.3)
    q = Quaternion.from_axis_angle([0, 1, -1], 2.5)
    u = np.linspace(0, 1, 21)
    np.testing.assert_allclose(squad([p, q], u), slerp(p, q, u), atol=1e-15)


def test_squad_matches_the_splines_package_on_interior_segments():
    splines_quaternion = pytest.importorskip("splines.quaternion")
    keys = [Quaternion.from_axis_angle(RNG.normal(size=3), a) for a in (0.3, 1.2, 2.4, 0.7, 1.9)]
    keys = [k * Quaternion.from_axis_angle(X, 0.4 * i) for i, k in enumerate(keys)]
    active = [
        splines_quaternion.UnitQuaternion.from_unit_xyzw(np.roll(k.to_active(), -1)) for k in keys
    ]
    oracle = splines_quaternion.Squad(active)  # closed, so only interior segments agree
    u = np.linspace(1, len(keys) - 2, 41)
    expected = np.array([oracle.evaluate(t).wxyz for t in u]) * np.array([1, -1, -1, -1])
    assert np.max(angular_distance(squad(keys, u), expected)) < 1e-12


def test_squad_controls_are_the_same_in_either_product_order():
    keys = random_unit(6)
    for i in range(1, 6):
        keys[i] *= np.sign(keys[i] @ keys[i - 1])
    controls = _squad_controls(keys)
    inverse = keys * np.array([1, -1, -1, -1])
    for i in range(1, 5):
        tangent = -0.25 * (
            quaternion_log(multiply_rows(keys[i + 1], inverse[i]))
            + quaternion_log(multiply_rows(keys[i - 1], inverse[i]))
        )
        tangent[0] = 0.0
        np.testing.assert_allclose(
            controls[i], multiply_rows(quaternion_exp(tangent), keys[i]), atol=1e-14
        )
    np.testing.assert_array_equal(controls[[0, -1]], keys[[0, -1]])


@pytest.mark.parametrize(
    ("keys", "u", "name"),
    [
        ([Quaternion.identity()], 0.0, "keys"),
        (Quaternion.identity(), 0.0, "keys"),
        ([Quaternion.identity(), [0, 0, 0, 0]], 0.0, r"keys\[1\]"),
        ([Quaternion.identity(), [1, 0, 0]], 0.0, r"keys\[1\]"),
        ([Quaternion.identity()] * 3, 2.5, "u"),
        ([Quaternion.identity()] * 3, -0.1, "u"),
        ([Quaternion.identity()] * 3, math.inf, "u"),
    ],
)
def test_squad_rejects_bad_arguments(keys, u, name):
    with pytest.raises(ValueError, match=f"^{name}: "):
        squad(keys, u)


@pytest.mark.parametrize(
    ("row", "expected"),
    [
        ([9.4e299, -0.34, 0.0, 0.0], [1.0, -0.34 / 9.4e299, 0.0, 0.0]),
        ([1e200, 0.0, 0.0, 1e200], [math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5)]),
        ([1e-200, 0.0, 1e-200, 0.0], [math.sqrt(0.5), 0.0, math.sqrt(0.5), 0.0]),
        ([0.0, 5e-324, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]),
    ],
)
def test_normalising_keeps_the_direction_of_a_huge_or_tiny_quaternion(row, expected):
    """|q|² overflows or underflows for these; each is still a rotation, not zero or NaN."""
    with np.errstate(all="raise"):
        got = normalized_rows(np.array([row, [0.5, 0.5, 0.5, 0.5]]), "q")
    np.testing.assert_allclose(got[0], expected, rtol=1e-15, atol=0.0)
    assert got[1].tolist() == [0.5, 0.5, 0.5, 0.5]  # an ordinary row keeps its bits
    np.testing.assert_allclose(normalized_rows(np.array(row), "q"), expected, rtol=1e-15)


def test_normalising_the_zero_quaternion_still_raises():
    with pytest.raises(ValueError, match="q: the zero quaternion is not a rotation"):
        normalized_rows(np.array([[1.0, 0, 0, 0], [0.0, 0, 0, 0]]), "q")
