"""The ease profile's gesture rules and speed axis with plain numbers and drag events: no Qt."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.views.drag import Modifiers
from app.views.ease_view.gestures import (
    FREE_GAP,
    MIN_GAP,
    chosen_parameter,
    key_drag,
    line_text,
    parameter_drag,
    parameter_frame,
)
from app.views.ease_view.model import HOLD_ROOM, curve_samples, fastest, speed_range
from core.scene import Scene, SceneObject
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming
from tests.app._headless import ObjectEditStub, qt_modules_after_import

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"
CTRL = Modifiers(ctrl=True)
NONE = Modifiers()


def _puck(timing: EaseTiming | None = None) -> SceneObject:
    """The lecture's puck: at rest until 22, fastest at 34, stopped at 67 (unless ``timing``)."""
    puck = Scene.load(EXAMPLES / "accelerate_then_stop.json").objects["puck"]
    if timing is not None:
        puck.position = PathMotion(puck.position.path, timing)
    return puck


def _drag_line(obj: SceneObject, name: str, dframe: float, modifiers: Modifiers = NONE):
    """Press on a parameter's line a third of a frame off it, move by dframe; the drag."""
    timing = obj.position.timing
    press = parameter_frame(timing, name) + 0.3
    drag = parameter_drag(ObjectEditStub(obj), timing, name, press)
    drag.move((press + dframe, 0.0), pixels=(10.0 * dframe, 0.0), modifiers=modifiers)
    return drag


def test_a_line_lands_on_whole_frames_unless_ctrl_is_held():
    sine = EaseTiming("sine", 10.0, 50.0)
    puck = _puck(sine)
    _drag_line(puck, "end", 4.9)
    assert puck.position.timing.end == 55.0
    puck = _puck(sine)
    _drag_line(puck, "end", 4.9, CTRL)
    assert puck.position.timing.end == pytest.approx(54.9)


def test_lines_on_one_frame_split_by_the_drag_direction():
    assert _puck().position.timing.speed_constraints == (22.0, (34.0, 34.0), 67.0)
    for name, dframe, constraints in (
        ("a", 5.0, (22.0, (34.0, 39.0), 67.0)),  # right: the last of them
        ("a", -5.0, (22.0, (29.0, 34.0), 67.0)),  # left: the first
        ("b", -5.0, (22.0, (29.0, 34.0), 67.0)),
    ):
        puck = _puck()
        _drag_line(puck, name, dframe)
        assert puck.position.timing.speed_constraints == constraints
    timing = _puck().position.timing
    assert chosen_parameter(timing, "b", 0.0) == "b", "no direction yet: the line pressed"


def test_an_ease_keeps_its_gap_and_its_lines_never_cross():
    puck = _puck()
    _drag_line(puck, "end", -60.0)
    rest, (b1, b2), stop = puck.position.timing.speed_constraints
    # speed constraints keep the fastest frame strictly inside: a gap each side of it
    assert (rest, b1, b2, stop) == (22.0, 22.0 + MIN_GAP, 22.0 + MIN_GAP, 22.0 + 2 * MIN_GAP)
    puck = _puck()
    _drag_line(puck, "end", -60.0, CTRL)
    assert puck.position.timing.end == pytest.approx(22.0 + 2 * FREE_GAP)
    puck = _puck()
    _drag_line(puck, "start", 18.0)  # past t1 and t2 at 34: they are pushed along
    rest, (b1, b2), stop = puck.position.timing.speed_constraints
    assert rest == 40.0 and b1 == b2 == 40.0 + MIN_GAP and stop == 67.0


def test_a_pair_frame_stays_between_its_neighbours():
    cart = Scene.load(EXAMPLES / "showcase.json").objects["cart"]
    assert isinstance(cart.position.timing, PairTiming)
    assert cart.position.timing.frames == [1.0, 70.0, 160.0, 240.0]
    _drag_line(cart, "joint1", 400.0)
    assert cart.position.timing.frames == [1.0, 160.0 - MIN_GAP, 160.0, 240.0]
    assert line_text("joint1") == "Change timing" and line_text("a") == "Change ease"


