"""How an animated object is turned: its local axes, and the orientation modes of a scene object.

Local axes (the one definition every object and the camera share)::

    right   = +x   LOCAL_RIGHT
    up      = +y   LOCAL_UP
    forward = −z   LOCAL_FORWARD   (so +z is "back")

Why: −z forward, +y up is the camera convention that every tool agrees on (OpenGL, glTF and USD
cameras, Maya, Blender), so a camera is simply an object with a field of view and every mode means
the same for both; +x stays "right", as in the lecture's look-at frame. Object conventions differ
between tools (glTF and Maya models face +z, Blender's −y); a glTF node facing +z needs a half
turn about y at an export boundary.

An orientation is a ``Quaternion`` in the seed convention: ``q.rotate(v) = q⁻¹ v q`` turns a local
vector into the parent's frame (the world's for an object without a parent). So
``q.rotate(LOCAL_FORWARD)`` is where the object points and ``q.to_matrix()`` has the columns
(right, up, −forward) as seen from the parent.

Frame rows map onto the axes once, here:

* ``core.frames`` path frames, rows (T, N, B): forward = T, up = N, right = B = T × N (the object
  leans into a turn: its up points at the centre of curvature, as in Parent's Frenet frame);
* ``core.frames.look_at`` rows (u, v, w): right = u, up = v, forward = w.

Bank: a Track of DEGREES (what animators key), a turn about the local forward axis, positive
right-handed about forward: +θ tilts up towards right (the object rolls to its right, an
aircraft's positive roll). It is applied in local space: ``banked = bank(θ) * q``.

Each mode offers ``orientations(frames, context)``, vectorised over frames, returning orientations
relative to the object's parent; ``context`` (an ``OrientationContext``) carries what a mode needs
from the scene: the object's path motion, its world positions, the world positions of other
objects (look-at by name) and the parent's world orientations. The modes know nothing of files:
``core.scene_io.orientations`` reads and writes them.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol

import numpy as np
from numpy.typing import ArrayLike

from core.curve import FloatArray, as_parameter
from core.frames import (
    frenet_frames,
    frenet_tangents,
    look_at,
    rotation_minimizing_frames,
    rotation_minimizing_frames_from,
    rotation_minimizing_state,
)
from core.quaternion import (
    Quaternion,
    as_quaternion_array,
    multiply_rows,
    normalized_rows,
    rotate_vectors,
    slerp_rows,
    squad,
)

__all__ = [
    "LOCAL_FORWARD",
    "LOCAL_RIGHT",
    "LOCAL_UP",
    "ORIENTATION_MODES",
    "FixedOrientation",
    "KeyedOrientation",
    "LookAtOrientation",
    "OrientationContext",
    "OrientationMode",
    "PathOrientation",
    "apply_bank",
    "bank_rotations",
    "frame_orientations",
    "orientation_from_axes",
    "path_orientations",
    "world_axes",
]

LOCAL_RIGHT: tuple[float, float, float] = (1.0, 0.0, 0.0)
"""The object's right axis in its own coordinates."""
LOCAL_UP: tuple[float, float, float] = (0.0, 1.0, 0.0)
"""The object's up axis in its own coordinates."""
LOCAL_FORWARD: tuple[float, float, float] = (0.0, 0.0, -1.0)
"""The object's forward axis in its own coordinates (−z, where a camera looks)."""

ORIENTATION_MODES = ("fixed", "keys", "frenet", "rotation-minimizing", "look-at")
"""The names of the orientation modes (their ``mode``), one per mode class."""

KEY_METHODS = ("slerp", "squad")
"""Interpolations between orientation keys: slerp per segment, or Shoemake's squad (C1)."""

WORLD_UP: tuple[float, float, float] = (0.0, 1.0, 0.0)
"""The default up vector of look-at orientations (the scene's up is +y)."""

_COINCIDENT = 1e-12
"""A look-at view vector shorter than this × (1 + |position| + |target|) has no direction."""


class TrackLike(Protocol):
    """What a mode needs of a Track: values at frames (scalar or (N,) array)."""

    def evaluate(self, frames: ArrayLike, n: int = 0) -> Any: ...


