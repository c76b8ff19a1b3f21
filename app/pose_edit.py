"""Moving and turning an object as a gesture (the viewport gizmo's), auto-key aware. Qt-free.

A ``PoseEdit`` takes world-space steps (a translation, or a turn about a world axis through the
object) from the press, each applied from the before-state, and decides what they change:

- an object on a path moves its path (every point translated; the timing stays on it);
- otherwise each of x, y, z the step changes is keyed at the current frame with auto-key on
  (the track made if missing); with auto-key off a keyed channel gets an unkeyed value (the
  Document's ``pending``) and a channel without keys moves the object's rest place (its parent
  offset: the model's one static position, so the object stays unanimated);
- a turn changes a fixed orientation's quaternion (the orientation is not animated, and the mode
  the animator chose stays: keying a rotation is the choice of keyed orientation), keys a keyed
  orientation at the current frame (auto-key on) or gives it an unkeyed orientation (off); the
  other modes (path-following, look-at) set the orientation themselves and refuse the turn.

Model changes go through one ``LiveEdit`` of the object, so a drag is one undo step; unkeyed
values are no undo step (they are not in the scene). ``cancel`` puts both back.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from core import organise
from core.bezier import Bezier
from core.edits import ObjectEdit, PathEdit
from core.orientation import FixedOrientation, KeyedOrientation, OrientationMode
from core.paths import SplinePath, joint_count, make_path
from core.quaternion import Quaternion
from core.scene import POSITION_CHANNELS, SceneObject
from core.track import Track
from core.transform import Transform

__all__ = [
    "SAME_KEY",
    "PoseEdit",
    "channel_values",
    "key_position",
    "keyed_with",
    "moved_rest",
    "translated_path",
]

SAME_KEY = 1e-6
"""An orientation key within this many frames of the current frame is replaced, not added."""
_TINY = 1e-12


def translated_path(path: Any, delta: ArrayLike) -> tuple[Any, PathEdit]:
    """The path with every point (and no tangent) moved by delta, its kind kept."""
    d = np.asarray(delta, dtype=np.float64).reshape(-1)
    if isinstance(path, SplinePath):
        kind, points, tangents, alpha = path.kind, path.points, path.tangents, path.alpha
    elif isinstance(path, Bezier):
        kind, points, tangents, alpha = "bezier", path.control_points, None, 0.0
    else:
        raise ValueError(f"path: a {type(path).__name__} path has no points to move")
    points = np.asarray(points, dtype=np.float64)
    if d.shape[0] != points.shape[1]:
        raise ValueError(f"delta: expected {points.shape[1]} numbers, got {d.shape[0]}")
    count, joints = points.shape[0], joint_count(path)
    edit = PathEdit.make(np.arange(count), np.arange(joints), range(count), count, joints)
    return make_path(kind, points + d, tangents, alpha), edit


def moved_rest(obj: SceneObject, step: ArrayLike) -> ObjectEdit:
    """Move obj's rest place (its parent offset) by step, in its own space."""
    offset = obj.parent_offset
    move = offset.apply_vectors(np.asarray(step, dtype=np.float64))
    obj.parent_offset = Transform(offset.position + move, offset.orientation, offset.scale)
    return ObjectEdit.make(("parent",))


def keyed_with(mode: OrientationMode, frame: float, q: Quaternion) -> KeyedOrientation:
    """A keyed orientation with q keyed at frame (replacing a key within ``SAME_KEY``)."""
    if not isinstance(mode, KeyedOrientation):
        raise ValueError(f"orientation: expected keyed orientation, got mode {mode.mode!r}")
    frames = np.array(mode.frames)
    keys = np.array(mode.quaternions)
    near = np.flatnonzero(np.abs(frames - frame) <= SAME_KEY)
    if near.size:
        keys[near[0]] = q.as_array()
    else:
        at = int(np.searchsorted(frames, frame))
        frames = np.insert(frames, at, frame)
        keys = np.insert(keys, at, q.as_array(), axis=0)
    return KeyedOrientation(frames, keys, mode.method, mode.bank)


