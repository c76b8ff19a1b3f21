"""The viewport's move and rotate gizmo: its handles on screen, hit-testing and drag math. Qt-free.

Drawn over the selected object at a fixed screen size (``SIZE`` pixels), along the world axes
(Blender's "Global" transform orientation) or the object's own axes at the current frame ("Local":
``local_axes`` of its world orientation; every function takes the gizmo's ``axes``, rows x, y, z,
the world axes when None): three axis arrows (drag along one axis), three plane handles (small
squares between two arrows: drag in that plane) and three rotation rings (turn about one axis).
Every handle works in the current projection: an axis drag takes the point of the axis nearest to
the pointer's ray, a plane drag the ray's hit on the plane through the object, a ring drag the
angle the pointer turned about the object's image (its sign from whether the axis faces the viewer,
so the object turns the way the pointer does). Ctrl snaps a move to the grid step per axis (along
the gizmo's axes) and a turn to ``ANGLE_SNAP``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from app.views.projection import View
from core.curve import FloatArray
from core.quaternion import Quaternion

__all__ = [
    "ANGLE_SNAP",
    "ARROWS",
    "HANDLES",
    "ORIENTATIONS",
    "PLANES",
    "RINGS",
    "SIZE",
    "UNKEYED_COLOR",
    "GizmoShape",
    "axis_of",
    "hit_handle",
    "local_axes",
    "pointer_ray",
    "ring_angle",
    "shape",
    "snap_angle",
    "snap_step",
    "translation",
]

UNKEYED_COLOR = "#ff8c1a"
"""Blender's colour of a changed, unkeyed animated value (inspector fields, viewport marker)."""
SIZE = 80.0
"""The arrows' length on screen, in pixels (rings have this radius)."""
PLANE_AT = (0.3, 0.5)
"""A plane handle spans this part of its two arrows (fractions of ``SIZE``)."""
PICK = 7.0
"""A press this close (pixels) to an arrow or a ring grabs it."""
ANGLE_SNAP = math.radians(15.0)
"""Ctrl snaps a turn to multiples of this angle."""
RING_SAMPLES = 64

ARROWS = ("x", "y", "z")
PLANES = ("xy", "yz", "xz")
RINGS = ("rx", "ry", "rz")
HANDLES = (*ARROWS, *PLANES, *RINGS)
ORIENTATIONS = ("global", "local")
"""The gizmo's transform orientations (Blender's): the world axes, or the object's own."""
_AXES = np.eye(3)
_ORTHONORMAL = 1e-9 + 1e-5 * _AXES  # allclose's tolerance of rows @ rows.T against _AXES
_RING_TURN = np.linspace(0.0, 2.0 * math.pi, RING_SAMPLES + 1)
_RING_COS = np.cos(_RING_TURN)[None, :, None]
_RING_SIN = np.sin(_RING_TURN)[None, :, None]
_RING_U = [("xyz".index(name[1]) + 1) % 3 for name in RINGS]  # a ring's plane: rows u, v
_RING_V = [("xyz".index(name[1]) + 2) % 3 for name in RINGS]


def local_axes(orientation: Quaternion) -> FloatArray:
    """The object's own x, y, z axes in the world (rows, (3, 3)) for a world orientation: the
    gizmo's axes in the "local" orientation."""
    return np.array([orientation.rotate(e) for e in _AXES], dtype=np.float64)


def _checked_axes(axes: ArrayLike | None) -> FloatArray:
    """The gizmo's axes (rows x, y, z; None: the world's), checked orthonormal."""
    if axes is None:
        return _AXES
    rows = np.asarray(axes, dtype=np.float64)
    # np.allclose(rows @ rows.T, _AXES, atol=1e-9) (its default rtol 1e-5), without its overhead
    if rows.shape != (3, 3) or not bool(np.all(np.abs(rows @ rows.T - _AXES) <= _ORTHONORMAL)):
        raise ValueError(f"axes: expected three orthonormal rows (3, 3), got {rows.tolist()!r}")
    return rows


