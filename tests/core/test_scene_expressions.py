"""Expression channels in a scene: evaluation in dependency order, connections, cycles, files."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.expressions import parse
from core.orientation import LookAtOrientation
from core.quaternion import Quaternion
from core.scene import Camera, Scene, SceneObject
from core.scene_io import SceneFileError, load_scene, save_scene, scene_from_json, scene_to_json
from core.track import Track

FRAMES = np.arange(1.0, 49.0)


def line(a: float, b: float) -> Track:
    """value = a + b·(frame − 1), linear with linear extrapolation."""
    return Track.from_keys(
        [1.0, 2.0], [a, a + b], interpolation="linear", extrapolation="linear", tangent="linear"
    )


def emitter_scene() -> Scene:
    emit = SceneObject("emit", tracks={"x": line(0.0, 0.5), "wing": line(1.0, -0.1)})
    shape = SceneObject(
        "shape",
        parent="emit",
        expressions={"x": "emit.x * 2 + 1", "y": "0.5*sin(frame/8) + emit.wing"},
    )
    watcher = SceneObject("watcher", expressions={"z": "shape.world.y - time", "x": "shape.x"})
    return Scene(fps=24.0, frame_range=(1.0, 48.0), objects=[emit, shape, watcher])


def test_channels_follow_their_expressions_against_numpy_by_hand() -> None:
    scene = emitter_scene()
    f = FRAMES
    emit_x, wing = 0.5 * (f - 1), 1.0 - 0.1 * (f - 1)
    shape_x, shape_y = emit_x * 2 + 1, 0.5 * np.sin(f / 8) + wing
    channels = scene.channels(f)
    np.testing.assert_allclose(channels["shape"]["x"], shape_x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(channels["shape"]["y"], shape_y, rtol=0, atol=1e-12)
    world_shape = np.stack([emit_x + shape_x, shape_y, 0 * f], axis=1)  # parent only translates
    baked = scene.bake(f)
    np.testing.assert_allclose(baked["shape"]["position"], world_shape, atol=1e-12)
    np.testing.assert_allclose(channels["watcher"]["z"], shape_y - f / 24.0, atol=1e-12)
    np.testing.assert_allclose(baked["watcher"]["position"][:, 0], shape_x, atol=1e-12)
    assert list(channels["emit"]) == ["x", "wing"]


def test_speed_of_an_expression_driven_object_is_its_derivative() -> None:
    scene = emitter_scene()
    f = np.array([3.5, 10.0, 20.25])
    vx = 0.5 + 2 * 0.5  # the parent's x rate plus the child's own
    vy = 0.5 / 8 * np.cos(f / 8) - 0.1
    np.testing.assert_allclose(scene.bake(f)["shape"]["speed"], np.hypot(vx, vy), rtol=1e-7)
    shape = scene.objects["shape"]
    np.testing.assert_allclose(shape.local_position(f, 1)[:, 1], vy, rtol=1e-7)
    np.testing.assert_allclose(shape.local_position(f)[:, 0], 2 * 0.5 * (f - 1) + 1, atol=1e-12)


def test_world_state_after_an_edit_follows_the_expressions_reading_the_edited() -> None:
    scene = emitter_scene()
    before = scene.world_state(12.0)
    scene.objects["emit"].set_track("wing", line(5.0, 0.0))
    after = scene.world_state(12.0, before, ["emit"])
    fresh = scene.evaluate(12.0)
    for name, (position, orientation) in fresh.items():
        np.testing.assert_array_equal(after.poses()[name][0], position)
        assert after.poses()[name][1] == orientation
    assert after.poses()["shape"][0][1] == pytest.approx(0.5 * np.sin(12 / 8) + 5.0)


def test_bank_and_scale_expressions_drive_the_transform() -> None:
    spinner = SceneObject("spinner", expressions={"bank": "frame * 2", "scale": "1 + frame / 10"})
    scene = Scene(objects=[spinner])
    baked = scene.bake([5.0])
    assert baked["spinner"]["scale"][0] == pytest.approx(1.5)
    keyed = SceneObject("keyed", tracks={"bank": line(2.0, 2.0)})
    reference = Scene(objects=[keyed]).bake([5.0])["keyed"]["orientation"]
    np.testing.assert_allclose(baked["spinner"]["orientation"], reference, atol=1e-12)


def test_camera_fov_and_look_at_read_by_expressions() -> None:
    ball = SceneObject("ball", expressions={"y": "cam.fov / 10"})
    cam = Camera("cam", fov=30.0, orientation=LookAtOrientation("ball"), tracks={"z": line(9, 0)})
    scene = Scene(objects=[ball], camera=cam)
    position, orientation = scene.evaluate(4.0)["ball"]
    assert position.tolist() == [0.0, 3.0, 0.0] and orientation == Quaternion(1, 0, 0, 0)


def test_connect_is_connectattr_and_refuses_a_cycle_leaving_the_scene_as_it_was() -> None:
    scene = emitter_scene()
    scene.connect("emit.x", "watcher.y", 3.0, -1.0)
    expression = scene.objects["watcher"].expressions["y"]
    found = expression.connection()
    assert found is not None and (found[0].path, found[1], found[2]) == ("emit.x", 3.0, -1.0)
    np.testing.assert_allclose(scene.channels(FRAMES)["watcher"]["y"], 1.5 * (FRAMES - 1) - 1)
    with pytest.raises(ValueError, match=r"dependency cycle: emit\.x → shape\.x → emit\.x"):
        scene.connect("shape.x", "emit.x")
    assert "x" in scene.objects["emit"].tracks and "x" not in scene.objects["emit"].expressions
    with pytest.raises(ValueError, match="source: expected one channel path"):
        scene.connect("emit.x + frame", "watcher.y")
    assert scene.objects["watcher"].expressions["y"] == expression
    with pytest.raises(ValueError, match="target: expected OBJECT\\.CHANNEL"):
        scene.connect("emit.x", "watcher")


def test_a_three_step_cycle_is_named_in_order() -> None:
    a = SceneObject("a", expressions={"x": "b.x"})
    b = SceneObject("b", expressions={"x": "c.custom"})
    c = SceneObject("c", expressions={"custom": "a.x + 1"})
    with pytest.raises(ValueError, match=r"dependency cycle: a\.x → b\.x → c\.custom → a\.x"):
        Scene(objects=[a, b, c])


def test_reading_a_sibling_channel_is_no_cycle() -> None:
    """a.x reads b.y and b.x reads a.x: different channels, so no cycle."""
    a = SceneObject("a", expressions={"x": "b.y"})
    b = SceneObject("b", expressions={"x": "a.x + 1", "y": "frame"})
    channels = Scene(objects=[a, b]).channels([2.0])
    assert (channels["a"]["x"][0], channels["b"]["x"][0]) == (2.0, 3.0)


def test_unknown_references_and_non_finite_values_are_named() -> None:
    with pytest.raises(ValueError, match=r"expressions\['y'\]: column 5: ghost\.x: no object"):
        Scene(objects=[SceneObject("a", expressions={"y": "1 + ghost.x"})])
    scene = Scene(objects=[SceneObject("a", expressions={"y": "1 / (frame - 3)"})])
    with pytest.raises(
        ValueError, match=r"expressions\['y'\] \(1 / \(frame - 3\)\) gave inf at frame 3"
    ):
        scene.bake([1.0, 3.0])
    problems = Scene(objects=[SceneObject("a")]).expression_problems()
    assert problems == []


def test_a_channel_is_keyed_or_an_expression_never_both() -> None:
    obj = SceneObject("a", tracks={"y": line(0, 1)})
    with pytest.raises(ValueError, match=r"expressions\['y'\]: the channel has a track"):
        obj.expressions = {"y": "frame"}
    edit = obj.set_expression("y", "frame * 2")
    assert "channels" in edit.parts and "y" not in obj.tracks and obj.channels == ("y",)
    with pytest.raises(ValueError, match=r"tracks\['y'\]: the channel is an expression"):
        obj.tracks = {"y": line(0, 1)}
    obj.set_track("y", line(0, 1))
    assert obj.channels == ("y",) and obj.expressions == {}
    obj.set_expression("wing", "1")
    obj.remove_track("wing")
    assert obj.channels == ("y",)
    with pytest.raises(ValueError, match=r"expressions\['q'\]: column 1: unknown name 'x'"):
        obj.set_expression("q", "x")


def test_an_object_outside_a_scene_cannot_evaluate_its_expressions() -> None:
    loose = SceneObject("loose", expressions={"x": "frame"})
    with pytest.raises(ValueError, match="channel 'x' is an expression, evaluated by the scene"):
        loose.local_position(1.0)
    scene = Scene(objects=[loose])
    assert loose.local_position(4.0)[0] == 4.0
    scene.remove_object("loose")
    with pytest.raises(ValueError, match="it is in none"):
        loose.local_position(1.0)
    loose.set_expression("scale", "2")
    with pytest.raises(ValueError, match="channel 'scale' is an expression"):
        loose.local_scale(1.0)


def test_removing_an_object_an_expression_reads_is_refused() -> None:
    scene = emitter_scene()
    with pytest.raises(ValueError, match=r"'watcher' \(its z reads it\)"):
        scene.remove_object("shape")


def test_copy_and_restore_keep_expressions() -> None:
    scene = emitter_scene()
    shape = scene.objects["shape"]
    snapshot = shape.copy()
    shape.set_expression("x", "0")
    shape.restore(snapshot)
    assert shape.expressions["x"] == parse("emit.x * 2 + 1")
    assert shape.local_position(3.0)[0] == 3.0


def test_file_round_trip_keeps_every_channel_bit_for_bit(tmp_path) -> None:
    scene = emitter_scene()
    scene.camera = Camera("cam", expressions={"x": "watcher.world.z"})
    path = tmp_path / "expr.json"
    save_scene(scene, path)
    data = json.loads(path.read_text("utf-8"))
    assert data["objects"][1]["tracks"] == {
        "x": {"expression": "emit.x * 2 + 1"},
        "y": {"expression": "0.5*sin(frame/8) + emit.wing"},
    }
    loaded = load_scene(path)
    assert scene_to_json(loaded) == scene_to_json(scene)
    for name, channels in scene.channels(FRAMES).items():
        for channel, values in channels.items():
            np.testing.assert_array_equal(loaded.channels(FRAMES)[name][channel], values)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.sampled_from(["frame", "a.y", "b.x", "sin(time)", "2", "a.world.x"]), min_size=1)
)
def test_any_expression_between_two_objects_loads_or_is_refused_with_a_path(terms) -> None:
    text = " + ".join(terms)
    data = {
        "format": "inbetweener-scene",
        "version": 1,
        "fps": 24,
        "frame_range": [1, 5],
        "objects": [
            {"name": "a", "tracks": {"x": {"expression": text}}},
            {"name": "b", "tracks": {"x": {"expression": "a.y"}}},
        ],
    }
    try:
        scene = scene_from_json(json.dumps(data))
    except SceneFileError as error:
        # a.x reads itself (a.world.x) or b.x (which reads a.y only: fine); a cycle is the only
        # refusal possible here
        assert "a.world.x" in terms
        assert error.problems[0][0] == "objects[0].tracks.x.expression"
        assert "dependency cycle" in error.problems[0][1]
        return
    assert "a.world.x" not in terms
    expected = sum(
        {"frame": FRAMES[:5], "a.y": 0, "b.x": 0, "sin(time)": np.sin(FRAMES[:5] / 24), "2": 2}[t]
        for t in terms
    )
    np.testing.assert_allclose(scene.channels(FRAMES[:5])["a"]["x"], expected, atol=1e-12)


# -- keys from functions ----------------------------------------------------------------------


def test_track_from_function_keys_the_samples_on_the_grid() -> None:
    track = Track.from_function(lambda f: f**2, 1.0, 2.0, 0.25)
    np.testing.assert_array_equal(track.frames, [1.0, 1.25, 1.5, 1.75, 2.0])
    np.testing.assert_array_equal(track.values, track.frames**2)
    assert set(track.interpolations) == {"linear"}
    assert track.evaluate(1.125) == pytest.approx((1.0 + 1.5625) / 2)
    assert len(Track.from_function(lambda f: 3.0, 0.0, 1.0, 0.4)) == 3  # 0, 0.4, 0.8
    smooth = Track.from_function(np.sin, 0.0, 6.0, 1.0, interpolation="bezier", tangent="auto")
    assert set(smooth.interpolations) == {"bezier"}
    with pytest.raises(ValueError, match=r"function: gave shape \(2,\) for 3 frames"):
        Track.from_function(lambda f: f[:2], 0.0, 2.0)
    with pytest.raises(ValueError, match="last: expected last ≥ first"):
        Track.from_function(np.sin, 2.0, 1.0)
    with pytest.raises(ValueError, match="step: 100000001 keys"):
        Track.from_function(np.sin, 0.0, 1.0, 1e-8)


def test_to_keys_bakes_an_expression_channel_to_a_track() -> None:
    scene = emitter_scene()
    expected = scene.channels(np.arange(1.0, 49.0, 3.0))["shape"]["y"]
    edit = scene.to_keys("shape.y", step=3)
    track = scene.objects["shape"].tracks["y"]
    assert "y" not in scene.objects["shape"].expressions and "channels" in edit.parts
    np.testing.assert_array_equal(track.frames, np.arange(1.0, 49.0, 3.0))
    np.testing.assert_array_equal(track.values, expected)
    with pytest.raises(ValueError, match="target: expected an expression channel"):
        scene.to_keys("shape.y")


def test_pickled_and_deep_copied_scenes_evaluate_their_own_objects() -> None:
    import copy
    import pickle

    scene = emitter_scene()
    for twin in (pickle.loads(pickle.dumps(scene)), copy.deepcopy(scene)):
        shape = twin.objects["shape"]
        assert shape._scene is not None and shape._scene() is twin
        np.testing.assert_array_equal(
            shape.local_position(FRAMES), scene.objects["shape"].local_position(FRAMES)
        )
    loose = pickle.loads(pickle.dumps(scene.objects["shape"]))
    with pytest.raises(ValueError, match="it is in none"):
        loose.local_position(1.0)


def test_the_expression_fragment_of_the_format_document_loads_in_a_scene() -> None:
    from pathlib import Path

    doc = Path(__file__).resolve().parents[2] / "docs" / "scene-format.md"
    fragment = next(
        json.loads(b.split("```")[0])
        for b in doc.read_text("utf-8").split("```json\n")[1:]
        if '"expression"' in b.split("```")[0]
    )
    data = {
        "format": "inbetweener-scene",
        "version": 1,
        "fps": 24,
        "frame_range": [1, 10],
        "objects": [{"name": "emit"}, {"name": "ball"}, fragment],
    }
    scene = scene_from_json(json.dumps(data))
    assert set(scene.objects["emitShape"].expressions) == {"x", "y"}


def test_set_expression_in_a_scene_refuses_a_cycle_and_changes_nothing() -> None:
    scene = emitter_scene()
    emit = scene.objects["emit"]
    keyed = emit.tracks["x"]
    with pytest.raises(ValueError, match=r"dependency cycle: emit\.x → shape\.x → emit\.x"):
        emit.set_expression("x", "shape.x")
    assert emit.tracks["x"] is keyed and "x" not in emit.expressions
    with pytest.raises(ValueError, match=r"ghost\.x: no object named 'ghost'"):
        scene.objects["watcher"].set_expression("z", "ghost.x")
    assert scene.objects["watcher"].expressions["z"].text == "shape.world.y - time"


def test_expression_values_evaluates_only_what_the_targets_read() -> None:
    """``expression_values`` equals ``channels`` for each target (world reads included) and
    leaves out the nodes nobody asked for: a channel that cannot be evaluated is never run."""
    scene = emitter_scene()
    frames = np.linspace(1.0, 48.0, 301)
    targets = [("watcher", "z"), ("shape", "y")]
    got = scene.expression_values(targets, frames)
    every = scene.channels(frames)
    assert list(got) == targets
    for name, channel in targets:
        np.testing.assert_array_equal(got[name, channel], every[name][channel])
    wing = 1.0 - 0.1 * (frames - 1.0)
    np.testing.assert_allclose(got["shape", "y"], 0.5 * np.sin(frames / 8.0) + wing)

    lone = SceneObject(
        "lone", tracks={"x": line(0.0, 1.0)}, expressions={"y": "1 / (frame - frame)"}
    )
    scene.add_object(lone)
    with pytest.raises(ValueError, match="expected finite values"):
        scene.channels(frames)  # the whole scene: lone.y is run and fails
    np.testing.assert_array_equal(
        scene.expression_values([("shape", "x")], frames)["shape", "x"], every["shape"]["x"]
    )
    with pytest.raises(ValueError, match=r"lone\.x is not an expression channel"):
        scene.expression_values([("lone", "x")], frames)


def test_expression_problems_of_objects_whose_parent_or_target_is_missing_are_still_reported():
    """expression_problems looks at expressions only: an unknown parent or look-at target (the
    scene's validate refuses it) neither hides their problems nor breaks the check."""
    from core.scene import expression_problems

    orphan = SceneObject("a", parent="ghost", expressions={"x": "b.nothing + frame"})
    lost = SceneObject("b", orientation=LookAtOrientation("nobody"), expressions={"y": "frame"})
    problems = expression_problems({"a": orphan, "b": lost})
    assert [(p.object, p.channel) for p in problems] == [("a", "x")]
    assert expression_problems({"b": lost}) == []
    with pytest.raises(ValueError, match="parent 'ghost' is not in the scene"):
        Scene(objects=[SceneObject("a", parent="ghost")]).validate()


def test_read_by_expression_names_exactly_the_channels_expressions_read() -> None:
    scene = emitter_scene()
    assert scene.read_by_expression("emit", "x") and scene.read_by_expression("emit", "wing")
    assert not scene.read_by_expression("emit", "bank")  # nothing reads it
    assert scene.read_by_expression("shape", "x")  # watcher.x reads it
    assert scene.read_by_expression("shape", "bank")  # shape.world.y: its whole pose is read
    assert not scene.read_by_expression("watcher", "z")


def test_position_sources_are_the_objects_whose_edit_can_move_an_object():
    """Itself, its parents further up, what its and their expressions read (keyed channels and
    world places alike), transitively; not an object it only looks at, nor one reading it."""
    a = SceneObject("a", tracks={"y": Track.from_keys([1.0, 9.0], [0.0, 1.0])})
    b = SceneObject("b", expressions={"x": "a.y * 2"})
    parent = SceneObject("parent", expressions={"z": "b.world.x"})
    child = SceneObject("child", parent="parent")
    target = SceneObject("target")
    watcher = SceneObject(
        "watcher", orientation=LookAtOrientation("child"), expressions={"y": "child.world.y"}
    )
    looker = SceneObject("looker", orientation=LookAtOrientation("target"))
    scene = Scene(objects=[a, b, parent, child, target, watcher, looker])
    assert scene.position_sources("child") == {"child", "parent", "b", "a"}
    assert scene.position_sources("a") == {"a"}
    assert scene.position_sources("looker") == {"looker"}
    assert scene.position_sources("watcher") == {"watcher", "child", "parent", "b", "a"}
    with pytest.raises(ValueError, match="no object or camera 'nobody'"):
        scene.position_sources("nobody")
