"""Scenes: objects in a hierarchy, a camera, and their world transforms baked over frames.

A ``SceneObject`` has a position (a path motion, or the "x", "y", "z" tracks; missing channels
are 0), an orientation mode (``core.orientation``; local axes are defined there), a uniform scale
and named tracks. Channels layer on top of the modes: the x/y/z tracks are added to a path
motion's position (an offset, e.g. a bob along a path), the "bank" track (degrees) adds to the
orientation mode's own bank, and the "scale" track multiplies the constant ``scale``. Other
channels ("wing_flap", …) are carried for scripts and files; the transforms ignore them.

How an object is drawn is its colour, model (``MODELS``) and size, and its "visible" channel (0
hidden, 1 shown, constant keys; shown without one); a camera's lens is its fov (a "fov" channel
zooms over it) and its near and far clip. The transforms ignore them too; the drawing
(``app.views.scene_painter``) and the bake read them.

Hierarchy (the seed's order): a child's position, orientation and path live in its parent's
space, so for the parent P (world position p_P, orientation q_P, uniform scale s_P)::

    world_position = p_P + q_P.rotate(s_P · local_position)
    world_q        = local_q * q_P    # so world_q.rotate(v) == q_P.rotate(local_q.rotate(v))
    world_scale    = s_P · local_scale

An object's ``parent_offset`` (a static ``core.transform.Transform``, identity unless a re-parent
kept the world pose, as Blender's parent inverse) sits between the two: the local position,
orientation and scale above are first mapped by it into the parent's space (for a root object,
into the world).

Expression channels (``SceneObject.expressions``, ``core.expressions``) compute a channel from an
expression of the frame, the time and other channels instead of keys; a channel is keyed or an
expression, never both. The scene evaluates in dependency order over nodes: each object's path
position, local position and scale (its x/y/z/scale channels), world position and scale (its
parent's), orientation, and each expression channel (what it reads: ``b.y`` needs b's path and
b's y channel, ``b.world.x`` b's world position). A dependency cycle through an expression
(``a.x`` reads ``b.world.x``, ``b.x`` reads ``a.x``) is refused naming it. An expression
channel's rate (for speed) is a central difference over ``EXPRESSION_STEP`` frames either side.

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
import weakref
from collections.abc import Collection, Generator, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from itertools import pairwise
from os import PathLike
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from core import validate
from core.curve import FloatArray, as_parameter
from core.edits import OBJECT_PARTS, ObjectEdit, PathEdit, TrackEdit
from core.expressions import (
    WORLD_AXES,
    Expression,
    ExpressionError,
    Reference,
    connection_text,
    parse,
)
from core.orientation import (
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    OrientationContext,
    OrientationMode,
    PathOrientation,
    apply_bank,
    bank_rotations,
    path_orientations,
)
from core.quaternion import Quaternion, as_quaternion_array, multiply_rows, rotate_vectors
from core.render import RenderSettings, is_colour
from core.shape import ShapeKeys
from core.timing import PairTiming, PathMotion, TrackTiming, path_parameters
from core.track import INTERPOLATIONS, Track, evaluate_tracks
from core.transform import Transform

__all__ = [
    "ANGULAR_STEP",
    "BANK_CHANNEL",
    "BUILTIN_CHANNELS",
    "CAMERA_COLOUR",
    "DEFAULT_COLOUR",
    "DEFAULT_FOV",
    "DEFAULT_MODEL",
    "DEFAULT_NEAR",
    "EXPRESSION_STEP",
    "FOV_CHANNEL",
    "MODELS",
    "MORPH_CHANNEL",
    "POSITION_CHANNELS",
    "SCALE_CHANNEL",
    "VERTICAL_STEP",
    "VISIBLE_CHANNEL",
    "Camera",
    "ExpressionProblem",
    "Marker",
    "Scene",
    "SceneObject",
    "WorldState",
    "expression_problems",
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
EXPRESSION_STEP = 1e-3
"""Frames either side of the central difference that gives an expression channel's rate."""
BUILTIN_CHANNELS = (*POSITION_CHANNELS, SCALE_CHANNEL, BANK_CHANNEL)
"""Channels every object has, keyed or not, which expressions may read (a camera also "fov")."""
FOV_CHANNEL = "fov"
"""A camera's track channel of the vertical field of view in degrees (a zoom; it overrides
``Camera.fov``)."""
VISIBLE_CHANNEL = "visible"
"""Track channel of visibility: 0 hidden, 1 shown, keys forced to constant interpolation (no
channel: shown)."""
MODELS = ("dart", "box", "sphere", "axes", "none", "shape")
"""What an object can be drawn as (the viewport's and every render's drawing); "none" draws only
its name, "shape" its key-shape in-between alone (an object with key shapes draws that outline
over any other model too)."""
DEFAULT_MODEL = "dart"
"""The model of an object that names none."""
DEFAULT_COLOUR = "#8b9bb4"
"""The colour of an object's model unless it names one ("#rrggbb")."""
CAMERA_COLOUR = "#b8bcc6"
"""The colour of a camera's frustum unless it names one."""
DEFAULT_NEAR = 0.05
"""A camera's default near clipping distance in scene units (``app.views.projection.NEAR``)."""
MIN_FOV, MAX_FOV = 1e-3, 180.0 - 1e-3
"""The range a keyed field of view is held in where its curve overshoots (degrees)."""
MORPH_CHANNEL = "morph"
"""Channel (a track or an expression) of a shaped object's key parameter: value k + t is t of the
way from shape key k to key k+1 (``core.shape``); without it the key frames time the morph."""
_KEY_FRAME_PARTS = frozenset({"keys", "channels", "timing", "orientation", "shape"})
"""The ``OBJECT_PARTS`` whose edit can change ``SceneObject.key_frames`` (with "path" where
position-time pairs ride on the path)."""
_PART_FIELDS = {
    "path": ("_position",),
    "timing": ("_position",),
    "orientation": ("_orientation",),
    "scale": ("_scale",),
    "fov": ("_fov",),
    "parent": ("_parent", "_parent_offset"),
    "shape": ("_shape",),
    "look": ("_colour", "_model", "_size", "_near", "_far"),
}
"""The fields of a ``SceneObject`` (or a camera) that an edit of each ``OBJECT_PARTS`` entry can
change, besides the tracks ("keys": the tracks its record names; "channels": which tracks and
expressions there are)."""


def _deep_copy(value: Any) -> Any:
    """``copy.deepcopy``, numpy arrays as read-only as the original's (the model's columns are
    read-only so that nobody edits them in place)."""
    memo: dict[int, Any] = {}
    out = copy.deepcopy(value, memo)
    for original in memo.get(id(memo), ()):
        if isinstance(original, np.ndarray) and not original.flags.writeable:
            twin = memo.get(id(original))
            if isinstance(twin, np.ndarray):
                twin.flags.writeable = False
    return out


