"""The ease view driven as a user would: real mouse and key events at on-screen positions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QApplication

from app.document import Document
from app.views.ease_view import EaseView
from app.views.ease_view import view as ease_module
from app.views.ease_view.model import PRESETS
from app.views.ease_view.view import layers_for
from app.views.frame_axis import FrameAxis
from core.edits import ObjectEdit
from core.paths import move_point
from core.scene import Scene
from core.timing import EaseTiming, PairTiming, PathMotion
from tests.app._gui import log_set_data, send_wheel

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"


def _drag(qtbot, widget, start: QPoint, end: QPoint, steps: int = 6, modifier=None) -> None:
    """Press at start, move in steps (pyqtgraph drops moves closer than 10 ms), release."""
    modifier = Qt.KeyboardModifier.NoModifier if modifier is None else modifier
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, modifier, start)
    for i in range(1, steps + 1):
        qtbot.wait(15)
        qtbot.mouseMove(widget, start + (end - start) * (i / steps))
    qtbot.wait(15)
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, modifier, end)


def _settle(qtbot, view: EaseView) -> None:
    """Let the plots' layout settle (posted layout requests) before reading pixel positions."""
    previous = None
    for _ in range(20):
        qtbot.wait(10)
        now = (view.pixel_of(0.0, 0.0), view.pixel_of(50.0, 0.0, plot=0))
        if now == previous:
            return
        previous = now


def _view(qtbot, scene: Scene, name: str) -> EaseView:
    document = Document(scene)
    view = EaseView(document)
    qtbot.addWidget(view)
    view.resize(720, 420)
    view.show()
    qtbot.waitExposed(view)
    document.set_selected_object(name)
    _settle(qtbot, view)
    return view


def _puck_scene(timing=None) -> Scene:
    scene = Scene.load(EXAMPLES / "accelerate_then_stop.json")
    puck = scene.objects["puck"]
    if timing is not None:
        puck.position = PathMotion(puck.position.path, timing)
    return scene


def _timing(view: EaseView, name: str = "puck"):
    return view._document.scene.objects[name].position.timing


def _drag_line(qtbot, view: EaseView, name: str, to_frame: float, plot: int = 1) -> None:
    line = view.line(name, plot)
    assert line is not None, f"no line {name}"
    box = (view.distance_plot, view.speed_plot)[plot].getViewBox()
    (_, _), (low, high) = box.viewRange()
    value = 0.5 * (low + high)
    start = view.pixel_of(line.value(), value, plot)
    end = view.pixel_of(to_frame, value, plot)
    _drag(qtbot, view.plots.viewport(), start, end)


def test_the_lecture_problem_is_set_with_the_mouse(qtbot):
    scene = _puck_scene(EaseTiming("constant_acceleration", 1.0, 90.0, t1=0.25, t2=0.75))
    view = _view(qtbot, scene, "puck")
    document = view._document
    assert view.line_names() == ["start", "a", "b", "end"]
    _drag_line(qtbot, view, "start", 22.0)
    _drag_line(qtbot, view, "end", 67.0)
    _drag_line(qtbot, view, "a", 34.0)
    _drag_line(qtbot, view, "b", 34.0, plot=0)
    timing = _timing(view)
    assert (timing.kind, timing.start, timing.end) == ("constant_acceleration", 22.0, 67.0)
    assert timing.params["t1"] == pytest.approx(12.0 / 45.0, abs=1e-12)
    assert timing.params["t2"] == pytest.approx(12.0 / 45.0, abs=1e-12)
    path = scene.objects["puck"].position.path
    lecture = PathMotion(path, EaseTiming.from_speed_constraints(22, 34, 67))
    frames = np.linspace(1.0, 90.0, 357)
    np.testing.assert_allclose(
        scene.objects["puck"].position.position(frames), lecture.position(frames), atol=1e-9
    )
    assert "frame 34" in view.speed_label.text()
    assert document.undo_stack.count() == 4
    assert document.undo_stack.text(0) == "Change ease"


