"""The timeline and playback, driven like a user: buttons, keys, the ruler and the spin boxes.

Oracles: playback's frame is a function of its clock (frame = first + ⌊elapsed · fps⌋, wrapped or
held), checked with a hand-driven clock and with a real clock under slow drawing; key frames of
the showcase glider are listed by hand from resources/examples/showcase.json; the viewport's
drawn pose is compared with core's Scene.evaluate.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QObject, QPoint, QPointF, QRect, Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QApplication, QLayout, QVBoxLayout, QWidget

from app import theme
from app.document import Document
from app.views.timeline import Timeline, object_key_frames
from app.views.viewport import Viewport
from core.paths import make_path
from core.scene import Scene, SceneObject
from core.scene_io import scene_to_dict
from core.timing import PairTiming, PathMotion
from tests.app._gui import send_wheel

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"
GLIDER_KEYS = [1.0, 7.0, 13.0, 60.0, 110.0, 160.0, 200.0, 240.0]  # bank ∪ wing_flap keys


@pytest.fixture
def document():
    return Document(Scene.load(EXAMPLES / "showcase.json"))


@pytest.fixture
def timeline(qtbot, document):
    widget = Timeline(document)
    qtbot.addWidget(widget)
    widget.resize(1100, 70)
    widget.show()
    qtbot.waitExposed(widget)
    widget.activateWindow()
    return widget


class FakeClock:
    """A clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_play_advances_with_the_wall_clock_and_the_viewport_shows_core_pose(qtbot, document):
    window = QWidget()
    qtbot.addWidget(window)
    layout = QVBoxLayout(window)
    layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)
    viewport = Viewport(document)
    timeline = Timeline(document)
    layout.addWidget(viewport, 1)
    layout.addWidget(timeline)
    window.resize(900, 600)
    window.show()
    qtbot.waitExposed(window)
    start = document.current_frame
    fps = document.scene.fps
    t0 = time.perf_counter()
    qtbot.mouseClick(timeline.button_for(timeline.play_action), Qt.MouseButton.LeftButton)
    assert timeline.playback.playing
    qtbot.wait(300)
    qtbot.mouseClick(timeline.button_for(timeline.play_action), Qt.MouseButton.LeftButton)
    elapsed = time.perf_counter() - t0
    assert not timeline.playback.playing
    advanced = document.current_frame - start
    assert advanced == int(advanced)  # whole frames of the scene's grid
    assert 1 <= advanced <= elapsed * fps + 1
    qtbot.waitUntil(lambda: viewport.drawn_frame == document.current_frame)
    expected = document.scene.evaluate(document.current_frame)
    assert set(viewport.drawn_poses) == set(expected)
    for name, (position, q) in expected.items():
        drawn_position, drawn_q = viewport.drawn_poses[name]
        np.testing.assert_allclose(drawn_position, position, atol=1e-9, rtol=0)
        np.testing.assert_allclose(drawn_q.as_array(), q.as_array(), atol=1e-9, rtol=0)


def test_playback_frame_is_first_plus_elapsed_times_fps_wrapped_when_looping(timeline, document):
    playback = timeline.playback
    clock = FakeClock()
    playback.clock = clock
    document.set_current_frame(10.0)
    playback.play()
    assert document.current_frame == 10.0
    clock.now += 0.5  # 12 frames at 24 fps
    playback.advance()
    assert document.current_frame == 22.0
    clock.now += 0.01  # not yet the next frame
    playback.advance()
    assert document.current_frame == 22.0
    clock.now = 100.0 + 10.0  # 240 frames later: once round the 240-frame grid 1..240
    playback.advance()
    assert document.current_frame == 10.0
    clock.now = 100.0 + (240 - 9) / 24.0  # index 9 + 231 = 240 ≡ 0: frame 1
    playback.advance()
    assert document.current_frame == 1.0
    playback.pause()
    assert not playback.playing


