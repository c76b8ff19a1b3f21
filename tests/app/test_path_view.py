"""The path view driven as a user would: real mouse and key events at on-screen positions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QApplication

from app.document import Document
from app.views.path_view import PathView
from app.views.path_view.geometry import speed_along_path, tick_segments, unit_directions
from app.views.path_view.view import layers_for
from core.edits import ObjectEdit
from core.scene import Scene
from core.timing import EaseTiming
from tests.app._gui import log_set_data

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"


def _drag(qtbot, widget, start: QPoint, end: QPoint, steps: int = 6) -> None:
    """Press at start, move in steps (pyqtgraph drops moves closer than 10 ms), release."""
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    for i in range(1, steps + 1):
        qtbot.wait(15)
        qtbot.mouseMove(widget, start + (end - start) * (i / steps))
    qtbot.wait(15)
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=end)


def _view(qtbot, name: str, projection: str = "top", scene: str = "showcase.json") -> PathView:
    document = Document(Scene.load(EXAMPLES / scene))
    view = PathView(document)
    qtbot.addWidget(view)
    view.resize(640, 480)
    view.show()
    qtbot.waitExposed(view)
    document.set_selected_object(name)
    view.set_projection(projection)
    _settle(qtbot, view)
    return view


def _settle(qtbot, view: PathView) -> None:
    """Let the plot's layout and aspect-locked range settle (posted layout requests)."""
    previous = None
    for _ in range(20):
        qtbot.wait(10)
        now = (view.view_box.viewRange(), view.pixel_of([0.0, 0.0, 0.0]))
        if now == previous:
            return
        previous = now


def _document(view: PathView) -> Document:
    return view._document


def _points(view: PathView, name: str) -> np.ndarray:
    return np.array(_document(view).scene.objects[name].position.path.points)


def _pixel_to_data(view: PathView, pixel: QPoint) -> np.ndarray:
    scene = view.plot.mapToScene(pixel)
    data = view.view_box.mapSceneToView(scene)
    return np.array([data.x(), data.y()])


def test_dragging_a_control_point_moves_it_and_the_ticks_follow_live(qtbot):
    view = _view(qtbot, "glider", "top")
    document = _document(view)
    before = _points(view, "glider")
    ticks_before = view.tick_positions()
    length_before = view.length_label.text()
    start = view.pixel_of(before[3])
    end = start + QPoint(40, -30)
    _drag(qtbot, view.plot.viewport(), start, end)

    after = _points(view, "glider")
    expected = _pixel_to_data(view, end) - _pixel_to_data(view, start)
    assert after[3, 0] - before[3, 0] == pytest.approx(expected[0], abs=1e-9)
    assert after[3, 2] - before[3, 2] == pytest.approx(expected[1], abs=1e-9)
    assert after[3, 1] == before[3, 1], "a top-view drag keeps the height"
    np.testing.assert_array_equal(np.delete(after, 3, axis=0), np.delete(before, 3, axis=0))
    assert view.selected_point == 3

    ticks_after = view.tick_positions()
    assert ticks_after.shape == ticks_before.shape
    assert np.abs(ticks_after - ticks_before).max() > 0.1
    motion = document.scene.objects["glider"].position
    np.testing.assert_allclose(
        ticks_after, motion.position(document.scene.default_frames())[:, [0, 2]], atol=1e-9
    )
    assert view.length_label.text() != length_before
    assert f"{motion.length:.2f}" in view.length_label.text()

    assert document.undo_stack.count() == 1
    assert document.undo_stack.text(0) == "Move path point"
    document.undo()
    np.testing.assert_array_equal(_points(view, "glider"), before)
    np.testing.assert_allclose(view.tick_positions(), ticks_before, atol=0.0)
    assert view.length_label.text() == length_before


def test_two_drags_are_two_undo_steps(qtbot):
    view = _view(qtbot, "comet", "front")
    document = _document(view)
    points = _points(view, "comet")
    for index in (1, 2):
        start = view.pixel_of(points[index])
        _drag(qtbot, view.plot.viewport(), start, start + QPoint(0, 25))
    assert document.undo_stack.count() == 2
    moved = _points(view, "comet")
    assert moved[1, 1] < points[1, 1] and moved[2, 1] < points[2, 1], "down on screen is −y"
    document.undo()
    document.undo()
    np.testing.assert_array_equal(_points(view, "comet"), points)


