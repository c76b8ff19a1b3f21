"""Continuity at the joints of a piecewise curve: the strongest of C2, C1, G1, C0 that holds.

Labels, strongest first: ``"C2"`` (C1 and equal second derivatives), ``"C1"`` (C0 and equal first
derivatives), ``"G1"`` (C0, first derivatives non-zero with the same direction but not C1),
``"C0"`` (positions meet) and ``"none"``. A C1 joint is never labelled G1.

Tolerance: two vectors a, b (positions, first or second derivatives at a joint) count as equal
when ``|a − b| ≤ rtol · max(|a|, |b|, scale) + atol + floor``. ``scale`` is the curve's size (the
diagonal of the bounding box of its Bézier control points, which contains the curve): it keeps
derivatives that are tiny compared with the curve from being judged on noise; derivatives are
per unit parameter, and every segment here spans one unit. ``floor`` = 256·ε·max(|P_left|,
|P_right|) is the rounding noise of coordinates of that size, so a curve that collapses to a
point or lies far from the origin is not judged on rounding either.
A first derivative is zero when ``|d| ≤ rtol · scale + atol + floor``. Two zero first derivatives
pass the C1 test (so C2 may follow); one zero and one non-zero fail C1, and G1 needs a direction
on both sides, so that joint is C0. G1 holds when the C1 test passes after the two first
derivatives are scaled to the same length (the longer one's), i.e. the unit tangents agree.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from core.bezier import Bezier
from core.cubic import PiecewiseCubic
from core.curve import FloatArray

__all__ = [
    "DEFAULT_ATOL",
    "DEFAULT_RTOL",
    "LABELS",
    "classify_joint",
    "classify_joints",
    "joint_continuity",
]

LABELS = ("C2", "C1", "G1", "C0", "none")
"""Every label, strongest first."""

DEFAULT_RTOL = 1e-9
"""Relative tolerance: far above float64 rounding of coordinates (~1e-16), far below any
difference an animator could see."""

DEFAULT_ATOL = 0.0
"""Absolute tolerance: zero, since ``scale`` and the rounding floor already bound it below."""

_ROUNDING = 256.0 * float(np.finfo(np.float64).eps)
"""Rounding noise of derivatives computed from coordinates, relative to the coordinates' size."""


def joint_continuity(
    curve: PiecewiseCubic | Bezier | Sequence[Bezier],
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
) -> list[str]:
    """Return one label per interior joint of a PiecewiseCubic or of a sequence of Béziers.

    A PiecewiseCubic with s segments gives s − 1 labels (joint i between segments i and i + 1);
    a sequence of m Bézier curves (any degrees, one dimension) gives m − 1 labels; one Bezier
    alone has no joints.
    """
    if isinstance(curve, Bezier):
        return []
    if isinstance(curve, PiecewiseCubic):
        left, right, scale = _cubic_joints(curve.coefficients)
    elif isinstance(curve, Sequence) and all(isinstance(item, Bezier) for item in curve):
        left, right, scale = _bezier_joints(curve)
    else:
        raise ValueError(
            f"curve: expected a PiecewiseCubic or a sequence of Bezier, got {type(curve).__name__}"
        )
    return classify_joints(left, right, scale=scale, rtol=rtol, atol=atol)


def classify_joint(
    left: ArrayLike,
    right: ArrayLike,
    *,
    scale: float = 0.0,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
) -> str:
    """Label one joint from the rows (P, P', P'') (3, dim) of the left and the right piece."""
    left_rows = np.asarray(left, dtype=np.float64)
    right_rows = np.asarray(right, dtype=np.float64)
    for name, rows in (("left", left_rows), ("right", right_rows)):
        if rows.ndim != 2 or rows.shape[0] != 3:
            raise ValueError(
                f"{name}: expected rows (P, P', P'') of shape (3, dim), got {rows.shape}"
            )
    return classify_joints(
        left_rows[np.newaxis], right_rows[np.newaxis], scale=scale, rtol=rtol, atol=atol
    )[0]