def test_playback_says_which_frames_come_next_and_they_are_evaluated_ahead_when_idle(
    qtbot, timeline, document, monkeypatch
):
    playback = timeline.playback
    assert playback.upcoming(238.0, 5) == [239.0, 240.0, 1.0, 2.0, 3.0]  # grid 1…240, looping
    playback.set_loop(False)
    assert playback.upcoming(238.0, 5) == [239.0, 240.0]
    playback.set_loop(True)
    playback.set_preview_range((10.0, 20.0))
    assert playback.upcoming(19.0, 4) == [20.0, 10.0, 11.0, 12.0]
    assert len(playback.upcoming(12.0)) == 10  # never a frame twice
    playback.set_preview_range(None)
    clock = FakeClock()
    playback.clock = clock
    document.set_current_frame(30.0)
    playback.play()
    qtbot.waitUntil(lambda: document._poses.ahead >= 64, timeout=10_000)
    expected = {f: document.scene.evaluate(f) for f in (31.0, 32.0, 60.0)}

    def refuse(*_args, **_kwargs):
        raise AssertionError(f"a frame played was evaluated on its own: {_args[1:]}")

    monkeypatch.setattr(type(document.scene), "world_state", refuse)
    for frame, poses in expected.items():
        clock.now = 100.0 + (frame - 30.0) / 24.0
        playback.advance()
        assert document.current_frame == frame
        shown = document.world_poses()
        for name, (position, orientation) in poses.items():
            # A block of many frames may start a Bézier solve from its inverse table, a single
            # frame from halvings: the last bits may differ (core.track), nothing more.
            np.testing.assert_allclose(shown[name][0], position, rtol=1e-13, atol=1e-13)
            np.testing.assert_allclose(
                shown[name][1].as_array(), orientation.as_array(), rtol=1e-13, atol=1e-13
            )
    playback.pause()


def test_playback_without_loop_stops_on_the_last_frame(qtbot, timeline, document):
    playback = timeline.playback
    clock = FakeClock()
    playback.clock = clock
    qtbot.mouseClick(timeline.button_for(timeline.loop_action), Qt.MouseButton.LeftButton)
    assert not playback.loop
    document.set_current_frame(230.0)
    playback.play()
    clock.now += 5.0
    playback.advance()
    assert document.current_frame == 240.0
    assert not playback.playing
    assert not timeline.play_action.isChecked()
    playback.play()  # from the end: starts over at the first frame
    assert document.current_frame == 1.0
    playback.pause()


def test_slow_drawing_skips_frames_and_never_drifts(qtbot, timeline, document):
    playback = timeline.playback
    readings: list[float] = []
    real = playback.clock

    def clock() -> float:
        readings.append(real())
        return readings[-1]

    playback.clock = clock
    shown: list[tuple[float, float]] = []
    document.currentFrameChanged.connect(lambda f: shown.append((readings[-1], f)))
    document.currentFrameChanged.connect(lambda _f: time.sleep(0.1))  # a 100 ms redraw
    document.set_current_frame(1.0)
    shown.clear()
    playback.play()
    origin = readings[0]
    qtbot.wait(600)
    playback.pause()
    assert len(shown) >= 2
    fps = document.scene.fps
    for reading, frame in shown:
        assert frame == 1.0 + math.floor((reading - origin) * fps + 1e-9) % 240
    steps = np.diff([frame for _, frame in shown])
    assert np.all(steps >= 2)  # ≥ 0.1 s between frames at 24 fps: at least 2 frames each time
    assert "fps" in timeline.fps_label.text()


def test_achieved_frame_rate_is_shown_while_playing(qtbot, timeline, document):
    playback = timeline.playback
    clock = FakeClock()
    playback.clock = clock
    playback.play()
    for _ in range(30):  # a steady 12 shown frames per second (every other frame drawn)
        clock.now += 1.0 / 12.0
        playback.advance()
    assert playback.achieved_fps == pytest.approx(12.0, rel=1e-6)
    assert timeline.fps_label.text() == "12.0 / 24 fps"
    playback.pause()
    assert timeline.fps_label.text() == "24 fps"