def _channel(
    obj: SceneObject,
    channel: str,
    frames: FloatArray,
    n: int,
    computed: Mapping[str, FloatArray] | None = None,
    given: Mapping[str, FloatArray] | None = None,
) -> FloatArray | None:
    """Values (or n-th derivatives) of obj.tracks[channel] at frames, None if there is no track;
    an expression channel's come from ``computed`` (the scene evaluated them), a track's values
    (n = 0) from ``given`` if there (the scene evaluated many tracks together)."""
    if channel in obj.expressions:
        if computed is None or channel not in computed:
            raise ValueError(
                f"object {obj.name!r}: channel {channel!r} is an expression, evaluated by the "
                "scene the object is in"
            )
        return computed[channel]
    track = obj.tracks.get(channel)
    if track is None:
        return None
    if given is not None and n == 0 and channel in given:
        values = given[channel]
    else:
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
        parent_offset: Transform | None = None,
        expressions: Mapping[str, Expression | str] | None = None,
        shape: ShapeKeys | None = None,
        colour: str | None = None,
        model: str = DEFAULT_MODEL,
        size: float = 1.0,
    ) -> None:
        """position: a PathMotion (path + timing) or None (the x/y/z tracks give it); orientation:
        a mode of core.orientation (None: fixed identity); tracks: channel → Track;
        parent_offset: the static transform between the parent's space and the object's own
        (None: identity; module doc); expressions: channel → expression (text or
        ``Expression``), channels computed instead of keyed; shape: key shapes in the object's
        own space (``core.shape.ShapeKeys``), timed by the "morph" channel, or None; colour
        ("#rrggbb", None: the default), model (one of ``MODELS``) and size (> 0) say how it is
        drawn."""
        self._name = validate.name(name)
        self._scene: weakref.ref[Scene] | None = None
        self._expressions: dict[str, Expression] = {}
        self.parent = parent
        self.position = position
        self.orientation = orientation if orientation is not None else FixedOrientation()
        self.tracks = dict(tracks) if tracks is not None else {}
        self.expressions = dict(expressions) if expressions is not None else {}
        self.scale = scale
        self.parent_offset = parent_offset if parent_offset is not None else Transform()
        self.shape = shape
        self.colour = self.default_colour if colour is None else colour
        self.model = model
        self.size = size

    default_colour = DEFAULT_COLOUR
    """The colour of an object that names none (a camera's is ``CAMERA_COLOUR``)."""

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
            if channel in self._expressions:
                raise ValueError(
                    f"tracks[{channel!r}]: the channel is an expression (a channel is keyed or "
                    "an expression, not both)"
                )
        visible = tracks.get(VISIBLE_CHANNEL)
        if visible is not None:
            _force_visible(visible)
        self._tracks = tracks

    @property
    def expressions(self) -> dict[str, Expression]:
        """Channel name → ``Expression``: channels computed from an expression instead of keys
        (``core.expressions``; the scene evaluates them). A channel is in ``tracks`` or here."""
        return self._expressions

    @expressions.setter
    def expressions(self, value: Mapping[str, Expression | str]) -> None:
        out: dict[str, Expression] = {}
        for channel, given in dict(value).items():
            validate.name(channel, "expressions")
            out[channel] = _as_expression(given, f"expressions[{channel!r}]")
            if channel in self._tracks:
                raise ValueError(
                    f"expressions[{channel!r}]: the channel has a track (a channel is keyed or "
                    "an expression, not both)"
                )
        self._expressions = out

    @property
    def channels(self) -> tuple[str, ...]:
        """Every channel it has: the tracks', then the expressions'."""
        return (*self._tracks, *self._expressions)

    @property
    def scale(self) -> float:
        """The constant uniform scale (> 0); a "scale" track multiplies it."""
        return self._scale

    @scale.setter
    def scale(self, value: float) -> None:
        self._scale = validate.positive(value, "scale")

    @property
    def colour(self) -> str:
        """The colour it is drawn in, "#rrggbb" (lower case)."""
        return self._colour

    @colour.setter
    def colour(self, value: str) -> None:
        if not is_colour(value):
            raise ValueError(f"colour: expected a colour #rrggbb (e.g. #8b9bb4), got {value!r}")
        self._colour = value.lower()

    @property
    def model(self) -> str:
        """What it is drawn as: one of ``MODELS``."""
        return self._model

    @model.setter
    def model(self, value: str) -> None:
        self._model = validate.choice(value, MODELS, "model")

    @property
    def size(self) -> float:
        """The drawn model's size (> 0), a factor on top of the world scale that moves nothing
        (children and paths keep their places)."""
        return self._size

    @size.setter
    def size(self, value: float) -> None:
        self._size = validate.positive(value, "size")

    def set_look(
        self, colour: str | None = None, model: str | None = None, size: float | None = None
    ) -> ObjectEdit:
        """Change how it is drawn (the arguments given); nothing changes if one is bad."""
        checked = copy.copy(self)
        for attribute, value in (("colour", colour), ("model", model), ("size", size)):
            if value is not None:
                setattr(checked, attribute, value)
        self._colour, self._model, self._size = checked.colour, checked.model, checked.size
        return ObjectEdit.make(("look",))

    def visible(self, frames: ArrayLike) -> Any:
        """Whether it is shown at frames (a bool array, or a bool for one frame): its "visible"
        channel is ≥ 0.5 there (keys are constant, so a keyed 0 or 1 holds until the next key);
        shown at every frame without the channel."""
        f, scalar = as_parameter(frames, "frames")
        computed = self._computed(f, 0, (VISIBLE_CHANNEL,))
        track = self._tracks.get(VISIBLE_CHANNEL)
        values: FloatArray | None
        if isinstance(track, Track) and not _all_constant(track):
            constant = _constant_keys(track)  # put in the plain dict by hand: constant all the same
            values = np.asarray(constant.evaluate(f), dtype=np.float64).reshape(f.shape)
        else:
            values = _channel(self, VISIBLE_CHANNEL, f, 0, computed)
        shown = np.ones(f.shape, dtype=bool) if values is None else values >= 0.5
        return bool(shown[0]) if scalar else shown

    @property
    def parent_offset(self) -> Transform:
        """The static transform from the object's own space (where its path, x/y/z tracks and
        orientation live) into its parent's (the world for a root object): identity unless a
        re-parent kept the world pose (Blender's parent inverse)."""
        return self._parent_offset

    @parent_offset.setter
    def parent_offset(self, value: Transform) -> None:
        if not isinstance(value, Transform):
            raise ValueError(f"parent_offset: expected a Transform, got {value!r}")
        self._parent_offset = value

    _shape: ShapeKeys | None = None  # objects made before shapes existed have none

    @property
    def shape(self) -> ShapeKeys | None:
        """The key shapes (``core.shape.ShapeKeys``, in the object's own space), or None."""
        return self._shape

    @shape.setter
    def shape(self, value: ShapeKeys | None) -> None:
        if value is not None and not isinstance(value, ShapeKeys):
            raise ValueError(f"shape: expected ShapeKeys or None, got {value!r}")
        self._shape = value

    def set_shape(self, shape: ShapeKeys | None) -> ObjectEdit:
        """Give the object key shapes (None: remove them)."""
        self.shape = shape
        return ObjectEdit.make(("shape",))

    def morph_parameter(
        self, frames: ArrayLike, computed: Mapping[str, FloatArray] | None = None
    ) -> FloatArray:
        """The shape's key parameter at frames (``MORPH_CHANNEL``; else the key frames' own)."""
        if self._shape is None:
            raise ValueError(f"obj: object {self._name!r} has no shape")
        f, _ = as_parameter(frames, "frames")
        values = _channel(self, MORPH_CHANNEL, f, 0, computed)
        return self._shape.parameter(f) if values is None else values

    @property
    def look_at_target(self) -> str | None:
        """The name of the object this one looks at, if its orientation looks at an object."""
        mode = self._orientation
        if isinstance(mode, LookAtOrientation) and isinstance(mode.target, str):
            return mode.target
        return None

    def __getstate__(self) -> dict[str, Any]:
        """The state without the link to the scene (a copy or a pickle belongs to none)."""
        state = self.__dict__.copy()
        state["_scene"] = None
        return state

    def copy(self) -> SceneObject:
        """An independent deep copy (path, timing, orientation, tracks, scale, fov), numpy
        columns as read-only as the original's: an undo snapshot."""
        return _deep_copy(self)

    def renamed(self, name: str) -> SceneObject:
        """An independent copy (``copy``) called name."""
        out = self.copy()
        out._name = validate.name(name)
        if out._parent == out._name:
            raise ValueError(f"name: object {name!r} cannot be its own parent")
        return out

    def restore(self, snapshot: SceneObject, changed: ObjectEdit | None = None) -> ObjectEdit:
        """Put a snapshot's state into this object in place (the snapshot stays untouched), so
        whoever holds the object, or one of its tracks, sees the restored state. Given the
        record of what ``changed`` since the snapshot, only those parts are put back (a drag's
        step: its path, not the object's 10,000 keys); without one, everything."""
        if type(self) is not type(snapshot) or self._name != snapshot.name:
            raise ValueError(
                f"snapshot: a {type(snapshot).__name__} {snapshot.name!r} cannot restore "
                f"{type(self).__name__} {self._name!r}"
            )
        if changed is not None and self._restore_parts(snapshot, changed):
            return changed
        before = {channel: len(track) for channel, track in self._tracks.items()}
        live = dict(self._tracks)
        fresh = snapshot.copy()
        bound = self._scene
        self.__dict__.clear()
        self.__dict__.update(fresh.__dict__)
        self._scene = bound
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

    def _restore_parts(self, snapshot: SceneObject, changed: ObjectEdit) -> bool:
        """``restore`` of the parts ``changed`` names alone; False (nothing done) where that
        cannot be done part by part: which channels there are changed."""
        tracks, before = self._tracks, snapshot._tracks
        if "channels" in changed.parts or any(
            not isinstance(tracks.get(c), Track) or not isinstance(before.get(c), Track)
            for c in changed.tracks
        ):
            return False
        fields = {f for part in changed.parts for f in _PART_FIELDS.get(part, ())}
        for name in fields & snapshot.__dict__.keys():
            self.__dict__[name] = _deep_copy(snapshot.__dict__[name])
        for channel in changed.tracks:
            tracks[channel].restore(before[channel])
        return True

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
        """Add the channel's track, or replace it (its keys are the edit's targets); an
        expression on the channel is replaced by the track."""
        old = self._tracks.get(channel)
        expression = self._expressions.pop(channel, None)
        tracks = dict(self._tracks)
        tracks[channel] = track
        try:
            self.tracks = tracks
        except ValueError:
            if expression is not None:
                self._expressions[channel] = expression
            raise
        count = len(track)
        record = TrackEdit.replaced(0 if old is None else len(old), count, np.arange(count))
        parts = ("keys",) if old is not None else ("channels",)
        return ObjectEdit.make(parts, {channel: record})

    def set_expression(self, channel: str, expression: Expression | str) -> ObjectEdit:
        """Make the channel an expression channel (text or ``Expression``), replacing a track
        on it; an ``ExpressionError`` (a ValueError) with the column if the text is bad, and in
        a scene a ValueError (nothing changed) if it reads what is not there or makes a cycle."""
        validate.name(channel, "channel")
        parsed = _as_expression(expression, f"expressions[{channel!r}]")
        old = self._tracks.pop(channel, None)
        previous = self._expressions.get(channel)
        self._expressions[channel] = parsed
        scene = None if self._scene is None else self._scene()
        if scene is not None and scene._lookup().get(self._name) is self:
            try:
                scene.validate()  # in a scene: what it reads must be there, and no cycle
            except ValueError:
                if previous is None:
                    del self._expressions[channel]
                else:
                    self._expressions[channel] = previous
                if old is not None:
                    self._tracks[channel] = old
                raise
        record = TrackEdit.replaced(0 if old is None else len(old), 0)
        return ObjectEdit.make(("channels",), {channel: record})

    def remove_track(self, channel: str) -> ObjectEdit:
        """Remove a channel and its track (or its expression)."""
        if channel in self._expressions:
            del self._expressions[channel]
            return ObjectEdit.make(("channels",), {channel: TrackEdit.replaced(0, 0)})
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
        if self._shape is not None and MORPH_CHANNEL not in self.channels:
            chunks.append(np.asarray(self._shape.frames, dtype=np.float64))
        return np.unique(np.concatenate(chunks))

    def key_frames_change_with(self, parts: frozenset[str]) -> bool:
        """Whether an edit of these ``OBJECT_PARTS`` (already made) can have changed
        ``key_frames``: not a path edit alone, unless position-time pairs follow the path, nor a
        look, scale or parent edit (a view showing the ticks skips recomputing them then)."""
        if parts & _KEY_FRAME_PARTS:
            return True
        return "path" in parts and isinstance(getattr(self._position, "timing", None), PairTiming)

    def local_position(self, frames: ArrayLike, n: int = 0) -> FloatArray:
        """Position (n = 0) or velocity per frame (n = 1) in the object's own space (the parent's
        space before ``parent_offset``), (N, 3) or (3,)."""
        f, scalar = as_parameter(frames, "frames")
        if n not in (0, 1):
            raise ValueError(f"n: expected 0 (position) or 1 (velocity), got {n!r}")
        computed = self._computed(f, n, POSITION_CHANNELS)
        if n == 0:
            out, _ = self._placed(f, computed)
        else:
            out = self._velocity(f, computed)
        return out[0] if scalar else out

    def _computed(
        self, frames: FloatArray, n: int, channels: Iterable[str]
    ) -> dict[str, FloatArray] | None:
        """The values (n = 0) or rates (n = 1) of those of channels that are expressions, from
        the scene this object is in (None when there are none)."""
        wanted = [channel for channel in channels if channel in self._expressions]
        if not wanted:
            return None
        scene = None if self._scene is None else self._scene()
        if scene is None or scene._lookup().get(self._name) is not self:
            raise ValueError(
                f"object {self._name!r}: channel {wanted[0]!r} is an expression, evaluated by "
                "the scene the object is in (it is in none)"
            )
        return scene._expression_values(self._name, frames, n)

    def _velocity(
        self, frames: FloatArray, computed: Mapping[str, FloatArray] | None
    ) -> FloatArray:
        """Local velocity (N, 3): the path's plus the x/y/z channels' rates."""
        out = np.zeros((frames.shape[0], 3))
        if self._position is not None:
            out = _padded(self._position.velocity(frames), frames.shape[0], "position")
        self._offset(out, frames, 1, computed)
        return out

    def _placed(
        self, frames: FloatArray, computed: Mapping[str, FloatArray] | None = None
    ) -> tuple[FloatArray, FloatArray | None]:
        """Positions (N, 3) at frames (N,) and the path parameters u behind them (None without a
        path motion): the scene hands u on to the orientation instead of computing it again."""
        out, u = self._path_position(frames)
        out = out.copy()
        self._offset(out, frames, 0, computed)
        return out, u

    def _path_position(
        self, frames: FloatArray, given: FloatArray | None = None
    ) -> tuple[FloatArray, FloatArray | None]:
        """The path motion's positions (N, 3) (zeros without one) and its parameters u (those
        ``given``, if the scene found them already)."""
        motion = self._position
        u = None
        if motion is None:
            out = np.zeros((frames.shape[0], 3))
        elif hasattr(motion, "u_at") and hasattr(motion, "path"):
            if given is None:
                given = motion.u_at(frames)
            u = np.asarray(given, dtype=np.float64).reshape(-1)
            out = _padded(motion.path.evaluate(u), frames.shape[0], "position")
        else:
            out = _padded(motion.position(frames), frames.shape[0], "position")
        return out, u

    def _offset(
        self,
        out: FloatArray,
        frames: FloatArray,
        n: int,
        computed: Mapping[str, FloatArray] | None = None,
        given: Mapping[str, FloatArray] | None = None,
    ) -> None:
        """Add the x/y/z tracks (or their derivatives) to out (N, 3) in place."""
        for axis, channel in enumerate(POSITION_CHANNELS):
            values = _channel(self, channel, frames, n, computed, given)
            if values is not None:
                out[:, axis] += values

    def local_scale(self, frames: ArrayLike, n: int = 0) -> FloatArray:
        """The uniform scale (n = 0) or its rate per frame (n = 1): scale × the "scale" track."""
        f, scalar = as_parameter(frames, "frames")
        out = self._scaled(f, n, self._computed(f, n, (SCALE_CHANNEL,)))
        return out[0] if scalar else out

    def _scaled(
        self,
        frames: FloatArray,
        n: int,
        computed: Mapping[str, FloatArray] | None = None,
        given: Mapping[str, FloatArray] | None = None,
    ) -> FloatArray:
        values = _channel(self, SCALE_CHANNEL, frames, n, computed, given)
        if values is None:
            return np.full(frames.shape, self._scale if n == 0 else 0.0)
        return self._scale * values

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
        parent_offset: Transform | None = None,
        expressions: Mapping[str, Expression | str] | None = None,
        near: float = DEFAULT_NEAR,
        far: float | None = None,
        **look: Any,
    ) -> None:
        """fov: the vertical field of view in degrees, in (0, 180) (a "fov" channel overrides
        it); near and far: the clipping distances, 0 < near < far (far None: nothing is too
        far); look: colour, model, size as for a ``SceneObject`` (a camera is drawn as its
        frustum, in its colour and size)."""
        super().__init__(
            name, parent, position, orientation, tracks, scale, parent_offset, expressions, **look
        )
        self.fov = fov
        self._near, self._far = _clip(near, far)

    default_colour = CAMERA_COLOUR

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

    @property
    def near(self) -> float:
        """The near clipping distance in scene units (> 0, < far)."""
        return self._near

    @near.setter
    def near(self, value: float) -> None:
        self._near, self._far = _clip(value, self._far)

    @property
    def far(self) -> float | None:
        """The far clipping distance in scene units (> near), or None: no far clip."""
        return self._far

    @far.setter
    def far(self, value: float | None) -> None:
        self._near, self._far = _clip(self._near, value)

    def set_clip(self, near: float, far: float | None) -> ObjectEdit:
        """Change the near and far clipping distances together (far None: no far clip)."""
        self._near, self._far = _clip(near, far)
        return ObjectEdit.make(("look",))

    def fov_at(self, frames: ArrayLike) -> Any:
        """The vertical field of view in degrees at frames: its "fov" channel (a zoom) where it
        has one, held in (0, 180) where the curve overshoots, else the constant ``fov``."""
        f, scalar = as_parameter(frames, "frames")
        values = _channel(self, FOV_CHANNEL, f, 0, self._computed(f, 0, (FOV_CHANNEL,)))
        out = np.full(f.shape, self._fov) if values is None else np.clip(values, MIN_FOV, MAX_FOV)
        return float(out[0]) if scalar else out


