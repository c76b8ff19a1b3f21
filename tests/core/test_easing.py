from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.easing import (
    EASING_DIRECTIONS,
    EASING_FAMILIES,
    EASING_NAMES,
    auto_direction,
    ease_value,
    resolve_easing,
)

# --------------------------------------------------------------------------------------------
# The oracle: Blender's BLI_easing_* equations (blenlib easing.cc), one sample at a time, written
# plainly with the math module. Arguments: time, begin, change, duration, back, amplitude, period.
# --------------------------------------------------------------------------------------------


def _quad_in(t, b, c, d, *_):
    t /= d
    return c * t * t + b


def _quad_out(t, b, c, d, *_):
    t /= d
    return -c * t * (t - 2) + b


def _quad_in_out(t, b, c, d, *_):
    t /= d / 2
    if t < 1:
        return c / 2 * t * t + b
    t -= 1
    return -c / 2 * (t * (t - 2) - 1) + b


def _cubic_in(t, b, c, d, *_):
    t /= d
    return c * t * t * t + b


def _cubic_out(t, b, c, d, *_):
    t = t / d - 1
    return c * (t * t * t + 1) + b


def _cubic_in_out(t, b, c, d, *_):
    t /= d / 2
    if t < 1:
        return c / 2 * t * t * t + b
    t -= 2
    return c / 2 * (t * t * t + 2) + b


def _quart_in(t, b, c, d, *_):
    t /= d
    return c * t * t * t * t + b


def _quart_out(t, b, c, d, *_):
    t = t / d - 1
    return -c * (t * t * t * t - 1) + b


def _quart_in_out(t, b, c, d, *_):
    t /= d / 2
    if t < 1:
        return c / 2 * t * t * t * t + b
    t -= 2
    return -c / 2 * (t * t * t * t - 2) + b


def _quint_in(t, b, c, d, *_):
    t /= d
    return c * t * t * t * t * t + b


def _quint_out(t, b, c, d, *_):
    t = t / d - 1
    return c * (t * t * t * t * t + 1) + b


def _quint_in_out(t, b, c, d, *_):
    t /= d / 2
    if t < 1:
        return c / 2 * t * t * t * t * t + b
    t -= 2
    return c / 2 * (t * t * t * t * t + 2) + b


def _sine_in(t, b, c, d, *_):
    return -c * math.cos(t / d * (math.pi / 2)) + c + b


def _sine_out(t, b, c, d, *_):
    return c * math.sin(t / d * (math.pi / 2)) + b


def _sine_in_out(t, b, c, d, *_):
    return -c / 2 * (math.cos(math.pi * t / d) - 1) + b


_POW_MIN = 2.0**-10
_POW_SCALE = 1.0 / (1.0 - _POW_MIN)


def _expo_in(t, b, c, d, *_):
    if t == 0.0:
        return b
    return c * (2.0 ** (10 * (t / d - 1)) - _POW_MIN) * _POW_SCALE + b


def _expo_out(t, b, c, d, *_):
    if t == 0.0:
        return b
    return c * (1 - (2.0 ** (-10 * t / d) - _POW_MIN) * _POW_SCALE) + b


def _expo_in_out(t, b, c, d, *_):
    if t <= d / 2:
        return _expo_in(t, b, c / 2, d / 2)
    return _expo_out(t - d / 2, b + c / 2, c / 2, d / 2)


def _circ_in(t, b, c, d, *_):
    t /= d
    return -c * (math.sqrt(1 - t * t) - 1) + b


def _circ_out(t, b, c, d, *_):
    t = t / d - 1
    return c * math.sqrt(1 - t * t) + b


def _circ_in_out(t, b, c, d, *_):
    t /= d / 2
    if t < 1:
        return -c / 2 * (math.sqrt(1 - t * t) - 1) + b
    t -= 2
    return c / 2 * (math.sqrt(1 - t * t) + 1) + b


def _back_in(t, b, c, d, s, *_):
    t /= d
    return c * t * t * ((s + 1) * t - s) + b


def _back_out(t, b, c, d, s, *_):
    t = t / d - 1
    return c * (t * t * ((s + 1) * t + s) + 1) + b