def test_space_plays_and_pauses(qtbot, timeline):
    qtbot.keyClick(timeline, Qt.Key.Key_Space)
    assert timeline.playback.playing
    assert timeline.play_action.isChecked()
    qtbot.keyClick(timeline, Qt.Key.Key_Space)
    assert not timeline.playback.playing


def test_arrow_keys_step_one_frame(qtbot, timeline, document):
    document.set_current_frame(50.0)
    qtbot.keyClick(timeline, Qt.Key.Key_Right)
    assert document.current_frame == 51.0
    qtbot.keyClick(timeline, Qt.Key.Key_Left)
    qtbot.keyClick(timeline, Qt.Key.Key_Left)
    assert document.current_frame == 49.0
    document.set_current_frame(49.5)
    qtbot.keyClick(timeline, Qt.Key.Key_Right)
    assert document.current_frame == 50.0  # to the next whole frame
    assert timeline.frame_spin.value() == 50.0


def test_alt_arrows_jump_between_the_selected_objects_keys(qtbot, timeline, document):
    document.set_selected_object("glider")
    assert object_key_frames(document.scene.objects["glider"]).tolist() == GLIDER_KEYS
    document.set_current_frame(120.0)
    alt = Qt.KeyboardModifier.AltModifier
    qtbot.keyClick(timeline, Qt.Key.Key_Right, alt)
    assert document.current_frame == 160.0
    qtbot.keyClick(timeline, Qt.Key.Key_Left, alt)
    assert document.current_frame == 110.0
    qtbot.keyClick(timeline, Qt.Key.Key_Left, alt)
    assert document.current_frame == 60.0
    document.set_current_frame(240.0)
    qtbot.keyClick(timeline, Qt.Key.Key_Right, alt)
    assert document.current_frame == 240.0  # no key after the last: stay
    assert "Alt+→" in timeline.next_key_action.toolTip()


def test_keys_of_timing_and_keyed_orientation_count_as_keys(document):
    balloon = document.scene.objects["balloon"]  # scale track 1, 40; custom ease 1, 100, 240
    assert object_key_frames(balloon).tolist() == [1.0, 40.0, 100.0, 240.0]
    assert object_key_frames(None).size == 0


def test_ruler_draws_the_selected_objects_keys(qtbot, timeline, document):
    document.set_selected_object("glider")
    ruler = timeline.ruler
    assert ruler.key_frames.tolist() == GLIDER_KEYS
    image = ruler.grab().toImage()
    selection = QColor(theme.SELECTION)
    ratio = image.devicePixelRatio()
    y = round((ruler.height() - 5) * ratio)
    x = round(ruler.frame_to_x(160.0) * ratio)
    assert image.pixelColor(x, y) == selection
    x_between = round(ruler.frame_to_x(180.0) * ratio)
    assert image.pixelColor(x_between, y) != selection


def test_dragging_on_the_ruler_scrubs_whole_frames(qtbot, timeline, document):
    ruler = timeline.ruler
    y = ruler.height() // 2
    qtbot.mousePress(ruler, Qt.MouseButton.LeftButton, pos=QPoint(round(ruler.frame_to_x(50.3)), y))
    assert document.current_frame == 50.0
    qtbot.mouseMove(ruler, QPoint(round(ruler.frame_to_x(80.0)), y))
    assert document.current_frame == 80.0
    qtbot.mouseMove(ruler, QPoint(ruler.width() + 50, y))
    assert document.current_frame == 240.0  # clamped to the range
    qtbot.mouseRelease(ruler, Qt.MouseButton.LeftButton, pos=QPoint(ruler.width() + 50, y))
    assert timeline.frame_spin.value() == 240.0
    assert document.undo_stack.count() == 0  # scrubbing is not an edit