def _clip(near: float, far: float | None) -> tuple[float, float | None]:
    """Checked (near, far) clipping distances: 0 < near < far, far None for none."""
    n = validate.positive(near, "near")
    if far is None:
        return n, None
    f = validate.positive(far, "far")
    if not n < f:
        raise ValueError(f"near, far: expected near < far, got {n:g} and {f:g}")
    return n, f


def _force_visible(track: Any) -> None:
    """Make a "visible" track's keys constant, in place; refused unless every value is 0 or 1."""
    values = np.asarray(getattr(track, "values", ()), dtype=np.float64)
    bad = np.flatnonzero((values != 0.0) & (values != 1.0))
    if bad.size:
        raise ValueError(
            f"tracks[{VISIBLE_CHANNEL!r}]: expected values 0 (hidden) or 1 (shown), got "
            f"{float(values[bad[0]])!r} at key {int(bad[0])}"
        )
    if isinstance(track, Track) and not _all_constant(track):
        track.restore(_constant_keys(track))


def _all_constant(track: Track) -> bool:
    """Whether every key of the track has constant interpolation."""
    codes, _ = track.stored_columns()
    return bool(np.all(codes["interpolation"] == INTERPOLATIONS.index("constant")))


def _constant_keys(track: Track) -> Track:
    """The track's keys with constant interpolation (its extrapolation kept): a visible track."""
    columns, _ = track.stored_columns()  # frames and values, without solving any handles
    return Track.from_keys(
        columns["frames"], columns["values"], "constant", extrapolation=track.extrapolation
    )


