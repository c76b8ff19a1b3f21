"""``SceneObject.restore(snapshot, changed)``: putting back only the parts an edit's record names
gives the snapshot's state exactly, for every kind of object edit (a live drag restores so at
each step, and keeps the tracks it did not touch as they are)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.pose_edit import moved_rest
from core.edits import ObjectEdit
from core.orientation import KeyedOrientation, LookAtOrientation, PathOrientation
from core.paths import insert_point, make_path, move_point
from core.quaternion import Quaternion
from core.scene import Camera, Scene, SceneObject
from core.scene_io.scene import scene_to_dict
from core.shape import Shape, ShapeKeys
from core.timing import EaseTiming, PairTiming, PathMotion
from core.track import Track
from core.transform import Transform

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
POINTS = np.array([[0.0, 0.0, 0.0], [4.0, 1.0, 0.0], [8.0, 0.0, 2.0], [12.0, 2.0, 0.0]])


def _mover() -> SceneObject:
    path = make_path("catmull-rom", POINTS)
    tracks = {
        "bank": Track.from_keys([1.0, 30.0], [0.0, 20.0]),
        "y": Track.from_keys([1.0, 10.0, 20.0], [0.0, 1.0, 0.5]),
    }
    obj = SceneObject(
        "mover", position=PathMotion(path, EaseTiming("sine", 1.0, 48.0)), tracks=tracks
    )
    obj.parent_offset = Transform((1.0, 2.0, 3.0), Quaternion.identity(), 2.0)
    return obj


def _paired() -> SceneObject:
    path = make_path("catmull-rom", POINTS)
    return SceneObject("paired", position=PathMotion(path, PairTiming(path, [1, 10, 30, 48])))


def _camera() -> Camera:
    return Camera("camera", tracks={"x": Track.from_keys([1.0, 9.0], [0.0, 4.0])})


def _key_move(channel: str):
    def edit(o: SceneObject) -> ObjectEdit:
        return ObjectEdit.keys(channel, o.tracks[channel].move_keys([0], 2.0, 0.5))

    return edit


EDITS = {
    "move a path point": lambda o: o.set_path(*move_point(o.position.path, 1, [4.0, 3.0, 1.0])),
    "insert a path point": lambda o: o.set_path(*insert_point(o.position.path, 2, [6, 1, 1])),
    "retime": lambda o: o.set_timing(EaseTiming("sine", 5.0, 40.0)),
    "move a key": _key_move("bank"),
    "replace a track": lambda o: o.set_track("y", Track.from_keys([3.0, 7.0], [0.0, 1.0])),
    "key orientation": lambda o: o.set_orientation(
        KeyedOrientation([2.0, 9.0], [Quaternion.identity(), Quaternion.identity()])
    ),
    "turn with the path": lambda o: o.set_orientation(PathOrientation("frenet")),
    "look at": lambda o: o.set_orientation(LookAtOrientation((0.0, 0.0, 0.0))),
    "scale": lambda o: o.set_scale(3.0),
    "look": lambda o: o.set_look(colour="#123456", model="box", size=2.5),
    "rest place": lambda o: moved_rest(o, [1.0, -2.0, 0.5]),
    "shape": lambda o: o.set_shape(
        ShapeKeys([1, 25], [Shape(SQUARE, closed=True), Shape(SQUARE * 2.0, closed=True)])
    ),
}
CAMERA_EDITS = {
    "move a key": _key_move("x"),
    "fov": lambda o: o.set_fov(35.0),
    "clip": lambda o: o.set_clip(0.5, 900.0),
    "look": lambda o: o.set_look(colour="#abcdef"),
}


def _state(obj: SceneObject) -> str:
    """Everything a scene file keeps of obj, as text."""
    scene = Scene(objects=[obj]) if not isinstance(obj, Camera) else Scene(camera=obj)
    text = json.dumps(scene_to_dict(scene), sort_keys=True)
    scene.arrange([], None)  # obj back to belonging to no scene, as it came
    return text


def _check(obj: SceneObject, edit) -> None:
    snapshot = obj.copy()
    before = _state(snapshot)
    kept = dict(obj.tracks)
    record = edit(obj)
    assert _state(obj) != before, "the edit changed nothing: the check would be empty"
    obj.restore(snapshot, record)
    assert _state(obj) == before
    assert _state(snapshot) == before  # the snapshot stays untouched
    for channel, track in obj.tracks.items():
        if channel in kept and channel not in record.tracks:
            assert track is kept[channel]  # not touched, not copied
    np.testing.assert_array_equal(obj.key_frames(), snapshot.key_frames())


@pytest.mark.parametrize("name", sorted(EDITS))
def test_restoring_the_parts_an_edit_names_gives_the_snapshot_back(name):
    make = _paired if name in ("move a path point", "insert a path point") else _mover
    for maker in {make, _mover}:
        _check(maker(), EDITS[name])


@pytest.mark.parametrize("name", sorted(CAMERA_EDITS))
def test_a_camera_restored_part_by_part_is_its_snapshot(name):
    _check(_camera(), CAMERA_EDITS[name])


def test_a_change_of_channels_restores_the_whole_object():
    obj = _mover()
    snapshot = obj.copy()
    before = _state(snapshot)
    record = obj.set_track("z", Track.from_keys([1.0, 5.0], [0.0, 2.0]))
    assert "channels" in record.parts
    obj.restore(snapshot, record)
    assert _state(obj) == before and set(obj.tracks) == {"bank", "y"}


def test_a_step_of_a_path_drag_leaves_the_tracks_alone():
    """The point of restoring by parts: a path edit's step copies no track back."""
    obj = _mover()
    snapshot = obj.copy()
    bank = obj.tracks["bank"]
    columns = bank.frames
    record = EDITS["move a path point"](obj)
    obj.restore(snapshot, record)
    assert obj.tracks["bank"] is bank and bank.frames is columns


def test_paths_and_their_tables_are_shared_by_copies_their_arrays_read_only():
    """A path and its arc-length table never change once made (an edit makes new ones), so an
    undo snapshot or a drag step's restore shares them instead of copying every array."""
    import copy

    from core.bezier import Bezier

    obj = _mover()
    motion = obj.position
    twin = obj.copy()
    assert twin.position is not motion
    assert twin.position.path is motion.path and twin.position.table is motion.table
    for path in (motion.path, Bezier([[0.0, 0.0], [1.0, 2.0], [3.0, 0.0]])):
        assert copy.copy(path) is path and copy.deepcopy(path) is path
        arrays = [
            getattr(path, name)
            for name in ("points", "coefficients", "control_points")
            if hasattr(path, name)
        ]
        assert arrays and not any(np.asarray(a).flags.writeable for a in arrays)