def test_paused_a_scrub_looks_up_the_frames_around_the_one_it_started_on(
    qtbot, timeline, document, monkeypatch
):
    """Paused, the frames nearest the one moved to are evaluated in the editor's idle moments,
    in one block (the scene's evaluation costs about as much for many frames as for one): the
    rest of the scrub, and a scrub back, look their frames up instead of evaluating each."""
    playback = timeline.playback
    assert playback.nearby(10.0, 4) == [11.0, 9.0, 12.0, 8.0]  # nearest first, the later first
    assert playback.nearby(1.0, 3) == [2.0, 3.0, 4.0]  # the grid 1…240 only
    assert playback.nearby(12.5, 3) == [13.0, 12.0, 14.0]  # a sub-frame: both sides are frames
    assert playback.nearby(-20.0, 2) == [1.0, 2.0]
    assert len(playback.nearby(100.0)) == 239  # the whole grid but the frame itself
    playback.set_preview_range((10.0, 20.0))
    assert playback.nearby(19.0, 4) == [20.0, 18.0, 17.0, 16.0]  # inside the preview range
    playback.set_preview_range(None)
    frames = [50.0, 51.0, 52.0, 53.0, 60.0, 49.0, 50.0, 120.0]
    expected = {f: document.scene.evaluate(f) for f in frames}
    ruler = timeline.ruler
    y = ruler.height() // 2
    qtbot.mousePress(ruler, Qt.MouseButton.LeftButton, pos=QPoint(round(ruler.frame_to_x(50)), y))
    assert document.current_frame == 50.0
    document.world_poses()  # the frame shown: evaluated on its own, as before
    qtbot.waitUntil(lambda: document._poses.ahead >= 239, timeout=10_000)  # idle moments

    def refuse(*_args, **_kwargs):
        raise AssertionError(f"a scrubbed frame was evaluated on its own: {_args[1:]}")

    monkeypatch.setattr(type(document.scene), "world_state", refuse)
    for frame in frames[1:]:
        qtbot.mouseMove(ruler, QPoint(round(ruler.frame_to_x(frame)), y))
        assert document.current_frame == frame
        shown = document.world_poses()
        for name, (position, orientation) in expected[frame].items():
            # (a block's last bits may differ from a single frame's: see playback's test)
            np.testing.assert_allclose(shown[name][0], position, rtol=1e-13, atol=1e-13)
            np.testing.assert_allclose(
                shown[name][1].as_array(), orientation.as_array(), rtol=1e-13, atol=1e-13
            )
    release = QPoint(round(ruler.frame_to_x(120)), y)
    qtbot.mouseRelease(ruler, Qt.MouseButton.LeftButton, pos=release)
    assert not playback.playing


def _type_into(qtbot, spin, text: str) -> None:
    qtbot.mouseClick(spin, Qt.MouseButton.LeftButton)
    spin.selectAll()
    qtbot.keyClicks(spin, text)
    qtbot.keyClick(spin, Qt.Key.Key_Return)


def test_editing_the_start_frame_is_one_undo_step(qtbot, timeline, document):
    before = scene_to_dict(document.scene)
    _type_into(qtbot, timeline.start_spin, "10")
    assert document.scene.frame_range == (10.0, 240.0)
    assert document.undo_stack.count() == 1
    assert document.undo_stack.undoText() == "Set frame range"
    document.undo_stack.undo()
    assert document.scene.frame_range == (1.0, 240.0)
    assert timeline.start_spin.value() == 1.0
    assert scene_to_dict(document.scene) == before


def test_end_before_start_moves_start_in_the_same_step(qtbot, timeline, document):
    _type_into(qtbot, timeline.end_spin, "-5")
    assert document.scene.frame_range == (-5.0, -5.0)
    assert timeline.start_spin.value() == -5.0
    assert document.undo_stack.count() == 1
    document.undo_stack.undo()
    assert document.scene.frame_range == (1.0, 240.0)
    assert timeline.end_spin.value() == 240.0


def test_the_frame_box_sets_the_current_frame(qtbot, timeline, document):
    _type_into(qtbot, timeline.frame_spin, "42.5")
    assert document.current_frame == 42.5
    assert document.undo_stack.count() == 0