@dataclass
class _World:
    """World transforms of every object at a set of frames (plus the local parts speed reuses)."""

    position: dict[str, FloatArray]
    orientation: dict[str, FloatArray]
    scale: dict[str, FloatArray]
    local_position: dict[str, FloatArray]
    local_scale: dict[str, FloatArray]
    channels: dict[tuple[str, str], FloatArray]
    path: dict[str, tuple[FloatArray, FloatArray | None]]
    _poses: tuple[list[str], FloatArray, FloatArray] | None = field(
        default=None, repr=False, compare=False
    )

    def has(self, node: Node) -> bool:
        """Whether the node's result is here."""
        return _has(self, node)

    def poses_table(self) -> tuple[list[str], FloatArray, FloatArray]:
        """(names, positions (F, n, 3), orientations (F, n, 4)) of the complete world, stacked
        once: its rows' poses are then a slice each (a played frame of a block)."""
        if self._poses is None:
            names = list(self.position)
            places = np.stack([self.position[name] for name in names], axis=1)
            turns = np.stack([self.orientation[name] for name in names], axis=1)
            self._poses = (names, places, turns)
        return self._poses

    def take(self, node: Node, other: _World | _WorldRow) -> None:
        """Copy the node's result from other."""
        kind, name = node[0], node[1]
        if kind == "expr":
            self.channels[name, node[2]] = other.channels[name, node[2]]
        elif kind == "path":
            self.path[name] = other.path[name]
        elif kind == "local":
            self.local_position[name] = other.local_position[name]
            self.local_scale[name] = other.local_scale[name]
        elif kind == "pos":
            self.position[name] = other.position[name]
            self.scale[name] = other.scale[name]
        else:
            self.orientation[name] = other.orientation[name]

    def row(self, i: int) -> _WorldRow:
        """The results at the i-th frame alone (sliced from this one's arrays when looked up)."""
        return _WorldRow(self, i)


class _Sliced(Mapping[Any, Any]):
    """A mapping of per-frame arrays (or path (points, u) pairs) seen at some frames: each value
    is sliced when looked up, so a block's hundreds of states cost nothing until read."""

    __slots__ = ("_cut", "_pairs", "_source")

    def __init__(self, source: Mapping[Any, Any], cut: slice, pairs: bool = False) -> None:
        self._source, self._cut, self._pairs = source, cut, pairs

    def __getitem__(self, key: Any) -> Any:
        value, cut = self._source[key], self._cut
        if self._pairs:
            points, u = value
            return points[cut], None if u is None else u[cut]
        return value[cut]

    def __contains__(self, key: object) -> bool:
        return key in self._source

    def __iter__(self) -> Iterator[Any]:
        return iter(self._source)

    def __len__(self) -> int:
        return len(self._source)


class _WorldRow:
    """One frame of a ``_World`` evaluated at many (its arrays are sliced when read)."""

    __slots__ = (
        "channels",
        "index",
        "local_position",
        "local_scale",
        "orientation",
        "path",
        "position",
        "scale",
        "world",
    )

    def __init__(self, world: _World, index: int) -> None:
        self.world, self.index = world, index
        cut = slice(index, index + 1)
        self.position: Mapping[str, FloatArray] = _Sliced(world.position, cut)
        self.orientation: Mapping[str, FloatArray] = _Sliced(world.orientation, cut)
        self.scale: Mapping[str, FloatArray] = _Sliced(world.scale, cut)
        self.local_position: Mapping[str, FloatArray] = _Sliced(world.local_position, cut)
        self.local_scale: Mapping[str, FloatArray] = _Sliced(world.local_scale, cut)
        self.channels: Mapping[tuple[str, str], FloatArray] = _Sliced(world.channels, cut)
        self.path: Mapping[str, tuple[FloatArray, FloatArray | None]] = _Sliced(
            world.path, cut, pairs=True
        )

    def has(self, node: Node) -> bool:
        """Whether the node's result is here."""
        return _has(self, node)


def _has(world: _World | _WorldRow, node: Node) -> bool:
    kind, name = node[0], node[1]
    if kind == "expr":
        return (name, node[2]) in world.channels
    table: dict[str, Mapping[str, Any]] = {
        "path": world.path,
        "local": world.local_position,
        "pos": world.position,
        "ori": world.orientation,
    }
    return name in table[kind]


TRACKS_AT_ONCE = 64
"""Tracks a scene's evaluation of many frames evaluates together (``core.track.evaluate_tracks``)
in one step: a step stays short for an editor's idle moments, and the pass still pays numpy's
set-up once for many tracks."""


def _evaluate_tracks(
    order: Iterable[Node],
    nodes: Mapping[str, SceneObject],
    frames: FloatArray,
    given: dict[str, dict[str, FloatArray]],
) -> Iterator[None]:
    """The tracks the local and orientation nodes of ``order`` read (x, y, z, scale, bank) at
    frames, into given[object][channel], ``TRACKS_AT_ONCE`` at a time (a step each)."""
    wanted: list[tuple[str, str, Track]] = []
    for node in order:
        channels = (
            (*POSITION_CHANNELS, SCALE_CHANNEL)
            if node[0] == "local"
            else (BANK_CHANNEL,)
            if node[0] == "ori"
            else ()
        )
        obj = nodes[node[1]]
        for channel in channels:
            track = obj.tracks.get(channel)
            if isinstance(track, Track) and channel not in obj.expressions:
                wanted.append((node[1], channel, track))
    for start in range(0, len(wanted), TRACKS_AT_ONCE):
        chunk = wanted[start : start + TRACKS_AT_ONCE]
        values = evaluate_tracks([track for _, _, track in chunk], frames)
        for (name, channel, _), v in zip(chunk, values, strict=True):
            given.setdefault(name, {})[channel] = v
        yield


