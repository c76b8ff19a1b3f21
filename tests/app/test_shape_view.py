"""The shape view driven as a user would: real mouse and key events at on-screen positions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, Qt

from app.document import Document
from app.views.shape_view import ShapeView, geometry
from core.scene import Scene, SceneObject
from core.shape import Shape, ShapeKeys
from tests.app._gui import send_mouse

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"
SQUARE = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]
TRIANGLE = [[0.0, 0.0], [6.0, 0.0], [3.0, 5.0]]


def _view(qtbot, document: Document, name: str) -> ShapeView:
    view = ShapeView(document)
    qtbot.addWidget(view)
    view.resize(820, 520)
    view.show()
    qtbot.waitExposed(view)
    document.set_selected_object(name)
    _settle(qtbot, view)
    return view


def _settle(qtbot, view: ShapeView) -> None:
    previous = None
    for _ in range(20):
        qtbot.wait(10)
        now = (view.view_box.viewRange(), view.pixel_of([0.0, 0.0]))
        if now == previous:
            return
        previous = now


def _two_keys() -> Document:
    keys = ShapeKeys(
        [1, 25], [Shape(SQUARE, closed=True), Shape(TRIANGLE, closed=True)], None, "linear"
    )
    scene = Scene(fps=24, frame_range=(1, 48))
    scene.add_object(SceneObject("blob", shape=keys))
    scene.add_object(SceneObject("empty"))
    return Document(scene)


def _send(view: ShapeView, kind: QEvent.Type, pixel: QPoint, buttons=None) -> None:
    left = Qt.MouseButton.LeftButton
    send_mouse(
        view.plot.viewport(),
        kind,
        pixel,
        left,
        left if buttons is None else buttons,
        Qt.KeyboardModifier.NoModifier,
    )


def _click(qtbot, view: ShapeView, point) -> None:
    pixel = view.pixel_of(point)
    _send(view, QEvent.Type.MouseButtonPress, pixel)
    _send(view, QEvent.Type.MouseButtonRelease, pixel, Qt.MouseButton.NoButton)
    qtbot.wait(1)


def _double_click(qtbot, view: ShapeView, point) -> None:
    _click(qtbot, view, point)
    pixel = view.pixel_of(point)
    _send(view, QEvent.Type.MouseButtonDblClick, pixel)
    _send(view, QEvent.Type.MouseButtonRelease, pixel, Qt.MouseButton.NoButton)
    qtbot.wait(1)


def _drag(qtbot, view: ShapeView, start, end, steps: int = 6, release: bool = True) -> None:
    a, b = view.pixel_of(start), view.pixel_of(end)
    _send(view, QEvent.Type.MouseButtonPress, a)
    for i in range(1, steps + 1):
        qtbot.wait(15)
        _send(view, QEvent.Type.MouseMove, a + (b - a) * (i / steps))
    qtbot.wait(15)
    if release:
        _send(view, QEvent.Type.MouseButtonRelease, b, Qt.MouseButton.NoButton)
        qtbot.wait(1)


def _pixel_distance(view: ShapeView, a, b) -> float:
    return float(np.hypot(*(np.subtract(*(view.pixel_of(p).toTuple() for p in (a, b))))))


def test_drawing_a_key_by_clicks_makes_one_undo_step(qtbot):
    document = _two_keys()
    view = _view(qtbot, document, "empty")
    document.set_current_frame(10.0)
    assert "has no shape" in view.title_label.text()
    qtbot.mouseClick(view.new_button, Qt.MouseButton.LeftButton)
    placed = [(0.0, 0.0), (3.0, 0.0), (3.0, 2.0)]
    for point in placed:
        _click(qtbot, view, point)
    assert view.drawing is not None and len(view.drawing) == 3
    np.testing.assert_allclose(view.drawing, placed, atol=0.05)  # within a pixel or so
    before = document.undo_stack.count()
    qtbot.mouseClick(view.close_button, Qt.MouseButton.LeftButton)
    keys = document.scene_object("empty").shape
    assert keys is not None and keys.closed and keys.frames.tolist() == [10.0]
    np.testing.assert_allclose(keys.shapes[0].points, placed, atol=0.05)
    assert document.undo_stack.count() == before + 1
    assert document.undo_stack.undoText() == "Draw key shape"
    view.grab().save("/tmp/shape_view_drawn.png")
    document.undo()
    assert document.scene_object("empty").shape is None


def test_escape_abandons_a_drawing(qtbot):
    document = _two_keys()
    view = _view(qtbot, document, "empty")
    qtbot.mouseClick(view.new_button, Qt.MouseButton.LeftButton)
    _click(qtbot, view, (1.0, 1.0))
    qtbot.keyClick(view.plot, Qt.Key.Key_Escape)
    assert view.drawing is None and document.scene_object("empty").shape is None


def test_dragging_a_point_moves_it_in_one_undo_step_and_escape_cancels(qtbot):
    document = _two_keys()
    view = _view(qtbot, document, "blob")
    before = document.undo_stack.count()
    _drag(qtbot, view, SQUARE[2], (5.0, 5.0))
    keys = document.scene_object("blob").shape
    np.testing.assert_allclose(keys.shapes[0].points[2], [5.0, 5.0], atol=0.05)
    assert document.undo_stack.count() == before + 1
    assert document.undo_stack.undoText() == "Move shape point"
    _drag(qtbot, view, keys.shapes[0].points[2], (1.0, 6.0), release=False)
    qtbot.keyClick(view, Qt.Key.Key_Escape)
    _send(view, QEvent.Type.MouseButtonRelease, view.pixel_of((1.0, 6.0)), Qt.MouseButton.NoButton)
    np.testing.assert_allclose(
        document.scene_object("blob").shape.shapes[0].points[2], [5.0, 5.0], atol=0.05
    )
    assert document.undo_stack.count() == before + 1
    document.undo()
    assert document.scene_object("blob").shape.shapes[0].points.tolist() == SQUARE


def test_double_click_on_an_edge_inserts_a_point_and_delete_removes_it(qtbot):
    document = _two_keys()
    view = _view(qtbot, document, "blob")
    _double_click(qtbot, view, (2.0, 4.0))  # the top edge, between points 2 and 3
    points = document.scene_object("blob").shape.shapes[0].points
    assert len(points) == 5
    np.testing.assert_allclose(points[3], [2.0, 4.0], atol=0.05)
    assert view.selected_point == 3
    qtbot.keyClick(view.plot, Qt.Key.Key_Delete)
    assert document.scene_object("blob").shape.shapes[0].points.tolist() == SQUARE
    assert document.undo_stack.undoText() == "Delete shape point"


def test_hints_are_set_by_a_click_on_each_key_and_numbered(qtbot):
    document = _two_keys()
    view = _view(qtbot, document, "blob")
    view.hints_box.setChecked(True)
    _settle(qtbot, view)
    _click(qtbot, view, SQUARE[2])  # the square's top-right corner…
    _click(qtbot, view, TRIANGLE[2])  # …goes to the triangle's apex
    assert view.hints() == [(2, 2)]
    assert document.scene_object("blob").shape.correspondences == (((2, 2),),)
    assert [label.toPlainText() for label in view.hint_labels] == ["1", "1"]
    view.grab().save("/tmp/shape_view_hints.png")
    _click(qtbot, view, SQUARE[2])
    _click(qtbot, view, TRIANGLE[2])
    assert view.hints() == []  # the same pair again removes it


def test_the_in_between_follows_the_current_frame_and_the_slider_scrubs(qtbot):
    document = _two_keys()
    view = _view(qtbot, document, "blob")
    view.frame_slider.setValue(13)
    assert document.current_frame == 13.0
    x, y = view.inbetween_item.getData()
    expected = document.scene.shapes(13.0)["blob"]
    np.testing.assert_allclose(np.column_stack([x, y])[:-1], expected)  # a closed ring
    document.set_current_frame(30.0)
    assert view.frame_slider.value() == 30
    x, _ = view.inbetween_item.getData()
    np.testing.assert_allclose(x[:-1], document.scene.shapes(30.0)["blob"][:, 0])


def test_the_interpolation_box_changes_the_interpolation_as_one_undo_step(qtbot):
    document = _two_keys()
    view = _view(qtbot, document, "blob")
    view.interpolation_box.setCurrentIndex(2)
    view.interpolation_box.activated.emit(2)
    assert document.scene_object("blob").shape.interpolation == "intrinsic"
    document.undo()
    assert document.scene_object("blob").shape.interpolation == "linear"


def test_the_example_morph_shows_its_hints(qtbot):
    document = Document(Scene.load(EXAMPLES / "shape_morph.json"))
    view = _view(qtbot, document, "letter")
    view.hints_box.setChecked(True)
    assert view.key_box.count() == 2 and view.hints() == [(0, 0), (1, 1), (3, 2), (4, 4), (5, 5)]
    assert len(view.hint_labels) == 10
    colours = {label.color.name() for label in view.hint_labels}
    assert len(colours) == 5


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (lambda k: geometry.inserted_point(k, 1, 1, (3.0, 0.0)), (((0, 0), (3, 3)),)),
        (lambda k: geometry.inserted_point(k, 0, 0, (0.0, 2.0)), (((1, 0), (4, 2)),)),
        (lambda k: geometry.removed_point(k, 0, 3), (((0, 0),),)),
        (lambda k: geometry.removed_point(k, 0, 0), (((2, 2),),)),
    ],
)
def test_point_edits_renumber_the_hints(edit, expected):
    keys = ShapeKeys(
        [1, 25], [Shape(SQUARE, True), Shape(TRIANGLE, True)], [[[0, 0], [3, 2]]], "linear"
    )
    assert edit(keys).correspondences == expected


def test_a_key_between_two_others_drops_the_hints_of_the_pair_it_splits():
    keys = ShapeKeys(
        [1, 25], [Shape(SQUARE, True), Shape(TRIANGLE, True)], [[[0, 0], [3, 2]]], "intrinsic"
    )
    split = geometry.with_key(keys, 10.0, TRIANGLE, True)
    assert split.frames.tolist() == [1.0, 10.0, 25.0] and split.correspondences == ((), ())
    after = geometry.with_key(keys, 40.0, SQUARE, True)
    assert after.correspondences == (((0, 0), (3, 2)), ())
    assert geometry.removed_key(after, 2) == keys
    assert geometry.removed_key(ShapeKeys([1], [Shape(SQUARE)]), 0) is None
