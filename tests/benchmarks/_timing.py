"""Timing shared by the benchmark scripts: the best of several runs (least disturbed by noise)."""

from __future__ import annotations

import time
from collections.abc import Callable


def best_time(run: Callable[[], object], repeats: int) -> float:
    """The shortest wall time, in seconds, of ``repeats`` calls of ``run``."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def host_reference(repeats: int = 5) -> float:
    """The best wall time, in milliseconds, of a fixed workload none of this project's code is
    in (scipy's CubicSpline built on 2,000 points and evaluated at 200,000, and a Python loop
    of 300,000 steps): a benchmark prints it before and after its runs, so that figures from
    runs at different times (a shared host's speed drifts) can be compared by it."""
    import numpy as np
    from scipy.interpolate import CubicSpline

    x = np.linspace(0.0, 1.0, 2_000)
    y = np.sin(7.0 * x)
    at = np.linspace(0.0, 1.0, 200_000)

    def work() -> None:
        CubicSpline(x, y)(at)
        total = 0
        for i in range(300_000):
            total += i * i

    return 1e3 * best_time(work, repeats)


def machine() -> str:
    """The machine in a line: processor, logical CPUs, load average."""
    import os
    import platform

    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            names = [
                line.split(":", 1)[1].strip() for line in info if line.startswith("model name")
            ]
        model = names[0] if names else model
    except OSError:
        pass
    try:
        load = "load average " + ", ".join(f"{v:.2f}" for v in os.getloadavg())
    except OSError:
        load = "load average unknown"
    return f"{model}, {os.cpu_count()} logical CPUs, {load}"
