"""Timing edited where it shows: a timing re-solved so the object is a given fraction of the way
along its path at a given frame (the path view's frame-tick drag, issue 13 §3).

``timing_through(timing, frame, fraction)`` returns a new timing whose s(frame) = fraction:

- an ease keeps its frame range and, when it can, its kind: sine-cruise (k1, k2) and constant
  acceleration (t1, t2) have their two parameters re-solved by the least change from the
  present ones (Gauss–Newton steps onto the target, then slides along it towards the present
  parameters, held inside 0 ≤ first ≤ second ≤ 1); linear and sine have no shape parameter,
  so they become their two-parameter generalisation (linear = constant acceleration with
  t1 = 0, t2 = 1; sine = sine-cruise with k1 = k2 = 0.5), which starts as the same curve. A
  fraction the family cannot reach at that frame (constant acceleration reaches t² … 2t − t²)
  turns the ease into a distance-time track through the point;
- a distance-time track gets its key at frame moved to the fraction, or a key added there
  (``Track.insert_key``: a key within ``KEY_MERGE`` is updated), on a copy;
- position-time pairs are refused (their frames are edited on the pairs, in the ease view).

``fraction_nearest(motion, samples_u, samples_xy, point)`` is where a dragged tick lands: the
arc-length fraction of the path point nearest a 2-D point on the drawn (projected) path — the
path view's plot coordinates or the viewport's pixels, where samples behind the eye are NaN.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from core import validate
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming, timing_parameters

__all__ = ["FAMILY_OF", "fraction_nearest", "timing_through"]

FAMILY_OF = {
    "linear": ("constant_acceleration", (0.0, 1.0)),
    "sine": ("sine_cruise", (0.5, 0.5)),
}
"""An ease without shape parameters → the two-parameter kind that generalises it, and the
parameters at which that kind is the same curve."""
_NAMES = {"sine_cruise": ("k1", "k2"), "constant_acceleration": ("t1", "t2")}
_TOLERANCE = 1e-10
_STEPS = 60
_BACKTRACK = (1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125)  # step fractions tried in turn
_EDGE = 1e-6  # the fraction is kept this far inside (0, 1): the ends are the ease's own


def timing_through(timing: Any, frame: float, fraction: float) -> Any:
    """A new timing that is at ``fraction`` (0 … 1 of the path) at ``frame`` (module doc)."""
    f = validate.finite(frame, "frame")
    s = validate.finite(fraction, "fraction")
    if not 0.0 <= s <= 1.0:
        raise ValueError(f"fraction: expected 0 … 1 of the path, got {s!r}")
    if isinstance(timing, TrackTiming):
        track = timing.track.copy()
        track.insert_key(f, s)
        return TrackTiming(track)
    if isinstance(timing, PairTiming):
        raise ValueError(
            "timing: position-time pairs are retimed by their pairs' frames (the ease view)"
        )
    if not isinstance(timing, EaseTiming):
        raise ValueError(f"timing: expected an ease or a distance-time track, got {timing!r}")
    start, end = timing.frame_range
    if not start < f < end:
        raise ValueError(
            f"frame: {f:g} is not inside the ease ({start:g} … {end:g}); the object rests there"
        )
    target = min(max(s, _EDGE), 1.0 - _EDGE)
    kind, params = timing.kind, tuple(timing.params.values())
    if kind in FAMILY_OF:
        kind, params = FAMILY_OF[kind]
    names = _NAMES[kind]

    def at(p: np.ndarray) -> float:
        ease = EaseTiming(kind, start, end, **dict(zip(names, p.tolist(), strict=True)))
        return float(ease.evaluate(f))

    solved = _least_change(at, np.array(params, dtype=np.float64), target)
    if solved is not None:
        return EaseTiming(kind, start, end, **dict(zip(names, solved.tolist(), strict=True)))
    return _through_track(timing, f, s)


def fraction_nearest(
    motion: PathMotion, samples_u: ArrayLike, samples_xy: ArrayLike, point: ArrayLike
) -> float:
    """The arc-length fraction (0 … 1) of the path point nearest a 2-D ``point``: the nearest
    point of the drawn polyline (``samples_xy`` (N, 2), the path at parameters ``samples_u``;
    segments with a non-finite end are left out), its parameter interpolated along its segment,
    measured by the path's arc-length table."""
    u = np.asarray(samples_u, dtype=np.float64).reshape(-1)
    xy = np.asarray(samples_xy, dtype=np.float64)
    at = np.asarray(point, dtype=np.float64).reshape(-1)
    if xy.ndim != 2 or xy.shape != (u.size, 2):
        raise ValueError(
            f"samples_xy: expected ({u.size}, 2) points, one per parameter, got {xy.shape}"
        )
    if at.shape != (2,) or not np.isfinite(at).all():
        raise ValueError(f"point: expected 2 finite numbers, got {point!r}")
    good = np.isfinite(xy).all(axis=1) & np.isfinite(u)
    if not good.any():
        raise ValueError("samples_xy: no drawn sample of the path is finite (all behind the eye?)")
    if u.size == 1 or not (good[:-1] & good[1:]).any():
        index = int(np.flatnonzero(good)[np.argmin(np.hypot(*(xy[good] - at).T))])
        best_u = float(u[index])
    else:
        a, b = xy[:-1], xy[1:]
        ab = b - a
        length2 = np.einsum("ij,ij->i", ab, ab)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(length2 > 0.0, np.einsum("ij,ij->i", at - a, ab) / length2, 0.0)
        t = np.clip(np.nan_to_num(t), 0.0, 1.0)
        distance = np.hypot(*(a + t[:, np.newaxis] * ab - at).T)
        distance[~(good[:-1] & good[1:])] = np.inf
        j = int(np.argmin(distance))
        best_u = float(u[j] + t[j] * (u[j + 1] - u[j]))
    length = motion.length
    if not length > 0.0:
        return 0.0
    return float(np.clip(float(motion.table.length_at(best_u)) / length, 0.0, 1.0))