def axis_of(handle: str, axes: ArrayLike | None = None) -> FloatArray:
    """The world direction of an arrow or a ring ("x", "rz", …), or the normal of a plane
    handle, along the gizmo's axes (None: the world axes)."""
    rows = _checked_axes(axes)
    if handle in ARROWS:
        return rows["xyz".index(handle)].copy()
    if handle in RINGS:
        return rows["xyz".index(handle[1])].copy()
    if handle in PLANES:
        missing = next(a for a in "xyz" if a not in handle)
        return rows["xyz".index(missing)].copy()
    raise ValueError(f"handle: expected one of {HANDLES}, got {handle!r}")


@dataclass(frozen=True)
class GizmoShape:
    """The gizmo on screen: pixel end points of the arrows, corners of the plane handles and
    ring polylines (NaN where behind the eye), by handle; ``length`` is ``SIZE`` in world units."""

    centre: FloatArray
    length: float
    arrows: dict[str, FloatArray]
    planes: dict[str, FloatArray]
    rings: dict[str, FloatArray]


def shape(
    view: View, pivot: ArrayLike, rings: bool = True, axes: ArrayLike | None = None
) -> GizmoShape | None:
    """The gizmo of an object at pivot (world) as seen in view, along axes (rows; None: the
    world's); None if pivot is behind the eye."""
    p = np.asarray(pivot, dtype=np.float64).reshape(3)
    rows = _checked_axes(axes)
    xy, depth = view.project(p[None, :])
    if not np.all(np.isfinite(xy)):
        return None
    length = SIZE * view.units_per_pixel(float(depth[0]))
    low, high = PLANE_AT
    points = [p + length * rows]  # the arrows' tips, then each plane handle's four corners
    for name in PLANES:
        a, b = (rows["xyz".index(c)] for c in name)
        points.append(p + length * np.array([low * a + low * b, high * a + low * b,
                                             high * a + high * b, low * a + high * b]))  # fmt: skip
    if rings:  # each ring's samples round its axis, in the plane of the other two
        circle = _RING_COS * rows[_RING_U][:, None, :] + _RING_SIN * rows[_RING_V][:, None, :]
        points.append((p + length * circle).reshape(-1, 3))
    pixels = view.project(np.concatenate(points))[0]  # one projection for them all
    arrows = {axis: np.stack([xy[0], pixels[i]]) for i, axis in enumerate(ARROWS)}
    planes = {name: pixels[3 + 4 * k : 7 + 4 * k] for k, name in enumerate(PLANES)}
    circles = {}
    if rings:
        samples = RING_SAMPLES + 1
        for k, name in enumerate(RINGS):
            circles[name] = pixels[15 + samples * k : 15 + samples * (k + 1)]
    return GizmoShape(xy[0], length, arrows, planes, circles)


