"""PiecewiseCubic.evaluate against scipy's PPoly on the same polynomial (random and sorted u).

Target (design.md §6): at most 1.5× PPoly's time on 1e6 unsorted samples over 1,000 3-D segments.
Run as ``python -m tests.benchmarks.cubic_evaluation``.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from scipy.interpolate import PPoly

from core.cubic import PiecewiseCubic

SAMPLES = 1_000_000
SEGMENTS = 1_000
DIM = 3


def _race(runs: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    """Best time of each run, interleaving them so that machine noise hits all alike."""
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(repeats):
        for name, run in runs.items():
            start = time.perf_counter()
            run()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


def main(scale: float = 1.0) -> dict:
    """Time both evaluators on SAMPLES × scale samples; print and return times, ratios, errors."""
    samples = max(1, round(SAMPLES * scale))
    rng = np.random.default_rng(0)
    curve = PiecewiseCubic(rng.normal(size=(SEGMENTS, 4, DIM)))
    reference = PPoly(np.moveaxis(curve.coefficients, 1, 0).copy(), np.arange(SEGMENTS + 1.0))
    shuffled = rng.uniform(0.0, SEGMENTS, samples)
    queries = {"random": shuffled, "sorted": np.sort(shuffled)}
    repeats = 9 if samples >= 100_000 else 25
    results: dict = {"samples": samples, "segments": SEGMENTS, "dim": DIM}
    print(f"PiecewiseCubic vs scipy PPoly: {samples:,} samples, {SEGMENTS:,} segments, {DIM}-D")
    for name, u in queries.items():
        times = _race(
            {"ours": lambda u=u: curve.evaluate(u), "ppoly": lambda u=u: reference(u)}, repeats
        )
        ours, theirs = times["ours"], times["ppoly"]
        error = float(np.abs(curve.evaluate(u) - reference(u)).max())
        results[name] = {
            "ours_s": ours,
            "ppoly_s": theirs,
            "ratio": ours / theirs,
            "max_abs_difference": error,
        }
        print(
            f"  {name:6s}  ours {ours * 1e3:8.2f} ms   PPoly {theirs * 1e3:8.2f} ms   "
            f"ratio {ours / theirs:5.2f}   max |diff| {error:.1e}"
        )
    return results


if __name__ == "__main__":
    main()