def test_stop_pauses_and_returns_to_the_first_frame(qtbot, timeline, document):
    document.set_current_frame(100.0)
    timeline.playback.play()
    qtbot.mouseClick(timeline.button_for(timeline.stop_action), Qt.MouseButton.LeftButton)
    assert not timeline.playback.playing
    assert document.current_frame == 1.0


def test_scrubbing_while_playing_continues_from_there(timeline, document):
    playback = timeline.playback
    clock = FakeClock()
    playback.clock = clock
    playback.play()
    clock.now += 1.0
    document.set_current_frame(200.0)  # the user scrubs
    clock.now += 0.5
    playback.advance()
    assert document.current_frame == 212.0
    playback.pause()


def test_timeline_screenshot(qtbot, timeline, document, tmp_path):
    document.set_selected_object("glider")
    document.set_current_frame(120.0)
    timeline.resize(1280, timeline.sizeHint().height())
    qtbot.wait(10)
    image = timeline.grab()
    assert image.save(str(tmp_path / "timeline.png"))
    assert image.width() == 1280 * image.devicePixelRatio()


# -- the visible range (the frame axis it shares with the ease profile) ----------------------------


def _wheel(widget, x: float, steps: int) -> None:
    """One real wheel event over ``widget`` at x, mid-height."""
    send_wheel(widget, QPointF(x, widget.height() / 2), steps)


def test_the_ruler_shows_the_scenes_range_until_told_another(qtbot, timeline, document):
    ruler = timeline.ruler
    assert ruler.visible_range() == (1.0, 240.0)
    left, right = ruler.axis_span()
    assert ruler.frame_to_x(1.0) == pytest.approx(left)
    assert ruler.frame_to_x(240.0) == pytest.approx(right)
    assert 0.0 < left < right < ruler.width()  # its own margins: room for the end labels
    with qtbot.waitSignal(ruler.visibleRangeChanged) as blocker:
        document.set_frame_range(10.0, 100.0)  # followed while nothing else was set
    assert blocker.args == [10.0, 100.0]
    reported = []
    ruler.visibleRangeChanged.connect(lambda a, b: reported.append((a, b)))
    ruler.set_visible_range(40.0, 60.0)
    ruler.set_visible_range(40.0, 60.0)  # no change, no signal
    assert reported == [(40.0, 60.0)]
    document.set_frame_range(1.0, 240.0)
    assert ruler.visible_range() == (40.0, 60.0)  # a range it was told stays
    assert ruler.frame_to_x(50.0) == pytest.approx(0.5 * (left + right))
    ruler.reset_visible_range()
    assert reported[-1] == (1.0, 240.0)
    for bad in ((5.0, 5.0), (9.0, 2.0), (0.0, math.inf), (math.nan, 3.0)):
        with pytest.raises(ValueError, match="visible range"):
            ruler.set_visible_range(*bad)


def test_the_ruler_draws_what_its_visible_range_shows(qtbot, timeline, document):
    document.set_selected_object("glider")
    ruler = timeline.ruler
    ruler.set_visible_range(150.0, 170.0)
    image = ruler.grab().toImage()
    ratio = image.devicePixelRatio()
    y = round((ruler.height() - 5) * ratio)
    selection = QColor(theme.SELECTION)
    x160 = ruler.frame_to_x(160.0)
    assert ruler.frame_to_x(150.0) < x160 < ruler.frame_to_x(170.0)
    assert image.pixelColor(round(x160 * ratio), y) == selection  # the key at 160, zoomed in
    assert image.pixelColor(round(ruler.frame_to_x(165.0) * ratio), y) != selection
    # An axis span set from outside (another view's data area) moves the frames there.
    ruler.set_axis_span((100.0, 900.0))
    assert ruler.frame_to_x(150.0) == pytest.approx(100.0)
    assert ruler.x_to_frame(500.0) == pytest.approx(160.0)
    image = ruler.grab().toImage()
    assert image.pixelColor(round(500.0 * ratio), y) == selection
    ruler.set_axis_span(None)
    assert ruler.axis_span()[0] < 100.0
    with pytest.raises(ValueError, match="axis span"):
        ruler.set_axis_span((300.0, 300.0))


