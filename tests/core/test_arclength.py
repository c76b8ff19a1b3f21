"""ArcLengthTable against the lecture's table, closed-form arc lengths and scipy's quad."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from core.arclength import LECTURE_TABLE, ArcLengthTable
from core.cubic import PiecewiseCubic
from core.curve import Curve, as_parameter
from core.splines import bezier_chain, catmull_rom, linear

LECTURE_U = [0.05 * i for i in range(21)]
LECTURE_S = [0.000, 0.080, 0.150, 0.230, 0.320, 0.400, 0.500, 0.600, 0.720, 0.800, 0.860,
             0.900, 0.920, 0.932, 0.944, 0.959, 0.972, 0.984, 0.994, 0.998, 1.000]  # fmt: skip


# --- oracle curves ----------------------------------------------------------------------------


class SpiralCircle:
    """Circle of radius r traced with angle 2π·u² (non-constant speed): G(u) = 2πr·u²."""

    def __init__(self, radius: float = 2.0) -> None:
        self.radius = radius

    @property
    def domain(self) -> tuple[float, float]:
        return (0.0, 1.0)

    def evaluate(self, u, n=0):
        t, scalar = as_parameter(u)
        angle = 2.0 * np.pi * t**2
        rate = 4.0 * np.pi * t
        if n == 0:
            out = self.radius * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
        elif n == 1:
            out = self.radius * rate[:, None] * np.stack([-np.sin(angle), np.cos(angle)], axis=-1)
        else:
            raise ValueError(f"n: this test curve has derivatives 0 and 1 only, got {n}")
        return out[0] if scalar else out


class Parabola:
    """(u, u²) on [-1, 2]: speed √(1 + 4u²) ≥ 1, arc length in closed form."""

    @property
    def domain(self) -> tuple[float, float]:
        return (-1.0, 2.0)

    def evaluate(self, u, n=0):
        t, scalar = as_parameter(u)
        if n == 0:
            out = np.stack([t, t**2], axis=-1)
        elif n == 1:
            out = np.stack([np.ones_like(t), 2.0 * t], axis=-1)
        else:
            raise ValueError(f"n: this test curve has derivatives 0 and 1 only, got {n}")
        return out[0] if scalar else out

    @staticmethod
    def length(u):
        def primitive(t):
            return t * np.sqrt(1.0 + 4.0 * t**2) / 2.0 + np.arcsinh(2.0 * t) / 4.0

        return primitive(np.asarray(u, dtype=float)) - primitive(-1.0)


def cusp_cubic(c: float) -> PiecewiseCubic:
    """((u − c)³, (u − c)²) on [0, 1]: the speed |u − c|·√(9(u − c)² + 4) vanishes at u = c."""
    return PiecewiseCubic(
        [[[1.0, 0.0], [-3.0 * c, 1.0], [3.0 * c * c, -2.0 * c], [-(c**3), c * c]]]
    )


def cusp_length(c: float, u):
    def primitive(t):
        return np.sign(t) * ((9.0 * t * t + 4.0) ** 1.5 - 8.0) / 27.0

    return primitive(np.asarray(u, dtype=float) - c) - primitive(-c)


def speed(curve: Curve, u: float) -> float:
    return float(np.linalg.norm(curve.evaluate(u, 1)))


def quad_length(curve: Curve, u: float, cusps: tuple[float, ...] = ()) -> float:
    """Oracle: scipy quad of the speed from the domain start to u, split at unit joints."""
    u0 = curve.domain[0]
    edges = sorted({u0, u, *(k for k in range(math.ceil(u0), math.ceil(u)) if k > u0)})
    total = 0.0
    for a, b in itertools.pairwise(edges):
        inside = [p for p in cusps if a < p < b] or None
        value, _ = quad(
            lambda t: speed(curve, t), a, b, epsabs=1e-13, epsrel=1e-13, limit=500, points=inside
        )
        total += value
    return total


class SegmentOracle:
    """quad_length for many u on one PiecewiseCubic: whole segments once, then one partial each."""

    def __init__(self, curve: PiecewiseCubic) -> None:
        self.curve = curve
        lengths = [self._partial(k, 1.0) for k in range(curve.segment_count)]
        self.starts = np.concatenate([[0.0], np.cumsum(lengths)])

    def _partial(self, k: int, t: float) -> float:
        value, _ = quad(
            lambda x: speed(self.curve, k + x), 0.0, t, epsabs=1e-13, epsrel=1e-13, limit=500
        )
        return value

    def __call__(self, u: float) -> float:
        k = min(int(u), self.curve.segment_count - 1)
        return float(self.starts[k] + self._partial(k, u - k))


def random_catmull_rom(seed: int, count: int = 10, dim: int = 3) -> PiecewiseCubic:
    rng = np.random.default_rng(seed)
    return catmull_rom(np.cumsum(rng.normal(size=(count, dim)), axis=0))


@pytest.fixture(scope="module")
def lecture() -> ArcLengthTable:
    return ArcLengthTable(LECTURE_U, LECTURE_S)


@pytest.fixture(scope="module")
def wiggly() -> tuple[PiecewiseCubic, ArcLengthTable]:
    curve = random_catmull_rom(7)
    return curve, ArcLengthTable.from_curve(curve, tolerance=1e-9)


# --- a table of given samples (the lecture) ---------------------------------------------------


def test_lecture_table_interpolates_0_73_to_0_953(lecture):
    assert lecture.length_at(0.73) == pytest.approx(0.953, abs=1e-12)


def test_lecture_nearest_lookup_rounds_0_73_to_entry_15(lecture):
    assert lecture.nearest_length(0.73) == 0.959


def test_lecture_constant_is_the_lecture_table():
    np.testing.assert_allclose(LECTURE_TABLE[0], LECTURE_U, atol=1e-15)
    assert LECTURE_TABLE[1] == tuple(LECTURE_S)
    assert ArcLengthTable(*LECTURE_TABLE).length_at(0.73) == pytest.approx(0.953, abs=1e-12)


def test_table_reproduces_its_entries_both_ways(lecture):
    np.testing.assert_allclose(lecture.length_at(LECTURE_U), LECTURE_S, atol=1e-15)
    np.testing.assert_allclose(lecture.u_at_length(LECTURE_S), LECTURE_U, atol=1e-15)
    np.testing.assert_allclose(lecture.nearest_length(LECTURE_U), LECTURE_S, atol=0)
    assert lecture.total_length == 1.0


def test_table_inverse_interpolates_linearly_between_entries(lecture):
    assert lecture.u_at_length(0.953) == pytest.approx(0.73, abs=1e-12)
    # Between entries 8 (0.40, 0.720) and 9 (0.45, 0.800).
    assert lecture.u_at_length(0.74) == pytest.approx(0.40 + 0.05 * 0.25, abs=1e-12)


@settings(deadline=None)
@given(st.floats(0.0, 1.0))
def test_table_inverse_undoes_the_lookup(u):
    table = ArcLengthTable(LECTURE_U, LECTURE_S)
    assert table.u_at_length(table.length_at(u)) == pytest.approx(u, abs=1e-12)


def test_flat_stretch_inverts_to_its_smallest_u():
    table = ArcLengthTable([0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 0.0, 1.0, 1.0, 2.0])
    assert table.u_at_length(0.0) == 0.0
    assert table.u_at_length(1.0) == 2.0
    assert table.u_at_length(1.5) == 3.5
    assert table.u_at_length(0.5) == 1.5


def test_nearest_lookup_on_uneven_entries_takes_the_nearest_and_ties_go_later():
    table = ArcLengthTable([0.0, 1.0, 4.0], [0.0, 0.5, 2.0])
    assert table.nearest_length(2.4) == 0.5
    assert table.nearest_length(2.5) == 2.0
    assert table.nearest_length(0.4) == 0.0
    np.testing.assert_array_equal(table.nearest_length([0.6, 3.9]), [0.5, 2.0])


def test_out_of_range_queries_are_clamped_to_the_ends(lecture):
    assert lecture.length_at(-0.5) == 0.0
    assert lecture.length_at(1.5) == 1.0
    assert lecture.nearest_length(7.0) == 1.0
    assert lecture.u_at_length(-1.0) == 0.0
    assert lecture.u_at_length(3.0) == 1.0
    assert lecture.advance(0.9, 5.0) == 1.0
    assert lecture.advance(0.1, -5.0) == 0.0


def test_advance_moves_by_the_distance_forward_and_back(lecture):
    forward = lecture.advance(0.5, 0.1)
    assert forward == pytest.approx(lecture.u_at_length(0.96), abs=1e-12)
    assert lecture.length_at(forward) - lecture.length_at(0.5) == pytest.approx(0.1, abs=1e-12)
    assert lecture.advance(forward, -0.1) == pytest.approx(0.5, abs=1e-12)


def test_scalars_give_floats_and_arrays_give_arrays(lecture):
    for value in (
        lecture.length_at(0.3),
        lecture.nearest_length(0.3),
        lecture.u_at_length(0.3),
        lecture.advance(0.3, 0.1),
        lecture.length_at(np.float64(0.3)),
    ):
        assert type(value) is float
    assert lecture.length_at([0.1, 0.2, 0.3]).shape == (3,)
    assert lecture.u_at_length(np.array([0.1])).shape == (1,)
    assert lecture.nearest_length([0.1, 0.2]).shape == (2,)
    assert lecture.advance([0.1, 0.2], 0.1).shape == (2,)
    assert lecture.advance(0.1, [0.1, 0.2, 0.3]).shape == (3,)
    np.testing.assert_allclose(
        lecture.advance([0.1, 0.5], [0.2, -0.2]),
        [lecture.advance(0.1, 0.2), lecture.advance(0.5, -0.2)],
    )


def test_bad_query_arguments_are_rejected(lecture):
    with pytest.raises(ValueError, match="u"):
        lecture.length_at([[0.1, 0.2]])
    with pytest.raises(ValueError, match="s: expected finite"):
        lecture.u_at_length(np.nan)
    with pytest.raises(ValueError, match="ds"):
        lecture.advance([0.1, 0.2], [0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="count"):
        lecture.u_at_equal_lengths(1)


@pytest.mark.parametrize(
    ("u", "s", "message"),
    [
        (
            [0.0, 0.5, 0.5, 1.0],
            [0.0, 0.1, 0.2, 0.3],
            r"u_samples\[2\]: expected strictly increasing",
        ),
        ([0.0, 0.6, 0.5], [0.0, 0.1, 0.2], r"u_samples\[2\]: expected strictly increasing"),
        ([0.0, 0.5, 1.0], [0.0, 0.3, 0.2], r"s_samples\[2\]: expected non-decreasing"),
        ([0.0, 0.5, 1.0], [0.1, 0.3, 0.4], r"s_samples\[0\]: expected 0"),
        ([0.0, 0.5, 1.0], [0.0, 0.3], r"s_samples: expected as many entries as u_samples \(3\)"),
        ([0.0], [0.0], r"u_samples: expected a 1-D sequence of at least 2"),
        ([[0.0, 1.0]], [[0.0, 1.0]], r"u_samples: expected a 1-D sequence"),
        ([0.0, np.nan], [0.0, 1.0], r"u_samples\[1\]: expected a finite number"),
        ([0.0, 1.0], [0.0, np.inf], r"s_samples\[1\]: expected a finite number"),
    ],
)
def test_bad_tables_are_rejected(u, s, message):
    with pytest.raises(ValueError, match=message):
        ArcLengthTable(u, s)


def test_entries_are_read_only_copies():
    u = np.array(LECTURE_U)
    table = ArcLengthTable(u, LECTURE_S)
    u[3] = 99.0
    assert table.breakpoints[3] == pytest.approx(0.15)
    with pytest.raises(ValueError):
        table.breakpoints[0] = 1.0
    with pytest.raises(ValueError):
        table.cumulative_lengths[0] = 1.0
    assert table.tolerance is None


# --- tables built from curves -----------------------------------------------------------------


def test_straight_line_lengths_are_exact():
    curve = linear([[0.0, 0.0], [3.0, 4.0], [3.0, 10.0]])
    table = ArcLengthTable.from_curve(curve)
    assert table.total_length == pytest.approx(11.0, abs=1e-12)
    assert table.length_at(1.5) == pytest.approx(8.0, abs=1e-12)
    assert table.u_at_length(8.0) == pytest.approx(1.5, abs=1e-9)
    assert table.u_at_length(2.5) == pytest.approx(0.5, abs=1e-9)


@pytest.mark.parametrize("fraction", [0.0, 0.1, 0.25, 0.5, 0.9, 1.0])
def test_circle_arc_is_its_fraction_of_the_circumference(fraction):
    circle = SpiralCircle(radius=2.0)
    table = ArcLengthTable.from_curve(circle, tolerance=1e-10)
    circumference = 2.0 * np.pi * 2.0
    assert table.total_length == pytest.approx(circumference, abs=1e-10)
    u = math.sqrt(fraction)
    assert table.length_at(u) == pytest.approx(fraction * circumference, abs=1e-10)
    assert table.u_at_length(fraction * circumference) == pytest.approx(u, abs=1e-9)


def test_equal_length_parameters_split_the_circle_evenly():
    table = ArcLengthTable.from_curve(SpiralCircle(), tolerance=1e-10)
    np.testing.assert_allclose(table.u_at_equal_lengths(5), np.sqrt([0, 0.25, 0.5, 0.75, 1]))


def test_parabola_matches_its_closed_form_length():
    table = ArcLengthTable.from_curve(Parabola(), tolerance=1e-10)
    u = np.linspace(-1.0, 2.0, 301)
    np.testing.assert_allclose(table.length_at(u), Parabola.length(u), rtol=0, atol=1e-10)
    np.testing.assert_allclose(table.u_at_length(Parabola.length(u)), u, rtol=0, atol=1e-10)


@settings(deadline=None)
@given(st.floats(-1.0, 2.0))
def test_curve_inverse_undoes_the_length(u):
    table = ArcLengthTable.from_curve(Parabola(), tolerance=1e-10)
    # Speed ≥ 1, so a length error ≤ tolerance is a parameter error ≤ tolerance.
    assert table.u_at_length(table.length_at(u)) == pytest.approx(u, abs=1e-10)


@pytest.mark.parametrize("c", [0.5, 0.3, 1.0 / 3.0, 0.0, 1.0])
def test_cusp_where_the_speed_vanishes_is_measured_to_tolerance(c):
    curve = cusp_cubic(c)
    table = ArcLengthTable.from_curve(curve, tolerance=1e-10)
    u = np.linspace(0.0, 1.0, 41)
    np.testing.assert_allclose(table.length_at(u), cusp_length(c, u), rtol=0, atol=1e-10)
    for x in (0.2, 0.45, 0.7, 1.0):
        assert table.length_at(x) == pytest.approx(quad_length(curve, x, cusps=(c,)), abs=1e-10)
    np.testing.assert_allclose(table.u_at_length(cusp_length(c, u)), u, rtol=0, atol=1e-5)
    assert np.all(np.abs(table.length_at(table.u_at_length(cusp_length(c, u))) - cusp_length(c, u))
                  <= 1e-10)  # fmt: skip


def test_subdivision_concentrates_at_the_cusp():
    table = ArcLengthTable.from_curve(cusp_cubic(0.3), tolerance=1e-10)
    widths = np.diff(table.breakpoints)
    narrowest = int(np.argmin(widths))
    assert table.breakpoints[narrowest] <= 0.3 + 1e-12
    assert table.breakpoints[narrowest + 1] >= 0.3 - 1e-12 or widths[narrowest + 1] < 1e-3
    assert widths.max() > 100 * widths.min()


def test_bezier_with_coincident_control_points_matches_quad():
    control = [[0.0, 0.0], [0.0, 0.0], [1.0, 2.0], [2.0, 0.0], [3.0, -1.0], [4.0, 1.0], [4.0, 1.0]]
    curve = bezier_chain(control)
    table = ArcLengthTable.from_curve(curve, tolerance=1e-10)
    assert speed(curve, 0.0) == 0.0 and speed(curve, 2.0) == 0.0
    for u in (0.05, 0.5, 1.0, 1.7, 2.0):
        assert table.length_at(u) == pytest.approx(quad_length(curve, u), abs=1e-10)


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("tolerance", [1e-6, 1e-10])
def test_random_catmull_rom_lengths_meet_the_tolerance(seed, tolerance):
    curve = random_catmull_rom(seed)
    table = ArcLengthTable.from_curve(curve, tolerance=tolerance)
    rng = np.random.default_rng(100 + seed)
    u = np.concatenate([rng.uniform(0.0, curve.segment_count, 8), [curve.segment_count]])
    oracle = SegmentOracle(curve)
    truth = np.array([oracle(x) for x in u])
    np.testing.assert_allclose(table.length_at(u), truth, rtol=0, atol=tolerance)
    back = table.u_at_length(truth)
    np.testing.assert_allclose([oracle(x) for x in back], truth, rtol=0, atol=2 * tolerance)


def test_partial_lengths_between_breakpoints_meet_the_tolerance():
    # A path where Gauss-Legendre from the interval's start missed partial lengths by 12×.
    curve = PiecewiseCubic(np.random.default_rng(86).normal(size=(4, 4, 2)))
    table = ArcLengthTable.from_curve(curve, tolerance=1e-7)
    for u in np.linspace(0.05, 0.95, 10):
        assert table.length_at(u) == pytest.approx(quad_length(curve, u), abs=1e-7)


def test_looser_tolerance_needs_fewer_intervals():
    curve = random_catmull_rom(3)
    fine = ArcLengthTable.from_curve(curve, tolerance=1e-11)
    coarse = ArcLengthTable.from_curve(curve, tolerance=1e-3)
    assert coarse.breakpoints.size < fine.breakpoints.size
    assert coarse.tolerance == 1e-3


def test_breakpoints_include_every_segment_joint(wiggly):
    curve, table = wiggly
    assert np.all(np.isin(np.arange(curve.segment_count + 1.0), table.breakpoints))
    assert table.domain == (0.0, float(curve.segment_count))
    assert table.breakpoints.size == table.cumulative_lengths.size
    np.testing.assert_allclose(table.length_at(table.breakpoints), table.cumulative_lengths)


@settings(deadline=None)
@given(st.floats(0.0, 1.0))
def test_curve_length_of_the_inverse_is_the_requested_length(fraction):
    curve = random_catmull_rom(7)
    table = ArcLengthTable.from_curve(curve, tolerance=1e-9)
    s = fraction * table.total_length
    assert table.length_at(table.u_at_length(s)) == pytest.approx(s, abs=1e-9)


def test_lengths_and_inverse_are_monotone(wiggly):
    curve, table = wiggly
    u = np.linspace(0.0, curve.segment_count, 20_001)
    assert np.all(np.diff(table.length_at(u)) >= -1e-12)
    s = np.linspace(0.0, table.total_length, 20_001)
    assert np.all(np.diff(table.u_at_length(s)) >= -1e-12)
    cusp = ArcLengthTable.from_curve(cusp_cubic(0.3), tolerance=1e-10)
    assert np.all(np.diff(cusp.length_at(np.linspace(0.0, 1.0, 20_001))) >= -1e-12)


def test_curve_advance_moves_by_the_distance_forward_and_back(wiggly):
    _, table = wiggly
    u = np.array([0.3, 2.5, 5.0, 6.4])
    forward = table.advance(u, 1.25)
    np.testing.assert_allclose(table.length_at(forward) - table.length_at(u), 1.25, atol=2e-9)
    np.testing.assert_allclose(table.advance(forward, -1.25), u, atol=1e-7)
    assert table.advance(4.0, 1e6) == table.domain[1]
    assert table.advance(4.0, -1e6) == table.domain[0]
    assert table.u_at_length(-3.0) == 0.0
    assert table.u_at_length(table.total_length + 3.0) == pytest.approx(table.domain[1], abs=1e-9)
    assert table.length_at(-2.0) == 0.0
    assert table.length_at(1e3) == table.total_length


def test_curve_nearest_length_is_the_nearest_entry(wiggly):
    _, table = wiggly
    u = 2.3
    nearest = int(np.argmin(np.abs(table.breakpoints - u)))
    assert table.nearest_length(u) == table.cumulative_lengths[nearest]


def test_curve_queries_keep_the_shape_conventions(wiggly):
    _, table = wiggly
    assert type(table.length_at(1.5)) is float
    assert type(table.u_at_length(1.5)) is float
    assert type(table.advance(1.5, 0.5)) is float
    assert table.length_at(np.linspace(0, 3, 7)).shape == (7,)
    assert table.u_at_length(np.linspace(0, 3, 7)).shape == (7,)
    assert table.length_at(np.array([])).shape == (0,)
    assert table.u_at_length(np.array([])).shape == (0,)


def test_large_batches_match_small_ones(wiggly):
    _, table = wiggly
    s = np.linspace(0.0, table.total_length, 20_000)
    np.testing.assert_array_equal(table.u_at_length(s)[::997], table.u_at_length(s[::997]))


def test_zero_length_curve_and_flat_stretches():
    point = ArcLengthTable.from_curve(linear([[1.0, 1.0], [1.0, 1.0]]))
    assert point.total_length == 0.0
    assert point.u_at_length(0.0) == 0.0 and point.length_at(0.7) == 0.0
    pause = ArcLengthTable.from_curve(linear([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 0.0]]))
    assert pause.total_length == pytest.approx(2.0, abs=1e-12)
    assert pause.u_at_length(1.0) == pytest.approx(1.0, abs=1e-9)
    assert pause.u_at_length(1.5) == pytest.approx(2.5, abs=1e-9)


class SpeedJump:
    """(u, 0) up to u = 0.3, then twice as fast: a speed jump off every initial interval edge."""

    @property
    def domain(self) -> tuple[float, float]:
        return (0.0, 1.0)

    def evaluate(self, u, n=0):
        t, scalar = as_parameter(u)
        x = SpeedJump.length(t) if n == 0 else np.where(t < 0.3, 1.0, 2.0)
        out = np.stack([x, np.zeros_like(x)], axis=-1)
        return out[0] if scalar else out

    @staticmethod
    def length(u):
        return np.where(u < 0.3, u, 0.3 + 2.0 * (u - 0.3))


def test_a_speed_jump_inside_an_interval_is_cornered_to_float_resolution():
    table = ArcLengthTable.from_curve(SpeedJump(), tolerance=1e-9)
    u = np.linspace(0.0, 1.0, 101)
    np.testing.assert_allclose(table.length_at(u), SpeedJump.length(u), rtol=0, atol=1e-9)
    assert table.breakpoints.size < 500


class _NoEvaluate:
    domain = (0.0, 1.0)


class _BackwardDomain(Parabola):
    @property
    def domain(self) -> tuple[float, float]:
        return (1.0, 0.0)


@pytest.mark.parametrize("tolerance", [0.0, -1e-9, float("nan"), float("inf"), "tight"])
def test_bad_tolerance_is_rejected(tolerance):
    with pytest.raises(ValueError, match="tolerance"):
        ArcLengthTable.from_curve(Parabola(), tolerance=tolerance)


def test_non_curves_are_rejected():
    with pytest.raises(ValueError, match="curve: expected a Curve"):
        ArcLengthTable.from_curve(_NoEvaluate())  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"curve.domain: expected finite u0 < u1"):
        ArcLengthTable.from_curve(_BackwardDomain())


def test_few_queries_invert_exactly_like_a_batch() -> None:
    # The one-by-one path for a few queries must give the batch (vectorised Newton) bits.
    curve = catmull_rom([[0.0, 0.0], [1.0, 2.0], [3.0, -1.0], [4.0, 0.5], [6.0, 0.0]])
    table = ArcLengthTable.from_curve(curve, tolerance=1e-9)
    total = table.total_length
    s = np.concatenate([[-1.0, 0.0, total, total + 1.0], np.linspace(0.0, total, 997)])
    batch = np.asarray(table.u_at_length(s))
    singles = np.array([table.u_at_length(float(v)) for v in s])
    pairs = np.concatenate([np.asarray(table.u_at_length(s[i : i + 2])) for i in range(0, 1000, 2)])
    assert batch.size > 4
    np.testing.assert_array_equal(singles, batch)
    np.testing.assert_array_equal(pairs, batch[:1000])


@settings(max_examples=60, deadline=None)
@given(
    st.integers(min_value=1, max_value=20),
    st.integers(min_value=1, max_value=6),
    st.integers(min_value=0, max_value=2**32 - 1),
)
def test_series_integral_is_numpys_chebint_bit_for_bit(terms: int, columns: int, seed: int) -> None:
    from core.arclength import _integrated

    series = np.random.default_rng(seed).normal(size=(terms, columns)) * 10.0
    expected = np.polynomial.chebyshev.chebint(series, lbnd=-1.0, axis=0)
    np.testing.assert_array_equal(_integrated(series), expected)


def _inverse_curve(kind: int, seed: int) -> tuple[Curve, tuple[float, ...]]:
    """(curve, its cusps) for the inverse's guarantee: a random Catmull-Rom, a Bézier chain that
    stops at its ends and joints (coincident control points) or a cubic with a cusp."""
    rng = np.random.default_rng(seed)
    if kind == 0:
        return random_catmull_rom(seed, count=int(rng.integers(3, 9))), ()
    if kind == 1:
        points = np.cumsum(rng.normal(size=(7, 2)), axis=0)
        points[1], points[5] = points[0], points[6]  # zero speed at both ends
        points[2] = points[3]  # and at the joint's side
        return bezier_chain(points), ()
    c = float(rng.uniform(0.0, 1.0))
    return cusp_cubic(c), (c,)


@settings(max_examples=40, deadline=None)
@given(
    st.integers(min_value=0, max_value=2),
    st.integers(min_value=0, max_value=2**32 - 1),
    st.sampled_from([1e-6, 1e-9, 1e-11]),
    st.lists(st.floats(0.0, 1.0), min_size=5, max_size=12),
)
def test_inverse_meets_a_hundredth_of_the_tolerance_and_matches_quad(
    kind: int, seed: int, tolerance: float, fractions: list[float]
) -> None:
    # The guess (Hermite on the guide's pieces) only starts Newton: the stop rule is the bound.
    curve, cusps = _inverse_curve(kind, seed)
    table = ArcLengthTable.from_curve(curve, tolerance=tolerance)
    s = np.array(fractions) * table.total_length
    u = np.asarray(table.u_at_length(s))
    assert np.all(np.abs(np.asarray(table.length_at(u)) - s) <= tolerance / 100)
    singles = np.array([table.u_at_length(float(v)) for v in s])
    np.testing.assert_array_equal(singles, u)
    for value, at in zip(s[:4], u[:4], strict=True):
        if value <= tolerance:  # quad cannot integrate so short a span (u ~ 1e-308); G is 0 there
            continue
        truth = quad_length(curve, float(at), cusps=cusps)
        assert truth == pytest.approx(value, abs=tolerance * 1.01 + 1e-12)


def test_inverse_mostly_needs_one_newton_step_on_a_smooth_path(monkeypatch) -> None:
    # The guide's Hermite guess lands within ~1e-6 of a length: one step and one check for
    # nearly all queries (a linear guess on the table's intervals took three or four).
    import core.arclength as arclength

    calls: list[int] = []
    measure = arclength._length_in

    def counted(u, at):
        calls.append(u.size)
        return measure(u, at)

    table = ArcLengthTable.from_curve(random_catmull_rom(11, count=12), tolerance=1e-9)
    monkeypatch.setattr(arclength, "_length_in", counted)
    table.u_at_length(np.linspace(0.0, table.total_length, 1000))
    assert calls[0] == 1000 and len(calls) <= 3 and sum(calls[2:]) <= 50


@pytest.mark.parametrize("seed", [0, 42, 54, 106])
def test_few_queries_invert_like_a_batch_where_the_speed_stops(seed: int) -> None:
    # G' at a stop comes out of the series as ±round-off: both paths cap its guess slope alike.
    curve, _ = _inverse_curve(1, seed)
    table = ArcLengthTable.from_curve(curve, tolerance=1e-6)
    s = np.concatenate([np.random.default_rng(seed + 7).uniform(0, 1, 8), [0.0, 1.0]])
    s *= table.total_length
    batch = np.asarray(table.u_at_length(s))
    np.testing.assert_array_equal([table.u_at_length(float(v)) for v in s], batch)
