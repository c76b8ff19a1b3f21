"""Drawing a path in the path view, its kind, its points' numbers and removing it, driven with
real mouse and key events."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, Qt

from app.document import Document
from app.views.path_view import PathView
from core.scene import Scene, SceneObject
from core.track import Track
from tests.app._gui import choose_in_combo, send_mouse, type_number

LEFT, NONE = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton


def _settle(qtbot, view: PathView) -> None:
    previous = None
    for _ in range(20):
        qtbot.wait(10)
        now = (view.view_box.viewRange(), view.pixel_of([0.0, 0.0, 0.0]))
        if now == previous:
            return
        previous = now


@pytest.fixture
def view(qtbot):
    scene = Scene(frame_range=(1.0, 49.0))
    scene.add_object(SceneObject("ball", tracks={"y": Track.from_keys([1.0], [2.0])}))
    scene.add_object(SceneObject("other"))
    document = Document(scene)
    shown = PathView(document)
    qtbot.addWidget(shown)
    shown.resize(720, 480)
    shown.show()
    qtbot.waitExposed(shown)
    document.set_selected_object("ball")
    shown.set_projection("top")
    _settle(qtbot, shown)
    return shown


def _data(view: PathView, pixel: QPoint) -> np.ndarray:
    where = view.view_box.mapSceneToView(view.plot.mapToScene(pixel))
    return np.array([where.x(), where.y()])


def _click(qtbot, view: PathView, point) -> QPoint:
    pixel = view.pixel_of(point)
    qtbot.mouseClick(view.plot.viewport(), Qt.MouseButton.LeftButton, pos=pixel)
    return pixel


def _double_click(view: PathView, pixel: QPoint) -> None:
    """A real double-click as Qt delivers it: press, release, double-click, release."""
    widget, plain = view.plot.viewport(), Qt.KeyboardModifier.NoModifier
    send_mouse(widget, QEvent.Type.MouseButtonPress, pixel, LEFT, LEFT, plain)
    send_mouse(widget, QEvent.Type.MouseButtonRelease, pixel, LEFT, NONE, plain)
    send_mouse(widget, QEvent.Type.MouseButtonDblClick, pixel, LEFT, LEFT, plain)
    send_mouse(widget, QEvent.Type.MouseButtonRelease, pixel, LEFT, NONE, plain)


def _choose_kind(qtbot, view: PathView, kind: str) -> None:
    choose_in_combo(qtbot, view.kind_box, kind)


# Offscreen Qt cannot raise the selector's popup list; it still opens and takes the click.
@pytest.mark.qt_log_ignore("This plugin does not support")
def test_clicks_then_enter_draw_a_path_of_the_chosen_kind_in_one_step(qtbot, view):
    document = view._document
    assert not view.has_path() and view.draw_button.isEnabled()
    _choose_kind(qtbot, view, "linear")
    qtbot.mouseClick(view.draw_button, Qt.MouseButton.LeftButton)
    assert view.is_drawing()
    targets = [(-5.0, 0.0, 0.0), (5.0, 0.0, 0.0), (5.0, 0.0, 6.0)]
    pixels = [_click(qtbot, view, p) for p in targets]
    clicked = [_data(view, pixel) for pixel in pixels]  # before the view frames the new path
    assert view.drawn_points().shape == (3, 3)
    assert document.undo_stack.count() == 0, "nothing changes while drawing"
    qtbot.wait(20)  # the header's labels take their new sizes
    view.grab().save("/tmp/shots/path_drawing.png")
    qtbot.keyClick(view.plot, Qt.Key.Key_Return)
    assert not view.is_drawing() and not view.draw_button.isChecked()
    motion = document.path_motion("ball")
    assert motion.path.kind == "linear"
    points = np.asarray(motion.path.points)
    for point, at in zip(points, clicked, strict=True):
        np.testing.assert_allclose(point[[0, 2]], at, atol=1e-9)
    # Depth: the plane through the object; its y track stays an offset from the path.
    np.testing.assert_array_equal(points[:, 1], 0.0)
    assert document.scene_object("ball").local_position(1.0)[1] == pytest.approx(2.0)
    assert document.undo_stack.count() == 1 and document.undo_stack.text(0) == "Draw path"
    assert view.kind_box.currentData() == "linear"
    qtbot.wait(20)
    view.grab().save("/tmp/shots/path_drawn.png")
    document.undo()
    assert not view.has_path()


def test_a_double_click_ends_the_drawing_and_esc_cancels_it(qtbot, view):
    document = view._document
    view.start_drawing()
    _click(qtbot, view, (-4.0, 0.0, -2.0))
    _click(qtbot, view, (0.0, 0.0, 3.0))
    _double_click(view, view.pixel_of((4.0, 0.0, -2.0)))
    assert not view.is_drawing()
    motion = document.path_motion("ball")
    assert motion.path.kind == "catmull-rom" and np.asarray(motion.path.points).shape == (3, 3)
    assert document.undo_stack.count() == 1

    view.start_drawing()
    _click(qtbot, view, (-1.0, 0.0, 0.0))
    _click(qtbot, view, (1.0, 0.0, 0.0))
    qtbot.keyClick(view.plot, Qt.Key.Key_Escape)
    assert not view.is_drawing() and view.layers.sketch.getData()[0] is None
    assert document.undo_stack.count() == 1, "Esc drops the drawing"
    view.start_drawing()
    _click(qtbot, view, (-1.0, 0.0, 0.0))
    qtbot.keyClick(view.plot, Qt.Key.Key_Return)
    assert "at least 2 points" in view.length_label.text()
    assert document.undo_stack.count() == 1


@pytest.mark.qt_log_ignore("This plugin does not support")
def test_choosing_another_kind_converts_the_path_keeping_its_points(qtbot, view):
    document = view._document
    document.draw_path("ball", "natural", [(-5, 0, 0), (0, 0, 4), (5, 0, 0)])
    _choose_kind(qtbot, view, "bezier-chain")
    path = document.path_motion("ball").path
    assert path.kind == "bezier-chain"
    np.testing.assert_allclose(path.points[::3], [(-5, 0, 0), (0, 0, 4), (5, 0, 0)])
    assert document.undo_stack.text(1) == "Convert path to bezier-chain"
    assert len(view.points_item.getData()[0]) == 7, "anchors and handles shown"
    view.fit()
    _settle(qtbot, view)
    view.grab().save("/tmp/shots/path_converted.png")


def test_the_selected_points_numbers_move_it(qtbot, view):
    document = view._document
    document.draw_path("ball", "linear", [(-4.8, 0, 0.1), (5, 0, 0)])
    view.fit()
    _settle(qtbot, view)
    assert not any(spin.isEnabled() for spin in view.point_spins)
    _click(qtbot, view, (-4.8, 0.0, 0.1))
    assert view.selected_point == 0
    assert view.point_spins[0].value() == pytest.approx(-4.8)
    for axis, text in ((0, "-5"), (2, "0")):
        type_number(qtbot, view.point_spins[axis], text)
    np.testing.assert_array_equal(document.path_motion("ball").path.points[0], (-5, 0, 0))
    assert document.undo_stack.count() == 3  # drawn, x, z
    assert document.undo_stack.text(2) == "Move path point"


def test_remove_path_from_the_menu_keeps_the_object_where_it_is(qtbot, view):
    document = view._document
    document.draw_path("ball", "linear", [(-5, 0, 0), (5, 0, 0)])
    document.set_current_frame(25.0)
    where = document.scene_object("ball").local_position(25.0)
    assert view.key_actions.by_name["remove_path"].isEnabled() or view.has_path()
    view.menu.refresh()
    view.key_actions.by_name["remove_path"].trigger()
    ball = document.scene_object("ball")
    assert ball.position is None
    np.testing.assert_allclose(ball.local_position(25.0), where, atol=1e-9)
    assert not view.has_path() and "has no motion path" in view.title_label.text()


def test_a_click_draws_in_the_projections_plane_at_the_given_depth():
    from app.views.path_view.geometry import PROJECTIONS
    from app.views.path_view.gestures import depth_axis, drawn_point

    assert [depth_axis(PROJECTIONS[name]) for name in ("top", "front", "side")] == [1, 2, 0]
    np.testing.assert_array_equal(drawn_point((2.0, 3.0), PROJECTIONS["top"], 7.0), (2, 7, 3))
    np.testing.assert_array_equal(drawn_point((2.0, 3.0), PROJECTIONS["front"], 7.0), (2, 3, 7))
    np.testing.assert_array_equal(drawn_point((2.0, 3.0), PROJECTIONS["side"], 7.0), (7, 3, 2))


def test_a_new_path_is_drawn_in_the_plane_through_the_object_on_its_old_path(qtbot, view):
    document = view._document
    document.draw_path("ball", "linear", [(0, 0, 4), (10, 0, 8)])
    document.set_current_frame(25.0)  # halfway along a sine ease: the path's middle, z = 6
    view.set_projection("front")
    _settle(qtbot, view)
    view.start_drawing()
    _click(qtbot, view, (3.0, 0.5, 0.0))
    _click(qtbot, view, (7.0, -0.5, 0.0))
    qtbot.keyClick(view.plot, Qt.Key.Key_Return)
    assert document.undo_stack.text(1) == "Draw path"
    points = np.asarray(document.path_motion("ball").path.points)
    np.testing.assert_allclose(points[:, 2], 6.0, atol=1e-9)
    assert document.path_motion("ball").path.kind == "linear", "the drawn kind stays"


@pytest.mark.qt_log_ignore("This plugin does not support")
def test_the_right_click_menus_kind_converts_the_path(qtbot, view):
    document = view._document
    document.draw_path("ball", "natural", [(-5, 0, 0), (0, 0, 4), (5, 0, 0)])
    view.fit()
    _settle(qtbot, view)
    qtbot.mouseClick(view.plot.viewport(), Qt.MouseButton.RightButton, pos=view.pixel_of((0, 0, 2)))
    qtbot.waitUntil(view.menu.isVisible, timeout=2000)
    assert view.menu.kind_actions["natural"].isChecked()
    view.menu.kind_actions["hermite"].trigger()
    view.menu.close()
    path = document.path_motion("ball").path
    assert path.kind == "hermite" and view.kind_box.currentData() == "hermite"
    np.testing.assert_allclose(path.points, [(-5, 0, 0), (0, 0, 4), (5, 0, 0)])


def test_ctrl_clicks_draw_on_the_whole_unit_grid(qtbot, view):
    document = view._document
    view.start_drawing()
    for point in ((-5.2, 0.0, 0.3), (4.8, 0.0, -0.4)):
        qtbot.mouseClick(
            view.plot.viewport(),
            Qt.MouseButton.LeftButton,
            Qt.KeyboardModifier.ControlModifier,
            view.pixel_of(point),
        )
    qtbot.keyClick(view.plot, Qt.Key.Key_Return)
    np.testing.assert_array_equal(document.path_motion("ball").path.points, [(-5, 0, 0), (5, 0, 0)])