def _back_in_out(t, b, c, d, s, *_):
    s *= 1.525
    t /= d / 2
    if t < 1:
        return c / 2 * (t * t * ((s + 1) * t - s)) + b
    t -= 2
    return c / 2 * (t * t * ((s + 1) * t + s) + 2) + b


def _bounce_out(t, b, c, d, *_):
    t /= d
    if t < 1 / 2.75:
        return c * (7.5625 * t * t) + b
    if t < 2 / 2.75:
        t -= 1.5 / 2.75
        return c * (7.5625 * t * t + 0.75) + b
    if t < 2.5 / 2.75:
        t -= 2.25 / 2.75
        return c * (7.5625 * t * t + 0.9375) + b
    t -= 2.625 / 2.75
    return c * (7.5625 * t * t + 0.984375) + b


def _bounce_in(t, b, c, d, *_):
    return c - _bounce_out(d - t, 0, c, d) + b


def _bounce_in_out(t, b, c, d, *_):
    if t < d / 2:
        return _bounce_in(t * 2, 0, c, d) * 0.5 + b
    return _bounce_out(t * 2 - d, 0, c, d) * 0.5 + c * 0.5 + b


def _elastic_setup(t, c, d, amp, per, default_period):
    """Blender's shared elastic preamble: (period, s, factor f, amplitude) for normalised t."""
    if per == 0:
        per = d * default_period
    f = 1.0
    if amp == 0 or amp < abs(c):
        s = per / 4
        if c != 0:
            f = amp / abs(c) if amp != 0 else 0.0
            if abs(t * d) < abs(s):
                lam = abs(t * d) / abs(s)
                f = f * lam + (1 - lam)
        amp = c
    else:
        s = per / (2 * math.pi) * math.asin(c / amp)
    return per, s, f, amp


def _elastic_in(t, b, c, d, _back, amp, per):
    if t == 0:
        return b
    t /= d
    if t == 1:
        return b + c
    t -= 1
    per, s, f, amp = _elastic_setup(t, c, d, amp, per, 0.3)
    return -f * (amp * 2 ** (10 * t) * math.sin((t * d - s) * (2 * math.pi) / per)) + b


def _elastic_out(t, b, c, d, _back, amp, per):
    if t == 0:
        return b
    t /= d
    if t == 1:
        return b + c
    t = -t
    per, s, f, amp = _elastic_setup(t, c, d, amp, per, 0.3)
    return f * (amp * 2 ** (10 * t) * math.sin((t * d - s) * (2 * math.pi) / per)) + c + b


def _elastic_in_out(t, b, c, d, _back, amp, per):
    if t == 0:
        return b
    t /= d / 2
    if t == 2:
        return b + c
    t -= 1
    per, s, f, amp = _elastic_setup(t, c, d, amp, per, 0.45)
    if t < 0:
        f *= -0.5
        return f * (amp * 2 ** (10 * t) * math.sin((t * d - s) * (2 * math.pi) / per)) + b
    t = -t
    f *= 0.5
    return f * (amp * 2 ** (10 * t) * math.sin((t * d - s) * (2 * math.pi) / per)) + c + b


BLENDER: dict[str, dict[str, Callable[..., float]]] = {
    "sine": {"in": _sine_in, "out": _sine_out, "in-out": _sine_in_out},
    "quad": {"in": _quad_in, "out": _quad_out, "in-out": _quad_in_out},
    "cubic": {"in": _cubic_in, "out": _cubic_out, "in-out": _cubic_in_out},
    "quart": {"in": _quart_in, "out": _quart_out, "in-out": _quart_in_out},
    "quint": {"in": _quint_in, "out": _quint_out, "in-out": _quint_in_out},
    "expo": {"in": _expo_in, "out": _expo_out, "in-out": _expo_in_out},
    "circ": {"in": _circ_in, "out": _circ_out, "in-out": _circ_in_out},
    "back": {"in": _back_in, "out": _back_out, "in-out": _back_in_out},
    "bounce": {"in": _bounce_in, "out": _bounce_out, "in-out": _bounce_in_out},
    "elastic": {"in": _elastic_in, "out": _elastic_out, "in-out": _elastic_in_out},
}

ALL = [(f, d) for f in EASING_FAMILIES for d in EASING_DIRECTIONS]
ALL_IDS = [f"{f}-{d}" for f, d in ALL]

