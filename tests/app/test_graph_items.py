"""The graph editor's change bookkeeping: which keys changed, where the curve changed, and the
continuity labels recomputed only next to the changed keys."""

from __future__ import annotations

import numpy as np
import pytest

from app.views.graph_editor.items import changed_rows, changed_span, continuity, key_continuity
from core.track import Track

INTERPOLATIONS = ["bezier", "bezier", "linear", "constant", "sine-in-out", "back-out"]
TANGENTS = ["auto-clamped", "auto", "natural", "flat", "linear"]


def _random_track(rng: np.random.Generator, extrapolation: list[str] | None = None) -> Track:
    k = int(rng.integers(3, 25))
    return Track.from_keys(
        np.cumsum(rng.uniform(0.5, 3.0, k)),
        rng.normal(size=k) * 5.0,
        interpolation=rng.choice(INTERPOLATIONS, k).tolist(),
        tangent=rng.choice(TANGENTS, k).tolist(),
        extrapolation=extrapolation or rng.choice(["constant", "linear"], 2).tolist(),
    )


def _edit(rng: np.random.Generator, track: Track) -> None:
    """Move one key (sometimes past its neighbours) and sometimes change an interpolation."""
    k = len(track)
    track.move_keys([int(rng.integers(0, k))], float(rng.normal()) * 2.0, float(rng.normal()))
    if rng.random() < 0.3:
        track.set_interpolation([int(rng.integers(0, k))], str(rng.choice(INTERPOLATIONS)))


def test_continuity_after_a_key_edit_equals_a_full_recomputation():
    rng = np.random.default_rng(7)
    for _ in range(200):
        track = _random_track(rng)
        before = track.copy()
        labels, scale = continuity(track)
        assert labels == key_continuity(track)
        _edit(rng, track)
        rows = changed_rows(before, track)
        assert continuity(track, rows, labels, scale)[0] == key_continuity(track)


def test_changed_rows_name_the_keys_whose_data_differ():
    track = Track.from_keys([0.0, 10.0, 20.0, 30.0, 40.0], [0.0, 1.0, 0.0, 1.0, 0.0])
    before = track.copy()
    assert changed_rows(before, track).tolist() == []
    track.move_keys([2], 0.0, 3.0)
    assert changed_rows(before, track).tolist() == [1, 2, 3]  # auto handles of the neighbours
    track.restore(before)
    track.set_interpolation([4], "linear")
    assert changed_rows(before, track).tolist() == [4]
    track.restore(before)
    track.set_extrapolation("linear")
    assert changed_rows(before, track) is None
    track.restore(before)
    track.insert_key(25.0)
    assert changed_rows(before, track) is None


@pytest.mark.parametrize("extrapolation", [["constant", "constant"], ["linear", "linear"]])
def test_the_curve_outside_the_changed_span_is_unchanged(extrapolation):
    rng = np.random.default_rng(11)
    for _ in range(150):
        track = _random_track(rng, extrapolation)
        before = track.copy()
        _edit(rng, track)
        rows = changed_rows(before, track)
        if rows is None or rows.size == 0:
            continue
        lo, hi = changed_span(before, track, rows)
        frames = np.linspace(track.frames[0] - 10.0, track.frames[-1] + 10.0, 3000)
        outside = frames[(frames < lo) | (frames > hi)]
        np.testing.assert_allclose(before.evaluate(outside), track.evaluate(outside), atol=1e-12)


def test_a_cycled_curve_changes_everywhere():
    track = Track.from_keys([0.0, 10.0, 20.0, 30.0], [0.0, 1.0, 0.0, 1.0], extrapolation="cycle")
    before = track.copy()
    track.move_keys([1], 0.0, 2.0)
    assert changed_span(before, track, changed_rows(before, track)) is None
