"""Pure numpy geometry of the path view: projections, samples, control layout, ticks, speed bins.

Kept free of Qt so what the path view draws can be checked on its own. A projection is a pair of
axis indices (horizontal, vertical) into (x, y, z); 2-D paths are padded with z = 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from core.curve import FloatArray
from core.paths import HANDLE, ControlPoints, hermite_handles
from core.timing import PathMotion

__all__ = [
    "AXIS_NAMES",
    "PROJECTIONS",
    "PROJECTION_LABELS",
    "SPEED_BINS",
    "TICK_SIZE",
    "ControlLayout",
    "control_layout",
    "curve_samples",
    "equal_ticks",
    "frame_ticks",
    "nearest_edge",
    "nearest_sample",
    "padded",
    "project",
    "sample_count",
    "speed_along_path",
    "speed_bins",
    "tick_centres",
    "tick_segments",
    "unit_directions",
]

PROJECTIONS: dict[str, tuple[int, int]] = {"top": (0, 2), "front": (0, 1), "side": (2, 1)}
"""View name → (horizontal axis, vertical axis): top x/z, front x/y, side z/y."""
PROJECTION_LABELS = {"top": "Top  x/z", "front": "Front  x/y", "side": "Side  z/y"}
"""View name → how the projection selector names it."""
AXIS_NAMES = ("x", "y", "z")
SPEED_BINS = 16
"""Colour steps of the speed-coloured path."""
TICK_SIZE = 0.012
"""Half-length of a frame tick as a fraction of the path's extent (every 10th frame: twice)."""


def padded(points: Any) -> FloatArray:
    """(N, 2) or (N, 3) points as (N, 3), z = 0 for 2-D ones (3-D input: possibly a view)."""
    array = np.asarray(points, dtype=np.float64)
    array = array.reshape(-1, array.shape[-1])
    if array.shape[1] == 2:
        return np.concatenate([array, np.zeros((array.shape[0], 1))], axis=1)
    return array


def project(points: Any, projection: tuple[int, int]) -> FloatArray:
    """(N, dim) model points → (N, 2) view coordinates of the projection."""
    return padded(points)[:, list(projection)]


def sample_count(path: Any) -> int:
    """Dense samples for drawing a path: ~100 per segment, 400 … 4000."""
    segments = int(getattr(path, "segment_count", 8))
    return int(np.clip(100 * segments, 400, 4000))


def curve_samples(path: Any) -> tuple[FloatArray, FloatArray]:
    """(u (N,), points (N, 3)) densely along the whole path."""
    u0, u1 = (float(v) for v in path.domain)
    u = np.linspace(u0, u1, sample_count(path))
    return u, padded(path.evaluate(u))


@dataclass(frozen=True)
class ControlLayout:
    """Where the control points and Hermite handles of a path are drawn in a projection."""

    points: FloatArray  # (k, 2)
    handles: NDArray[np.bool_]  # (k,): a Bézier handle (drawn as a diamond), not a point
    polygon: FloatArray  # (k, 2) or (0, 2): the control polygon of Bézier kinds
    tangent_ends: FloatArray  # (2k, 2) incoming then outgoing handle ends, or (0, 2)
    tangent_lines: FloatArray  # (4k, 2) pairs point → handle end, or (0, 2)


def control_layout(geometry: ControlPoints, projection: tuple[int, int]) -> ControlLayout:
    """The control points, the Bézier polygon and the Hermite handles in the projection."""
    points = project(geometry.points, projection)
    count = points.shape[0]
    handles = np.array([role == HANDLE for role in geometry.roles], dtype=bool).reshape(count)
    polygon = points if geometry.polygon else np.zeros((0, 2))
    if geometry.tangents is None:
        return ControlLayout(points, handles, polygon, np.zeros((0, 2)), np.zeros((0, 2)))
    into, out = hermite_handles(padded(geometry.points), padded(geometry.tangents))
    ends = np.concatenate([project(into, projection), project(out, projection)])
    lines = np.empty((4 * count, 2))
    lines[0::4], lines[1::4] = points, ends[:count]
    lines[2::4], lines[3::4] = points, ends[count:]
    return ControlLayout(points, handles, polygon, ends, lines)


def unit_directions(vectors: FloatArray) -> FloatArray:
    """Rows normalised to unit length; zero rows take the nearest non-zero row's direction."""
    norm = np.hypot(vectors[:, 0], vectors[:, 1])
    good = norm > 1e-12 * max(float(norm.max(initial=0.0)), 1e-300)
    if good.all():  # the usual case: every row divided as below, without gathering them
        return vectors / norm[:, np.newaxis]
    out = np.zeros_like(vectors)
    if not good.any():
        out[:, 0] = 1.0
        return out
    out[good] = vectors[good] / norm[good, np.newaxis]
    if not good.all():
        index = np.flatnonzero(good)
        nearest = index[np.clip(np.searchsorted(index, np.arange(len(vectors))), 0, index.size - 1)]
        out[~good] = out[nearest[~good]]
    return out


