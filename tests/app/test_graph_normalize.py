"""Normalized and stacked drawing in the graph editor (Blender's Normalize): each curve drawn
scaled to −1…1 or in a band of its own, while drags, boxes and pins still change real values."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QAction, QMouseEvent
from PySide6.QtWidgets import QApplication

from app.views.graph_editor import GraphEditor
from app.views.graph_editor.normalize import BAND, IDENTITY, ValueMap, maps, normalization
from core.scene import Scene, SceneObject
from core.track import Track
from tests.app._gui import shown_graph_editor

X, BANK = ("ball", "x"), ("ball", "bank")
LEFT = Qt.MouseButton.LeftButton
NO_MOD = Qt.KeyboardModifier.NoModifier


# --- the maps, Qt-free ---------------------------------------------------------------------------


def test_a_linear_track_is_drawn_from_minus_one_to_one():
    track = Track.from_keys([0.0, 10.0, 20.0], [40.0, 100.0, 70.0], interpolation="linear")
    value_map = normalization(track)
    assert value_map.scale == pytest.approx(2.0 / 60.0)
    drawn = value_map.drawn(np.array([40.0, 100.0, 70.0]))
    assert drawn == pytest.approx([-1.0, 1.0, 0.0], abs=1e-12)
    assert value_map.value(0.0) == pytest.approx(70.0)
    assert value_map.value_offset(1.0) == pytest.approx(30.0)


def test_a_flat_track_is_drawn_at_zero_unscaled():
    track = Track.from_keys([0.0, 10.0], [3.5, 3.5], interpolation="linear")
    assert normalization(track) == ValueMap(1.0, -3.5)


@settings(max_examples=60, deadline=None)
@given(
    values=st.lists(
        st.floats(-1e4, 1e4, allow_nan=False, allow_infinity=False), min_size=2, max_size=12
    )
)
def test_every_normalized_bezier_curve_spans_exactly_minus_one_to_one(values):
    frames = np.arange(len(values), dtype=np.float64) * 3.0
    track = Track.from_keys(frames, values)
    (_, low), (_, high) = track.bounds()
    value_map = normalization(track)
    assert value_map.scale > 0.0
    if high - low > 1e-9 * max(1.0, abs(low), abs(high)):
        assert value_map.drawn(low) == pytest.approx(-1.0, abs=1e-9)
        assert value_map.drawn(high) == pytest.approx(1.0, abs=1e-9)
        # The evaluated curve between the keys stays inside −1…1 (the bounds sample it).
        t = np.linspace(frames[0], frames[-1], 97)
        drawn = value_map.drawn(np.asarray(track.evaluate(t)))
        assert drawn.min() >= -1.0 - 1e-2 and drawn.max() <= 1.0 + 1e-2
    # value() undoes drawn() (the drags' way back)
    assert value_map.value(value_map.drawn(values[0])) == pytest.approx(values[0], abs=1e-6)


def test_stacked_bands_go_down_from_the_first_track_and_fixed_maps_are_kept():
    a = Track.from_keys([0.0, 1.0], [0.0, 10.0], interpolation="linear")
    b = Track.from_keys([0.0, 1.0], [5.0, 6.0], interpolation="linear")
    tracks = {("o", "a"): a, ("o", "b"): b}
    assert maps(tracks, "off") == dict.fromkeys(tracks, IDENTITY)
    stacked = maps(tracks, "stacked", order=[("o", "b"), ("o", "a")])
    assert stacked[("o", "b")].drawn(6.0) == pytest.approx(1.0)
    assert stacked[("o", "a")].drawn(10.0) == pytest.approx(1.0 - BAND)
    assert stacked[("o", "a")].drawn(0.0) == pytest.approx(-1.0 - BAND)
    kept = ValueMap(3.0, 1.0)
    assert maps(tracks, "normalize", fixed={("o", "a"): kept})[("o", "a")] == kept
    with pytest.raises(ValueError, match="mode: expected one of off, normalize, stacked"):
        maps(tracks, "sideways")


# --- in the editor -------------------------------------------------------------------------------


def _scene() -> Scene:
    x = Track.from_keys([1.0, 11.0, 21.0], [0.0, 50.0, 20.0], interpolation="linear")
    bank = Track.from_keys([1.0, 21.0], [-0.2, 0.3], interpolation="linear")
    ball = SceneObject("ball", tracks={"x": x, "bank": bank})
    return Scene(frame_range=(1.0, 30.0), objects=[ball])


@pytest.fixture
def editor(qtbot) -> GraphEditor:
    return shown_graph_editor(qtbot, _scene(), "ball")


def _send(editor, kind, pixel: QPoint, button=LEFT, buttons=LEFT, modifiers=NO_MOD) -> None:
    viewport = editor.plot.viewport()
    event = QMouseEvent(
        kind, QPointF(pixel), QPointF(viewport.mapToGlobal(pixel)), button, buttons, modifiers
    )
    QApplication.sendEvent(viewport, event)


def _drag(qtbot, editor, start: QPoint, end: QPoint, modifiers=NO_MOD) -> None:
    _send(editor, QEvent.Type.MouseButtonPress, start, modifiers=modifiers)
    for i in range(1, 7):
        qtbot.wait(15)
        point = start + (end - start) * (i / 6)
        _send(editor, QEvent.Type.MouseMove, point, Qt.MouseButton.NoButton, modifiers=modifiers)
    qtbot.wait(15)
    _send(editor, QEvent.Type.MouseButtonRelease, end, buttons=Qt.MouseButton.NoButton,
          modifiers=modifiers)  # fmt: skip


def _key_pixel(editor: GraphEditor, key, index: int) -> QPoint:
    track = editor.document.track(*key)
    drawn = editor.value_map(key).drawn(float(track.values[index]))
    return editor.view_to_widget(float(track.frames[index]), float(drawn))


def test_the_normalize_action_draws_every_curve_in_minus_one_to_one(qtbot, editor):
    action = editor.findChild(QAction, "normalize")
    assert action is editor.normalize_action and action.isCheckable()
    assert action in editor.view_menu.actions()
    action.trigger()
    assert editor.value_mode == "normalize"
    for key in (X, BANK):
        item = editor.track_item(key[1])
        frames, values = item.samples
        drawn = editor.value_map(key).drawn(values[(frames >= 1.0) & (frames <= 21.0)])
        assert drawn.min() == pytest.approx(-1.0) and drawn.max() == pytest.approx(1.0)
    (_, _), (y0, y1) = editor.view_box.viewRange()
    assert -1.3 < y0 < -1.0 and 1.0 < y1 < 1.3  # the values framed
    # The item hit-tests where it draws: the x key at 50 sits at the top.
    hit = editor._hit(editor.plot.mapToScene(_key_pixel(editor, X, 1)))
    assert hit is not None and (hit.track, hit.index) == (X, 1)
    editor.grab().save("/tmp/ge/normalized.png")
    action.trigger()
    assert editor.value_mode == "off" and editor.value_map(X) == IDENTITY


def test_a_drag_in_normalized_view_changes_the_real_value_by_the_drawn_offset(qtbot, editor):
    editor.set_normalized(True)
    QApplication.processEvents()  # the axis' new label lays the plot out again
    editor.set_snapping("none")
    document = editor.document
    scale = editor.value_map(X).scale
    start = _key_pixel(editor, X, 1)
    end = start + QPoint(0, 60)
    drawn_dy = editor.view_box.mapSceneToView(editor.plot.mapToScene(end)).y() - (
        editor.view_box.mapSceneToView(editor.plot.mapToScene(start)).y()
    )
    _drag(qtbot, editor, start, end)
    assert document.track(*X).values[1] == pytest.approx(50.0 + drawn_dy / scale, abs=1e-9)
    assert document.track(*X).frames[1] == pytest.approx(11.0)
    assert document.undo_stack.count() == 1
    # Auto-normalize measured again after the drag: the curve spans −1…1 again.
    (_, _), (_, high) = document.track(*X).bounds()
    assert editor.value_map(X).drawn(high) == pytest.approx(1.0)
    document.undo_stack.undo()
    assert document.track(*X).values[1] == 50.0
    assert editor.value_map(X).drawn(50.0) == pytest.approx(1.0)


def test_auto_normalize_off_keeps_the_normalization_of_the_start(qtbot, editor):
    editor.set_normalized(True)
    editor.set_auto_normalize(False)
    before = editor.value_map(X)
    editor.document.set_selected_keys({X: {1}})
    editor.document.delete_keys({X: {1}})
    assert editor.value_map(X) == before
    editor.auto_normalize_action.trigger()  # on again: measured now
    assert editor.auto_normalize and editor.value_map(X) != before


def test_a_box_in_normalized_view_picks_the_keys_drawn_inside_it(qtbot, editor):
    editor.set_normalized(True)
    QApplication.processEvents()
    # Around the top of the drawing (drawn 0.8 … 1.1): x's key 1 (50) and bank's key 1 (0.3).
    corner = editor.view_to_widget(0.0, 1.15)
    other = editor.view_to_widget(25.0, 0.8)
    _drag(qtbot, editor, corner, other)
    assert editor.document.selected_keys == {X: frozenset({1}), BANK: frozenset({1})}


def test_stacked_view_puts_each_curve_in_a_band_of_its_own(qtbot, editor):
    editor.stacked_action.trigger()
    QApplication.processEvents()
    assert editor.value_mode == "stacked"
    first, second = editor.visible_tracks()
    assert editor.value_map(first).drawn(50.0 if first == X else 0.3) == pytest.approx(1.0)
    top = 50.0 if second == X else 0.3
    assert editor.value_map(second).drawn(top) == pytest.approx(1.0 - BAND)
    (_, _), (y0, y1) = editor.view_box.viewRange()
    assert y0 < -1.0 - BAND and y1 > 1.0  # both bands framed
    editor.grab().save("/tmp/ge/stacked.png")
    # A key drag in the lower band changes that track's real value.
    editor.set_snapping("none")
    document = editor.document
    before = float(document.track(*second).values[0])
    scale = editor.value_map(second).scale
    start = _key_pixel(editor, second, 0)
    end = start + QPoint(0, -40)
    drawn_dy = editor.view_box.mapSceneToView(editor.plot.mapToScene(end)).y() - (
        editor.view_box.mapSceneToView(editor.plot.mapToScene(start)).y()
    )
    _drag(qtbot, editor, start, end)
    after = float(document.track(*second).values[0])
    assert after == pytest.approx(before + drawn_dy / scale, abs=1e-9)
    editor.stacked_action.trigger()
    assert editor.value_mode == "off"


def test_ghost_curves_are_drawn_with_their_tracks_normalization(qtbot, editor):
    editor.ghost_curves()
    editor.set_normalized(True)
    ghosts, _ = editor.copies.drawn()
    for key, item in ghosts.items():
        assert item.transform().m22() == pytest.approx(editor.value_map(key).scale)
        assert item.transform().dy() == pytest.approx(editor.value_map(key).offset)
