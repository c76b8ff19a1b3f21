"""Scenes: objects in a hierarchy, a camera, and their world transforms baked over frames.

A ``SceneObject`` has a position (a path motion, or the "x", "y", "z" tracks; missing channels
are 0), an orientation mode (``core.orientation``; local axes are defined there), a uniform scale
and named tracks. Channels layer on top of the modes: the x/y/z tracks are added to a path
motion's position (an offset, e.g. a bob along a path), the "bank" track (degrees) adds to the
orientation mode's own bank, and the "scale" track multiplies the constant ``scale``. Other
channels ("wing_flap", …) are carried for scripts and files; the transforms ignore them.

Hierarchy (the seed's order): a child's position, orientation and path live in its parent's
space, so for the parent P (world position p_P, orientation q_P, uniform scale s_P)::

    world_position = p_P + q_P.rotate(s_P · local_position)
    world_q        = local_q * q_P    # so world_q.rotate(v) == q_P.rotate(local_q.rotate(v))
    world_scale    = s_P · local_scale

Look-at orientations are defined in world space (``LookAtOrientation``) and take their target's
world position: an object's position is evaluated before its orientation, so two objects may look
at each other; only genuine dependency cycles (a parent loop, or an object that looks at its own
descendant) are refused, with a ValueError naming the objects.

Speed (``bake``) is world speed in scene units per frame, analytic for objects without a
parent (a path motion's own ``speed``, or |velocity| from the tracks' derivatives); for a child
the world velocity v_P + (dR_P/dt)(s_P p) + R_P(ṡ_P p + s_P ṗ) is analytic except for the
parent's rotation rate dR_P/dt, a central difference of the parent's world orientation with a
step of ``ANGULAR_STEP`` frames (where the parent's angular velocity jumps, e.g. at a slerp key,
it gives the mean of the two sides). Where a track's curve is vertical at a key (the steep end
of a circ easing, a vertical handle: the value moves in no time) its rate is the chord over the
``VERTICAL_STEP`` frame after the key (before the last key), so a bake is finite at every frame.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Collection, Iterable, Iterator, Mapping
from dataclasses import dataclass
from itertools import pairwise
from os import PathLike
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from core import validate
from core.curve import FloatArray, as_parameter
from core.edits import OBJECT_PARTS, ObjectEdit, PathEdit, TrackEdit
from core.orientation import (
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    OrientationContext,
    OrientationMode,
    apply_bank,
)
from core.quaternion import Quaternion, multiply_rows, rotate_vectors
from core.render import RenderSettings
from core.timing import PairTiming, TrackTiming
from core.track import Track

__all__ = [
    "ANGULAR_STEP",
    "BANK_CHANNEL",
    "DEFAULT_FOV",
    "POSITION_CHANNELS",
    "SCALE_CHANNEL",
    "VERTICAL_STEP",
    "Camera",
    "Scene",
    "SceneObject",
    "WorldState",
]

POSITION_CHANNELS = ("x", "y", "z")
"""Track channels giving (or offsetting) an object's position in its parent's space."""
SCALE_CHANNEL = "scale"
"""Track channel of the uniform scale (multiplies ``SceneObject.scale``)."""
BANK_CHANNEL = "bank"
"""Track channel of the bank angle in degrees (adds to the orientation mode's bank)."""
DEFAULT_FOV = 40.0
"""A camera's default vertical field of view in degrees (about a 33 mm lens on a 24 mm gate)."""
VERTICAL_STEP = 1.0
"""Frames over which a vertical track's rate is averaged (module doc)."""
ANGULAR_STEP = 1e-3
"""Frames either side of the central difference that gives a parent's rotation rate (speed)."""


def _channel(obj: SceneObject, channel: str, frames: FloatArray, n: int) -> FloatArray | None:
    """Values (or n-th derivatives) of obj.tracks[channel] at frames, None if there is no track."""
    track = obj.tracks.get(channel)
    if track is None:
        return None
    values = np.asarray(track.evaluate(frames, n), dtype=np.float64).reshape(-1)
    if n == 1 and values.shape == frames.shape and np.any(np.isinf(values)):
        # A vertical curve at a key: the chord over the next frame (the last key: the one before),
        # as a key's rate is its outgoing segment's.
        steep = np.flatnonzero(np.isinf(values))
        at = frames[steep]
        step = np.where(at >= track.frame_range[1], -VERTICAL_STEP, VERTICAL_STEP)
        change = np.asarray(track.evaluate(at + step, 0) - track.evaluate(at, 0), dtype=np.float64)
        values[steep] = change / step
    if values.shape != frames.shape or not np.all(np.isfinite(values)):
        raise ValueError(
            f"object {obj.name!r}: tracks[{channel!r}] gave {values.shape[0]} values "
            f"(expected {frames.shape[0]} finite ones)"
        )
    return values


def _padded(values: Any, count: int, name: str) -> FloatArray:
    """(N, 2) or (N, 3) points from a path motion as (N, 3), z = 0 for a 2-D path."""
    array = np.asarray(values, dtype=np.float64).reshape(count, -1)
    if array.shape[1] == 2:
        return np.concatenate([array, np.zeros((count, 1))], axis=1)
    if array.shape[1] != 3:
        raise ValueError(f"{name}: expected 2-D or 3-D points, got dimension {array.shape[1]}")
    return array


class SceneObject:
    """A named animated object: position, orientation, uniform scale and tracks, maybe a parent."""

    def __init__(
        self,
        name: str,
        parent: str | None = None,
        position: Any = None,
        orientation: OrientationMode | None = None,
        tracks: Mapping[str, Any] | None = None,
        scale: float = 1.0,
    ) -> None:
        """position: a PathMotion (path + timing) or None (the x/y/z tracks give it); orientation:
        a mode of core.orientation (None: fixed identity); tracks: channel → Track."""
        self._name = validate.name(name)
        self.parent = parent
        self.position = position
        self.orientation = orientation if orientation is not None else FixedOrientation()
        self.tracks = dict(tracks) if tracks is not None else {}
        self.scale = scale

    @property
    def name(self) -> str:
        """The object's name, unique in its scene (read-only)."""
        return self._name

    @property
    def parent(self) -> str | None:
        """The parent object's name, or None for an object at the root."""
        return self._parent

    @parent.setter
    def parent(self, value: str | None) -> None:
        self._parent = None if value is None else validate.name(value, "parent")
        if self._parent == self._name:
            raise ValueError(f"parent: object {self._name!r} cannot be its own parent")

    @property
    def position(self) -> Any:
        """The path motion giving the position, or None (then the x/y/z tracks give it)."""
        return self._position

    @position.setter
    def position(self, value: Any) -> None:
        if value is not None:
            missing = [
                a for a in ("position", "velocity", "speed", "u_at") if not hasattr(value, a)
            ]
            if missing or not hasattr(value, "path"):
                raise ValueError(
                    f"position: expected a PathMotion (path, position, velocity, speed, u_at) "
                    f"or None, got {value!r}"
                )
        self._position = value

    @property
    def orientation(self) -> OrientationMode:
        """The orientation mode (relative to the parent)."""
        return self._orientation

    @orientation.setter
    def orientation(self, value: OrientationMode) -> None:
        if not isinstance(value, OrientationMode):
            raise ValueError(f"orientation: expected an orientation mode, got {value!r}")
        self._orientation = value

    @property
    def tracks(self) -> dict[str, Any]:
        """Channel name → Track; a plain dict scripts may change ("x", "y", "z", "scale", "bank",
        extras)."""
        return self._tracks

    @tracks.setter
    def tracks(self, value: Mapping[str, Any]) -> None:
        tracks = dict(value)
        for channel, track in tracks.items():
            validate.name(channel, "tracks")
            if not callable(getattr(track, "evaluate", None)):
                raise ValueError(f"tracks[{channel!r}]: expected a Track, got {track!r}")
        self._tracks = tracks

    @property
    def scale(self) -> float:
        """The constant uniform scale (> 0); a "scale" track multiplies it."""
        return self._scale

    @scale.setter
    def scale(self, value: float) -> None:
        self._scale = validate.positive(value, "scale")

    @property
    def look_at_target(self) -> str | None:
        """The name of the object this one looks at, if its orientation looks at an object."""
        mode = self._orientation
        if isinstance(mode, LookAtOrientation) and isinstance(mode.target, str):
            return mode.target
        return None

    def copy(self) -> SceneObject:
        """An independent deep copy (path, timing, orientation, tracks, scale, fov), numpy
        columns as read-only as the original's: an undo snapshot."""
        memo: dict[int, Any] = {}
        out = copy.deepcopy(self, memo)
        for original in memo.get(id(memo), ()):
            if isinstance(original, np.ndarray) and not original.flags.writeable:
                twin = memo.get(id(original))
                if isinstance(twin, np.ndarray):
                    twin.flags.writeable = False
        return out

    def restore(self, snapshot: SceneObject) -> ObjectEdit:
        """Put a snapshot's state into this object in place (the snapshot stays untouched), so
        whoever holds the object, or one of its tracks, sees the restored state."""
        if type(self) is not type(snapshot) or self._name != snapshot.name:
            raise ValueError(
                f"snapshot: a {type(snapshot).__name__} {snapshot.name!r} cannot restore "
                f"{type(self).__name__} {self._name!r}"
            )
        before = {channel: len(track) for channel, track in self._tracks.items()}
        live = dict(self._tracks)
        fresh = snapshot.copy()
        self.__dict__.clear()
        self.__dict__.update(fresh.__dict__)
        for channel, track in list(self._tracks.items()):
            kept = live.get(channel)
            if isinstance(kept, Track) and isinstance(track, Track):
                kept.restore(track)  # whoever holds the channel's track sees the restored keys
                self._tracks[channel] = kept
        after = {channel: len(track) for channel, track in self._tracks.items()}
        tracks = {
            channel: TrackEdit.replaced(before.get(channel, 0), after.get(channel, 0))
            for channel in before.keys() | after.keys()
        }
        return ObjectEdit.make(OBJECT_PARTS, tracks)

    # -- edits that say what they changed (core.edits.ObjectEdit) ------------------------------

    def _motion(self) -> Any:
        motion = self._position
        if motion is None or not callable(getattr(motion, "on_path", None)):
            raise ValueError(f"obj: object {self._name!r} has no path")
        return motion

    def set_path(self, path: Any, edit: PathEdit | None = None) -> ObjectEdit:
        """Move along a new path, the timing following it (``PathMotion.on_path``; an edit's
        joint map carries position-time pairs along)."""
        motion = self._motion()
        self.position = motion.on_path(path, None if edit is None else edit.joint_map)
        return ObjectEdit.make(("path",), path=edit)

    def set_timing(self, timing: Any) -> ObjectEdit:
        """Keep the path, change its timing (position-time pairs are put on this path)."""
        self.position = self._motion().with_timing(timing)
        return ObjectEdit.make(("timing",))

    def set_orientation(self, mode: OrientationMode) -> ObjectEdit:
        """Change the orientation mode."""
        self.orientation = mode
        return ObjectEdit.make(("orientation",))

    def set_track(self, channel: str, track: Any) -> ObjectEdit:
        """Add the channel's track, or replace it (its keys are the edit's targets)."""
        old = self._tracks.get(channel)
        tracks = dict(self._tracks)
        tracks[channel] = track
        self.tracks = tracks
        count = len(track)
        record = TrackEdit.replaced(0 if old is None else len(old), count, np.arange(count))
        parts = ("keys",) if old is not None else ("channels",)
        return ObjectEdit.make(parts, {channel: record})

    def remove_track(self, channel: str) -> ObjectEdit:
        """Remove a channel and its track."""
        if channel not in self._tracks:
            raise ValueError(f"channel: object {self._name!r} has no track {channel!r}")
        old = self._tracks.pop(channel)
        return ObjectEdit.make(("channels",), {channel: TrackEdit.replaced(len(old), 0)})

    def set_scale(self, scale: float) -> ObjectEdit:
        """Change the constant uniform scale."""
        self.scale = scale
        return ObjectEdit.make(("scale",))

    def key_frames(self) -> FloatArray:
        """Sorted distinct frames of every key the object has: its tracks, a keyed orientation
        and its bank, and the keys or given pair frames of its path timing (a timeline's ticks)."""
        chunks: list[FloatArray] = [np.empty(0)]
        chunks += [np.asarray(track.frames, dtype=np.float64) for track in self._tracks.values()]
        orientation = self._orientation
        if isinstance(orientation, KeyedOrientation):
            chunks.append(np.asarray(orientation.frames, dtype=np.float64))
        bank = getattr(orientation, "bank", None)
        if bank is not None and hasattr(bank, "frames"):
            chunks.append(np.asarray(bank.frames, dtype=np.float64))
        timing = getattr(self._position, "timing", None)
        if isinstance(timing, TrackTiming):
            chunks.append(np.asarray(timing.track.frames, dtype=np.float64))
        elif isinstance(timing, PairTiming):
            chunks.append(np.asarray(timing.pair_frames, dtype=np.float64))
        return np.unique(np.concatenate(chunks))

    def local_position(self, frames: ArrayLike, n: int = 0) -> FloatArray:
        """Position (n = 0) or velocity per frame (n = 1) in the parent's space, (N, 3) or (3,)."""
        f, scalar = as_parameter(frames, "frames")
        if n not in (0, 1):
            raise ValueError(f"n: expected 0 (position) or 1 (velocity), got {n!r}")
        if n == 0:
            out, _ = self._placed(f)
        else:
            out = np.zeros((f.shape[0], 3))
            if self._position is not None:
                out = _padded(self._position.velocity(f), f.shape[0], "position")
            self._offset(out, f, 1)
        return out[0] if scalar else out

    def _placed(self, frames: FloatArray) -> tuple[FloatArray, FloatArray | None]:
        """Positions (N, 3) at frames (N,) and the path parameters u behind them (None without a
        path motion): the scene hands u on to the orientation instead of computing it again."""
        motion = self._position
        u = None
        if motion is None:
            out = np.zeros((frames.shape[0], 3))
        elif hasattr(motion, "u_at") and hasattr(motion, "path"):
            u = np.asarray(motion.u_at(frames), dtype=np.float64).reshape(-1)
            out = _padded(motion.path.evaluate(u), frames.shape[0], "position")
        else:
            out = _padded(motion.position(frames), frames.shape[0], "position")
        self._offset(out, frames, 0)
        return out, u

    def _offset(self, out: FloatArray, frames: FloatArray, n: int) -> None:
        """Add the x/y/z tracks (or their derivatives) to out (N, 3) in place."""
        for axis, channel in enumerate(POSITION_CHANNELS):
            values = _channel(self, channel, frames, n)
            if values is not None:
                out[:, axis] += values

    def local_scale(self, frames: ArrayLike, n: int = 0) -> FloatArray:
        """The uniform scale (n = 0) or its rate per frame (n = 1): scale × the "scale" track."""
        f, scalar = as_parameter(frames, "frames")
        values = _channel(self, SCALE_CHANNEL, f, n)
        if values is None:
            out = np.full(f.shape, self._scale if n == 0 else 0.0)
        else:
            out = self._scale * values
        return out[0] if scalar else out

    def __repr__(self) -> str:
        parent = "" if self._parent is None else f", parent={self._parent!r}"
        return f"{type(self).__name__}({self._name!r}{parent})"


class Camera(SceneObject):
    """A scene object with a vertical field of view; it looks along its local forward (−z)."""

    def __init__(
        self,
        name: str = "camera",
        parent: str | None = None,
        position: Any = None,
        orientation: OrientationMode | None = None,
        tracks: Mapping[str, Any] | None = None,
        scale: float = 1.0,
        fov: float = DEFAULT_FOV,
    ) -> None:
        """fov: the vertical field of view in degrees, in (0, 180)."""
        super().__init__(name, parent, position, orientation, tracks, scale)
        self.fov = fov

    @property
    def fov(self) -> float:
        """The vertical field of view in degrees (the horizontal one follows from the aspect)."""
        return self._fov

    @fov.setter
    def fov(self, value: float) -> None:
        self._fov = validate.positive(value, "fov", 180.0)

    def set_fov(self, fov: float) -> ObjectEdit:
        """Change the vertical field of view (degrees)."""
        self.fov = fov
        return ObjectEdit.make(("fov",))


@dataclass
class _World:
    """World transforms of every object at a set of frames (plus the local parts speed reuses)."""

    position: dict[str, FloatArray]
    orientation: dict[str, FloatArray]
    scale: dict[str, FloatArray]
    local_position: dict[str, FloatArray]
    local_scale: dict[str, FloatArray]


Node = tuple[str, str]  # ("pos" | "ori", object name)


class WorldState:
    """Every object's (and the camera's) world transform at one frame, from
    ``Scene.world_state``; read-only, and the base of a cheaper re-evaluation after an edit."""

    def __init__(self, frame: float, world: _World) -> None:
        self._frame = frame
        self._world = world

    @property
    def frame(self) -> float:
        """The frame this state is of."""
        return self._frame

    @property
    def names(self) -> tuple[str, ...]:
        """The objects (and camera) it holds."""
        return tuple(self._world.position)

    def poses(self) -> dict[str, tuple[FloatArray, Quaternion]]:
        """Name → (world position (3,), orientation Quaternion), as ``Scene.evaluate`` gives."""
        w = self._world
        return {
            name: (w.position[name][0].copy(), Quaternion(*w.orientation[name][0].tolist()))
            for name in w.position
        }

    def scale(self, name: str) -> float:
        """The object's world scale."""
        return float(self._world.scale[name][0])


class Scene:
    """Objects by name (insertion ordered), an optional camera, fps, a frame range and the
    render settings."""

    def __init__(
        self,
        fps: float = 24.0,
        frame_range: tuple[float, float] = (1.0, 100.0),
        objects: Iterable[SceneObject] | Mapping[str, SceneObject] = (),
        camera: Camera | None = None,
        render: RenderSettings | None = None,
    ) -> None:
        """objects: SceneObjects (or a name → object mapping) in any order; validated as a whole.
        render: how its frames are drawn to pictures (default: ``RenderSettings()``)."""
        self.fps = fps
        self.render = RenderSettings() if render is None else render
        self.frame_range = frame_range
        self._objects: dict[str, SceneObject] = {}
        items = objects.values() if isinstance(objects, Mapping) else objects
        for obj in items:
            self._insert(obj)
        if camera is not None and not isinstance(camera, Camera):
            raise ValueError(f"camera: expected a Camera or None, got {camera!r}")
        self._camera = camera
        self.validate()

    # -- properties ---------------------------------------------------------------------------

    @property
    def fps(self) -> float:
        """Frames per second (for playback; time is in frames everywhere else)."""
        return self._fps

    @fps.setter
    def fps(self, value: float) -> None:
        self._fps = validate.positive(value, "fps")

    @property
    def frame_range(self) -> tuple[float, float]:
        """(first, last) frame, inclusive, first ≤ last."""
        return self._frame_range

    @frame_range.setter
    def frame_range(self, value: tuple[float, float]) -> None:
        pair = validate.vector(value, 2, "frame_range")
        first, last = float(pair[0]), float(pair[1])
        validate.bounded(pair, "frame_range", validate.MAX_FRAME, "the frames")
        if not first <= last:
            raise ValueError(f"frame_range: expected first ≤ last, got {value!r}")
        self._frame_range = (first, last)

    @property
    def render(self) -> RenderSettings:
        """How the scene's frames are drawn to pictures (size, background, drawn parts)."""
        return self._render

    @render.setter
    def render(self, value: RenderSettings) -> None:
        if not isinstance(value, RenderSettings):
            raise ValueError(f"render: expected RenderSettings, got {value!r}")
        self._render = value

    @property
    def objects(self) -> Mapping[str, SceneObject]:
        """Name → object, read-only (change it with add_object and remove_object)."""
        return MappingProxyType(self._objects)

    @property
    def camera(self) -> Camera | None:
        """The scene's camera, or None; its name is unique among the objects'."""
        return self._camera

    @camera.setter
    def camera(self, value: Camera | None) -> None:
        if value is not None and not isinstance(value, Camera):
            raise ValueError(f"camera: expected a Camera or None, got {value!r}")
        previous, self._camera = self._camera, value
        try:
            self.validate()
        except ValueError:
            self._camera = previous
            raise

    # -- editing ------------------------------------------------------------------------------

    def _insert(self, obj: SceneObject) -> None:
        if not isinstance(obj, SceneObject):
            raise ValueError(f"objects: expected SceneObjects, got {obj!r}")
        if obj.name in self._objects:
            raise ValueError(f"objects: the name {obj.name!r} is already taken")
        self._objects[obj.name] = obj

    def add_object(self, obj: SceneObject) -> SceneObject:
        """Add obj; its parent and look-at target must already be in the scene, its name new."""
        self._insert(obj)
        try:
            self.validate()
        except ValueError:
            del self._objects[obj.name]
            raise
        return obj

    def remove_object(self, name: str) -> SceneObject:
        """Remove and return the object named name; refused while others depend on it."""
        if name not in self._objects:
            raise ValueError(f"name: no object named {name!r}")
        users = [
            f"{other.name!r} ({'child' if other.parent == name else 'looks at it'})"
            for other in self._nodes()
            if other.name != name and name in (other.parent, other.look_at_target)
        ]
        if users:
            raise ValueError(f"name: cannot remove {name!r}: {', '.join(users)} depend on it")
        return self._objects.pop(name)

    def nodes(self) -> list[SceneObject]:
        """Every object in order, then the camera: everything that has a name in the scene."""
        return list(self._nodes())

    def node(self, name: str) -> SceneObject:
        """The object or the camera called name; ValueError naming it if there is none."""
        obj = self._objects.get(name)
        if obj is None and self._camera is not None and self._camera.name == name:
            obj = self._camera
        if obj is None:
            raise ValueError(f"name: no object named {name!r}")
        return obj

    def _nodes(self) -> Iterator[SceneObject]:
        """Every object, then the camera."""
        yield from self._objects.values()
        if self._camera is not None:
            yield self._camera

    def _lookup(self) -> dict[str, SceneObject]:
        nodes = dict(self._objects)
        if self._camera is not None:
            nodes[self._camera.name] = self._camera
        return nodes

    # -- validation and order -----------------------------------------------------------------

    def validate(self) -> None:
        """Raise ValueError unless names are unique, parents and look-at targets exist and the
        parent/look-at dependencies have no cycle (the message names the objects in it)."""
        self._order()

    def _order(self) -> list[Node]:
        """Evaluation order of ("pos", name) and ("ori", name): dependencies first."""
        if self._camera is not None and self._camera.name in self._objects:
            raise ValueError(f"camera: the name {self._camera.name!r} is already an object's")
        nodes = self._lookup()
        for obj in nodes.values():
            if obj.parent is not None and obj.parent not in nodes:
                raise ValueError(f"object {obj.name!r}: parent {obj.parent!r} is not in the scene")
            target = obj.look_at_target
            if target is not None and target not in nodes:
                raise ValueError(
                    f"object {obj.name!r}: look-at target {target!r} is not in the scene"
                )
            if target == obj.name:
                raise ValueError(f"object {obj.name!r}: looks at itself")
        depends: dict[Node, list[Node]] = {}
        for name, obj in nodes.items():
            up = [] if obj.parent is None else [("pos", obj.parent), ("ori", obj.parent)]
            depends["pos", name] = up
            own = [("pos", name)] + ([] if obj.parent is None else [("ori", obj.parent)])
            target = obj.look_at_target
            depends["ori", name] = own + ([] if target is None else [("pos", target)])
        return _topological(depends, nodes)

    # -- evaluation ---------------------------------------------------------------------------

    def default_frames(self) -> FloatArray:
        """Every whole frame from the first of frame_range to the last (inclusive)."""
        first, last = self._frame_range
        return first + np.arange(math.floor(last - first) + 1, dtype=np.float64)

    def _world(
        self,
        frames: FloatArray,
        order: list[Node],
        known: _World | None = None,
        changed: Collection[str] = (),
    ) -> _World:
        """World transforms at frames; with ``known`` (the same frames' transforms), only the
        objects in ``changed``, those missing from ``known`` and what depends on them are
        evaluated again, the rest is taken from ``known``."""
        nodes = self._lookup()
        world = _World({}, {}, {}, {}, {})
        redo: set[Node] = set()
        along: dict[str, FloatArray | None] = {}
        for kind, name in order:
            obj = nodes[name]
            parent = obj.parent
            if known is not None:
                target = None if kind == "pos" else obj.look_at_target
                fresh = (
                    name in changed
                    or name not in known.orientation
                    or (kind == "ori" and ("pos", name) in redo)
                    or (parent is not None and bool({("pos", parent), ("ori", parent)} & redo))
                    or (target is not None and ("pos", target) in redo)
                )
                if not fresh:
                    if kind == "pos":
                        world.local_position[name] = known.local_position[name]
                        world.local_scale[name] = known.local_scale[name]
                        world.position[name] = known.position[name]
                        world.scale[name] = known.scale[name]
                    else:
                        world.orientation[name] = known.orientation[name]
                    continue
                redo.add((kind, name))
            if kind == "pos":
                p, along[name] = obj._placed(frames)
                s = obj.local_scale(frames)
                world.local_position[name], world.local_scale[name] = p, s
                if parent is not None:
                    ps = world.scale[parent]
                    p = world.position[parent] + rotate_vectors(
                        world.orientation[parent], ps[:, None] * p
                    )
                    s = ps * s
                world.position[name], world.scale[name] = p, s
                continue
            context = OrientationContext(
                motion=obj.position,
                positions=world.position[name],
                targets=MappingProxyType(world.position),
                parent_orientations=None if parent is None else world.orientation[parent],
                u=along.get(name),
            )
            q = np.asarray(obj.orientation.orientations(frames, context), dtype=np.float64)
            bank = _channel(obj, BANK_CHANNEL, frames, 0)
            if bank is not None:
                q = apply_bank(q, bank)
            if parent is not None:
                q = multiply_rows(q, world.orientation[parent])
            world.orientation[name] = q
        return world

    def _speeds(
        self, frames: FloatArray, world: _World, order: list[Node]
    ) -> dict[str, FloatArray]:
        nodes = self._lookup()
        count = frames.shape[0]
        shifted = None
        if any(obj.parent is not None for obj in nodes.values()):
            both = np.concatenate([frames - ANGULAR_STEP, frames + ANGULAR_STEP])
            shifted = self._world(both, order)
        velocity: dict[str, FloatArray] = {}
        rate: dict[str, FloatArray] = {}
        speed: dict[str, FloatArray] = {}
        for kind, name in order:
            if kind != "pos":
                continue
            obj = nodes[name]
            v = obj.local_position(frames, 1)
            ds = obj.local_scale(frames, 1)
            parent = obj.parent
            if parent is None or shifted is None:
                velocity[name], rate[name] = v, ds
                path_only = obj.position is not None and not any(
                    c in obj.tracks for c in POSITION_CHANNELS
                )
                if path_only:
                    along = np.asarray(obj.position.speed(frames), np.float64).reshape(-1)
                    speed[name] = np.abs(along)  # a distance-time track may run backwards
                else:
                    speed[name] = np.linalg.norm(v, axis=1)
                continue
            p = world.local_position[name]
            ps, q = world.scale[parent], world.orientation[parent]
            arm = ps[:, None] * p
            q_before, q_after = (
                shifted.orientation[parent][:count],
                shifted.orientation[parent][count:],
            )
            turning = (rotate_vectors(q_after, arm) - rotate_vectors(q_before, arm)) / (
                2.0 * ANGULAR_STEP
            )
            own = rate[parent][:, None] * p + ps[:, None] * v
            velocity[name] = velocity[parent] + turning + rotate_vectors(q, own)
            rate[name] = rate[parent] * world.local_scale[name] + ps * ds
            speed[name] = np.linalg.norm(velocity[name], axis=1)
        return speed

    def evaluate(self, frame: float) -> dict[str, tuple[FloatArray, Quaternion]]:
        """World position (3,) and orientation (Quaternion) of every object and the camera."""
        return self.world_state(frame).poses()

    def world_state(
        self,
        frame: float,
        previous: WorldState | None = None,
        changed: Iterable[str] = (),
    ) -> WorldState:
        """Every object's world transform at one frame; given the ``previous`` state of the same
        frame, re-evaluates only the ``changed`` objects (and new ones) and their dependents
        (children, objects looking at them): an editor's drag step recomputes what it moved."""
        f, scalar = as_parameter(frame, "frame")
        if not scalar:
            raise ValueError("frame: expected a single frame (bake takes many)")
        known = None
        if previous is not None:
            if previous.frame != float(f[0]):
                raise ValueError(
                    f"previous: a state of frame {previous.frame:g}, not of frame {float(f[0]):g}"
                )
            known = previous._world
        world = self._world(f, self._order(), known, frozenset(changed))
        return WorldState(float(f[0]), world)

    def bake(self, frames: ArrayLike | None = None) -> dict[str, dict[str, FloatArray]]:
        """World "position" (N, 3), "orientation" (N, 4), "speed" (N,) in units per frame and
        "scale" (N,) of every object and the camera at frames (default: ``default_frames()``).

        A scalar frame gives (3,), (4,) and 0-d arrays.
        """
        if frames is None:
            f, scalar = self.default_frames(), False
        else:
            f, scalar = as_parameter(frames, "frames")
        order = self._order()
        world = self._world(f, order)
        speed = self._speeds(f, world, order)
        out: dict[str, dict[str, FloatArray]] = {}
        for name in self._lookup():
            baked = {
                "position": world.position[name],
                "orientation": world.orientation[name],
                "speed": speed[name],
                "scale": world.scale[name],
            }
            out[name] = {k: v[0] for k, v in baked.items()} if scalar else baked
        return out

    def transforms(self, frames: ArrayLike) -> dict[str, dict[str, FloatArray]]:
        """World "position" (N, 3), "orientation" (N, 4) and "scale" (N,) of every object and the
        camera at frames (N,), as ``bake`` gives them but without the speed, and the same in the
        parent's space ("local_position", "local_orientation", "local_scale"): what a node of an
        exported file holds."""
        f, _ = as_parameter(frames, "frames")
        world = self._world(f, self._order())
        out: dict[str, dict[str, FloatArray]] = {}
        for name, obj in self._lookup().items():
            q = world.orientation[name]
            if obj.parent is not None:  # world_q = local_q * parent_q
                q = multiply_rows(q, world.orientation[obj.parent] * [1.0, -1.0, -1.0, -1.0])
            out[name] = {
                "position": world.position[name],
                "orientation": world.orientation[name],
                "scale": world.scale[name],
                "local_position": world.local_position[name],
                "local_orientation": q,
                "local_scale": world.local_scale[name],
            }
        return out

    # -- files --------------------------------------------------------------------------------

    @classmethod
    def load(cls, path: str | PathLike[str]) -> Scene:
        """Read a scene file (``core.scene_io.load_scene``)."""
        from core.scene_io import load_scene

        scene: Scene = load_scene(path)
        return scene

    def save(self, path: str | PathLike[str]) -> None:
        """Write this scene to a file atomically (``core.scene_io.save_scene``)."""
        from core.scene_io import save_scene

        save_scene(self, path)

    def __repr__(self) -> str:
        camera = "" if self._camera is None else f", camera={self._camera.name!r}"
        return f"Scene(fps={self._fps:g}, objects={list(self._objects)}{camera})"


def _topological(depends: dict[Node, list[Node]], nodes: Mapping[str, SceneObject]) -> list[Node]:
    """Nodes with every dependency before its dependents; a cycle raises a ValueError naming it."""
    state: dict[Node, int] = {}  # 1: on the current path, 2: done
    order: list[Node] = []
    for start in depends:
        if start in state:
            continue
        state[start] = 1
        path = [start]
        stack = [iter(depends[start])]
        while stack:
            for dep in stack[-1]:
                if state.get(dep) == 1:
                    raise ValueError(_cycle_message([*path[path.index(dep) :], dep], nodes))
                if dep not in state:
                    state[dep] = 1
                    path.append(dep)
                    stack.append(iter(depends[dep]))
                    break
            else:
                stack.pop()
                done = path.pop()
                state[done] = 2
                order.append(done)
    return order


def _cycle_message(cycle: list[Node], nodes: Mapping[str, SceneObject]) -> str:
    names: list[str] = []
    reasons: list[str] = []
    for (_, a), (_, b) in pairwise(cycle):
        if a not in names:
            names.append(a)
        if a == b:
            continue
        reason = f"{a!r} is a child of {b!r}" if nodes[a].parent == b else f"{a!r} looks at {b!r}"
        if reason not in reasons:
            reasons.append(reason)
    listed = ", ".join(repr(n) for n in names)
    return f"objects {listed}: dependency cycle ({'; '.join(reasons)})"