def test_the_hover_search_rests_during_a_drag_and_resumes_after_it(qtbot, monkeypatch):
    view = _view(qtbot, "glider", "top")
    scene = view.plot.scene()
    searches = []
    near = type(scene).itemsNearEvent  # patched on the class: an instance patch makes a cycle

    def counted(self, *args, **kwargs):
        searches.append(1)
        return near(self, *args, **kwargs)

    monkeypatch.setattr(type(scene), "itemsNearEvent", counted)
    widget = view.plot.viewport()
    start = view.pixel_of(_points(view, "glider")[2])
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    for step in range(1, 8):
        qtbot.wait(15)
        qtbot.mouseMove(widget, start + QPoint(6 * step, 0))
    during = len(searches)
    assert scene.dragButtons and during <= 2  # only the moves before the drag began
    qtbot.wait(15)
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=start + QPoint(42, 0))
    qtbot.wait(15)
    qtbot.mouseMove(widget, start + QPoint(50, 10))
    assert len(searches) > during  # hovering works again


def test_escape_cancels_a_drag_without_an_undo_step(qtbot):
    view = _view(qtbot, "glider", "top")
    document = _document(view)
    before = _points(view, "glider")
    widget = view.plot.viewport()
    start = view.pixel_of(before[2])
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    for step in range(1, 4):
        qtbot.wait(15)
        qtbot.mouseMove(widget, start + QPoint(12 * step, 0))
    assert not np.array_equal(_points(view, "glider"), before), "the drag is live"
    qtbot.keyClick(view.plot, Qt.Key.Key_Escape)
    np.testing.assert_array_equal(_points(view, "glider"), before)
    qtbot.wait(15)
    qtbot.mouseMove(widget, start + QPoint(60, 0))
    qtbot.wait(15)
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=start + QPoint(60, 0))
    np.testing.assert_array_equal(_points(view, "glider"), before)
    assert document.undo_stack.count() == 0


def test_dragging_a_hermite_handle_sets_the_tangent(qtbot):
    view = _view(qtbot, "drone", "top")
    document = _document(view)
    path = document.scene.objects["drone"].position.path
    points, tangents = np.array(path.points), np.array(path.tangents)
    out_handle = points[1] + tangents[1] / 3.0
    start = view.pixel_of(out_handle)
    end = start + QPoint(20, 20)
    _drag(qtbot, view.plot.viewport(), start, end)
    moved = np.array(document.scene.objects["drone"].position.path.tangents)
    delta = _pixel_to_data(view, end) - _pixel_to_data(view, start)
    np.testing.assert_allclose(moved[1, [0, 2]] - tangents[1, [0, 2]], 3.0 * delta, atol=1e-9)
    assert moved[1, 1] == tangents[1, 1]
    np.testing.assert_array_equal(
        np.array(document.scene.objects["drone"].position.path.points), points
    )
    assert document.undo_stack.text(0) == "Move tangent"


def test_alt_click_adds_a_point_and_delete_removes_it(qtbot):
    view = _view(qtbot, "comet", "front")
    document = _document(view)
    before = _points(view, "comet")
    motion = document.scene.objects["comet"].position
    on_curve = motion.path.evaluate(1.5)  # the middle of segment 1
    click = view.pixel_of(on_curve)
    qtbot.mouseClick(
        view.plot.viewport(), Qt.MouseButton.LeftButton, Qt.KeyboardModifier.AltModifier, click
    )
    after = _points(view, "comet")
    assert after.shape[0] == before.shape[0] + 1
    np.testing.assert_allclose(after[2, :2], _pixel_to_data(view, click), atol=1e-9)
    # The depth is the curve's at the sample nearest the click (a pixel away from u = 1.5).
    assert after[2, 2] == pytest.approx(on_curve[2], abs=0.25), "depth taken from the curve"
    assert view.selected_point == 2
    assert document.undo_stack.text(0) == "Add path point"

    view.plot.setFocus()
    qtbot.keyClick(view.plot, Qt.Key.Key_Delete)
    np.testing.assert_array_equal(_points(view, "comet"), before)
    assert document.undo_stack.count() == 2
    assert view.selected_point is None


def test_a_click_on_the_position_marker_selects_the_point_under_it(qtbot):
    view = _view(qtbot, "glider", "front")
    document = _document(view)
    first = document.scene.objects["glider"].position.frame_range[0]
    document.set_current_frame(first)  # the glider on its first point, the marker over it
    points = _points(view, "glider")
    x, y = view.layers.marker.getData()
    assert view.layers.marker.isVisible()
    np.testing.assert_allclose([x[0], y[0]], points[0, :2], atol=1e-9)
    qtbot.mouseClick(view.plot.viewport(), Qt.MouseButton.LeftButton, pos=view.pixel_of(points[0]))
    assert view.selected_point == 0


