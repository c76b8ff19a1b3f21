"""Defects found when the editor was tried as a new user would (issue 10 §4), each through the
real widgets: the inspector after File → New, the Camera view button's state, a path with no
length, ease lines outside the scene and an ease that runs backwards."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QAction

from app import theme
from app.views.number_field import NumberField
from core.scene import Scene
from core.timing import EaseTiming, TrackTiming
from tests.app.test_ease_view import _drag, _drag_line, _puck_scene, _timing, _view

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"


def test_after_file_new_the_inspector_shows_no_old_key(main_window, qtbot):
    window = main_window()
    document = window.document
    inspector = window.views["inspector"]
    document.set_selected_keys({("glider", "bank"): {1}})
    assert inspector.value_spin.text() == "-30.0000"
    action = window.findChild(QAction, "new_scene")
    assert action is not None
    action.trigger()
    assert document.scene.objects == {}
    assert inspector.shown_key() is None
    fields = list(inspector.key_box.findChildren(NumberField))
    assert len(fields) == 6
    assert all(f.text() == "" and not f.isEnabled() for f in fields)
    assert inspector.interpolation_combo.currentText() == ""
    assert inspector.tangent_combo.currentText() == ""
    inspector.grab().save("/tmp/inspector_after_new.png")
    window.open_example(ask=False)
    document.set_selected_keys({("glider", "bank"): {1}})
    assert inspector.value_spin.text() == "-30.0000"  # a key shows again, the same value too


def test_the_camera_view_button_shows_its_state(main_window, qtbot):
    window = main_window()
    viewport = window.views["viewport"]
    button = viewport.camera_button
    assert button.isCheckable() and not button.isChecked()
    off = button.grab().toImage()
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert button.isChecked() and viewport.camera_view
    assert "Looking through the scene camera" in viewport.camera_action.toolTip()
    on = button.grab().toImage()
    button.grab().save("/tmp/camera_button_on.png")
    accent = theme.ACCENT.lstrip("#")
    lit = on.pixelColor(on.width() // 2, 2)
    assert lit.name().lstrip("#") == accent.lower()
    assert off.pixelColor(off.width() // 2, 2) != lit
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert not button.isChecked() and not viewport.camera_view


@pytest.fixture
def zero_length_scene(tmp_path) -> Path:
    data = json.loads((EXAMPLES / "accelerate_then_stop.json").read_text())
    data["objects"][0]["path"]["points"] = [[1.0, 2.0, 0.0], [1.0, 2.0, 0.0]]
    target = tmp_path / "still.json"
    target.write_text(json.dumps(data))
    return target


def _tick_texts(plot_item, axis: str) -> list[str]:
    item = plot_item.getAxis(axis)
    low, high = plot_item.getViewBox().viewRange()[1 if axis == "left" else 0]
    size = item.height() if axis == "left" else item.width()
    texts = []
    for spacing, values in item.tickValues(low, high, size):
        texts += item.tickStrings(values, item.scale, spacing)
    return texts


def test_a_path_with_no_length_says_so_instead_of_rounding_error_labels(
    main_window, qtbot, zero_length_scene
):
    window = main_window(scene=zero_length_scene)
    window.document.set_selected_object("puck")
    qtbot.wait(50)
    path_view, ease = window.views["path_view"], window.views["ease_view"]
    assert "the path has no length" in path_view.length_label.text()
    assert "the path has no length" in ease.speed_label.text()
    speed_texts = _tick_texts(ease.speed_plot, "left")
    path_texts = _tick_texts(path_view.plot.getPlotItem(), "left")
    path_texts += _tick_texts(path_view.plot.getPlotItem(), "bottom")
    assert speed_texts and path_texts
    assert not [t for t in speed_texts + path_texts if "e-" in t]
    (x0, x1), _ = path_view.view_box.viewRange()
    assert 1.0 < x1 - x0 < 10.0  # a unit around the spot (widened to the aspect), not 1e-10
    window.grab().save("/tmp/zero_length_path.png")


def test_an_ease_line_dragged_outside_the_scene_is_refused_and_said(qtbot):
    scene = _puck_scene(EaseTiming("constant_acceleration", 1.0, 60.0, t1=0.25, t2=0.75))
    view = _view(qtbot, scene, "puck")
    _drag_line(qtbot, view, "end", 92.0)  # the scene ends at 90: the drag stops there
    timing = _timing(view)
    first, last = scene.frame_range
    assert first <= timing.start and timing.end <= last
    assert timing.end >= 85.0  # it went as far as it could
    view_text = view.speed_label.text()
    assert "outside the scene's frames 1–90" in view_text
    assert view._document.undo_stack.count() == 1


def test_a_custom_ease_running_backwards_is_flagged_in_the_view(qtbot):
    scene = Scene.load(EXAMPLES / "showcase.json")
    view = _view(qtbot, scene, "balloon")
    assert "backwards" not in view.speed_label.text()
    track = _timing(view, "balloon").track
    frames, values = np.array(track.frames), np.array(track.values)
    # key 1 pulled below key 0's value: the balloon goes back along its path after key 0
    start = view.pixel_of(frames[1], values[1], plot=0)
    end = view.pixel_of(frames[1], 0.0, plot=0)
    _drag(qtbot, view.plots.viewport(), start, end)
    moved = _timing(view, "balloon")
    assert isinstance(moved, TrackTiming)
    sampled = np.diff(scene.objects["balloon"].position.distance(np.linspace(1, 240, 2000)))
    assert (sampled < 0).any()
    assert "runs backwards at frames" in view.speed_label.text()
    view.grab().save("/tmp/ease_backwards.png")
    view._document.undo()
    assert "backwards" not in view.speed_label.text()


def test_a_timing_key_dragged_outside_the_scene_is_refused(qtbot):
    scene = Scene.load(EXAMPLES / "showcase.json")
    view = _view(qtbot, scene, "balloon")
    track = _timing(view, "balloon").track
    last_frame = float(track.frames[-1])
    first, last = scene.frame_range
    start = view.pixel_of(last_frame, float(track.values[-1]), plot=0)
    end = start + QPoint(view.plots.width(), 0)  # far past the scene's last frame
    _drag(qtbot, view.plots.viewport(), start, end)
    assert float(_timing(view, "balloon").track.frames[-1]) <= last
    assert first <= float(_timing(view, "balloon").track.frames[0])
