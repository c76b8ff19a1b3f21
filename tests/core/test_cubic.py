"""PiecewiseCubic and the basis matrices against the seed's formulas, scipy's PPoly and numeric
differentiation."""

from __future__ import annotations

from math import comb

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.interpolate import PPoly

from core.cubic import (
    BEZIER,
    CATMULL_ROM,
    HERMITE,
    PiecewiseCubic,
    coefficients_from_geometry,
)
from core.curve import Curve

RNG = np.random.default_rng(20240601)


def ppoly(curve: PiecewiseCubic) -> PPoly:
    """The same polynomial as scipy's PPoly (coefficients (4, segments, dim), breakpoints 0..n)."""
    coefficients = np.moveaxis(curve.coefficients, 1, 0)
    return PPoly(coefficients, np.arange(curve.segment_count + 1.0))


def random_cubic(segments: int = 5, dim: int = 3) -> PiecewiseCubic:
    return PiecewiseCubic(RNG.normal(size=(segments, 4, dim)))


def power(u: float) -> np.ndarray:
    return np.array([u**3, u**2, u, 1.0])


# --- basis matrices -------------------------------------------------------------------------


def test_hermite_basis_inverts_the_seeds_constraint_matrix():
    constraints = np.array([[0, 0, 0, 1], [1, 1, 1, 1], [0, 0, 1, 0], [3, 2, 1, 0]], float)
    np.testing.assert_allclose(HERMITE @ constraints, np.eye(4), atol=1e-15)
    np.testing.assert_array_equal(
        HERMITE, [[2, -2, 1, 1], [-3, 3, -2, -1], [0, 0, 1, 0], [1, 0, 0, 0]]
    )


@pytest.mark.parametrize("u", [0.0, 0.2, 0.5, 0.77, 1.0])
def test_hermite_basis_reproduces_the_seeds_blending_functions(u):
    blending = [2 * u**3 - 3 * u**2 + 1, -2 * u**3 + 3 * u**2, u**3 - 2 * u**2 + u, u**3 - u**2]
    np.testing.assert_allclose(power(u) @ HERMITE, blending, atol=1e-15)


@pytest.mark.parametrize("u", [0.0, 0.3, 0.5, 1.0])
def test_catmull_rom_basis_reproduces_the_seeds_blending_functions(u):
    blending = [
        -0.5 * u**3 + u**2 - 0.5 * u,
        1.5 * u**3 - 2.5 * u**2 + 1,
        -1.5 * u**3 + 2 * u**2 + 0.5 * u,
        0.5 * u**3 - 0.5 * u**2,
    ]
    np.testing.assert_allclose(power(u) @ CATMULL_ROM, blending, atol=1e-15)


@pytest.mark.parametrize("u", [0.0, 0.1, 0.5, 0.9, 1.0])
def test_bezier_basis_reproduces_the_bernstein_polynomials(u):
    bernstein = [comb(3, k) * u**k * (1 - u) ** (3 - k) for k in range(4)]
    np.testing.assert_allclose(power(u) @ BEZIER, bernstein, atol=1e-15)


def test_basis_matrices_are_read_only():
    for matrix in (HERMITE, CATMULL_ROM, BEZIER):
        with pytest.raises(ValueError):
            matrix[0, 0] = 5.0


def test_coefficients_from_geometry_is_the_matrix_product_per_segment():
    geometry = RNG.normal(size=(6, 4, 2))
    coefficients = coefficients_from_geometry(HERMITE, geometry)
    assert coefficients.shape == (6, 4, 2)
    for segment in range(6):
        np.testing.assert_allclose(coefficients[segment], HERMITE @ geometry[segment])


def test_from_geometry_evaluates_the_seeds_hermite_segment():
    p0, p1, d0, d1 = np.array([[0.0, 0, 0], [3, 1, 0], [1, 2, 0], [0, -1, 4]])
    curve = PiecewiseCubic.from_geometry(HERMITE, [[p0, p1, d0, d1]])
    for u in (0.0, 0.25, 0.6, 1.0):
        expected = (
            p0 * (2 * u**3 - 3 * u**2 + 1)
            + p1 * (-2 * u**3 + 3 * u**2)
            + d0 * (u**3 - 2 * u**2 + u)
            + d1 * (u**3 - u**2)
        )
        np.testing.assert_allclose(curve.evaluate(u), expected, atol=1e-14)
    np.testing.assert_allclose(curve.evaluate([0.0, 1.0], 1), [d0, d1], atol=1e-14)


