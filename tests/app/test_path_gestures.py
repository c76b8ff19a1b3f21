"""The path view's gesture rules with plain numbers and plain drag events: no widget, no Qt."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.views.drag import Drag, EditSteps, Modifiers
from app.views.path_view.geometry import PROJECTIONS, curve_samples, project
from app.views.path_view.gestures import (
    deleted_point,
    handle_drag,
    handle_of,
    insertion,
    moved_in_plane,
    point_drag,
    require_editable,
)
from core.paths import control_points, move_point
from core.scene import Scene, SceneObject
from core.splines import natural_cubic
from tests.app._headless import ObjectEditStub, qt_modules_after_import

SHOWCASE = Path(__file__).resolve().parents[2] / "resources" / "examples" / "showcase.json"
TOP, FRONT = PROJECTIONS["top"], PROJECTIONS["front"]


def _object(name: str) -> SceneObject:
    return Scene.load(SHOWCASE).objects[name]


def _points(obj: SceneObject) -> np.ndarray:
    return np.array(obj.position.path.points)


def _xy(point: np.ndarray, projection: tuple[int, int]) -> tuple[float, float]:
    x, y = project(point[np.newaxis], projection)[0]
    return float(x), float(y)


def test_a_point_follows_the_total_offset_in_the_projection_plane_and_keeps_its_depth():
    glider = _object("glider")
    before = _points(glider)
    edit = ObjectEditStub(glider)
    press = _xy(before[3], TOP)
    drag = point_drag(edit, control_points(glider.position.path), 3, TOP, press)
    drag.move((press[0] + 1.0, press[1] + 0.5))
    drag.move((press[0] + 2.0, press[1] - 1.0))
    after = _points(glider)
    np.testing.assert_allclose(after[3], before[3] + [2.0, 0.0, -1.0], atol=1e-12)
    np.testing.assert_array_equal(np.delete(after, 3, axis=0), np.delete(before, 3, axis=0))
    record = edit.records[-1]
    assert record.parts == {"path"} and record.path.changed.tolist() == [3]
    assert drag.finish() and edit.committed


def test_shift_locks_a_point_drag_to_the_axis_moved_along_most():
    glider = _object("glider")
    before = _points(glider)
    press = _xy(before[2], FRONT)
    drag = point_drag(ObjectEditStub(glider), control_points(glider.position.path), 2, FRONT, press)
    drag.move(
        (press[0] + 3.0, press[1] + 0.4), pixels=(30.0, -4.0), modifiers=Modifiers(shift=True)
    )
    np.testing.assert_allclose(_points(glider)[2], before[2] + [3.0, 0.0, 0.0], atol=1e-12)


def test_a_bezier_chain_anchor_carries_its_handles():
    shuttle = _object("shuttle")
    before = _points(shuttle)
    press = _xy(before[3], FRONT)
    drag = point_drag(
        ObjectEditStub(shuttle), control_points(shuttle.position.path), 3, FRONT, press
    )
    drag.move((press[0] - 2.0, press[1] + 1.5))
    after = _points(shuttle)
    np.testing.assert_allclose(after[2:5] - before[2:5], [[-2.0, 1.5, 0.0]] * 3, atol=1e-12)
    np.testing.assert_array_equal(after[[0, 1, 5, 6]], before[[0, 1, 5, 6]])


def test_handles_are_numbered_incoming_then_outgoing():
    assert handle_of(0, 4) == (0, -1.0)
    assert handle_of(3, 4) == (3, -1.0)
    assert handle_of(5, 4) == (1, 1.0)
    with pytest.raises(ValueError, match="expected a handle 0 … 7"):
        handle_of(8, 4)


@pytest.mark.parametrize(("side", "index_of"), [(1.0, lambda k: k + 1), (-1.0, lambda k: 1)])
def test_a_hermite_handle_stays_under_the_pointer(side, index_of):
    drone = _object("drone")
    path = drone.position.path
    points, tangents = np.array(path.points), np.array(path.tangents)
    handle = points[1] + side * tangents[1] / 3.0
    press = _xy(handle, TOP)
    geometry = control_points(path)
    edit = ObjectEditStub(drone)
    drag = handle_drag(edit, geometry, index_of(len(points)), TOP, press)
    drag.move((press[0] + 1.5, press[1] - 0.75))
    moved = drone.position.path
    np.testing.assert_allclose(
        np.array(moved.tangents)[1] - tangents[1], side * 3.0 * np.array([1.5, 0.0, -0.75])
    )
    np.testing.assert_allclose(
        np.array(moved.points)[1] + side * np.array(moved.tangents)[1] / 3.0,
        moved_in_plane(handle, TOP, 1.5, -0.75),
        atol=1e-12,
    )
    np.testing.assert_array_equal(np.array(moved.points), points)
    assert edit.records[-1].parts == {"path"}


def test_a_path_without_tangents_has_no_handle_to_drag():
    glider = _object("glider")
    with pytest.raises(ValueError, match="catmull-rom path has no tangent handles"):
        handle_drag(ObjectEditStub(glider), control_points(glider.position.path), 0, TOP, (0, 0))


def test_a_raw_cubic_refuses_drags_insertions_and_deletions():
    path = natural_cubic(np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 0.0], [3.0, 1.0, 1.0]]))
    geometry = control_points(path)
    with pytest.raises(ValueError, match="a cubic path has no editable points"):
        require_editable(geometry)
    with pytest.raises(ValueError, match="no editable points"):
        point_drag(None, geometry, 0, TOP, (0.0, 0.0))
    u, samples = curve_samples(path)
    with pytest.raises(ValueError, match="no editable points"):
        insertion(path, geometry, u, samples[:, list(TOP)], TOP, (1.0, 0.0))
    with pytest.raises(ValueError, match="no editable points"):
        deleted_point(geometry, 1)


def _insertion(obj: SceneObject, projection: tuple[int, int], at: tuple[float, float]):
    path = obj.position.path
    u, samples = curve_samples(path)
    return insertion(path, control_points(path), u, samples[:, list(projection)], projection, at)


def test_a_click_inside_the_path_goes_into_its_segment_at_the_paths_depth():
    comet = _object("comet")
    path = comet.position.path
    on_curve = np.asarray(path.evaluate(1.5))  # the middle of segment 1
    click = (float(on_curve[0]) + 0.05, float(on_curve[1]) - 0.05)
    index, point = _insertion(comet, FRONT, click)
    assert index == 2
    np.testing.assert_allclose(point[:2], click, atol=0.0)
    assert point[2] == pytest.approx(on_curve[2], abs=0.25), "the depth of the curve there"


def test_a_click_beyond_an_end_extends_the_path_at_that_ends_depth():
    comet = _object("comet")
    points = _points(comet)
    path = comet.position.path
    ahead = np.asarray(path.evaluate(path.domain[1])) - np.asarray(path.evaluate(3.95))
    beyond = points[-1] + 20.0 * ahead
    index, point = _insertion(comet, FRONT, _xy(beyond, FRONT))
    assert index == len(points)
    np.testing.assert_allclose(point, [beyond[0], beyond[1], points[-1, 2]], atol=1e-12)
    behind = points[0] - 20.0 * (np.asarray(path.evaluate(0.05)) - points[0])
    index, point = _insertion(comet, FRONT, _xy(behind, FRONT))
    assert index == 0
    assert point[2] == points[0, 2]


def test_a_click_on_a_single_bezier_goes_after_the_nearest_polygon_edge():
    balloon = _object("balloon")
    polygon = np.array(balloon.position.path.control_points)
    middle = 0.5 * (polygon[2] + polygon[3])
    index, _ = _insertion(balloon, FRONT, _xy(middle, FRONT))
    assert index == 3


def test_delete_removes_the_selected_point_or_the_anchor_of_a_selected_handle():
    chain = control_points(_object("shuttle").position.path)  # anchors 0, 3, 6
    assert [deleted_point(chain, i) for i in range(7)] == [0, 0, 3, 3, 3, 6, 6]
    spline = control_points(_object("comet").position.path)
    assert deleted_point(spline, 2) == 2
    with pytest.raises(ValueError, match="expected a point 0 … 4"):
        deleted_point(spline, 5)


def test_a_refused_step_keeps_the_last_position_and_says_why():
    glider = _object("glider")
    before = _points(glider)
    edit = ObjectEditStub(glider)
    said: list[str] = []

    def make(dx: float, _dy: float, _modifiers: Modifiers):
        def move(target: SceneObject):
            if dx > 5.0:  # the model refuses (as LiveEdit sees it: fn raises)
                raise ValueError("too far")
            point = before[1] + [dx, 0.0, 0.0]
            return target.set_path(*move_point(target.position.path, 1, point))

        return move

    drag = Drag(edit, (0.0, 0.0), EditSteps(make, said.append))
    assert drag.move((7.0, 0.0)), "refused before any step: the before-state, still dragging"
    np.testing.assert_array_equal(_points(glider), before)
    drag.move((2.0, 0.0))
    assert said == ["too far", ""]
    drag.move((7.0, 0.0))
    assert said == ["too far", "", "too far"]
    np.testing.assert_allclose(_points(glider)[1], before[1] + [2.0, 0.0, 0.0])
    drag.move((3.0, 0.0))
    np.testing.assert_allclose(_points(glider)[1], before[1] + [3.0, 0.0, 0.0])
    assert said[-1] == ""
    assert drag.cancel() and edit.cancelled
    np.testing.assert_array_equal(_points(glider), before)


@pytest.mark.parametrize(
    "module",
    ["app.views.path_view.gestures", "app.views.path_view.geometry", "app.views.drag"],
)
def test_the_rules_and_the_geometry_import_no_qt(module):
    assert qt_modules_after_import(module) == []