def test_dragging_an_ease_line_changes_the_position_at_the_current_frame(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    document = view._document
    document.set_current_frame(40.0)
    puck = document.scene.objects["puck"]
    before = puck.position.position(40.0)
    timing_before = _timing(view)
    assert timing_before.speed_constraints == (22.0, (34.0, 34.0), 67.0)
    _drag_line(qtbot, view, "a", 28.0)
    after = puck.position.position(40.0)
    assert not np.allclose(after, before)
    assert after[0] > before[0], "fastest earlier: further along at frame 40"
    timing = _timing(view)
    assert timing.speed_constraints == (22.0, (28.0, 34.0), 67.0), "left drag moves t1"
    assert document.undo_stack.count() == 1
    document.undo()
    assert _timing(view) == timing_before
    np.testing.assert_array_equal(puck.position.position(40.0), before)


def test_coincident_lines_split_by_the_drag_direction(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    _drag_line(qtbot, view, "a", 45.0)
    assert _timing(view).speed_constraints == (22.0, (34.0, 45.0), 67.0), "right drag moves t2"


def test_lines_snap_to_whole_frames_and_never_cross(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    _drag_line(qtbot, view, "end", 10.0)
    rest, (b1, b2), stop = _timing(view).speed_constraints
    # the stop stays two frames after the rest: the fastest frame a whole frame inside
    assert (rest, b1, b2, stop) == (22.0, 23.0, 23.0, 24.0)
    assert float(stop).is_integer()


def test_escape_cancels_a_line_drag(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    document = view._document
    before = _timing(view)
    line = view.line("end")
    widget = view.plots.viewport()
    start = view.pixel_of(line.value(), 0.2)
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    for step in range(1, 4):
        qtbot.wait(15)
        qtbot.mouseMove(widget, start + QPoint(15 * step, 0))
    assert _timing(view) != before, "the drag is live"
    qtbot.keyClick(view.plots, Qt.Key.Key_Escape)
    assert _timing(view) == before
    qtbot.wait(15)
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=start + QPoint(60, 0))
    assert _timing(view) == before
    assert document.undo_stack.count() == 0


def test_dragging_a_pair_frame_retimes_the_joint(qtbot):
    scene = Scene.load(EXAMPLES / "showcase.json")
    view = _view(qtbot, scene, "cart")
    assert view.line_names() == ["joint0", "joint1", "joint2", "joint3"]
    _drag_line(qtbot, view, "joint1", 100.0)
    timing = _timing(view, "cart")
    assert isinstance(timing, PairTiming)
    assert timing.frames == [1.0, 100.0, 160.0, 240.0]
    motion = scene.objects["cart"].position
    joint = motion.path.evaluate(1.0)
    np.testing.assert_allclose(motion.position(100.0), joint, atol=1e-9)
    assert view._document.undo_stack.text(0) == "Change timing"


def test_another_objects_timing_reuses_the_lines_and_draws_as_new_lines_would(qtbot):
    """Selecting an object of another timing restyles the lines there (only missing ones are
    made, surplus ones removed): the plots show what new lines would show, and a drag of a
    reused line moves the new parameter."""
    view = _view(qtbot, Scene.load(EXAMPLES / "showcase.json"), "glider")  # sine with cruise
    assert view.line_names() == ["start", "a", "b", "end"]
    first = view.line("start", 0), view.line("start", 1)
    for name, names in (
        ("cart", ["joint0", "joint1", "joint2", "joint3"]),
        ("comet", ["start", "end"]),
    ):
        view._document.set_selected_object(name)
        _settle(qtbot, view)
        assert view.line_names() == names
        assert (view.line(names[0], 0), view.line(names[0], 1)) == first  # the same lines
        lines = [i for i in view.speed_plot.items if hasattr(i, "restyle")]
        assert len(lines) == len(names)  # none left over from the longer timing
        reused = view.plots.grab().toImage()
        view.layers.lines.show([], view._x_range())  # every line dropped: new ones made
        view._redraw(ease_module.ALL_LAYERS)
        _settle(qtbot, view)
        assert view.line(names[0], 0) is not first[0]
        assert view.plots.grab().toImage() == reused, name
        first = view.line(names[0], 0), view.line(names[0], 1)
    view._document.set_selected_object("cart")
    _settle(qtbot, view)
    _drag_line(qtbot, view, "joint1", 100.0)
    assert _timing(view, "cart").frames == [1.0, 100.0, 160.0, 240.0]


def test_the_preset_selector_converts_the_timing(qtbot):
    scene = Scene.load(EXAMPLES / "showcase.json")
    view = _view(qtbot, scene, "comet")
    document = view._document
    box = view.preset_box
    assert box.currentData() == "linear"
    box.setFocus()
    seen = []
    for _ in range(len(PRESETS) - 1):
        qtbot.keyClick(box, Qt.Key.Key_Down)
        seen.append(type(_timing(view, "comet")).__name__)
        assert box.currentData() == list(PRESETS)[len(seen)]
    assert seen == [
        "EaseTiming",
        "EaseTiming",
        "EaseTiming",
        "TrackTiming",
        "PairTiming",
        "PairTiming",
    ]
    assert _timing(view, "comet").smooth
    assert document.undo_stack.count() == len(PRESETS) - 1
    assert document.undo_stack.text(0) == "Change ease"
    assert document.undo_stack.text(3) == "Change timing"


def test_current_frame_line_and_max_speed(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    view._document.set_current_frame(50.0)
    assert [line.value() for line in view.current_lines] == [50.0, 50.0]
    motion = view._document.scene.objects["puck"].position
    assert f"{motion.speed(34.0):.3g}" in view.speed_label.text()
    x, y = view.speed_curve.getData()
    np.testing.assert_allclose(y, motion.speed(x))
    x, y = view.distance_curve.getData()
    np.testing.assert_allclose(y, motion.timing.evaluate(x))


def test_an_object_without_a_path_says_so(qtbot):
    view = _view(qtbot, Scene.load(EXAMPLES / "showcase.json"), "beacon")
    assert "no motion path" in view.title_label.text()
    assert view.line_names() == []
    assert not view.preset_box.isEnabled()


def test_screenshot_of_the_lecture_problem(qtbot, tmp_path):
    view = _view(qtbot, _puck_scene(), "puck")
    image = view.grab().toImage()
    colours = {image.pixelColor(x, y).rgb() for x in range(0, 720, 5) for y in range(40, 420, 5)}
    assert len(colours) > 10
    view.grab().save(str(tmp_path / "ease_view.png"))


def test_dragging_a_custom_track_key_retimes_the_object(qtbot):
    scene = Scene.load(EXAMPLES / "showcase.json")
    view = _view(qtbot, scene, "balloon")
    document = view._document
    track = _timing(view, "balloon").track
    frames, values = np.array(track.frames), np.array(track.values)
    document.set_current_frame(100.0)
    before = scene.objects["balloon"].position.position(100.0)
    start = view.pixel_of(frames[1], values[1], plot=0)
    end = view.pixel_of(frames[1] + 20.0, values[1] + 0.2, plot=0)
    _drag(qtbot, view.plots.viewport(), start, end)
    moved = _timing(view, "balloon").track
    assert moved.frames[1] == 120.0, "snapped to a whole frame"
    assert moved.values[1] == pytest.approx(values[1] + 0.2, abs=0.02)
    np.testing.assert_array_equal(np.delete(moved.frames, 1), np.delete(frames, 1))
    assert not np.allclose(scene.objects["balloon"].position.position(100.0), before)
    assert document.undo_stack.count() == 1
    assert document.undo_stack.text(0) == "Move timing key"
    x, y = view.keys_item.getData()
    np.testing.assert_array_equal(x, moved.frames)
    np.testing.assert_array_equal(y, moved.values)
    document.undo()
    np.testing.assert_array_equal(_timing(view, "balloon").track.frames, frames)
    np.testing.assert_array_equal(scene.objects["balloon"].position.position(100.0), before)


def _accent_columns(image, y: float, x0: float = 0.0, x1: float | None = None) -> list[float]:
    """The x (logical pixels) along row y where the current-frame line (accent blue, perhaps
    blended with the background where antialiased) is drawn."""
    ratio = image.devicePixelRatio()
    row = round(y * ratio)
    end = image.width() if x1 is None else round(x1 * ratio)
    found = []
    for px in range(round(x0 * ratio), end):
        c = image.pixelColor(px, row)
        if c.blue() > 150 and c.blue() - c.red() > 90 and c.green() > 100:
            found.append(px / ratio)
    return found


def test_the_frame_axis_span_is_where_the_plots_draw_their_x_range(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    left, right = view.frame_axis_span()
    assert 40.0 < left < right <= view.width()  # right of the value axis, inside the view
    box = view.speed_plot.getViewBox()
    low, high = box.viewRange()[0]
    viewport = view.plots.viewport()
    for frame, x in ((low, left), (high, right)):
        assert viewport.mapTo(view, view.pixel_of(frame, 0.0)).x() == pytest.approx(x, abs=1.0)
    # What is drawn: the current-frame line sits where the span puts its frame, in both plots.
    frame = low + 0.3 * (high - low)
    view._document.set_current_frame(frame)
    qtbot.wait(10)
    image = view.grab().toImage()
    expected = left + (frame - low) / (high - low) * (right - left)
    for number, plot in enumerate((view.distance_plot, view.speed_plot)):
        y_low, y_high = plot.getViewBox().viewRange()[1]
        at = viewport.mapTo(view, view.pixel_of(frame, 0.5 * (y_low + y_high), plot=number))
        columns = _accent_columns(image, at.y(), left, right)
        assert columns, "the current-frame line is drawn"
        assert np.mean(columns) == pytest.approx(expected, abs=1.5)


def test_without_a_path_the_frame_axis_still_shows_the_scenes_range(qtbot):
    view = _view(qtbot, Scene.load(EXAMPLES / "showcase.json"), "glider")
    view._document.set_frame_range(500.0, 600.0)
    view._document.set_selected_object("beacon")  # no path to time
    low, high = view.distance_plot.getViewBox().viewRange()[0]
    assert low < 500.0 < 600.0 < high
    assert high - low < 1.1 * 100.0


def _count_samples(monkeypatch) -> list[int]:
    """Count the ease view's timing samplings (curve_samples) from now on."""
    calls = []
    sample = ease_module.curve_samples

    def counted(*args):
        calls.append(1)
        return sample(*args)

    monkeypatch.setattr(ease_module, "curve_samples", counted)
    return calls


def _exact_speed_range(view: EaseView) -> list[float]:
    top = float(np.max(view.speed_curve.getData()[1]))
    return [-0.04 * top, 1.08 * top]


def test_a_path_edit_rescales_the_speed_without_sampling_the_timing_again(qtbot, monkeypatch):
    view = _view(qtbot, _puck_scene(), "puck")
    document = view._document
    distance = view.distance_curve.getData()[1]
    samples = _count_samples(monkeypatch)
    points = np.array(document.scene.objects["puck"].position.path.points)
    last = len(points) - 1
    document.apply_edit(
        "Move path point",
        "puck",
        lambda obj: obj.set_path(*move_point(obj.position.path, last, 1.5 * points[last])),
    )
    assert samples == []
    assert view.distance_curve.getData()[1] is distance, "s(frame) is the same"
    motion = document.scene.objects["puck"].position
    x, y = view.speed_curve.getData()
    np.testing.assert_allclose(y, motion.speed(x))
    assert f"{motion.speed(34.0):.3g}" in view.speed_label.text()
    document.set_timing("puck", EaseTiming("sine", 1.0, 90.0))
    assert samples == [1], "a new timing is sampled"


def test_an_edit_of_another_track_leaves_the_view_alone(qtbot, monkeypatch):
    view = _view(qtbot, Scene.load(EXAMPLES / "showcase.json"), "glider")
    document = view._document
    speed = view.speed_curve.getData()[1]
    samples = _count_samples(monkeypatch)
    refreshes = []
    monkeypatch.setattr(view, "_redraw", lambda *args, **kwargs: refreshes.append(1))
    edit = document.begin_keys_edit("Move 1 key", [("glider", "bank")])  # a key edit only
    key = ("glider", "bank")
    edit.apply(lambda tracks: {key: tracks[key].move_keys([1], 0.0, 5.0)})
    edit.commit()
    assert refreshes == []
    monkeypatch.undo()
    samples = _count_samples(monkeypatch)
    bank = ("bank", lambda obj: obj.tracks["bank"].move_keys([0], 0.0, 9.0))
    document.apply_edit("Bank", "glider", lambda obj: ObjectEdit.keys(bank[0], bank[1](obj)))
    assert samples == []
    assert view.speed_curve.getData()[1] is speed


def test_the_speed_axis_holds_during_a_drag_and_fits_after_it(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    document = view._document
    box = view.speed_plot.getViewBox()
    assert box.viewRange()[1] == pytest.approx(_exact_speed_range(view))
    points = np.array(document.scene.objects["puck"].position.path.points)
    last = len(points) - 1
    edit = document.begin_edit("Move path point", "puck")

    def stretch(factor: float) -> None:
        edit.apply(lambda o: o.set_path(*move_point(o.position.path, last, factor * points[last])))

    stretch(1.2)  # the first change after a pause fits at once
    fitted = box.viewRange()[1]
    assert fitted == pytest.approx(_exact_speed_range(view))
    for factor in (1.1, 1.0, 0.9, 1.15):  # the peak still fills the axis: it holds
        stretch(factor)
        assert box.viewRange()[1] == fitted
        top = float(np.max(view.speed_curve.getData()[1]))
        assert f"{top:.3g}" in view.speed_label.text()
    stretch(1.6)  # the curve would leave the axis: it grows, with room to spare
    grown = box.viewRange()[1]
    assert grown[1] > _exact_speed_range(view)[1]
    stretch(1.7)
    assert box.viewRange()[1] == grown
    edit.commit()
    qtbot.waitUntil(
        lambda: box.viewRange()[1] == pytest.approx(_exact_speed_range(view)), timeout=3000
    )


def test_what_an_edit_redraws_follows_the_parts_it_changed():
    ease, pairs = EaseTiming("sine", 1.0, 90.0), _timing_of("cart")
    assert layers_for({"timing"}, ease) == {"timing", "speed"}
    assert layers_for({"path"}, ease) == {"speed"}, "s(frame) kept: only the speed's scale"
    assert layers_for({"path"}, pairs) == {"timing", "speed"}, "pairs sit on the path"
    assert layers_for({"keys", "orientation"}, ease) == frozenset()


def _timing_of(name: str):
    return Scene.load(EXAMPLES / "showcase.json").objects[name].position.timing


def test_with_a_frame_axis_the_plots_follow_it_and_drive_it(qtbot):
    axis = FrameAxis(0.0, 100.0)
    document = Document(_puck_scene())
    view = EaseView(document, frame_axis=axis)
    qtbot.addWidget(view)
    view.resize(720, 420)
    view.show()
    qtbot.waitExposed(view)
    document.set_selected_object("puck")  # fits the timing's frames: the axis hears it
    low, high = view.distance_plot.getViewBox().viewRange()[0]
    assert axis.range == pytest.approx((low, high))
    assert low < 1.0 < 90.0 < high
    axis.set_range(30.0, 50.0)  # another view zoomed: both plots follow
    for plot in (view.distance_plot, view.speed_plot):
        assert plot.getViewBox().viewRange()[0] == pytest.approx([30.0, 50.0])
    send_wheel(view.plots.viewport(), QPointF(view.pixel_of(40.0, 0.0)), 2)
    low, high = view.distance_plot.getViewBox().viewRange()[0]
    assert high - low < 20.0
    assert axis.range == pytest.approx((low, high)), "a zoom here reaches the axis"


def test_home_frames_the_timing_again(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    box = view.distance_plot.getViewBox()
    fitted = box.viewRange()[0]
    box.setXRange(40.0, 45.0, padding=0.0)
    view.plots.setFocus()
    qtbot.keyClick(view.plots, Qt.Key.Key_Home)
    assert box.viewRange()[0] == pytest.approx(fitted)


def test_escape_is_left_to_the_window_without_a_drag(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    event = QKeyEvent(
        QEvent.Type.ShortcutOverride, Qt.Key.Key_Escape, Qt.KeyboardModifier.NoModifier
    )
    QApplication.sendEvent(view.plots.viewport(), event)
    assert not event.isAccepted()


# Offscreen Qt cannot raise a popup or grab the keyboard for it; the menu still opens.
@pytest.mark.qt_log_ignore("This plugin does not support")
def test_the_context_menu_converts_the_timing(qtbot):
    view = _view(qtbot, _puck_scene(), "puck")
    document = view._document
    qtbot.mouseClick(
        view.plots.viewport(), Qt.MouseButton.RightButton, pos=view.pixel_of(50.0, 0.1)
    )
    qtbot.waitUntil(view.menu.isVisible, timeout=2000)
    presets = view.menu.preset_actions
    assert [a.text() for a in presets.values()] == list(PRESETS.values())
    assert presets["constant_acceleration"].isChecked()
    presets["sine"].trigger()
    view.menu.close()
    timing = _timing(view)
    assert (timing.kind, timing.start, timing.end) == ("sine", 22.0, 67.0)
    assert view.preset_box.currentData() == "sine"
    assert document.undo_stack.text(0) == "Change ease"


def test_a_copy_with_the_same_timing_shown_next_leaves_the_curves_as_they_are(qtbot, monkeypatch):
    """Duplicating the shown object shows the copy: its s-curve, speed curve, keys and peak are
    those drawn already, so none is set again (nor repainted) and the plots' pixels stay; a new
    timing of the copy then redraws them."""
    view = _view(qtbot, Scene.load(EXAMPLES / "showcase.json"), "balloon")  # a keyed timing
    document = view._document
    layers = view.layers
    items = [layers.distance_curve, layers.speed_curve, layers.keys, layers.peak]
    assert all(len(item.getData()[0]) for item in items)
    view.fit()  # at the settled size (the padding of a fit follows the plot's size)
    _settle(qtbot, view)
    before = view.plots.grab().toImage()
    set_again = log_set_data(monkeypatch, items)
    (copy,) = document.duplicate_objects(["balloon"])
    _settle(qtbot, view)
    assert view._object == copy
    assert set_again == []
    assert view.plots.grab().toImage() == before
    motion = document.path_motion(copy)
    document.set_timing(copy, EaseTiming("sine", *motion.frame_range))
    assert layers.distance_curve in set_again and layers.speed_curve in set_again
    assert view.plots.grab().toImage() != before


def test_a_path_edit_moves_the_peak_to_the_new_top_speed_in_its_style(qtbot):
    view = _view(qtbot, Scene.load(EXAMPLES / "showcase.json"), "glider")
    document = view._document
    peak = view.layers.peak
    style = (peak.opts["size"], peak.opts["symbol"], peak.opts["brush"].color().name())
    (x0,), (y0,) = peak.getData()
    point = np.array(document.scene.objects["glider"].position.path.points[2], dtype=float)
    document.move_path_point("glider", 2, tuple(point + np.array([3.0, 0.0, 2.0])))
    _settle(qtbot, view)
    motion = document.path_motion("glider")
    frames = view._frames
    speed = np.asarray(motion.speed(frames))
    (x1,), (y1,) = peak.getData()
    assert y1 == pytest.approx(speed.max(), rel=1e-12) and y1 != y0
    assert x1 == frames[np.argmax(speed >= speed.max() * (1 - 1e-9))] == x0  # s(frame) kept
    assert peak.dataBounds(1) == (y1, y1)
    assert [p.size() for p in peak.points()] == [style[0]]
    assert (peak.opts["size"], peak.opts["symbol"], peak.opts["brush"].color().name()) == style