def test_clicking_a_point_selects_it_and_delete_removes_that_one(qtbot):
    view = _view(qtbot, "glider", "front")
    document = _document(view)
    before = _points(view, "glider")
    qtbot.mouseClick(view.plot.viewport(), Qt.MouseButton.LeftButton, pos=view.pixel_of(before[4]))
    assert view.selected_point == 4
    qtbot.keyClick(view.plot, Qt.Key.Key_Delete)
    np.testing.assert_array_equal(_points(view, "glider"), np.delete(before, 4, axis=0))
    document.undo()
    np.testing.assert_array_equal(_points(view, "glider"), before)


def test_the_ticks_follow_an_ease_change(qtbot):
    view = _view(qtbot, "glider", "top")
    document = _document(view)
    before = view.tick_positions()
    document.set_timing("glider", EaseTiming("linear", 1.0, 240.0))
    after = view.tick_positions()
    motion = document.scene.objects["glider"].position
    np.testing.assert_allclose(
        after, motion.position(document.scene.default_frames())[:, [0, 2]], atol=1e-9
    )
    assert np.abs(after - before).max() > 0.1
    spacing = np.hypot(*np.diff(after, axis=0).T)
    assert spacing.std() < 0.05 * spacing.mean(), "linear timing: even spacing"


def test_projections_show_the_named_axes(qtbot):
    view = _view(qtbot, "glider", "front")
    motion = _document(view).scene.objects["glider"].position
    frames = _document(view).scene.default_frames()
    for name, axes in (("top", [0, 2]), ("front", [0, 1]), ("side", [2, 1])):
        view.set_projection(name)
        assert view.projection == name
        np.testing.assert_allclose(view.tick_positions(), motion.position(frames)[:, axes])
        label = view.plot.getPlotItem().getAxis("bottom").labelText
        assert label == "xxz"[["top", "front", "side"].index(name)]


def test_equal_length_ticks_and_speed_colours_are_drawn_on_request(qtbot):
    view = _view(qtbot, "glider", "top")
    assert (
        view.equal_ticks_item.getData()[0] is None or len(view.equal_ticks_item.getData()[0]) == 0
    )
    centres = view.tick_positions()
    view.equal_ticks_box.setChecked(True)
    np.testing.assert_allclose(view.tick_positions(), centres, atol=1e-12)
    x, y = view.equal_ticks_item.getData()
    assert len(x) == 2 * 240
    anchors = np.column_stack([x[0::2], y[0::2]])
    gaps = np.hypot(*np.diff(anchors, axis=0).T)
    assert gaps.std() < 0.02 * gaps.mean(), "equal arc length: nearly equal chords"
    view.speed_colour_box.setChecked(True)
    assert "fast" in view.legend_label.text()
    visible = [c for c in view.layers.speed_curves if c.isVisible()]
    assert len(visible) >= 4, "a sine-with-cruise ease passes through many speeds"


def test_current_position_marker_follows_the_frame(qtbot):
    view = _view(qtbot, "glider", "front")
    document = _document(view)
    document.set_current_frame(120.0)
    x, y = view.layers.marker.getData()
    expected = document.scene.objects["glider"].position.position(120.0)
    assert (x[0], y[0]) == pytest.approx((expected[0], expected[1]))


def test_the_marker_includes_the_offset_tracks_and_follows_their_edits(qtbot):
    view = _view(qtbot, "bird", "front")  # "bird" bobs along its path with a "y" track
    document = _document(view)
    document.set_current_frame(60.0)
    bird = document.scene.objects["bird"]
    on_path = bird.position.position(60.0)
    bob = float(bird.tracks["y"].evaluate(60.0))
    assert abs(bob) > 0.1
    x, y = view.layers.marker.getData()
    assert (x[0], y[0]) == pytest.approx((on_path[0], on_path[1] + bob))
    document.insert_key("bird", "y", 60.0, bob + 2.0)  # an offset edit moves the marker only
    x, y = view.layers.marker.getData()
    assert (x[0], y[0]) == pytest.approx((on_path[0], on_path[1] + bob + 2.0))


def test_an_object_without_a_path_says_so(qtbot):
    view = _view(qtbot, "beacon")
    assert "no motion path" in view.title_label.text()
    assert "x/y/z tracks" in view.title_label.toolTip()
    assert len(view.tick_positions()) == 0
    assert not view.equal_ticks_box.isVisible()  # no ticks to space or colour
    _document(view).set_selected_object(None)
    assert "No object selected" in view.title_label.text()


def test_a_long_title_does_not_widen_the_view_but_the_name_stays_readable(qtbot):
    view = _view(qtbot, "glider")
    with_path = view.minimumSizeHint().width()
    _document(view).set_selected_object("beacon")
    QApplication.processEvents()
    assert view.minimumSizeHint().width() <= with_path  # the dock keeps its room for others
    _document(view).set_selected_object("glider")
    QApplication.processEvents()
    assert view.equal_ticks_box.isVisible()
    assert view.title_label.minimumWidth() >= view.title_label.fontMetrics().horizontalAdvance(
        "glider"
    )


