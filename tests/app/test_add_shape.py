"""Object → Add Shape (issue 10 §1): a shape object made in one undo step, shown at once by the
outliner, the Shape view and the viewport, and kept by a save and a reopen."""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QApplication, QFileDialog

from app.main_window import MainWindow
from core.scene_io import load_scene
from tests.app._gui import send_mouse


def _action(window: MainWindow, name: str) -> QAction:
    found = window.findChildren(QAction, name)
    assert len(found) == 1, f"{name}: {len(found)} actions"
    return found[0]


def _shape_view(qtbot, window: MainWindow):
    window.docks["shape_view"].raise_()
    view = window.views["shape_view"]
    qtbot.waitUntil(view.isVisible)
    qtbot.wait(30)
    return view


def _drag_point(qtbot, view, start, end) -> None:
    """Press on a shape point, move in steps and release, as the mouse would."""
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    plain = Qt.KeyboardModifier.NoModifier
    a, b = view.pixel_of(start), view.pixel_of(end)
    target = view.plot.viewport()
    send_mouse(target, QEvent.Type.MouseButtonPress, a, left, left, plain)
    for i in range(1, 7):
        qtbot.wait(15)
        send_mouse(target, QEvent.Type.MouseMove, a + (b - a) * (i / 6), left, left, plain)
    qtbot.wait(15)
    send_mouse(target, QEvent.Type.MouseButtonRelease, b, left, none, plain)
    qtbot.wait(1)


def test_add_shape_makes_a_circle_keyed_now_that_every_view_shows_and_undo_removes(
    qtbot, main_window, monkeypatch, tmp_path
):
    window = main_window(scene=None)
    document = window.document
    _action(window, "new_scene").trigger()
    document.set_current_frame(10.0)
    add = _action(window, "add_shape")
    assert add.text() == "Add &Shape" and add in window.object_menu.actions()
    names = [a.objectName() for a in window.object_menu.actions()]
    assert names.index("add_shape") == names.index("add_object") + 1
    add.trigger()
    assert list(document.scene.objects) == ["shape"] and document.selected_object == "shape"
    assert document.undo_stack.count() == 1 and document.undo_stack.undoText() == "Add shape"
    made = document.scene_object("shape")
    assert made.model == "shape" and made.shape is not None
    assert made.shape.frames.tolist() == [10.0] and made.shape.closed
    points = made.shape.shapes[0].points
    assert points.shape == (12, 2)
    np.testing.assert_allclose(np.hypot(*points.T), 1.0)
    assert window.views["outliner"].object_item("shape") is not None

    view = _shape_view(qtbot, window)
    assert "12 points" in view.title_label.text()
    assert view.key_box.count() == 1 and view.current_key == 0
    shown = np.column_stack(view.points_item.getData())
    np.testing.assert_allclose(shown, points)
    view.fit()
    qtbot.wait(30)
    _drag_point(qtbot, view, points[3], (0.0, 2.0))  # the top point, pulled up: editable now
    edited = document.scene_object("shape").shape.shapes[0].points
    np.testing.assert_allclose(edited[3], [0.0, 2.0], atol=0.05)
    assert document.undo_stack.count() == 2

    viewport = window.views["viewport"]
    viewport.repaint()
    drawn = viewport.painter.drawn_shapes.get("shape")
    assert drawn is not None and drawn.shape[0] >= 12 and np.isfinite(drawn).all()

    target = tmp_path / "shape.json"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *_a, **_k: (str(target), ""))
    _action(window, "save_scene_as").trigger()
    reopened = load_scene(target).objects["shape"]
    assert reopened.model == "shape" and reopened.shape is not None
    assert reopened.shape.frames.tolist() == [10.0]
    np.testing.assert_allclose(reopened.shape.shapes[0].points, edited)
    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *_a, **_k: (str(target), ""))
    _action(window, "new_scene").trigger()
    _action(window, "open_scene").trigger()
    qtbot.waitUntil(lambda: "shape" in document.scene.objects)
    np.testing.assert_allclose(document.scene_object("shape").shape.shapes[0].points, edited)

    document.undo_stack.clear()
    _action(window, "new_scene").trigger()
    add.trigger()
    add.trigger()
    assert list(document.scene.objects) == ["shape", "shape.001"]
    _action(window, "undo").trigger()
    _action(window, "undo").trigger()
    assert list(document.scene.objects) == [] and document.selected_object is None
    assert window.views["outliner"].object_item("shape") is None
    assert "No object selected" in view.title_label.text()


def test_the_outliner_and_the_viewport_menus_add_a_shape(qtbot, main_window):
    window = main_window(scene=None)
    document = window.document
    outliner = window.views["outliner"]
    menu = outliner.context_menu()
    texts = [a.text() for a in menu.actions()]
    assert texts.index("Add shape") == texts.index("Add object") + 1
    next(a for a in menu.actions() if a.text() == "Add shape").trigger()
    menu.deleteLater()
    assert document.scene_object("shape").model == "shape"
    assert outliner.object_item("shape") is not None

    viewport = window.views["viewport"]
    centre = QPointF(viewport.width() / 2, viewport.height() * 0.75)
    ground = viewport.ground_point(centre)
    assert ground is not None
    menu = viewport.context_menu(centre)
    found = [a for a in menu.actions() if a.objectName() == "viewport_add_shape"]
    assert len(found) == 1 and found[0].isEnabled()
    found[0].trigger()
    menu.deleteLater()
    assert document.selected_object == "shape.001"
    added = document.scene_object("shape.001")
    assert added.model == "shape" and added.shape is not None
    np.testing.assert_allclose(document.world_poses()["shape.001"][0], ground, atol=1e-9)
    assert math.isclose(float(np.hypot(*added.shape.shapes[0].points[0])), 1.0)
    QApplication.processEvents()