@dataclass(frozen=True)
class OrientationContext:
    """What a mode may need from the scene besides the frames; arrays have one row per frame.

    motion: the object's path motion (``path``, ``u_at``), in its parent's space; positions: the
    object's world positions (N, 3); targets: world positions (N, 3) of other objects by name;
    parent_orientations: the parent's world orientations (N, 4), None for an object at the root;
    u: the motion's path parameters at the frames (N,) if already known (else ``motion.u_at``).
    """

    motion: Any = None
    positions: ArrayLike | None = None
    targets: Mapping[str, ArrayLike] = field(default_factory=dict)
    parent_orientations: ArrayLike | None = None
    u: ArrayLike | None = None


# -- axes and matrices ------------------------------------------------------------------------


def _matrices_to_quaternions(m: FloatArray) -> FloatArray:
    """Rows (N, 4) with w ≥ 0 of the rotations (N, 3, 3) with ``to_matrix() == m`` (Shepperd).

    The vectorised twin of ``Quaternion.from_matrix`` (same branches and formulas); m is trusted
    to be orthonormal (it comes from orthonormal frames).
    """
    m00, m01, m02 = m[:, 0, 0], m[:, 0, 1], m[:, 0, 2]
    m10, m11, m12 = m[:, 1, 0], m[:, 1, 1], m[:, 1, 2]
    m20, m21, m22 = m[:, 2, 0], m[:, 2, 1], m[:, 2, 2]
    trace = m00 + m11 + m22
    branch = np.argmax(np.stack([trace, m00, m11, m22]), axis=0)
    out = np.empty((m.shape[0], 4))
    for b in range(4):
        i = branch == b
        if not i.any():
            continue
        if b == 0:
            r = np.sqrt(1.0 + trace[i])
            f = 0.5 / r
            row = (0.5 * r, (m12[i] - m21[i]) * f, (m20[i] - m02[i]) * f, (m01[i] - m10[i]) * f)
        elif b == 1:
            r = np.sqrt(1.0 + m00[i] - m11[i] - m22[i])
            f = 0.5 / r
            row = ((m12[i] - m21[i]) * f, 0.5 * r, (m01[i] + m10[i]) * f, (m02[i] + m20[i]) * f)
        elif b == 2:
            r = np.sqrt(1.0 - m00[i] + m11[i] - m22[i])
            f = 0.5 / r
            row = ((m20[i] - m02[i]) * f, (m01[i] + m10[i]) * f, 0.5 * r, (m12[i] + m21[i]) * f)
        else:
            r = np.sqrt(1.0 - m00[i] - m11[i] + m22[i])
            f = 0.5 / r
            row = ((m01[i] - m10[i]) * f, (m02[i] + m20[i]) * f, (m12[i] + m21[i]) * f, 0.5 * r)
        out[i] = np.stack(row, axis=1)
    out *= np.where(out[:, 0] < 0.0, -1.0, 1.0)[:, None]
    return out / np.linalg.norm(out, axis=1)[:, None]


def _axes_to_quaternions(right: FloatArray, up: FloatArray, forward: FloatArray) -> FloatArray:
    """Orientations (N, 4) taking the local axes onto orthonormal world axes given as rows."""
    return _matrices_to_quaternions(np.stack([right, up, -forward], axis=-1))


def frame_orientations(frames: ArrayLike) -> FloatArray:
    """Orientations (N, 4) for path frames with rows (T, N, B): forward = T, up = N, right = B.

    frames: (N, 3, 3) or one (3, 3) frame (→ (1, 4)), as ``core.frames`` returns them.
    """
    rows = np.asarray(frames, dtype=np.float64)
    if rows.shape == (3, 3):
        rows = rows[None]
    if rows.ndim != 3 or rows.shape[1:] != (3, 3):
        raise ValueError(f"frames: expected shape (N, 3, 3) (rows T, N, B), got {rows.shape}")
    return _axes_to_quaternions(rows[:, 2], rows[:, 1], rows[:, 0])


def _as_vectors(value: ArrayLike, name: str) -> FloatArray:
    array = np.asarray(value, dtype=np.float64)
    if array.ndim not in (1, 2) or array.shape[-1] != 3:
        raise ValueError(f"{name}: expected shape (3,) or (N, 3), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected finite numbers")
    return array


