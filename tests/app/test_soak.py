"""Long sessions, short: thousands of scripted edits undone exactly, memory held by the undo limit.

The long version is ``python -m tests.soak --hours 4`` (``tests/soak.py``).
"""

from __future__ import annotations

import numpy as np

from core.scene import Scene, SceneObject
from core.track import Track
from tests.soak import run


def _small_scene() -> Scene:
    x = Track.from_keys(np.arange(0.0, 100.0, 10.0), np.sin(np.arange(10.0)))
    y = Track.from_keys([0.0, 50.0, 100.0], [0.0, 1.0, 0.0], interpolation="linear")
    return Scene(
        fps=24.0, frame_range=(0, 100), objects=[SceneObject("a", tracks={"x": x, "y": y})]
    )


def test_ten_thousand_scripted_edits_then_undo_all_give_back_the_original_exactly(qapp):
    report = run(edits=10_000, seed=3, scene=_small_scene(), save_every=0, measure_memory=False)
    assert report.edits == 10_000 and report.undos > 1_000 and report.redos > 100
    assert report.restored


def test_a_session_of_edits_undos_and_saves_stays_exact(qapp):
    report = run(steps=300, seed=11, save_every=50, measure_memory=False)
    assert report.saves == 6 and report.restored


def test_the_undo_limit_bounds_memory(qapp):
    bounded = run(steps=400, seed=5, undo_limit=20, save_every=0)
    free = run(steps=400, seed=5, undo_limit=0, save_every=0)
    assert bounded.edits == free.edits  # the same session
    assert bounded.peak_bytes < free.peak_bytes
