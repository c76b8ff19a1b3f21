"""Pure helpers of the ease profile: the presets' names and tips, sampling, the fastest frame and
the speed axis's range.

A timing's parameters, their drags and conversions between kinds are model operations:
``core.timing`` (``timing_parameters``, ``with_parameter``, ``convert_timing``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from core.curve import FloatArray
from core.timing import TrackTiming, timing_parameters

__all__ = [
    "HOLD_FILL",
    "HOLD_ROOM",
    "PRESETS",
    "PRESET_TIPS",
    "SETTLE_MS",
    "STILL_SPEED",
    "backwards_span",
    "curve_samples",
    "fastest",
    "speed_range",
]

SETTLE_MS = 300
"""Changes closer than this are one burst (a drag): the speed axis holds, then fits after it."""
HOLD_FILL = 0.5
"""Within a burst the speed axis holds while the peak fills at least this much of it."""
HOLD_ROOM = 1.25
"""Within a burst a speed axis that has to grow takes this much room more."""

PRESETS: dict[str, str] = {
    "linear": "Linear",
    "sine": "Sine",
    "sine_cruise": "Sine with cruise",
    "constant_acceleration": "Constant acceleration",
    "track": "Custom track",
    "pairs": "Pairs, constant speed",
    "pairs_smooth": "Pairs, smooth",
}
"""Preset key → the name the preset selector shows ("pairs": position-time pairs)."""

PRESET_TIPS: dict[str, str] = {
    "linear": "Constant speed from start to end",
    "sine": "Sine ease: accelerates from rest, decelerates to a stop",
    "sine_cruise": "Sine ease in until k1, constant speed, sine ease out from k2",
    "constant_acceleration": "Constant acceleration from rest until t1, cruise, decelerate "
    "from t2 to the stop (the lecture's rest/fastest/stop problem)",
    "track": "A distance-time curve of keys (s from 0 to 1)",
    "pairs": "Position-time pairs: a frame per path point, constant speed between them",
    "pairs_smooth": "Position-time pairs: a frame per path point, smooth monotone speed",
}
"""Preset key → the selector's tooltip for it."""


def curve_samples(timing: Any, first: float, last: float) -> FloatArray:
    """Frames to draw a timing on: ~8 per frame over [first, last] plus its parameter frames."""
    count = int(np.clip(8 * (last - first), 200, 8000)) + 1
    frames = np.linspace(first, last, count)
    extra = [p.frame for p in timing_parameters(timing)]
    if isinstance(timing, TrackTiming):
        extra = list(np.asarray(timing.track.frames, dtype=np.float64))
    extra = [f for f in extra if first <= f <= last]
    return np.unique(np.concatenate([frames, np.asarray(extra, dtype=np.float64)]))


def fastest(frames: FloatArray, speed: FloatArray) -> tuple[float, float, float]:
    """(maximum speed, first frame at it, last frame at it): a plateau gives its two ends."""
    top = float(speed.max(initial=0.0))
    at = np.flatnonzero(speed >= top * (1.0 - 1e-9)) if top > 0.0 else np.array([0])
    return top, float(frames[at[0]]), float(frames[at[-1]])


STILL_SPEED = 1e-12
"""A peak speed (units per frame) at or under which the object stands still (a path with no
length): the speed axis then runs 0 to 1 instead of fitting a rounding error."""


def backwards_span(frames: np.ndarray, unit_speed: np.ndarray) -> tuple[float, float] | None:
    """The first and last frame where the ease runs backwards (its distance falls: ds/dframe
    below ``-STILL_SPEED``), or None when it never does."""
    back = np.flatnonzero(np.asarray(unit_speed) < -STILL_SPEED)
    if back.size == 0:
        return None
    return float(frames[back[0]]), float(frames[back[-1]])


def speed_range(
    top: float, shown: tuple[float, float], holding: bool
) -> tuple[float, float] | None:
    """The speed axis's (low, high) for a peak speed ``top``, or None to keep the ``shown`` one.

    Fitted, the axis runs from 4 % below zero to 8 % above the peak. ``holding`` (within a burst
    of changes: a drag) keeps the shown axis while the fitted one lies inside it and the peak
    fills at least ``HOLD_FILL`` of it; one that must change then takes ``HOLD_ROOM`` more, so it
    need not change again at the next step.
    """
    if not top > STILL_SPEED:  # a path with no length: a plain unit axis, not 1e-10 steps
        return -0.04, 1.08
    low, high = -0.04 * top, top * 1.08
    if holding:
        shown_low, shown_high = shown
        if shown_low <= low and HOLD_FILL * shown_high <= high <= shown_high:
            return None
        low, high = HOLD_ROOM * low, HOLD_ROOM * high
    return low, high
