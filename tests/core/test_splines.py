"""Path constructors against scipy's CubicSpline, the splines package and the seed's formulas."""

from __future__ import annotations

from math import comb

import numpy as np
import pytest
import splines as splines_package
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.interpolate import CubicSpline

import core.bezier
from core.cubic import PiecewiseCubic
from core.splines import Bezier, bezier_chain, catmull_rom, hermite, linear, natural_cubic

RNG = np.random.default_rng(7)


def point_sets(min_count: int = 2, max_count: int = 8) -> st.SearchStrategy[np.ndarray]:
    """Well-conditioned point sets: coordinates in [-10, 10], dim 2 or 3."""
    return hnp.arrays(
        np.float64,
        st.tuples(st.integers(min_count, max_count), st.sampled_from([2, 3])),
        elements=st.floats(-10.0, 10.0),
    )


def spread_point_sets(min_count: int = 2, max_count: int = 8) -> st.SearchStrategy[np.ndarray]:
    """Point sets whose consecutive points are at least ~0.1 apart (for knot-based splines)."""
    steps = hnp.arrays(
        np.float64,
        st.tuples(st.integers(min_count - 1, max_count - 1), st.sampled_from([2, 3])),
        elements=st.floats(-5.0, 5.0),
    ).filter(lambda d: bool(np.all(np.linalg.norm(d, axis=1) > 0.1)))
    return steps.map(lambda d: np.vstack([np.zeros((1, d.shape[1])), np.cumsum(d, axis=0)]))


def joint_jumps(curve: PiecewiseCubic, n: int) -> np.ndarray:
    """Largest jump of the n-th derivative at each interior joint (end of i vs start of i + 1)."""
    joints = np.arange(1, curve.segment_count, dtype=float)
    right = curve.evaluate(joints, n)
    left = np.array([_local(curve, i - 1, 1.0, n) for i in joints.astype(int)])
    return np.abs(left - right).max(axis=1) if len(joints) else np.zeros(0)


def _local(curve: PiecewiseCubic, segment: int, u: float, n: int) -> np.ndarray:
    a, b, c, d = curve.coefficients[segment]
    rows = [
        a * u**3 + b * u**2 + c * u + d,
        3 * a * u**2 + 2 * b * u + c,
        6 * a * u + 2 * b,
        6 * a,
    ]
    return rows[n]


# --- input validation -----------------------------------------------------------------------


@pytest.mark.parametrize("build", [linear, natural_cubic, catmull_rom, bezier_chain])
@pytest.mark.parametrize(
    "points",
    [[[0.0, 1.0]], [0.0, 1.0, 2.0, 3.0], np.zeros((4, 4)), [[0, 0], [1, np.nan], [2, 0], [3, 0]]],
)
def test_bad_points_are_rejected(build, points):
    with pytest.raises(ValueError, match="points"):
        build(points)


@pytest.mark.parametrize("build", [linear, natural_cubic, catmull_rom])
def test_k_points_give_k_minus_one_unit_segments(build):
    curve = build(RNG.normal(size=(6, 3)))
    assert (curve.segment_count, curve.dim, curve.domain) == (5, 3, (0.0, 5.0))


@pytest.mark.parametrize("build", [linear, natural_cubic, catmull_rom])
@pytest.mark.parametrize("dim", [2, 3])
def test_interpolating_paths_pass_through_every_point(build, dim):
    points = RNG.normal(size=(7, dim))
    np.testing.assert_allclose(build(points).evaluate(np.arange(7.0)), points, atol=1e-13)


# --- linear ---------------------------------------------------------------------------------


def test_linear_segments_are_straight_at_constant_speed():
    curve = linear([[0.0, 0.0], [2.0, 0.0], [2.0, 4.0]])
    np.testing.assert_array_equal(curve.coefficients[:, :2], 0.0)
    np.testing.assert_allclose(curve.evaluate([0.5, 1.25]), [[1.0, 0.0], [2.0, 1.0]])
    np.testing.assert_allclose(curve.evaluate([0.5, 1.5], 1), [[2.0, 0.0], [0.0, 4.0]])


