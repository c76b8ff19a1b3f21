"""Distance-time functions (eases): normalised time t ∈ [0, 1] → normalised distance s ∈ [0, 1].

Every ease takes a scalar (returns a float) or a 1-D array (returns an array of the same shape),
and ``velocity=True`` returns ds/dt instead of s. Times outside [0, 1] clamp: s = 0 before the
start and 1 after the end, and the velocity there is 0 (the object is at rest). At t = 0 and t = 1
themselves the velocity is the one-sided value of the formula (1 for ``linear``).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from core.curve import FloatArray, as_parameter

__all__ = [
    "constant_acceleration",
    "constant_acceleration_from_frames",
    "linear",
    "sine",
    "sine_cruise",
]

_TWO_OVER_PI = 2.0 / math.pi


def _apply(
    t: ArrayLike,
    velocity: bool,
    distance: Callable[[FloatArray], FloatArray],
    speed: Callable[[FloatArray], FloatArray],
) -> float | FloatArray:
    """Evaluate on clamped t, pin the ends to exactly 0 and 1, zero the velocity outside [0, 1]."""
    array, scalar = as_parameter(t, "t")
    clamped = np.clip(array, 0.0, 1.0)
    if velocity:
        out = speed(clamped)
        out[(array < 0.0) | (array > 1.0)] = 0.0
    else:
        out = np.clip(distance(clamped), 0.0, 1.0)
        out[clamped <= 0.0] = 0.0
        out[clamped >= 1.0] = 1.0
    return float(out[0]) if scalar else out


def _check_order(first: float, second: float, names: str) -> tuple[float, float]:
    """Return the two breakpoints as floats if 0 ≤ first ≤ second ≤ 1, else raise ValueError."""
    a, b = float(first), float(second)
    if not (math.isfinite(a) and math.isfinite(b) and 0.0 <= a <= b <= 1.0):
        n1, n2 = names.split(",")
        raise ValueError(
            f"{n1}, {n2}: expected 0 ≤ {n1} ≤ {n2} ≤ 1, got {n1}={first!r}, {n2}={second!r}"
        )
    return a, b


def linear(t: ArrayLike, velocity: bool = False) -> float | FloatArray:
    """No easing: s = t (velocity 1 on [0, 1]); the reference the other eases are compared to."""
    return _apply(t, velocity, lambda x: x.copy(), np.ones_like)


def sine(t: ArrayLike, velocity: bool = False) -> float | FloatArray:
    """The seed's sine ease-in/ease-out s = (sin(tπ − π/2) + 1)/2; velocity (π/2)·sin(tπ).

    Computed as the identical sin²(tπ/2), which keeps full relative precision near t = 0.
    """
    return _apply(
        t,
        velocity,
        lambda x: np.sin(0.5 * math.pi * x) ** 2,
        lambda x: 0.5 * math.pi * np.sin(math.pi * x),
    )


def sine_cruise(t: ArrayLike, k1: float, k2: float, velocity: bool = False) -> float | FloatArray:
    """Sine ease-in on [0, k1], constant speed on [k1, k2], sine ease-out on [k2, 1] (C1).

    Parent's formulation: the ease-in is a quarter sine wave k1·(2/π)·(sin((t/k1)·π/2 − π/2) + 1)
    whose end slope is 1, the middle is linear with slope 1, the ease-out is the mirrored quarter
    wave; all are divided by f = k1·2/π + (k2 − k1) + (1 − k2)·2/π so that s(1) = 1 (the cruise
    speed is 1/f). k1 = 0 has no ease-in, k2 = 1 no ease-out, k1 = k2 no cruise (k1 = k2 = 1/2 is
    ``sine``), k1 = 0 and k2 = 1 is ``linear``.
    """
    k1, k2 = _check_order(k1, k2, "k1,k2")
    total = k1 * _TWO_OVER_PI + (k2 - k1) + (1.0 - k2) * _TWO_OVER_PI
    ease_in_length = k1 * _TWO_OVER_PI
    out_width = 1.0 - k2

    def pieces(x: FloatArray, derivative: bool) -> FloatArray:
        out = np.empty_like(x)
        rising = x < k1  # non-empty only when k1 > 0
        falling = x > k2  # non-empty only when k2 < 1
        middle = ~(rising | falling)
        a = x[rising] / k1 if k1 > 0.0 else x[rising]
        b = (x[falling] - k2) / out_width if out_width > 0.0 else x[falling]
        if derivative:
            out[rising] = np.sin(0.5 * math.pi * a)
            out[middle] = 1.0
            out[falling] = np.cos(0.5 * math.pi * b)
        else:
            # k1·(2/π)·(sin(aπ/2 − π/2) + 1) = k1·(2/π)·2·sin²(aπ/4), accurate near t = 0.
            out[rising] = ease_in_length * 2.0 * np.sin(0.25 * math.pi * a) ** 2
            out[middle] = ease_in_length + (x[middle] - k1)
            out[falling] = (
                ease_in_length + (k2 - k1) + out_width * _TWO_OVER_PI * np.sin(0.5 * math.pi * b)
            )
        return out / total

    return _apply(t, velocity, lambda x: pieces(x, False), lambda x: pieces(x, True))


def constant_acceleration(
    t: ArrayLike, t1: float, t2: float, velocity: bool = False
) -> float | FloatArray:
    """The lecture's physics ease: uniform acceleration on [0, t1], cruise, deceleration on [t2, 1].

    v = v0·t/t1, then v0, then v0·(1 − (t − t2)/(1 − t2)); d = v0·t²/(2·t1), then
    v0·t1/2 + v0·(t − t1), then v0·t1/2 + v0·(t2 − t1) + (v0 − (v0/2)·(t − t2)/(1 − t2))·(t − t2)
    — the seed writes v0·t2/2 for the first term of the last phase, an erratum that makes d jump
    at t2. v0 = 2/(1 − t1 + t2) makes d(1) = 1. t1 = 0 starts at full speed, t2 = 1 stops
    instantly, t1 = t2 has no cruise (a triangular velocity profile); t1 = 0, t2 = 1 is ``linear``.
    """
    t1, t2 = _check_order(t1, t2, "t1,t2")
    v0 = 2.0 / (1.0 - t1 + t2)
    tail = 1.0 - t2

    def pieces(x: FloatArray, derivative: bool) -> FloatArray:
        out = np.empty_like(x)
        accelerating = x < t1  # non-empty only when t1 > 0
        decelerating = x > t2  # non-empty only when t2 < 1
        cruising = ~(accelerating | decelerating)
        a = x[accelerating]
        b = x[decelerating] - t2
        if derivative:
            out[accelerating] = v0 * a / t1 if t1 > 0.0 else a
            out[cruising] = v0
            out[decelerating] = v0 * (1.0 - b / tail) if tail > 0.0 else b
        else:
            out[accelerating] = v0 * a * a / (2.0 * t1) if t1 > 0.0 else a
            out[cruising] = v0 * t1 / 2.0 + v0 * (x[cruising] - t1)
            out[decelerating] = (
                v0 * t1 / 2.0 + v0 * (t2 - t1) + (v0 - (v0 / 2.0) * b / tail) * b
                if tail > 0.0
                else b
            )
        return out

    return _apply(t, velocity, lambda x: pieces(x, False), lambda x: pieces(x, True))


def constant_acceleration_from_frames(
    start: float, fastest_from: float, fastest_until: float, stop: float
) -> tuple[float, float]:
    """Normalised (t1, t2) for ``constant_acceleration`` from frame numbers, as in the lecture.

    At rest at ``start``, at top speed from ``fastest_from`` to ``fastest_until``, stopped at
    ``stop``: "at rest at 22, fastest at 34, stopped at 67" is (22, 34, 34, 67) → t1 = t2 = 12/45.
    """
    values = {
        "start": start,
        "fastest_from": fastest_from,
        "fastest_until": fastest_until,
        "stop": stop,
    }
    for name, value in values.items():
        if not math.isfinite(float(value)):
            raise ValueError(f"{name}: expected a finite frame number, got {value!r}")
    s, a, b, e = (float(v) for v in values.values())
    if not s < e:
        raise ValueError(f"start, stop: expected start < stop, got start={start!r}, stop={stop!r}")
    if not s <= a <= b <= e:
        raise ValueError(
            "fastest_from, fastest_until: expected start ≤ fastest_from ≤ fastest_until ≤ stop, "
            f"got {start!r}, {fastest_from!r}, {fastest_until!r}, {stop!r}"
        )
    span = e - s
    return (a - s) / span, (b - s) / span
