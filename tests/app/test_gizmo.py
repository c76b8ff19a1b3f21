"""The gizmo's geometry and drag math (Qt-free), against projections worked out independently.

Oracles: a point moved along an axis (or in a plane) by a known amount and projected by the view
must give back that amount from the pointer positions; a turn seen down its axis shows its own
angle on screen (and the opposite one from behind); scipy's Rotation for the turned pointer.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from app.views import gizmo
from app.views.projection import OrbitCamera, View
from core.quaternion import Quaternion

W, H = 800.0, 500.0

angles = st.floats(-math.pi, math.pi, allow_nan=False)
pitches = st.floats(-1.2, 1.2, allow_nan=False)
coordinates = st.floats(-20.0, 20.0, allow_nan=False)
amounts = st.floats(-4.0, 4.0, allow_nan=False)


def _view(yaw: float, pitch: float, target=(0.0, 0.0, 0.0), distance: float = 40.0) -> View:
    return OrbitCamera(np.array(target, dtype=float), yaw, pitch, distance).view(W, H)


def _pixel(view: View, point) -> np.ndarray:
    return view.project(np.asarray(point, dtype=float)[None, :])[0][0]


@settings(max_examples=200, deadline=None)
@given(angles, pitches, coordinates, coordinates, coordinates, st.sampled_from("xyz"), amounts)
def test_an_axis_drag_gives_back_the_move_whose_image_the_pointer_followed(
    yaw, pitch, px, py, pz, axis, amount
):
    view = _view(yaw, pitch, (px, py, pz))
    pivot = np.array([px, py, pz])
    direction = gizmo.axis_of(axis)
    # The axis must not point at the eye (then the projection cannot tell how far it went).
    assume(abs(float(direction @ view.forward)) < 0.97)
    press = _pixel(view, pivot)
    pos = _pixel(view, pivot + amount * direction)
    move = gizmo.translation(view, pivot, axis, press, pos)
    np.testing.assert_allclose(move, amount * direction, atol=1e-6 * (1 + abs(amount)))


@settings(max_examples=200, deadline=None)
@given(angles, pitches, st.sampled_from(gizmo.PLANES), amounts, amounts)
def test_a_plane_drag_gives_back_the_move_in_the_plane(yaw, pitch, plane, a, b):
    view = _view(yaw, pitch, (1.0, 2.0, -3.0))
    pivot = np.array([1.0, 2.0, -3.0])
    normal = gizmo.axis_of(plane)
    assume(abs(float(normal @ view.forward)) > 0.2)  # not seen edge-on
    first, second = (np.eye(3)["xyz".index(c)] for c in plane)
    target = pivot + a * first + b * second
    move = gizmo.translation(view, pivot, plane, _pixel(view, pivot), _pixel(view, target))
    np.testing.assert_allclose(move, a * first + b * second, atol=1e-6)
    assert abs(float(move @ normal)) < 1e-12


def test_an_axis_pointing_at_the_eye_moves_nothing():
    view = View(np.array([0.0, 0.0, 10.0]), [1, 0, 0], [0, 1, 0], [0, 0, -1], 40.0, W, H)
    move = gizmo.translation(view, np.zeros(3), "z", (400, 250), (450, 300))
    np.testing.assert_array_equal(move, np.zeros(3))


@pytest.mark.parametrize("axis", "xyz")
@pytest.mark.parametrize("theta", [0.3, -1.1, 2.5])
def test_a_ring_seen_down_its_axis_turns_by_the_angle_the_pointer_went_round(axis, theta):
    i = "xyz".index(axis)
    direction = np.eye(3)[i]
    up = np.eye(3)[(i + 1) % 3]
    right = np.cross(-direction, up)  # forward = -axis: the axis faces the viewer
    pivot = np.array([0.5, -1.0, 2.0])
    view = View(pivot + 30 * direction, right, up, -direction, 40.0, W, H)
    start = pivot + 3.0 * np.eye(3)[(i + 2) % 3]
    turned = Rotation.from_rotvec(theta * direction).apply(start - pivot) + pivot
    angle = gizmo.ring_angle(view, pivot, "r" + axis, _pixel(view, start), _pixel(view, turned))
    assert angle == pytest.approx(theta, abs=1e-9)
    behind = View(pivot - 30 * direction, -right, up, direction, 40.0, W, H)
    flipped = gizmo.ring_angle(
        behind, pivot, "r" + axis, _pixel(behind, start), _pixel(behind, turned)
    )
    assert flipped == pytest.approx(theta, abs=1e-9)  # the same turn, seen from behind


def test_each_handle_is_found_where_it_is_drawn_and_nothing_elsewhere():
    view = _view(0.6, 0.45)
    shape = gizmo.shape(view, np.zeros(3))
    assert shape is not None
    for name, ends in shape.arrows.items():
        assert gizmo.hit_handle(shape, 0.1 * ends[0] + 0.9 * ends[1]) == name
    for name, corners in shape.planes.items():
        assert gizmo.hit_handle(shape, corners.mean(axis=0)) == name
    assert gizmo.hit_handle(shape, shape.centre + np.array([300.0, 200.0])) is None
    # A ring point away from the arrows and planes grabs the ring.
    for name, line in shape.rings.items():
        others = [p for n, e in shape.arrows.items() for p in e]
        far = max(line[:-1], key=lambda p: min(np.hypot(*(p - q)) for q in others))
        assert gizmo.hit_handle(shape, far) == name
    # Arrows are SIZE pixels long on screen along the view's image plane at most.
    for ends in shape.arrows.values():
        assert np.hypot(*(ends[1] - ends[0])) <= gizmo.SIZE * 1.2


def test_a_pivot_behind_the_eye_has_no_gizmo_and_rings_can_be_left_out():
    view = _view(0.0, 0.0)
    assert gizmo.shape(view, view.eye - 5.0 * view.forward) is None
    shape = gizmo.shape(view, np.zeros(3), rings=False)
    assert shape is not None and shape.rings == {}


def test_snapping_rounds_moves_to_the_grid_and_turns_to_15_degrees():
    np.testing.assert_allclose(gizmo.snap_step([0.74, -1.26, 0.0], 0.5), [0.5, -1.5, 0.0])
    assert gizmo.snap_angle(math.radians(22.0)) == pytest.approx(math.radians(15.0))
    assert gizmo.snap_angle(math.radians(23.0)) == pytest.approx(math.radians(30.0))
    with pytest.raises(ValueError, match="step: expected a positive grid step"):
        gizmo.snap_step([1.0, 0.0, 0.0], 0.0)
    with pytest.raises(ValueError, match="handle: expected one of"):
        gizmo.axis_of("w")
    with pytest.raises(ValueError, match="handle: expected a ring"):
        gizmo.ring_angle(_view(0, 0), np.zeros(3), "x", (0, 0), (1, 1))


# -- the Local orientation: the object's own axes ---------------------------------------------

quaternions = st.tuples(*(st.floats(-1.0, 1.0, allow_nan=False) for _ in range(4))).filter(
    lambda q: sum(c * c for c in q) > 0.1
)


def _rotation(q) -> tuple[Quaternion, Rotation]:
    """A quaternion and scipy's rotation of the same turn, matched on the basis vectors (the
    conventions differ: checked, not assumed)."""
    quaternion = Quaternion(*q).normalized()
    turned = np.array([quaternion.rotate(v) for v in np.eye(3)])
    rotation, _ = Rotation.align_vectors(turned, np.eye(3))
    return quaternion, rotation


@settings(max_examples=100, deadline=None)
@given(quaternions)
def test_local_axes_are_the_objects_own_axes_in_the_world(q):
    quaternion, rotation = _rotation(q)
    axes = gizmo.local_axes(quaternion)
    np.testing.assert_allclose(axes, rotation.as_matrix().T, atol=1e-9)  # rows: R·e_i
    np.testing.assert_allclose(axes @ axes.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(axes) == pytest.approx(1.0)  # right-handed: x × y = z


@settings(max_examples=200, deadline=None)
@given(quaternions, angles, pitches, st.sampled_from("xyz"), amounts)
def test_a_local_axis_drag_gives_back_the_move_along_the_turned_axis(q, yaw, pitch, axis, amount):
    quaternion, _ = _rotation(q)
    axes = gizmo.local_axes(quaternion)
    pivot = np.array([2.0, -1.0, 0.5])
    view = _view(yaw, pitch, pivot)
    direction = gizmo.axis_of(axis, axes)
    np.testing.assert_allclose(direction, quaternion.rotate(np.eye(3)["xyz".index(axis)]))
    assume(abs(float(direction @ view.forward)) < 0.97)
    press = _pixel(view, pivot)
    pos = _pixel(view, pivot + amount * direction)
    move = gizmo.translation(view, pivot, axis, press, pos, axes)
    np.testing.assert_allclose(move, amount * direction, atol=1e-6 * (1 + abs(amount)))
    world = gizmo.translation(view, pivot, axis, press, pos)  # global: along the world axis
    assert np.count_nonzero(np.abs(world) > 1e-12) <= 1


@settings(max_examples=100, deadline=None)
@given(quaternions, angles, pitches, st.sampled_from(gizmo.PLANES), amounts, amounts)
def test_a_local_plane_drag_stays_in_the_objects_plane(q, yaw, pitch, plane, a, b):
    quaternion, _ = _rotation(q)
    axes = gizmo.local_axes(quaternion)
    pivot = np.array([0.0, 1.0, 0.0])
    view = _view(yaw, pitch, pivot)
    normal = gizmo.axis_of(plane, axes)
    assume(abs(float(normal @ view.forward)) > 0.2)
    first, second = (axes["xyz".index(c)] for c in plane)
    target = pivot + a * first + b * second
    move = gizmo.translation(view, pivot, plane, _pixel(view, pivot), _pixel(view, target), axes)
    np.testing.assert_allclose(move, a * first + b * second, atol=1e-6 * (1 + abs(a) + abs(b)))


@settings(max_examples=100, deadline=None)
@given(quaternions, st.lists(amounts, min_size=3, max_size=3), st.sampled_from([0.5, 1.0, 2.0]))
def test_snapping_along_local_axes_rounds_the_amount_along_each(q, amounts_along, step):
    # Half a step exactly is a tie either rounding may take: the turn's rounding picks the side.
    steps = np.array(amounts_along) / step
    assume(np.all(np.abs(np.abs(steps - np.floor(steps)) - 0.5) > 1e-6))
    quaternion, _ = _rotation(q)
    axes = gizmo.local_axes(quaternion)
    move = axes.T @ np.array(amounts_along)
    snapped = gizmo.snap_step(move, step, axes)
    along = axes @ snapped
    np.testing.assert_allclose(along, np.round(np.array(amounts_along) / step) * step, atol=1e-9)


def test_the_local_ring_turns_about_the_objects_axis_and_bad_axes_are_refused():
    quarter = Quaternion.from_axis_angle([0.0, 1.0, 0.0], math.pi / 2)
    axes = gizmo.local_axes(quarter)
    np.testing.assert_allclose(gizmo.axis_of("rx", axes), quarter.rotate([1.0, 0.0, 0.0]))
    np.testing.assert_allclose(gizmo.axis_of("xy", axes), quarter.rotate([0.0, 0.0, 1.0]))
    view = _view(0.3, 0.4)
    shape = gizmo.shape(view, [0.0, 0.0, 0.0], axes=axes)
    assert shape is not None
    tip = _pixel(view, shape.length * quarter.rotate([1.0, 0.0, 0.0]))
    np.testing.assert_allclose(shape.arrows["x"][1], tip, atol=1e-9)
    for bad in (np.eye(3) * 2.0, np.ones((3, 3)), np.eye(2)):
        with pytest.raises(ValueError, match="axes: expected three orthonormal rows"):
            gizmo.axis_of("x", bad)
    with pytest.raises(ValueError, match="axes"):
        gizmo.snap_step([1.0, 0.0, 0.0], 1.0, np.zeros((3, 3)))