# (begin, change, duration, back, amplitude, period): defaults, an asin-branch elastic with a
# falling change, a blended zero amplitude with the period-0 rule, a short negative-period case.
PARAMS = [
    (2.0, 3.0, 10.0, 1.70158, 0.8, 4.1),
    (-1.0, -0.5, 2.5, 2.5, 2.0, 0.7),
    (0.0, 4.0, 7.0, 0.5, 0.0, 0.0),
    (5.0, 1.5, 1.0, 1.0, 1.0, -0.35),
]


def _reference(family, direction, x, begin, change, duration, back, amplitude, period):
    fn = BLENDER[family][direction]
    return np.array([fn(float(t), begin, change, duration, back, amplitude, period) for t in x])


def _ease(family, direction, x, begin, change, duration, back, amplitude, period, n=0):
    return ease_value(
        family,
        direction,
        x,
        begin,
        change,
        back=back,
        amplitude=amplitude,
        period=period,
        duration=duration,
        n=n,
    )


def _kinks(family, direction, duration, change, amplitude, period) -> list[float]:
    """Frames where the first or second derivative jumps (or circ is vertical)."""
    d = duration
    kinks = [0.0, d]
    if direction == "in-out":
        kinks.append(d / 2)
    if family == "bounce":
        for t in (1 / 2.75, 2 / 2.75, 2.5 / 2.75):
            kinks += {"out": [t * d], "in": [(1 - t) * d], "in-out": [(1 - t) * d / 2]}[direction]
            if direction == "in-out":
                kinks.append((1 + t) * d / 2)
    if family == "elastic" and (amplitude == 0 or amplitude < abs(change)):
        p = period or d * (0.45 if direction == "in-out" else 0.3)
        ramp = abs(p) / 4
        kinks += {"in": [d - ramp], "out": [ramp], "in-out": [d / 2 - ramp / 2, d / 2 + ramp / 2]}[
            direction
        ]
    return kinks


def _smooth_samples(family, direction, params) -> np.ndarray:
    _, change, duration, _, amplitude, period = params
    x = np.linspace(0.02, 0.98, 193) * duration
    gap = (0.03 if family == "circ" else 2e-3) * duration
    kinks = np.array(_kinks(family, direction, duration, change, amplitude, period))
    return x[np.min(np.abs(x[:, None] - kinks[None, :]), axis=1) > gap]


# ------------------------------------------------------------------- against Blender's equations


@pytest.mark.parametrize("params", PARAMS)
@pytest.mark.parametrize(("family", "direction"), ALL, ids=ALL_IDS)
def test_every_preset_matches_a_transcription_of_blenders_equations(family, direction, params):
    begin, change, duration, back, amplitude, period = params
    x = np.linspace(0.0, duration, 301)
    got = _ease(family, direction, x, begin, change, duration, back, amplitude, period)
    want = _reference(family, direction, x, begin, change, duration, back, amplitude, period)
    scale = abs(begin) + abs(change) + amplitude
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale)


@settings(deadline=None, max_examples=60)
@given(
    name=st.sampled_from(ALL),
    begin=st.floats(-100, 100),
    change=st.floats(-100, 100),
    duration=st.floats(0.25, 200),
    back=st.floats(0, 4),
    amplitude=st.floats(0, 150),
    period=st.one_of(st.just(0.0), st.floats(0.2, 20), st.floats(-20, -0.2)),
    fractions=st.lists(st.floats(0, 1), min_size=1, max_size=20),
)
def test_any_segment_matches_blender_and_meets_its_end_values(
    name, begin, change, duration, back, amplitude, period, fractions
):
    family, direction = name
    x = np.array(fractions) * duration
    args = (begin, change, duration, back, amplitude, period)
    got = _ease(family, direction, x, *args)
    want = _reference(family, direction, x, *args)
    scale = abs(begin) + abs(change) + amplitude
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-11 * scale)
    ends = _ease(family, direction, np.array([0.0, duration]), *args)
    assert ends[0] == begin
    assert ends[1] == begin + change


# ------------------------------------------------------------------------- hand-checked values


