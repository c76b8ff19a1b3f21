"""Big scenes open in another process: the same scene as an in-process load, refusals alike,
cancel leaves everything as it was, and the main window uses it for big files."""

from __future__ import annotations

import json

import numpy as np
import pytest

import app.main_window as main_window_module
from app.scene_loader import SceneLoad
from core.scene import Scene, SceneObject
from core.scene_io import SceneFileError, load_scene, save_scene, scene_to_dict
from core.track import Track


def _big_scene(keys: int = 20_000) -> Scene:
    frames = np.arange(keys, dtype=float)
    rng = np.random.default_rng(4)
    tracks = {c: Track.from_keys(frames, rng.normal(size=keys)) for c in ("x", "y", "bank")}
    return Scene(24.0, (0.0, keys - 1.0), [SceneObject("dancer", tracks=tracks)])


def _wait(qtbot, load: SceneLoad, signal_name: str):
    with qtbot.waitSignal(getattr(load, signal_name), timeout=60_000) as blocker:
        load.start()
    return blocker.args


def test_a_background_load_gives_the_scene_an_in_process_load_gives(qtbot, tmp_path):
    path = tmp_path / "big.json"
    save_scene(_big_scene(), path)
    load = SceneLoad(path)
    stages = []
    load.progress.connect(lambda stage, _: stages.append(stage))
    (scene,) = _wait(qtbot, load, "finished")
    assert scene_to_dict(scene) == scene_to_dict(load_scene(path))
    track = scene.objects["dancer"].tracks["x"]
    assert track._segments is not None  # its evaluation tables were built in the child
    assert not load.running and "Reading and checking" in stages


def test_a_refused_file_comes_back_as_the_same_scene_file_error(qtbot, tmp_path):
    path = tmp_path / "bad.json"
    data = scene_to_dict(_big_scene(10))
    data["fps"] = -1
    path.write_text(json.dumps(data))
    (error,) = _wait(qtbot, SceneLoad(path), "failed")
    assert isinstance(error, SceneFileError)
    with pytest.raises(SceneFileError) as direct:
        load_scene(path)
    assert error.problems == direct.value.problems
    (missing,) = _wait(qtbot, SceneLoad(tmp_path / "nowhere.json"), "failed")
    assert isinstance(missing, OSError)


def test_cancel_stops_the_child_and_nothing_arrives(qtbot, tmp_path):
    path = tmp_path / "big.json"
    save_scene(_big_scene(50_000), path)
    load = SceneLoad(path)
    arrived = []
    load.finished.connect(arrived.append)
    load.start()
    with qtbot.waitSignal(load.cancelled, timeout=10_000):
        load.cancel()
    assert not load.running
    qtbot.waitUntil(lambda: not load._process.is_alive(), timeout=10_000)
    qtbot.wait(200)
    assert arrived == []


def test_the_main_window_opens_a_big_file_in_the_background(
    qtbot, tmp_path, main_window, monkeypatch
):
    path = tmp_path / "big.json"
    save_scene(_big_scene(), path)
    monkeypatch.setattr(main_window_module, "BACKGROUND_BYTES", 1024)
    window = main_window()
    before = scene_to_dict(window.document.scene)
    assert window.open_path(path, ask=False)
    load = window.loading
    assert load is not None
    assert scene_to_dict(window.document.scene) == before  # nothing changes until it arrives
    qtbot.waitUntil(lambda: window.loading is None, timeout=60_000)
    assert window.document.file_path == path
    assert window.document.selected_object == "dancer"
    assert len(window.document.track("dancer", "x")) == 20_000


def test_a_big_scene_is_shown_a_piece_per_turn_and_ends_as_one_shown_at_once(
    qtbot, tmp_path, main_window, monkeypatch
):
    """Past ``staged.BIG_SCENE_KEYS`` the graph editor shows its curves one per event-loop turn
    and the viewport paints its background until the paths are sampled (a turn each); in the end
    both show what a window that took the scene at once shows."""
    from app.views import staged
    from app.views.graph_editor.items import TrackItem

    path = tmp_path / "big.json"
    save_scene(_big_scene(), path)
    at_once = main_window(None)
    at_once.load(path)
    qtbot.wait(50)
    monkeypatch.setattr(staged, "BIG_SCENE_KEYS", 10_000)
    monkeypatch.setattr(main_window_module, "BACKGROUND_BYTES", 1024)
    shown_before: list[int] = []
    sample_now = TrackItem.sample_now

    def spy(item: TrackItem) -> None:
        curves = [i for i in item.scene().items() if isinstance(i, TrackItem)]
        shown_before.append(sum(i.isVisible() for i in curves))
        sample_now(item)

    monkeypatch.setattr(TrackItem, "sample_now", spy)
    staged_window = main_window(None)
    waiting: list[bool] = []
    viewport = staged_window.views["viewport"]
    paint = type(viewport).paintEvent
    monkeypatch.setattr(
        type(viewport), "paintEvent", lambda v, e: (waiting.append(v._framing_waits()), paint(v, e))
    )
    assert staged_window.open_path(path, ask=False)
    qtbot.waitUntil(lambda: staged_window.loading is None, timeout=60_000)
    editor = staged_window.views["graph_editor"]
    qtbot.waitUntil(lambda: all(i.isVisible() for i in editor._items.values()), timeout=10_000)
    qtbot.waitUntil(lambda: not viewport._framing_pending, timeout=10_000)
    qtbot.wait(50)

    assert shown_before == [0, 1, 2]  # x, y and bank: one curve more per turn
    assert any(waiting), "no paint showed the background while the framing waited"
    assert not waiting[-1], "the last paint still waited for the framing"
    reference = at_once.views["graph_editor"]
    assert sorted(editor._items) == sorted(reference._items)
    for key, item in editor._items.items():
        frames, values = item._fresh_samples()
        theirs = reference._items[key]._fresh_samples()
        np.testing.assert_array_equal(frames, theirs[0])
        np.testing.assert_array_equal(values, theirs[1])
    assert editor.view_box.viewRange() == reference.view_box.viewRange()
    theirs_view = at_once.views["viewport"]
    assert viewport.orbit.distance == pytest.approx(theirs_view.orbit.distance)
    np.testing.assert_allclose(viewport.orbit.target, theirs_view.orbit.target)
    monkeypatch.undo()  # the spies let the windows go
