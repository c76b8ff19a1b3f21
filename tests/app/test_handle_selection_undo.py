"""Selected handles come back with undo and redo (``EditCommand`` keeps both selections), and a
drag's commit does not move them a second time: every edit's handles follow ``remapped_handles``
once, from the state at its start."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication

from app.document import Document
from app.views.graph_editor import GraphEditor
from core.scene import Scene, SceneObject
from core.track import Track

KEY = ("ball", "x")


def _document(count: int = 5) -> Document:
    frames = [1.0 + 4.0 * i for i in range(count)]
    values = [float((i * 7) % 5) for i in range(count)]
    ball = SceneObject("ball", tracks={"x": Track.from_keys(frames, values)})
    document = Document(Scene(frame_range=(1.0, 40.0), objects=[ball]))
    document.set_selected_object("ball")
    return document


def test_undo_of_deleted_keys_brings_back_their_selected_handles(qapp):
    document = _document()
    handles = {KEY: {(1, "left"), (3, "right")}}
    document.set_selection({KEY: {1}}, handles)
    document.delete_keys({KEY: {1}})
    assert document.selected_handles == {KEY: frozenset({(2, "right")})}
    document.undo_stack.undo()
    assert document.selected_keys == {KEY: frozenset({1})}
    assert document.selected_handles == {KEY: frozenset(handles[KEY])}
    document.undo_stack.redo()
    assert document.selected_handles == {KEY: frozenset({(2, "right")})}


def test_a_live_edit_moves_the_handles_once_at_its_commit(qapp):
    document = _document()
    document.set_selection({KEY: {0}}, {KEY: {(2, "left")}})
    edit = document.begin_keys_edit("Delete key", [KEY])
    edit.apply(lambda tracks: {KEY: tracks[KEY].delete_keys([0])})
    assert document.selected_handles == {KEY: frozenset({(1, "left")})}
    edit.commit()
    assert document.selected_handles == {KEY: frozenset({(1, "left")})}
    document.undo_stack.undo()
    assert document.selected_handles == {KEY: frozenset({(2, "left")})}


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    count=st.integers(3, 9),
    data=st.data(),
)
def test_delete_undo_redo_round_trips_both_selections(qapp, count, data):
    document = _document(count)
    rows = st.integers(0, count - 1)
    deleted = data.draw(st.sets(rows, min_size=1, max_size=count - 1))
    picked = data.draw(st.sets(st.tuples(rows, st.sampled_from(["left", "right"])), max_size=6))
    document.set_selection({KEY: deleted}, {KEY: picked})
    before = (document.selected_keys, document.selected_handles)
    document.delete_keys({KEY: deleted})
    kept = [i for i in range(count) if i not in deleted]  # old index of each new key
    expected = {(kept.index(i), side) for i, side in picked if i in kept}
    assert document.selected_handles == ({KEY: frozenset(expected)} if expected else {})
    after = (document.selected_keys, document.selected_handles)
    document.undo_stack.undo()
    assert (document.selected_keys, document.selected_handles) == before
    document.undo_stack.redo()
    assert (document.selected_keys, document.selected_handles) == after


def _press(widget, point: QPointF, kind: QEvent.Type, buttons) -> None:
    event = QMouseEvent(
        kind,
        point,
        QPointF(widget.mapToGlobal(point.toPoint())),
        Qt.MouseButton.LeftButton,
        buttons,
        Qt.KeyboardModifier.NoModifier,
    )
    QApplication.sendEvent(widget, event)


def test_in_the_graph_editor_a_clicked_handle_is_selected_again_after_undo(qtbot):
    document = _document()
    editor = GraphEditor(document)
    qtbot.addWidget(editor)
    editor.resize(900, 480)
    editor.show()
    qtbot.waitExposed(editor)
    editor.frame_all()
    document.set_selected_keys({KEY: {2}})  # its handles are drawn, pickable
    track = document.track(*KEY)
    handle = editor.view_to_widget(*track.left_handles[2])
    viewport = editor.plot.viewport()
    _press(viewport, QPointF(handle), QEvent.Type.MouseButtonPress, Qt.MouseButton.LeftButton)
    _press(viewport, QPointF(handle), QEvent.Type.MouseButtonRelease, Qt.MouseButton.NoButton)
    assert document.selected_handles == {KEY: frozenset({(2, "left")})}
    document.set_selection({KEY: {2}}, document.selected_handles)
    qtbot.keyClick(editor.plot, Qt.Key.Key_Delete)
    assert len(document.track(*KEY)) == 4 and document.selected_handles == {}
    document.undo_stack.undo()  # Edit ▸ Undo (the main window's)
    assert document.selected_handles == {KEY: frozenset({(2, "left")})}
    assert editor.track_item("x").selected_handles == frozenset({(2, "left")})