def test_screenshot_of_the_showcase(qtbot, tmp_path):
    view = _view(qtbot, "glider", "top")
    view.equal_ticks_box.setChecked(True)
    image = view.grab().toImage()
    assert image.width() == 640
    colours = {image.pixelColor(x, y).rgb() for x in range(0, 640, 5) for y in range(40, 480, 5)}
    assert len(colours) > 10
    view.grab().save(str(tmp_path / "path_view.png"))


def test_tick_geometry_is_perpendicular_to_the_path():
    centres = np.array([[0.0, 0.0], [1.0, 0.0]])
    directions = unit_directions(np.array([[2.0, 0.0], [0.0, 0.0]]))
    np.testing.assert_array_equal(directions, [[1.0, 0.0], [1.0, 0.0]])
    ticks = tick_segments(centres, directions, 0.5)
    np.testing.assert_array_equal(ticks, [[0, -0.5], [0, 0.5], [1, -0.5], [1, 0.5]])
    one = tick_segments(centres, directions, -0.5, one_sided=True)
    np.testing.assert_array_equal(one, [[0, 0], [0, -0.5], [1, 0], [1, -0.5]])


def test_unit_directions_divide_each_row_by_its_length_with_or_without_zero_rows():
    rng = np.random.default_rng(7)
    vectors = rng.normal(size=(500, 2)) * rng.uniform(1e-6, 1e6, (500, 1))
    with_zeros = vectors.copy()
    with_zeros[[0, 17, 499]] = 0.0
    for rows in (vectors, with_zeros):
        norm = np.hypot(rows[:, 0], rows[:, 1])
        directions = unit_directions(rows)
        kept = norm > 0.0
        np.testing.assert_array_equal(directions[kept], rows[kept] / norm[kept, np.newaxis])
    np.testing.assert_array_equal(
        unit_directions(with_zeros)[[0, 17, 499]],
        with_zeros[[1, 18, 498]] / np.hypot(*with_zeros[[1, 18, 498]].T)[:, np.newaxis],
    )
    assert unit_directions(np.zeros((0, 2))).shape == (0, 2)


def test_speed_along_the_path_matches_the_timing():
    scene = Scene.load(EXAMPLES / "accelerate_then_stop.json")
    motion = scene.objects["puck"].position
    frames = np.linspace(22.0, 67.0, 46)
    u = np.asarray(motion.u_at(frames))
    np.testing.assert_allclose(speed_along_path(motion, u), motion.speed(frames), atol=2e-3)


def test_dragging_a_bezier_chain_anchor_carries_its_handles(qtbot):
    view = _view(qtbot, "shuttle", "top")
    document = _document(view)
    before = _points(view, "shuttle")
    start = view.pixel_of(before[3])
    end = start + QPoint(-30, 20)
    _drag(qtbot, view.plot.viewport(), start, end)
    after = _points(view, "shuttle")
    delta = _pixel_to_data(view, end) - _pixel_to_data(view, start)
    for i in (2, 3, 4):
        np.testing.assert_allclose(after[i, [0, 2]] - before[i, [0, 2]], delta, atol=1e-9)
    np.testing.assert_array_equal(after[[0, 1, 5, 6]], before[[0, 1, 5, 6]])
    assert document.undo_stack.count() == 1


def test_alt_click_on_a_bezier_chain_adds_an_anchor_with_handles(qtbot):
    view = _view(qtbot, "shuttle", "top")
    before = _points(view, "shuttle")
    on_curve = _document(view).scene.objects["shuttle"].position.path.evaluate(0.5)
    qtbot.mouseClick(
        view.plot.viewport(),
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.AltModifier,
        view.pixel_of(on_curve),
    )
    after = _points(view, "shuttle")
    assert after.shape[0] == before.shape[0] + 3
    assert view.selected_point == 3
    np.testing.assert_allclose(after[3, [0, 2]], on_curve[[0, 2]], atol=0.3)


def _count_calls(monkeypatch, view: PathView, names: tuple[str, ...]) -> dict[str, int]:
    """Count the calls of the view's drawing methods from now on."""
    calls = dict.fromkeys(names, 0)
    for name in names:
        method = getattr(view, name)

        def counted(*args, _name=name, _method=method):
            calls[_name] += 1
            return _method(*args)

        monkeypatch.setattr(view, name, counted)
    return calls


_LAYERS = ("_draw_controls", "_draw_curve", "_draw_ticks")