@pytest.mark.parametrize(
    ("basis", "geometry", "argument"),
    [
        (np.eye(3), np.zeros((2, 4, 3)), "basis"),
        (HERMITE, np.zeros((4, 3)), "geometry"),
        (HERMITE, np.zeros((2, 3, 3)), "geometry"),
        (HERMITE, np.zeros((0, 4, 3)), "geometry"),
    ],
)
def test_coefficients_from_geometry_rejects_bad_shapes(basis, geometry, argument):
    with pytest.raises(ValueError, match=argument):
        coefficients_from_geometry(basis, geometry)


# --- PiecewiseCubic: construction -----------------------------------------------------------


def test_coefficients_are_a_read_only_copy():
    source = RNG.normal(size=(3, 4, 2))
    curve = PiecewiseCubic(source)
    source[:] = 0.0
    assert np.any(curve.coefficients != 0.0)
    with pytest.raises(ValueError):
        curve.coefficients[0, 0, 0] = 1.0


def test_properties_describe_segments_dimension_and_domain():
    curve = random_cubic(segments=7, dim=2)
    assert (curve.segment_count, curve.dim, curve.domain) == (7, 2, (0.0, 7.0))
    assert isinstance(curve.domain[1], float)
    assert isinstance(curve, Curve)


@pytest.mark.parametrize(
    "coefficients",
    [np.zeros((4, 3)), np.zeros((2, 3, 3)), np.zeros((0, 4, 3)), np.zeros((2, 4, 0))],
)
def test_bad_coefficient_shapes_are_rejected(coefficients):
    with pytest.raises(ValueError, match="coefficients"):
        PiecewiseCubic(coefficients)


def test_non_finite_coefficients_are_rejected_naming_the_segment():
    coefficients = np.zeros((3, 4, 2))
    coefficients[2, 1, 0] = np.nan
    with pytest.raises(ValueError, match=r"coefficients\[2\]"):
        PiecewiseCubic(coefficients)


# --- PiecewiseCubic: evaluation -------------------------------------------------------------


def test_evaluation_is_the_segments_polynomial_at_the_local_parameter():
    curve = random_cubic(segments=4, dim=3)
    for u in (0.0, 0.3, 1.5, 2.999, 3.25):
        segment = int(u)
        expected = power(u - segment) @ curve.coefficients[segment]
        np.testing.assert_allclose(curve.evaluate(u), expected, atol=1e-14)


def test_a_joint_belongs_to_the_segment_it_starts():
    coefficients = np.zeros((3, 4, 2))
    coefficients[:, 3] = [[0.0, 0.0], [10.0, 10.0], [20.0, 20.0]]  # constant segments, jumps
    curve = PiecewiseCubic(coefficients)
    np.testing.assert_array_equal(curve.evaluate([1.0, 2.0]), [[10.0, 10.0], [20.0, 20.0]])


def test_the_domain_end_belongs_to_the_last_segment_at_local_one():
    curve = random_cubic(segments=3, dim=2)
    np.testing.assert_allclose(curve.evaluate(3.0), curve.coefficients[-1].sum(axis=0))
    segment, local = curve.segment_and_local(3.0)
    assert (int(segment), float(local)) == (2, 1.0)


def test_outside_the_domain_the_end_polynomials_are_extrapolated():
    curve = random_cubic(segments=3, dim=3)
    np.testing.assert_allclose(curve.evaluate(-0.5), power(-0.5) @ curve.coefficients[0])
    np.testing.assert_allclose(curve.evaluate(4.25), power(2.25) @ curve.coefficients[-1])


def test_evaluation_matches_scipy_ppoly_in_and_out_of_the_domain():
    curve = random_cubic(segments=9, dim=3)
    u = np.concatenate([RNG.uniform(-2.0, 11.0, 500), np.arange(10.0)])
    reference = ppoly(curve)
    for n in range(4):
        np.testing.assert_allclose(curve.evaluate(u, n), reference(u, n), rtol=1e-12, atol=1e-10)


def test_queries_larger_than_one_block_match_ppoly():
    curve = random_cubic(segments=50, dim=2)
    u = RNG.uniform(0.0, 50.0, 20_011)  # two full blocks and a partial one
    np.testing.assert_allclose(curve.evaluate(u), ppoly(curve)(u), rtol=1e-12, atol=1e-12)


def test_scalar_and_array_parameters_give_matching_shapes():
    curve = random_cubic(segments=3, dim=2)
    assert curve.evaluate(1.2).shape == (2,)
    assert curve.evaluate(np.float64(1.2), 2).shape == (2,)
    assert curve.evaluate([0.5, 1.5, 2.5]).shape == (3, 2)
    assert curve.evaluate(np.array([])).shape == (0, 2)
    np.testing.assert_array_equal(curve.evaluate(1.2), curve.evaluate([1.2])[0])