@pytest.mark.parametrize(
    ("family", "direction", "half"),
    [
        ("quad", "in", 1 / 4),
        ("quad", "out", 3 / 4),
        ("cubic", "in", 1 / 8),
        ("cubic", "out", 7 / 8),
        ("quart", "in", 1 / 16),
        ("quart", "out", 15 / 16),
        ("quint", "in", 1 / 32),
        ("quint", "out", 31 / 32),
        ("sine", "in", 1 - math.sqrt(2) / 2),
        ("sine", "out", math.sqrt(2) / 2),
        ("circ", "in", 1 - math.sqrt(3) / 2),
        ("circ", "out", math.sqrt(3) / 2),
        ("expo", "in", 31 / 1023),  # (2^-5 − 2^-10) / (1 − 2^-10)
        ("expo", "out", 992 / 1023),
        ("back", "in", (1 - 1.70158) / 8),
        ("back", "out", 1 - (1 - 1.70158) / 8),
        ("bounce", "out", 7.5625 * (0.5 - 1.5 / 2.75) ** 2 + 0.75),
    ],
)
def test_halfway_values_are_the_hand_computed_ones(family, direction, half):
    got = ease_value(family, direction, 4.0, 10.0, -2.0, duration=8.0)
    assert got == pytest.approx(10.0 - 2.0 * half, abs=1e-14)


@pytest.mark.parametrize("family", EASING_FAMILIES)
def test_every_in_out_is_half_way_at_half_the_duration(family):
    assert ease_value(family, "in-out", 3.0, 1.0, 4.0, duration=6.0) == pytest.approx(
        3.0, abs=1e-14
    )


def test_back_with_the_default_overshoot_dips_ten_percent():
    x = np.linspace(0.0, 1.0, 200001)
    assert ease_value("back", "in", x, 0.0, 1.0).min() == pytest.approx(-0.1, abs=1e-4)
    assert ease_value("back", "out", x, 0.0, 1.0).max() == pytest.approx(1.1, abs=1e-4)


def test_bounce_out_touches_the_end_value_at_each_impact_between_smaller_hops():
    impacts = np.array([1.0, 2.0, 2.5, 2.75]) / 2.75
    np.testing.assert_allclose(ease_value("bounce", "out", impacts, 0.0, 1.0), 1.0, atol=1e-15)
    tops = np.array([1.5, 2.25, 2.625]) / 2.75
    want = [0.75, 0.9375, 0.984375]
    np.testing.assert_allclose(ease_value("bounce", "out", tops, 0.0, 1.0), want, atol=1e-15)
    np.testing.assert_allclose(ease_value("bounce", "out", tops, 0.0, 1.0, n=1), 0.0, atol=1e-13)


def test_elastic_out_with_amplitude_above_the_change_has_the_asin_phase():
    # a = 2 ≥ |c| = 1, p = 4: s = (4/2π)·asin(1/2) = 1/3 frame; at x = 5 of 10 frames the term is
    # 2·2^-5·sin((−5 − 1/3)·π/2) = −√3/32.
    got = ease_value("elastic", "out", 5.0, 0.0, 1.0, amplitude=2.0, period=4.0, duration=10.0)
    assert got == pytest.approx(1.0 - math.sqrt(3) / 32, abs=1e-14)


def test_elastic_out_below_the_change_blends_by_hand():
    # a = 0.5 < |c| = 1, p = 4: s = 1 frame, factor 0.5 beyond 1 frame, ramping to 1 at x = 0.
    kw = {"amplitude": 0.5, "period": 4.0, "duration": 10.0}
    # x = 0.5: factor 0.75, term 0.75·2^-0.5·sin(−3π/4) = −0.375.
    assert ease_value("elastic", "out", 0.5, 0.0, 1.0, **kw) == pytest.approx(0.625, abs=1e-14)
    # x = 2: factor 0.5, term 0.5·2^-2·sin(−3π/2) = 0.125.
    assert ease_value("elastic", "out", 2.0, 0.0, 1.0, **kw) == pytest.approx(1.125, abs=1e-14)


# ------------------------------------------------------------------------------ end values


