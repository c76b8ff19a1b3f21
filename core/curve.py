"""The one interface every parametric curve in ``core`` offers, and its shape conventions.

A curve has a parameter ``domain`` (u0, u1) and ``evaluate(u, n=0)``: the n-th derivative with
respect to u. A scalar u gives an array of shape (dim,); an array of shape (N,) gives (N, dim).
Arc-length tables, frames and continuity analysis accept anything that follows this protocol.
"""

from __future__ import annotations

import operator
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
MAX_MAGNITUDE = 1e12
"""The largest |coordinate| a curve takes (``core.validate.MAX_MAGNITUDE``): squares of such
numbers, in arc lengths and frames, stay far from float64's overflow."""


@runtime_checkable
class Curve(Protocol):
    """A parametric curve: ``domain`` and ``evaluate(u, n)`` (n-th derivative with respect to u)."""

    @property
    def domain(self) -> tuple[float, float]: ...

    def evaluate(self, u: ArrayLike, n: int = 0) -> FloatArray: ...


def as_parameter(u: ArrayLike, name: str = "u") -> tuple[FloatArray, bool]:
    """Return (u as a 1-D float64 array, whether u was a scalar), rejecting non-finite values.

    Callers evaluate on the 1-D array and hand scalars back as ``result[0]``.
    """
    array = np.asarray(u, dtype=np.float64)
    scalar = array.ndim == 0
    if array.ndim > 1:
        raise ValueError(f"{name}: expected a scalar or a 1-D array, got shape {array.shape}")
    if scalar:
        array = array.reshape(1)
    if not np.isfinite(array).all():
        raise ValueError(f"{name}: expected finite numbers, got {array[~np.isfinite(array)][:3]}")
    return array, scalar


def as_points(points: ArrayLike, name: str = "points", min_count: int = 2) -> FloatArray:
    """Return points as a (k, dim) float64 array with dim 2 or 3 and k ≥ min_count, or raise."""
    array = np.asarray(points, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] not in (2, 3):
        raise ValueError(f"{name}: expected shape (k, 2) or (k, 3), got {array.shape}")
    if array.shape[0] < min_count:
        raise ValueError(f"{name}: expected at least {min_count} points, got {array.shape[0]}")
    if not np.all(np.isfinite(array)):
        bad = int(np.argwhere(~np.isfinite(array))[0, 0])
        raise ValueError(f"{name}[{bad}]: expected finite numbers, got {array[bad].tolist()}")
    if np.any(np.abs(array) > MAX_MAGNITUDE):
        bad = int(np.argwhere(np.abs(array) > MAX_MAGNITUDE)[0, 0])
        raise ValueError(
            f"{name}[{bad}]: {array[bad].tolist()} reaches outside ±{MAX_MAGNITUDE:g} (the "
            "coordinates Inbetweener works with)"
        )
    return array


def as_derivative_order(n: Any) -> int:
    """Return n as a derivative order (an integer ≥ 0; bools and floats rejected), or raise."""
    if isinstance(n, bool):
        raise ValueError(f"n: expected an integer derivative order ≥ 0, got {n!r}")
    try:
        order = operator.index(n)
    except TypeError:
        raise ValueError(f"n: expected an integer derivative order ≥ 0, got {n!r}") from None
    if order < 0:
        raise ValueError(f"n: expected a derivative order ≥ 0, got {order}")
    return order
