"""Blender's easing presets for key segments (Robert Penner's equations), vectorised.

A segment from a key at frame f0 with value v0 to the next key (f1, v1) is evaluated at
``x = frame − f0`` frames with ``begin = v0``, ``change = v1 − v0`` and ``duration = f1 − f0``,
as Blender's F-curve evaluator calls ``BLI_easing_*`` (blenlib easing.cc, blenkernel fcurve.cc);
the segment uses the parameters of its left key. Units, as Blender uses them:

- ``back`` is a dimensionless overshoot; the default 1.70158 dips 10 % of ``change`` past the
  start (in), the end (out) or both (in-out, where Blender scales it by 1.525).
- ``amplitude`` is in value units and is compared with ``|change|``: at or above it, the
  oscillation reaches ``amplitude`` (an asin phase makes it meet the end value); below it
  (or 0), Blender blends: the oscillation is the one for ``amplitude = |change|`` scaled by
  ``amplitude / |change|``, except within ``|period| / 4`` frames of the end it settles on, where
  the scale ramps linearly back to 1 so the curve still meets that end value. Blender keeps
  ``amplitude`` ≥ 0.
- ``period`` is in frames: ``in`` and ``out`` oscillate once per ``period`` frames; ``in-out``
  measures the phase in doubled time, so it oscillates once per ``period / 2`` frames. A period of
  exactly 0 means 0.3 × duration (0.45 × duration for in-out); a period shorter than 1e-6 frames
  acts as 1e-6 (with its sign), so the frequency stays finite. The defaults 0.8 and 4.1 were tuned
  by Blender for segments of about ten frames.
- Elastic decays as 2^(−10·(distance from the end it settles on)/duration), so at its far end the
  formula is 2^−10 · max(amplitude, |change|) short of the key value; Blender returns the key
  values exactly at x = 0 and x = duration, and so does :func:`ease_value` for every family (a jump
  of at most about 0.1 % there, for elastic only). Every other family meets both end values by its
  formula (expo is normalised to do so, as in Blender).

Blender computes in float32 with float32 constants; this module uses float64 and the decimal
constants, so values agree with Blender to about 1e-6 relative.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.curve import FloatArray, as_derivative_order, as_parameter

__all__ = [
    "EASING_DIRECTIONS",
    "EASING_FAMILIES",
    "EASING_NAMES",
    "auto_direction",
    "ease_value",
    "resolve_easing",
]

EASING_FAMILIES: tuple[str, ...] = (
    "sine",
    "quad",
    "cubic",
    "quart",
    "quint",
    "expo",
    "circ",
    "back",
    "bounce",
    "elastic",
)
EASING_DIRECTIONS: tuple[str, ...] = ("in", "out", "in-out")
EASING_NAMES: tuple[str, ...] = tuple(
    f"{f}-{d}" for f in EASING_FAMILIES for d in EASING_DIRECTIONS
)

_BY_NAME = {f"{f}-{d}": (f, d) for f in EASING_FAMILIES for d in EASING_DIRECTIONS}
_AUTO_OUT = frozenset({"back", "bounce", "elastic"})
_BACK_IN_OUT_SCALE = 1.525
_EXPO_FLOOR = 2.0**-10  # expo is shifted by this and rescaled so it meets both end values
_EXPO_SCALE = 1.0 / (1.0 - _EXPO_FLOOR)
_TEN_LN2 = 10.0 * math.log(2.0)
_BOUNCE_BREAKS = np.array([1.0, 2.0, 2.5]) / 2.75
_BOUNCE_CENTRES = np.array([0.0, 1.5, 2.25, 2.625]) / 2.75
_BOUNCE_OFFSETS = np.array([0.0, 0.75, 0.9375, 0.984375])
_BOUNCE_K = 7.5625  # = 2.75², so every parabola touches 1 at its breakpoints

# A base shape b(w, order, overshoot) on w ∈ [0, 1] with b(0) = 0 and b(1) = 1.
_Base = Callable[[FloatArray, int, FloatArray], FloatArray]


def _power(p: int) -> _Base:
    def base(w: FloatArray, order: int, _: FloatArray) -> FloatArray:
        return math.perm(p, order) * w ** (p - order)

    return base


def _sine(w: FloatArray, order: int, _: FloatArray) -> FloatArray:
    if order == 0:
        return 2.0 * np.sin(0.25 * math.pi * w) ** 2  # = 1 − cos(πw/2), accurate near 0
    if order == 1:
        return 0.5 * math.pi * np.sin(0.5 * math.pi * w)
    return (0.5 * math.pi) ** 2 * np.cos(0.5 * math.pi * w)


def _expo(w: FloatArray, order: int, _: FloatArray) -> FloatArray:
    grow = np.exp2(10.0 * (w - 1.0))
    if order == 0:
        return (grow - _EXPO_FLOOR) * _EXPO_SCALE
    return _TEN_LN2**order * _EXPO_SCALE * grow


def _circ(w: FloatArray, order: int, _: FloatArray) -> FloatArray:
    root = np.sqrt((1.0 - w) * (1.0 + w))
    if order == 0:
        return w * w / (1.0 + root)  # = 1 − √(1 − w²), accurate near 0
    with np.errstate(divide="ignore"):  # vertical at w = 1: the slope is +inf there
        return w / root if order == 1 else 1.0 / root**3


def _back(w: FloatArray, order: int, s: FloatArray) -> FloatArray:
    if order == 0:
        return w * w * ((s + 1.0) * w - s)
    if order == 1:
        return 3.0 * (s + 1.0) * w * w - 2.0 * s * w
    return 6.0 * (s + 1.0) * w - 2.0 * s


def _bounce_out(w: FloatArray, order: int, _: FloatArray) -> FloatArray:
    arc = np.searchsorted(_BOUNCE_BREAKS, w, side="right")
    offset = w - _BOUNCE_CENTRES[arc]
    if order == 0:
        return _BOUNCE_K * offset * offset + _BOUNCE_OFFSETS[arc]
    if order == 1:
        return 2.0 * _BOUNCE_K * offset
    return np.full_like(w, 2.0 * _BOUNCE_K)


# family → (base shape, whether the base is the family's "out" shape rather than its "in").
_MIN_PERIOD = 1e-6  # frames: elastic periods between 0 and this act as this

_BASES: dict[str, tuple[_Base, bool]] = {
    "sine": (_sine, False),
    "quad": (_power(2), False),
    "cubic": (_power(3), False),
    "quart": (_power(4), False),
    "quint": (_power(5), False),
    "expo": (_expo, False),
    "circ": (_circ, False),
    "back": (_back, False),
    "bounce": (_bounce_out, True),
}

# A piece of a shape: const + sign·scale·base(arg(x, D)), d arg/dx = rate / D.
_Piece = tuple[float, float, float, Callable[[FloatArray, FloatArray], FloatArray], float]
_PIECES: dict[tuple[bool, str], tuple[_Piece, ...]] = {
    (False, "in"): ((0.0, 1.0, 1.0, lambda x, d: x / d, 1.0),),
    (False, "out"): ((1.0, -1.0, 1.0, lambda x, d: (d - x) / d, -1.0),),
    (False, "in-out"): (
        (0.0, 1.0, 0.5, lambda x, d: 2.0 * x / d, 2.0),
        (1.0, -1.0, 0.5, lambda x, d: 2.0 * (d - x) / d, -2.0),
    ),
    (True, "in"): ((1.0, -1.0, 1.0, lambda x, d: (d - x) / d, -1.0),),
    (True, "out"): ((0.0, 1.0, 1.0, lambda x, d: x / d, 1.0),),
    (True, "in-out"): (
        (0.5, -1.0, 0.5, lambda x, d: (d - 2.0 * x) / d, -2.0),
        (0.5, 1.0, 0.5, lambda x, d: (2.0 * x - d) / d, 2.0),
    ),
}


def _check_family(family: Any) -> str:
    if not isinstance(family, str) or family not in EASING_FAMILIES:
        raise ValueError(f"family: expected one of {', '.join(EASING_FAMILIES)}, got {family!r}")
    return family


def _check_direction(direction: Any) -> str:
    if not isinstance(direction, str) or direction not in EASING_DIRECTIONS:
        raise ValueError(
            f"direction: expected one of {', '.join(EASING_DIRECTIONS)}, got {direction!r}"
            + (" (the track resolves 'auto' with auto_direction)" if direction == "auto" else "")
        )
    return direction


def resolve_easing(name: str) -> tuple[str, str]:
    """Split an interpolation name such as ``"sine-in-out"`` into (family, direction), or raise."""
    if isinstance(name, str) and name in _BY_NAME:
        return _BY_NAME[name]
    raise ValueError(
        f"name: expected FAMILY-DIRECTION with FAMILY one of {', '.join(EASING_FAMILIES)} and "
        f"DIRECTION one of {', '.join(EASING_DIRECTIONS)} (e.g. 'sine-in-out'), got {name!r}"
    )


def auto_direction(family: str) -> str:
    """Blender's "auto" easing for a family: "out" for back, bounce and elastic, "in" otherwise."""
    return "out" if _check_family(family) in _AUTO_OUT else "in"


