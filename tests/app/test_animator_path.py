"""Issue 10 §5: an animator makes the lecture's 22 → 34 → 67 problem from File → New with mouse
presses, moves and keys only (and the named actions), and the saved file bakes as the example."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QFileDialog

from core.scene_io import load_scene
from tests.app._gui import choose_in_combo, type_number

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"
EXAMPLE = EXAMPLES / "accelerate_then_stop.json"


def _trigger(window, name: str) -> None:
    action = window.findChild(QAction, name)
    assert action is not None, f"no action named {name!r}"
    action.trigger()


def _settle(qtbot, view) -> None:
    previous = None
    for _ in range(20):
        qtbot.wait(10)
        now = (view.view_box.viewRange(), view.pixel_of([0.0, 0.0, 0.0]))
        if now == previous:
            return
        previous = now


def _click(qtbot, view, point) -> None:
    qtbot.mouseClick(view.plot.viewport(), Qt.MouseButton.LeftButton, pos=view.pixel_of(point))


# Offscreen Qt cannot raise a combo box's popup list; it still opens and takes the click.
@pytest.mark.qt_log_ignore("This plugin does not support")
def test_new_scene_object_straight_path_speed_constraints_save_bakes_as_the_example(
    qtbot, main_window, tmp_path, monkeypatch
):
    window = main_window()
    document = window._document
    _trigger(window, "new_scene")
    assert not document.scene.objects
    _trigger(window, "add_object")
    name = document.selected_object
    assert name is not None

    view = window.views["path_view"]
    _settle(qtbot, view)
    choose_in_combo(qtbot, view.kind_box, "linear")
    qtbot.mouseClick(view.draw_button, Qt.MouseButton.LeftButton)
    _click(qtbot, view, (-5.0, 0.0, 0.0))
    _click(qtbot, view, (5.0, 0.0, 0.0))
    qtbot.keyClick(view.plot, Qt.Key.Key_Return)
    assert document.path_motion(name) is not None
    _settle(qtbot, view)
    # The clicks land within a pixel; the numbers make the ends exact.
    for index, x in ((0, "-5"), (1, "5")):
        point = document.path_motion(name).path.points[index]
        _click(qtbot, view, point)
        assert view.selected_point == index
        for axis, text in ((0, x), (1, "0"), (2, "0")):
            type_number(qtbot, view.point_spins[axis], text)
    np.testing.assert_array_equal(document.path_motion(name).path.points, [(-5, 0, 0), (5, 0, 0)])

    panel = window.views["inspector"].motion_panel
    choose_in_combo(qtbot, panel.timing_combo, "speed_constraints")
    for field, text in (("rest", "22"), ("fastest", "34"), ("stop", "67")):
        type_number(qtbot, panel.field_spins[field], text)
    assert document.path_motion(name).timing.speed_constraints == (22.0, (34.0, 34.0), 67.0)
    qtbot.wait(20)
    window.grab().save("/tmp/shots/animator_path_window.png")

    saved = tmp_path / "puck.json"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *_a, **_k: (str(saved), ""))
    _trigger(window, "save_scene_as")
    assert saved.exists() and not document.modified

    made, example = load_scene(saved), load_scene(EXAMPLE)
    frames = np.concatenate([example.default_frames(), np.linspace(-5.0, 100.0, 421)])
    ours = made.bake(frames)[name]
    theirs = example.bake(frames)["puck"]
    np.testing.assert_allclose(ours["position"], theirs["position"], rtol=0.0, atol=1e-9)