def _path_parameters(
    order: Iterable[Node],
    nodes: Mapping[str, SceneObject],
    frames: FloatArray,
    given: dict[str, FloatArray],
) -> Iterator[None]:
    """The path parameters u at frames of the path motions of the path nodes of ``order``,
    found together (``core.timing.path_parameters``) into given[object], in one step."""
    wanted = [
        (node[1], motion)
        for node in order
        if node[0] == "path" and isinstance(motion := nodes[node[1]].position, PathMotion)
    ]
    if wanted:
        found = path_parameters([motion for _, motion in wanted], frames)
        given.update((name, u) for (name, _), u in zip(wanted, found, strict=True))
        yield


def _upright_orientations(
    order: Iterable[Node],
    nodes: Mapping[str, SceneObject],
    given_u: Mapping[str, FloatArray],
    given: dict[str, FloatArray],
) -> Iterator[None]:
    """The orientation modes' orientations of the objects of ``order``'s orientation nodes
    whose mode is upright (``PathOrientation.upright``) on a path whose u are in given_u,
    computed together (``core.orientation.path_orientations``) into given[object], in one step."""
    wanted: list[tuple[str, PathOrientation, Any]] = []
    for node in order:
        obj = nodes[node[1]]
        mode = obj.orientation
        if (
            node[0] == "ori"
            and node[1] in given_u
            and isinstance(mode, PathOrientation)
            and mode.upright
        ):
            wanted.append((node[1], mode, obj.position.path))
    if wanted:
        found = path_orientations(
            [mode for _, mode, _ in wanted],
            [path for _, _, path in wanted],
            [given_u[name] for name, _, _ in wanted],
        )
        given.update((name, q) for (name, _, _), q in zip(wanted, found, strict=True))
        yield


def _bank_rotations(
    given: Mapping[str, Mapping[str, FloatArray]], rotations: dict[str, FloatArray]
) -> Iterator[None]:
    """The bank channels' turns (``core.orientation.bank_rotations``) of the objects whose bank
    values are given, found together into rotations[object], in one step."""
    wanted = [
        (name, values[BANK_CHANNEL]) for name, values in given.items() if BANK_CHANNEL in values
    ]
    if wanted:
        found = bank_rotations(np.concatenate([angles for _, angles in wanted]))
        pieces = np.split(found, np.cumsum([angles.size for _, angles in wanted])[:-1])
        rotations.update((name, rows) for (name, _), rows in zip(wanted, pieces, strict=True))
        yield


def _states_of(frames: FloatArray, world: _World) -> tuple[WorldState, ...]:
    """One WorldState a frame, out of a world evaluated at all of them."""
    return tuple(WorldState(float(v), world.row(i)) for i, v in enumerate(frames.tolist()))


Node = tuple[str, ...]
"""("path" | "local" | "pos" | "ori", object name), or ("expr", object name, channel): a path
motion's positions, the local position and scale, the world position and scale, the world
orientation, an expression channel's values."""


@dataclass(frozen=True)
class ExpressionProblem:
    """A problem with an object's expression channel: where (object, channel, the column in the
    expression or None) and why; ``Scene.expression_problems`` lists them."""

    object: str
    channel: str
    column: int | None
    reason: str

    def __str__(self) -> str:
        column = "" if self.column is None else f"column {self.column}: "
        return f"object {self.object!r}: expressions[{self.channel!r}]: {column}{self.reason}"


def _computed_of(world: _World, obj: SceneObject) -> dict[str, FloatArray]:
    """The expression channels of obj that world holds so far."""
    name, channels = obj.name, world.channels
    return {c: channels[name, c] for c in obj.expressions if (name, c) in channels}


def _as_expression(given: Any, label: str) -> Expression:
    if isinstance(given, Expression):
        return given
    if isinstance(given, str):
        try:
            return parse(given)
        except ExpressionError as error:
            raise ExpressionError(f"{label}: {error}", error.column) from None
    raise ValueError(f"{label}: expected an expression (text or Expression), got {given!r}")


def _channels_of(obj: SceneObject) -> tuple[str, ...]:
    """What an expression may read of obj: the built-in channels, fov, tracks, expressions."""
    extra = (VISIBLE_CHANNEL, FOV_CHANNEL) if isinstance(obj, Camera) else (VISIBLE_CHANNEL,)
    return tuple(dict.fromkeys((*BUILTIN_CHANNELS, *extra, *obj.tracks, *obj.expressions)))


def _reference_problem(reference: Reference, nodes: Mapping[str, SceneObject]) -> str | None:
    target = nodes.get(reference.object)
    if target is None:
        return f"{reference.path}: no object named {reference.object!r}"
    if reference.world:
        return None
    known = _channels_of(target)
    if reference.channel not in known:
        return (
            f"{reference.path}: {reference.object!r} has no channel {reference.channel!r} "
            f"(it has {', '.join(known)})"
        )
    return None


def _reference_nodes(reference: Reference, nodes: Mapping[str, SceneObject]) -> list[Node]:
    """The evaluation nodes a reference reads (none for a keyed track or a constant)."""
    name, channel = reference.object, reference.channel
    if reference.world:
        return [("pos", name)]
    out: list[Node] = [("path", name)] if channel in POSITION_CHANNELS else []
    if channel in nodes[name].expressions:
        out.append(("expr", name, channel))
    return out


def _problems(nodes: Mapping[str, SceneObject]) -> list[ExpressionProblem]:
    """Bad expression values, channels both keyed and an expression, unknown references."""
    out: list[ExpressionProblem] = []
    for name, obj in nodes.items():
        for channel, expression in obj.expressions.items():
            if not isinstance(expression, Expression):
                reason = f"expected an Expression, got {expression!r} (use set_expression)"
                out.append(ExpressionProblem(name, channel, None, reason))
                continue
            if channel in obj.tracks:
                reason = "the channel has a track too (a channel is keyed or an expression)"
                out.append(ExpressionProblem(name, channel, None, reason))
            for reference in expression.references:
                why = _reference_problem(reference, nodes)
                if why is not None:
                    out.append(ExpressionProblem(name, channel, reference.column, why))
    return out


def expression_problems(nodes: Mapping[str, SceneObject]) -> list[ExpressionProblem]:
    """Every problem of the expression channels of nodes (name → object or camera): unknown
    objects or channels they read (with the column), channels both keyed and computed, and a
    dependency cycle through an expression (at its first expression channel)."""
    found = _problems(nodes)
    if found:
        return found
    try:
        _topological(_dependencies(nodes), nodes)
    except _CycleError as error:  # a cycle of parents or look-ats alone is validate's to name
        first = next((node for node in error.cycle if node[0] == "expr"), None)
        if first is not None:
            found.append(ExpressionProblem(first[1], first[2], None, str(error)))
    return found


def _dependencies(nodes: Mapping[str, SceneObject]) -> dict[Node, list[Node]]:
    """Each evaluation node → the nodes it needs (expression references already checked; a
    parent or look-at target missing from nodes is left out: ``Scene._graph`` refuses it)."""
    depends: dict[Node, list[Node]] = {}
    for name, obj in nodes.items():
        computed = obj.expressions
        depends["path", name] = []
        local: list[Node] = [("path", name)]
        local += [("expr", name, c) for c in (*POSITION_CHANNELS, SCALE_CHANNEL) if c in computed]
        depends["local", name] = local
        parent = obj.parent if obj.parent in nodes else None
        up: list[Node] = []
        if parent is not None:
            up += [("pos", parent), ("ori", parent)]
        depends["pos", name] = [("local", name), *up]
        own: list[Node] = [("pos", name)]
        if parent is not None:
            own.append(("ori", parent))
        target = obj.look_at_target
        if target is not None and target in nodes:
            own.append(("pos", target))
        if BANK_CHANNEL in computed:
            own.append(("expr", name, BANK_CHANNEL))
        depends["ori", name] = own
        for channel, expression in computed.items():
            found = (n for r in expression.references for n in _reference_nodes(r, nodes))
            depends["expr", name, channel] = list(dict.fromkeys(found))
    return depends