def _column(value: ArrayLike, name: str, shape: tuple[int, ...]) -> FloatArray:
    """Return a scalar or an array of x's shape as a finite float64 array of that shape."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {value!r}") from None
    if array.ndim != 0 and array.shape != shape:
        raise ValueError(f"{name}: expected a scalar or shape {shape} like x, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected finite numbers, got {value!r}")
    return np.broadcast_to(array, shape)


def _shaped(
    family: str, direction: str, x: FloatArray, d: FloatArray, back: FloatArray, order: int
) -> FloatArray:
    """The normalised shape (0 at x = 0, 1 at x = d) or its order-th derivative in x."""
    base, base_is_out = _BASES[family]
    pieces = _PIECES[base_is_out, direction]
    overshoot = back * _BACK_IN_OUT_SCALE if direction == "in-out" else back
    if len(pieces) == 1:
        masks: list[Any] = [slice(None)]
    else:
        # Blender takes the first half for x < d/2 (expo: x ≤ d/2); both agree in value there.
        first = x <= 0.5 * d if family == "expo" else x < 0.5 * d
        masks = [first, ~first]
    out = np.empty_like(x)
    for mask, (const, sign, scale, arg, rate) in zip(masks, pieces, strict=True):
        xm, dm = x[mask], d[mask]
        part = sign * scale * base(arg(xm, dm), order, overshoot[mask])
        out[mask] = part + const if order == 0 else part * (rate / dm) ** order
    return out


def _elastic(
    direction: str,
    x: FloatArray,
    begin: FloatArray,
    change: FloatArray,
    d: FloatArray,
    amplitude: FloatArray,
    period: FloatArray,
    order: int,
) -> FloatArray:
    """Blender's elastic: begin + K + σ·A·F·2^(10τ)·sin((τ·d − s)·2π/p), τ ≤ 0, or a derivative."""
    p = np.where(period == 0.0, (0.45 if direction == "in-out" else 0.3) * d, period)
    # A period shorter than _MIN_PERIOD frames (not 0) acts as that: finite frequencies.
    p = np.where(np.abs(p) < _MIN_PERIOD, np.copysign(_MIN_PERIOD, p), p)
    blends = (amplitude == 0.0) | (amplitude < np.abs(change))
    ratio = np.divide(change, amplitude, out=np.zeros_like(x), where=~blends)
    s = np.where(blends, 0.25 * p, p / (2.0 * math.pi) * np.arcsin(np.clip(ratio, -1.0, 1.0)))
    height = np.where(blends, change, amplitude)
    scaled = blends & (change != 0.0)
    f0 = np.divide(amplitude, np.abs(change), out=np.ones_like(x), where=scaled)
    ramp = np.abs(s)  # frames from the settling end over which the scale ramps to 1

    # τ ≤ 0 is the (signed, normalised) time before the end the curve settles on.
    sigma: float | FloatArray
    if direction == "in":
        tau, rate, sigma, settle = x / d - 1.0, 1.0 / d, -1.0, 0.0 * change
    elif direction == "out":
        tau, rate, sigma, settle = -(x / d), -1.0 / d, 1.0, change
    else:
        half = x / (0.5 * d) - 1.0
        first = half < 0.0
        tau = np.where(first, half, -half)
        rate = np.where(first, 2.0, -2.0) / d
        sigma = np.where(first, -0.5, 0.5)
        settle = np.where(first, 0.0, change)
    distance = -tau * d
    near = scaled & (distance < ramp)
    frac = np.divide(distance, ramp, out=np.zeros_like(x), where=near)
    scale = np.where(near, f0 * frac + (1.0 - frac), f0)
    omega = 2.0 * math.pi / p
    decay = np.exp2(10.0 * tau)
    phase = (tau * d - s) * omega
    wave = np.sin(phase)
    if order == 0:
        return begin + settle + sigma * height * scale * decay * wave
    d_scale = np.divide((f0 - 1.0) * (-d * rate), ramp, out=np.zeros_like(x), where=near)
    k_decay = _TEN_LN2 * rate
    k_wave = d * rate * omega
    d_decay = k_decay * decay
    d_wave = k_wave * np.cos(phase)
    if order == 1:
        terms = d_scale * decay * wave + scale * d_decay * wave + scale * decay * d_wave
    else:
        terms = (
            scale * k_decay * d_decay * wave
            - scale * decay * k_wave**2 * wave
            + 2.0 * (d_scale * d_decay * wave + d_scale * decay * d_wave + scale * d_decay * d_wave)
        )
    return sigma * height * terms


