"""The motion panel and Object → Motion: timing kinds and their frames, orientation modes, the
look-at target and the bank track, through real widgets; the rules checked on their own."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QScrollArea

from app.document import Document
from app.views.motion_panel import (
    TIMING_KINDS,
    MotionPanel,
    OrientationChoice,
    orientation_for,
    timing_fields,
    timing_from_fields,
    timing_kind,
)
from core.orientation import FixedOrientation, KeyedOrientation, LookAtOrientation, PathOrientation
from core.paths import make_path
from core.quaternion import Quaternion
from core.scene import Scene, SceneObject
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming
from core.track import Track
from tests.app._gui import choose_in_combo, type_number

# Offscreen Qt cannot raise a combo box's popup list; it still opens and takes the click.
pytestmark = pytest.mark.qt_log_ignore("This plugin does not support")


# --- the rules ---------------------------------------------------------------------------------


def test_typed_frames_make_each_ease_and_refuse_what_cannot_play():
    assert timing_from_fields("sine", {"start": 5.0, "end": 25.0}) == EaseTiming("sine", 5, 25)
    cruise = timing_from_fields("sine_cruise", {"start": 0, "k1": 10, "k2": 30, "end": 40})
    assert cruise == EaseTiming("sine_cruise", 0, 40, k1=0.25, k2=0.75)
    made = timing_from_fields("speed_constraints", {"rest": 22, "fastest": 34, "stop": 67})
    assert made.speed_constraints == (22.0, (34.0, 34.0), 67.0)
    with pytest.raises(ValueError, match="end: the ease must end after it starts"):
        timing_from_fields("linear", {"start": 5.0, "end": 5.0})
    with pytest.raises(ValueError, match="t1: the object speeds up until 50 is outside the ease"):
        timing_from_fields("constant_acceleration", {"start": 0, "t1": 50, "t2": 30, "end": 40})
    with pytest.raises(ValueError, match="fastest"):
        timing_from_fields("speed_constraints", {"rest": 22, "fastest": 10, "stop": 67})
    with pytest.raises(ValueError, match="kind: a track timing has no frames to type"):
        timing_from_fields("track", {})


def test_the_speed_constraints_are_at_rest_fastest_and_stopped_where_typed():
    timing = timing_from_fields("speed_constraints", {"rest": 22, "fastest": 34, "stop": 67})
    frames = np.linspace(22.0, 67.0, 4501)
    speed = np.asarray(timing.evaluate(frames, 1))
    assert speed[0] == pytest.approx(0.0, abs=1e-12) and speed[-1] == pytest.approx(0.0, abs=1e-12)
    assert frames[np.argmax(speed)] == pytest.approx(34.0, abs=0.01)
    # Constant acceleration: the speed is a straight line up to 34 and down after (by hand:
    # peak v0 = 2 / (C − A + B − B) over the whole span, here 2 / 45 per frame).
    assert speed.max() == pytest.approx(2.0 / 45.0, rel=1e-9)
    assert timing.evaluate(22.0) == 0.0 and timing.evaluate(67.0) == pytest.approx(1.0)


frames = st.floats(-500.0, 500.0, allow_nan=False).map(lambda f: round(f, 2))


@given(frames, st.floats(1.0, 300.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_an_eases_fields_make_the_same_ease_again(start, span, a, b):
    first, second = sorted((a, b))
    for kind, names in (("sine_cruise", ("k1", "k2")), ("constant_acceleration", ("t1", "t2"))):
        timing = EaseTiming(kind, start, start + span, **{names[0]: first, names[1]: second})
        again = timing_from_fields(kind, timing_fields(timing))
        assert timing_kind(again) == kind
        np.testing.assert_allclose(
            list(again.params.values()), [first, second], rtol=0.0, atol=1e-9
        )
        assert (again.start, again.end) == (timing.start, timing.end)


def test_an_orientation_choice_makes_its_mode_and_keeps_the_bank():
    bank = Track.from_keys([1.0, 10.0], [0.0, 30.0])
    current = PathOrientation("frenet", bank=bank)
    facing = Quaternion.from_axis_angle((0, 1, 0), 0.5)
    fixed = orientation_for(OrientationChoice("fixed"), current, 7.0, facing)
    assert isinstance(fixed, FixedOrientation) and fixed.quaternion == facing
    keyed = orientation_for(OrientationChoice("keys"), current, 7.0, facing)
    assert isinstance(keyed, KeyedOrientation) and keyed.frames.tolist() == [7.0]
    upright = orientation_for(OrientationChoice("rotation-minimizing", True), current, 7.0, facing)
    np.testing.assert_array_equal(upright.up, (0.0, 1.0, 0.0))
    looking = orientation_for(OrientationChoice("look-at", target="ball"), current, 7.0, facing)
    assert isinstance(looking, LookAtOrientation) and looking.target == "ball"
    assert all(mode.bank is bank for mode in (fixed, keyed, upright, looking))
    with pytest.raises(ValueError, match="target: look-at needs an object"):
        orientation_for(OrientationChoice("look-at"), current, 7.0, facing)


# --- the widget ---------------------------------------------------------------------------------


@pytest.fixture
def panel(qtbot):
    scene = Scene(frame_range=(1.0, 49.0))
    path = make_path("natural", [(0, 0, 0), (4, 0, 2), (8, 0, 0)])
    scene.add_object(SceneObject("glider", position=PathMotion(path, EaseTiming("sine", 1, 49))))
    scene.add_object(SceneObject("ball"))
    document = Document(scene)
    shown = MotionPanel(document)
    qtbot.addWidget(shown)
    shown.resize(300, 520)
    shown.show()
    qtbot.waitExposed(shown)
    document.set_selected_object("glider")
    return shown


def _visible_fields(panel: MotionPanel) -> list[str]:
    return [name for name, spin in panel.field_spins.items() if spin.isVisible()]


def test_every_timing_kind_is_chosen_in_one_step_each(qtbot, panel):
    document = panel._document
    expected = {
        "linear": EaseTiming,
        "sine_cruise": EaseTiming,
        "constant_acceleration": EaseTiming,
        "speed_constraints": EaseTiming,
        "track": TrackTiming,
        "pairs": PairTiming,
        "pairs_smooth": PairTiming,
        "sine": EaseTiming,
    }
    assert set(expected) == set(TIMING_KINDS)
    for step, (kind, kind_type) in enumerate(expected.items(), start=1):
        choose_in_combo(qtbot, panel.timing_combo, kind)
        timing = document.path_motion("glider").timing
        assert isinstance(timing, kind_type) and timing_kind(timing) == kind
        assert document.undo_stack.count() == step
        assert panel.timing_combo.currentData() == kind
    assert _visible_fields(panel) == ["start", "end"]


def test_typed_frames_set_the_timing_and_bad_ones_are_refused_visibly(qtbot, panel):
    document = panel._document
    choose_in_combo(qtbot, panel.timing_combo, "sine_cruise")
    assert _visible_fields(panel) == ["start", "k1", "k2", "end"]
    type_number(qtbot, panel.field_spins["k1"], "10")
    timing = document.path_motion("glider").timing
    assert timing.params["k1"] == pytest.approx((10.0 - 1.0) / 48.0)
    count = document.undo_stack.count()
    type_number(qtbot, panel.field_spins["end"], "-3")
    assert panel.message_label.isVisible() and "end" in panel.message_label.text()
    assert document.undo_stack.count() == count
    assert panel.field_spins["end"].value() == -3.0, "what was typed stays to be fixed"
    panel.grab().save("/tmp/shots/motion_panel_refused.png")
    type_number(qtbot, panel.field_spins["end"], "60")
    assert document.path_motion("glider").timing.end == 60.0
    assert not panel.message_label.isVisible()


def test_orientation_modes_the_look_at_target_and_a_bank_track(qtbot, panel):
    document = panel._document
    glider = document.scene_object("glider")
    choose_in_combo(qtbot, panel.orientation_combo, "frenet")
    assert glider.orientation == PathOrientation("frenet")
    assert panel.upright_box.isVisible() and not panel.target_combo.isVisible()
    box = panel.upright_box  # its indicator, at the left
    qtbot.mouseClick(box, Qt.MouseButton.LeftButton, pos=QPoint(8, box.height() // 2))
    np.testing.assert_array_equal(glider.orientation.up, (0.0, 1.0, 0.0))
    choose_in_combo(qtbot, panel.orientation_combo, "look-at")
    assert glider.look_at_target == "ball"
    assert [panel.target_combo.itemData(i) for i in range(panel.target_combo.count())] == ["ball"]
    choose_in_combo(qtbot, panel.orientation_combo, "keys")
    assert isinstance(glider.orientation, KeyedOrientation)
    qtbot.mouseClick(panel.bank_button, Qt.MouseButton.LeftButton)
    assert glider.tracks["bank"].values.tolist() == [0.0]
    assert not panel.bank_button.isEnabled() and panel.bank_label.isVisible()
    assert document.undo_stack.count() == 5
    panel.grab().save("/tmp/shots/motion_panel.png")


def test_the_panel_in_the_inspector_of_the_window(qtbot, main_window):
    window = main_window(size=(1024, 700))
    inspector = window.views["inspector"]
    panel = inspector.motion_panel
    assert panel.timing_box.isEnabled(), "the example's first object has a path"
    scroll = inspector.findChild(QScrollArea)
    scroll.ensureWidgetVisible(panel.orientation_box)
    qtbot.wait(20)
    assert panel.timing_combo.width() >= 80, "the kind's name can be read"
    window.grab().save("/tmp/shots/motion_panel_window.png")


def test_a_pathless_object_says_how_to_get_a_path(qtbot, panel):
    panel._document.set_selected_object("ball")
    assert not panel.timing_box.isEnabled()
    assert "draw one in the path view" in panel.timing_note.text()
    assert panel.orientation_box.isEnabled()


def test_object_motion_menu_draws_removes_and_banks(qtbot, main_window):
    window = main_window()
    document = window._document
    view = window.views["path_view"]
    name = document.selected_object
    assert document.path_motion(name) is not None
    window.motion_menu.aboutToShow.emit()
    window.findChild(QAction, "remove_path").trigger()
    assert document.path_motion(name) is None
    window.findChild(QAction, "draw_path").trigger()
    assert view.is_drawing()
    qtbot.keyClick(view.plot, Qt.Key.Key_Escape)
    assert not view.is_drawing()
    had_bank = "bank" in document.scene_object(name).channels
    window.findChild(QAction, "add_bank_track").trigger()
    assert "bank" in document.scene_object(name).channels
    assert had_bank or document.undo_stack.text(document.undo_stack.index() - 1) == "Add bank track"


def test_the_look_at_target_is_picked_by_clicking_an_object_in_the_viewport(qtbot, main_window):
    window = main_window()
    document = window._document
    panel = window.views["inspector"].motion_panel
    viewport = window.views["viewport"]
    document.set_selected_object("cart")
    choose_in_combo(qtbot, panel.orientation_combo, "look-at")
    assert document.scene_object("cart").look_at_target is not None
    panel.pick_button.click()
    assert panel.picking
    qtbot.wait(20)
    viewport.repaint()  # where each object is drawn now
    x, y = viewport.painter.screen_origins["comet"]
    qtbot.mouseClick(viewport, Qt.MouseButton.LeftButton, pos=QPoint(round(x), round(y)))
    assert document.scene_object("cart").look_at_target == "comet"
    assert document.selected_object == "cart", "the looker stays selected"
    assert not panel.picking and panel.target_combo.currentData() == "comet"
    window.grab().save("/tmp/shots/motion_pick.png")
    panel.pick_button.click()
    qtbot.mouseClick(viewport, Qt.MouseButton.LeftButton, pos=QPoint(3, 3))  # empty space
    assert document.scene_object("cart").look_at_target == "comet" and not panel.picking
    assert document.selected_object == "cart"


def test_a_fastest_stretch_is_shown_and_kept(qtbot, panel):
    document = panel._document
    stretch = EaseTiming.from_speed_constraints(5.0, (20.0, 30.0), 45.0)
    document.set_timing("glider", stretch)
    assert _visible_fields(panel) == ["rest", "fastest", "until", "stop"]
    assert panel.field_spins["until"].value() == 30.0
    type_number(qtbot, panel.field_spins["until"], "35")
    assert document.path_motion("glider").timing.speed_constraints == (5.0, (20.0, 35.0), 45.0)
    assert timing_fields(EaseTiming.from_speed_constraints(5, 20, 45)) == {
        "rest": 5.0,
        "fastest": 20.0,
        "stop": 45.0,
    }
