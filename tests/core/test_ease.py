from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from core.ease import (
    constant_acceleration,
    constant_acceleration_from_frames,
    linear,
    sine,
    sine_cruise,
)

# Breakpoints on a 1/64 grid keep the cases exact and well-conditioned; pairs a ≤ b.
_fraction = st.integers(0, 64).map(lambda k: k / 64)
_ordered = st.tuples(_fraction, _fraction).map(sorted).map(tuple)


def _eases(pair: tuple[float, float]) -> list[tuple[str, object, tuple[float, ...]]]:
    """(name, function of (t, velocity), breakpoints) for every ease, with the given pair."""
    a, b = pair
    return [
        ("linear", lambda t, velocity=False: linear(t, velocity), ()),
        ("sine", lambda t, velocity=False: sine(t, velocity), ()),
        ("sine_cruise", lambda t, velocity=False: sine_cruise(t, a, b, velocity), (a, b)),
        (
            "constant_acceleration",
            lambda t, velocity=False: constant_acceleration(t, a, b, velocity),
            (a, b),
        ),
    ]


def _seed_constant_acceleration(t: np.ndarray, t1: float, t2: float, erratum: bool) -> np.ndarray:
    """The lecture's three distance formulas, literally; erratum=True keeps its v0·t2/2 typo."""
    v0 = 2.0 / (1.0 - t1 + t2)
    first = v0 * (t2 if erratum else t1) / 2.0
    return np.select(
        [t < t1, t <= t2],
        [
            v0 * t**2 / (2.0 * t1) if t1 > 0 else 0 * t,
            v0 * t1 / 2.0 + v0 * (t - t1),
        ],
        first + v0 * (t2 - t1) + (v0 - (v0 / 2.0) * (t - t2) / (1.0 - t2)) * (t - t2),
    )


def test_sine_matches_the_seed_formula_and_its_derivative() -> None:
    t = np.linspace(0.0, 1.0, 101)
    np.testing.assert_allclose(sine(t), (np.sin(t * np.pi - np.pi / 2) + 1) / 2, atol=1e-15)
    np.testing.assert_allclose(sine(t, velocity=True), np.pi / 2 * np.sin(t * np.pi), atol=1e-15)


def test_scalar_gives_float_and_array_gives_array() -> None:
    for name, ease, _ in _eases((0.25, 0.75)):
        assert type(ease(0.3)) is float, name
        assert type(ease(0.3, velocity=True)) is float, name
        out = ease(np.array([0.1, 0.2, 0.9]))
        assert isinstance(out, np.ndarray) and out.shape == (3,) and out.dtype == np.float64, name


def test_times_outside_the_unit_interval_clamp_and_stand_still() -> None:
    t = np.array([-2.0, -1e-9, 1.0 + 1e-9, 5.0])
    for name, ease, _ in _eases((0.2, 0.7)):
        np.testing.assert_array_equal(ease(t), [0.0, 0.0, 1.0, 1.0], err_msg=name)
        np.testing.assert_array_equal(ease(t, velocity=True), 0.0, err_msg=name)
    assert linear(0.0, velocity=True) == 1.0  # one-sided value at the ends themselves
    assert linear(1.0, velocity=True) == 1.0


@settings(deadline=None)
@given(_ordered)
def test_every_ease_starts_at_zero_and_ends_at_exactly_one(pair: tuple[float, float]) -> None:
    for name, ease, _ in _eases(pair):
        assert ease(0.0) == 0.0, name
        assert ease(1.0) == 1.0, name


@settings(deadline=None)
@given(_ordered)
def test_every_ease_is_monotone_non_decreasing(pair: tuple[float, float]) -> None:
    t = np.linspace(0.0, 1.0, 2001)
    for name, ease, _ in _eases(pair):
        s = ease(t)
        assert np.all(np.diff(s) >= 0.0), name
        assert np.all(ease(t, velocity=True) >= 0.0), name


