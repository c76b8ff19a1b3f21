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
