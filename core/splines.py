"""Spatial path constructors: each turns points into a ``PiecewiseCubic`` via a basis matrix.

All use a uniform parameter: k points give k − 1 segments, segment i spanning u ∈ [i, i + 1], so
every path kind is evaluated, differentiated and measured by the same code. Bézier curves of any
degree live in ``core.bezier`` and are re-exported here.
"""

from __future__ import annotations

import math
import numbers

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from numpy.typing import ArrayLike

from core.bezier import Bezier
from core.cubic import BEZIER, CATMULL_ROM, HERMITE, PiecewiseCubic
from core.curve import FloatArray, as_points

__all__ = [
    "Bezier",
    "bezier_chain",
    "catmull_rom",
    "hermite",
    "linear",
    "natural_cubic",
]

_COINCIDENT = 1e-12
"""Knot intervals below this fraction of the longest one are clamped to it (coincident points)."""


def linear(points: ArrayLike) -> PiecewiseCubic:
    """Straight segments between consecutive points (a = b = 0): a polyline, C0 only."""
    p = as_points(points)
    coefficients = np.zeros((p.shape[0] - 1, 4, p.shape[1]))
    coefficients[:, 2] = p[1:] - p[:-1]
    coefficients[:, 3] = p[:-1]
    return PiecewiseCubic(coefficients)


def hermite(points: ArrayLike, tangents: ArrayLike) -> PiecewiseCubic:
    """Hermite segments through points with the given tangents (derivatives with respect to u).

    Tangents have the points' shape (k, dim); the curve is C1 at every joint.
    """
    p = as_points(points)
    d = as_points(tangents, name="tangents")
    if d.shape != p.shape:
        raise ValueError(f"tangents: expected the points' shape {p.shape}, got {d.shape}")
    return _hermite(p, d)


def natural_cubic(points: ArrayLike) -> PiecewiseCubic:
    """The interpolating C2 cubic spline with zero second derivative at both ends (uniform u).

    The tangents solve the tridiagonal system D[i-1] + 4 D[i] + D[i+1] = 3 (P[i+1] − P[i-1]) with
    the natural ends 2 D[0] + D[1] = 3 (P[1] − P[0]) (and mirrored), by the Thomas algorithm in
    O(k): one pass down and one up, each a loop over the points with every step vectorised over
    the dimensions. Two points give a straight line.
    """
    p = as_points(points)
    return _hermite(p, _natural_tangents(p))


def catmull_rom(points: ArrayLike, alpha: float = 0.0) -> PiecewiseCubic:
    """Interpolating Catmull-Rom spline; alpha 0 uniform, 0.5 centripetal, 1 chordal.

    Ends: phantom points reflect the neighbour, P[-1] = 2 P[0] − P[1] and P[k] = 2 P[k-1] − P[k-2],
    so the end tangents are P[1] − P[0] and P[k-1] − P[k-2] (with respect to u, for every alpha),
    and two points give a straight line.

    alpha 0: the seed's basis on the padded points; interior tangents ½ (P[i+1] − P[i-1]); C1.
    alpha > 0: Barry–Goldman knots t[i+1] = t[i] + |P[i+1] − P[i]|^alpha; the tangent at P[i] in
    knot time is the non-uniform Catmull-Rom one, and segment i is reparameterised to unit u by
    scaling its end tangents by its knot interval. The shape is that of the knot-time spline, so
    joints are G1 (same tangent direction, speed ratio of the knot intervals) rather than C1 in u.
    Coincident consecutive points: their zero knot interval is clamped to 1e-12 × the longest
    interval, which makes that segment a stationary point and the curve stop there (tangent ~0);
    if all points coincide the curve is that point.
    """
    p = as_points(points)
    if (
        isinstance(alpha, bool)
        or not isinstance(alpha, numbers.Real)
        or not math.isfinite(alpha)
        or not 0.0 <= alpha <= 1.0
    ):
        raise ValueError(f"alpha: expected a number in [0, 1], got {alpha!r}")
    padded = np.vstack([2.0 * p[0] - p[1], p, 2.0 * p[-1] - p[-2]])
    if alpha == 0.0:
        geometry = sliding_window_view(padded, 4, axis=0).transpose(0, 2, 1)
        return PiecewiseCubic.from_geometry(CATMULL_ROM, geometry)
    intervals = np.linalg.norm(np.diff(padded, axis=0), axis=1) ** float(alpha)
    longest = float(intervals.max())
    if longest > 0.0:
        intervals = np.maximum(intervals, _COINCIDENT * longest)
    else:
        intervals = np.ones_like(intervals)
    before, after = intervals[:-1, np.newaxis], intervals[1:, np.newaxis]
    chords = np.diff(padded, axis=0)
    velocity_before, velocity_after = chords[:-1] / before, chords[1:] / after
    tangents = (after * velocity_before + before * velocity_after) / (before + after)
    # Segment i spans knot interval intervals[i + 1] (intervals[0] is the phantom's).
    scale = intervals[1:-1, np.newaxis]
    geometry = np.stack([p[:-1], p[1:], tangents[:-1] * scale, tangents[1:] * scale], axis=1)
    return PiecewiseCubic.from_geometry(HERMITE, geometry)


def bezier_chain(control_points: ArrayLike) -> PiecewiseCubic:
    """Cubic Bézier segments from 3n + 1 control points; consecutive segments share end points.

    Segment i has control points [3i, 3i + 3]; it is C1 at a joint only where the handles allow.
    """
    p = as_points(control_points, name="control_points", min_count=4)
    if (p.shape[0] - 1) % 3:
        raise ValueError(
            f"control_points: expected 3n + 1 points (n ≥ 1 cubic segments), got {p.shape[0]}"
        )
    geometry = sliding_window_view(p, 4, axis=0)[::3].transpose(0, 2, 1)
    return PiecewiseCubic.from_geometry(BEZIER, geometry)


def _hermite(p: FloatArray, d: FloatArray) -> PiecewiseCubic:
    geometry = np.stack([p[:-1], p[1:], d[:-1], d[1:]], axis=1)
    return PiecewiseCubic.from_geometry(HERMITE, geometry)


def _natural_tangents(p: FloatArray) -> FloatArray:
    k = p.shape[0]
    rhs = np.empty_like(p)
    rhs[0] = 3.0 * (p[1] - p[0])
    rhs[1:-1] = 3.0 * (p[2:] - p[:-2])
    rhs[-1] = 3.0 * (p[-1] - p[-2])
    diagonal = [2.0] + [4.0] * (k - 2) + [2.0]
    # Unit off-diagonals: eliminate below the diagonal, then substitute upwards.
    for i in range(1, k):
        factor = 1.0 / diagonal[i - 1]
        diagonal[i] -= factor
        rhs[i] -= factor * rhs[i - 1]
    rhs[-1] /= diagonal[-1]
    for i in range(k - 2, -1, -1):
        rhs[i] -= rhs[i + 1]
        rhs[i] /= diagonal[i]
    return rhs