@pytest.mark.parametrize("params", PARAMS)
@pytest.mark.parametrize(("family", "direction"), ALL, ids=ALL_IDS)
def test_a_segment_starts_at_begin_and_ends_at_begin_plus_change(family, direction, params):
    begin, change, duration, back, amplitude, period = params
    ends = _ease(family, direction, np.array([0.0, duration]), *params[:3], back, amplitude, period)
    assert ends[0] == begin
    assert ends[1] == begin + change
    # The formula itself meets the ends, except elastic's 2^-10-damped far end (Blender pins it).
    near = np.array([1e-12, 1.0 - 1e-12]) * duration
    got = _ease(family, direction, near, begin, change, duration, back, amplitude, period)
    tol = 1e-5 * (abs(begin) + abs(change))
    miss = 2.0**-10 * max(amplitude, abs(change)) if family == "elastic" else 0.0
    assert abs(got[0] - begin) <= tol + (miss if direction != "out" else 0.0)
    assert abs(got[1] - (begin + change)) <= tol + (miss if direction != "in" else 0.0)


def test_elastic_misses_its_far_end_by_the_damped_amplitude_and_blender_pins_it():
    x = np.array([1e-12, 10.0 - 1e-12])
    kw = {"amplitude": 3.0, "period": 4.1, "duration": 10.0}
    start = ease_value("elastic", "in", x, 0.0, 1.0, **kw)[0]
    end = ease_value("elastic", "out", x, 0.0, 1.0, **kw)[1]
    s = 4.1 / (2 * math.pi) * math.asin(1 / 3)
    assert start == pytest.approx(-3 * 2**-10 * math.sin((-10 - s) * 2 * math.pi / 4.1), abs=1e-12)
    assert end - 1.0 == pytest.approx(
        3 * 2**-10 * math.sin((-10 - s) * 2 * math.pi / 4.1), abs=1e-12
    )
    assert abs(start) > 1e-5
    assert ease_value("elastic", "in", 0.0, 0.0, 1.0, **kw) == 0.0


@pytest.mark.parametrize(("family", "direction"), ALL, ids=ALL_IDS)
def test_outside_the_segment_values_hold_and_derivatives_vanish(family, direction):
    x = np.array([-3.0, -1e-9, 4.0 + 1e-9, 50.0])
    values = ease_value(family, direction, x, 1.0, 2.0, duration=4.0)
    np.testing.assert_array_equal(values, [1.0, 1.0, 3.0, 3.0])
    for n in (1, 2):
        np.testing.assert_array_equal(
            ease_value(family, direction, x, 1.0, 2.0, duration=4.0, n=n), 0
        )


# ------------------------------------------------------------------------------ derivatives


@pytest.mark.parametrize("params", PARAMS)
@pytest.mark.parametrize(("family", "direction"), ALL, ids=ALL_IDS)
def test_first_derivative_matches_central_differences(family, direction, params):
    x = _smooth_samples(family, direction, params)
    h = 1e-6 * params[2]
    fd = (_ease(family, direction, x + h, *params) - _ease(family, direction, x - h, *params)) / (
        2 * h
    )
    got = _ease(family, direction, x, *params, n=1)
    np.testing.assert_allclose(got, fd, rtol=0, atol=1e-6 * np.max(np.abs(got)) + 1e-9)


@pytest.mark.parametrize("params", PARAMS)
@pytest.mark.parametrize(("family", "direction"), ALL, ids=ALL_IDS)
def test_second_derivative_matches_central_differences_of_the_first(family, direction, params):
    x = _smooth_samples(family, direction, params)
    h = 1e-6 * params[2]
    d1 = [_ease(family, direction, x + k * h, *params, n=1) for k in (1, -1)]
    fd = (d1[0] - d1[1]) / (2 * h)
    got = _ease(family, direction, x, *params, n=2)
    np.testing.assert_allclose(got, fd, rtol=0, atol=1e-6 * np.max(np.abs(got)) + 1e-9)


def test_the_slope_is_in_value_per_frame():
    # quad-in over 8 frames from 10 by 4: v = 10 + 4·(x/8)², v' = x/8, v'' = 1/8.
    x = np.array([0.0, 2.0, 8.0])
    np.testing.assert_allclose(ease_value("quad", "in", x, 10.0, 4.0, duration=8.0, n=1), x / 8)
    np.testing.assert_allclose(ease_value("quad", "in", x, 10.0, 4.0, duration=8.0, n=2), 1 / 8)


