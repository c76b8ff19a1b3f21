"""Cubic basis matrices and ``PiecewiseCubic``: per-segment coefficients, fast Horner evaluation.

Every spatial path kind is ``P(u) = U · M · G`` (the seed's form): ``U = [u³, u², u, 1]``, ``M`` a
basis matrix below and ``G`` four geometry rows per segment. ``coefficients_from_geometry`` turns
geometry into coefficient rows a, b, c, d, and ``PiecewiseCubic`` evaluates them on the global
parameter u ∈ [0, segments], segment i spanning [i, i + 1].
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.curve import FloatArray, as_derivative_order, as_parameter

__all__ = [
    "BEZIER",
    "CATMULL_ROM",
    "HERMITE",
    "PiecewiseCubic",
    "coefficients_from_geometry",
]


def _constant(rows: list[list[float]], scale: float = 1.0) -> FloatArray:
    matrix = scale * np.array(rows, dtype=np.float64)
    matrix.flags.writeable = False
    return matrix


HERMITE = _constant([[2, -2, 1, 1], [-3, 3, -2, -1], [0, 0, 1, 0], [1, 0, 0, 0]])
"""M_H on geometry [p_k, p_k+1, Dp_k, Dp_k+1] (end points and their u-derivatives)."""

CATMULL_ROM = _constant([[-1, 3, -3, 1], [2, -5, 4, -1], [-1, 0, 1, 0], [0, 2, 0, 0]], 0.5)
"""Uniform Catmull-Rom basis on geometry [p_k-1, p_k, p_k+1, p_k+2]."""

BEZIER = _constant([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 0, 0], [1, 0, 0, 0]])
"""M_Bez on the four control points [p0, p1, p2, p3] of a cubic Bézier segment."""

_BLOCK = 8192
"""Samples per evaluation block: small enough that the temporaries stay in cache."""


def coefficients_from_geometry(basis: ArrayLike, geometry: ArrayLike) -> FloatArray:
    """Return the coefficient rows ``M · G`` (segments, 4, dim) of geometry (segments, 4, dim)."""
    matrix = np.asarray(basis, dtype=np.float64)
    if matrix.shape != (4, 4):
        raise ValueError(f"basis: expected shape (4, 4), got {matrix.shape}")
    rows = np.asarray(geometry, dtype=np.float64)
    if rows.ndim != 3 or rows.shape[1] != 4 or rows.shape[0] < 1 or rows.shape[2] < 1:
        raise ValueError(f"geometry: expected shape (segments ≥ 1, 4, dim ≥ 1), got {rows.shape}")
    return np.matmul(matrix, rows)


class PiecewiseCubic:
    """A chain of cubic segments ``a·u³ + b·u² + c·u + d`` over u ∈ [0, segments] (one per unit).

    Immutable. Outside the domain the end segments' polynomials are extrapolated (like scipy's
    ``PPoly``): u < 0 uses segment 0 at local u, u > segments the last segment at local u > 1.
    """

    __slots__ = ("_coefficients", "_columns")

    def __init__(self, coefficients: ArrayLike) -> None:
        array = np.array(coefficients, dtype=np.float64)  # always a private copy
        if array.ndim != 3 or array.shape[1] != 4 or array.shape[0] < 1 or array.shape[2] < 1:
            raise ValueError(
                f"coefficients: expected shape (segments ≥ 1, 4, dim ≥ 1), got {array.shape}"
            )
        if not np.all(np.isfinite(array)):
            bad = int(np.argwhere(~np.isfinite(array))[0, 0])
            raise ValueError(f"coefficients[{bad}]: expected finite numbers")
        array.flags.writeable = False
        self._coefficients = array
        # Per derivative order: the non-zero Horner rows, each a contiguous (segments, dim) column.
        self._columns: dict[int, tuple[FloatArray, ...]] = {}

    @classmethod
    def from_geometry(cls, basis: ArrayLike, geometry: ArrayLike) -> PiecewiseCubic:
        """Build from a basis matrix and geometry (segments, 4, dim): coefficients ``M · G``."""
        return cls(coefficients_from_geometry(basis, geometry))

    @property
    def coefficients(self) -> FloatArray:
        """The read-only coefficient rows a, b, c, d: shape (segments, 4, dim)."""
        return self._coefficients

    @property
    def segment_count(self) -> int:
        """Number of cubic segments."""
        return int(self._coefficients.shape[0])

    @property
    def dim(self) -> int:
        """Dimension of the points."""
        return int(self._coefficients.shape[2])

    @property
    def domain(self) -> tuple[float, float]:
        """Parameter range (0, segments)."""
        return (0.0, float(self.segment_count))

    def __copy__(self) -> PiecewiseCubic:
        return self  # immutable (its arrays read-only): a copy (an undo snapshot) may share it

    def __deepcopy__(self, memo: dict[int, Any]) -> PiecewiseCubic:
        return self

    def __repr__(self) -> str:
        return f"PiecewiseCubic(segments={self.segment_count}, dim={self.dim})"

    def segment_and_local(self, u: ArrayLike) -> tuple[NDArray[np.intp], FloatArray]:
        """Return (segment index, local u) for global u, each shaped like u.

        A joint u = k belongs to segment k at local 0; u = segments to the last one at local 1.
        """
        values, scalar = as_parameter(u)
        segment = np.clip(np.floor(values), 0, self.segment_count - 1)
        local = values - segment
        index = segment.astype(np.intp)
        if scalar:
            return index.reshape(()), local.reshape(())
        return index, local

    def evaluate(self, u: ArrayLike, n: int = 0) -> FloatArray:
        """Return the n-th derivative with respect to u: scalar u → (dim,), (N,) → (N, dim)."""
        order = as_derivative_order(n)
        values, scalar = as_parameter(u)
        if values.shape[0] == 1 and order <= 3:
            one = np.array([self._evaluate_one(float(values[0]), order)])
            return one[0] if scalar else one
        out = np.empty((values.shape[0], self.dim), dtype=np.float64)
        if order > 3:
            out.fill(0.0)
        else:
            self._evaluate_into(values, self._derivative_columns(order), out)
        return out[0] if scalar else out

    def _evaluate_one(self, u: float, order: int) -> list[float]:
        """``_evaluate_into`` for one parameter in Python floats: the same operations in the same
        order (so the same bits), without the set-up of many one-element arrays."""
        segment = min(max(float(math.floor(u)), 0.0), float(self.segment_count - 1))
        index = int(segment)
        columns = self._derivative_columns(order)
        rows = [column[index].tolist() for column in columns]
        out = rows[0]
        if len(rows) == 1:
            return out
        t = u - segment
        for row in rows[1:]:
            out = [value * t + term for value, term in zip(out, row, strict=True)]
        return out

    def derivative(self) -> PiecewiseCubic:
        """Return the derivative as a PiecewiseCubic (leading row zero, still cubic-shaped)."""
        a, b, c, _ = np.moveaxis(self._coefficients, 1, 0)
        return PiecewiseCubic(np.stack([np.zeros_like(a), 3.0 * a, 2.0 * b, c], axis=1))

    def points_at_joints(self) -> FloatArray:
        """Return the curve at u = 0, 1, …, segments: shape (segments + 1, dim)."""
        start = self._coefficients[:, 3, :]
        end = self._coefficients[-1].sum(axis=0)
        return np.vstack([start, end[np.newaxis]])

    def _derivative_columns(self, order: int) -> tuple[FloatArray, ...]:
        columns = self._columns.get(order)
        if columns is None:
            a, b, c, d = (np.ascontiguousarray(self._coefficients[:, i, :]) for i in range(4))
            rows = {
                0: (a, b, c, d),
                1: (3.0 * a, 2.0 * b, c),
                2: (6.0 * a, 2.0 * b),
                3: (6.0 * a,),
            }[order]
            for row in rows:
                row.flags.writeable = False
            columns = self._columns[order] = rows
        return columns

    def _evaluate_into(
        self, values: FloatArray, columns: tuple[FloatArray, ...], out: FloatArray
    ) -> None:
        count = values.shape[0]
        size = max(1, min(count, _BLOCK))
        segment = np.empty(size, dtype=np.float64)
        index = np.empty(size, dtype=np.intp)
        local = np.empty(size, dtype=np.float64)
        # local u repeated across the dimensions: full-width multiplies beat broadcasting (m, 1).
        spread = np.empty((size, self.dim), dtype=np.float64)
        term = np.empty((size, self.dim), dtype=np.float64)
        last = self.segment_count - 1
        for start in range(0, count, size):
            stop = min(start + size, count)
            m = stop - start
            block, seg, idx, tmp = out[start:stop], segment[:m], index[:m], term[:m]
            np.floor(values[start:stop], out=seg)
            np.clip(seg, 0, last, out=seg)
            np.copyto(idx, seg, casting="unsafe")
            np.take(columns[0], idx, axis=0, out=block, mode="clip")
            if len(columns) == 1:
                continue
            t = spread[:m]
            np.subtract(values[start:stop], seg, out=local[:m])
            np.copyto(t, local[:m, np.newaxis])
            for column in columns[1:]:
                block *= t
                np.take(column, idx, axis=0, out=tmp, mode="clip")
                block += tmp
