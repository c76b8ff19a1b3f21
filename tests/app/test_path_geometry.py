"""The path view's cache key of a timing: equal for timings that give the same s(frame)."""

from __future__ import annotations

import pytest

from app.views._path_geometry import timing_key
from core.paths import make_path
from core.timing import EaseTiming, PairTiming, TrackTiming
from core.track import Track

PATH = make_path("linear", [[0, 0, 0], [1, 0, 0], [3, 0, 0]])


def _timings() -> list[object]:
    return [
        EaseTiming("sine", 1, 30),
        EaseTiming("sine_cruise", 1, 30, k1=0.25, k2=0.75),
        EaseTiming.from_speed_constraints(1, 10, 30),
        TrackTiming(Track.from_keys([1, 30], [0.0, 1.0])),
        PairTiming(PATH, [1, None, 30]),
        PairTiming(PATH, [1, None, 30], smooth=True),
    ]


@pytest.mark.parametrize("index", range(6))
def test_equal_timings_have_equal_keys_and_different_ones_do_not(index):
    timing, again = _timings()[index], _timings()[index]
    assert timing is not again
    assert timing_key(timing) == timing_key(again)
    others = [t for i, t in enumerate(_timings()) if i != index]
    assert all(timing_key(timing) != timing_key(other) for other in others)


def test_a_timing_the_file_cannot_hold_is_equal_to_no_other():
    class Odd:
        frame_range = (0.0, 1.0)

    assert timing_key(Odd()) != timing_key(Odd())