def _inside(p: np.ndarray) -> np.ndarray:
    """The nearest parameters with 0 ≤ first ≤ second ≤ 1."""
    a, b = np.clip(p, 0.0, 1.0)
    if a > b:
        a = b = 0.5 * (a + b)
    return np.array([a, b])


def _gradient(at: Any, p: np.ndarray) -> np.ndarray:
    """∂ at / ∂ p by central differences, one-sided at the edges of 0 ≤ first ≤ second ≤ 1."""
    h = 1e-7
    gradient = np.zeros(2)
    for i in range(2):
        up, down = p.copy(), p.copy()
        up[i] = min(p[i] + h, 1.0)
        down[i] = max(p[i] - h, 0.0)
        if up[0] > up[1]:
            up = p.copy()
        if down[0] > down[1]:
            down = p.copy()
        width = up[i] - down[i]
        if width > 0.0:
            gradient[i] = (at(up) - at(down)) / width
    return gradient


def _meet(at: Any, p: np.ndarray, target: float) -> np.ndarray | None:
    """Gauss–Newton from p onto at(p) = target, each step the least that meets it to first
    order; where an edge of 0 ≤ first ≤ second ≤ 1 holds the step back, the step along that
    edge instead (None if no step gets nearer the target)."""
    p = _inside(p)
    miss = target - at(p)
    for _ in range(_STEPS):
        if abs(miss) <= _TOLERANCE:
            return p
        gradient = _gradient(at, p)
        best: tuple[float, np.ndarray] | None = None
        for direction in (
            gradient,
            gradient * [0.0, 1.0],
            gradient * [1.0, 0.0],
            np.full(2, 0.5 * (gradient[0] + gradient[1])),
        ):
            norm = float(direction @ direction)
            if norm < 1e-24:
                continue
            for scale in _BACKTRACK:  # a curved s(p) or a clipped step: shorter steps
                moved = _inside(p + direction * (scale * miss / norm))
                left = target - at(moved)
                if abs(left) < abs(miss):
                    break
            if abs(left) < abs(miss) and (best is None or abs(left) < abs(best[0])):
                best = (left, moved)
        if best is None:
            return None
        miss, p = best
    return p if abs(miss) <= 1e-8 else None


def _least_change(at: Any, start: np.ndarray, target: float) -> np.ndarray | None:
    """The parameters nearest ``start`` with at(p) = target (None if none is reached): meet the
    target, then slide along it towards ``start`` (the step from p to start with its part
    across the constraint removed, halved until it brings p nearer) while that helps."""
    origin = _inside(start)
    p = _meet(at, origin, target)
    if p is None:
        return None
    for _ in range(_STEPS):
        gradient = _gradient(at, p)
        back = origin - p
        norm = float(gradient @ gradient)
        slide = back - gradient * (float(gradient @ back) / norm) if norm > 0.0 else back
        if float(np.hypot(*slide)) < 1e-9:
            break
        distance = float(np.hypot(*back))
        for scale in (1.0, 0.5, 0.25, 0.125):
            q = _meet(at, p + scale * slide, target)
            if q is not None and float(np.hypot(*(origin - q))) < distance - 1e-12:
                p = q
                break
        else:
            break
    return p


def _through_track(timing: EaseTiming, frame: float, fraction: float) -> TrackTiming:
    """The ease as a distance-time track (auto-clamped keys at its ends and parameter frames,
    as ``convert_timing`` makes one) with a key at frame on the fraction."""
    from core.track import Track  # the track layer sits beside this one; only this needs it

    start, end = timing.frame_range
    inner = {p.frame for p in timing_parameters(timing) if start < p.frame < end}
    frames = np.array(sorted(inner | {start, end}), dtype=np.float64)
    frames = frames[np.concatenate([[True], np.diff(frames) > 1e-6])]
    values = np.asarray(timing.evaluate(frames), dtype=np.float64)
    values[0], values[-1] = 0.0, 1.0
    track = Track.from_keys(frames, values, tangent="auto-clamped")
    track.insert_key(frame, fraction)
    return TrackTiming(track)
