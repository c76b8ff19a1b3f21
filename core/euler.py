"""Euler angles of orientation keys: the three curves the graph editor draws for a keyed rotation.

Angles are in DEGREES (what animators key) and are stored as columns (x, y, z): the angle about
each axis, whatever the order. An order names the Tait-Bryan sequence, the first axis turning
first, about the parent's fixed axes (extrinsic; Blender's "XYZ" is "xyz", scipy's
``Rotation.from_euler("xyz", …)`` in lower case). In the seed convention (``q.rotate(v) =
q⁻¹ v q``, products read left to right) the rotation of order "xyz" is ``q_x · q_y · q_z``.

A triple has an equivalent "flipped" triple (the middle angle m → 180° − m, the other two + 180°)
and each angle is only defined up to whole turns, so angles read from quaternions jump.
``continuous_euler`` picks, for each row, the equivalent closest to the row before it (the
Euler filter; ``core.keytools.euler_filter`` applies it to three tracks). ``euler_curves``
samples a ``KeyedOrientation`` (slerp or squad, as it plays) and filters the samples together,
so the keys' angles are the curves' values at the key frames and no curve jumps by 360°.
``with_key_angles`` rebuilds one key's quaternion from three angles: keys stay quaternions;
``with_key_inserted`` and ``without_key`` add a key where the rotation plays and remove one.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from core import validate
from core.curve import FloatArray
from core.orientation import FixedOrientation, KeyedOrientation, OrientationMode
from core.quaternion import as_quaternion_array, multiply_rows, normalized_rows
from core.track import KEY_MERGE

__all__ = [
    "CURVE_SAMPLES",
    "EULER_ORDERS",
    "continuous_euler",
    "euler_curves",
    "euler_to_quaternions",
    "quaternions_to_euler",
    "with_key_angles",
    "with_key_inserted",
    "without_key",
]

EULER_ORDERS = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx")
"""Tait-Bryan orders of Euler angles, the first axis turning first (Blender's XYZ is "xyz")."""

CURVE_SAMPLES = 24
"""Samples per key segment of ``euler_curves`` (fewer for long key lists, see there)."""

_MAX_SAMPLES = 20_000
_LOCKED = 1.5e-8
"""cos(middle angle) below which a rotation is read as gimbal-locked: there the first and last
angles lose digits as eps / cos, the locked reading is off by about cos, and this balances the
two (both about 1e-8 rad)."""


def _axes(order: str) -> tuple[int, int, int]:
    validate.choice(order, EULER_ORDERS, "order")
    return "xyz".index(order[0]), "xyz".index(order[1]), "xyz".index(order[2])


def _angles(angles: ArrayLike, name: str) -> FloatArray:
    a = np.asarray(angles, dtype=np.float64)
    if a.ndim not in (1, 2) or a.shape[-1] != 3:
        raise ValueError(f"{name}: expected shape (3,) or (N, 3) (x, y, z degrees), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: expected finite numbers")
    return a


def euler_to_quaternions(angles: ArrayLike, order: str = "xyz") -> FloatArray:
    """Unit quaternions (seed convention) of Euler angles: (3,) → (4,), (N, 3) → (N, 4).

    angles: degrees about x, y, z (columns); the order's first axis turns first.
    """
    first, second, third = _axes(order)
    a = _angles(angles, "angles")
    rows = a.reshape(-1, 3)
    half = np.radians(rows) / 2.0
    parts = []
    for axis in (first, second, third):
        q = np.zeros((rows.shape[0], 4))
        q[:, 0] = np.cos(half[:, axis])
        q[:, 1 + axis] = -np.sin(half[:, axis])  # from_axis_angle: (cos θ/2, −sin θ/2 · axis)
        parts.append(q)
    out = multiply_rows(multiply_rows(parts[0], parts[1]), parts[2])
    return out.reshape(4) if a.ndim == 1 else out


def quaternions_to_euler(q: ArrayLike, order: str = "xyz") -> FloatArray:
    """Euler angles in degrees (columns x, y, z) of quaternions (4,) or (N, 4), seed convention.

    The middle angle is in [−90°, 90°], the others in (−180°, 180°]. At gimbal lock (middle
    ±90°) the first angle is 0 and the last carries the turn.
    """
    i, j, k = _axes(order)
    a = as_quaternion_array(q, "q")
    rows = normalized_rows(a.reshape(-1, 4), "q")
    w, x, y, z = rows.T
    # M with M @ v == q.rotate(v) (Quaternion.to_matrix), row-wise.
    m = np.empty((rows.shape[0], 3, 3))
    m[:, 0, 0] = 1.0 - 2.0 * (y * y + z * z)
    m[:, 0, 1] = 2.0 * (x * y + w * z)
    m[:, 0, 2] = 2.0 * (x * z - w * y)
    m[:, 1, 0] = 2.0 * (x * y - w * z)
    m[:, 1, 1] = 1.0 - 2.0 * (x * x + z * z)
    m[:, 1, 2] = 2.0 * (y * z + w * x)
    m[:, 2, 0] = 2.0 * (x * z + w * y)
    m[:, 2, 1] = 2.0 * (y * z - w * x)
    m[:, 2, 2] = 1.0 - 2.0 * (x * x + y * y)
    # M = R_k(c) R_j(b) R_i(a); s is the sign of the permutation (i, j, k).
    s = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
    cos_b = np.hypot(m[:, k, j], m[:, k, k])
    b = np.arctan2(-s * m[:, k, i], cos_b)  # (arcsin loses half the digits near ±90°)
    locked = cos_b < _LOCKED
    a_angle = np.where(locked, 0.0, np.arctan2(s * m[:, k, j], m[:, k, k]))
    c_free = np.arctan2(s * m[:, j, i], m[:, i, i])
    # Locked: a = 0, so M = R_k(c) R_j(±90°); c from the columns R_j leaves alone.
    c_locked = np.arctan2(-s * m[:, i, j], m[:, j, j])
    c = np.where(locked, c_locked, c_free)
    out = np.empty((rows.shape[0], 3))
    out[:, i], out[:, j], out[:, k] = a_angle, b, c
    out = np.degrees(out)
    return out.reshape(3) if a.ndim == 1 else out


def _wrapped(angle: FloatArray) -> FloatArray:
    """Angles in degrees folded into [0, 180]: the turn between two angles."""
    return np.abs((angle + 180.0) % 360.0 - 180.0)


def continuous_euler(angles: ArrayLike, order: str = "xyz") -> FloatArray:
    """Euler rows (N, 3) made continuous: each row becomes the equivalent triple closest to the
    row before it, then each angle is unwrapped so it never turns more than 180° between rows;
    the first row is the reference and stays.

    Equivalent triples: the angles up to whole turns, and the flipped triple (module doc). At
    gimbal lock infinitely many triples are equivalent; only these are tried. The choice at each
    row depends on the one before it: a two-state chain, composed for all rows at once by
    doubling (no loop over rows).
    """
    middle = _axes(order)[1]
    raw = np.array(_angles(angles, "angles"), dtype=np.float64, ndmin=2)
    flipped = raw + 180.0
    flipped[:, middle] = 180.0 - raw[:, middle]
    candidates = np.stack([raw, flipped])  # (2, n, 3): family, row, axis
    n = raw.shape[0]
    if n > 1:
        # cost[a, b, i]: the turn from row i − 1 in family a to row i in family b
        cost = _wrapped(candidates[np.newaxis, :, 1:] - candidates[:, np.newaxis, :-1]).sum(axis=3)
        step = np.where(cost[:, 1] < cost[:, 0], 1, 0).astype(np.intp)  # (a, i): best b
        # family[i] = step_i(step_{i−1}(… step_1(0))): compose the maps {0, 1} → {0, 1}.
        maps = step.T.copy()  # maps[i] = (choice after family 0, after family 1)
        shift = 1
        while shift < maps.shape[0]:
            composed = np.take_along_axis(maps[shift:], maps[:-shift], axis=1)
            maps = np.concatenate([maps[:shift], composed])
            shift *= 2
        family = np.concatenate([[0], maps[:, 0]])
    else:
        family = np.zeros(1, dtype=np.intp)
    chosen = candidates[family, np.arange(n)]
    unwrapped = np.unwrap(chosen, period=360.0, axis=0)
    unwrapped[0] = raw[0]
    return np.asarray(unwrapped)


def _bare(orientation: KeyedOrientation) -> KeyedOrientation:
    """The same keys and interpolation without the bank (the keys' own rotation)."""
    return KeyedOrientation(orientation.frames, orientation.quaternions, orientation.method)


def euler_curves(
    orientation: KeyedOrientation, order: str = "xyz", samples: int = CURVE_SAMPLES
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(frames (M,), angles (M, 3), key_angles (k, 3)): the keyed rotation as three continuous
    Euler curves in degrees, sampled ``samples`` times per key segment (fewer when that would
    pass 20,000 samples; at least 2) with the keys among the samples, so ``key_angles`` are the
    curves' values at the key frames. The bank is not included (it has its own channel)."""
    if not isinstance(orientation, KeyedOrientation):
        raise ValueError(f"orientation: expected a KeyedOrientation, got {orientation!r}")
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise ValueError(f"samples: expected a whole number ≥ 1, got {samples!r}")
    keys = np.asarray(orientation.frames, dtype=np.float64)
    k = keys.shape[0]
    per = max(2, min(samples, _MAX_SAMPLES // max(k - 1, 1))) if k > 1 else 1
    if k == 1:
        frames = keys.copy()
    else:
        u = np.arange(per) / per
        inner = keys[:-1, None] + np.diff(keys)[:, None] * u[None, :]
        frames = np.concatenate([inner.ravel(), keys[-1:]])
    q = np.asarray(_bare(orientation).orientations(frames))
    angles = continuous_euler(quaternions_to_euler(q, order), order)
    at_keys = np.arange(k) * per if k > 1 else np.zeros(1, dtype=np.intp)
    return frames, angles, angles[at_keys].copy()


def with_key_angles(
    orientation: KeyedOrientation,
    index: int,
    angles: ArrayLike,
    order: str = "xyz",
    frame: float | None = None,
) -> KeyedOrientation:
    """A copy of the keyed orientation whose key ``index`` is the rotation of these Euler angles
    (degrees x, y, z, in order) and, if given, moved to ``frame`` (it must stay strictly between
    its neighbours); method and bank kept."""
    if not isinstance(orientation, KeyedOrientation):
        raise ValueError(f"orientation: expected a KeyedOrientation, got {orientation!r}")
    k = orientation.frames.shape[0]
    i = validate.index(index, k, "index")
    triple = _angles(angles, "angles")
    if triple.shape != (3,):
        raise ValueError(f"angles: expected 3 angles (x, y, z degrees), got shape {triple.shape}")
    quaternions = np.array(orientation.quaternions)
    new = euler_to_quaternions(triple, order)
    # Keep the key's hemisphere so the stored value changes as little as the rotation does.
    quaternions[i] = -new if float(np.dot(new, quaternions[i])) < 0.0 else new
    frames = np.array(orientation.frames)
    if frame is not None:
        f = validate.finite(frame, "frame")
        low = frames[i - 1] if i > 0 else -np.inf
        high = frames[i + 1] if i + 1 < k else np.inf
        if not low < f < high:
            raise ValueError(
                f"frame: key {i} must stay between its neighbours ({low:g}, {high:g}), got {f:g}"
            )
        frames[i] = f
    return KeyedOrientation(frames, quaternions, orientation.method, orientation.bank)


def with_key_inserted(orientation: KeyedOrientation, frame: float) -> tuple[KeyedOrientation, int]:
    """(a copy with a key at ``frame`` holding the rotation that plays there, bank left out;
    the new key's index). With slerp nothing else changes (a slerp arc split is the same arc);
    squad passes through the same rotation there but reshapes the neighbouring segments. A
    frame within KEY_MERGE of a key changes nothing (that key's index is returned)."""
    if not isinstance(orientation, KeyedOrientation):
        raise ValueError(f"orientation: expected a KeyedOrientation, got {orientation!r}")
    f = validate.finite(frame, "frame")
    frames = np.asarray(orientation.frames)
    near = np.flatnonzero(np.abs(frames - f) <= KEY_MERGE)
    if near.size:
        return orientation, int(near[0])
    at = int(np.searchsorted(frames, f))
    q = np.asarray(_bare(orientation).orientations(np.array([f])))[0]
    keys = np.insert(np.asarray(orientation.quaternions), at, q, axis=0)
    edited = KeyedOrientation(np.insert(frames, at, f), keys, orientation.method, orientation.bank)
    return edited, at


def without_key(orientation: KeyedOrientation, index: int) -> OrientationMode:
    """A copy without key ``index``; removing the only key leaves a fixed orientation at that
    key's rotation (bank kept), as Blender removes an emptied curve and keeps the pose."""
    if not isinstance(orientation, KeyedOrientation):
        raise ValueError(f"orientation: expected a KeyedOrientation, got {orientation!r}")
    k = orientation.frames.shape[0]
    i = validate.index(index, k, "index")
    if k == 1:
        return FixedOrientation(orientation.quaternions[0], orientation.bank)
    return KeyedOrientation(
        np.delete(np.asarray(orientation.frames), i),
        np.delete(np.asarray(orientation.quaternions), i, axis=0),
        orientation.method,
        orientation.bank,
    )
