"""Slerp between two fixed unit quaternions at 1e6 parameters: ours against scipy's Slerp.

Run as ``python -m tests.benchmarks.slerp``. scipy's Slerp is built once, outside the timing, and
only its evaluation call is timed; so is only our ``slerp`` call. Accuracy is the largest angle
between the two results taken as rotations.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from core.quaternion import Quaternion, angular_distance, slerp
from tests.benchmarks._timing import best_time

SAMPLES = 1_000_000
REPEATS = 7


def main(scale: float = 1.0) -> dict:
    """Time both slerps on int(1e6 · scale) samples (at least 2), print and return the figures."""
    n = max(2, int(SAMPLES * scale))
    q1 = Quaternion.from_axis_angle([1.0, 2.0, 3.0], 0.7)
    q2 = Quaternion.from_axis_angle([-2.0, 0.5, 1.0], 2.6)
    u = np.linspace(0.0, 1.0, n)
    keys = Rotation.from_quat(np.array([q1.to_active(), q2.to_active()]), scalar_first=True)
    reference = Slerp([0.0, 1.0], keys)

    ours_s = best_time(lambda: slerp(q1, q2, u), REPEATS)
    scipy_s = best_time(lambda: reference(u), REPEATS)

    ours = slerp(q1, q2, u)
    theirs = reference(u).as_quat(scalar_first=True) * np.array([1.0, -1.0, -1.0, -1.0])
    max_angle = float(np.max(angular_distance(ours, theirs)))

    result = {
        "samples": n,
        "ours_s": ours_s,
        "scipy_s": scipy_s,
        "ours_ns_per_sample": 1e9 * ours_s / n,
        "scipy_ns_per_sample": 1e9 * scipy_s / n,
        "time_ratio_ours_to_scipy": ours_s / scipy_s,
        "speedup_vs_scipy": scipy_s / ours_s,
        "max_angle_difference_rad": max_angle,
    }
    print(f"slerp, {n} samples between two fixed unit quaternions (best of {REPEATS})")
    print(f"  ours  {ours_s * 1e3:9.2f} ms  {result['ours_ns_per_sample']:7.1f} ns/sample")
    print(f"  scipy {scipy_s * 1e3:9.2f} ms  {result['scipy_ns_per_sample']:7.1f} ns/sample")
    print(
        f"  ratio our time / scipy time: {result['time_ratio_ours_to_scipy']:.3f}"
        f" (target ≤ 1; scipy is {result['speedup_vs_scipy']:.1f}× slower)"
    )
    print(f"  max angle between the results: {max_angle:.3g} rad")
    return result


if __name__ == "__main__":
    main()
