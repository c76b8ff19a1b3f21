"""Pure helpers of the ease view: presets, the draggable parameters of a timing, conversions.

A timing's parameters are shown as vertical lines at FRAMES: an ease's start and end and its
t1/t2 (constant acceleration) or k1/k2 (sine with cruise) at start + fraction · duration; the
given frames of position-time pairs. ``with_handle`` moves one of them and returns the new timing
(other lines keep their frames; they are pushed along, never crossed); ``convert`` builds a timing
of another preset with parameters taken from the current one where they carry over.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from core.curve import FloatArray
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming
from core.track import Track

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

_DEFAULT_FRACTIONS = (0.25, 0.75)


@dataclass(frozen=True)
class Handle:
    """One draggable parameter: its name, frame and label ("t1 34")."""

    name: str
    frame: float
    label: str


def preset_of(timing: Any) -> str | None:
    """The preset key of a timing (a speed-constraint ease is "constant_acceleration")."""
    if isinstance(timing, EaseTiming):
        return timing.kind
    if isinstance(timing, TrackTiming):
        return "track"
    if isinstance(timing, PairTiming):
        return "pairs_smooth" if timing.smooth else "pairs"
    return None


def _frame_text(frame: float) -> str:
    return f"{frame:.0f}" if abs(frame - round(frame)) < 1e-9 else f"{frame:.2f}"


def _ease_frames(timing: EaseTiming) -> tuple[float, float, float, float] | None:
    """(start, A, B, end) with A, B the frames of the two parameters, or None for none."""
    params = list(timing.params.values())
    if not params:
        return None
    span = timing.end - timing.start
    return (
        timing.start,
        timing.start + params[0] * span,
        timing.start + params[1] * span,
        timing.end,
    )


def handles(timing: Any) -> list[Handle]:
    """The draggable parameters of a timing, in frame order (a custom track has none here)."""
    if isinstance(timing, EaseTiming):
        names = list(timing.params)
        acceleration = timing.kind == "constant_acceleration"
        first, last = ("rest", "stop") if acceleration else ("start", "end")
        out = [Handle("start", timing.start, f"{first} {_frame_text(timing.start)}")]
        frames = _ease_frames(timing)
        if frames is not None:
            out.append(Handle("a", frames[1], f"{names[0]} {_frame_text(frames[1])}"))
            out.append(Handle("b", frames[2], f"{names[1]} {_frame_text(frames[2])}"))
        out.append(Handle("end", timing.end, f"{last} {_frame_text(timing.end)}"))
        return out
    if isinstance(timing, PairTiming):
        return [
            Handle(f"joint{j}", float(f), f"P{j} {_frame_text(float(f))}")
            for j, f in enumerate(timing.frames)
            if f is not None
        ]
    return []


def coincident(timing: Any, name: str) -> list[str]:
    """The parameters on the same frame as ``name`` (itself included), in frame order."""
    shown = handles(timing)
    here = next((h.frame for h in shown if h.name == name), None)
    if here is None:
        return [name]
    return [h.name for h in shown if abs(h.frame - here) < 1e-9]


def with_handle(timing: Any, name: str, frame: float, gap: float = 1.0) -> Any:
    """A new timing with parameter ``name`` moved to ``frame`` (clamped; see the module doc).

    gap: the least frames between an ease's start and end, or between two given pair frames.
    """
    if isinstance(timing, EaseTiming):
        return _ease_with(timing, name, float(frame), gap)
    if isinstance(timing, PairTiming):
        return _pairs_with(timing, name, float(frame), gap)
    raise ValueError(f"timing: a {type(timing).__name__} has no parameter {name!r} to drag")


def _ease_with(timing: EaseTiming, name: str, frame: float, gap: float) -> EaseTiming:
    start, end = timing.start, timing.end
    frames = _ease_frames(timing)
    a, b = (start, end) if frames is None else frames[1:3]
    if name == "start":
        start = min(frame, end - gap)
        a = max(a, start)
        b = max(b, a)
    elif name == "end":
        end = max(frame, start + gap)
        b = min(b, end)
        a = min(a, b)
    elif name == "a" and frames is not None:
        a = float(np.clip(frame, start, b))
    elif name == "b" and frames is not None:
        b = float(np.clip(frame, a, end))
    else:
        raise ValueError(f"name: the {timing.kind} ease has no parameter {name!r}")
    if timing.speed_constraints is not None:
        return EaseTiming.from_speed_constraints(start, a if a == b else (a, b), end)
    if frames is None:
        return EaseTiming(timing.kind, start, end)
    span = end - start
    first = float(np.clip((a - start) / span, 0.0, 1.0))
    second = float(np.clip((b - start) / span, first, 1.0))
    names = list(timing.params)
    return EaseTiming(timing.kind, start, end, **{names[0]: first, names[1]: second})


def _pairs_with(timing: PairTiming, name: str, frame: float, gap: float) -> PairTiming:
    if not name.startswith("joint"):
        raise ValueError(f"name: position-time pairs have no parameter {name!r}")
    j = int(name[5:])
    frames = list(timing.frames)
    if not 0 <= j < len(frames) or frames[j] is None:
        raise ValueError(f"name: joint {j} has no frame to move")
    before = [f for f in frames[:j] if f is not None]
    after = [f for f in frames[j + 1 :] if f is not None]
    low = before[-1] + gap if before else -np.inf
    high = after[0] - gap if after else np.inf
    frames[j] = float(np.clip(frame, low, high)) if low <= high else frames[j]
    return PairTiming(timing.path, frames, timing.smooth, table=timing.table)


def timing_range(timing: Any, scene_range: tuple[float, float]) -> tuple[float, float]:
    """The frames an ease converted from ``timing`` should span: its own, else the scene's."""
    try:
        start, end = (float(v) for v in timing.frame_range)
    except (AttributeError, TypeError, ValueError):
        start, end = scene_range
    if not end > start:
        start, end = scene_range
    if not end > start:
        end = start + 1.0
    return start, end


