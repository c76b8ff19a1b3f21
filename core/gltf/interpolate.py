"""glTF 2.0 animation samplers evaluated as the specification defines them, vectorised.

``LINEAR`` interpolates linearly (rotations: slerp, the short way), ``STEP`` holds a key until the
next one, ``CUBICSPLINE`` is the Hermite spline with in- and out-tangents per key, scaled by the
segment's duration (spec Appendix C); a rotation's cubic result is normalised. Before the first
key and after the last the end values hold. The exporter measures its samplers with these
functions and the reader evaluates files with them.
"""

from __future__ import annotations

import numpy as np

from core.curve import FloatArray
from core.quaternion import slerp_rows

__all__ = ["INTERPOLATIONS", "align_hemisphere", "angle_degrees", "evaluate_sampler"]

INTERPOLATIONS = ("LINEAR", "STEP", "CUBICSPLINE")
"""glTF's sampler interpolations."""


def align_hemisphere(q: FloatArray) -> FloatArray:
    """Quaternion rows (N, 4) with each negated where needed so that neighbours' dots are ≥ 0
    (the same rotations, a continuous path)."""
    if q.shape[0] < 2:
        return q.copy()
    flips = np.einsum("ij,ij->i", q[1:], q[:-1]) < 0.0
    sign = np.concatenate([[1.0], np.where(np.cumsum(flips) % 2 == 1, -1.0, 1.0)])
    return q * sign[:, None]


def angle_degrees(a: FloatArray, b: FloatArray) -> FloatArray:
    """The angle in degrees between the rotations of unit quaternion rows a and b (N, 4)."""
    sign = np.where(np.einsum("ij,ij->i", a, b) < 0.0, -1.0, 1.0)[:, None]
    d = np.linalg.norm(a - sign * b, axis=1)
    s = np.linalg.norm(a + sign * b, axis=1)
    return np.degrees(4.0 * np.arctan2(d, s))


def evaluate_sampler(
    interpolation: str,
    rotation: bool,
    times: FloatArray,
    values: FloatArray,
    at: FloatArray,
    in_tangents: FloatArray | None = None,
    out_tangents: FloatArray | None = None,
) -> FloatArray:
    """The sampler's values (M, d) at times ``at`` (M,): key ``times`` (k,) strictly increasing,
    ``values`` (k, d); CUBICSPLINE needs ``in_tangents`` and ``out_tangents`` (k, d) in units per
    time unit. ``rotation``: the values are unit quaternions (any component order), slerped."""
    k = times.shape[0]
    if k == 1:
        return np.broadcast_to(values[0], (at.shape[0], values.shape[1])).copy()
    seg = np.clip(np.searchsorted(times, at, side="right") - 1, 0, k - 2)
    t0, t1 = times[seg], times[seg + 1]
    duration = t1 - t0
    s = np.clip((at - t0) / duration, 0.0, 1.0)
    if interpolation == "STEP":
        out = values[np.where(at >= t1, seg + 1, seg)].copy()
        return out
    if interpolation == "LINEAR":
        a, b = values[seg], values[seg + 1]
        if rotation:
            b = np.where((np.einsum("ij,ij->i", a, b) < 0.0)[:, None], -b, b)
            na = a / np.linalg.norm(a, axis=1)[:, None]
            nb = b / np.linalg.norm(b, axis=1)[:, None]
            return slerp_rows(na, nb, s)
        return a + s[:, None] * (b - a)
    if interpolation != "CUBICSPLINE":
        raise ValueError(f"interpolation: expected one of {INTERPOLATIONS}, got {interpolation!r}")
    if in_tangents is None or out_tangents is None:
        raise ValueError("CUBICSPLINE: in_tangents and out_tangents are needed")
    s2 = s * s
    s3 = s2 * s
    h00 = 2.0 * s3 - 3.0 * s2 + 1.0
    h10 = s3 - 2.0 * s2 + s
    h01 = -2.0 * s3 + 3.0 * s2
    h11 = s3 - s2
    d = duration[:, None]
    out = (
        h00[:, None] * values[seg]
        + (h10[:, None] * d) * out_tangents[seg]
        + h01[:, None] * values[seg + 1]
        + (h11[:, None] * d) * in_tangents[seg + 1]
    )
    if rotation:
        out /= np.linalg.norm(out, axis=1)[:, None]
    return out
