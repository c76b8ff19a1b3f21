"""Pure numpy helpers of the path view: projections, control geometry, ticks, speed colours.

Kept free of Qt so the geometry the path view draws can be checked on its own. A projection is a
pair of axis indices (horizontal, vertical) into (x, y, z); 2-D paths are padded with z = 0.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from core.bezier import Bezier
from core.cubic import PiecewiseCubic
from core.curve import FloatArray
from core.paths import SplinePath
from core.scene_io import timing_to_dict
from core.timing import PairTiming, PathMotion, TrackTiming

PROJECTIONS: dict[str, tuple[int, int]] = {"top": (0, 2), "front": (0, 1), "side": (2, 1)}
"""View name → (horizontal axis, vertical axis): top x/z, front x/y, side z/y."""
AXIS_NAMES = ("x", "y", "z")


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


def _array_key(array: Any) -> tuple[Any, ...] | None:
    if array is None:
        return None
    values = np.asarray(array)
    return (values.shape, values.dtype.str, values.tobytes())


def path_key(path: Any) -> tuple[Any, ...]:
    """A value equal for two paths that draw the same (kind, points, tangents, coefficients)."""
    parts: list[Any] = [type(path).__name__]
    if isinstance(path, SplinePath):
        parts += [path.kind, path.alpha, _array_key(path.points), _array_key(path.tangents)]
    if isinstance(path, PiecewiseCubic):
        parts.append(_array_key(path.coefficients))
    elif isinstance(path, Bezier):
        parts.append(_array_key(path.control_points))
    else:
        parts.append(object())  # an unknown kind: equal to no other key
    return tuple(parts)


def timing_key(timing: Any) -> tuple[Any, ...]:
    """A value equal for two timings that give the same s(frame) (pairs: on the same path)."""
    try:
        # A track's own columns: the file form would convert every key again (~20× slower).
        track = isinstance(timing, TrackTiming)
        data = timing.track.to_columns() if track else timing_to_dict(timing)
    except (AttributeError, TypeError, ValueError):
        return (object(),)
    on = path_key(timing.path) if isinstance(timing, PairTiming) else None
    return (type(timing).__name__, data, on)


def sample_count(path: Any) -> int:
    """Dense samples for drawing a path: ~100 per segment, 400 … 4000."""
    segments = int(getattr(path, "segment_count", 8))
    return int(np.clip(100 * segments, 400, 4000))


def curve_samples(path: Any) -> tuple[FloatArray, FloatArray]:
    """(u (N,), points (N, 3)) densely along the whole path."""
    u0, u1 = (float(v) for v in path.domain)
    u = np.linspace(u0, u1, sample_count(path))
    return u, padded(path.evaluate(u))


def unit_directions(vectors: FloatArray) -> FloatArray:
    """Rows normalised to unit length; zero rows take the nearest non-zero row's direction."""
    norm = np.hypot(vectors[:, 0], vectors[:, 1])
    good = norm > 1e-12 * max(float(norm.max(initial=0.0)), 1e-300)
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


def nearest_sample(samples: FloatArray, point: FloatArray) -> tuple[int, float]:
    """(index of the sample nearest a 2-D point, its distance)."""
    delta = samples - point[np.newaxis, :]
    distance = np.hypot(delta[:, 0], delta[:, 1])
    index = int(np.argmin(distance))
    return index, float(distance[index])