def test_one_dimensional_values_are_supported():
    curve = PiecewiseCubic([[[1.0], [0.0], [0.0], [0.0]]])
    np.testing.assert_allclose(curve.evaluate([0.5, 1.0]), [[0.125], [1.0]])


def test_derivatives_match_finite_differences():
    curve = random_cubic(segments=4, dim=3)
    u = np.array([0.3, 1.4, 2.5, 3.6])
    h = 1e-5
    for n in range(1, 4):
        numeric = (curve.evaluate(u + h, n - 1) - curve.evaluate(u - h, n - 1)) / (2 * h)
        np.testing.assert_allclose(curve.evaluate(u, n), numeric, rtol=1e-6, atol=1e-6)


def test_derivatives_above_the_third_are_zero():
    curve = random_cubic(segments=2, dim=3)
    np.testing.assert_array_equal(curve.evaluate([0.1, 1.9], 4), np.zeros((2, 3)))
    np.testing.assert_array_equal(curve.evaluate(0.5, 7), np.zeros(3))


@pytest.mark.parametrize("n", [-1, 1.5, "1"])
def test_bad_derivative_orders_are_rejected(n):
    with pytest.raises(ValueError, match="n:"):
        random_cubic().evaluate(0.5, n)


@pytest.mark.parametrize("u", [np.nan, [0.5, np.inf], [[0.5]]])
def test_bad_parameters_are_rejected(u):
    with pytest.raises(ValueError, match="u:"):
        random_cubic().evaluate(u)


def test_derivative_is_a_cubic_shaped_piecewise_of_the_derivative():
    curve = random_cubic(segments=5, dim=2)
    derivative = curve.derivative()
    assert derivative.coefficients.shape == curve.coefficients.shape
    np.testing.assert_array_equal(derivative.coefficients[:, 0], 0.0)
    u = RNG.uniform(0.0, 5.0, 50)
    for n in range(3):
        np.testing.assert_allclose(derivative.evaluate(u, n), curve.evaluate(u, n + 1), atol=1e-12)


def test_points_at_joints_are_the_curve_at_integer_parameters():
    curve = random_cubic(segments=4, dim=3)
    np.testing.assert_allclose(curve.points_at_joints(), curve.evaluate(np.arange(5.0)))


def test_segment_and_local_split_the_parameter():
    curve = random_cubic(segments=4)
    segment, local = curve.segment_and_local([-0.5, 0.0, 1.25, 3.0, 4.0, 5.5])
    np.testing.assert_array_equal(segment, [0, 0, 1, 3, 3, 3])
    np.testing.assert_allclose(local, [-0.5, 0.0, 0.25, 0.0, 1.0, 2.5])
    assert segment.dtype == np.intp
    scalar_segment, scalar_local = curve.segment_and_local(2.5)
    assert scalar_segment.shape == () and scalar_local.shape == ()


@settings(deadline=None, max_examples=50)
@given(
    coefficients=hnp.arrays(
        np.float64,
        st.tuples(st.integers(1, 6), st.just(4), st.sampled_from([2, 3])),
        elements=st.floats(-10.0, 10.0),
    ),
    fractions=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20),
    n=st.integers(0, 3),
)
def test_evaluation_agrees_with_ppoly_for_any_coefficients(coefficients, fractions, n):
    curve = PiecewiseCubic(coefficients)
    u = np.array(fractions) * curve.segment_count
    np.testing.assert_allclose(curve.evaluate(u, n), ppoly(curve)(u, n), rtol=1e-12, atol=1e-9)


@settings(max_examples=80, deadline=None)
@given(
    st.integers(min_value=1, max_value=12),
    st.integers(min_value=1, max_value=3),
    st.integers(min_value=0, max_value=2**32 - 1),
)
def test_one_parameter_is_evaluated_to_the_bits_of_a_batch(segments, dim, seed):
    rng = np.random.default_rng(seed)
    curve = PiecewiseCubic(rng.normal(size=(segments, 4, dim)) * 10.0 ** rng.uniform(-3, 3))
    u = np.concatenate(
        [rng.uniform(-1.0, segments + 1.0, 20), np.arange(segments + 1.0), [-0.0, segments - 1e-15]]
    )
    for order in range(5):
        batch = curve.evaluate(u, order)
        for i, value in enumerate(u):
            one = curve.evaluate(float(value), order)
            single = curve.evaluate(np.array([value]), order)
            assert one.shape == (dim,) and single.shape == (1, dim)
            np.testing.assert_array_equal(one, batch[i])
            np.testing.assert_array_equal(single[0], batch[i])
