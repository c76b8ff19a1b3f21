from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from core.bezier import Bezier, join_c1
from core.cubic import PiecewiseCubic
from core.curve import Curve

RNG = np.random.default_rng(20240611)

M_BEZ = np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 0, 0], [1, 0, 0, 0]], dtype=float)


def reference_de_casteljau(points, u):
    """Plain scalar de Casteljau, one point at a time."""
    level = [list(map(float, p)) for p in points]
    while len(level) > 1:
        level = [
            [(1 - u) * a + u * b for a, b in zip(p, q, strict=True)]
            for p, q in itertools.pairwise(level)
        ]
    return np.array(level[0])


def bernstein(points, u):
    """The seed's formula: sum of p_k · C(n, k) u^k (1 − u)^(n − k)."""
    n = len(points) - 1
    return sum(
        math.comb(n, k) * u**k * (1 - u) ** (n - k) * np.asarray(p) for k, p in enumerate(points)
    )


def control_points(min_count=2, max_count=7):
    return st.tuples(st.integers(min_count, max_count), st.sampled_from([2, 3])).flatmap(
        lambda shape: hnp.arrays(
            np.float64, shape, elements=st.floats(-10, 10, allow_nan=False, width=64)
        )
    )


def random_points(count, dim=3):
    return RNG.uniform(-5, 5, size=(count, dim))


@pytest.mark.parametrize("count", [2, 3, 4, 5, 8, 12])
def test_evaluate_matches_a_scalar_de_casteljau(count):
    points = random_points(count)
    curve = Bezier(points)
    u = np.linspace(0, 1, 17)
    expected = np.array([reference_de_casteljau(points, t) for t in u])
    np.testing.assert_allclose(curve.evaluate(u), expected, atol=1e-12)


@settings(deadline=None)
@given(points=control_points(), u=st.floats(0, 1))
def test_evaluate_matches_the_bernstein_formula(points, u):
    np.testing.assert_allclose(Bezier(points).evaluate(u), bernstein(points, u), atol=1e-10)


def test_cubic_matches_the_basis_matrix_form():
    points = random_points(4)
    u = np.linspace(0, 1, 11)
    powers = np.stack([u**3, u**2, u, np.ones_like(u)], axis=1)
    np.testing.assert_allclose(Bezier(points).evaluate(u), powers @ M_BEZ @ points, atol=1e-12)


def test_high_degree_matches_exact_rational_arithmetic():
    points = random_points(26, dim=2)
    exact_points = [[Fraction(x) for x in p] for p in points]
    n = len(points) - 1
    curve = Bezier(points)
    for t in (0.1, 0.37, 0.5, 0.93):
        u = Fraction(t)
        exact = [
            sum(
                math.comb(n, k) * u**k * (1 - u) ** (n - k) * p[i]
                for k, p in enumerate(exact_points)
            )
            for i in range(2)
        ]
        np.testing.assert_allclose(curve.evaluate(t), [float(x) for x in exact], atol=1e-13)


@settings(deadline=None)
@given(points=control_points())
def test_curve_starts_and_ends_at_the_end_control_points(points):
    curve = Bezier(points)
    n = curve.degree
    np.testing.assert_array_equal(curve.evaluate(0.0), points[0])
    np.testing.assert_array_equal(curve.evaluate(1.0), points[-1])
    np.testing.assert_allclose(curve.evaluate(0.0, 1), n * (points[1] - points[0]), atol=1e-12)
    np.testing.assert_allclose(curve.evaluate(1.0, 1), n * (points[-1] - points[-2]), atol=1e-12)


@pytest.mark.parametrize("count", [2, 3, 4, 6])
def test_derivatives_match_finite_differences(count):
    curve = Bezier(random_points(count))
    u = np.linspace(0.05, 0.95, 13)
    h = 1e-5
    for n in (1, 2, 3):
        numeric = (curve.evaluate(u + h, n - 1) - curve.evaluate(u - h, n - 1)) / (2 * h)
        size = max(1.0, float(np.abs(numeric).max()))
        np.testing.assert_allclose(curve.evaluate(u, n), numeric, atol=1e-7 * size)