def tick_segments(
    centres: FloatArray,
    directions: FloatArray,
    half_length: float | FloatArray,
    one_sided: bool = False,
) -> FloatArray:
    """(2N, 2) end points of ticks across the path: pairs centre ± half_length · normal.

    one_sided: from the centre to centre + half_length · normal only (a negative length: the
    other side), so two sets of ticks can be compared across the path.
    """
    normal = np.column_stack([-directions[:, 1], directions[:, 0]])
    offset = normal * np.asarray(half_length, dtype=np.float64).reshape(-1, 1)
    out = np.empty((2 * len(centres), 2))
    out[0::2] = centres if one_sided else centres - offset
    out[1::2] = centres + offset
    return out


def _extent(xy: FloatArray) -> float:
    if len(xy) == 0:
        return 1e-9
    return float(max(np.ptp(xy[:, 0]), np.ptp(xy[:, 1]), 1e-9))


def frame_ticks(
    motion: PathMotion,
    frames: FloatArray,
    projection: tuple[int, int],
    extent_of: FloatArray,
    one_sided: bool = False,
) -> FloatArray:
    """(2F, 2) ticks across the path where the object is at each frame (their spacing is the
    speed), sized by the extent of ``extent_of`` (the drawn samples); every 10th frame twice as
    long. one_sided: on one side only (the other is for ``equal_ticks``)."""
    u = np.asarray(motion.u_at(frames), dtype=np.float64)
    centres = project(motion.position(frames), projection)  # remembered: the viewport's too
    directions = unit_directions(project(motion.path.evaluate(u, 1), projection))
    # (tick_centres gives the same centres on their own: where a tick is grabbed)
    half = np.where(np.round(frames) % 10 == 0, 2.0, 1.0) * TICK_SIZE * _extent(extent_of)
    return tick_segments(centres, directions, half, one_sided=one_sided)


def tick_centres(motion: PathMotion, frames: FloatArray, projection: tuple[int, int]) -> FloatArray:
    """(F, 2) where the object is on its path at each frame, projected: the frame ticks'
    centres (what a tick drag grabs)."""
    return project(motion.position(frames), projection)


def equal_ticks(
    motion: PathMotion, projection: tuple[int, int], extent_of: FloatArray
) -> FloatArray:
    """Ticks at equal arc length, one per frame of the timing, on the other side from the frame
    ticks: where the object would be at constant speed."""
    start, end = motion.frame_range
    count = max(int(np.floor(end - start)) + 1, 2)
    even = motion.table.u_at_equal_lengths(count)
    at = project(motion.path.evaluate(even), projection)
    normals = unit_directions(project(motion.path.evaluate(even, 1), projection))
    size = np.full(count, -TICK_SIZE * _extent(extent_of))
    size[::10] *= 2.0
    return tick_segments(at, normals, size, one_sided=True)


def speed_along_path(motion: PathMotion, u: FloatArray) -> FloatArray:
    """Speed (units per frame) at which the object passes each path parameter u.

    Each u is mapped to the frame at which the travelled distance reaches G(u) (the first such
    frame, from a dense sampling of the timing), then the timing gives the speed there.
    """
    start, end = motion.frame_range
    if not end > start:
        return np.zeros_like(u)
    count = int(np.clip(8 * (end - start), 64, 8000)) + 1
    frames = np.linspace(start, end, count)
    travelled = np.maximum.accumulate(np.asarray(motion.distance(frames), dtype=np.float64))
    lengths = np.asarray(motion.table.length_at(u), dtype=np.float64)
    at = np.interp(lengths, travelled, frames)
    return np.abs(np.asarray(motion.speed(at), dtype=np.float64))


def speed_bins(speed: FloatArray, bins: int = SPEED_BINS) -> tuple[NDArray[np.intp], float]:
    """(colour bin of each segment between samples (N − 1,), the top speed): segment speeds (the
    mean of their ends) scaled to the fastest, in ``bins`` equal steps."""
    segment = 0.5 * (speed[:-1] + speed[1:])
    top = float(segment.max(initial=0.0))
    scaled = segment / top if top > 0.0 else np.zeros_like(segment)
    return np.clip((scaled * bins).astype(np.intp), 0, bins - 1), top


def nearest_sample(samples: FloatArray, point: FloatArray) -> tuple[int, float]:
    """(index of the sample nearest a 2-D point, its distance)."""
    delta = samples - point[np.newaxis, :]
    distance = np.hypot(delta[:, 0], delta[:, 1])
    index = int(np.argmin(distance))
    return index, float(distance[index])


def nearest_edge(polygon: FloatArray, at: FloatArray) -> int:
    """Index j of the polygon edge (j, j + 1) nearest a 2-D point (a Bézier's insertion)."""
    a, b = polygon[:-1], polygon[1:]
    ab = b - a
    length2 = np.einsum("ij,ij->i", ab, ab)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(length2 > 0.0, np.einsum("ij,ij->i", at - a, ab) / length2, 0.0)
    closest = a + np.clip(t, 0.0, 1.0)[:, np.newaxis] * ab
    return int(np.argmin(np.hypot(*(closest - at).T)))