def test_an_edit_that_changes_neither_path_nor_timing_redraws_nothing(qtbot, monkeypatch):
    view = _view(qtbot, "glider", "top")
    document = _document(view)
    ticks = view.ticks_item.getData()[0]
    calls = _count_calls(monkeypatch, view, _LAYERS)
    key = ("glider", "bank")
    edit = document.begin_keys_edit("Move 1 key", [key])  # a key edit only
    for step in range(1, 4):
        edit.apply(lambda tracks, s=step: {key: tracks[key].move_keys([1], 0.0, 5.0 * s)})
    edit.commit()
    # a change of the shown object, with its path and timing as they were
    bank = ("bank", lambda obj: obj.tracks["bank"].move_keys([0], 0.0, 9.0))
    document.apply_edit("Bank", "glider", lambda obj: ObjectEdit.keys(bank[0], bank[1](obj)))
    assert calls == dict.fromkeys(_LAYERS, 0)
    assert view.ticks_item.getData()[0] is ticks


def test_an_ease_change_redraws_the_ticks_but_not_the_path(qtbot, monkeypatch):
    view = _view(qtbot, "glider", "top")
    curve = view.layers.curve.getData()[0]
    calls = _count_calls(monkeypatch, view, _LAYERS)
    _document(view).set_timing("glider", EaseTiming("linear", 1.0, 240.0))
    assert calls == {"_draw_controls": 0, "_draw_curve": 0, "_draw_ticks": 1}
    assert view.layers.curve.getData()[0] is curve


def test_the_view_range_and_axes_stay_put_during_a_drag(qtbot, monkeypatch):
    view = _view(qtbot, "glider", "top")
    item = view.plot.getPlotItem()
    labels = []
    monkeypatch.setattr(item, "setLabel", lambda *args, **kwargs: labels.append(args))
    shown = view.view_box.viewRange()
    points = _points(view, "glider")
    widget = view.plot.viewport()
    start = view.pixel_of(points[3])
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    for step in range(1, 6):
        qtbot.wait(15)
        qtbot.mouseMove(widget, start + QPoint(25 * step, 15 * step))  # towards the edge
        assert view.view_box.viewRange() == shown
    qtbot.wait(15)
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=start + QPoint(125, 75))
    assert not np.array_equal(_points(view, "glider"), points), "the drag moved the point"
    assert view.view_box.viewRange() == shown
    assert labels == [], "the axes keep their labels (a new one lays the axis out again)"
    view.set_projection("front")
    assert [args[:2] for args in labels] == [("bottom", "x"), ("left", "y")]


def test_what_an_edit_redraws_follows_the_parts_it_changed():
    path = layers_for({"path"})
    assert {"shape", "controls", "curve", "ticks", "marker"} <= path
    assert layers_for({"timing"}) == {"speed", "ticks", "marker"}, "the path stays as drawn"
    assert layers_for({"keys"}, ["bank"]) == frozenset()
    assert layers_for({"keys"}, ["y"]) == {"marker"}, "an offset track moves the marker"
    assert layers_for({"channels"}, ["x"]) == {"marker"}
    assert layers_for({"orientation", "scale", "parent"}) == frozenset()


def test_the_selected_point_follows_insertions_before_it_and_goes_with_its_point(qtbot):
    view = _view(qtbot, "glider", "front")
    document = _document(view)
    points = _points(view, "glider")
    qtbot.mouseClick(view.plot.viewport(), Qt.MouseButton.LeftButton, pos=view.pixel_of(points[4]))
    assert view.selected_point == 4
    document.add_path_point("glider", 1, 0.5 * (points[0] + points[1]))
    assert view.selected_point == 5, "the same point, one further along"
    document.undo()
    assert view.selected_point == 4
    document.delete_path_point("glider", 4)
    assert view.selected_point is None


def test_delete_and_escape_are_left_to_the_window_when_they_do_nothing_here(qtbot):
    view = _view(qtbot, "glider", "front")
    for key in (Qt.Key.Key_Delete, Qt.Key.Key_Escape, Qt.Key.Key_Home):
        event = QKeyEvent(QEvent.Type.ShortcutOverride, key, Qt.KeyboardModifier.NoModifier)
        QApplication.sendEvent(view.plot.viewport(), event)
        assert event.isAccepted() == (key == Qt.Key.Key_Home), key
    points = _points(view, "glider")
    qtbot.mouseClick(view.plot.viewport(), Qt.MouseButton.LeftButton, pos=view.pixel_of(points[4]))
    event = QKeyEvent(
        QEvent.Type.ShortcutOverride, Qt.Key.Key_Delete, Qt.KeyboardModifier.NoModifier
    )
    QApplication.sendEvent(view.plot.viewport(), event)
    assert event.isAccepted(), "a point is selected: Delete is the view's"