def _look_orientations(forward: FloatArray, up: ArrayLike) -> FloatArray:
    """Orientations (N, 4) pointing along the non-zero rows of forward, up as close to ``up`` as
    ⟂ allows (``look_at``'s rule, including its fallback when forward is parallel to up)."""
    rows = look_at(np.zeros(3), forward, up)
    rows = rows.reshape(-1, 3, 3)
    return _axes_to_quaternions(rows[:, 0], rows[:, 1], rows[:, 2])


def orientation_from_axes(forward: ArrayLike, up: ArrayLike = WORLD_UP) -> Any:
    """The orientation whose forward is ``forward`` and whose up is ``up`` made ⟂ forward.

    ``q.rotate(LOCAL_FORWARD)`` is forward normalised; ``q.rotate(LOCAL_UP)`` lies in the plane of
    forward and up, on up's side. Where up is parallel to forward, right falls back to the world
    axis least aligned with up (``core.frames.look_at``). (3,) inputs give a Quaternion; any
    (N, 3) input gives (N, 4) rows (inputs broadcast).
    """
    f = _as_vectors(forward, "forward")
    u = _as_vectors(up, "up")
    if np.any(np.linalg.norm(np.atleast_2d(f), axis=1) == 0.0):
        raise ValueError("forward: the zero vector has no direction")
    if np.any(np.linalg.norm(np.atleast_2d(u), axis=1) == 0.0):
        raise ValueError("up: the zero vector has no direction")
    if f.ndim == 2 and u.ndim == 2 and f.shape[0] != u.shape[0]:
        raise ValueError(f"forward, up: {f.shape[0]} forward vectors for {u.shape[0]} up vectors")
    if f.ndim == 1 and u.ndim == 1:
        rows = look_at(np.zeros(3), f, u)
        return Quaternion.from_matrix(np.stack([rows[0], rows[1], -rows[2]], axis=-1))
    return _look_orientations(np.broadcast_to(f, np.broadcast_shapes(f.shape, u.shape)), u)


