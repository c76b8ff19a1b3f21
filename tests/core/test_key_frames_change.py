"""``SceneObject.key_frames_change_with``: an edit it says leaves the key frames alone does leave
them alone (the timeline skips recomputing its ticks then)."""

from __future__ import annotations

import numpy as np
import pytest

from core.orientation import KeyedOrientation, LookAtOrientation, PathOrientation
from core.paths import insert_point, make_path, move_point, remove_point
from core.quaternion import Quaternion
from core.scene import SceneObject
from core.timing import EaseTiming, PairTiming, PathMotion
from core.track import Track

POINTS = np.array([[0.0, 0.0, 0.0], [4.0, 1.0, 0.0], [8.0, 0.0, 2.0], [12.0, 2.0, 0.0]])


def _eased() -> SceneObject:
    path = make_path("catmull-rom", POINTS)
    motion = PathMotion(path, EaseTiming("sine", 1.0, 48.0))
    tracks = {"bank": Track.from_keys([1.0, 30.0], [0.0, 20.0])}
    return SceneObject("eased", position=motion, tracks=tracks)


def _paired() -> SceneObject:
    path = make_path("catmull-rom", POINTS)
    timing = PairTiming(path, [1.0, 10.0, 30.0, 48.0])  # a frame at every joint
    return SceneObject("paired", position=PathMotion(path, timing))


EDITS = {
    "move a path point": lambda o: o.set_path(*move_point(o.position.path, 1, [4.0, 3.0, 1.0])),
    "insert a path point": lambda o: o.set_path(*insert_point(o.position.path, 2, [6, 1, 1])),
    "remove a path point": lambda o: o.set_path(*remove_point(o.position.path, 1)),
    "retime": lambda o: o.set_timing(EaseTiming("sine", 5.0, 40.0)),
    "add a channel": lambda o: o.set_track("x", Track.from_keys([3.0, 7.0], [0.0, 1.0])),
    "key orientation": lambda o: o.set_orientation(
        KeyedOrientation([2.0, 9.0], [Quaternion.identity(), Quaternion.identity()])
    ),
    "turn with the path": lambda o: o.set_orientation(PathOrientation("frenet")),
    "look at": lambda o: o.set_orientation(LookAtOrientation((0.0, 0.0, 0.0))),
}


@pytest.mark.parametrize("make", [_eased, _paired], ids=["eased", "paired"])
@pytest.mark.parametrize("name", sorted(EDITS))
def test_an_edit_said_not_to_change_the_key_frames_does_not(make, name):
    obj = make()
    before = obj.key_frames()
    record = EDITS[name](obj)
    changed = not np.array_equal(before, obj.key_frames())
    if not obj.key_frames_change_with(record.parts):
        assert not changed, f"{name}: the key frames changed, unflagged"


def test_a_path_edit_that_drops_a_paired_joint_is_flagged_and_changes_the_frames():
    obj = _paired()
    record = obj.set_path(*remove_point(obj.position.path, 1))
    assert obj.key_frames_change_with(record.parts)
    assert obj.key_frames().tolist() == [1.0, 30.0, 48.0]


def test_a_path_edit_under_an_ease_is_not_flagged():
    obj = _eased()
    record = obj.set_path(*move_point(obj.position.path, 1, [4.0, 3.0, 1.0]))
    assert record.parts == frozenset({"path"})
    assert not obj.key_frames_change_with(record.parts)