# Offscreen Qt cannot raise a popup or grab the keyboard for it; the menu still opens.
@pytest.mark.qt_log_ignore("This plugin does not support")
def test_the_context_menu_deletes_the_point_right_clicked_and_switches_projection(qtbot):
    view = _view(qtbot, "glider", "front")
    document = _document(view)
    before = _points(view, "glider")
    qtbot.mouseClick(view.plot.viewport(), Qt.MouseButton.RightButton, pos=view.pixel_of(before[6]))
    qtbot.waitUntil(view.menu.isVisible, timeout=2000)
    assert view.selected_point == 6, "a right-click selects the point under it"
    texts = [action.text() for action in view.menu.actions() if action.text()]
    assert texts == [
        "Delete point",
        "Frame path",
        "Draw path",
        "Finish path",
        "Remove path",
        "Kind",
        "Projection",
    ]
    assert view.menu.kind_actions["catmull-rom"].isChecked()
    assert view.key_actions.by_name["delete"].isEnabled()
    assert view.key_actions.by_name["remove_path"].isEnabled()
    assert not view.key_actions.by_name["finish"].isEnabled(), "no drawing to finish"
    assert view.menu.projection_actions["front"].isChecked()
    view.key_actions.by_name["delete"].trigger()
    view.menu.close()
    np.testing.assert_array_equal(_points(view, "glider"), np.delete(before, 6, axis=0))
    assert document.undo_stack.text(0) == "Delete path point"
    view.menu.projection_actions["side"].trigger()
    assert view.projection == "side"


# --- retiming by dragging a frame tick ---------------------------------------------------------


def _tick_pixel(view: PathView, frame: float) -> QPoint:
    motion = _document(view).path_motion(view._object)
    return view.pixel_of(motion.position(frame))


def _path_pixel(view: PathView, name: str, fraction: float) -> QPoint:
    motion = _document(view).scene.objects[name].position
    u = motion.table.u_at_length(fraction * motion.length)
    return view.pixel_of(motion.path.evaluate(u))


def _clear_frame(view: PathView, name: str, candidates) -> float:
    """The first candidate frame whose tick is more than 15 px from every control point (a press
    on a point drags the point) and 3 px from the ticks of frames 5 or more away (where the
    object stands still or the path crosses itself, a press could take the other tick)."""
    from core.paths import control_points

    document = _document(view)
    path = document.scene.objects[name].position.path
    points = [view.pixel_of(p) for p in control_points(path).points]
    first, last = document.scene.frame_range
    for frame in candidates:
        tick = _tick_pixel(view, frame)
        others = [
            _tick_pixel(view, f) for f in range(int(first), int(last) + 1) if abs(f - frame) >= 5
        ]
        if all((tick - p).manhattanLength() > 15 for p in points) and all(
            (tick - p).manhattanLength() > 3 for p in others
        ):
            return float(frame)
    raise AssertionError("no frame clear of the control points")


def _press_move(qtbot, widget, start: QPoint, end: QPoint, steps: int = 6) -> None:
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    for i in range(1, steps + 1):
        qtbot.wait(15)
        qtbot.mouseMove(widget, start + (end - start) * (i / steps))


def test_dragging_a_frame_tick_along_the_path_retimes_that_frame_keeping_the_ease(qtbot):
    view = _view(qtbot, "glider", "top")
    document = _document(view)
    motion = document.scene.objects["glider"].position
    frame = _clear_frame(view, "glider", range(100, 200, 7))
    here = float(motion.distance(frame)) / motion.length
    start = _tick_pixel(view, frame)
    end = _path_pixel(view, "glider", here + 0.04)
    ticks_before = view.tick_positions()
    _drag(qtbot, view.plot.viewport(), start, end)
    after = document.scene.objects["glider"].position
    assert document.undo_stack.count() == 1
    assert document.undo_stack.undoText() == f"Retime frame {frame:g}"
    assert isinstance(after.timing, EaseTiming) and after.timing.kind == "sine_cruise"
    assert after.timing.frame_range == (1.0, 240.0)
    # the object is where the tick was dropped at that frame (the pointer was on the path)
    dropped = view.pixel_of(after.position(frame)) - end
    assert abs(dropped.x()) <= 2 and abs(dropped.y()) <= 2
    assert float(after.distance(frame)) / after.length > here + 0.03
    # the other ticks followed: the drawn ticks are the new timing's
    assert not np.allclose(view.tick_positions(), ticks_before)
    view.grab().save("/tmp/shots/path_retime.png")
    document.undo()
    assert document.scene.objects["glider"].position.timing == motion.timing