@settings(deadline=None)
@given(_ordered)
def test_position_and_velocity_are_continuous_at_the_breakpoints(
    pair: tuple[float, float],
) -> None:
    delta = 1e-9
    for name, ease, breaks in _eases(pair):
        for b in breaks:
            if not 0.0 < b < 1.0:
                continue
            peak = float(np.max(ease(np.linspace(0, 1, 257), velocity=True)))
            left, right = ease(b - delta), ease(b + delta)
            assert abs(right - left) <= 2.5 * delta * peak, (name, b)
            v_left, v_right = ease(b - delta, velocity=True), ease(b + delta, velocity=True)
            # |s''| ≤ (π/2)·peak/min-phase-width; phases here are ≥ 1/64 wide.
            assert abs(v_right - v_left) <= 2.5 * delta * peak * 64 * np.pi, (name, b)


@settings(deadline=None)
@given(_ordered)
def test_velocity_is_the_derivative_of_distance(pair: tuple[float, float]) -> None:
    h = 1e-6
    t = np.linspace(0.0, 1.0, 401)[1:-1]
    for name, ease, breaks in _eases(pair):
        # Central differences are exact to O(h²·s'''); keep 2h away from the kinks of s''.
        away = np.all([np.abs(t - b) > 2 * h for b in breaks], axis=0) if breaks else t > 0
        tt = t[away]
        numeric = (ease(tt + h) - ease(tt - h)) / (2 * h)
        np.testing.assert_allclose(ease(tt, velocity=True), numeric, atol=2e-5, err_msg=name)


@settings(deadline=None, max_examples=30)
@given(_ordered)
def test_velocity_integrates_to_the_whole_distance(pair: tuple[float, float]) -> None:
    for name, ease, breaks in _eases(pair):
        total, _ = quad(ease, 0.0, 1.0, args=(True,), points=breaks or None)
        assert total == pytest.approx(1.0, abs=1e-10), name


def test_constant_acceleration_fixes_the_seed_erratum_at_t2() -> None:
    t1, t2 = 0.2, 0.6
    t = np.linspace(0.0, 1.0, 1001)
    np.testing.assert_allclose(
        constant_acceleration(t, t1, t2), _seed_constant_acceleration(t, t1, t2, False), atol=1e-14
    )
    at_t2 = constant_acceleration(t2, t1, t2)
    assert constant_acceleration(t2 + 1e-12, t1, t2) == pytest.approx(at_t2, abs=1e-11)
    # The lecture's literal v0·t2/2 jumps at t2 by v0·(t2 − t1)/2 and overshoots 1 at the end.
    typo = _seed_constant_acceleration(np.array([t2, t2 + 1e-12, 1.0]), t1, t2, True)
    v0 = 2 / (1 - t1 + t2)
    assert typo[1] - typo[0] == pytest.approx(v0 * (t2 - t1) / 2)
    assert typo[2] > 1.1


@settings(deadline=None)
@given(_ordered)
def test_constant_acceleration_matches_uniform_motion_by_hand(pair: tuple[float, float]) -> None:
    t1, t2 = pair
    v0 = 2 / (1 - t1 + t2)
    t = np.linspace(0.0, 1.0, 513)
    # Independent closed forms: area under the velocity profile, the last phase from the end.
    expected = np.select(
        [t <= t1, t <= t2],
        [v0 * t**2 / (2 * t1) if t1 > 0 else 0 * t, v0 * (t - t1 / 2)],
        1 - v0 * (1 - t) ** 2 / (2 * (1 - t2)) if t2 < 1 else 1 + 0 * t,
    )
    np.testing.assert_allclose(constant_acceleration(t, t1, t2), expected, atol=1e-14)
    assert float(np.max(constant_acceleration(t, t1, t2, velocity=True))) == pytest.approx(
        v0, rel=1e-2
    )


def test_sine_cruise_is_parents_three_pieces_by_hand() -> None:
    k1, k2 = 0.3, 0.8
    f = k1 * 2 / math.pi + (k2 - k1) + (1 - k2) * 2 / math.pi
    cases = {
        0.15: k1 * 2 / math.pi * (math.sin(0.5 * math.pi / 2 - math.pi / 2) + 1) / f,
        0.5: (k1 * 2 / math.pi + 0.5 - k1) / f,
        0.9: (k1 * 2 / math.pi + k2 - k1 + (1 - k2) * 2 / math.pi * math.sin(0.5 * math.pi / 2))
        / f,
    }
    for t, s in cases.items():
        assert sine_cruise(t, k1, k2) == pytest.approx(s, abs=1e-15)
    assert sine_cruise(0.5, k1, k2, velocity=True) == pytest.approx(1 / f)