def _unbanked(mode: OrientationMode, frame: float) -> Quaternion | None:
    """A fixed or keyed orientation's own quaternion at frame (before its bank), else None."""
    if isinstance(mode, FixedOrientation):
        return mode.quaternion
    if isinstance(mode, KeyedOrientation):
        q = KeyedOrientation(mode.frames, mode.quaternions, mode.method).orientations(frame)
        assert isinstance(q, Quaternion)
        return q
    return None


class PoseEdit:
    """One gesture moving or turning one object (module doc)."""

    def __init__(self, document: Any, obj: str, text: str) -> None:
        self._document = document
        self._name = obj
        self._frame = float(document.current_frame)
        target: SceneObject = document.scene_object(obj)
        scene = document.scene
        parent = (
            Transform()
            if target.parent is None
            else organise.world_transform(scene, target.parent, self._frame)
        )
        self._space = target.parent_offset.then(parent)
        """The object's own space into the world at the frame (where x/y/z and the path live)."""
        self._pending_before = document.pending
        self._turn_before = document.pending_orientations
        self._base = channel_values(document, obj)
        mode = target.orientation
        turned = self._turn_before.get(obj)
        self._orientation = turned if turned is not None else _unbanked(mode, self._frame)
        self._live = document.begin_edit(text, obj)
        self._keyed: set[str] = set()
        self._model_changed = False
        self._active = True

    @property
    def active(self) -> bool:
        """Whether the gesture is open (and its object edit too)."""
        return self._active and self._live.active

    @property
    def can_turn(self) -> bool:
        """Whether a turn applies (a fixed or keyed orientation)."""
        return self._orientation is not None

    def own_step(self, delta: ArrayLike) -> np.ndarray:
        """A world-space step as a step in the object's own space."""
        return np.asarray(self._space.inverse().apply_vectors(delta), dtype=np.float64)

    def move(self, delta: ArrayLike) -> bool:
        """Apply a translation (world units, from the press); False once the edit ended."""
        return self.move_own(self.own_step(np.asarray(delta, dtype=np.float64).reshape(3)))

    def move_own(self, step: ArrayLike) -> bool:
        """Apply a translation in the object's own space (where its x, y, z and path live), from
        the press; False once the edit ended."""
        if not self.active:
            return False
        step = np.asarray(step, dtype=np.float64).reshape(3)
        auto = bool(self._document.auto_key)
        frame, name = self._frame, self._name
        target: SceneObject = self._document.scene_object(name)
        pending: dict[tuple[str, str], float] = {}
        keyed: set[str] = set()
        on_path = target.position is not None and hasattr(target.position, "path")
        changes: list[Any] = []
        if on_path:
            if np.any(np.abs(step) > _TINY):
                changes.append(lambda o: o.set_path(*translated_path(o.position.path, step)))
        else:
            rest = np.zeros(3)
            for i, channel in enumerate(POSITION_CHANNELS):
                if abs(step[i]) <= _TINY:
                    continue
                if channel in target.expressions:
                    raise ValueError(f"move: {name}.{channel} is an expression, not a value")
                value = self._base[channel] + float(step[i])
                if auto:
                    changes.append(_key(channel, frame, value))
                    keyed.add(channel)
                elif channel in target.tracks:
                    pending[name, channel] = value
                else:
                    rest[i] = step[i]
            if np.any(rest):
                changes.append(lambda o: moved_rest(o, rest))
        self._step(changes, pending, {})
        self._keyed = keyed
        return True

    def turn(self, axis: ArrayLike, angle: float) -> bool:
        """Apply a turn by angle (radians, right-handed) about a world axis through the object;
        False once the edit ended. Refused (ValueError) for an orientation set by its mode."""
        if not self.active:
            return False
        target: SceneObject = self._document.scene_object(self._name)
        mode = target.orientation
        if self._orientation is None:
            raise ValueError(
                f"rotate: {self._name!r} has a {mode.mode} orientation, set by its mode; "
                "rotate a fixed or keyed orientation"
            )
        world_turn = Quaternion.from_axis_angle(np.asarray(axis, dtype=np.float64), float(angle))
        base = self._space.orientation
        q = (self._orientation * base * world_turn * base.inverse()).normalized()
        changes: list[Any] = []
        turned: dict[str, Quaternion] = {}
        if abs(angle) > _TINY:
            if isinstance(mode, FixedOrientation):
                changes.append(lambda o: o.set_orientation(FixedOrientation(q, bank=mode.bank)))
            elif self._document.auto_key:
                frame = self._frame
                changes.append(lambda o: o.set_orientation(keyed_with(mode, frame, q)))
            else:
                turned[self._name] = q
        self._step(changes, {}, turned)
        return True

    def _step(
        self,
        changes: list[Any],
        pending: dict[tuple[str, str], float],
        turned: dict[str, Quaternion],
    ) -> None:
        document = self._document
        if changes or self._model_changed:

            def apply(o: SceneObject) -> ObjectEdit:
                record = ObjectEdit.make(())
                for change in changes:
                    record = record.then(change(o))
                return record

            self._live.apply(apply)
            self._model_changed = bool(changes)
        self._restore_pending()
        if pending or turned:
            document.set_pending(pending, turned)

    def _restore_pending(self) -> None:
        document = self._document
        if document.pending == self._pending_before and (
            document.pending_orientations == self._turn_before
        ):
            return
        document.revert_pending(self._name)
        mine = {k: v for k, v in self._pending_before.items() if k[0] == self._name}
        turns = {k: v for k, v in self._turn_before.items() if k == self._name}
        document.set_pending(mine, turns)

    def commit(self) -> bool:
        """End the gesture: the model change as one undo step (True if one was pushed)."""
        if not self._active:
            return False
        self._active = False
        if not self._model_changed:
            self._live.cancel()
            return False
        pushed = bool(self._live.commit())
        if pushed and self._keyed:  # the keys it made become the selection, as an insert's
            target: SceneObject = self._document.scene_object(self._name)
            chosen = {}
            for channel in sorted(self._keyed):
                frames = np.asarray(target.tracks[channel].frames)
                chosen[self._name, channel] = [int(np.argmin(np.abs(frames - self._frame)))]
            self._document.set_selected_keys(chosen)
        return pushed

    def cancel(self) -> bool:
        """End the gesture and put back the model and the unkeyed values of before."""
        if not self._active:
            return False
        self._active = False
        self._live.cancel()
        self._restore_pending()
        return True