def classify_joints(
    left: ArrayLike,
    right: ArrayLike,
    *,
    scale: float = 0.0,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
) -> list[str]:
    """Label J joints at once from rows (P, P', P'') of shape (J, 3, dim) on each side."""
    a = np.asarray(left, dtype=np.float64)
    b = np.asarray(right, dtype=np.float64)
    if a.ndim != 3 or a.shape[1] != 3:
        raise ValueError(f"left: expected shape (joints, 3, dim), got {a.shape}")
    if b.shape != a.shape:
        raise ValueError(f"right: expected the shape of left {a.shape}, got {b.shape}")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise ValueError("left, right: expected finite numbers")
    scale = _tolerance(scale, "scale")
    rtol = _tolerance(rtol, "rtol")
    atol = _tolerance(atol, "atol")

    norm_a = np.linalg.norm(a, axis=-1)
    norm_b = np.linalg.norm(b, axis=-1)
    slack = atol + _ROUNDING * np.maximum(norm_a[:, :1], norm_b[:, :1])  # (J, 1)
    bound = np.maximum(np.maximum(norm_a, norm_b), scale)
    equal = np.linalg.norm(a - b, axis=-1) <= rtol * bound + slack
    c0 = equal[:, 0]
    c1 = c0 & equal[:, 1]
    c2 = c1 & equal[:, 2]

    length_a, length_b = norm_a[:, 1], norm_b[:, 1]
    slack = slack[:, 0]
    zero = rtol * scale + slack
    directed = (length_a > zero) & (length_b > zero)
    longest = np.maximum(length_a, length_b)
    unit_a = np.divide(
        a[:, 1], length_a[:, np.newaxis], out=np.zeros_like(a[:, 1]), where=directed[:, np.newaxis]
    )
    unit_b = np.divide(
        b[:, 1], length_b[:, np.newaxis], out=np.zeros_like(b[:, 1]), where=directed[:, np.newaxis]
    )
    gap = longest * np.linalg.norm(unit_a - unit_b, axis=-1)
    g1 = c0 & directed & (gap <= rtol * np.maximum(longest, scale) + slack)

    labels = np.select([c2, c1, g1, c0], list(LABELS[:4]), default=LABELS[4])
    return [str(label) for label in labels]


def _tolerance(value: float, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a finite number ≥ 0, got {value!r}") from None
    if not (np.isfinite(number) and number >= 0.0):
        raise ValueError(f"{name}: expected a finite number ≥ 0, got {value!r}")
    return number


def _cubic_joints(coefficients: FloatArray) -> tuple[FloatArray, FloatArray, float]:
    a, b, c, d = np.moveaxis(coefficients, 1, 0)
    # Left pieces at local u = 1, right pieces at local u = 0.
    left = np.stack([a + b + c + d, 3.0 * a + 2.0 * b + c, 6.0 * a + 2.0 * b], axis=1)[:-1]
    right = np.stack([d, c, 2.0 * b], axis=1)[1:]
    control = np.concatenate([d, d + c / 3.0, d + (2.0 * c + b) / 3.0, a + b + c + d])
    return left, right, _size(control)


def _bezier_joints(curves: Sequence[Bezier]) -> tuple[FloatArray, FloatArray, float]:
    if len(curves) == 0:
        return np.zeros((0, 3, 1)), np.zeros((0, 3, 1)), 0.0
    dims = {curve.dim for curve in curves}
    if len(dims) > 1:
        raise ValueError(f"curve: expected Bézier curves of one dimension, got {sorted(dims)}")
    ends = np.array([_end_rows(curve.control_points[::-1], curve.degree) for curve in curves])
    starts = np.array([_end_rows(curve.control_points, curve.degree) for curve in curves])
    ends[:, 1] *= -1.0  # reversed control points give -P'(1); P'' keeps its sign
    control = np.concatenate([curve.control_points for curve in curves])
    return ends[:-1], starts[1:], _size(control)


def _end_rows(points: FloatArray, degree: int) -> FloatArray:
    """(P, P', P'') at u = 0 of a Bézier whose control points begin with ``points``."""
    rows = np.zeros((3, points.shape[1]), dtype=np.float64)
    rows[0] = points[0]
    rows[1] = degree * (points[1] - points[0])
    if degree >= 2:
        rows[2] = degree * (degree - 1) * (points[2] - 2.0 * points[1] + points[0])
    return rows


def _size(points: FloatArray) -> float:
    if points.shape[0] == 0:
        return 0.0
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