@pytest.mark.parametrize("family", ["quad", "cubic", "quart", "quint", "expo", "back", "bounce"])
def test_at_the_exact_middle_in_out_takes_blenders_branch(family):
    # Blender evaluates expo's first half for x ≤ d/2 and every other family's for x < d/2; the
    # value and slope agree there, so only the curvature shows which half was taken.
    at = ease_value(family, "in-out", 2.0, 0.0, 1.0, duration=4.0, n=2)
    before = ease_value(family, "in-out", 2.0 - 1e-9, 0.0, 1.0, duration=4.0, n=2)
    after = ease_value(family, "in-out", 2.0 + 1e-9, 0.0, 1.0, duration=4.0, n=2)
    assert before * after < 0  # the curvature changes sign across the middle
    if family == "expo":
        assert at == pytest.approx(before, rel=1e-6)
    else:
        assert at == pytest.approx(after, rel=1e-6)


@pytest.mark.parametrize(
    ("direction", "where"), [("in", 1.0), ("out", 0.0), ("in-out", 0.5)], ids=str
)
def test_circ_slope_is_infinite_where_the_circle_is_vertical(direction, where):
    for change, slope in ((2.0, math.inf), (-2.0, -math.inf), (0.0, 0.0)):
        assert ease_value("circ", direction, where, 1.0, change, n=1) == slope


# -------------------------------------------------------------------------- elastic rules


@pytest.mark.parametrize("direction", EASING_DIRECTIONS)
@pytest.mark.parametrize("change", [3.0, -3.0])
def test_elastic_amplitude_below_the_change_scales_the_oscillation_outside_the_ramp(
    direction, change
):
    d, p, a = 10.0, 4.1, 1.2
    x = np.linspace(0.0, d, 2001)
    kw = {"period": p, "duration": d}
    small = ease_value("elastic", direction, x, 1.0, change, amplitude=a, **kw)
    full = ease_value("elastic", direction, x, 1.0, change, amplitude=abs(change), **kw)
    settle = {"in": 1.0 + 0 * x, "out": 1.0 + change + 0 * x}.get(
        direction, np.where(x < d / 2, 1.0, 1.0 + change)
    )
    distance = {"in": d - x, "out": x}.get(direction, np.abs(2 * x - d))  # Blender's |τ·d|
    ramp = p / 4
    lam = np.minimum(distance / ramp, 1.0)
    factor = (a / abs(change)) * lam + (1 - lam)
    np.testing.assert_allclose(small - settle, factor * (full - settle), rtol=0, atol=1e-12)


@pytest.mark.parametrize("direction", EASING_DIRECTIONS)
@pytest.mark.parametrize("change", [2.0, -2.0])
def test_elastic_amplitude_equal_to_the_change_is_continuous_across_the_rule(direction, change):
    x = np.linspace(0.0, 6.0, 601)
    kw = {"period": 1.3, "duration": 6.0}
    for n in (0, 1, 2):
        lo = ease_value(
            "elastic", direction, x, 0.0, change, amplitude=2.0 * (1 - 1e-13), n=n, **kw
        )
        at = ease_value("elastic", direction, x, 0.0, change, amplitude=2.0, n=n, **kw)
        hi = ease_value(
            "elastic", direction, x, 0.0, change, amplitude=2.0 * (1 + 1e-13), n=n, **kw
        )
        np.testing.assert_allclose(lo, at, atol=1e-10 * np.max(np.abs(at)))
        # Above, asin(c/a) has a square-root onset: a relative step of 1e-13 moves s by ~1e-7.
        np.testing.assert_allclose(hi, at, atol=1e-5 * np.max(np.abs(at)))


def test_elastic_zero_amplitude_settles_once_past_the_ramp():
    d, p = 8.0, 2.0  # ramp = p/4 = 0.5 frame
    x = np.linspace(0.6, 8.0, 50)
    np.testing.assert_array_equal(
        ease_value("elastic", "out", x, 1.0, 2.0, amplitude=0.0, period=p, duration=d), 3.0
    )
    assert ease_value("elastic", "out", 0.25, 1.0, 2.0, amplitude=0.0, period=p, duration=d) != 3.0