@overload
def ease_value(
    family: str,
    direction: str,
    x: float,
    begin: ArrayLike,
    change: ArrayLike,
    back: ArrayLike = ...,
    amplitude: ArrayLike = ...,
    period: ArrayLike = ...,
    duration: ArrayLike = ...,
    n: int = ...,
) -> float: ...


@overload
def ease_value(
    family: str,
    direction: str,
    x: NDArray[Any] | Sequence[float],
    begin: ArrayLike,
    change: ArrayLike,
    back: ArrayLike = ...,
    amplitude: ArrayLike = ...,
    period: ArrayLike = ...,
    duration: ArrayLike = ...,
    n: int = ...,
) -> FloatArray: ...


def ease_value(
    family: str,
    direction: str,
    x: ArrayLike,
    begin: ArrayLike,
    change: ArrayLike,
    back: ArrayLike = 1.70158,
    amplitude: ArrayLike = 0.8,
    period: ArrayLike = 4.1,
    duration: ArrayLike = 1.0,
    n: int = 0,
) -> float | FloatArray:
    """Blender's easing of a segment at x frames after its start (n = 1, 2: d/dx, d²/dx²).

    x is a scalar (→ float) or a 1-D array; the other numbers are scalars or arrays shaped like
    x (one segment per sample). x is clamped to [0, duration]: the value is begin at x ≤ 0 and
    begin + change at x ≥ duration exactly; derivatives are 0 outside and one-sided at the ends
    (circ's is ±inf where it is vertical, with the sign of change).
    """
    _check_family(family)
    _check_direction(direction)
    order = as_derivative_order(n)
    if order > 2:
        raise ValueError(f"n: expected 0 (value), 1 or 2 (derivatives in x), got {order}")
    xs, scalar = as_parameter(x, "x")
    shape = xs.shape
    b = _column(begin, "begin", shape)
    c = _column(change, "change", shape)
    d = _column(duration, "duration", shape)
    if np.any(d <= 0.0):
        raise ValueError(f"duration: expected a positive number of frames, got {duration!r}")
    a = _column(amplitude, "amplitude", shape)
    if np.any(a < 0.0):
        raise ValueError(f"amplitude: expected a number ≥ 0 (Blender's range), got {amplitude!r}")
    p = _column(period, "period", shape)
    overshoot = _column(back, "back", shape)

    inside = np.minimum(np.maximum(xs, 0.0), d)
    if family == "elastic":
        out = _elastic(direction, inside, b, c, d, a, p, order)
    else:
        shape_n = _shaped(family, direction, inside, d, overshoot, order)
        if order == 0:
            out = b + c * shape_n
        else:
            with np.errstate(invalid="ignore"):  # 0·inf where a flat circ would be vertical
                out = np.where(c == 0.0, 0.0, c * shape_n)
    if order == 0:
        out = np.where(xs <= 0.0, b, np.where(xs >= d, b + c, out))
    else:
        out = np.where((xs < 0.0) | (xs > d), 0.0, out)
    return float(out[0]) if scalar else out
