"""The key tools of core.keytools as a slider drags them: restore the before-state, apply.

Targets (issue 13 §4): each tool on 10,000 selected keys at most 50 ms per live step (restore +
apply, as a slider drag re-applies the tool on every step); decimate of a 100,000-key baked curve
at most 1 s, reporting the keys it keeps at tolerance 1e-3. Ratios are against those targets
(below 1 meets them) and, for the two filters, against scipy doing the filtering alone on the
same samples in the same run. Run as ``python -m tests.benchmarks.keytools``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import signal
from scipy.ndimage import gaussian_filter1d

from core import keytools as kt
from core.track import Track
from tests.benchmarks._timing import best_time

SELECTED = 10_000
STEP_TARGET = 0.050  # seconds per live step
DECIMATE_KEYS = 100_000
DECIMATE_TARGET = 1.0  # seconds
TOLERANCE = 1e-3


def _baked(count: int, seed: int = 0, noise: float = 0.01) -> Track:
    """A key on every frame of a wavy curve, with a little noise (what mocap gives) or none (a
    bake of a smooth motion)."""
    rng = np.random.default_rng(seed)
    frames = np.arange(count, dtype=np.float64)
    values = np.sin(frames / 30.0) + 0.3 * np.sin(frames / 7.0) + noise * rng.normal(size=count)
    return Track.from_keys(frames, values)


def _tools(selected: np.ndarray, track: Track) -> dict[str, Callable[[Track], object]]:
    keys = selected
    middle = float(track.frames[len(track) // 2]) + 0.5
    return {
        "breakdown": lambda t: kt.breakdown(t, keys, 0.3),
        "blend_to_neighbour": lambda t: kt.blend_to_neighbour(t, keys, -0.4),
        "blend_to_default": lambda t: kt.blend_to_default(t, keys, 0.4),
        "ease_keys": lambda t: kt.ease_keys(t, keys, 0.2),
        "push_pull": lambda t: kt.push_pull(t, keys, 1.3),
        "blend_offset": lambda t: kt.blend_offset(t, keys, 0.5),
        "scale_average": lambda t: kt.scale_average(t, keys, 0.7),
        "time_offset": lambda t: kt.time_offset(t, keys, 3.5),
        "smooth": lambda t: kt.smooth(t, keys, 2.0),
        "butterworth": lambda t: kt.butterworth(t, keys, 0.1, 4),
        "mirror_values": lambda t: kt.mirror_values(t, keys, 0.5),
        "retime": lambda t: kt.retime(t, keys, float(t.frames[keys[0]]), 1.1),
        "reverse_time": lambda t: kt.reverse_time(t, keys),
        "pin_curve": lambda t: kt.pin_curve(t, middle, 0.25),
    }


def main(scale: float = 1.0) -> dict:
    """Time every tool's live step and the big decimation; print and return the figures."""
    selected = max(10, round(SELECTED * scale))
    track = _baked(selected + 200)
    keys = np.arange(100, 100 + selected)
    before = track.copy()
    repeats = 7 if scale >= 0.5 else 3
    results: dict = {"selected_keys": selected, "tools": {}}
    print(f"key tools: one live step (restore + apply) on {selected:,} selected keys")
    for name, tool in _tools(keys, track).items():
        live = track.copy()

        def step(live: Track = live, tool: Callable[[Track], object] = tool) -> None:
            live.restore(before)
            tool(live)

        seconds = best_time(step, repeats)
        results["tools"][name] = {"step_ms": seconds * 1e3, "target_ratio": seconds / STEP_TARGET}
        print(f"  {name:20s} {seconds * 1e3:8.2f} ms   ratio to 50 ms {seconds / STEP_TARGET:5.2f}")
    euler = [_baked(selected, seed) for seed in (1, 2, 3)]
    for t in euler:
        t.set_keys(np.arange(len(t)), values=t.values * 200.0)
    snapshots = [t.copy() for t in euler]

    def euler_step() -> None:
        for t, snap in zip(euler, snapshots, strict=True):
            t.restore(snap)
        kt.euler_filter(euler)

    seconds = best_time(euler_step, repeats)
    results["tools"]["euler_filter"] = {
        "step_ms": seconds * 1e3,
        "target_ratio": seconds / STEP_TARGET,
    }
    ratio = seconds / STEP_TARGET
    print(f"  {'euler_filter (×3)':20s} {seconds * 1e3:8.2f} ms   ratio to 50 ms {ratio:5.2f}")

    # The filters against scipy filtering the same samples (the sampling is ours in both).
    samples = np.asarray(track.evaluate(np.arange(-20.0, selected + 220.0)))
    kernel_ours = best_time(lambda: np.convolve(samples, kt.gaussian_kernel(2.0), "valid"), repeats)
    kernel_scipy = best_time(lambda: gaussian_filter1d(samples, 2.0), repeats)
    sections = kt.butterworth_sections(4, 0.1)
    sos = signal.butter(4, 0.2, output="sos")
    filt_ours = best_time(lambda: kt.zero_phase_filter(sections, samples), repeats)
    filt_scipy = best_time(lambda: signal.sosfiltfilt(sos, samples), repeats)
    results["filters"] = {
        "gaussian_ratio_vs_scipy": kernel_ours / kernel_scipy,
        "butterworth_ratio_vs_scipy": filt_ours / filt_scipy,
    }
    print(
        f"  filtering alone vs scipy: gaussian {kernel_ours / kernel_scipy:5.2f}×, "
        f"zero-phase Butterworth {filt_ours / filt_scipy:5.2f}× (sosfiltfilt)"
    )

    count = max(1_000, round(DECIMATE_KEYS * scale))
    baked = _baked(count, noise=0.0)
    baked.evaluate(1.0)
    kept: list[int] = []

    def decimate() -> None:
        work = baked.copy()
        kt.decimate(work, tolerance=TOLERANCE)
        kept.append(len(work))

    seconds = best_time(decimate, 3 if scale >= 0.5 else 2)
    results["decimate"] = {
        "keys": count,
        "kept": kept[-1],
        "seconds": seconds,
        "target_ratio": seconds / DECIMATE_TARGET,
    }
    print(
        f"  decimate {count:,} baked keys at tolerance {TOLERANCE:g}: {seconds:6.3f} s, "
        f"kept {kept[-1]:,} keys   ratio to 1 s {seconds / DECIMATE_TARGET:5.2f}"
    )
    return results


if __name__ == "__main__":
    main()
