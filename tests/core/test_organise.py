"""Organising a scene (core.organise) and the parent offset it relies on (core.transform)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core import organise
from core.edits import OBJECT_PARTS
from core.orientation import FixedOrientation, LookAtOrientation, PathOrientation
from core.quaternion import Quaternion
from core.scene import Camera, Scene, SceneObject
from core.scene_io import SceneFileError, load_scene, scene_from_dict, scene_to_dict
from core.transform import Transform
from tests.core.test_orientation import Helix, linear_motion
from tests.core.test_scene import arm_scene, constant, line, rich_scene

FRAMES = np.linspace(1.0, 40.0, 79)
SHOWCASE = Path(__file__).resolve().parents[2] / "resources" / "examples" / "showcase.json"

unit = st.floats(-1.0, 1.0, allow_nan=False)
quaternions = st.tuples(unit, unit, unit, unit).filter(lambda q: sum(c * c for c in q) > 0.01)
vectors = st.tuples(*[st.floats(-50.0, 50.0, allow_nan=False)] * 3)
scales = st.floats(0.05, 20.0)
transforms = st.builds(Transform, vectors, quaternions, scales)


def poses(scene: Scene, frame: float) -> dict[str, tuple[np.ndarray, np.ndarray, float]]:
    state = scene.world_state(frame)
    return {name: (p, q.as_array(), state.scale(name)) for name, (p, q) in state.poses().items()}


def assert_same_pose(a, b, tol: float = 1e-9) -> None:
    (pa, qa, sa), (pb, qb, sb) = a, b
    assert np.allclose(pa, pb, atol=tol, rtol=0.0), (pa, pb)
    # q and −q are one rotation
    assert min(np.abs(qa - qb).max(), np.abs(qa + qb).max()) <= tol, (qa, qb)
    assert sa == pytest.approx(sb, rel=tol)


# -- transforms -----------------------------------------------------------------------------------


def test_a_transform_moves_rotates_and_scales_as_worked_by_hand():
    quarter = Quaternion.from_axis_angle((0, 0, 1), math.pi / 2)  # (1, 0, 0) → (0, 1, 0)
    t = Transform((1.0, 2.0, 3.0), quarter, 2.0)
    assert np.allclose(t.apply((1.0, 0.0, 0.0)), (1.0, 4.0, 3.0))
    assert np.allclose(t.apply_vectors((1.0, 0.0, 0.0)), (0.0, 2.0, 0.0))
    assert np.allclose(t.inverse().apply((1.0, 4.0, 3.0)), (1.0, 0.0, 0.0))
    assert Transform().is_identity and not t.is_identity
    assert Transform((0, 0, 0), -quarter) == Transform((0, 0, 0), quarter)  # one sign per rotation


@settings(deadline=None, max_examples=60)
@given(transforms, transforms, vectors)
def test_composing_transforms_is_applying_them_in_turn_and_the_inverse_undoes(a, b, x):
    both = a.then(b).apply(x)
    scale = 1.0 + np.abs(both).max()
    assert np.allclose(both, b.apply(a.apply(x)), atol=1e-9 * scale, rtol=0.0)
    assert np.allclose(a.inverse().apply(a.apply(x)), x, atol=1e-9 * (1 + np.abs(a.apply(x)).max()))


def test_transforms_refuse_bad_input_by_name():
    with pytest.raises(ValueError, match="position: expected 3 finite numbers"):
        Transform((0.0, math.nan, 0.0))
    with pytest.raises(ValueError, match="orientation"):
        Transform((0, 0, 0), (0, 0, 0, 0))
    with pytest.raises(ValueError, match="scale"):
        Transform((0, 0, 0), None, 0.0)
    with pytest.raises(ValueError, match="parent_offset: expected a Transform"):
        SceneObject("a", parent_offset=(1, 2, 3))  # type: ignore[arg-type]


# -- the parent offset in the scene ---------------------------------------------------------------


def test_a_still_root_object_stands_where_its_offset_puts_it():
    offset = Transform((1.0, -2.0, 0.5), Quaternion.from_axis_angle((1, 1, 0), 0.7), 3.0)
    scene = Scene(objects=[SceneObject("a", parent_offset=offset)])
    p, q, s = poses(scene, 5.0)["a"]
    assert np.allclose(p, offset.position) and s == pytest.approx(3.0)
    assert np.allclose(q, offset.quaternion)


def test_a_child_with_an_offset_is_placed_by_parent_then_offset_then_its_own_pose():
    scene = arm_scene()
    offset = Transform((0.0, 0.5, 0.0), Quaternion.from_axis_angle((0, 0, 1), 0.3), 0.5)
    plain = poses(scene, 7.0)
    scene.objects["hand"].parent_offset = offset
    got = poses(scene, 7.0)["hand"]
    p_elbow, q_elbow, s_elbow = plain["elbow"]
    elbow = Transform(p_elbow, q_elbow, s_elbow)
    own = np.array([0.5, 0.0, 0.25])  # the hand's x/z tracks
    assert np.allclose(got[0], elbow.apply(offset.apply(own)), atol=1e-12)
    expected_q = (offset.orientation * Quaternion(*q_elbow)).as_array()
    assert min(np.abs(got[1] - expected_q).max(), np.abs(got[1] + expected_q).max()) < 1e-12
    assert got[2] == pytest.approx(s_elbow * 0.5)


@settings(deadline=None, max_examples=15)
@given(st.floats(1.5, 9.5), transforms)
def test_world_speed_with_offsets_matches_finite_differences(frame, offset):
    # Parents that turn smoothly (slerp between two keys, a Frenet frame on a helix): the
    # difference quotient is a fair oracle there.
    scene = arm_scene()
    helix = SceneObject(
        "helix", position=linear_motion(Helix(), 1.0, 45.0), orientation=PathOrientation("frenet")
    )
    rider = SceneObject("rider", parent="helix", tracks={"x": line(1.0, 0.05)})
    scene.arrange([*scene.objects.values(), helix, rider], None)
    names = ("shoulder", "elbow", "hand", "helix", "rider")
    for name in names:
        scene.node(name).parent_offset = offset
    h = 1e-4
    baked = scene.bake(np.array([frame - h, frame, frame + h]))
    for name in names:
        p = baked[name]["position"]
        numeric = np.linalg.norm(p[2] - p[0]) / (2 * h)
        assert baked[name]["speed"][1] == pytest.approx(numeric, rel=1e-5, abs=1e-6), name


def test_a_look_at_object_with_an_offset_still_looks_at_its_target():
    scene = rich_scene()
    before = scene.bake(FRAMES)["rider"]["orientation"]
    scene.objects["rider"].parent_offset = Transform(
        (1.0, 2.0, 3.0), Quaternion.from_axis_angle((0, 1, 0), 1.1), 2.0
    )
    after = scene.bake(FRAMES)
    forward_before = np.array([Quaternion(*q).rotate((0, 0, -1)) for q in before])
    view = after["plane"]["position"] - after["rider"]["position"]
    view /= np.linalg.norm(view, axis=1)[:, None]
    forward = np.array([Quaternion(*q).rotate((0, 0, -1)) for q in after["rider"]["orientation"]])
    assert np.allclose(forward, view, atol=1e-9)
    assert not np.allclose(forward, forward_before)  # it moved, and still aims


# -- the scene file -------------------------------------------------------------------------------


def test_the_parent_offset_round_trips_through_the_scene_file_and_its_schema():
    from tests.core.test_scene_io import SCHEMA, _schema_errors

    scene = load_scene(SHOWCASE)
    offset = Transform((1.5, -2.0, 0.25), Quaternion(0.9, 0.1, -0.3, 0.2), 1.75)
    scene.objects["propeller"].parent_offset = offset
    assert scene.camera is not None
    scene.camera.parent_offset = Transform((0.0, 1.0, 0.0))
    data = scene_to_dict(scene)
    assert data["objects"][1]["parent_offset"] == {
        "position": offset.position.tolist(),
        "orientation": offset.quaternion.tolist(),
        "scale": 1.75,
    }
    assert "parent_offset" not in data["objects"][0]  # the identity is not written
    assert _schema_errors(SCHEMA, data) == []
    back = scene_from_dict(data)
    assert back.objects["propeller"].parent_offset == offset
    assert back.camera is not None and back.camera.parent_offset == Transform((0.0, 1.0, 0.0))
    for name, baked in back.bake(FRAMES).items():
        assert np.array_equal(baked["position"], scene.bake(FRAMES)[name]["position"])


def test_bad_parent_offsets_are_refused_with_their_json_path():
    data = scene_to_dict(load_scene(SHOWCASE))
    data["objects"][1]["parent_offset"] = {"position": [1, 2], "orientation": [0, 0, 0, 0]}
    data["objects"][2]["parent_offset"] = {"scale": -1, "turn": 3}
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(data)
    text = str(caught.value)
    assert "objects[1].parent_offset.position: expected [x, y, z]" in text
    assert "objects[1].parent_offset.orientation: the zero quaternion is not a rotation" in text
    assert "objects[2].parent_offset.scale: expected a finite number > 0, got -1" in text
    assert "objects[2].parent_offset.turn: unknown field" in text


# -- names ----------------------------------------------------------------------------------------


def test_unique_names_count_on_as_blender_does():
    scene = Scene(objects=[SceneObject("ball"), SceneObject("ball.001"), SceneObject("cube.007")])
    assert organise.unique_name(scene, "box") == "box"
    assert organise.unique_name(scene, "ball") == "ball.002"
    assert organise.unique_name(scene, "ball.001") == "ball.002"
    assert organise.unique_name(scene, "cube.007") == "cube.001"


# -- adding ---------------------------------------------------------------------------------------


def test_adding_objects_and_the_camera():
    scene = Scene()
    edit = organise.add_object(scene)
    again = organise.add_object(scene, "object", parent="object")
    assert edit.added == ("object",) and again.added == ("object.001",)
    assert list(scene.objects) == ["object", "object.001"]
    assert scene.objects["object.001"].parent == "object"
    assert edit.objects["object"].parts == frozenset(OBJECT_PARTS)
    camera = organise.add_camera(scene)
    assert camera.added == ("camera",) and isinstance(scene.camera, Camera)
    with pytest.raises(ValueError, match="the scene has a camera already \\('camera'\\)"):
        organise.add_camera(scene)
    with pytest.raises(ValueError, match="parent: no object named 'nobody'"):
        organise.add_object(scene, parent="nobody")
    assert list(scene.objects) == ["object", "object.001"]


def test_adding_a_shape_gives_an_object_drawn_as_a_circle_keyed_at_the_frame():
    scene = Scene(objects=[SceneObject("shape"), SceneObject("arm")])
    edit = organise.add_shape(scene, 12.5, parent="arm")
    assert edit.added == ("shape.001",) and list(scene.objects) == ["shape", "arm", "shape.001"]
    made = scene.objects["shape.001"]
    assert made.parent == "arm" and made.model == "shape" and made.tracks == {}
    keys = made.shape
    assert keys is not None and keys.frames.tolist() == [12.5] and keys.closed
    points = keys.shapes[0].points
    assert points.shape == (12, 2)
    np.testing.assert_allclose(np.hypot(*points.T), 1.0)
    outline = scene.shapes(40.0)["shape.001"]  # one key holds at every frame
    np.testing.assert_allclose(np.hypot(*outline[:, :2].T), 1.0, atol=1e-12)
    before = list(scene.objects)
    for bad, message in (
        (lambda: organise.add_shape(scene, 1.0, parent="nobody"), "parent: no object named"),
        (lambda: organise.add_shape(scene, float("inf")), "frame"),
        (lambda: organise.add_shape(scene, 1.0, ""), "name"),
    ):
        with pytest.raises(ValueError, match=message):
            bad()
    assert list(scene.objects) == before


# -- duplicating ----------------------------------------------------------------------------------


def test_a_duplicate_with_animation_moves_as_its_original():
    scene = rich_scene()
    edit = organise.duplicate(scene, ["plane", "wing"], 10.0)
    assert edit.added == ("plane.001", "wing.001")
    assert list(scene.objects)[:4] == ["plane", "plane.001", "wing", "wing.001"]
    assert scene.objects["wing.001"].parent == "plane.001"  # the copied parent's copy
    baked = scene.bake(FRAMES)
    for name in ("plane", "wing"):
        assert np.allclose(baked[name]["position"], baked[f"{name}.001"]["position"], atol=1e-12)
    assert scene.objects["plane.001"].tracks is not scene.objects["plane"].tracks


def test_a_duplicate_looks_at_the_copy_of_a_copied_target_else_at_the_same_one():
    scene = rich_scene()
    organise.duplicate(scene, ["rider"], 1.0)
    assert scene.objects["rider.001"].look_at_target == "plane"
    organise.duplicate(scene, ["rider", "plane"], 1.0)
    assert scene.objects["rider.002"].look_at_target == "plane.001"


@settings(deadline=None, max_examples=10)
@given(st.floats(1.0, 40.0))
def test_a_duplicate_without_animation_stands_still_where_its_original_is(frame):
    scene = rich_scene()
    organise.duplicate(scene, ["wing", "rider"], frame, animation=False)
    copy = scene.objects["wing.001"]
    assert copy.tracks == {} and copy.position is None
    assert isinstance(copy.orientation, FixedOrientation)
    at = poses(scene, frame)
    for name in ("wing", "rider"):
        assert_same_pose(at[f"{name}.001"], at[name])
    # still: its world pose moves only with its parent (rider's parent "spinner" moves)
    assert scene.objects["rider.001"].parent == "spinner"


def test_names_given_as_one_string_are_refused():
    for operation in (organise.duplicate, organise.delete):
        with pytest.raises(ValueError, match="names: expected object names, got the string"):
            operation(rich_scene(), "plane", 1.0)
    with pytest.raises(ValueError, match="names: expected object names"):
        organise.move(rich_scene(), "plane", None, 1.0)


def test_the_camera_cannot_be_duplicated():
    with pytest.raises(ValueError, match="'camera' is the camera; a scene has one camera"):
        organise.duplicate(rich_scene(), ["camera"], 1.0)


# -- deleting -------------------------------------------------------------------------------------


def test_deleting_an_object_with_its_children():
    scene = arm_scene()
    edit = organise.delete(scene, ["elbow"], 1.0)
    assert list(scene.objects) == ["shoulder"] and edit.removed == ("elbow", "hand")


@settings(deadline=None, max_examples=10)
@given(st.floats(1.0, 20.0))
def test_deleting_a_parent_and_keeping_its_children_keeps_their_world_pose(frame):
    scene = arm_scene()
    before = poses(scene, frame)
    edit = organise.delete(scene, ["elbow"], frame, children="keep")
    assert scene.objects["hand"].parent == "shoulder"
    assert edit.removed == ("elbow",) and edit.objects["hand"].parts == frozenset({"parent"})
    assert_same_pose(poses(scene, frame)["hand"], before["hand"])
    organise.delete(scene, ["shoulder"], frame, children="keep")
    assert scene.objects["hand"].parent is None
    assert_same_pose(poses(scene, frame)["hand"], before["hand"])


def test_deleting_what_another_object_looks_at_is_refused_and_changes_nothing():
    scene = rich_scene()
    with pytest.raises(ValueError, match="cannot delete 'plane', 'wing': 'rider' looks at 'plane'"):
        organise.delete(scene, ["plane"], 1.0)
    assert "plane" in scene.objects and "wing" in scene.objects
    organise.delete(scene, ["camera", "rider", "plane"], 1.0)
    assert scene.camera is None and "wing" not in scene.objects
    with pytest.raises(ValueError, match="children: expected one of delete, keep"):
        organise.delete(scene, ["helix"], 1.0, children="orphan")


# -- renaming -------------------------------------------------------------------------------------


def test_renaming_carries_children_and_look_at_targets_along():
    scene = rich_scene()
    old_plane, old_wing = scene.objects["plane"], scene.objects["wing"]
    baked = scene.bake(FRAMES)
    edit = organise.rename(scene, "plane", "glider")
    assert list(scene.objects) == ["glider", "wing", "spinner", "helix", "rider"]
    assert scene.objects["wing"].parent == "glider"
    assert scene.objects["rider"].look_at_target == "glider"
    assert dict(edit.renamed) == {"plane": "glider"}
    assert edit.objects["wing"].parts == frozenset({"parent"})
    assert edit.objects["rider"].parts == frozenset({"orientation"})
    # nothing changed in place: the objects that were in the scene are the before-state
    assert old_plane.name == "plane" and old_wing.parent == "plane"
    again = scene.bake(FRAMES)
    for name, data in baked.items():
        assert np.array_equal(again["glider" if name == "plane" else name]["position"],
                              data["position"])  # fmt: skip
    organise.rename(scene, "wing", "camera.rig")
    organise.rename(scene, "glider", "plane")
    assert scene.objects["camera.rig"].parent == "plane"


def test_renaming_is_refused_clearly_and_the_same_name_changes_nothing():
    scene = rich_scene()
    with pytest.raises(ValueError, match="new: the name 'wing' is already taken"):
        organise.rename(scene, "plane", "wing")
    with pytest.raises(ValueError, match="new: the name 'camera' is already taken"):
        organise.rename(scene, "plane", "camera")
    with pytest.raises(ValueError, match="new: expected a non-empty name"):
        organise.rename(scene, "plane", "  ")
    with pytest.raises(ValueError, match="old: no object named 'nobody'"):
        organise.rename(scene, "nobody", "x")
    assert organise.rename(scene, "plane", "plane").is_identity
    organise.rename(scene, "camera", "eye")
    assert scene.camera is not None and scene.camera.name == "eye"
    assert isinstance(scene.camera.orientation, LookAtOrientation)


# -- re-parenting ---------------------------------------------------------------------------------

NAMES = ["plane", "wing", "spinner", "helix", "rider", "camera"]


@settings(deadline=None, max_examples=40)
@given(st.sampled_from(NAMES), st.sampled_from([None, *NAMES]), st.floats(1.0, 45.0))
def test_reparenting_keeps_the_world_pose_at_the_frame(name, parent, frame):
    scene = rich_scene()
    scene.objects["spinner"].scale = 1.7
    if parent == name or parent in organise.descendants(scene, name):
        with pytest.raises(ValueError, match="parent: "):
            organise.reparent(scene, name, parent, frame)
        return
    before = poses(scene, frame)
    try:
        edit = organise.reparent(scene, name, parent, frame)
    except ValueError as error:  # looking at one's own descendant: a dependency cycle
        assert "dependency cycle" in str(error)
        return
    assert scene.node(name).parent == parent
    if not edit.is_identity:
        assert edit.objects[name].parts == frozenset({"parent"})
    after = poses(scene, frame)
    for other in before:
        assert_same_pose(after[other], before[other])


def test_reparenting_without_keeping_the_transform_keeps_the_local_pose():
    scene = arm_scene()
    organise.reparent(scene, "hand", None, 3.0, keep_transform=False)
    p, _, _ = poses(scene, 3.0)["hand"]
    assert np.allclose(p, (0.5, 0.0, 0.25))
    assert scene.objects["hand"].parent_offset.is_identity


def test_a_reparented_child_follows_its_new_parent_afterwards():
    scene = arm_scene()
    organise.reparent(scene, "hand", "shoulder", 4.0)
    shoulder = [poses(scene, f)["shoulder"] for f in (4.0, 8.0)]
    hand = [poses(scene, f)["hand"][0] for f in (4.0, 8.0)]
    (p0, q0, s0), (p1, q1, s1) = shoulder
    own = Transform(p0, q0, s0).inverse().apply(hand[0])  # in the shoulder's space
    assert np.allclose(Transform(p1, q1, s1).apply(own), hand[1], atol=1e-12)


@settings(deadline=None, max_examples=15)
@given(st.floats(1.0, 45.0), st.sampled_from([None, 0, 2, 3]))
def test_moving_several_objects_keeps_their_world_poses_and_places_them(frame, index):
    scene = rich_scene()
    before = poses(scene, frame)
    edit = organise.move(scene, ["wing", "helix"], "spinner", frame, index)
    assert scene.objects["wing"].parent == scene.objects["helix"].parent == "spinner"
    assert set(edit.objects) == {"wing", "helix"}
    if index is not None:
        assert list(scene.objects)[index : index + 2] == ["wing", "helix"]
    after = poses(scene, frame)
    for name in before:
        assert_same_pose(after[name], before[name])
    with pytest.raises(ValueError, match="parent: 'rider' is 'spinner' or below it"):
        organise.move(scene, ["spinner"], "rider", frame)


def test_reordering_moves_an_object_among_the_objects():
    scene = rich_scene()
    edit = organise.reorder(scene, "helix", 0)
    assert list(scene.objects)[:2] == ["helix", "plane"] and edit.reordered
    assert organise.reorder(scene, "helix", 0).is_identity
    with pytest.raises(ValueError, match="'camera' is the camera"):
        organise.reorder(scene, "camera", 0)
    with pytest.raises(ValueError, match="index"):
        organise.reorder(scene, "helix", 9)


# -- undo: arrangements ---------------------------------------------------------------------------


OPERATIONS = {
    "add": lambda s: organise.add_object(s, "plane"),
    "camera": lambda s: (organise.delete(s, ["camera"], 1.0), organise.add_camera(s))[1],
    "duplicate": lambda s: organise.duplicate(s, ["plane", "rider"], 5.0, animation=False),
    "delete": lambda s: organise.delete(s, ["spinner"], 12.0, children="keep"),
    "rename": lambda s: organise.rename(s, "plane", "glider"),
    "reparent": lambda s: organise.reparent(s, "helix", "rider", 9.0),
    "reorder": lambda s: organise.reorder(s, "rider", 1),
}


@pytest.mark.parametrize("name", sorted(OPERATIONS))
def test_arrangements_put_back_the_scene_before_and_after_an_edit(name):
    scene = rich_scene()
    objects, camera = list(scene.objects.values()), scene.camera
    baked_before = scene.bake(FRAMES)
    if name == "camera":  # two edits: the arrangement spans both
        OPERATIONS[name](scene)
    else:
        OPERATIONS[name](scene)
    baked_after = scene.bake(FRAMES)
    order_after = [node.name for node in scene.nodes()]
    before, after = organise.arrangements(objects, camera, scene)
    for _ in range(2):
        organise.arrange(scene, before)
        assert [node.name for node in scene.nodes()] == [o.name for o in [*objects, camera]]
        for key, data in scene.bake(FRAMES).items():
            assert np.array_equal(data["position"], baked_before[key]["position"])
        organise.arrange(scene, after)
        assert [node.name for node in scene.nodes()] == order_after
        for key, data in scene.bake(FRAMES).items():
            assert np.array_equal(data["position"], baked_after[key]["position"])


def test_scene_arrange_is_all_or_nothing():
    scene = rich_scene()
    objects = list(scene.objects.values())
    with pytest.raises(ValueError, match="parent 'plane' is not in the scene"):
        scene.arrange(objects[1:], scene.camera)
    assert list(scene.objects.values()) == objects
    lone = SceneObject("lone", tracks={"x": line(0.0, 1.0), "y": constant(2.0)})
    scene.arrange([lone], None)
    assert list(scene.objects) == ["lone"] and scene.camera is None


def test_a_transform_is_the_identity_exactly_when_it_changes_nothing():
    assert Transform().is_identity
    assert Transform((-0.0, 0.0, -0.0), (1.0, -0.0, 0.0, 0.0), 1.0).is_identity
    assert not Transform((0.0, 1e-300, 0.0)).is_identity
    assert not Transform(orientation=(1.0, 1e-12, 0.0, 0.0)).is_identity
    assert not Transform(scale=1.0 + 2e-16).is_identity


def _reading_scene() -> Scene:
    from core.track import Track

    bird = SceneObject(
        "bird",
        tracks={"y": Track.from_keys([1.0, 24.0], [0.0, 3.0])},
        expressions={"x": "bird.y * 0.5"},  # it reads itself
    )
    beacon = SceneObject("beacon", expressions={"x": "bird.y * 2 + bird.world.x", "z": "bird2.y"})
    bird2 = SceneObject("bird2", tracks={"y": Track.from_keys([1.0, 24.0], [1.0, 2.0])})
    return Scene(frame_range=(1.0, 24.0), objects=[bird, beacon, bird2])


def test_a_rename_rewrites_every_expression_reading_the_object():
    """As a look-at target follows a rename, so does an expression's OBJECT (Blender's driver
    targets follow theirs): the scene evaluates as before, nothing else is touched."""
    scene = _reading_scene()
    before = scene.bake()
    edit = organise.rename(scene, "bird", "robin")
    assert scene.objects["beacon"].expressions["x"].text == "robin.y * 2 + robin.world.x"
    assert scene.objects["beacon"].expressions["z"].text == "bird2.y"  # another object
    assert scene.objects["robin"].expressions["x"].text == "robin.y * 0.5"
    assert "channels" in edit.objects["beacon"].parts and set(edit.objects["beacon"].tracks) == {
        "x"
    }
    after = scene.bake()
    for name, new in (("bird", "robin"), ("beacon", "beacon"), ("bird2", "bird2")):
        for key, values in before[name].items():
            np.testing.assert_array_equal(after[new][key], values)


@pytest.mark.parametrize("new", ["my bird", "pi", "frame", "lambda", "sin"])
def test_a_rename_an_expression_could_not_write_is_refused_and_changes_nothing(new):
    scene = _reading_scene()
    before = scene_to_dict(scene)
    with pytest.raises(ValueError, match=f"{new!r} cannot be written there"):
        organise.rename(scene, "bird", new)
    assert scene_to_dict(scene) == before