def world_axes(q: Quaternion | ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(right, up, forward) of orientation(s) q: each (3,) for one quaternion, (N, 3) for (N, 4)."""
    a = as_quaternion_array(q, "q")
    return (
        rotate_vectors(a, LOCAL_RIGHT),
        rotate_vectors(a, LOCAL_UP),
        rotate_vectors(a, LOCAL_FORWARD),
    )


def apply_bank(orientations: ArrayLike, degrees: ArrayLike) -> FloatArray:
    """Orientations (N, 4) turned in local space by ``degrees`` (N,) about the local forward axis.

    Positive is right-handed about forward (up tilts towards right): ``bank(θ) * q``.
    """
    q = as_quaternion_array(orientations, "orientations").reshape(-1, 4)
    angle = np.asarray(degrees, dtype=np.float64).reshape(-1)
    if angle.shape[0] != q.shape[0]:
        raise ValueError(f"degrees: expected {q.shape[0]} bank angles, got {angle.shape[0]}")
    if not np.all(np.isfinite(angle)):
        raise ValueError("degrees: expected finite bank angles")
    return multiply_rows(bank_rotations(angle), q)


def bank_rotations(degrees: ArrayLike) -> FloatArray:
    """The turns (N, 4) by ``degrees`` (N,) about the local forward axis that ``apply_bank``
    applies (``apply_bank(q, d)`` is ``multiply_rows(bank_rotations(d), q)``): each row from its
    angle alone, so many objects' banks can be turned into rotations in one pass."""
    angle = np.asarray(degrees, dtype=np.float64).reshape(-1)
    if not np.all(np.isfinite(angle)):
        raise ValueError("degrees: expected finite bank angles")
    half = np.radians(angle) / 2.0
    bank = np.zeros((angle.shape[0], 4))
    bank[:, 0] = np.cos(half)
    # from_axis_angle(LOCAL_FORWARD, θ) = (cos θ/2, −sin θ/2 · (0, 0, −1)).
    bank[:, 1:] = np.sin(half)[:, None] * -np.asarray(LOCAL_FORWARD)
    return bank


def path_orientations(
    modes: Sequence[PathOrientation], paths: Sequence[Any], u: Sequence[ArrayLike]
) -> list[FloatArray]:
    """``mode.orientations(frames, context)`` of upright path modes (``PathOrientation.upright``)
    on each path at its parameters u (the context's), bit for bit: the tangents are each path's,
    the orientations from them of all of them are computed together, row by row as alone."""
    tangents, ups = [], []
    for i, (mode, path, values) in enumerate(zip(modes, paths, u, strict=True)):
        if not (isinstance(mode, PathOrientation) and mode.upright):
            raise ValueError(f"modes[{i}]: expected a frenet path orientation with an up vector")
        assert mode._up is not None
        t = frenet_tangents(path, np.asarray(values, dtype=np.float64).reshape(-1))
        tangents.append(t)
        ups.append(np.broadcast_to(mode._up, t.shape))
    if not tangents:
        return []
    rows = _look_orientations(np.concatenate(tangents), np.concatenate(ups))
    return np.split(rows, np.cumsum([t.shape[0] for t in tangents])[:-1])


def _track_values(track: TrackLike, frames: FloatArray, name: str) -> FloatArray:
    """A track's values at frames as an (N,) float array, or a ValueError naming the track."""
    if not callable(getattr(track, "evaluate", None)):
        raise ValueError(f"{name}: expected a Track (with evaluate(frames)), got {track!r}")
    values = np.asarray(track.evaluate(frames), dtype=np.float64).reshape(-1)
    if values.shape != frames.shape:
        raise ValueError(f"{name}: evaluate gave {values.shape[0]} values for {frames.shape[0]}")
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{name}: the track gave non-finite values")
    return values


def _rows(value: ArrayLike | None, count: int, width: int, name: str) -> FloatArray:
    """A context array as (count, width) rows, or a ValueError naming it."""
    if value is None:
        raise ValueError(f"{name}: this orientation mode needs it, got None")
    array = np.asarray(value, dtype=np.float64)
    if array.shape == (width,):
        array = np.broadcast_to(array, (count, width))
    if array.shape != (count, width):
        raise ValueError(f"{name}: expected shape ({count}, {width}), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected finite numbers")
    return array


def _to_parent_space(world: FloatArray, context: OrientationContext) -> FloatArray:
    """Turn world orientations into the parent's space: local = world · parent⁻¹."""
    if context.parent_orientations is None:
        return world
    rows = _rows(context.parent_orientations, world.shape[0], 4, "context.parent_orientations")
    parent = normalized_rows(rows, "context.parent_orientations")
    return multiply_rows(world, parent * np.array([1.0, -1.0, -1.0, -1.0]))


def _vector(value: Any, name: str, size: int = 3) -> FloatArray:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected {size} finite numbers, got {value!r}") from None
    if array.shape != (size,) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected {size} finite numbers, got {value!r}")
    return array


def _nonzero(vector: FloatArray, name: str) -> FloatArray:
    if not float(np.linalg.norm(vector)) > 0.0:
        raise ValueError(f"{name}: the zero vector has no direction")
    return vector


# -- modes --------------------------------------------------------------------------------------


class OrientationMode(ABC):
    """Base of the orientation modes: vectorised ``orientations`` and an optional bank.

    ``bank`` is a Track of degrees about the local forward axis (or None); it may be replaced.
    """

    _mode: ClassVar[str] = ""
    bank: TrackLike | None

    @property
    def mode(self) -> str:
        """The mode's name in ``ORIENTATION_MODES``."""
        return self._mode

    def orientations(self, frames: ArrayLike, context: OrientationContext | None = None) -> Any:
        """Orientations relative to the parent at frames: a Quaternion for a scalar frame, else
        an (N, 4) array; the bank is applied last (in local space)."""
        f, scalar = as_parameter(frames, "frames")
        q = self._orientations(f, context if context is not None else OrientationContext())
        if self.bank is not None:
            q = apply_bank(q, _track_values(self.bank, f, "bank"))
        return Quaternion(*q[0].tolist()) if scalar else q

    @abstractmethod
    def _orientations(self, frames: FloatArray, context: OrientationContext) -> FloatArray:
        """Each mode's orientations (N, 4) at frames, before the bank."""

    @abstractmethod
    def _fields(self) -> dict[str, Any]:
        """Each mode's own fields as plain values (what equality and repr compare and show)."""

    def _key(self) -> tuple[Any, ...]:
        return tuple(self._fields().items())

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, OrientationMode):
            return NotImplemented
        return type(self) is type(other) and self._key() == other._key() and self.bank == other.bank

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        fields = ", ".join(f"{k}={v!r}" for k, v in self._fields().items())
        bank = "" if self.bank is None else f", bank={self.bank!r}"
        return f"{type(self).__name__}({fields}{bank})"


