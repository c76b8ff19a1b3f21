"""Keying a cycled track inside its cycle (``Track.cycle_key``, issue 10 §4)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.track import Track


def _track(mode: str) -> Track:
    return Track.from_keys([1.0, 7.0, 13.0], [0.0, 1.0, 0.5], extrapolation=mode)


def test_a_frame_in_a_repeat_maps_into_the_cycle_worked_by_hand():
    cycle = _track("cycle")
    assert cycle.cycle_key(90.0) == (6.0, None)  # 90 − 1 = 89 = 7·12 + 5: frame 1 + 5
    assert cycle.cycle_key(-5.0, 2.0) == (7.0, 2.0)
    offset = _track("cycle-offset")
    assert offset.cycle_key(19.0, 3.0) == (7.0, 2.5)  # one period on: 0.5 higher
    swing = _track("oscillate")
    assert swing.cycle_key(19.0) == (7.0, None)
    assert swing.cycle_key(16.0) == (10.0, None)  # the way back: 13 − 3
    assert _track("constant").cycle_key(90.0, 4.0) == (90.0, 4.0)
    assert cycle.cycle_key(5.0, 1.0) == (5.0, 1.0)  # inside: as given


@settings(deadline=None, max_examples=60)
@given(
    st.sampled_from(["cycle", "cycle-offset", "oscillate"]),
    st.floats(-200.0, 200.0).filter(lambda f: not 1.0 <= f <= 13.0),
    st.floats(-5.0, 5.0),
)
def test_a_key_put_where_cycle_key_says_shows_its_value_at_the_frame(mode, frame, value):
    track = _track(mode)
    at, wanted = track.cycle_key(frame, value)
    track.insert_key(at, wanted)
    assert track.frame_range == (1.0, 13.0)  # the cycle stays 1–13
    assert float(track.evaluate(frame)) == pytest.approx(value, abs=1e-9)


@settings(deadline=None, max_examples=40)
@given(st.sampled_from(["cycle", "cycle-offset", "oscillate"]), st.floats(14.0, 300.0))
def test_keying_on_the_curve_in_a_repeat_keeps_the_value_there(mode, frame):
    track = _track(mode)
    before = float(track.evaluate(frame))
    track.insert_key(*track.cycle_key(frame))
    assert track.frame_range == (1.0, 13.0)
    assert float(track.evaluate(frame)) == pytest.approx(before, abs=1e-9)
    assert np.isfinite(track.evaluate(np.linspace(-50, 50, 101))).all()
