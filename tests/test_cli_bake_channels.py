"""The bake writes every channel: keyed and expression channels, a visible channel as 0 or 1, a
camera's fov (keyed or constant), an orientation mode's own bank track and a track timing."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest

from app.cli import bake_data, bake_frames, main
from core.orientation import PathOrientation
from core.paths import make_path
from core.scene import Camera, Scene, SceneObject
from core.scene_io import save_scene
from core.timing import PathMotion, TrackTiming
from core.track import Track

FRAMES = [1.0, 3.5, 4.0, 6.0, 11.0, 14.0]


def _scene() -> Scene:
    path = make_path("linear", [[0, 0, 0], [10, 0, 0]])
    distance = Track.from_keys([1.0, 11.0], [0.0, 1.0], interpolation="linear")
    bank = Track.from_keys([1.0, 11.0], [0.0, 40.0], interpolation="linear")
    plane = SceneObject(
        "plane",
        position=PathMotion(path, TrackTiming(distance)),
        orientation=PathOrientation("frenet", bank=bank),
        tracks={"visible": Track.from_keys([1.0, 4.0, 11.0], [1.0, 0.0, 1.0])},
    )
    blink = SceneObject("blink", expressions={"visible": "frame < 5"})
    zoom = Track.from_keys([1.0, 11.0], [50.0, 25.0], interpolation="linear")
    camera = Camera("cam", fov=40.0, tracks={"fov": zoom, "z": Track.from_keys([1], [20.0])})
    return Scene(frame_range=(1.0, 14.0), objects=[plane, blink], camera=camera)


# Values by hand: linear keys, a held end, constant visible keys, "frame < 5".
EXPECTED = {
    "plane.visible": [1.0, 1.0, 0.0, 0.0, 1.0, 1.0],
    "plane.orientation.bank": [0.0, 10.0, 12.0, 20.0, 40.0, 40.0],
    "plane.timing": [0.0, 0.25, 0.3, 0.5, 1.0, 1.0],
    "blink.visible": [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
    "cam.fov": [50.0, 43.75, 42.5, 37.5, 25.0, 25.0],
    "cam.z": [20.0] * 6,
}


def test_bake_data_holds_every_channel_with_its_drawn_values():
    data = bake_data(_scene(), np.array(FRAMES))
    assert list(data["tracks"]) == [
        "plane.visible",
        "plane.orientation.bank",
        "plane.timing",
        "blink.visible",
        "cam.fov",
        "cam.z",
    ]
    for name, values in EXPECTED.items():
        np.testing.assert_allclose(data["tracks"][name], values, atol=1e-12, err_msg=name)


def test_a_camera_without_a_fov_channel_bakes_its_constant_fov():
    scene = Scene(frame_range=(1.0, 3.0), camera=Camera("cam", fov=33.0))
    data = bake_data(scene, bake_frames(1.0, 3.0))
    assert data["tracks"] == {"cam.fov": pytest.approx(np.full(3, 33.0))}


def test_an_object_without_a_visible_channel_bakes_none():
    scene = Scene(frame_range=(1.0, 3.0), objects=[SceneObject("a")])
    assert bake_data(scene, bake_frames(1.0, 3.0))["tracks"] == {}


def test_the_baked_timing_is_where_the_object_is_along_its_path():
    scene = _scene()
    frames = np.array(FRAMES)
    data = bake_data(scene, frames)
    x = data["objects"]["plane"]["position"][:, 0]
    np.testing.assert_allclose(x, 10.0 * data["tracks"]["plane.timing"], atol=1e-9)


@pytest.fixture
def scene_file(tmp_path: Path) -> Path:
    target = tmp_path / "scene.json"
    save_scene(_scene(), target)
    return target


def _bake(scene_file: Path, capsys, *options: str) -> str:
    code = main(["bake", str(scene_file), "--frames", "1:14", "--step", "0.5", *options])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    return captured.out


def _at(frames: list[float], values: list[float]) -> dict[float, float]:
    return dict(zip(frames, values, strict=True))


def test_json_bake_from_a_file_writes_every_channel(scene_file, capsys):
    parsed = json.loads(_bake(scene_file, capsys, "--format", "json"))
    frames = parsed["frames"]
    for name, values in EXPECTED.items():
        baked = _at(frames, parsed["tracks"][name])
        for frame, value in zip(FRAMES, values, strict=True):
            assert baked[frame] == pytest.approx(value, abs=1e-12), (name, frame)


def test_csv_bake_from_a_file_writes_every_channel(scene_file, capsys):
    rows = list(csv.reader(io.StringIO(_bake(scene_file, capsys, "--format", "csv"))))
    header, body = rows[0], [[float(cell) for cell in row] for row in rows[1:]]
    table = np.array(body)
    frames = table[:, 0].tolist()
    for name, values in EXPECTED.items():
        column = "cam.tracks.z" if name == "cam.z" else name  # "cam.z" is the world z
        baked = _at(frames, table[:, header.index(column)].tolist())
        for frame, value in zip(FRAMES, values, strict=True):
            assert baked[frame] == pytest.approx(value, abs=1e-12), (name, frame)