class FixedOrientation(OrientationMode):
    """One orientation at every frame (mode "fixed")."""

    _mode: ClassVar[str] = "fixed"

    def __init__(self, q: Quaternion | ArrayLike | None = None, bank: TrackLike | None = None):
        """q: a Quaternion or (w, x, y, z), normalised (zero raises); None is the identity."""
        a = np.array([1.0, 0.0, 0.0, 0.0]) if q is None else as_quaternion_array(q, "q")
        if a.shape != (4,):
            raise ValueError(f"q: expected one quaternion (w, x, y, z), got shape {a.shape}")
        self._q = normalized_rows(a, "q")  # zero raises
        self.bank = bank

    @property
    def quaternion(self) -> Quaternion:
        """The (unit) orientation."""
        return Quaternion(*self._q.tolist())

    def _orientations(self, frames: FloatArray, context: OrientationContext) -> FloatArray:
        return np.broadcast_to(self._q, (frames.shape[0], 4)).copy()

    def _fields(self) -> dict[str, Any]:
        return {"quaternion": self._q.tolist()}


class KeyedOrientation(OrientationMode):
    """Quaternion keys at frames (mode "keys"): slerp per segment or squad (C1); clamped outside.

    Keys are normalised and made hemisphere-consistent (each negated when its dot with the previous
    one is negative), so every segment takes the short way and the curve passes through ±keys.
    Squad uses Shoemake's uniform construction (key i at index i): with uneven key spacing it is
    C1 in the key index, and the angular speed jumps by the ratio of neighbouring frame gaps.
    """

    _mode: ClassVar[str] = "keys"

    def __init__(
        self,
        frames: ArrayLike,
        quaternions: Sequence[Quaternion | ArrayLike] | ArrayLike,
        method: str = "slerp",
        bank: TrackLike | None = None,
    ):
        """frames: strictly increasing (k ≥ 1); quaternions: k Quaternions or a (k, 4) array."""
        f = np.asarray(frames, dtype=np.float64)
        if f.ndim != 1 or f.shape[0] < 1:
            raise ValueError(f"frames: expected a 1-D sequence of at least one frame, got {f!r}")
        if not np.all(np.isfinite(f)):
            raise ValueError("frames: expected finite numbers")
        if np.any(np.diff(f) <= 0.0):
            i = int(np.argmax(np.diff(f) <= 0.0))
            raise ValueError(
                f"frames: expected strictly increasing frames, got {f[i]} then {f[i + 1]}"
            )
        q = _key_rows(quaternions)
        if q.ndim != 2 or q.shape[1] != 4:
            raise ValueError(f"quaternions: expected shape (k, 4) (w, x, y, z), got {q.shape}")
        if q.shape[0] != f.shape[0]:
            raise ValueError(
                f"quaternions: expected {f.shape[0]} (one per frame), got {q.shape[0]}"
            )
        if not np.all(np.isfinite(q)):
            raise ValueError("quaternions: expected finite numbers")
        zero = ~np.any(q, axis=1)  # exactly zero: a tiny quaternion is still a rotation
        if zero.any():
            raise ValueError(
                f"quaternions[{int(np.argmax(zero))}]: the zero quaternion is not a rotation"
            )
        if method not in KEY_METHODS:
            raise ValueError(f"method: expected one of {KEY_METHODS}, got {method!r}")
        self._frames = f
        self._frames.flags.writeable = False
        self._keys = normalized_rows(q, "quaternions")
        self._keys.flags.writeable = False
        keys = self._keys
        flips = np.einsum("ij,ij->i", keys[1:], keys[:-1]) < 0.0  # a sign change each
        sign = np.where(np.cumsum(np.concatenate([[False], flips])) % 2 == 1, -1.0, 1.0)
        self._aligned = keys * sign[:, None]
        self._method = method
        self.bank = bank

    @property
    def frames(self) -> FloatArray:
        """The key frames (read-only (k,) array)."""
        return self._frames

    @property
    def quaternions(self) -> FloatArray:
        """The unit key quaternions as given, not hemisphere-aligned (read-only (k, 4) array)."""
        return self._keys

    @property
    def method(self) -> str:
        """ "slerp" or "squad"."""
        return self._method

    def _orientations(self, frames: FloatArray, context: OrientationContext) -> FloatArray:
        keys = self._aligned
        k = keys.shape[0]
        if k == 1:
            return np.broadcast_to(keys[0], (frames.shape[0], 4)).copy()
        f = np.clip(frames, self._frames[0], self._frames[-1])
        seg = np.clip(np.searchsorted(self._frames, f, side="right") - 1, 0, k - 2)
        t = np.clip((f - self._frames[seg]) / (self._frames[seg + 1] - self._frames[seg]), 0, 1)
        if self._method == "squad":
            return np.asarray(squad(keys, seg + t))
        return slerp_rows(keys[seg], keys[seg + 1], t)

    def _fields(self) -> dict[str, Any]:
        return {
            "frames": self._frames.tolist(),
            "quaternions": self._keys.tolist(),
            "method": self._method,
        }


