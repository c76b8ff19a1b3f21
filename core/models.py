"""The shapes an object is drawn as (``core.scene.MODELS``), as triangles in the object's own
axes at unit size: the viewport's and every render's drawing (``app.views.scene_painter``) and
the glTF export's meshes. Pure numpy.

The dart's nose points along the local forward (−z), its wings along ±x and its fin up (+y);
the box (side 1.2) and the sphere (radius 0.7, 6 rings of 12) are closed, each triangle wound so
that (b − a) × (c − a) points outwards; "axes", "none" and "shape" (the outline is drawn from
the object's key shapes) have no triangles.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from core.curve import FloatArray

__all__ = ["CLOSED_MODELS", "DART", "MODEL_TRIANGLES"]

DART = np.array(
    [
        [[0.0, 0.0, -1.0], [-0.8, 0.0, 0.7], [0.0, 0.0, 0.35]],  # left wing
        [[0.0, 0.0, -1.0], [0.0, 0.0, 0.35], [0.8, 0.0, 0.7]],  # right wing
        [[0.0, 0.0, -0.1], [0.0, 0.0, 0.7], [0.0, 0.5, 0.7]],  # fin, on the local up side
    ]
)
"""The default model: a dart (3 triangles)."""


def _outward(triangles: FloatArray) -> FloatArray:
    """The non-degenerate triangles (T, 3, 3) of a convex mesh about the origin, each wound so
    that (b − a) × (c − a) points outwards (the side a face is seen from)."""
    normal = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    kept = np.linalg.norm(normal, axis=1) > 1e-12
    triangles, normal = triangles[kept], normal[kept]
    inward = np.einsum("tj,tj->t", normal, triangles.mean(axis=1)) < 0.0
    triangles[inward] = triangles[inward][:, ::-1]
    return triangles


def _box() -> FloatArray:
    """A cube of side 1.2 about the origin: 12 triangles."""
    corners = 0.6 * np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    quads = np.array(
        [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    )
    halves = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    return _outward(corners[halves].astype(np.float64))


def _sphere(rings: int = 6, segments: int = 12) -> FloatArray:
    """A UV sphere of radius 0.7 about the origin (the pole rings as fans)."""
    theta = np.linspace(0.0, math.pi, rings + 1)[:, None]
    phi = np.linspace(0.0, 2.0 * math.pi, segments + 1)[None, :]
    x, z = np.sin(theta) * np.cos(phi), -np.sin(theta) * np.sin(phi)
    grid = 0.7 * np.stack([x, np.cos(theta) * np.ones_like(phi), z], axis=-1)
    a, b, c, d = grid[:-1, :-1], grid[:-1, 1:], grid[1:, :-1], grid[1:, 1:]
    quads = np.concatenate([np.stack([a, c, d], axis=2), np.stack([a, d, b], axis=2)])
    return _outward(quads.reshape(-1, 3, 3))


_NONE = np.empty((0, 3, 3))
MODEL_TRIANGLES: Mapping[str, FloatArray] = MappingProxyType(
    {
        "dart": DART,
        "box": _box(),
        "sphere": _sphere(),
        "axes": _NONE,
        "none": _NONE,
        "shape": _NONE,
    }
)
"""Each model's triangles (T, 3, 3) at unit size (a model not here has none)."""
for _triangles in MODEL_TRIANGLES.values():
    _triangles.flags.writeable = False
CLOSED_MODELS = frozenset({"box", "sphere"})
"""The models that are closed surfaces: a face is seen from outside only."""