# --- natural cubic --------------------------------------------------------------------------


@pytest.mark.parametrize(("count", "dim"), [(2, 2), (3, 3), (4, 2), (10, 3), (40, 3)])
def test_natural_cubic_matches_scipy_cubic_spline(count, dim):
    points = RNG.uniform(-10.0, 10.0, size=(count, dim))
    curve = natural_cubic(points)
    reference = CubicSpline(np.arange(count), points, bc_type="natural")
    u = np.concatenate([RNG.uniform(0.0, count - 1, 200), np.arange(count, dtype=float)])
    for n in range(4):
        np.testing.assert_allclose(curve.evaluate(u, n), reference(u, n), rtol=0, atol=1e-12)


def test_natural_cubic_through_two_points_is_a_straight_line():
    curve = natural_cubic([[1.0, 2.0, 3.0], [4.0, 0.0, 3.0]])
    np.testing.assert_allclose(curve.coefficients[0, :2], 0.0, atol=1e-15)
    np.testing.assert_allclose(curve.evaluate(0.5), [2.5, 1.0, 3.0])


def test_natural_cubic_is_c2_with_zero_curvature_at_the_ends():
    curve = natural_cubic(RNG.normal(size=(9, 3)))
    for n in range(3):
        assert joint_jumps(curve, n).max() < 1e-12
    np.testing.assert_allclose(curve.evaluate([0.0, 8.0], 2), 0.0, atol=1e-12)


@settings(deadline=None)
@given(points=point_sets(min_count=2, max_count=12))
def test_natural_cubic_agrees_with_scipy_for_random_points(points):
    count = points.shape[0]
    curve = natural_cubic(points)
    reference = CubicSpline(np.arange(count), points, bc_type="natural")
    u = np.linspace(0.0, count - 1, 4 * count)
    for n in range(4):
        np.testing.assert_allclose(curve.evaluate(u, n), reference(u, n), rtol=0, atol=1e-10)


# --- Hermite --------------------------------------------------------------------------------


def test_hermite_segment_follows_the_seeds_blending_functions():
    points = np.array([[0.0, 0.0], [2.0, 1.0], [3.0, -1.0]])
    tangents = np.array([[1.0, 1.0], [0.5, -2.0], [0.0, 1.0]])
    curve = hermite(points, tangents)
    for segment in range(2):
        p0, p1 = points[segment], points[segment + 1]
        d0, d1 = tangents[segment], tangents[segment + 1]
        for u in (0.1, 0.5, 0.8):
            expected = (
                p0 * (2 * u**3 - 3 * u**2 + 1)
                + p1 * (-2 * u**3 + 3 * u**2)
                + d0 * (u**3 - 2 * u**2 + u)
                + d1 * (u**3 - u**2)
            )
            np.testing.assert_allclose(curve.evaluate(segment + u), expected, atol=1e-14)