def test_derivatives_above_the_degree_are_zero():
    curve = Bezier(random_points(4))
    assert np.all(curve.evaluate(np.linspace(0, 1, 5), 3) != 0)
    np.testing.assert_array_equal(curve.evaluate(np.linspace(0, 1, 5), 4), np.zeros((5, 3)))
    np.testing.assert_array_equal(curve.evaluate(0.3, 7), np.zeros(3))


def test_derivative_is_the_hodograph_curve():
    curve = Bezier(random_points(5, dim=2))
    hodograph = curve.derivative()
    u = np.linspace(0, 1, 9)
    assert hodograph.degree == 3
    np.testing.assert_allclose(hodograph.evaluate(u), curve.evaluate(u, 1), atol=1e-12)
    np.testing.assert_allclose(hodograph.evaluate(u, 1), curve.evaluate(u, 2), atol=1e-11)


def test_derivative_of_a_line_is_a_constant_curve():
    line = Bezier([[0.0, 1.0], [2.0, 5.0]])
    speed = line.derivative()
    np.testing.assert_array_equal(speed.evaluate(np.array([0.0, 0.4, 1.0])), [[2.0, 4.0]] * 3)


def test_evaluate_extrapolates_the_polynomial_outside_the_unit_interval():
    points = random_points(5)
    curve = Bezier(points)
    for u in (-0.5, 1.25, 2.0):
        np.testing.assert_allclose(curve.evaluate(u), bernstein(points, u), rtol=1e-10, atol=1e-10)


def test_shapes_follow_the_argument():
    curve = Bezier(random_points(4, dim=2))
    assert curve.evaluate(0.5).shape == (2,)
    assert curve.evaluate(np.array([0.5])).shape == (1, 2)
    assert curve.evaluate(np.linspace(0, 1, 7), 2).shape == (7, 2)
    assert curve.evaluate(np.zeros(0)).shape == (0, 2)


def test_evaluation_in_blocks_agrees_with_single_samples():
    curve = Bezier(random_points(6))
    u = RNG.uniform(0, 1, size=20_000)
    many = curve.evaluate(u)
    for i in (0, 8191, 8192, 8193, 19_999):
        np.testing.assert_array_equal(many[i], curve.evaluate(u[i]))


def test_properties_describe_the_curve():
    curve = Bezier(random_points(5, dim=2))
    assert (curve.degree, curve.dim, curve.domain) == (4, 2, (0.0, 1.0))
    assert isinstance(curve, Curve)


def test_curve_is_immutable():
    points = random_points(4)
    curve = Bezier(points)
    points[0] = 99.0
    assert not np.any(curve.control_points == 99.0)
    with pytest.raises(ValueError):
        curve.control_points[0, 0] = 1.0
    with pytest.raises(AttributeError):
        curve.extra = 1  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    ("points", "message"),
    [
        ([[0.0, 0.0]], "control_points"),
        ([[0.0, 0.0, 0.0, 0.0]] * 3, "control_points"),
        ([[0.0, 0.0], [np.nan, 1.0]], "control_points"),
        ([0.0, 1.0], "control_points"),
    ],
)
def test_bad_control_points_are_rejected(points, message):
    with pytest.raises(ValueError, match=message):
        Bezier(points)


@pytest.mark.parametrize("n", [-1, 1.5, True, "1"])
def test_bad_derivative_orders_are_rejected(n):
    with pytest.raises(ValueError, match="n:"):
        Bezier(random_points(3)).evaluate(0.5, n)


def test_bad_parameters_are_rejected():
    curve = Bezier(random_points(3))
    with pytest.raises(ValueError, match="u:"):
        curve.evaluate(np.array([0.1, np.inf]))
    with pytest.raises(ValueError, match="u:"):
        curve.evaluate(np.zeros((2, 2)))


@settings(deadline=None)
@given(points=control_points(), u=st.floats(0, 1), s=st.floats(0, 1))
def test_split_halves_reproduce_the_original(points, u, s):
    curve = Bezier(points)
    left, right = curve.split(u)
    assert left.degree == right.degree == curve.degree
    np.testing.assert_allclose(left.evaluate(s), curve.evaluate(s * u), atol=1e-9)
    np.testing.assert_allclose(right.evaluate(s), curve.evaluate(u + s * (1 - u)), atol=1e-9)