def test_degenerate_parameters_reduce_to_simpler_eases() -> None:
    t = np.linspace(0.0, 1.0, 257)
    np.testing.assert_allclose(sine_cruise(t, 0.0, 1.0), t, atol=1e-15)
    np.testing.assert_allclose(constant_acceleration(t, 0.0, 1.0), t, atol=1e-15)
    np.testing.assert_allclose(sine_cruise(t, 0.5, 0.5), sine(t), atol=1e-15)
    np.testing.assert_allclose(sine_cruise(t, 0.0, 0.0), np.sin(t * np.pi / 2), atol=1e-15)
    np.testing.assert_allclose(sine_cruise(t, 1.0, 1.0), 1 - np.cos(t * np.pi / 2), atol=1e-15)
    np.testing.assert_allclose(constant_acceleration(t, 1.0, 1.0), t**2, atol=1e-15)
    np.testing.assert_allclose(constant_acceleration(t, 0.0, 0.0), 2 * t - t**2, atol=1e-15)
    # No cruise: a triangular velocity profile peaking at v0 = 2 at t1 = t2.
    v = constant_acceleration(np.array([0.0, 0.2, 0.4, 0.7, 1.0]), 0.4, 0.4, velocity=True)
    np.testing.assert_allclose(v, [0.0, 1.0, 2.0, 1.0, 0.0], atol=1e-15)
    assert constant_acceleration(0.0, 0.0, 0.5, velocity=True) == pytest.approx(2 / 1.5)


@pytest.mark.parametrize(
    ("first", "second"), [(0.6, 0.4), (-0.1, 0.5), (0.2, 1.5), (math.nan, 0.5), (0.1, math.inf)]
)
def test_bad_breakpoints_are_rejected_by_name(first: float, second: float) -> None:
    with pytest.raises(ValueError, match="k1, k2"):
        sine_cruise(0.5, first, second)
    with pytest.raises(ValueError, match="t1, t2"):
        constant_acceleration(0.5, first, second)


def test_bad_times_are_rejected() -> None:
    with pytest.raises(ValueError, match="t: expected finite"):
        sine(np.array([0.1, np.nan]))
    with pytest.raises(ValueError, match="t: expected a scalar or a 1-D"):
        linear(np.zeros((2, 2)))


def test_lecture_problem_frames_give_the_breakpoints() -> None:
    # At rest at frame 22, fastest at 34, stopped at 67.
    t1, t2 = constant_acceleration_from_frames(22, 34, 34, 67)
    assert t1 == pytest.approx(12 / 45) and t2 == pytest.approx(12 / 45)
    assert constant_acceleration_from_frames(10, 20, 50, 110) == pytest.approx((0.1, 0.4))
    # Frame 34 is the moment of top speed of the resulting ease.
    frames = np.linspace(22, 67, 4501)
    v = constant_acceleration((frames - 22) / 45, t1, t2, velocity=True)
    assert frames[np.argmax(v)] == pytest.approx(34, abs=0.01)


@pytest.mark.parametrize(
    ("args", "names"),
    [
        ((10, 12, 14, 10), "start, stop"),
        ((10, 12, 14, 5), "start, stop"),
        ((10, 14, 12, 20), "fastest_from, fastest_until"),
        ((10, 5, 12, 20), "fastest_from, fastest_until"),
        ((10, 12, 25, 20), "fastest_from, fastest_until"),
        ((10, math.nan, 12, 20), "fastest_from"),
    ],
)
def test_bad_frame_numbers_are_rejected_by_name(args: tuple[float, ...], names: str) -> None:
    with pytest.raises(ValueError, match=names):
        constant_acceleration_from_frames(*args)