@pytest.mark.parametrize("direction", EASING_DIRECTIONS)
def test_elastic_without_change_or_amplitude_stays_at_begin(direction):
    x = np.linspace(0.0, 5.0, 11)
    for n, want in ((0, 7.0), (1, 0.0), (2, 0.0)):
        got = ease_value("elastic", direction, x, 7.0, 0.0, amplitude=0.0, duration=5.0, n=n)
        np.testing.assert_array_equal(got, want)


def test_elastic_without_change_oscillates_around_begin_with_the_amplitude():
    # Blender: change 0 < amplitude takes the asin branch with s = 0, so the key wobbles.
    d, p, a = 10.0, 4.0, 0.5
    x = np.linspace(0.1, 9.9, 99)
    got = ease_value("elastic", "out", x, 7.0, 0.0, amplitude=a, period=p, duration=d)
    np.testing.assert_allclose(got, 7.0 + a * 2 ** (-x) * np.sin(-x * 2 * np.pi / p), atol=1e-14)


@pytest.mark.parametrize(("direction", "rule"), [("in", 0.3), ("out", 0.3), ("in-out", 0.45)])
def test_period_zero_means_a_fraction_of_the_duration(direction, rule):
    x = np.linspace(0.0, 12.0, 241)
    for amplitude in (0.8, 5.0):
        for n in (0, 1):
            kw = {"amplitude": amplitude, "duration": 12.0, "n": n}
            zero = ease_value("elastic", direction, x, 1.0, 2.0, period=0.0, **kw)
            by_rule = ease_value("elastic", direction, x, 1.0, 2.0, period=rule * 12.0, **kw)
            np.testing.assert_array_equal(zero, by_rule)


def test_elastic_period_is_in_frames_and_in_out_runs_at_double_speed():
    d, p = 20.0, 3.0
    kw = {"amplitude": 5.0, "period": p, "duration": d}
    # out: one period later the oscillation about the end repeats, damped by 2^(−10·p/d).
    x = np.linspace(0.5, 10.0, 40)
    v0 = ease_value("elastic", "out", x, 0.0, 1.0, **kw) - 1.0
    v1 = ease_value("elastic", "out", x + p, 0.0, 1.0, **kw) - 1.0
    np.testing.assert_allclose(v1, 2 ** (-10 * p / d) * v0, atol=1e-13)
    # in-out, second half: the same repetition after p/2 frames, damped by 2^(−10·p/d).
    x = np.linspace(10.5, 15.0, 40)
    v0 = ease_value("elastic", "in-out", x, 0.0, 1.0, **kw) - 1.0
    v1 = ease_value("elastic", "in-out", x + p / 2, 0.0, 1.0, **kw) - 1.0
    np.testing.assert_allclose(v1, 2 ** (-10 * p / d) * v0, atol=1e-13)


# ---------------------------------------------------------------------- shapes and arguments


def test_a_scalar_gives_a_float_and_an_array_gives_an_array():
    assert isinstance(ease_value("sine", "in", 0.5, 0.0, 1.0), float)
    out = ease_value("sine", "in", [0.0, 0.5, 1.0], 0.0, 1.0)
    assert isinstance(out, np.ndarray)
    assert out.shape == (3,)
    assert out.dtype == np.float64
    assert ease_value("back", "out", np.array([]), 0.0, 1.0).shape == (0,)


@pytest.mark.parametrize(("family", "direction"), ALL, ids=ALL_IDS)
def test_per_sample_parameters_match_one_call_per_segment(family, direction):
    rng = np.random.default_rng(7)
    k = 12
    begin = rng.uniform(-5, 5, k)
    change = rng.uniform(-5, 5, k)
    duration = rng.uniform(0.5, 20, k)
    back = rng.uniform(0, 3, k)
    amplitude = rng.uniform(0, 8, k)
    period = np.where(rng.random(k) < 0.3, 0.0, rng.uniform(0.5, 6, k))
    x = rng.uniform(-0.1, 1.1, k) * duration
    for n in (0, 1, 2):
        got = ease_value(family, direction, x, begin, change, back, amplitude, period, duration, n)
        want = [
            ease_value(
                family,
                direction,
                x[i],
                begin[i],
                change[i],
                back[i],
                amplitude[i],
                period[i],
                duration[i],
                n,
            )
            for i in range(k)
        ]
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("bad", ["sin", "Sine", "bezier", "", None, 3])
def test_an_unknown_family_is_refused_naming_the_allowed_ones(bad):
    with pytest.raises(ValueError, match="family") as info:
        ease_value(bad, "in", 0.5, 0.0, 1.0)
    assert all(name in str(info.value) for name in EASING_FAMILIES)