def test_the_wheel_over_the_ruler_zooms_about_the_frame_under_the_pointer(qtbot, timeline):
    ruler = timeline.ruler
    x = ruler.frame_to_x(60.0)
    reported = []
    ruler.visibleRangeChanged.connect(lambda a, b: reported.append((a, b)))
    _wheel(ruler, x, 1)
    assert len(reported) == 1
    first, last = ruler.visible_range()
    assert last - first < 239.0 * 0.8  # zoomed in
    assert ruler.x_to_frame(x) == pytest.approx(60.0)
    _wheel(ruler, x, -2)
    first, last = ruler.visible_range()
    assert last - first > 239.0  # and out again, past where it started
    assert ruler.x_to_frame(x) == pytest.approx(60.0)


def test_a_middle_drag_on_the_ruler_pans_and_is_no_scrub(qtbot, timeline, document):
    ruler = timeline.ruler
    y = ruler.height() // 2
    start_x = round(ruler.frame_to_x(100.0))
    grabbed = ruler.x_to_frame(start_x)
    qtbot.mousePress(ruler, Qt.MouseButton.MiddleButton, pos=QPoint(start_x, y))
    qtbot.mouseMove(ruler, QPoint(start_x + 120, y))
    qtbot.mouseRelease(ruler, Qt.MouseButton.MiddleButton, pos=QPoint(start_x + 120, y))
    assert ruler.x_to_frame(start_x + 120) == pytest.approx(grabbed)  # the frame went along
    first, last = ruler.visible_range()
    assert last - first == pytest.approx(239.0)
    assert first < 1.0
    assert document.current_frame == 1.0
    # Scrubbing then lands on the frame under the pointer in the panned ruler.
    x = round(ruler.frame_to_x(150.0))
    qtbot.mouseClick(ruler, Qt.MouseButton.LeftButton, pos=QPoint(x, y))
    assert document.current_frame == round(ruler.x_to_frame(x))


def test_the_ruler_fills_every_key_diamond_dense_or_sparse_and_follows_new_keys(qtbot, timeline):
    ruler = timeline.ruler
    ruler.set_visible_range(0.0, 100.0)
    dense = np.arange(10.0, 40.0, 0.25)  # diamonds overlapping many deep: none may cancel out
    ruler.set_key_frames(np.concatenate([dense, [60.0, 80.0]]))
    selection = QColor(theme.SELECTION)

    def drawn(frames, dy=0):
        image = ruler.grab().toImage()
        ratio = image.devicePixelRatio()
        y = round((ruler.height() - 5 + dy) * ratio)
        return [
            image.pixelColor(round(ruler.frame_to_x(f) * ratio), y) == selection for f in frames
        ]

    assert all(drawn(np.linspace(10.0, 40.0 - 0.25, 200)))
    assert drawn([60.0, 80.0, 70.0, 50.0]) == [True, True, False, False]
    assert drawn([60.0, 80.0], dy=-3) == [True, True]  # the diamond's upper tip
    ruler.set_key_frames(np.array([70.0]))
    assert drawn([60.0, 70.0, 80.0, 20.0]) == [False, True, False, False]
    ruler.set_visible_range(60.0, 80.0)  # a new range moves the cached ticks
    assert drawn([70.0, 65.0]) == [True, False]