class _CycleError(ValueError):
    """A dependency cycle: the message names it; ``cycle`` is its nodes, first one repeated."""

    def __init__(self, message: str, cycle: list[Node]) -> None:
        super().__init__(message)
        self.cycle = cycle


class WorldState:
    """Every object's (and the camera's) world transform at one frame, from
    ``Scene.world_state``; read-only, and the base of a cheaper re-evaluation after an edit."""

    def __init__(self, frame: float, world: _World | _WorldRow) -> None:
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
        if not w.position:  # a scene without objects (nothing to stack)
            return {}
        if isinstance(w, _WorldRow):  # a frame of a block: a slice of its stacked poses
            names, table, turns = w.world.poses_table()
            rows, places = turns[w.index], table[w.index].copy()
        else:
            names = list(w.position)
            rows = np.concatenate([w.orientation[name] for name in names])
            places = np.concatenate([w.position[name] for name in names])
        if not np.isfinite(rows).all():  # Quaternion says which component is wrong
            return {n: (w.position[n][0].copy(), Quaternion(*w.orientation[n][0])) for n in names}
        return {
            name: (place, Quaternion._of_finite(*q))
            for name, place, q in zip(names, places, rows.tolist(), strict=True)
        }

    def scale(self, name: str) -> float:
        """The object's world scale."""
        return float(self._world.scale[name][0])


@dataclass(frozen=True)
class Marker:
    """A named timeline marker at a frame, kept with the scene (as Blender's) so a file
    reopens with its markers."""

    name: str
    frame: float

    def __post_init__(self) -> None:
        validate.name(self.name, "marker name")
        frame = validate.finite(self.frame, f"marker {self.name!r} frame")
        validate.bounded(frame, f"marker {self.name!r} frame", validate.MAX_FRAME, "the frames")
        object.__setattr__(self, "frame", frame)