class PathOrientation(OrientationMode):
    """Orientation from the path the object moves along (mode "frenet" or "rotation-minimizing").

    Forward is always the path tangent at the object's parameter u_at(frame). Up:
    * "frenet", up=None: the Frenet normal (leans fully into turns; flips at inflections, and on
      straight stretches it is carried from the last curved point before, found on a fixed grid:
      a frame never depends on the other frames asked with it);
    * "frenet", up=a vector: that vector made ⟂ the tangent (stays upright: yaw and pitch only,
      like Maya's motion path with a world up vector; look_at's fallback where they are parallel);
    * "rotation-minimizing": the rotation-minimising normal (no twist about the tangent), starting
      from the Frenet normal at the path start, or from ``up`` projected ⟂ the start tangent (an
      ``up`` along the start tangent: the world axis least aligned with it, as look-at does).
    ``up`` is in the path's space (the parent's). The context must carry the path motion.
    """

    PATH_MODES: ClassVar[tuple[str, str]] = ("frenet", "rotation-minimizing")

    @property
    def mode(self) -> str:
        """ "frenet" or "rotation-minimizing"."""
        return self._path_mode

    def __init__(
        self, mode: str = "frenet", up: ArrayLike | None = None, bank: TrackLike | None = None
    ):
        """mode: "frenet" or "rotation-minimizing"; up: None or a non-zero 3-vector."""
        if mode not in self.PATH_MODES:
            raise ValueError(f"mode: expected one of {self.PATH_MODES}, got {mode!r}")
        self._path_mode = mode
        self._up = None if up is None else _nonzero(_vector(up, "up"), "up")
        self.bank = bank

    @property
    def up(self) -> FloatArray | None:
        """The up vector (a copy) or None."""
        return None if self._up is None else self._up.copy()

    def _orientations(self, frames: FloatArray, context: OrientationContext) -> FloatArray:
        motion = context.motion
        if motion is None:
            raise ValueError(f"context: a {self.mode!r} orientation needs the object's path motion")
        path = motion.path
        known = motion.u_at(frames) if context.u is None else context.u
        u = np.asarray(known, dtype=np.float64).reshape(-1)
        if u.shape != frames.shape:
            raise ValueError(f"context.u: expected {frames.shape[0]} values, got {u.shape}")
        if self.mode == "frenet":
            if self._up is None:
                return frame_orientations(frenet_frames(path, u))
            return _look_orientations(frenet_tangents(path, u), self._up)
        try:
            rows = self._rotation_minimizing(path, u)
        except ValueError as error:
            if str(error).startswith("initial_normal"):
                raise ValueError(f"up: {error}".replace("initial_normal: ", "")) from error
            raise
        return frame_orientations(rows)

    @property
    def upright(self) -> bool:
        """Whether this is a Frenet mode with an up vector and no bank of its own: its
        orientations are those of its path's tangents and the up vector alone."""
        return self._path_mode == "frenet" and self._up is not None and self.bank is None

    def _rotation_minimizing(self, path: Any, u: FloatArray) -> FloatArray:
        # The integration is reused per path object (paths are immutable); a strong reference
        # kept with the state makes the id key safe. Queries outside the domain integrate afresh.
        start, end = float(path.domain[0]), float(path.domain[1])
        if not (u.size and bool(np.all((u >= start) & (u <= end)))):
            return rotation_minimizing_frames(path, u, initial_normal=self._up)
        cache = self.__dict__.setdefault("_rmf_cache", {})
        entry = cache.get(id(path))
        if entry is None or entry[0] is not path:
            entry = (path, rotation_minimizing_state(path, initial_normal=self._up))
            if len(cache) >= 8:
                cache.pop(next(iter(cache)))
            cache[id(path)] = entry
        return rotation_minimizing_frames_from(path, entry[1], u)

    def _fields(self) -> dict[str, Any]:
        return {"up": None if self._up is None else self._up.tolist()}


