"""Arc-length queries: ``ArcLengthTable`` against ``splines.UnitSpeedAdapter`` on one path.

A 10,000-segment 3-D Catmull-Rom through a random walk (fixed seed). Ours: build the table at
tolerance 1e-9, then 1e5 ``u_at_length`` queries at uniformly random arc lengths. The reference
integrates with scipy ``quad`` on every query (~tens of ms each) and ~10 ms per segment to build,
so it is built on the path's first 100 segments (its build time extrapolated per segment) and
timed on a few dozen queries (its query cost does not depend on the segment count). Both curves are
the same: ``splines.CatmullRom`` with our end tangents as its clamped end conditions (the
positions are compared). Accuracy: our lengths against scipy ``quad`` of the speed; the reference's
positions at an arc length against ours.

Run: ``python -m tests.benchmarks.arc_length``.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable

import numpy as np
import splines
from scipy.integrate import IntegrationWarning, quad

from core.arclength import ArcLengthTable
from core.cubic import PiecewiseCubic
from core.splines import catmull_rom

TOLERANCE = 1e-9


def _best(func: Callable[[], object], repeats: int) -> tuple[float, object]:
    """(best wall time over ``repeats`` runs, last result)."""
    best = math.inf
    result: object = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = func()
        best = min(best, time.perf_counter() - start)
    return best, result


class _QuadOracle:
    """Arc length by scipy ``quad`` of the speed, segment by segment (pure-Python speed)."""

    def __init__(self, curve: PiecewiseCubic) -> None:
        self.rows = curve.coefficients.tolist()
        self.worst_estimate = 0.0
        lengths = [self._segment(k, 1.0) for k in range(curve.segment_count)]
        # Running sums with Neumaier compensation: a plain float sum would add ~1e-10 here.
        total, compensation, starts = 0.0, 0.0, [0.0]
        for length in lengths:
            t = total + length
            if abs(total) >= abs(length):
                compensation += (total - t) + length
            else:
                compensation += (length - t) + total
            total = t
            starts.append(total + compensation)
        self.starts = np.array(starts)

    def _segment(self, k: int, t: float) -> float:
        a, b, c, _ = self.rows[k]

        def speed(x: float) -> float:
            return math.sqrt(
                sum(
                    ((3.0 * ai * x + 2.0 * bi) * x + ci) ** 2
                    for ai, bi, ci in zip(a, b, c, strict=True)
                )
            )

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", IntegrationWarning)
            value, estimate = quad(speed, 0.0, t, epsabs=1e-13, epsrel=1e-13, limit=200)
        self.worst_estimate = max(self.worst_estimate, estimate)
        return value

    def length(self, u: float) -> float:
        k = min(int(u), len(self.rows) - 1)
        return float(self.starts[k] + self._segment(k, u - k))


def main(scale: float = 1.0) -> dict:
    """Time and check both at 10,000 segments × scale and 1e5 queries × scale; print, return."""
    segments = max(8, round(10_000 * scale))
    queries = max(100, round(100_000 * scale))
    reference_segments = min(segments, max(4, round(100 * scale)))
    reference_queries = max(3, round(30 * scale))
    checks = max(20, round(200 * scale))
    repeats = 3

    rng = np.random.default_rng(20240601)
    points = np.cumsum(rng.normal(size=(segments + 1, 3)), axis=0)
    curve = catmull_rom(points)

    build, table = _best(lambda: ArcLengthTable.from_curve(curve, tolerance=TOLERANCE), repeats)
    assert isinstance(table, ArcLengthTable)
    s = rng.uniform(0.0, table.total_length, queries)
    query, u = _best(lambda: table.u_at_length(s), repeats)
    lookup, _ = _best(lambda: table.length_at(u), repeats)

    # The reference, on the first reference_segments segments of the same curve.
    prefix = points[: reference_segments + 1]
    ends = (curve.evaluate(0.0, 1).tolist(), curve.evaluate(float(reference_segments), 1).tolist())
    theirs = splines.CatmullRom(prefix, endconditions=ends)
    grid = np.linspace(0.0, reference_segments, 50 * reference_segments + 1)
    mismatch = float(
        np.max(np.abs(np.array([theirs.evaluate(t) for t in grid]) - curve.evaluate(grid)))
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntegrationWarning)
        start = time.perf_counter()
        adapter = splines.UnitSpeedAdapter(theirs)
        reference_build = (time.perf_counter() - start) * segments / reference_segments
        reach = min(float(adapter.grid[-1]), float(table.length_at(reference_segments)))
        s_reference = rng.uniform(0.0, 0.999 * reach, reference_queries)
        start = time.perf_counter()
        their_positions = adapter.evaluate(s_reference)
        reference_query = (time.perf_counter() - start) / reference_queries
    our_positions = curve.evaluate(table.u_at_length(s_reference))
    reference_position_error = float(
        np.max(np.linalg.norm(their_positions - our_positions, axis=1))
    )
    reference_grid_error = float(
        np.max(
            np.abs(np.array(adapter.grid) - table.length_at(np.arange(reference_segments + 1.0)))
        )
    )

    # Ours against quad: lengths at random u, and the length actually reached by u_at_length.
    oracle = _QuadOracle(curve)
    sample = rng.choice(queries, size=min(checks, queries), replace=False)
    u_random = rng.uniform(0.0, segments, sample.size)
    length_error = max(abs(table.length_at(x) - oracle.length(x)) for x in u_random.tolist())
    inverse_error = max(abs(oracle.length(u[i]) - s[i]) for i in sample.tolist())
    breakpoint_error = float(
        np.max(np.abs(table.length_at(np.arange(segments + 1.0)) - oracle.starts))
    )

    per_query = query / queries
    amortised = per_query + build / queries
    results = {
        "segments": segments,
        "queries": queries,
        "tolerance": TOLERANCE,
        "entries": int(table.breakpoints.size),
        "build_s": build,
        "query_us": per_query * 1e6,
        "length_at_us": lookup / queries * 1e6,
        "amortised_query_us": amortised * 1e6,
        "splines_build_s_extrapolated": reference_build,
        "splines_query_ms": reference_query * 1e3,
        "ratio_without_build": reference_query / per_query,
        "ratio_with_build": reference_query / amortised,
        "curve_mismatch": mismatch,
        "our_length_error": float(length_error),
        "our_inverse_error": float(inverse_error),
        "our_joint_length_error": breakpoint_error,
        "oracle_error_estimate": oracle.worst_estimate,
        "splines_position_error": reference_position_error,
        "splines_joint_length_error": reference_grid_error,
    }
    print(f"arc length: {segments} segments 3-D Catmull-Rom, tolerance {TOLERANCE:g}")
    print(f"  ours     build {build * 1e3:8.1f} ms ({results['entries']} entries)")
    print(
        f"  ours     u_at_length {per_query * 1e6:7.3f} µs/query ({queries} queries), "
        f"{amortised * 1e6:.3f} µs with the build amortised; "
        f"length_at {results['length_at_us']:.3f} µs"
    )
    print(
        f"  splines  build {reference_build:8.1f} s (extrapolated from {reference_segments} "
        f"segments), evaluate(s) {reference_query * 1e3:.2f} ms/query ({reference_queries} queries)"
    )
    print(
        f"  ratio    {results['ratio_without_build']:,.0f}× per query, "
        f"{results['ratio_with_build']:,.0f}× with our build amortised over {queries} queries"
    )
    print(
        f"  accuracy ours vs quad: length_at {length_error:.1e}, G(u_at_length(s)) − s "
        f"{inverse_error:.1e}, joints {breakpoint_error:.1e} (quad's own estimate "
        f"{oracle.worst_estimate:.1e}/segment)"
    )
    print(
        f"           splines vs ours: position at s {reference_position_error:.1e}, "
        f"joint lengths {reference_grid_error:.1e}; curves differ by {mismatch:.1e}"
    )
    return results


if __name__ == "__main__":
    main()
