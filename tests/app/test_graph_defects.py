"""Issue 10 §4's graph-editor defects, each driven through the real widgets: one colour rule for
the outliner and the graph editor, wheel zoom held to sane spans (an axis zooms alone), Home on
single-key tracks, I and Delete from the channel list, the frame label at sub-frames."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPointF, Qt
from PySide6.QtWidgets import QApplication

from app.document import Document
from app.views.graph_editor import GraphEditor
from app.views.graph_editor.editor import FRAME_SPANS, VALUE_SPANS
from app.views.outliner import Outliner
from core.scene import Scene, SceneObject
from core.track import Track
from tests.app._gui import send_wheel


def _scene() -> Scene:
    def keys() -> Track:
        return Track.from_keys([1.0, 11.0, 21.0], [0.0, 5.0, 2.0])

    ball = SceneObject("ball", tracks={"x": keys(), "bank": keys(), "y": keys(), "wob": keys()})
    cube = SceneObject("cube", tracks={"bank": keys(), "z": keys(), "x": keys()})
    return Scene(frame_range=(1.0, 48.0), objects=[ball, cube])


def _editor(qtbot, document: Document) -> GraphEditor:
    editor = GraphEditor(document)
    qtbot.addWidget(editor)
    editor.resize(900, 480)
    editor.show()
    qtbot.waitExposed(editor)
    editor.frame_all()
    QApplication.processEvents()
    return editor


@pytest.fixture
def both(qtbot) -> tuple[Document, GraphEditor]:
    document = Document(_scene())
    document.set_selected_objects(["ball", "cube"])
    return document, _editor(qtbot, document)


def test_the_outliner_and_the_graph_editor_colour_every_track_alike(qtbot, both):
    document, editor = both
    outliner = Outliner(document)
    qtbot.addWidget(outliner)
    listed = editor.listed_tracks()
    assert len(listed) == 7
    for obj, channel in listed:
        row = outliner.track_item(obj, channel)
        assert row is not None
        assert row.foreground(0).color().name() == editor.channel_list.colour((obj, channel))
    colour = editor.channel_list.colour
    assert colour(("ball", "x")) == colour(("cube", "x"))  # x/y/z keep their axis colours
    assert colour(("ball", "bank")) != colour(("ball", "wob"))
    # Listing one object alone does not change its colours (they depend on the object only).
    before = {key: colour(key) for key in listed if key[0] == "cube"}
    document.set_selected_objects(["cube"])
    assert {key: editor.channel_list.colour(key) for key in editor.listed_tracks()} == before


def _spans(editor: GraphEditor) -> tuple[float, float]:
    (x0, x1), (y0, y1) = editor.view_box.viewRange()
    return x1 - x0, y1 - y0


def test_wheel_zoom_stops_at_the_fewest_and_most_frames_and_values(both):
    _, editor = both
    viewport = editor.plot.viewport()
    centre = QPointF(editor.view_to_widget(11.0, 2.0))
    for _ in range(200):
        send_wheel(viewport, centre, 10)
    frames, values = _spans(editor)
    assert frames == pytest.approx(FRAME_SPANS[0]) and values == pytest.approx(VALUE_SPANS[0])
    low, high = editor.view_box.viewRange()[0]
    pointer = editor.view_box.mapSceneToView(editor.plot.mapToScene(centre.toPoint())).x()
    assert low <= pointer <= high  # zoomed about the pointer
    for _ in range(400):
        send_wheel(viewport, centre, -10)
    frames, values = _spans(editor)
    assert frames == pytest.approx(FRAME_SPANS[1]) and values == pytest.approx(VALUE_SPANS[1])
    editor.frame_all()
    assert editor.track_item("x", "ball").samples[0].size > 0  # the curve is drawn again


def test_wheel_over_an_axis_zooms_that_axis_alone(both):
    _, editor = both
    frames, values = _spans(editor)
    plot = editor.plot
    box = editor.view_box.sceneBoundingRect()  # the axes' own rectangles span their grids
    on_left = plot.mapFromScene(QPointF(box.left() - 12.0, box.center().y()))
    send_wheel(plot.viewport(), QPointF(on_left), 3)
    after = _spans(editor)
    assert after[0] == pytest.approx(frames) and after[1] < values * 0.95
    on_bottom = plot.mapFromScene(QPointF(box.center().x(), box.bottom() + 10.0))
    send_wheel(plot.viewport(), QPointF(on_bottom), 3)
    last = _spans(editor)
    assert last[1] == pytest.approx(after[1]) and last[0] < frames * 0.95


def test_home_on_single_key_tracks_frames_the_scene_range(qtbot):
    single = SceneObject("dot", tracks={"x": Track.from_keys([12.0], [3.0])})
    document = Document(Scene(frame_range=(1.0, 120.0), objects=[single]))
    document.set_selected_object("dot")
    editor = _editor(qtbot, document)
    editor.view_box.setRange(xRange=(500.0, 501.0), padding=0.0)
    qtbot.keyClick(editor.plot, Qt.Key.Key_Home)
    (x0, x1), (y0, y1) = editor.view_box.viewRange()
    assert x0 <= 1.0 and x1 >= 120.0 and x1 - x0 < 140.0
    assert y0 < 3.0 < y1


def test_i_and_delete_work_while_the_channel_list_has_the_focus(qtbot, both):
    document, editor = both
    rows = editor.channel_list
    rows.setFocus()
    row = next(
        rows.topLevelItem(i)
        for i in range(rows.topLevelItemCount())
        if rows.topLevelItem(i).data(0, Qt.ItemDataRole.UserRole) == ("cube", "bank")
    )
    rows.setCurrentItem(row)
    document.set_current_frame(30.0)
    qtbot.keyClick(rows, Qt.Key.Key_I)
    track = document.track("cube", "bank")
    assert list(track.frames) == [1.0, 11.0, 21.0, 30.0]
    assert len(document.track("ball", "bank")) == 3  # only the chosen row was keyed
    document.set_selected_keys({("cube", "bank"): {1}})
    rows.setFocus()
    qtbot.keyClick(rows, Qt.Key.Key_Delete)
    assert list(document.track("cube", "bank").frames) == [1.0, 21.0, 30.0]


def test_the_frame_label_shows_a_sub_frame(both):
    document, editor = both
    document.set_current_frame(33.5)
    assert editor.frame_line.label.toPlainText() == "33.5"
    document.set_current_frame(34.0)
    assert editor.frame_line.label.toPlainText() == "34"
