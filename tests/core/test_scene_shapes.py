"""Shapes in a scene: the morph channel times them (track, expression or the key frames), the file
stores them losslessly, and undo snapshots keep them."""

from __future__ import annotations

import json

import numpy as np
import pytest

from core.scene import MORPH_CHANNEL, Scene, SceneObject
from core.scene_io import SceneFileError, load_scene, save_scene, scene_from_json, scene_to_json
from core.shape import Shape, ShapeKeys
from core.track import Track

SQUARE = [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]]
TRIANGLE = [[0.0, 2.0], [-2.0, -1.0], [2.0, -1.0]]


def _keys(interpolation: str = "intrinsic", count: int | None = None) -> ShapeKeys:
    return ShapeKeys(
        [1, 25],
        [Shape(SQUARE, closed=True), Shape(TRIANGLE, closed=True)],
        [[[0, 0], [2, 1]]],
        interpolation,
        count,
    )


def _scene(obj: SceneObject) -> Scene:
    scene = Scene(fps=24, frame_range=(1, 48))
    scene.add_object(obj)
    return scene


def test_without_a_morph_channel_the_key_frames_time_the_shape():
    keys = _keys()
    scene = _scene(SceneObject("blob", shape=keys))
    frames = np.array([1.0, 7.0, 13.0, 25.0, 40.0])
    assert np.array_equal(scene.shapes(frames)["blob"], keys.at(frames))
    assert scene.shapes(13.0)["blob"].shape == (keys.point_count, 2)
    assert set(scene.node("blob").key_frames()) == {1.0, 25.0}


def test_a_morph_track_maps_frames_to_the_key_parameter_with_its_ease():
    keys = _keys()
    morph = Track.from_keys([10, 20], [0, 1], interpolation="sine-in-out")
    scene = _scene(SceneObject("blob", tracks={MORPH_CHANNEL: morph}, shape=keys))
    frames = np.linspace(0, 30, 31)
    expected = keys.at_parameter(morph.evaluate(frames))
    assert np.array_equal(scene.shapes(frames)["blob"], expected)
    # held before the first morph key, then the sine ease: a quarter of the way at frame 12.5…
    assert np.array_equal(scene.shapes(5.0)["blob"], keys.at_parameter(0.0))
    half = 0.5 * (1 - np.cos(np.pi * 0.25))
    assert np.allclose(scene.shapes(12.5)["blob"], keys.at_parameter(half), atol=1e-9)
    assert set(scene.node("blob").key_frames()) == {10.0, 20.0}  # the morph's keys, not the shape's


def test_a_morph_expression_is_evaluated_by_the_scene():
    keys = _keys()
    driver = SceneObject("driver", tracks={"y": Track.from_keys([0, 48], [0, 1], "linear")})
    scene = _scene(driver)
    scene.add_object(SceneObject("blob", expressions={MORPH_CHANNEL: "driver.y * 2"}, shape=keys))
    frames = np.array([0.0, 12.0, 24.0])
    assert np.allclose(scene.shapes(frames)["blob"], keys.at_parameter(frames / 24.0))


def test_set_shape_reports_the_shape_part_and_a_snapshot_restores_it():
    obj = SceneObject("blob")
    edit = obj.set_shape(_keys())
    assert edit.parts == frozenset({"shape"})
    snapshot = obj.copy()
    assert snapshot.shape is obj.shape  # immutable: shared, not copied
    obj.set_shape(None)
    obj.restore(snapshot)
    assert obj.shape == _keys()
    with pytest.raises(ValueError, match="shape: expected ShapeKeys or None"):
        obj.shape = [[0, 0], [1, 1]]  # type: ignore[assignment]
    with pytest.raises(ValueError, match="object 'x' has no shape"):
        SceneObject("x").morph_parameter([1.0])


@pytest.mark.parametrize("interpolation", ["linear", "spline", "intrinsic"])
def test_a_shape_survives_save_and_load_exactly(interpolation, tmp_path):
    keys = _keys(interpolation, count=17)
    scene = _scene(SceneObject("blob", shape=keys))
    target = tmp_path / "shapes.json"
    save_scene(scene, target)
    loaded = load_scene(target).node("blob").shape
    assert loaded == keys and loaded is not None and loaded.point_count == 17
    frames = np.linspace(0, 30, 13)
    assert np.array_equal(loaded.at(frames), keys.at(frames))


def test_the_file_form_is_the_documented_one():
    text = scene_to_json(_scene(SceneObject("blob", shape=_keys())))
    stored = json.loads(text)["objects"][0]["shape"]
    assert stored == {
        "keys": [
            {"frame": 1.0, "points": SQUARE, "closed": True},
            {"frame": 25.0, "points": TRIANGLE, "closed": True},
        ],
        "correspondences": [[[0, 0], [2, 1]]],
        "interpolation": "intrinsic",
    }


def test_a_file_with_many_shape_problems_lists_each_at_its_path():
    data = json.loads(scene_to_json(_scene(SceneObject("blob", shape=_keys()))))
    shape = data["objects"][0]["shape"]
    shape["keys"][0]["frame"] = "one"
    shape["keys"][1]["closed"] = "yes"
    shape["interpolation"] = 3
    with pytest.raises(SceneFileError) as error:
        scene_from_json(json.dumps(data))
    assert error.value.problems == [
        ("objects[0].shape.keys[0].frame", 'expected a finite number, got "one"'),
        ("objects[0].shape.keys[1].closed", 'expected true or false, got "yes"'),
        ("objects[0].shape.interpolation", "expected a shape interpolation name, got 3"),
    ]


def test_the_shape_fragment_of_the_format_document_loads_and_morphs():
    from pathlib import Path

    doc = Path(__file__).resolve().parents[2] / "docs" / "scene-format.md"
    fragment = next(
        json.loads(b.split("```")[0])
        for b in doc.read_text("utf-8").split("```json\n")[1:]
        if '"correspondences"' in b.split("```")[0]
    )
    data = {
        "format": "inbetweener-scene",
        "version": 1,
        "fps": 24,
        "frame_range": [1, 25],
        "objects": [{"name": "blob", "shape": fragment}],
    }
    scene = scene_from_json(json.dumps(data))
    assert scene.node("blob").shape == _keys()