def test_split_halves_meet_at_the_split_point():
    curve = Bezier(random_points(5))
    left, right = curve.split(0.3)
    np.testing.assert_array_equal(left.control_points[-1], right.control_points[0])
    np.testing.assert_allclose(left.control_points[-1], curve.evaluate(0.3), atol=1e-12)
    np.testing.assert_array_equal(left.control_points[0], curve.control_points[0])
    np.testing.assert_array_equal(right.control_points[-1], curve.control_points[-1])


@pytest.mark.parametrize("u", [-0.1, 1.5, np.nan, [0.2, 0.3]])
def test_split_outside_the_unit_interval_is_rejected(u):
    with pytest.raises(ValueError, match="u:"):
        Bezier(random_points(3)).split(u)


@settings(deadline=None)
@given(points=control_points(), u=st.floats(0, 1))
def test_elevation_keeps_the_curve(points, u):
    curve = Bezier(points)
    higher = curve.elevate()
    assert higher.degree == curve.degree + 1
    np.testing.assert_allclose(higher.evaluate(u), curve.evaluate(u), atol=1e-10)
    np.testing.assert_allclose(higher.evaluate(u, 1), curve.evaluate(u, 1), atol=1e-8)


def test_elevating_a_line_puts_the_middle_point_halfway():
    line = Bezier([[0.0, 0.0], [4.0, 2.0]])
    np.testing.assert_array_equal(line.elevate().control_points, [[0, 0], [2, 1], [4, 2]])


@pytest.mark.parametrize(("first_count", "second_count"), [(3, 5), (5, 3), (4, 4), (2, 6), (6, 2)])
def test_join_c1_matches_position_and_velocity_at_the_join(first_count, second_count):
    first = Bezier(random_points(first_count))
    second = first.join_c1(random_points(second_count))
    np.testing.assert_array_equal(second.evaluate(0.0), first.evaluate(1.0))
    np.testing.assert_allclose(second.evaluate(0.0, 1), first.evaluate(1.0, 1), atol=1e-12)


def test_join_c1_uses_degrees_not_point_counts():
    # Quadratic then quartic: the lecture's ratio of point counts (3/5) would give a kink in speed.
    first = Bezier([[0.0, 0.0], [1.0, 0.0], [2.0, 1.0]])
    second = join_c1(first, [[9.0, 9.0]] * 3 + [[5.0, 0.0], [6.0, 2.0]])
    np.testing.assert_allclose(second.control_points[1], [2.0 + 0.5, 1.0 + 0.5])
    np.testing.assert_allclose(second.evaluate(0.0, 1), [2.0, 2.0])


def test_join_c1_keeps_the_rest_of_the_next_curve():
    first = Bezier(random_points(4))
    original = random_points(5)
    following = Bezier(original)
    joined = first.join_c1(following)
    np.testing.assert_array_equal(joined.control_points[2:], original[2:])
    assert joined.degree == following.degree
    np.testing.assert_array_equal(following.control_points, original)


def test_join_c1_rejects_a_different_dimension():
    with pytest.raises(ValueError, match="next_curve"):
        Bezier(random_points(3, dim=2)).join_c1(random_points(3, dim=3))


@pytest.mark.parametrize("count", [2, 3, 4])
def test_low_degree_curves_convert_to_an_identical_piecewise_cubic(count):
    curve = Bezier(random_points(count))
    cubic = curve.to_piecewise_cubic()
    assert isinstance(cubic, PiecewiseCubic)
    assert cubic.segment_count == 1
    u = np.linspace(0, 1, 9)
    for n in (0, 1, 2):
        np.testing.assert_allclose(cubic.evaluate(u, n), curve.evaluate(u, n), atol=1e-11)


def test_quartic_does_not_convert_to_a_cubic():
    with pytest.raises(ValueError, match="degree"):
        Bezier(random_points(5)).to_piecewise_cubic()