@pytest.mark.parametrize("bad", ["inout", "IN", "auto", "", None])
def test_an_unknown_direction_is_refused_naming_the_allowed_ones(bad):
    with pytest.raises(ValueError, match="direction") as info:
        ease_value("sine", bad, 0.5, 0.0, 1.0)
    assert "in, out, in-out" in str(info.value)


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"n": 3}, "n"),
        ({"n": -1}, "n"),
        ({"n": True}, "n"),
        ({"n": 1.0}, "n"),
        ({"duration": 0.0}, "duration"),
        ({"duration": -2.0}, "duration"),
        ({"duration": math.inf}, "duration"),
        ({"amplitude": -0.1}, "amplitude"),
        ({"period": math.nan}, "period"),
        ({"back": "much"}, "back"),
        ({"begin": math.nan}, "begin"),
        ({"change": [1.0, 2.0, 3.0]}, "change"),
        ({"x": [[0.1, 0.2]]}, "x"),
        ({"x": [0.1, math.inf]}, "x"),
    ],
)
def test_bad_arguments_are_refused_naming_the_argument(kwargs, argument):
    call = {"x": [0.1, 0.2], "begin": 0.0, "change": 1.0} | kwargs
    with pytest.raises(ValueError, match=rf"^{argument}:"):
        ease_value("elastic", "out", **call)


# ------------------------------------------------------------------------------------- names


def test_easing_names_are_every_family_with_every_direction():
    assert len(EASING_NAMES) == len(set(EASING_NAMES)) == 30
    assert EASING_NAMES[:3] == ("sine-in", "sine-out", "sine-in-out")
    assert [resolve_easing(name) for name in EASING_NAMES] == ALL


@pytest.mark.parametrize(
    ("name", "parsed"),
    [
        ("sine-in-out", ("sine", "in-out")),
        ("back-out", ("back", "out")),
        ("elastic-in", ("elastic", "in")),
        ("expo-in-out", ("expo", "in-out")),
    ],
)
def test_resolve_easing_splits_family_and_direction(name, parsed):
    assert resolve_easing(name) == parsed


@pytest.mark.parametrize("bad", ["sine", "sine-inout", "bezier", "back-auto", "Sine-In", "", None])
def test_resolve_easing_refuses_unknown_names_listing_the_valid_ones(bad):
    with pytest.raises(ValueError, match=r"^name:") as info:
        resolve_easing(bad)
    message = str(info.value)
    assert all(word in message for word in (*EASING_FAMILIES, "in-out"))


def test_auto_direction_is_out_for_back_bounce_elastic_and_in_otherwise():
    assert {f: auto_direction(f) for f in EASING_FAMILIES} == {
        f: ("out" if f in ("back", "bounce", "elastic") else "in") for f in EASING_FAMILIES
    }
    with pytest.raises(ValueError, match=r"^family:"):
        auto_direction("linear")


@pytest.mark.parametrize("direction", ["in", "out", "in-out"])
@pytest.mark.parametrize("period", [5e-324, 1e-300, 1e-9, -1e-12])
@pytest.mark.parametrize("n", [0, 1, 2])
def test_elastic_with_a_vanishing_period_stays_finite(direction, period, n):
    x = np.linspace(-1.0, 11.0, 97)
    for amplitude, change in ((0.0, 1.0), (5e-324, 1e12), (1e6, -5.0), (1.0, 1e-300)):
        out = ease_value("elastic", direction, x, 0.0, change, amplitude=amplitude, period=period,
                         duration=10.0, n=n)  # fmt: skip
        assert np.all(np.isfinite(out))
    tiny = ease_value("elastic", direction, x, 0.0, 1.0, period=period, duration=10.0, n=n)
    floor = ease_value("elastic", direction, x, 0.0, 1.0, period=np.copysign(1e-6, period),
                       duration=10.0, n=n)  # fmt: skip
    np.testing.assert_array_equal(tiny, floor)
