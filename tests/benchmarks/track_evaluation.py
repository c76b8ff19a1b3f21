"""Track.evaluate on a 1,000-key Bézier track against scipy's PPoly on a cubic of the same size.

Targets, 1e6 sorted frames: at most 3× PPoly's time when every handle sits at a third of its
interval (x(u) is linear: no solve; issue 3, §7); at most 2× with Blender's auto-clamped handles on
unevenly spaced keys (x(u) = t solved per sample), the same with continuous-acceleration
auto-clamped handles, and at most 4× with arbitrary free handles (issue 12, §5); error at most 1e-9
in value against a bisection reference on a subsample.
Run as ``python -m tests.benchmarks.track_evaluation``.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from scipy.interpolate import PPoly

from core.track import KEY_SNAP, Track

SAMPLES = 1_000_000
KEYS = 1_000
CHECKED = 20_000  # samples compared with the bisection reference


def _race(runs: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    """Best time of each run, interleaving them so that machine noise hits all alike."""
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(repeats):
        for name, run in runs.items():
            start = time.perf_counter()
            run()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


def _keys(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    frames = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 2.0, KEYS - 1))])
    values = rng.normal(size=KEYS)
    slopes = rng.normal(size=KEYS)
    return frames, values, slopes


def _thirds(frames: np.ndarray, values: np.ndarray, slopes: np.ndarray) -> Track:
    """Free handles a third of the way to each neighbour along the key's slope: a Hermite cubic."""
    gaps = np.diff(frames)
    before = np.concatenate([[gaps[0]], gaps]) / 3.0
    after = np.concatenate([gaps, [gaps[-1]]]) / 3.0
    left = np.column_stack([frames - before, values - slopes * before])
    right = np.column_stack([frames + after, values + slopes * after])
    return Track.from_keys(frames, values, tangent="free", left=left, right=right)


def _free(rng: np.random.Generator, frames: np.ndarray, values: np.ndarray) -> Track:
    """Free handles of random frame reach (up to the whole interval) and random direction."""
    gaps = np.diff(frames)
    before = np.concatenate([[gaps[0]], gaps]) * rng.uniform(0.0, 1.0, KEYS)
    after = np.concatenate([gaps, [gaps[-1]]]) * rng.uniform(0.0, 1.0, KEYS)
    rise_before = rng.normal(scale=2.0, size=KEYS)
    rise_after = rng.normal(scale=2.0, size=KEYS)
    left = np.column_stack([frames - before, values - rise_before])
    right = np.column_stack([frames + after, values + rise_after])
    return Track.from_keys(frames, values, tangent="free", left=left, right=right)


def _auto_clamped(frames: np.ndarray, values: np.ndarray, smoothing: str = "none") -> Track:
    """Blender's default handles on the unevenly spaced keys: classic ones make x(u) non-linear
    (solved per sample); continuous-acceleration ones sit at thirds of each gap."""
    return Track.from_keys(frames, values, tangent="auto-clamped", smoothing=smoothing)


def _hermite_ppoly(frames: np.ndarray, values: np.ndarray, slopes: np.ndarray) -> PPoly:
    """The cubic Hermite interpolant as PPoly: the same curve as the thirds track."""
    h = np.diff(frames)
    secant = np.diff(values) / h
    m0, m1 = slopes[:-1], slopes[1:]
    c = np.empty((4, KEYS - 1))
    c[0] = (m0 + m1 - 2.0 * secant) / h**2
    c[1] = (3.0 * secant - 2.0 * m0 - m1) / h
    c[2] = m0
    c[3] = values[:-1]
    return PPoly(c, frames)


def _bisection_reference(track: Track, t: np.ndarray) -> np.ndarray:
    """Values by 200 halvings of x(u) = t in u and de Casteljau in y: independent of Track."""
    f = track.frames
    seg = np.clip(np.searchsorted(f, t, side="right") - 1, 0, f.size - 2)
    p0 = np.column_stack([f[seg], track.values[seg]])
    h0 = track.right_handles[seg]
    h1 = track.left_handles[seg + 1]
    p1 = np.column_stack([f[seg + 1], track.values[seg + 1]])

    def point(u: np.ndarray, axis: int) -> np.ndarray:
        w = u[:, None]
        a, b, c = p0 + w * (h0 - p0), h0 + w * (h1 - h0), h1 + w * (p1 - h1)
        d, e = a + w * (b - a), b + w * (c - b)
        return (d + w * (e - d))[:, axis]

    low, high = np.zeros_like(t), np.ones_like(t)
    for _ in range(200):
        middle = 0.5 * (low + high)
        below = point(middle, 0) < t
        low, high = np.where(below, middle, low), np.where(below, high, middle)
    return point(0.5 * (low + high), 1)


def _off_keys(frames: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Mask of frames at least KEY_SNAP from every key (nearer ones snap to the key's value)."""
    at = np.clip(np.searchsorted(frames, t), 1, frames.size - 1)
    gap = np.minimum(np.abs(t - frames[at - 1]), np.abs(t - frames[at]))
    return gap >= KEY_SNAP


def main(scale: float = 1.0) -> dict:
    """Time Track.evaluate and PPoly on SAMPLES × scale sorted frames; print and return figures."""
    samples = max(1, round(SAMPLES * scale))
    rng = np.random.default_rng(0)
    frames, values, slopes = _keys(rng)
    tracks = {
        "thirds": _thirds(frames, values, slopes),
        "auto-clamped": _auto_clamped(frames, values),
        "cont-accel": _auto_clamped(frames, values, "continuous-acceleration"),
        "free": _free(rng, frames, values),
    }
    reference = _hermite_ppoly(frames, values, slopes)
    t = np.sort(rng.uniform(frames[0], frames[-1], samples))
    repeats = 15 if samples >= 100_000 else 25
    results: dict = {"samples": samples, "keys": KEYS}
    print(f"Track.evaluate vs scipy PPoly: {samples:,} sorted frames, {KEYS:,} keys")
    for name, track in tracks.items():
        track.evaluate(t[:10])  # builds the segment tables once, as after an edit
        times = _race(
            {"track": lambda tr=track: tr.evaluate(t), "ppoly": lambda: reference(t)}, repeats
        )
        ours, theirs = times["track"], times["ppoly"]
        values_out = track.evaluate(t)
        checked = rng.choice(samples, size=min(CHECKED, samples), replace=False)
        checked = checked[_off_keys(frames, t[checked])]
        exact = _bisection_reference(track, t[checked])
        error = float(np.abs(values_out[checked] - exact).max(initial=0.0))
        entry = {"track_s": ours, "ppoly_s": theirs, "ratio": ours / theirs, "max_error": error}
        if name == "thirds":
            off = _off_keys(frames, t)
            difference = np.abs(values_out[off] - reference(t[off]))
            entry["max_difference_vs_ppoly"] = float(difference.max(initial=0.0))
        results[name] = entry
        print(
            f"  {name:14s}  track {ours * 1e3:8.2f} ms   PPoly {theirs * 1e3:8.2f} ms   "
            f"ratio {ours / theirs:5.2f}   max error vs bisection {error:.1e}"
        )
    return results


if __name__ == "__main__":
    main()