def _key(channel: str, frame: float, value: float) -> Any:
    """An edit keying channel at frame with value (the track made if missing)."""

    def edit(o: SceneObject) -> ObjectEdit:
        track = o.tracks.get(channel)
        if track is None:
            return o.set_track(channel, Track.from_keys([frame], [value]))
        return ObjectEdit.keys(channel, track.insert_key(*track.cycle_key(frame, value)))

    return edit


def channel_values(document: Any, obj: str) -> dict[str, float]:
    """obj's x, y, z channel values as they show at the current frame: an unkeyed value, else
    the track's value, else 0 (no track)."""
    frame = float(document.current_frame)
    target: SceneObject = document.scene_object(obj)
    pending = document.pending
    out = {}
    for channel in POSITION_CHANNELS:
        track = target.tracks.get(channel)
        now = 0.0 if track is None else float(track.evaluate(frame))
        out[channel] = float(pending.get((obj, channel), now))
    return out


def key_position(document: Any, obj: str) -> bool:
    """Key obj's x, y and z at the current frame as they show (an unkeyed value as it is), the
    tracks made where missing: one undo step "Insert 3 keys". An object on a path keys only the
    x/y/z offsets it has (its path gives its place). False if nothing was keyed."""
    frame = float(document.current_frame)
    target: SceneObject = document.scene_object(obj)
    on_path = target.position is not None
    values = {
        channel: value
        for channel, value in channel_values(document, obj).items()
        if channel not in target.expressions and (channel in target.tracks or not on_path)
    }
    if not values:
        return False

    def edit(o: SceneObject) -> ObjectEdit:
        record = ObjectEdit.make(())
        for channel, value in values.items():
            record = record.then(_key(channel, frame, value)(o))
        return record

    text = f"Insert {len(values)} key" + ("s" if len(values) != 1 else "")
    return bool(document.apply_edit(text, obj, edit))