def _segment_distance(pos: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distances (N,) from pos (2,) to segments a[i]–b[i] (N, 2) (a NaN segment: infinite)."""
    d = b - a
    length2 = np.einsum("ij,ij->i", d, d)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.clip(np.einsum("ij,ij->i", pos - a, d) / length2, 0.0, 1.0)
    t = np.where(length2 > 0.0, t, 0.0)
    out = np.hypot(*(a + t[:, None] * d - pos).T)
    return np.where(np.isfinite(out), out, np.inf)


def _inside(pos: FloatArray, polygon: FloatArray) -> bool:
    """Whether pos lies in a convex quad (its corners in order, either winding)."""
    if not np.all(np.isfinite(polygon)):
        return False
    edges = np.roll(polygon, -1, axis=0) - polygon
    rel = pos - polygon
    cross = edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0]
    return bool(np.all(cross >= 0.0) or np.all(cross <= 0.0))


def hit_handle(gizmo: GizmoShape, pos: ArrayLike) -> str | None:
    """The handle under the pointer (pixels): a plane handle, else the nearest arrow within
    ``PICK`` pixels, else the nearest ring within it (a ring's image crosses the arrows: they
    win), else None."""
    p = np.asarray(pos, dtype=np.float64).reshape(2)
    for name, corners in gizmo.planes.items():
        if _inside(p, corners):
            return name
    for kind in (gizmo.arrows, gizmo.rings):
        distances = {
            name: float(_segment_distance(p, line[:-1], line[1:]).min())
            for name, line in kind.items()
        }
        near = {name: d for name, d in distances.items() if d <= PICK}
        if near:
            return min(near, key=lambda name: near[name])
    return None


def pointer_ray(view: View, pos: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The eye and the unit direction of the ray through a pixel."""
    x, y = np.asarray(pos, dtype=np.float64).reshape(2)
    f = view.focal
    d = (
        view.right * (x - 0.5 * view.width) / f
        - view.up * (y - 0.5 * view.height) / f
        + view.forward
    )
    return view.eye.copy(), d / np.linalg.norm(d)


def _axis_parameter(view: View, pivot: FloatArray, axis: FloatArray, pos: ArrayLike) -> float:
    """t of the point pivot + t·axis nearest to the pointer's ray (NaN when they are parallel)."""
    o, d = pointer_ray(view, pos)
    w = pivot - o
    b = float(axis @ d)
    denom = 1.0 - b * b
    if denom < 1e-9:
        return math.nan
    return float((b * (d @ w) - axis @ w) / denom)


def _plane_hit(view: View, pivot: FloatArray, normal: FloatArray, pos: ArrayLike) -> FloatArray:
    """Where the pointer's ray meets the plane through pivot (NaN when edge-on or behind)."""
    o, d = pointer_ray(view, pos)
    dn = float(d @ normal)
    if abs(dn) < 1e-9:
        return np.full(3, math.nan)
    s = float((pivot - o) @ normal) / dn
    return o + s * d if s > 0.0 else np.full(3, math.nan)


def translation(
    view: View,
    pivot: ArrayLike,
    handle: str,
    press: ArrayLike,
    pos: ArrayLike,
    axes: ArrayLike | None = None,
) -> FloatArray:
    """The world move (3,) of an arrow or plane drag from the press to pos (pixels), along the
    gizmo's axes (None: the world's); zero where the projection cannot tell (an axis pointing
    at the eye, a plane seen edge-on)."""
    p = np.asarray(pivot, dtype=np.float64).reshape(3)
    if handle in ARROWS:
        axis = axis_of(handle, axes)
        t = _axis_parameter(view, p, axis, pos) - _axis_parameter(view, p, axis, press)
        return axis * t if math.isfinite(t) else np.zeros(3)
    if handle in PLANES:
        normal = axis_of(handle, axes)
        move = _plane_hit(view, p, normal, pos) - _plane_hit(view, p, normal, press)
        move -= normal * float(move @ normal) if np.all(np.isfinite(move)) else 0.0
        return move if np.all(np.isfinite(move)) else np.zeros(3)
    raise ValueError(f"handle: expected an arrow or a plane handle, got {handle!r}")


def ring_angle(
    view: View,
    pivot: ArrayLike,
    handle: str,
    press: ArrayLike,
    pos: ArrayLike,
    axes: ArrayLike | None = None,
) -> float:
    """The turn (radians, right-handed about the ring's axis, ``axis_of(handle, axes)``) of a
    ring drag from the press to pos: the angle the pointer went round the object's image,
    counter-clockwise on screen being positive when the axis faces the viewer."""
    axis = axis_of(handle, axes) if handle in RINGS else None
    if axis is None:
        raise ValueError(f"handle: expected a ring, got {handle!r}")
    p = np.asarray(pivot, dtype=np.float64).reshape(3)
    centre = view.project(p[None, :])[0][0]
    a = np.asarray(press, dtype=np.float64) - centre
    b = np.asarray(pos, dtype=np.float64) - centre
    # Screen y points down: counter-clockwise on screen is clockwise in (x, y) pixels.
    turned = -math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])
    facing = float(axis @ (view.eye - p)) >= 0.0
    return turned if facing else -turned


def snap_step(move: ArrayLike, step: float, axes: ArrayLike | None = None) -> FloatArray:
    """A move with each component along the gizmo's axes (None: the world's) rounded to a
    multiple of step (the grid's)."""
    if not step > 0.0:
        raise ValueError(f"step: expected a positive grid step, got {step!r}")
    rows = _checked_axes(axes)
    along = rows @ np.asarray(move, dtype=np.float64).reshape(3)
    return rows.T @ (np.round(along / step) * step)


def snap_angle(angle: float, step: float = ANGLE_SNAP) -> float:
    """An angle rounded to a multiple of step."""
    return round(angle / step) * step
