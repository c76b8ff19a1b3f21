"""Drawing a path from points and converting it between kinds keeping the points."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.interpolate import CubicSpline

from core.bezier import Bezier
from core.paths import (
    SPLINE_KINDS,
    SplinePath,
    control_points,
    convert_path,
    make_path,
    path_from_points,
)

KINDS = (*SPLINE_KINDS, "bezier")
coordinates = st.floats(-100.0, 100.0, allow_nan=False, allow_infinity=False)
point_sets = st.integers(2, 7).flatmap(
    lambda k: arrays(np.float64, (k, 3), elements=coordinates, unique=True)
)


def _kept(path):
    """The points a conversion keeps, read back from the path."""
    geometry = control_points(path)
    if geometry.kind == "bezier-chain":
        return geometry.points[::3]
    return geometry.points


def test_a_drawn_linear_path_is_the_polyline_through_the_clicks():
    path = path_from_points("linear", [(-5, 0, 0), (5, 0, 0), (5, 0, 4)])
    u = np.array([0.0, 0.25, 1.0, 1.5, 2.0])
    expected = [(-5, 0, 0), (-2.5, 0, 0), (5, 0, 0), (5, 0, 2), (5, 0, 4)]
    np.testing.assert_allclose(path.evaluate(u), expected, atol=1e-12)


def test_a_drawn_natural_path_is_scipys_natural_spline():
    points = np.array([(0.0, 0.0, 0.0), (1.0, 2.0, 0.5), (3.0, -1.0, 2.0), (4.0, 0.0, 0.0)])
    path = path_from_points("natural", points)
    u = np.linspace(0.0, 3.0, 61)
    oracle = CubicSpline(np.arange(4.0), points, bc_type="natural")
    np.testing.assert_allclose(path.evaluate(u), oracle(u), atol=1e-12)


@given(point_sets, st.sampled_from(KINDS))
def test_every_kind_is_drawn_through_or_from_the_points(points, kind):
    path = path_from_points(kind, points)
    np.testing.assert_allclose(_kept(path), points, atol=1e-12)
    if kind != "bezier":  # a Bézier passes through its two end control points only
        joints = np.asarray(path.evaluate(np.arange(points.shape[0], dtype=np.float64)))
        np.testing.assert_allclose(joints, points, atol=1e-9)


@given(point_sets, st.sampled_from(KINDS), st.sampled_from(KINDS))
def test_a_conversion_keeps_the_points(points, first, second):
    path = path_from_points(first, points)
    converted, edit = convert_path(path, second)
    assert control_points(converted).kind == second
    np.testing.assert_allclose(_kept(converted), points, atol=1e-9)
    assert edit.points == control_points(converted).points.shape[0]
    kept = edit.remap(range(control_points(path).points.shape[0]))
    if first == second:  # nothing changes: every control point stays
        expected = set(range(control_points(path).points.shape[0]))
    elif second == "bezier-chain":
        expected = {3 * i for i in range(len(points))}
    else:
        expected = set(range(len(points)))
    assert kept == expected


@given(point_sets, st.sampled_from(("natural", "catmull-rom", "hermite", "linear")))
def test_to_a_bezier_chain_is_the_same_curve(points, kind):
    path = path_from_points(kind, points)
    chain, _ = convert_path(path, "bezier-chain")
    u = np.linspace(0.0, points.shape[0] - 1.0, 97)
    scale = max(1.0, float(np.abs(points).max()))
    np.testing.assert_allclose(chain.evaluate(u), path.evaluate(u), atol=1e-9 * scale)


@given(point_sets, st.sampled_from(("natural", "catmull-rom", "bezier-chain")))
def test_a_c1_path_to_hermite_is_the_same_curve(points, kind):
    path = path_from_points(kind, points)  # each of these is C1 in u
    converted, _ = convert_path(path, "hermite")
    u = np.linspace(0.0, points.shape[0] - 1.0, 97)
    scale = max(1.0, float(np.abs(points).max()))
    np.testing.assert_allclose(converted.evaluate(u), path.evaluate(u), atol=1e-9 * scale)


def test_a_single_bezier_hands_its_control_points_on_and_takes_them_back():
    bezier = Bezier([(0, 0, 0), (1, 2, 0), (3, 2, 0), (4, 0, 0)])
    natural, edit = convert_path(bezier, "natural")
    np.testing.assert_allclose(natural.points, bezier.control_points)
    assert edit.joint_map.tolist() == [0, 3]  # the Bézier's two ends stay the ends
    back, edit = convert_path(natural, "bezier")
    np.testing.assert_allclose(back.control_points, bezier.control_points)
    assert edit.joint_map.tolist() == [0, -1, -1, 1]


def test_a_hermite_corner_takes_the_mean_of_its_two_tangents():
    polyline = make_path("linear", [(0, 0, 0), (1, 0, 0), (1, 1, 0)])
    hermite, _ = convert_path(polyline, "hermite")
    assert isinstance(hermite, SplinePath)
    np.testing.assert_allclose(hermite.tangents, [(1, 0, 0), (0.5, 0.5, 0), (0, 1, 0)])


def test_the_same_kind_is_the_same_path_and_bad_kinds_are_refused():
    path = make_path("natural", [(0, 0, 0), (1, 1, 1)])
    same, edit = convert_path(path, "natural")
    assert same is path and edit.changed.size == 0
    with pytest.raises(ValueError, match="kind: expected one of"):
        convert_path(path, "spiral")
    with pytest.raises(ValueError, match="kind: expected one of"):
        path_from_points("cubic", [(0, 0, 0), (1, 1, 1)])
    with pytest.raises(ValueError, match="points: expected at least 2 points"):
        path_from_points("linear", [(0, 0, 0)])
