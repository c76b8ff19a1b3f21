"""Rendering parameters and camera attributes: colour, model, size, the visible channel, the
camera's fov channel and its near and far clip, in core and in the scene file."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.scene import (
    CAMERA_COLOUR,
    DEFAULT_COLOUR,
    DEFAULT_MODEL,
    DEFAULT_NEAR,
    MAX_FOV,
    MODELS,
    Camera,
    Scene,
    SceneObject,
)
from core.scene_io import SceneFileError, load_scene, scene_from_dict, scene_to_dict
from core.track import Track

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"


def _header(**fields: Any) -> dict[str, Any]:
    data: dict[str, Any] = {
        "format": "inbetweener-scene",
        "version": 1,
        "fps": 24,
        "frame_range": [1, 100],
        "objects": [],
    }
    data.update(fields)
    return data


def test_defaults_draw_an_object_as_before_a_dart_in_the_old_fill():
    obj = SceneObject("ball")
    assert (obj.colour, obj.model, obj.size) == (DEFAULT_COLOUR, DEFAULT_MODEL, 1.0)
    camera = Camera()
    assert camera.colour == CAMERA_COLOUR
    assert (camera.near, camera.far) == (DEFAULT_NEAR, None)
    assert camera.fov_at(3.0) == camera.fov


def test_models_are_one_tuple_with_the_dart_first():
    assert MODELS[:5] == ("dart", "box", "sphere", "axes", "none")
    for model in MODELS:
        assert SceneObject("a", model=model).model == model


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"colour": "red"}, r"colour: expected a colour #rrggbb"),
        ({"colour": "#12345"}, r"colour: expected a colour"),
        ({"model": "teapot"}, r"model: expected one of dart, box, sphere, axes, none"),
        ({"size": 0.0}, r"size: expected a finite number above 0, got 0.0"),
        ({"size": float("nan")}, r"size:"),
    ],
)
def test_bad_look_is_refused_naming_the_field(arguments, message):
    with pytest.raises(ValueError, match=message):
        SceneObject("a", **arguments)


def test_colour_is_kept_lower_case():
    assert SceneObject("a", colour="#FFaa00").colour == "#ffaa00"


def test_set_look_changes_what_is_given_and_nothing_when_one_is_bad():
    obj = SceneObject("a")
    edit = obj.set_look(colour="#ff0000", size=2.5)
    assert "look" in edit.parts
    assert (obj.colour, obj.model, obj.size) == ("#ff0000", "dart", 2.5)
    with pytest.raises(ValueError, match="model"):
        obj.set_look(colour="#00ff00", model="teapot")
    assert (obj.colour, obj.model, obj.size) == ("#ff0000", "dart", 2.5)


def test_visible_channel_holds_each_key_until_the_next():
    track = Track.from_keys([1.0, 10.0, 20.0], [1.0, 0.0, 1.0])
    obj = SceneObject("a", tracks={"visible": track})
    assert track.interpolations == ("constant",) * 3  # forced, in place
    frames = np.array([-5.0, 1.0, 9.999, 10.0, 15.0, 19.99, 20.0, 50.0])
    expected = [True, True, True, False, False, False, True, True]
    assert obj.visible(frames).tolist() == expected
    assert obj.visible(12.0) is False
    assert SceneObject("b").visible(np.arange(5.0)).all()


def test_a_visible_track_put_in_by_hand_is_still_read_as_constant_keys():
    obj = SceneObject("a")
    obj.tracks["visible"] = Track.from_keys([1.0, 10.0], [1.0, 0.0])  # the plain dict: no check
    assert obj.tracks["visible"].interpolations == ("bezier", "bezier")
    assert obj.visible([1.0, 9.0, 9.99, 10.0]).tolist() == [True, True, True, False]


def test_visible_keys_other_than_zero_and_one_are_refused():
    with pytest.raises(ValueError, match=r"tracks\['visible'\]: expected values 0 \(hidden\)"):
        SceneObject("a", tracks={"visible": Track.from_keys([1.0, 2.0], [1.0, 0.3])})


def test_an_expression_visible_channel_shows_where_it_is_at_least_a_half():
    obj = SceneObject("a", expressions={"visible": "frame >= 10"})
    scene = Scene(objects=[obj])
    assert scene.objects["a"] is obj
    assert obj.visible([9.0, 10.0, 11.0]).tolist() == [False, True, True]


def test_expressions_read_visible_as_one_without_a_channel():
    reader = SceneObject("b", expressions={"y": "a.visible * 3"})
    scene = Scene(objects=[SceneObject("a"), reader])
    assert scene.channels([1.0, 2.0])["b"]["y"].tolist() == [3.0, 3.0]


def test_a_fov_track_is_a_zoom_overriding_the_constant():
    zoom = Track.from_keys([1.0, 11.0], [20.0, 60.0], interpolation="linear")
    camera = Camera(fov=40.0, tracks={"fov": zoom})
    np.testing.assert_allclose(camera.fov_at([1.0, 6.0, 11.0]), [20.0, 40.0, 60.0])
    assert camera.fov == 40.0  # the static value is kept (and saved)


def test_an_overshooting_fov_curve_is_held_inside_the_open_range():
    zoom = Track.from_keys([1.0, 2.0], [170.0, 179.0], interpolation="linear")
    zoom.set_extrapolation("linear")
    camera = Camera(tracks={"fov": zoom})
    assert camera.fov_at(10.0) == MAX_FOV < 180.0


@given(
    near=st.floats(1e-6, 1e6, allow_nan=False),
    gap=st.floats(1e-6, 1e6, allow_nan=False),
)
@settings(max_examples=50, deadline=None)
def test_near_and_far_are_checked_as_a_pair(near, gap):
    far = near + gap
    if not near < far:  # rounding at the ends of the range
        return
    camera = Camera(near=near, far=far)
    assert (camera.near, camera.far) == (near, far)
    with pytest.raises(ValueError, match="near, far: expected near < far"):
        camera.set_clip(far, near)
    assert (camera.near, camera.far) == (near, far)


def test_clip_distances_must_be_positive():
    with pytest.raises(ValueError, match="near"):
        Camera(near=0.0)
    with pytest.raises(ValueError, match="far"):
        Camera(far=-1.0)


# -- the file ---------------------------------------------------------------------------------


def _rich() -> Scene:
    ball = SceneObject(
        "ball",
        colour="#e05a47",
        model="sphere",
        size=0.5,
        tracks={"visible": Track.from_keys([1.0, 12.0], [0.0, 1.0])},
    )
    box = SceneObject("crate", model="box")
    zoom = Track.from_keys([1.0, 24.0], [35.0, 18.0])
    camera = Camera("cam", fov=35.0, tracks={"fov": zoom}, near=0.2, far=500.0, colour="#ffffff")
    return Scene(objects=[ball, box], camera=camera)


def test_render_attributes_round_trip_through_the_file():
    scene = _rich()
    again = scene_from_dict(json.loads(json.dumps(scene_to_dict(scene))))
    ball, crate, cam = again.objects["ball"], again.objects["crate"], again.camera
    assert (ball.colour, ball.model, ball.size) == ("#e05a47", "sphere", 0.5)
    assert crate.model == "box" and crate.colour == DEFAULT_COLOUR
    assert cam is not None and (cam.near, cam.far, cam.colour) == (0.2, 500.0, "#ffffff")
    frames = np.linspace(0.0, 30.0, 61)
    assert np.array_equal(ball.visible(frames), scene.objects["ball"].visible(frames))
    assert np.array_equal(cam.fov_at(frames), scene.camera.fov_at(frames))
    assert scene_to_dict(again) == scene_to_dict(scene)


def test_defaults_are_not_written_so_old_files_keep_their_text():
    data = scene_to_dict(Scene(objects=[SceneObject("a")], camera=Camera()))
    for written in (data["objects"][0], data["camera"]):
        assert not {"colour", "model", "size", "near", "far"} & set(written)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.json")), ids=lambda p: p.name)
def test_every_example_scene_loads_with_the_default_look_unless_it_names_one(path):
    """Files written before objects had a look draw as before; a field given is kept."""
    scene = load_scene(path)
    data = json.loads(path.read_text("utf-8"))
    written = {o["name"]: o for o in [*data["objects"], *filter(None, [data.get("camera")])]}
    for obj in scene.nodes():
        given = written[obj.name]
        assert obj.colour == given.get("colour", obj.default_colour)
        assert obj.model == given.get("model", "dart") and obj.size == given.get("size", 1.0)


def test_a_visible_track_read_from_a_file_gets_constant_keys():
    data = _header(
        objects=[{"name": "a", "tracks": {"visible": {"frames": [1, 5], "values": [1, 0]}}}]
    )
    scene = scene_from_dict(data)
    track = scene.objects["a"].tracks["visible"]
    assert track.interpolations == ("constant", "constant")
    assert scene_to_dict(scene)["objects"][0]["tracks"]["visible"]["interpolation"] == "constant"


def test_a_far_below_the_default_near_is_refused():
    with pytest.raises(SceneFileError, match=r"camera\.far: expected a distance above the default"):
        scene_from_dict(_header(camera={"far": 0.01}))


def test_every_bad_look_in_one_file_is_listed():
    data = _header(
        objects=[{"name": "a", "colour": 3, "model": None, "size": "big"}],
        camera={"near": 0, "tracks": {"fov": {"frames": [1], "values": [0]}}},
    )
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(data)
    where = [path for path, _ in caught.value.problems]
    assert where == [
        "objects[0].colour",
        "objects[0].model",
        "objects[0].size",
        "camera.tracks.fov.values[0]",
        "camera.near",
    ]


def test_gltf_export_writes_the_cameras_clip_and_its_first_frames_fov():
    from core.gltf.convert import yfov_from_fov
    from core.gltf.export import export_scene

    scene = _rich()
    perspective = export_scene(scene).document["cameras"][0]["perspective"]
    first = scene.frame_range[0]
    assert perspective == {"yfov": yfov_from_fov(35.0), "znear": 0.2, "zfar": 500.0}
    assert scene.camera.fov_at(first) == 35.0
    plain = export_scene(Scene(camera=Camera())).document["cameras"][0]["perspective"]
    assert "zfar" not in plain and plain["znear"] == DEFAULT_NEAR


def test_gltf_export_draws_each_model_in_its_colour_and_size():
    from core.gltf.export import MODEL_MARK, export_scene
    from core.models import MODEL_TRIANGLES

    objects = [
        SceneObject("a", colour="#ff0000", model="box", size=2.0),
        SceneObject("b", colour="#ff0000", model="box"),
        SceneObject("c"),
        SceneObject("d", model="axes"),
        SceneObject("e", model="none"),
    ]
    document = export_scene(Scene(objects=objects)).document
    models = {
        node["name"]: node
        for node in document["nodes"]
        if node.get("extras", {}).get("inbetweener") == MODEL_MARK
    }
    assert sorted(models) == ["a model", "b model", "c model"]  # axes and none have no mesh
    assert models["a model"]["scale"] == [2.0, 2.0, 2.0] and "scale" not in models["b model"]
    assert models["a model"]["mesh"] == models["b model"]["mesh"] != models["c model"]["mesh"]
    meshes, materials = document["meshes"], document["materials"]
    box = meshes[models["a model"]["mesh"]]["primitives"][0]
    dart = meshes[models["c model"]["mesh"]]["primitives"][0]
    assert materials[box["material"]]["pbrMetallicRoughness"]["baseColorFactor"] == [1, 0, 0, 1]
    assert (
        not materials[box["material"]]["doubleSided"] and materials[dart["material"]]["doubleSided"]
    )
    expected = [0x8B / 255, 0x9B / 255, 0xB4 / 255, 1.0]
    assert materials[dart["material"]]["pbrMetallicRoughness"]["baseColorFactor"] == expected
    accessors = document["accessors"]
    assert accessors[box["attributes"]["POSITION"]]["count"] == MODEL_TRIANGLES["box"].size // 3
    assert accessors[dart["attributes"]["POSITION"]]["count"] == 9


LOOKS = Path(__file__).resolve().parents[1] / "data" / "looks" / "render_attributes.json"
"""A scene with every render attribute (outside data/good, whose files seed the fuzzer)."""


def test_a_file_with_every_render_attribute_loads_round_trips_and_fits_the_schema(tmp_path):
    from core.scene_io import save_scene
    from tests.core.test_scene_io import SCHEMA, _schema_errors

    data = json.loads(LOOKS.read_text("utf-8"))
    assert _schema_errors(SCHEMA, data) == []
    scene = load_scene(LOOKS)
    ball, marker, cam = scene.objects["ball"], scene.objects["marker"], scene.camera
    assert (ball.colour, ball.model, ball.size) == ("#e05a47", "sphere", 0.75)
    assert ball.tracks["visible"].interpolations == ("constant",) * 3
    assert ball.visible([29.0, 30.0, 40.0]).tolist() == [True, False, True]
    assert marker.visible([23.0, 24.0]).tolist() == [True, False]
    assert cam is not None and cam.fov_at([1.0, 48.0]).tolist() == [35.0, 20.0]
    target = tmp_path / "again.json"
    save_scene(scene, target)
    assert scene_to_dict(load_scene(target)) == scene_to_dict(scene)
    assert _schema_errors(SCHEMA, json.loads(target.read_text("utf-8"))) == []