def test_the_ruler_redraws_only_the_current_frame_over_what_it_drew_and_nothing_goes_stale(
    timeline, document, monkeypatch
):
    ruler = timeline.ruler
    backgrounds = []
    paint_background = ruler._paint_background
    monkeypatch.setattr(
        ruler, "_paint_background", lambda p: backgrounds.append(1) or paint_background(p)
    )

    def as_drawn():
        return ruler.grab().toImage()

    def as_drawn_afresh():
        ruler.update()  # every setter's path: all drawn again
        return ruler.grab().toImage()

    def check(change):
        change()
        assert as_drawn() == as_drawn_afresh(), change

    as_drawn()
    backgrounds.clear()
    for frame in (17.0, 18.0, 42.5):
        document.set_current_frame(frame)
        assert as_drawn() == as_drawn_afresh()
    drawn = len(backgrounds)
    document.set_current_frame(43.0)
    as_drawn()
    assert len(backgrounds) == drawn  # a new frame: the ticks, keys and markers were not drawn
    check(lambda: ruler.set_key_frames(np.array([5.0, 50.0, 90.0])))
    check(lambda: ruler.set_markers({"hit": 30.0}))
    check(lambda: ruler.set_preview_range((10.0, 60.0)))
    check(lambda: ruler.set_visible_range(20.0, 80.0))
    as_drawn()
    drawn = len(backgrounds)
    ruler.set_visible_range(20.0, 80.0)  # the range it shows: nothing to draw again
    as_drawn()
    assert len(backgrounds) == drawn
    check(lambda: ruler.set_visible_range(20.0, 81.0))
    check(lambda: timeline.resize(900, 70))
    check(lambda: document.set_current_frame(44.0))


def test_the_ruler_follows_a_path_edit_that_moves_position_time_pairs(qtbot, timeline, document):
    points = [[0.0, 0.0, 0.0], [4.0, 1.0, 0.0], [8.0, 0.0, 2.0], [12.0, 2.0, 0.0]]
    path = make_path("catmull-rom", points)
    timing = PairTiming(path, [1.0, 10.0, 30.0, 48.0])
    obj = SceneObject("paired", position=PathMotion(path, timing))
    document.new_scene(Scene(fps=24.0, frame_range=(1.0, 48.0), objects=[obj]))
    document.set_selected_object("paired")
    assert timeline.ruler.key_frames.tolist() == [1.0, 10.0, 30.0, 48.0]
    document.move_path_point("paired", 2, [8.0, 3.0, 2.0])  # the pairs stay on their joints
    assert timeline.ruler.key_frames.tolist() == [1.0, 10.0, 30.0, 48.0]
    document.delete_path_point("paired", 1)  # the pair on that joint goes with it
    assert timeline.ruler.key_frames.tolist() == [1.0, 30.0, 48.0]
    document.undo()
    assert timeline.ruler.key_frames.tolist() == [1.0, 10.0, 30.0, 48.0]


def test_a_new_frame_repaints_the_ruler_where_it_was_and_goes(qtbot, timeline, document):
    """The ruler repaints the old and the new current frame's strips, not its width; what is
    on screen then is what a whole repaint draws."""
    ruler = timeline.ruler
    document.set_current_frame(10.0)
    QApplication.processEvents()
    regions: list = []

    class Spy(QObject):
        def eventFilter(self, watched, event):
            if event.type() == QEvent.Type.Paint:
                regions.append(event.region().boundingRect())
            return False

    spy = Spy()
    ruler.installEventFilter(spy)
    for frame in (11.0, 12.0, 99.5, 100.0, 240.0, 1.0):
        regions.clear()
        old = ruler._cursor_rect() & ruler.rect()
        document.set_current_frame(frame)
        QApplication.processEvents()
        assert len(regions) == 1, frame
        painted = regions[0]
        assert painted.contains(old) and painted.contains(ruler._cursor_rect() & ruler.rect())
        if frame in (11.0, 12.0, 100.0):  # a frame or so from the last: two narrow strips
            assert painted.width() < ruler.width() / 4, frame
    ruler.removeEventFilter(spy)
    window = ruler.window()
    shown = ruler.screen().grabWindow(window.winId()).toImage()
    place = ruler.mapTo(window, QPoint(0, 0))
    assert shown.copy(QRect(place, ruler.size())) == ruler.grab().toImage()