def test_hermite_rejects_tangents_of_another_shape():
    with pytest.raises(ValueError, match="tangents"):
        hermite(np.zeros((3, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="tangents"):
        hermite(np.zeros((3, 3)), np.zeros((3, 2)))


@settings(deadline=None)
@given(data=st.data(), points=point_sets())
def test_hermite_passes_through_points_with_the_given_tangents(data, points):
    tangents = data.draw(
        hnp.arrays(np.float64, points.shape, elements=st.floats(-10.0, 10.0)), label="tangents"
    )
    curve = hermite(points, tangents)
    joints = np.arange(points.shape[0], dtype=float)
    np.testing.assert_allclose(curve.evaluate(joints), points, atol=1e-12)
    np.testing.assert_allclose(curve.evaluate(joints, 1), tangents, atol=1e-12)
    assert joint_jumps(curve, 1).max(initial=0.0) < 1e-11


# --- Catmull-Rom ----------------------------------------------------------------------------


def seed_catmull_rom(p_prev, p0, p1, p_next, u):
    """The seed's Catmull-Rom blending formula, evaluated by hand."""
    return (
        p_prev * (-0.5 * u**3 + u**2 - 0.5 * u)
        + p0 * (1.5 * u**3 - 2.5 * u**2 + 1)
        + p1 * (-1.5 * u**3 + 2 * u**2 + 0.5 * u)
        + p_next * (0.5 * u**3 - 0.5 * u**2)
    )


def test_uniform_catmull_rom_follows_the_seeds_formula_with_reflected_ends():
    points = RNG.normal(size=(5, 3))
    padded = np.vstack([2 * points[0] - points[1], points, 2 * points[-1] - points[-2]])
    curve = catmull_rom(points)
    for segment in range(4):
        for u in (0.0, 0.2, 0.5, 0.9, 1.0):
            expected = seed_catmull_rom(*padded[segment : segment + 4], u)
            np.testing.assert_allclose(curve.evaluate(segment + u), expected, atol=1e-13)


def test_uniform_catmull_rom_tangents_are_half_the_neighbour_chord():
    points = RNG.normal(size=(6, 2))
    tangents = catmull_rom(points).evaluate(np.arange(6.0), 1)
    np.testing.assert_allclose(tangents[1:-1], 0.5 * (points[2:] - points[:-2]), atol=1e-13)


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
def test_catmull_rom_end_tangents_point_along_the_end_chords(alpha):
    points = RNG.normal(size=(5, 3))
    curve = catmull_rom(points, alpha)
    np.testing.assert_allclose(curve.evaluate(0.0, 1), points[1] - points[0], atol=1e-13)
    np.testing.assert_allclose(curve.evaluate(4.0, 1), points[-1] - points[-2], atol=1e-13)


@pytest.mark.parametrize("alpha", [0.0, 0.5])
def test_catmull_rom_through_two_points_is_a_straight_line(alpha):
    curve = catmull_rom([[0.0, 1.0], [3.0, 5.0]], alpha)
    np.testing.assert_allclose(curve.coefficients[0, :2], 0.0, atol=1e-15)
    np.testing.assert_allclose(curve.evaluate(0.5), [1.5, 3.0])


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("alpha", [0.5, 1.0, 0.25])
def test_knot_catmull_rom_matches_the_splines_package_on_interior_segments(alpha, dim):
    points = RNG.normal(size=(8, dim))
    curve = catmull_rom(points, alpha)
    reference = splines_package.CatmullRom(points, alpha=alpha)
    grid = np.asarray(reference.grid, dtype=float)
    for segment in range(1, 6):  # the package's ends follow another rule
        interval = grid[segment + 1] - grid[segment]
        for local in (0.0, 0.3, 0.7, 0.95):  # 1.0 is the next segment's start
            t = grid[segment] + local * interval
            u = segment + local
            np.testing.assert_allclose(curve.evaluate(u), reference.evaluate(t), atol=1e-12)
            np.testing.assert_allclose(
                curve.evaluate(u, 1), reference.evaluate(t, 1) * interval, atol=1e-12
            )


def test_centripetal_catmull_rom_does_not_loop_where_uniform_does():
    points = [[0.0, 0.0], [1.0, 1.0], [1.1, 1.0], [2.0, 0.0]]
    u = np.linspace(1.0, 2.0, 501)  # the short middle segment
    assert catmull_rom(points, 0.0).evaluate(u, 1)[:, 0].min() < -0.1  # backtracks: a loop
    assert catmull_rom(points, 0.5).evaluate(u, 1)[:, 0].min() > 0.05


def test_centripetal_catmull_rom_joints_are_g1():
    points = RNG.normal(size=(7, 3))
    curve = catmull_rom(points, 0.5)
    for joint in range(1, 6):
        incoming = _local(curve, joint - 1, 1.0, 1)
        outgoing = curve.evaluate(float(joint), 1)
        np.testing.assert_allclose(np.cross(incoming, outgoing), 0.0, atol=1e-12)
        assert incoming @ outgoing > 0.0


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
def test_coincident_points_give_a_finite_interpolating_curve(alpha):
    points = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 1.0], [2.0, 1.0]])
    curve = catmull_rom(points, alpha)
    u = np.linspace(0.0, 4.0, 81)
    for n in range(4):
        assert np.all(np.isfinite(curve.evaluate(u, n)))
    np.testing.assert_allclose(curve.evaluate(np.arange(5.0)), points, atol=1e-12)
    if alpha > 0.0:  # knot-based: the segment between the coincident points stands still
        stationary = curve.evaluate(np.linspace(1.0, 2.0, 11))
        np.testing.assert_allclose(stationary, np.repeat(points[1:2], 11, axis=0), atol=1e-9)


