"""``Track.evaluate(t, n=1)``, what the graph editor's velocity overlay draws, against central
finite differences of the values (an independent computation) for random tracks of every
interpolation, tangent mode and extrapolation."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from core.track import EXTRAPOLATIONS, INTERPOLATIONS, TANGENT_MODES, Track

# Constant segments jump and bounce easings kink at each impact (one-sided derivatives there):
# central differences straddling those instants are no oracle.
SMOOTH = [name for name in INTERPOLATIONS if name != "constant" and "bounce" not in name]


@st.composite
def tracks(draw: st.DrawFn) -> Track:
    count = draw(st.integers(2, 7))
    gaps = draw(st.lists(st.floats(1.0, 12.0), min_size=count - 1, max_size=count - 1))
    frames = np.concatenate([[0.0], np.cumsum(gaps)])
    values = draw(st.lists(st.floats(-10.0, 10.0), min_size=count, max_size=count))
    return Track.from_keys(
        frames,
        values,
        interpolation=draw(st.lists(st.sampled_from(SMOOTH), min_size=count, max_size=count)),
        tangent=draw(st.lists(st.sampled_from(TANGENT_MODES), min_size=count, max_size=count)),
        extrapolation=draw(st.sampled_from(EXTRAPOLATIONS)),
    )


@settings(max_examples=150)
@given(tracks(), st.floats(0.05, 0.95), st.integers(0, 1000))
def test_velocity_matches_central_differences_inside_every_segment(track, where, seed):
    frames = track.frames
    a = np.random.default_rng(seed).integers(0, len(frames) - 1)
    lo, hi = frames[a], frames[a + 1]
    span = hi - lo
    t = lo + span * np.linspace(max(where - 0.04, 0.02), min(where + 0.04, 0.98), 5)
    h = 1e-5 * span
    numeric = (track.evaluate(t + h) - track.evaluate(t - h)) / (2.0 * h)
    second = (track.evaluate(t + h) - 2 * track.evaluate(t) + track.evaluate(t - h)) / h**2
    # central differences err by h²/6 · f''' : bound it by the curvature seen plus a margin
    scale = 1.0 + np.abs(numeric).max() + np.abs(second).max() * h
    np.testing.assert_allclose(track.evaluate(t, n=1), numeric, atol=2e-4 * scale, rtol=1e-4)


@settings(max_examples=60)
@given(tracks(), st.floats(0.5, 30.0))
def test_velocity_outside_the_keys_follows_the_extrapolation(track, beyond):
    first, last = track.frame_range
    for t in (first - beyond, last + beyond):
        h = 1e-5
        numeric = (track.evaluate(t + h) - track.evaluate(t - h)) / (2.0 * h)
        period = last - first
        if track.extrapolation[0] != "constant" and track.extrapolation[0] != "linear":
            # a cycled curve repeats its keys (kinks at the joins): skip instants on a repeat
            phase = (t - track.frames) % period
            if np.min(np.minimum(phase, period - phase)) < 1e-3:
                continue
        assert abs(float(track.evaluate(t, n=1)) - numeric) <= 2e-4 * (1.0 + abs(numeric))