class LookAtOrientation(OrientationMode):
    """Forward points at a target (mode "look-at"), up as close to ``up`` as ⟂ allows.

    target: a point (3,) in world space, or the name of an object whose world position the scene
    supplies (``context.targets``); up: a world vector. The frame is the lecture's centre of
    interest (``core.frames.look_at``), computed in world space from ``context.positions`` and
    turned into the parent's space. At frames where the object sits on its target the view
    direction of the nearest frame that has one is kept (the previous frame, else the next); if
    none has one, the object looks along world −z.
    """

    _mode: ClassVar[str] = "look-at"

    def __init__(
        self,
        target: ArrayLike | str,
        up: ArrayLike = WORLD_UP,
        bank: TrackLike | None = None,
    ):
        """target: a 3-vector or an object name; up: a non-zero 3-vector (default +y)."""
        if isinstance(target, str):
            if not target:
                raise ValueError("target: expected a point or a non-empty object name")
            self._target: FloatArray | str = target
        else:
            self._target = _vector(target, "target")
        self._up = _nonzero(_vector(up, "up"), "up")
        self.bank = bank

    @property
    def target(self) -> FloatArray | str:
        """The target point (a copy) or object name."""
        return self._target if isinstance(self._target, str) else self._target.copy()

    @property
    def up(self) -> FloatArray:
        """The world up vector (a copy)."""
        return self._up.copy()

    def retargeted(self, target: ArrayLike | str) -> LookAtOrientation:
        """The same mode (up, bank) looking at another target (an object renamed)."""
        return LookAtOrientation(target, self._up, self.bank)

    def _orientations(self, frames: FloatArray, context: OrientationContext) -> FloatArray:
        n = frames.shape[0]
        position = _rows(context.positions, n, 3, "context.positions")
        if isinstance(self._target, str):
            if self._target not in context.targets:
                raise ValueError(f"target: no position for object {self._target!r} in the context")
            target = _rows(
                context.targets[self._target], n, 3, f"context.targets[{self._target!r}]"
            )
        else:
            target = np.broadcast_to(self._target, (n, 3))
        view = target - position
        size = np.linalg.norm(view, axis=1)
        scale = 1.0 + np.linalg.norm(position, axis=1) + np.linalg.norm(target, axis=1)
        good = size > _COINCIDENT * scale
        if not good.all():
            view = _carry_views(view, good, frames)
        return _to_parent_space(_look_orientations(view, self._up), context)

    def _fields(self) -> dict[str, Any]:
        target = self._target if isinstance(self._target, str) else self._target.tolist()
        return {"target": target, "up": self._up.tolist()}


def _key_rows(quaternions: Any) -> FloatArray:
    """Key quaternions (Quaternions or arrays) as a float64 array, shape checked by the caller."""
    if isinstance(quaternions, Quaternion):
        return quaternions.as_array()[None]
    if isinstance(quaternions, np.ndarray):
        return np.asarray(quaternions, dtype=np.float64)
    try:
        rows = [q.as_array() if isinstance(q, Quaternion) else q for q in quaternions]
        return np.asarray(rows, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(
            f"quaternions: expected k quaternions (w, x, y, z), got {quaternions!r}"
        ) from None


def _carry_views(view: FloatArray, good: Any, frames: FloatArray) -> FloatArray:
    """Views where ``good``; elsewhere the nearest good one in frame order (previous, else next),
    or world −z if there is none."""
    if not good.any():
        return np.broadcast_to(np.asarray(LOCAL_FORWARD), view.shape).copy()
    order = np.argsort(frames, kind="stable")
    ok = good[order]
    index = np.arange(ok.shape[0])
    before = np.maximum.accumulate(np.where(ok, index, -1))
    after = np.minimum.accumulate(np.where(ok, index, ok.shape[0])[::-1])[::-1]
    source = order[np.where(before >= 0, before, after)]
    out = np.empty_like(view)
    out[order] = view[source]
    return out