def test_a_finished_line_drag_is_one_commit_and_an_escape_restores_the_timing():
    puck = _puck()
    before = puck.position.timing
    timing = puck.position.timing
    edit = ObjectEditStub(puck)
    drag = parameter_drag(edit, timing, "end", 67.0)
    for frame in (68.0, 70.0, 72.0):
        drag.move((frame, 0.0))
    assert puck.position.timing.end == 72.0
    assert drag.cancel() and edit.cancelled
    assert puck.position.timing == before


def _balloon() -> SceneObject:
    return Scene.load(EXAMPLES / "showcase.json").objects["balloon"]


def _key(obj: SceneObject) -> tuple[float, float]:
    track = obj.position.timing.track
    return float(track.frames[1]), float(track.values[1])


def test_a_timing_key_moves_on_whole_frames_between_its_neighbours_and_within_0_1():
    balloon = _balloon()
    timing = balloon.position.timing
    assert isinstance(timing, TrackTiming)
    assert _key(balloon) == (100.0, 0.25)
    edit = ObjectEditStub(balloon)
    drag = key_drag(edit, timing, 1, (100.2, 0.27))
    drag.move((120.5, 0.47))
    assert _key(balloon) == pytest.approx((120.0, 0.45))
    drag.move((120.5, 0.47), modifiers=CTRL)
    assert _key(balloon) == pytest.approx((120.3, 0.45))
    drag.move((900.0, 5.0))
    assert _key(balloon) == (239.0, 1.0), "a frame before the last key, s at most 1"
    drag.move((-900.0, -5.0))
    assert _key(balloon) == (2.0, 0.0)
    assert edit.records[-1].parts == {"timing"}
    assert drag.finish() and edit.committed


def test_shift_locks_a_key_drag_to_its_frame_or_its_value():
    balloon = _balloon()
    drag = key_drag(ObjectEditStub(balloon), balloon.position.timing, 1, (100.0, 0.25))
    drag.move((130.0, 0.3), pixels=(60.0, -8.0), modifiers=Modifiers(shift=True))
    assert _key(balloon) == (130.0, 0.25), "moved along the frames: the value is held"


def test_the_speed_axis_fits_the_peak_and_holds_within_a_burst_while_it_fills_it():
    assert speed_range(1.0, (0.0, 5.0), holding=False) == pytest.approx((-0.04, 1.08))
    assert speed_range(1.0, (-0.1, 2.0), holding=True) is None, "over half of it: held"
    grown = speed_range(1.0, (-0.1, 1.0), holding=True)  # the peak would leave the axis
    assert grown == pytest.approx((-0.04 * HOLD_ROOM, 1.08 * HOLD_ROOM))
    shrunk = speed_range(1.0, (-0.1, 3.0), holding=True)  # the peak fills too little of it
    assert shrunk == pytest.approx((-0.04 * HOLD_ROOM, 1.08 * HOLD_ROOM))


def test_the_fastest_frames_of_a_plateau_are_its_two_ends():
    frames = np.arange(10.0)
    speed = np.array([0, 1, 2, 3, 3, 3, 2, 1, 0, 0], dtype=np.float64)
    assert fastest(frames, speed) == (3.0, 3.0, 5.0)
    assert fastest(frames, np.zeros(10)) == (0.0, 0.0, 0.0)


def test_a_timing_is_sampled_at_its_parameters_and_keys_too():
    timing = _puck().position.timing
    frames = curve_samples(timing, 1.0, 90.0)
    assert {22.0, 34.0, 67.0} <= set(frames.tolist())
    assert np.all(np.diff(frames) > 0.0)
    keys = _balloon().position.timing
    assert {1.0, 100.0, 240.0} <= set(curve_samples(keys, 1.0, 240.0).tolist())


@pytest.mark.parametrize("module", ["app.views.ease_view.gestures", "app.views.ease_view.model"])
def test_the_rules_and_the_model_helpers_import_no_qt(module):
    assert qt_modules_after_import(module) == []
