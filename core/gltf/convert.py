"""The one place where Inbetweener's conventions and glTF 2.0's meet.

- Rotations: our quaternion q (w, x, y, z) turns vectors as ``q⁻¹ · v · q`` (``core.quaternion``);
  glTF stores (x, y, z, w) of the quaternion that turns them as ``q · v · q⁻¹``: the conjugate.
  Both are y-up and right-handed, so positions and axes need no change.
- Fronts: our objects and cameras look down their local −z (``core.orientation``), as a glTF
  camera does; a glTF asset (a mesh) faces +z. A node gets our transform unchanged, and a model
  written for it is held by a child node turned half a turn about y (``ASSET_TURN``), so the
  model's +z front points along our −z forward.
- Time: glTF time in seconds = frame / fps; reading, frame = time × fps (Blender's importer keys a
  frame at time × fps, so every key lands on its own frame number).
- Field of view: our vertical fov in degrees, glTF's ``yfov`` in radians.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from core.curve import FloatArray

__all__ = [
    "ASSET_TURN",
    "fov_from_yfov",
    "frames_from_times",
    "quaternions_from_gltf",
    "quaternions_to_gltf",
    "times_from_frames",
    "yfov_from_fov",
]

ASSET_TURN: tuple[float, float, float, float] = (0.0, 1.0, 0.0, 0.0)
"""glTF rotation (x, y, z, w) of the node holding a model: half a turn about y (+z front → −z)."""


def quaternions_to_gltf(q: ArrayLike) -> FloatArray:
    """Our (w, x, y, z) rotations (..., 4), q⁻¹·v·q, as glTF's (x, y, z, w), q·v·q⁻¹: conjugated
    and reordered."""
    a = np.asarray(q, dtype=np.float64)
    return np.concatenate([-a[..., 1:4], a[..., 0:1]], axis=-1)


def quaternions_from_gltf(q: ArrayLike) -> FloatArray:
    """glTF's (x, y, z, w) rotations (..., 4) as ours, (w, x, y, z) conjugated: the inverse of
    ``quaternions_to_gltf``."""
    a = np.asarray(q, dtype=np.float64)
    return np.concatenate([a[..., 3:4], -a[..., 0:3]], axis=-1)


def times_from_frames(frames: ArrayLike, fps: float) -> FloatArray:
    """glTF times in seconds of frames: frame / fps."""
    return np.asarray(frames, dtype=np.float64) / float(fps)


def frames_from_times(times: ArrayLike, fps: float) -> FloatArray:
    """Frames of glTF times in seconds: time × fps."""
    return np.asarray(times, dtype=np.float64) * float(fps)


def yfov_from_fov(fov: float) -> float:
    """glTF's yfov (radians) of our vertical field of view in degrees."""
    return math.radians(fov)


def fov_from_yfov(yfov: float) -> float:
    """Our vertical field of view in degrees of glTF's yfov (radians)."""
    return math.degrees(yfov)
