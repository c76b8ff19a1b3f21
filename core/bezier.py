"""Bézier curves of any degree: de Casteljau evaluation, hodograph derivatives, split, elevation.

``Bezier`` is one curve ``P(u) = Σ p_k · BEZ_k,n(u)`` over u ∈ [0, 1] (the seed's form), evaluated
with a de Casteljau recursion vectorised over the samples: each of the n levels is one array
operation on all samples, and every step is a convex combination, the numerically stable choice
(the Bernstein sum with binomial weights loses accuracy for high degrees). Cubic paths of many
segments belong in ``core.cubic.PiecewiseCubic``; this module is for one curve of any degree and
for joining curves of different degrees.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from core.cubic import BEZIER, PiecewiseCubic
from core.curve import FloatArray, as_derivative_order, as_parameter, as_points

__all__ = ["Bezier", "join_c1"]

_BLOCK = 8192
"""Samples per evaluation block: bounds the (block, k, dim) de Casteljau temporaries."""


class Bezier:
    """One Bézier curve of degree ≥ 1 over u ∈ [0, 1], control points (k, dim), dim 2 or 3.

    Immutable. Outside [0, 1] ``evaluate`` extrapolates the polynomial (de Casteljau with u
    outside [0, 1] is exact in exact arithmetic, but no longer a convex combination).
    """

    __slots__ = ("_points",)

    def __init__(self, control_points: ArrayLike) -> None:
        points = np.array(as_points(control_points, "control_points"), dtype=np.float64)
        points.flags.writeable = False
        self._points = points

    @property
    def control_points(self) -> FloatArray:
        """The read-only control points p_0 … p_n: shape (degree + 1, dim)."""
        return self._points

    @property
    def degree(self) -> int:
        """Polynomial degree n: the number of control points minus one."""
        return int(self._points.shape[0]) - 1

    @property
    def dim(self) -> int:
        """Dimension of the points (2 or 3)."""
        return int(self._points.shape[1])

    @property
    def domain(self) -> tuple[float, float]:
        """Parameter range (0, 1)."""
        return (0.0, 1.0)

    def __copy__(self) -> Bezier:
        return self  # immutable (its arrays read-only): a copy (an undo snapshot) may share it

    def __deepcopy__(self, memo: dict[int, Any]) -> Bezier:
        return self

    def __repr__(self) -> str:
        return f"Bezier({self._points.tolist()!r})"

    def hodograph_points(self, n: int = 1) -> FloatArray:
        """Return the control points of the n-th derivative: n!·C(deg, n)·Δⁿp, (deg − n + 1, dim).

        For n > degree the derivative is zero: one zero point is returned.
        """
        order = as_derivative_order(n)
        degree = self.degree
        if order > degree:
            return np.zeros((1, self.dim), dtype=np.float64)
        factor = float(np.prod(np.arange(degree - order + 1, degree + 1, dtype=np.float64)))
        return factor * np.diff(self._points, n=order, axis=0)

    def evaluate(self, u: ArrayLike, n: int = 0) -> FloatArray:
        """Return the n-th derivative with respect to u: scalar u → (dim,), (N,) → (N, dim).

        Derivatives evaluate the hodograph (n·Δ control points, applied n times) by de Casteljau.
        """
        points = self.hodograph_points(n)
        values, scalar = as_parameter(u)
        out = _de_casteljau(points, values)
        return out[0] if scalar else out

    def derivative(self) -> Bezier:
        """Return the hodograph P'(u) as a Bezier of degree n − 1.

        A degree-1 curve has a constant derivative; it is returned as a degree-1 curve with two
        equal control points, since degree 0 is not a supported ``Bezier``.
        """
        points = self.hodograph_points(1)
        if points.shape[0] == 1:
            points = np.vstack([points, points])
        return Bezier(points)

    def split(self, u: float) -> tuple[Bezier, Bezier]:
        """Split at u ∈ [0, 1] by de Casteljau: (left over [0, u], right over [u, 1]), same degree.

        Each half is reparametrised to [0, 1]: left(s) = P(s·u), right(s) = P(u + s·(1 − u)).
        """
        t = _unit_number(u, "u")
        level = self._points
        left = [level[0]]
        right = [level[-1]]
        while level.shape[0] > 1:
            level = (1.0 - t) * level[:-1] + t * level[1:]
            left.append(level[0])
            right.append(level[-1])
        return Bezier(np.array(left)), Bezier(np.array(right[::-1]))

    def elevate(self) -> Bezier:
        """Return the identical curve as a Bezier of degree n + 1.

        q_i = (i/(n+1))·p_(i−1) + (1 − i/(n+1))·p_i for i = 0 … n + 1.
        """
        p = self._points
        count = p.shape[0]
        weights = (np.arange(1, count, dtype=np.float64) / count)[:, np.newaxis]
        inner = weights * p[:-1] + (1.0 - weights) * p[1:]
        return Bezier(np.vstack([p[:1], inner, p[-1:]]))

    def join_c1(self, next_curve: Bezier | ArrayLike) -> Bezier:
        """Return ``next_curve`` with its first two control points set so the join is C1.

        The seed's rule with the erratum of design.md §4 (n, n' are the degrees):
        p'_0 = p_n, p'_1 = p_n + (n/n')·(p_n − p_(n−1)). All other control points of
        ``next_curve`` are kept (a degree-1 next curve has none left, so it is fully determined).
        """
        following = _as_bezier(next_curve, "next_curve")
        if following.dim != self.dim:
            raise ValueError(
                f"next_curve: expected dimension {self.dim} like this curve, got {following.dim}"
            )
        p = self._points
        ratio = self.degree / following.degree
        points = np.array(following.control_points)
        points[0] = p[-1]
        points[1] = p[-1] + ratio * (p[-1] - p[-2])
        return Bezier(points)

    def to_piecewise_cubic(self) -> PiecewiseCubic:
        """Return this curve (degree ≤ 3) as a one-segment PiecewiseCubic (elevated, then M_Bez).

        The parameter is the same: PiecewiseCubic's segment 0 spans u ∈ [0, 1].
        """
        if self.degree > 3:
            raise ValueError(f"degree: expected at most 3 for a cubic, got {self.degree}")
        curve = self
        while curve.degree < 3:
            curve = curve.elevate()
        return PiecewiseCubic.from_geometry(BEZIER, curve.control_points[np.newaxis])


def join_c1(first: Bezier | ArrayLike, second: Bezier | ArrayLike) -> Bezier:
    """Return ``second`` with its first two control points moved so it joins ``first`` with C1.

    Same as ``Bezier(first).join_c1(second)``; ``first`` is unchanged.
    """
    return _as_bezier(first, "first").join_c1(_as_bezier(second, "second"))


def _as_bezier(curve: Bezier | ArrayLike, name: str) -> Bezier:
    if isinstance(curve, Bezier):
        return curve
    return Bezier(as_points(curve, name))


def _unit_number(u: Any, name: str) -> float:
    values, scalar = as_parameter(u, name)
    if not scalar:
        raise ValueError(f"{name}: expected a single number, got shape {values.shape}")
    t = float(values[0])
    if not 0.0 <= t <= 1.0:
        raise ValueError(f"{name}: expected a number in [0, 1], got {t}")
    return t


def _de_casteljau(points: FloatArray, u: FloatArray) -> FloatArray:
    """Evaluate the Bézier polynomial with control points (k, dim) at u (N,): (N, dim)."""
    count, dim = points.shape
    out = np.empty((u.shape[0], dim), dtype=np.float64)
    if count == 1:
        out[:] = points[0]
        return out
    for start in range(0, u.shape[0], _BLOCK):
        t = u[start : start + _BLOCK, np.newaxis, np.newaxis]
        s = 1.0 - t
        level = s * points[:-1] + t * points[1:]
        for _ in range(count - 2):
            level = s * level[:, :-1] + t * level[:, 1:]
        out[start : start + _BLOCK] = level[:, 0, :]
    return out
