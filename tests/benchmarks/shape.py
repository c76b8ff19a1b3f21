"""Key-frame shape interpolation: a 1,000-point shape with 10 keys evaluated at 1,000 frames.

Run as ``python -m tests.benchmarks.shape``. The keys are closed outlines of 1,000 points (wavy
circles, each turned and grown a little); the pairs have no anchors, so building the
``ShapeKeys`` also searches every cyclic shift for the least travel (timed on its own). Each
interpolation's ``at(frames)`` is timed against the budget of 100 ms; a ratio ≤ 1 meets it. The
CPU time of the process is reported beside the wall time: on a machine shared with other work the
wall time also counts the neighbours.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from core.shape import INTERPOLATIONS, Shape, ShapeKeys
from tests.benchmarks._timing import best_time

POINTS = 1_000
KEYS = 10
FRAMES = 1_000
BUDGET_S = 0.1
REPEATS = 5


def _keys(points: int) -> list[Shape]:
    angles = np.linspace(0.0, 2 * np.pi, points, endpoint=False)
    shapes = []
    for k in range(KEYS):
        radius = 1.0 + 0.1 * k + 0.2 * np.sin((3 + k) * angles + k)
        turn = angles + 0.3 * k
        shapes.append(Shape(np.c_[radius * np.cos(turn), radius * np.sin(turn)], closed=True))
    return shapes


def _best_cpu_time(run: Callable[[], object]) -> float:
    """The shortest CPU time of this process, in seconds, of ``REPEATS`` calls of ``run``."""
    times = []
    for _ in range(REPEATS):
        start = time.process_time()
        run()
        times.append(time.process_time() - start)
    return min(times)


def main(scale: float = 1.0) -> dict:
    """Time building and evaluating at int(1,000 · scale) points and frames; print and return."""
    points = max(8, int(POINTS * scale))
    count = max(2, int(FRAMES * scale))
    shapes = _keys(points)
    key_frames = np.linspace(1.0, 100.0, KEYS)
    frames = np.linspace(1.0, 100.0, count)
    result: dict = {"points": points, "keys": KEYS, "frames": count, "budget_s": BUDGET_S}
    print(f"shape interpolation: {points} points, {KEYS} keys, {count} frames (best of {REPEATS})")
    for interpolation in INTERPOLATIONS:
        start = time.perf_counter()
        keys = ShapeKeys(key_frames, shapes, None, interpolation)
        built_s = time.perf_counter() - start
        evaluate_s = best_time(lambda keys=keys: keys.at(frames), REPEATS)
        cpu_s = _best_cpu_time(lambda keys=keys: keys.at(frames))
        result[interpolation] = {
            "build_s": built_s,
            "evaluate_s": evaluate_s,
            "evaluate_cpu_s": cpu_s,
            "time_ratio_to_budget": evaluate_s / BUDGET_S,
            "cpu_time_ratio_to_budget": cpu_s / BUDGET_S,
        }
        print(
            f"  {interpolation:9s} at(frames) {evaluate_s * 1e3:8.2f} ms wall, "
            f"{cpu_s * 1e3:8.2f} ms CPU (budget {BUDGET_S * 1e3:.0f} ms, ratio "
            f"{evaluate_s / BUDGET_S:.3f} wall, {cpu_s / BUDGET_S:.3f} CPU); "
            f"built in {built_s * 1e3:.1f} ms"
        )
    return result


if __name__ == "__main__":
    main()