def convert(motion: PathMotion, preset: str, scene_range: tuple[float, float]) -> Any:
    """A timing of another preset for ``motion``'s path, with sensible parameters.

    Eases keep the current frame range; t1/t2 and k1/k2 carry over to each other (else 0.25 and
    0.75). A custom track gets keys at the ease's start, parameter frames and end, valued as the
    current timing there (auto-clamped, so the ends ease in and out). Position-time pairs give
    each joint of the path the frame at which the current timing reaches it (rounded to whole
    frames when that keeps them increasing), or frames in proportion to arc length.
    """
    timing = motion.timing
    start, end = timing_range(timing, scene_range)
    if preset in ("linear", "sine"):
        return EaseTiming(preset, start, end)
    if preset in ("sine_cruise", "constant_acceleration"):
        fractions = _DEFAULT_FRACTIONS
        if isinstance(timing, EaseTiming) and timing.params:
            fractions = tuple(timing.params.values())[:2]
        if preset == "sine_cruise":
            return EaseTiming(preset, start, end, k1=fractions[0], k2=fractions[1])
        return EaseTiming(preset, start, end, t1=fractions[0], t2=fractions[1])
    if preset == "track":
        return TrackTiming(_track_from(timing, start, end))
    if preset in ("pairs", "pairs_smooth"):
        return PairTiming(motion.path, _joint_frames(motion, start, end), preset == "pairs_smooth")
    raise ValueError(f"preset: expected one of {', '.join(PRESETS)}, got {preset!r}")


def _track_from(timing: Any, start: float, end: float) -> Track:
    frames = [start, end]
    if isinstance(timing, EaseTiming):
        frames = sorted({h.frame for h in handles(timing)} | {start, end})
    elif isinstance(timing, PairTiming):
        frames = sorted({h.frame for h in handles(timing)})
    frames = [f for f in frames if start <= f <= end]
    values = np.asarray(timing.evaluate(np.asarray(frames)), dtype=np.float64)
    values[0], values[-1] = 0.0, 1.0
    keep = np.concatenate([[True], np.diff(frames) > 1e-6])
    return Track.from_keys(np.asarray(frames)[keep], values[keep], tangent="auto-clamped")


def _joint_frames(motion: PathMotion, start: float, end: float) -> list[float | None]:
    path = motion.path
    count = int(getattr(path, "segment_count", 1))
    u0, u1 = (float(v) for v in path.domain)
    joints = np.linspace(u0, u1, count + 1)
    length = motion.length
    fractions = np.asarray(motion.table.length_at(joints), dtype=np.float64) / max(length, 1e-300)
    samples = np.linspace(start, end, int(np.clip(8 * (end - start), 64, 8000)) + 1)
    reached = np.maximum.accumulate(np.asarray(motion.timing.evaluate(samples), dtype=np.float64))
    frames = np.interp(fractions, reached, samples)
    frames[0], frames[-1] = start, end
    for candidate in (np.round(frames), frames, start + fractions * (end - start)):
        candidate[0], candidate[-1] = start, end
        if np.all(np.diff(candidate) > 0.0):
            return [float(f) for f in candidate]
    return [start, *([None] * (count - 1)), end]


def moved_key(track: Track, index: int, dframe: float, dvalue: float, free: bool) -> Track:
    """A copy of a distance-time track with key ``index`` moved by (dframe, dvalue).

    The key stays strictly between its neighbours' frames (1 frame apart, 0.01 with ``free``),
    on a whole frame unless ``free``, and its value in [0, 1].
    """
    frames = np.asarray(track.frames, dtype=np.float64)
    values = np.asarray(track.values, dtype=np.float64)
    gap = 0.01 if free else 1.0
    frame = frames[index] + dframe
    if not free:
        frame = float(np.round(frame))
    low = frames[index - 1] + gap if index > 0 else -np.inf
    high = frames[index + 1] - gap if index + 1 < frames.size else np.inf
    frame = float(np.clip(frame, low, high)) if low <= high else float(frames[index])
    value = float(np.clip(values[index] + dvalue, 0.0, 1.0))
    copy = track.copy()
    copy.move_keys([index], frame - frames[index], value - values[index])
    return copy


def curve_samples(timing: Any, first: float, last: float) -> FloatArray:
    """Frames to draw a timing on: ~8 per frame over [first, last] plus its parameter frames."""
    count = int(np.clip(8 * (last - first), 200, 8000)) + 1
    frames = np.linspace(first, last, count)
    extra = [h.frame for h in handles(timing)]
    if isinstance(timing, TrackTiming):
        extra = list(np.asarray(timing.track.frames, dtype=np.float64))
    extra = [f for f in extra if first <= f <= last]
    return np.unique(np.concatenate([frames, np.asarray(extra, dtype=np.float64)]))


def fastest(frames: FloatArray, speed: FloatArray) -> tuple[float, float, float]:
    """(maximum speed, first frame at it, last frame at it): a plateau gives its two ends."""
    top = float(speed.max(initial=0.0))
    at = np.flatnonzero(speed >= top * (1.0 - 1e-9)) if top > 0.0 else np.array([0])
    return top, float(frames[at[0]]), float(frames[at[-1]])