def test_esc_during_a_tick_drag_restores_the_timing(qtbot):
    view = _view(qtbot, "shuttle", "top")
    document = _document(view)
    before = document.scene.objects["shuttle"].position.timing
    start = _tick_pixel(view, _clear_frame(view, "shuttle", range(120, 200, 7)))
    _press_move(qtbot, view.plot.viewport(), start, _path_pixel(view, "shuttle", 0.35))
    assert document.scene.objects["shuttle"].position.timing != before
    # the retimed frame is marked where the object now is at that frame
    marked = view.layers.retimed.getData()
    assert len(marked[0]) == 1 and view.layers.retimed.isVisible()
    view.grab().save("/tmp/shots/path_retime_live.png")
    qtbot.keyClick(view.plot, Qt.Key.Key_Escape)
    assert document.scene.objects["shuttle"].position.timing == before
    assert len(view.layers.retimed.getData()[0]) == 0
    assert not view.layers.retimed.isVisible()  # nothing to mark: not painted
    qtbot.mouseRelease(view.plot.viewport(), Qt.MouseButton.LeftButton)
    assert document.undo_stack.count() == 0


def test_a_tick_drag_on_a_distance_time_track_adds_its_key_at_that_frame(qtbot):
    view = _view(qtbot, "balloon", "top")
    document = _document(view)
    track = document.scene.objects["balloon"].position.timing.track
    frames_before = np.array(track.frames)
    frame = _clear_frame(view, "balloon", range(60, 200, 7))
    assert frame not in frames_before
    motion = document.scene.objects["balloon"].position
    here = float(motion.distance(frame)) / motion.length
    end = _path_pixel(view, "balloon", here - 0.05)
    _drag(qtbot, view.plot.viewport(), _tick_pixel(view, frame), end)
    after = document.scene.objects["balloon"].position
    keys = after.timing.track.frames
    assert len(keys) == len(frames_before) + 1
    # The key goes at the frame of the tick pressed: where ticks lie a pixel apart, that may be
    # the neighbour of the frame aimed at.
    (added,) = set(keys.tolist()) - set(frames_before.tolist())
    assert abs(added - frame) <= 1
    dropped = view.pixel_of(after.position(added)) - end
    assert abs(dropped.x()) <= 2 and abs(dropped.y()) <= 2
    np.testing.assert_array_equal(track.frames, frames_before)  # the old timing's track kept


def test_a_tick_drag_on_position_time_pairs_is_refused_with_the_reason(qtbot):
    view = _view(qtbot, "cart", "top")
    document = _document(view)
    before = document.scene.objects["cart"].position.timing
    frame = _clear_frame(view, "cart", range(100, 200, 7))
    _drag(qtbot, view.plot.viewport(), _tick_pixel(view, frame), _path_pixel(view, "cart", 0.2))
    assert document.scene.objects["cart"].position.timing == before
    assert document.undo_stack.count() == 0
    assert "position-time pairs" in view.length_label.text()


def test_ticks_and_tangent_lines_drawn_as_lines_have_the_pixels_of_one_path_of_them(qtbot):
    import pyqtgraph as pg

    view = _view(qtbot, "drone", "top")
    view.equal_ticks_box.setChecked(True)
    layers = view.layers
    for item in (layers.ticks, layers.equal_ticks, layers.tangent_lines):
        assert item.opts["segmentedLineMode"] == "on" and len(item.getData()[0]) > 0
        x, y = item.getData()
        as_path = pg.PlotCurveItem(x, y, pen=item.opts["pen"], connect="pairs")
        as_path.opts["segmentedLineMode"] = "off"
        as_path.setZValue(item.zValue())
        drawn = view.plot.grab().toImage()
        item.hide()
        view.plot.addItem(as_path)
        reference = view.plot.grab().toImage()
        view.plot.removeItem(as_path)
        item.show()
        assert drawn == reference
        blank = view.plot.grab().toImage()
        item.hide()
        assert view.plot.grab().toImage() != blank, "the layer draws something"
        item.show()


def test_layers_with_nothing_to_show_are_emptied_once_not_on_every_drag_step(qtbot, monkeypatch):
    view = _view(qtbot, "shuttle", "top")  # a Bézier chain: a control polygon, no tangents
    layers = view.layers
    assert len(layers.polygon.getData()[0]) > 0
    _document(view).set_selected_object("glider")  # Catmull-Rom: neither polygon nor tangents
    _settle(qtbot, view)
    for item in (layers.polygon, layers.handles, layers.tangent_lines, layers.equal_ticks):
        x = item.getData()[0]
        assert x is None or len(x) == 0
    cleared = []
    for item in (layers.polygon, layers.handles, layers.tangent_lines, layers.equal_ticks):
        monkeypatch.setattr(item, "setData", lambda *a, _i=item, **k: cleared.append(_i))
    points = _points(view, "glider")
    start = view.pixel_of(points[2])
    _drag(qtbot, view.plot.viewport(), start, start + QPoint(30, 20))
    assert not np.array_equal(_points(view, "glider"), points)
    assert cleared == []