@pytest.mark.parametrize("alpha", [0.0, 0.5])
def test_all_coincident_points_give_that_point(alpha):
    curve = catmull_rom(np.ones((4, 3)), alpha)
    np.testing.assert_allclose(curve.evaluate(np.linspace(0.0, 3.0, 7)), np.ones((7, 3)))


@pytest.mark.parametrize("alpha", [-0.1, 1.5, float("nan"), "0.5", None, True])
def test_catmull_rom_rejects_alpha_outside_zero_to_one(alpha):
    with pytest.raises(ValueError, match="alpha"):
        catmull_rom(np.zeros((3, 2)) + np.arange(3)[:, None], alpha)


@settings(deadline=None)
@given(points=point_sets(min_count=2, max_count=10))
def test_uniform_catmull_rom_interpolates_and_is_c1(points):
    curve = catmull_rom(points)
    np.testing.assert_allclose(
        curve.evaluate(np.arange(points.shape[0], dtype=float)), points, atol=1e-12
    )
    assert joint_jumps(curve, 0).max(initial=0.0) < 1e-12
    assert joint_jumps(curve, 1).max(initial=0.0) < 1e-12


@settings(deadline=None)
@given(points=spread_point_sets(min_count=2, max_count=10))
def test_centripetal_catmull_rom_interpolates_and_keeps_tangent_directions(points):
    curve = catmull_rom(points, 0.5)
    np.testing.assert_allclose(
        curve.evaluate(np.arange(points.shape[0], dtype=float)), points, atol=1e-11
    )
    for joint in range(1, curve.segment_count):
        incoming = _local(curve, joint - 1, 1.0, 1)
        outgoing = curve.evaluate(float(joint), 1)
        scale = np.linalg.norm(incoming) * np.linalg.norm(outgoing)
        assert incoming @ outgoing >= (1.0 - 1e-9) * scale - 1e-12  # a tangent may vanish


# --- Bézier chain ---------------------------------------------------------------------------


def test_bezier_chain_segments_are_bernstein_cubics():
    control = RNG.normal(size=(7, 3))
    curve = bezier_chain(control)
    assert curve.segment_count == 2
    for segment in range(2):
        p = control[3 * segment : 3 * segment + 4]
        for u in (0.0, 0.25, 0.6, 1.0):
            expected = sum(comb(3, k) * u**k * (1 - u) ** (3 - k) * p[k] for k in range(4))
            np.testing.assert_allclose(curve.evaluate(segment + u), expected, atol=1e-13)


def test_bezier_chain_passes_through_every_third_point_with_handle_tangents():
    control = RNG.normal(size=(10, 2))
    curve = bezier_chain(control)
    np.testing.assert_allclose(curve.points_at_joints(), control[::3], atol=1e-13)
    np.testing.assert_allclose(curve.evaluate(0.0, 1), 3 * (control[1] - control[0]), atol=1e-13)
    np.testing.assert_allclose(curve.evaluate(3.0, 1), 3 * (control[9] - control[8]), atol=1e-13)


@pytest.mark.parametrize("count", [5, 6, 8])
def test_bezier_chain_rejects_counts_other_than_3n_plus_1(count):
    with pytest.raises(ValueError, match=r"control_points: expected 3n \+ 1"):
        bezier_chain(np.zeros((count, 2)))


def test_bezier_chain_needs_at_least_four_points():
    with pytest.raises(ValueError, match="control_points"):
        bezier_chain(np.zeros((3, 2)))


def test_bezier_is_re_exported_from_core_bezier():
    assert Bezier is core.bezier.Bezier