class Scene:
    """Objects by name (insertion ordered), an optional camera, fps, a frame range, the
    render settings, the timeline's markers and the preview range."""

    def __init__(
        self,
        fps: float = 24.0,
        frame_range: tuple[float, float] = (1.0, 100.0),
        objects: Iterable[SceneObject] | Mapping[str, SceneObject] = (),
        camera: Camera | None = None,
        render: RenderSettings | None = None,
        markers: Iterable[Marker] = (),
        preview_range: tuple[float, float] | None = None,
    ) -> None:
        """objects: SceneObjects (or a name → object mapping) in any order; validated as a whole.
        render: how its frames are drawn to pictures (default: ``RenderSettings()``).
        markers: named frames (unique names); preview_range: the frames playback keeps to."""
        self.fps = fps
        self.render = RenderSettings() if render is None else render
        self.frame_range = frame_range
        self.markers = tuple(markers)
        self.preview_range = preview_range
        self._objects: dict[str, SceneObject] = {}
        items = objects.values() if isinstance(objects, Mapping) else objects
        for obj in items:
            self._insert(obj)
        if camera is not None and not isinstance(camera, Camera):
            raise ValueError(f"camera: expected a Camera or None, got {camera!r}")
        self._camera = camera
        if camera is not None:
            camera._scene = weakref.ref(self)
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
    def markers(self) -> tuple[Marker, ...]:
        """The timeline's named markers, in the order kept (names unique)."""
        return self._markers

    @markers.setter
    def markers(self, value: Iterable[Marker]) -> None:
        markers = tuple(value)
        seen: set[str] = set()
        for i, marker in enumerate(markers):
            if not isinstance(marker, Marker):
                raise ValueError(f"markers[{i}]: expected a Marker, got {marker!r}")
            if marker.name in seen:
                raise ValueError(f"markers[{i}]: duplicate marker name {marker.name!r}")
            seen.add(marker.name)
        self._markers = markers

    @property
    def preview_range(self) -> tuple[float, float] | None:
        """(first, last) frames playback keeps to (first < last), or None: the whole range."""
        return self._preview_range

    @preview_range.setter
    def preview_range(self, value: tuple[float, float] | None) -> None:
        if value is None:
            self._preview_range: tuple[float, float] | None = None
            return
        pair = validate.vector(value, 2, "preview_range")
        validate.bounded(pair, "preview_range", validate.MAX_FRAME, "the frames")
        first, last = float(pair[0]), float(pair[1])
        if not first < last:
            raise ValueError(f"preview_range: expected first < last, got {value!r}")
        self._preview_range = (first, last)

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
        if previous is not None and previous is not value:
            previous._scene = None
        if value is not None:
            value._scene = weakref.ref(self)

    # -- editing ------------------------------------------------------------------------------

    def _insert(self, obj: SceneObject) -> None:
        if not isinstance(obj, SceneObject):
            raise ValueError(f"objects: expected SceneObjects, got {obj!r}")
        if obj.name in self._objects:
            raise ValueError(f"objects: the name {obj.name!r} is already taken")
        self._objects[obj.name] = obj
        obj._scene = weakref.ref(self)

    def add_object(self, obj: SceneObject) -> SceneObject:
        """Add obj; its parent and look-at target must already be in the scene, its name new."""
        self._insert(obj)
        try:
            self.validate()
        except ValueError:
            del self._objects[obj.name]
            raise
        return obj

    def arrange(self, objects: Iterable[SceneObject], camera: Camera | None) -> None:
        """Make these the scene's objects, in this order, and its camera, checked as a whole
        (``validate``); on a ValueError the scene is left as it was (``core.organise``)."""
        if camera is not None and not isinstance(camera, Camera):
            raise ValueError(f"camera: expected a Camera or None, got {camera!r}")
        before, camera_before = self._objects, self._camera
        self._objects, self._camera = {}, camera
        try:
            for obj in objects:
                self._insert(obj)
            self.validate()
        except ValueError:
            self._objects, self._camera = before, camera_before
            raise
        if camera is not None:
            camera._scene = weakref.ref(self)  # a snapshot or another scene's camera joins this

    def remove_object(self, name: str) -> SceneObject:
        """Remove and return the object named name; refused while others depend on it."""
        if name not in self._objects:
            raise ValueError(f"name: no object named {name!r}")
        users = [
            f"{other.name!r} ({'child' if other.parent == name else 'looks at it'})"
            for other in self._nodes()
            if other.name != name and name in (other.parent, other.look_at_target)
        ]
        users += [
            f"{other.name!r} (its {channel} reads it)"
            for other in self._nodes()
            if other.name != name
            for channel, expression in other.expressions.items()
            if any(r.object == name for r in expression.references)
        ]
        if users:
            raise ValueError(f"name: cannot remove {name!r}: {', '.join(users)} depend on it")
        removed = self._objects.pop(name)
        removed._scene = None
        return removed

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
        """Raise ValueError unless names are unique, parents, look-at targets and what
        expressions read exist, and the dependencies (parents, look-at targets, expressions) have
        no cycle (the message names the cycle)."""
        self._order()

    def expression_problems(self) -> list[ExpressionProblem]:
        """Every problem of the expression channels (``expression_problems``)."""
        return expression_problems(self._lookup())

    def _order(self) -> list[Node]:
        """Evaluation order of every node (``_dependencies``): dependencies first."""
        return self._graph()[0]

    def _graph(self) -> tuple[list[Node], dict[Node, list[Node]]]:
        """The evaluation order and each node's dependencies."""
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
        problems = _problems(nodes)
        if problems:
            raise ValueError(str(problems[0]))
        depends = _dependencies(nodes)
        return _topological(depends, nodes), depends

    def position_sources(self, name: str) -> frozenset[str]:
        """The objects whose edit can move name's world position: name itself, its parent (and
        further up), the objects its or their expressions read and, transitively, theirs (a
        view showing where name is follows their edits). Raises as evaluation does on a bad
        scene (an unknown reference, a cycle)."""
        nodes = self._lookup()
        if name not in nodes:
            raise ValueError(f"name: no object or camera {name!r} in the scene")
        _, depends = self._graph()
        out: set[str] = set()
        seen: set[Node] = set()
        todo: list[Node] = [("pos", name)]
        while todo:
            node = todo.pop()
            if node in seen:
                continue
            seen.add(node)
            out.add(node[1])
            if node[0] == "expr":  # a keyed channel it reads is no node: its object counts
                out.update(r.object for r in nodes[node[1]].expressions[node[2]].references)
            todo.extend(depends[node])
        return frozenset(out)

    # -- evaluation ---------------------------------------------------------------------------

    def default_frames(self) -> FloatArray:
        """Every whole frame from the first of frame_range to the last (inclusive)."""
        first, last = self._frame_range
        return first + np.arange(math.floor(last - first) + 1, dtype=np.float64)

    def _world(
        self,
        frames: FloatArray,
        graph: tuple[list[Node], dict[Node, list[Node]]],
        known: _World | _WorldRow | None = None,
        changed: Collection[str] = (),
    ) -> _World:
        """World transforms (and expression channels) at frames; with ``known`` (the same
        frames' results), only the nodes of the objects in ``changed``, those missing from
        ``known`` and what depends on them are evaluated again, the rest is taken from ``known``."""
        world = _World({}, {}, {}, {}, {}, {}, {})
        for _ in self._world_steps(frames, graph, world, known, changed):
            pass
        return world

    def _world_steps(
        self,
        frames: FloatArray,
        graph: tuple[list[Node], dict[Node, list[Node]]],
        world: _World,
        known: _World | _WorldRow | None = None,
        changed: Collection[str] = (),
    ) -> Iterator[None]:
        """``_world`` into ``world``, a node at a time: it yields after each evaluated node (so a
        long evaluation can be spread over an editor's idle moments)."""
        order, depends = graph
        nodes = self._lookup()
        redo: set[Node] = set()
        given: dict[str, dict[str, FloatArray]] = {}
        given_u: dict[str, FloatArray] = {}
        given_q: dict[str, FloatArray] = {}
        given_bank: dict[str, FloatArray] = {}
        if known is None:
            yield from _evaluate_tracks(order, nodes, frames, given)
            yield from _path_parameters(order, nodes, frames, given_u)
            yield from _upright_orientations(order, nodes, given_u, given_q)
            yield from _bank_rotations(given, given_bank)
        for node in order:
            kind, name = node[0], node[1]
            obj = nodes[name]
            parent = obj.parent
            if known is not None:
                touched = name in changed or (
                    kind == "expr"
                    and any(r.object in changed for r in obj.expressions[node[2]].references)
                )
                fresh = touched or not known.has(node) or any(d in redo for d in depends[node])
                if not fresh:
                    world.take(node, known)
                    continue
                redo.add(node)
            if kind == "expr":
                world.channels[name, node[2]] = self._run_expression(obj, node[2], frames, world)
                yield
                continue
            if kind == "path":
                world.path[name] = obj._path_position(frames, given_u.get(name))
                yield
                continue
            computed = _computed_of(world, obj)
            offset = obj.parent_offset
            if kind == "local":
                p = world.path[name][0].copy()
                obj._offset(p, frames, 0, computed, given.get(name))
                s = obj._scaled(frames, 0, computed, given.get(name))
                if not offset.is_identity:
                    p, s = offset.apply(p), offset.scale * s
                world.local_position[name], world.local_scale[name] = p, s
                yield
                continue
            if kind == "pos":
                p, s = world.local_position[name], world.local_scale[name]
                if parent is not None:
                    ps = world.scale[parent]
                    p = world.position[parent] + rotate_vectors(
                        world.orientation[parent], ps[:, None] * p
                    )
                    s = ps * s
                world.position[name], world.scale[name] = p, s
                yield
                continue
            # The space the orientation mode works in: the parent's, turned by the offset.
            frame_q = None if parent is None else world.orientation[parent]
            if not offset.is_identity:
                turn = np.broadcast_to(offset.quaternion, (frames.shape[0], 4))
                frame_q = turn if frame_q is None else multiply_rows(turn, frame_q)
            context = OrientationContext(
                motion=obj.position,
                positions=world.position[name],
                targets=MappingProxyType(world.position),
                parent_orientations=frame_q,
                u=world.path[name][1],  # the path parameters behind the position
            )
            q = given_q.get(name)
            if q is None:
                q = np.asarray(obj.orientation.orientations(frames, context), dtype=np.float64)
            bank = _channel(obj, BANK_CHANNEL, frames, 0, computed, given.get(name))
            if name in given_bank:
                q = multiply_rows(given_bank[name], as_quaternion_array(q, "orientations"))
            elif bank is not None:
                q = apply_bank(q, bank)
            if frame_q is not None:
                q = multiply_rows(q, frame_q)
            world.orientation[name] = q
            yield

    def _run_expression(
        self, obj: SceneObject, channel: str, frames: FloatArray, world: _World
    ) -> FloatArray:
        """An expression channel's values at frames, reading what ``world`` holds so far."""
        nodes = self._lookup()
        expression = obj.expressions[channel]

        def lookup(reference: Reference) -> ArrayLike:
            source, name = nodes[reference.object], reference.channel
            if reference.world:
                return world.position[reference.object][:, WORLD_AXES.index(name)]
            computed = _computed_of(world, source)
            if name in POSITION_CHANNELS:
                along = world.path[reference.object][0][:, POSITION_CHANNELS.index(name)]
                offset = _channel(source, name, frames, 0, computed)
                return along if offset is None else along + offset
            if name == SCALE_CHANNEL:
                return source._scaled(frames, 0, computed)
            if name in source.expressions:
                return world.channels[reference.object, name]
            values = _channel(source, name, frames, 0)
            if values is not None:
                return values
            if name == FOV_CHANNEL and isinstance(source, Camera):
                return np.full(frames.shape, source.fov)
            if name == BANK_CHANNEL:
                return np.zeros(frames.shape)
            if name == VISIBLE_CHANNEL:
                return np.ones(frames.shape)
            raise ValueError(
                f"object {obj.name!r}: expressions[{channel!r}]: column {reference.column}: "
                f"{reference.path}: {reference.object!r} has no channel {name!r}"
            )

        values = expression.evaluate(frames, self._fps, lookup)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise ValueError(
                f"object {obj.name!r}: expressions[{channel!r}] ({expression.text}) gave "
                f"{float(values[bad[0]])!r} at frame {frames[bad[0]]:g} (expected finite values)"
            )
        return values

    def _expression_values(self, name: str, frames: FloatArray, n: int) -> dict[str, FloatArray]:
        """The object's expression channels at frames (n = 0) or their rates (n = 1, central
        differences over ``EXPRESSION_STEP``)."""
        graph = self._graph()
        if n == 0:
            world = self._world(frames, graph)
        else:
            both = np.concatenate([frames - EXPRESSION_STEP, frames + EXPRESSION_STEP])
            world = self._world(both, graph)
        count = frames.shape[0]
        out: dict[str, FloatArray] = {}
        for (owner, channel), values in world.channels.items():
            if owner == name and n == 0:
                out[channel] = values
            elif owner == name:
                out[channel] = (values[count:] - values[:count]) / (2.0 * EXPRESSION_STEP)
        return out

    def _speeds(
        self, frames: FloatArray, world: _World, graph: tuple[list[Node], dict[Node, list[Node]]]
    ) -> dict[str, FloatArray]:
        nodes = self._lookup()
        count = frames.shape[0]
        shifted = None
        if any(obj.parent is not None or obj.expressions for obj in nodes.values()):
            both = np.concatenate([frames - ANGULAR_STEP, frames + ANGULAR_STEP])
            shifted = self._world(both, graph)
        rates: dict[str, dict[str, FloatArray]] = {}
        if shifted is not None:
            for (owner, channel), values in shifted.channels.items():
                change = (values[count:] - values[:count]) / (2.0 * ANGULAR_STEP)
                rates.setdefault(owner, {})[channel] = change
        velocity: dict[str, FloatArray] = {}
        rate: dict[str, FloatArray] = {}
        speed: dict[str, FloatArray] = {}
        for node in graph[0]:
            kind, name = node[0], node[1]
            if kind != "pos":
                continue
            obj = nodes[name]
            v = obj._velocity(frames, rates.get(name))
            ds = obj._scaled(frames, 1, rates.get(name))
            offset = obj.parent_offset
            if not offset.is_identity:
                v, ds = offset.apply_vectors(v), offset.scale * ds
            parent = obj.parent
            if parent is None or shifted is None:
                velocity[name], rate[name] = v, ds
                path_only = obj.position is not None and not any(
                    c in obj.tracks or c in obj.expressions for c in POSITION_CHANNELS
                )
                if path_only:
                    along = np.asarray(obj.position.speed(frames), np.float64).reshape(-1)
                    # a distance-time track may run backwards
                    speed[name] = offset.scale * np.abs(along)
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
        world = self._world(f, self._graph(), known, frozenset(changed))
        return WorldState(float(f[0]), world)

    def world_states(self, frames: ArrayLike) -> tuple[WorldState, ...]:
        """``world_state`` of each frame, evaluated together in one vectorised pass (playback
        asks for the frames ahead at once); each equals the single frame's state."""
        f, _ = as_parameter(frames, "frames")
        return _states_of(f, self._world(f, self._graph()))

    def world_states_in_steps(
        self, frames: ArrayLike
    ) -> Generator[None, None, tuple[WorldState, ...]]:
        """``world_states(frames)`` a step (an object's part) at a time: each ``next`` does one,
        the generator's return value is the states. The scene must not change meanwhile."""
        f, _ = as_parameter(frames, "frames")
        world = _World({}, {}, {}, {}, {}, {}, {})
        yield from self._world_steps(f, self._graph(), world)
        return _states_of(f, world)

    def bake(self, frames: ArrayLike | None = None) -> dict[str, dict[str, FloatArray]]:
        """World "position" (N, 3), "orientation" (N, 4), "speed" (N,) in units per frame and
        "scale" (N,) of every object and the camera at frames (default: ``default_frames()``).

        A scalar frame gives (3,), (4,) and 0-d arrays.
        """
        if frames is None:
            f, scalar = self.default_frames(), False
        else:
            f, scalar = as_parameter(frames, "frames")
        graph = self._graph()
        world = self._world(f, graph)
        speed = self._speeds(f, world, graph)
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
        world = self._world(f, self._graph())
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

    def channels(self, frames: ArrayLike | None = None) -> dict[str, dict[str, FloatArray]]:
        """Every channel's values at frames (default: ``default_frames()``): object (in scene
        order, then the camera) → channel → (N,), keyed tracks and expression channels alike."""
        f = self.default_frames() if frames is None else as_parameter(frames, "frames")[0]
        world = self._world(f, self._graph())
        out: dict[str, dict[str, FloatArray]] = {}
        for obj in self._nodes():
            values: dict[str, FloatArray] = {}
            for channel in obj.channels:
                if channel in obj.expressions:
                    values[channel] = world.channels[obj.name, channel]
                else:
                    track = obj.tracks[channel]
                    values[channel] = np.asarray(track.evaluate(f), np.float64).reshape(f.shape)
            out[obj.name] = values
        return out

    def read_by_expression(self, name: str, channel: str) -> bool:
        """Whether an expression channel of the scene reads ``name.channel`` (or name's world
        place): an edit of that channel may then change anything the expression drives."""
        return any(
            r.object == name and (r.channel == channel or r.world)
            for obj in self._lookup().values()
            for expression in obj.expressions.values()
            for r in expression.references
        )

    def expression_values(
        self, targets: Iterable[tuple[str, str]], frames: ArrayLike
    ) -> dict[tuple[str, str], FloatArray]:
        """The values (N,) at frames of the expression channels targets ((object, channel)
        pairs), evaluating only the nodes they read (what an editor drawing them needs), not
        the whole scene as ``channels`` does; a ValueError names a target that is not one."""
        f = as_parameter(frames, "frames")[0]
        order, depends = self._graph()
        wanted: list[Node] = []
        for name, channel in targets:
            if channel not in self.node(name).expressions:
                raise ValueError(f"targets: {name}.{channel} is not an expression channel")
            wanted.append(("expr", name, channel))
        needed: set[Node] = set()
        stack = list(wanted)
        while stack:
            node = stack.pop()
            if node not in needed:
                needed.add(node)
                stack.extend(depends[node])
        world = self._world(f, ([n for n in order if n in needed], depends))
        return {(node[1], node[2]): world.channels[node[1], node[2]] for node in wanted}

    def shapes(self, frames: ArrayLike | None = None) -> dict[str, FloatArray]:
        """The outline of every object with a shape at frames (default: ``default_frames()``),
        in its own space: name → (N, point_count, dim), timed by its "morph" channel (a track or
        an expression; without one, by the shape's key frames). A scalar frame gives (points,
        dim)."""
        if frames is None:
            f, scalar = self.default_frames(), False
        else:
            f, scalar = as_parameter(frames, "frames")
        shaped = [obj for obj in self._nodes() if obj.shape is not None]
        world = None
        if any(MORPH_CHANNEL in obj.expressions for obj in shaped):
            world = self._world(f, self._graph())
        out: dict[str, FloatArray] = {}
        for obj in shaped:
            computed = None if world is None else _computed_of(world, obj)
            assert obj.shape is not None
            values = obj.shape.at_parameter(obj.morph_parameter(f, computed))
            out[obj.name] = values[0] if scalar else values
        return out

    def connect(self, source: str, target: str, k: float = 1.0, c: float = 0.0) -> ObjectEdit:
        """The lecture's connectAttr: channel ``target`` ("OBJECT.CHANNEL") becomes the
        expression ``source * k + c`` (source a channel path, e.g. "emit.x" or "emit.world.x");
        refused (and nothing changed) if it reads an unknown channel or makes a cycle."""
        name, dot, channel = target.rpartition(".")
        if not dot or not name or not channel:
            raise ValueError(f"target: expected OBJECT.CHANNEL, got {target!r}")
        obj = self.node(name)
        found = parse(source).connection()
        if found is None or (found[1], found[2]) != (1.0, 0.0):
            raise ValueError(f"source: expected one channel path, got {source!r}")
        return obj.set_expression(channel, connection_text(source, k, c))

    def to_keys(
        self,
        target: str,
        step: float = 1.0,
        first: float | None = None,
        last: float | None = None,
        **options: Any,
    ) -> ObjectEdit:
        """Bake an expression channel ("OBJECT.CHANNEL") to a keyed track: its values at first,
        first + step, … ≤ last (default: the frame range), keyed as ``Track.from_function``."""
        name, dot, channel = target.rpartition(".")
        obj = self.node(name) if dot and name else None
        if obj is None or channel not in obj.expressions:
            raise ValueError(
                f"target: expected an expression channel OBJECT.CHANNEL, got {target!r}"
            )
        start = self._frame_range[0] if first is None else first
        end = self._frame_range[1] if last is None else last

        def sampled(frames: FloatArray) -> FloatArray:
            return self.channels(frames)[name][channel]

        track = Track.from_function(sampled, start, end, step, **options)
        return obj.set_track(channel, track)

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

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Unpickled or deep-copied: the objects belong to this scene."""
        self.__dict__.update(state)
        for obj in self._nodes():
            obj._scene = weakref.ref(self)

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
                    cycle = [*path[path.index(dep) :], dep]
                    raise _CycleError(_cycle_message(cycle, nodes), cycle)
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


def _node_text(node: Node) -> str:
    """How a cycle message names a node: ``ball.y``, ``ball.world``, ``ball.orientation``."""
    suffix = {"pos": "world", "ori": "orientation", "path": "path"}
    return f"{node[1]}.{node[2] if node[0] == 'expr' else suffix.get(node[0], node[0])}"


def _cycle_message(cycle: list[Node], nodes: Mapping[str, SceneObject]) -> str:
    if any(node[0] == "expr" for node in cycle):
        start = next(i for i, node in enumerate(cycle) if node[0] == "expr")
        ring = [node for node in cycle[start:-1] + cycle[:start] if node[0] != "local"]
        chain = " → ".join(_node_text(node) for node in [*ring, ring[0]])
        return f"dependency cycle: {chain}"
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