def test_tick_grips_take_the_presses_a_scatter_of_the_same_grips_would(qtbot):
    """The grips are hit-tested from arrays: the oracle is a scatter item of unseen 10-px
    symbols (what they were) over the same centres, asked at pixels around the ticks, at two
    zooms (the reach in data units follows the zoom)."""
    import pyqtgraph as pg
    from PySide6.QtCore import QPointF

    view = _view(qtbot, "glider", "top")
    grips = view.layers.tick_grips
    x, y = grips.getData()
    assert len(x) == len(view._document.scene.default_frames()) > 100
    oracle = pg.ScatterPlotItem(pxMode=True, size=10, pen=None, brush=pg.mkBrush(0, 0, 0, 0))
    oracle.setData(pos=np.column_stack([x, y]))
    view.plot.addItem(oracle)
    rng = np.random.default_rng(7)
    for zoom in (1.0, 0.25):
        view.view_box.scaleBy((zoom, zoom))
        _settle(qtbot, view)
        rect, expected = grips.boundingRect(), oracle.boundingRect()
        for got, want in zip(rect.getRect(), expected.getRect(), strict=True):
            assert got == pytest.approx(want, rel=1e-9, abs=1e-9)
        (px, py) = (v.length() for v in grips.pixelVectors())
        picks = rng.choice(len(x), 60)
        offsets = rng.uniform(-9.0, 9.0, (60, 2))
        hits = 0
        for index, (dx, dy) in zip(picks, offsets, strict=True):
            at = QPointF(x[index] + dx * px, y[index] + dy * py)
            spots = oracle.pointsAt(at)
            want = int(spots[0].index()) if len(spots) else None
            assert grips.index_at(at) == want
            hits += want is not None
        assert 10 < hits < 60  # both sides of the edge were asked
    view.plot.removeItem(oracle)
    grips.setData()
    assert len(grips.getData()[0]) == 0 and grips.index_at(QPointF(x[0], y[0])) is None


def test_a_copy_with_the_same_path_shown_next_leaves_every_layer_as_it_is(qtbot, monkeypatch):
    """Duplicating the shown object shows the copy: its path, ticks and points are those drawn
    already, so no layer is set again (nor repainted), and the plot's pixels are the same; an
    edit of the copy's path then redraws."""
    view = _view(qtbot, "glider", "top")
    document = _document(view)
    layers = view.layers
    items = [
        layers.curve,
        *layers.speed_curves,
        layers.polygon,
        layers.tangent_lines,
        layers.ticks,
        layers.equal_ticks,
        layers.tick_grips,
        layers.handles,
        layers.points,
    ]
    before = view.plot.grab().toImage()
    set_again = log_set_data(monkeypatch, items)
    for item in (layers.points, layers.handles):  # points moved in place count as set again
        moved = item.move_points
        monkeypatch.setattr(
            item, "move_points", lambda *a, _i=item, _f=moved: set_again.append(_i) or _f(*a)
        )
    (copy,) = document.duplicate_objects(["glider"])
    _settle(qtbot, view)
    assert view._object == copy and view.title_label.text() == f"<b>{copy}</b>"
    assert set_again == []
    assert view.plot.grab().toImage() == before
    points = _points(view, copy)
    document.move_path_point(copy, 2, points[2] + np.array([1.0, 2.0, 0.0]))
    assert layers.points in set_again and layers.curve in set_again
    assert view.plot.grab().toImage() != before


def test_a_drag_repaints_the_point_fields_not_the_view_behind_them(qtbot):
    """The selected point's x, y, z change every drag step: their row is opaque, so the view
    (and the dock it sits in) is not repainted under them; the plot and the fields are."""
    from tests.app._gui import PaintLog

    view = _view(qtbot, "glider", "top")
    start = view.pixel_of(_points(view, "glider")[3])
    viewport = view.plot.viewport()
    qtbot.mousePress(viewport, Qt.MouseButton.LeftButton, pos=start)
    qtbot.wait(15)
    qtbot.mouseMove(viewport, start + QPoint(4, -4))
    qtbot.wait(15)
    QApplication.processEvents()
    paints = PaintLog(view, viewport, *view.point_spins)
    for i in range(2, 5):
        qtbot.mouseMove(viewport, start + QPoint(4 * i, -4 * i))
        qtbot.wait(15)
        QApplication.processEvents()
    paints.stop()
    qtbot.mouseRelease(viewport, Qt.MouseButton.LeftButton, pos=start + QPoint(16, -16))
    x, _, z = view.point_spins
    assert paints.count(viewport) >= 3 and paints.count(x) >= 3 and paints.count(z) >= 3
    assert paints.count(view) == 0
