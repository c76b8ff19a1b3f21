from __future__ import annotations

import math
import sys
import types

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.orientation import (
    LOCAL_FORWARD,
    LOCAL_UP,
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    PathOrientation,
)
from core.quaternion import Quaternion, angular_distance, rotate_vectors
from core.scene import ANGULAR_STEP, Camera, Scene, SceneObject
from core.splines import catmull_rom, linear, natural_cubic
from core.timing import EaseTiming, PathMotion
from core.track import Track
from tests.core._steps import run_steps
from tests.core.test_orientation import Helix, PolynomialTrack, linear_motion


def constant(value: float) -> Track:
    """A one-key Track: the value at every frame."""
    return Track.from_keys([0.0], [value])


def line(value: float, slope: float) -> Track:
    """value + slope · frame at every frame: two linear keys, linear extrapolation."""
    return Track.from_keys([0.0, 1.0], [value, value + slope], "linear", extrapolation="linear")


def rz(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def ry(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def spin(axis, degrees_at_10: float) -> KeyedOrientation:
    """Keys at frames 0 and 10: identity, then +degrees right-handed about axis (slerp: linear)."""
    turned = Quaternion.from_axis_angle(axis, math.radians(degrees_at_10))
    return KeyedOrientation([0.0, 10.0], [Quaternion.identity(), turned])


def arm_scene() -> Scene:
    """Shoulder at (0, 1, 0), scale 2, turning 9°/frame about z; elbow 1 unit out along its x,
    turning 6°/frame about its y; hand at (0.5, 0, 0.25) from the elbow."""
    shoulder = SceneObject(
        "shoulder", tracks={"y": constant(1.0)}, orientation=spin((0, 0, 1), 90.0), scale=2.0
    )
    elbow = SceneObject(
        "elbow", parent="shoulder", tracks={"x": constant(1.0)}, orientation=spin((0, 1, 0), 60.0)
    )
    hand = SceneObject("hand", parent="elbow", tracks={"x": constant(0.5), "z": constant(0.25)})
    return Scene(objects=[shoulder, elbow, hand])


# -- positions ----------------------------------------------------------------------------------


def test_tracks_give_the_position_with_missing_channels_zero_and_scale_one():
    obj = SceneObject("ball", tracks={"x": line(0.0, 2.0), "z": constant(-1.0)})
    scene = Scene(objects=[obj])
    baked = scene.bake([0.0, 1.0, 5.0])["ball"]
    assert np.array_equal(baked["position"], [[0, 0, -1], [2, 0, -1], [10, 0, -1]])
    assert np.array_equal(baked["scale"], [1.0, 1.0, 1.0])
    assert np.allclose(baked["orientation"], [[1, 0, 0, 0]] * 3)


def test_a_path_motion_gives_the_position_and_xyz_tracks_offset_it():
    motion = linear_motion(catmull_rom([[0, 0, 0], [2, 1, 0], [4, 0, 1], [6, 2, 2]]), 1.0, 30.0)
    frames = np.linspace(0.0, 31.0, 12)
    plain = Scene(objects=[SceneObject("a", position=motion)]).bake(frames)["a"]
    assert np.allclose(plain["position"], motion.position(frames))
    bob = SceneObject("a", position=motion, tracks={"y": line(0.0, 0.1)})
    offset = Scene(objects=[bob]).bake(frames)["a"]
    assert np.allclose(
        offset["position"], motion.position(frames) + [[0, 0.1, 0]] * frames[:, None]
    )


def test_a_2d_path_lies_in_the_plane_z_0():
    motion = linear_motion(natural_cubic([[0, 0], [1, 2], [3, 1]]), 0.0, 10.0)
    baked = Scene(objects=[SceneObject("a", position=motion)]).bake([2.0, 5.0])["a"]
    assert np.allclose(baked["position"][:, :2], motion.position([2.0, 5.0]))
    assert np.array_equal(baked["position"][:, 2], [0.0, 0.0])


def test_extra_channels_are_kept_and_ignored_by_the_transform():
    obj = SceneObject("bird")
    scene = Scene(objects=[obj])
    before = scene.bake([1.0, 2.0])["bird"]["position"]
    scene.objects["bird"].tracks["wing_flap"] = line(0.0, 1.0)
    assert "wing_flap" in scene.objects["bird"].tracks
    assert np.array_equal(scene.bake([1.0, 2.0])["bird"]["position"], before)


# -- hierarchy ----------------------------------------------------------------------------------


@pytest.mark.parametrize("frame", [0.0, 2.5, 7.0, 10.0])
def test_a_two_level_arm_matches_hand_computed_matrices(frame):
    baked = arm_scene().bake([frame])
    r_shoulder = rz(math.radians(9.0 * frame))
    r_elbow = r_shoulder @ ry(math.radians(6.0 * frame))
    p_shoulder = np.array([0.0, 1.0, 0.0])
    p_elbow = p_shoulder + r_shoulder @ (2.0 * np.array([1.0, 0.0, 0.0]))
    p_hand = p_elbow + r_elbow @ (2.0 * np.array([0.5, 0.0, 0.25]))
    for name, position, matrix in [
        ("shoulder", p_shoulder, r_shoulder),
        ("elbow", p_elbow, r_elbow),
        ("hand", p_hand, r_elbow),
    ]:
        assert np.allclose(baked[name]["position"][0], position, atol=1e-12), name
        assert np.allclose(Quaternion(*baked[name]["orientation"][0]).to_matrix(), matrix), name
        assert np.allclose(baked[name]["scale"], 2.0)


def test_a_child_at_a_fixed_offset_turns_with_its_parent():
    parent = SceneObject("parent", orientation=spin((0, 0, 1), 90.0))
    child = SceneObject("child", parent="parent", tracks={"x": constant(3.0)})
    frames = np.linspace(0.0, 10.0, 11)
    baked = Scene(objects=[parent, child]).bake(frames)
    theta = np.radians(9.0 * frames)
    expected = 3.0 * np.stack([np.cos(theta), np.sin(theta), 0 * theta], axis=1)
    assert np.allclose(baked["child"]["position"], expected, atol=1e-12)
    assert np.allclose(baked["child"]["speed"][1:-1], 3.0 * math.radians(9.0), rtol=1e-6)
    # At the first and last key the parent starts or stops turning: the central difference of its
    # rotation gives the mean of the two sides.
    assert np.allclose(baked["child"]["speed"][[0, -1]], 1.5 * math.radians(9.0), rtol=1e-6)


def test_the_scale_channel_multiplies_the_constant_scale_and_scales_children():
    parent = SceneObject("parent", scale=2.0, tracks={"scale": line(1.0, 0.5)})
    child = SceneObject("child", parent="parent", tracks={"x": constant(1.0)})
    baked = Scene(objects=[parent, child]).bake([0.0, 2.0])
    assert np.allclose(baked["parent"]["scale"], [2.0, 4.0])
    assert np.allclose(baked["child"]["position"][:, 0], [2.0, 4.0])
    assert np.allclose(baked["child"]["speed"], [1.0, 1.0])  # d/df (2 (1 + f/2)) = 1


def test_the_bank_channel_adds_to_the_modes_bank():
    both = SceneObject(
        "a", orientation=FixedOrientation(bank=constant(10.0)), tracks={"bank": constant(20.0)}
    )
    one = SceneObject("b", orientation=FixedOrientation(bank=constant(30.0)))
    baked = Scene(objects=[both, one]).bake([1.0, 2.0])
    assert np.allclose(baked["a"]["orientation"], baked["b"]["orientation"], atol=1e-15)
    assert np.allclose(angular_distance(baked["a"]["orientation"], np.eye(4)[[0, 0]]), np.pi / 6)


def test_a_child_looking_at_a_point_looks_at_it_in_world_space():
    parent = SceneObject("parent", orientation=spin((1, 1, 0), 120.0), tracks={"x": constant(2.0)})
    child = SceneObject(
        "eye",
        parent="parent",
        tracks={"y": constant(1.0)},
        orientation=LookAtOrientation((5, 5, 5)),
    )
    baked = Scene(objects=[parent, child]).bake([0.0, 3.0, 8.0])["eye"]
    view = np.array([5.0, 5.0, 5.0]) - baked["position"]
    view /= np.linalg.norm(view, axis=1, keepdims=True)
    assert np.allclose(rotate_vectors(baked["orientation"], LOCAL_FORWARD), view, atol=1e-12)
    assert np.all(rotate_vectors(baked["orientation"], LOCAL_UP)[:, 1] > 0.0)


# -- camera and look-at by name -----------------------------------------------------------------


def test_a_camera_looking_at_a_moving_object_keeps_it_centred():
    motion = linear_motion(Helix(), 1.0, 48.0)
    ball = SceneObject("ball", position=motion, orientation=PathOrientation("rotation-minimizing"))
    camera = Camera(
        tracks={"z": constant(20.0), "y": constant(3.0)}, orientation=LookAtOrientation("ball")
    )
    scene = Scene(objects=[ball], camera=camera)
    frames = np.linspace(1.0, 48.0, 25)
    baked = scene.bake(frames)
    view = baked["ball"]["position"] - baked["camera"]["position"]
    view /= np.linalg.norm(view, axis=1, keepdims=True)
    forward = rotate_vectors(baked["camera"]["orientation"], LOCAL_FORWARD)
    assert np.allclose(forward, view, atol=1e-12)
    assert scene.camera is camera and camera.fov == 40.0


def test_two_objects_may_look_at_each_other():
    a = SceneObject("a", tracks={"x": constant(-1.0)}, orientation=LookAtOrientation("b"))
    b = SceneObject("b", tracks={"x": constant(1.0)}, orientation=LookAtOrientation("a"))
    baked = Scene(objects=[a, b]).bake([1.0])
    assert np.allclose(rotate_vectors(baked["a"]["orientation"], LOCAL_FORWARD), [[1, 0, 0]])
    assert np.allclose(rotate_vectors(baked["b"]["orientation"], LOCAL_FORWARD), [[-1, 0, 0]])


def test_camera_field_of_view_is_checked():
    assert Camera(fov=60).fov == 60.0
    for bad in (0.0, 180.0, -5.0, math.nan, "wide"):
        with pytest.raises(ValueError, match="fov"):
            Camera(fov=bad)


def test_camera_without_orientation_looks_down_minus_z():
    scene = Scene(camera=Camera())
    position, orientation = scene.evaluate(1.0)["camera"]
    assert np.array_equal(position, [0, 0, 0])
    assert np.allclose(orientation.rotate(LOCAL_FORWARD), [0, 0, -1])


# -- bake and evaluate --------------------------------------------------------------------------


def rich_scene() -> Scene:
    flight = linear_motion(
        catmull_rom([[0, 0, 0], [4, 1, 2], [6, 3, -2], [10, 2, 0], [12, 5, 4]]), 1.0, 40.0
    )
    plane = SceneObject(
        "plane",
        position=flight,
        orientation=PathOrientation("rotation-minimizing", bank=line(0.0, 1.5)),
    )
    wing = SceneObject(
        "wing", parent="plane", tracks={"x": constant(2.0), "y": PolynomialTrack(0.0, 0.0, 0.01)}
    )
    spinner = SceneObject(
        "spinner",
        tracks={"x": line(1.0, 0.2), "y": constant(2.0)},
        orientation=KeyedOrientation(
            [1.0, 15.0, 30.0, 45.0],
            [
                Quaternion.identity(),
                Quaternion(0.8, 0.2, 0.5, 0.1),
                Quaternion(0.1, 0.9, 0.2, 0.3),
                Quaternion(0.5, -0.5, 0.5, 0.5),
            ],
            "squad",
        ),
    )
    helix = SceneObject(
        "helix", position=linear_motion(Helix(), 1.0, 45.0), orientation=PathOrientation("frenet")
    )
    rider = SceneObject(
        "rider",
        parent="spinner",
        tracks={"z": line(1.0, 0.05)},
        orientation=LookAtOrientation("plane"),
    )
    camera = Camera(tracks={"z": constant(25.0)}, orientation=LookAtOrientation("wing"), fov=35.0)
    return Scene(objects=[plane, wing, spinner, helix, rider], camera=camera)


def test_bake_equals_evaluate_frame_by_frame():
    scene = rich_scene()
    frames = np.array([1.0, 4.5, 15.0, 22.25, 39.0, 44.0])
    baked = scene.bake(frames)
    assert set(baked) == {"plane", "wing", "spinner", "helix", "rider", "camera"}
    for i, frame in enumerate(frames):
        single = scene.evaluate(frame)
        assert set(single) == set(baked)
        for name, (position, orientation) in single.items():
            assert position.shape == (3,) and isinstance(orientation, Quaternion)
            assert np.allclose(position, baked[name]["position"][i], atol=1e-12), name
            assert np.allclose(orientation.as_array(), baked[name]["orientation"][i], atol=1e-12)


def _assert_same_poses(got, expected):
    assert got.keys() == expected.keys()
    for name, (position, orientation) in expected.items():
        np.testing.assert_array_equal(got[name][0], position, err_msg=name)
        assert got[name][1] == orientation, name


@pytest.mark.parametrize(
    ("edited", "positions", "orientations"),
    [
        # wing is plane's child; rider looks at plane, the camera at wing; a child's local
        # position does not depend on its parent, so only the edited object's path is evaluated
        ("plane", {"plane"}, {"plane", "wing", "rider", "camera"}),
        ("wing", {"wing"}, {"wing", "camera"}),
        ("spinner", {"spinner"}, {"spinner", "rider"}),
        ("helix", {"helix"}, {"helix"}),
        ("camera", {"camera"}, {"camera"}),
    ],
)
def test_world_state_after_an_edit_re_evaluates_only_the_edited_and_their_dependents(
    edited, positions, orientations, monkeypatch
):
    scene = rich_scene()
    before = scene.world_state(12.5)
    nodes = {**scene.objects, "camera": scene.camera}
    nodes[edited].tracks = {**nodes[edited].tracks, "y": line(3.0, -0.25)}
    placed, turned = set(), set()
    for name, obj in nodes.items():
        position, mode = obj._path_position, obj.orientation
        assert sum(o.orientation is mode for o in nodes.values()) == 1  # one mode per object
        monkeypatch.setattr(
            obj, "_path_position", lambda f, u=None, o=position, k=name: placed.add(k) or o(f, u)
        )
        monkeypatch.setattr(
            mode, "orientations", lambda f, c, o=mode.orientations, k=name: turned.add(k) or o(f, c)
        )
    after = scene.world_state(12.5, before, [edited])
    assert (placed, turned) == (positions, orientations)
    monkeypatch.undo()
    _assert_same_poses(after.poses(), scene.evaluate(12.5))
    assert after.frame == 12.5 and set(after.names) == set(nodes)


def test_world_state_evaluates_objects_new_since_the_previous_state_and_drops_removed_ones():
    scene = rich_scene()
    before = scene.world_state(3.0)
    scene.remove_object("helix")
    scene.add_object(SceneObject("ghost", parent="wing", tracks={"x": constant(1.0)}))
    _assert_same_poses(scene.world_state(3.0, before).poses(), scene.evaluate(3.0))


def test_world_states_of_many_frames_are_each_single_frame_state():
    scene = rich_scene()
    frames = [3.0, 1.0, 12.5, 40.25, -2.0]
    states = scene.world_states(frames)
    assert [s.frame for s in states] == frames
    for state, frame in zip(states, frames, strict=True):
        _assert_same_poses(state.poses(), scene.evaluate(frame))
        assert state.scale("wing") == scene.world_state(frame).scale("wing")
    # a block's row is a full state: an edit re-evaluates from it as from a single frame's
    nodes = {**scene.objects, "camera": scene.camera}
    nodes["plane"].tracks = {**nodes["plane"].tracks, "y": line(3.0, -0.25)}
    _assert_same_poses(scene.world_state(12.5, states[2], ["plane"]).poses(), scene.evaluate(12.5))


def test_the_states_of_a_scene_without_objects_have_no_poses():
    """An empty scene played (File → New, then Play) evaluates blocks of nothing."""
    for state in (*Scene().world_states([1.0, 2.0, 3.0]), Scene().world_state(1.0)):
        assert state.poses() == {}


def test_a_block_states_poses_are_the_callers_own():
    """A block's rows share one stacked table of poses: what one caller does to the positions
    it was given reaches no other state nor a later call."""
    scene = rich_scene()
    states = scene.world_states([1.0, 2.0, 3.0])
    expected = [state.poses() for state in states]
    for poses in expected[1].values():
        poses[0][:] = 99.0
    assert all(float(np.abs(p).max()) != 99.0 for p, _ in states[1].poses().values())
    for state, frame in zip(states, (1.0, 2.0, 3.0), strict=True):
        _assert_same_poses(state.poses(), scene.evaluate(frame))


def test_a_single_frame_joint_passes_equal_each_nodes_own_evaluation():
    """One frame's state takes the joint passes (all tracks, path parameters, orientations and
    banks together) as a block does; re-evaluating every node on its own gives the same bits."""
    scene = rich_scene()
    names = [*scene.objects, scene.camera.name]
    for frame in (1.0, 12.5, 40.25, -2.0):
        state = scene.world_state(frame)
        alone = scene.world_state(frame, state, names)  # each node again, by itself
        for name, (p, q) in state.poses().items():
            p2, q2 = alone.poses()[name]
            assert np.array_equal(p, p2) and q.as_array().tobytes() == q2.as_array().tobytes()
            assert state.scale(name) == alone.scale(name)


def test_world_states_in_steps_does_one_node_a_step_and_returns_the_states():
    scene = rich_scene()
    count, states = run_steps(scene.world_states_in_steps([2.0, 4.0]))
    # first the tracks the nodes read (together: one step per TRACKS_AT_ONCE) and the path
    # motions' parameters (together: one step), then every node
    assert count == 2 + len(scene._graph()[0])
    for state, frame in zip(states, (2.0, 4.0), strict=True):
        _assert_same_poses(state.poses(), scene.evaluate(frame))


def test_world_state_refuses_a_previous_state_of_another_frame():
    scene = rich_scene()
    with pytest.raises(ValueError, match="previous: a state of frame 2, not of frame 3"):
        scene.world_state(3.0, scene.world_state(2.0), ["plane"])


def test_bake_of_a_scalar_frame_and_the_default_frames():
    scene = rich_scene()
    scene.frame_range = (1.0, 5.0)
    assert np.array_equal(scene.default_frames(), [1, 2, 3, 4, 5])
    everything = scene.bake()
    assert everything["plane"]["position"].shape == (5, 3)
    one = scene.bake(3.0)
    assert one["plane"]["position"].shape == (3,) and one["plane"]["orientation"].shape == (4,)
    assert np.allclose(one["plane"]["position"], everything["plane"]["position"][2])
    with pytest.raises(ValueError, match="frame"):
        scene.evaluate([1.0, 2.0])


def test_speed_of_a_path_motion_is_its_analytic_speed():
    motion = linear_motion(catmull_rom([[0, 0, 0], [2, 1, 0], [4, 0, 1], [6, 2, 2]]), 10.0, 30.0)
    frames = np.array([5.0, 10.0, 11.0, 20.0, 29.5, 30.0, 40.0])
    baked = Scene(objects=[SceneObject("a", position=motion)]).bake(frames)["a"]
    assert np.array_equal(baked["speed"], motion.speed(frames))  # 0 at and outside the ends


def test_the_lecture_problem_baked_at_rest_fastest_stopped():
    motion = PathMotion(
        linear([[-5, 0, 0], [5, 0, 0]]), EaseTiming.from_speed_constraints(22, 34, 67)
    )
    scene = Scene(frame_range=(15, 75), objects=[SceneObject("a", position=motion)])
    baked = scene.bake()["a"]
    frames = scene.default_frames()
    assert np.allclose(baked["position"][frames == 22], [[-5, 0, 0]])
    assert np.allclose(baked["position"][frames == 67], [[5, 0, 0]])
    assert baked["speed"][frames == 22] == 0.0 and baked["speed"][frames == 67] == 0.0
    assert frames[np.argmax(baked["speed"])] == 34.0


def test_speed_from_tracks_is_the_norm_of_their_derivatives():
    obj = SceneObject("a", tracks={"x": PolynomialTrack(0, 1, 0.5), "z": line(0, -2)})
    frames = np.array([0.0, 1.0, 4.0])
    baked = Scene(objects=[obj]).bake(frames)["a"]
    assert np.allclose(baked["speed"], np.hypot(1 + frames, 2.0))


@settings(deadline=None, max_examples=20)
@given(st.floats(2.0, 38.0))
def test_world_speed_of_children_matches_finite_differences(frame):
    scene = rich_scene()
    scene.objects["plane"].scale = 1.5
    scene.objects["plane"].tracks["scale"] = line(1.0, 0.01)
    h = 1e-4
    baked = scene.bake(np.array([frame - h, frame, frame + h]))
    for name in ("wing", "plane"):
        p = baked[name]["position"]
        numeric = np.linalg.norm(p[2] - p[0]) / (2 * h)
        assert baked[name]["speed"][1] == pytest.approx(numeric, rel=1e-5, abs=1e-7), name


def test_world_speed_of_a_child_on_an_accelerating_parent_path():
    parent = SceneObject(
        "parent", position=linear_motion(Helix(), 0.0, 30.0), orientation=PathOrientation("frenet")
    )
    child = SceneObject("child", parent="parent", tracks={"y": constant(0.5), "x": line(0.0, 0.02)})
    scene = Scene(objects=[parent, child])
    frames = np.array([3.0, 11.0, 17.5, 26.0])
    h = 1e-4
    speed = scene.bake(frames)["child"]["speed"]
    ahead = scene.bake(frames + h)["child"]["position"]
    behind = scene.bake(frames - h)["child"]["position"]
    assert np.allclose(speed, np.linalg.norm(ahead - behind, axis=1) / (2 * h), rtol=1e-6)
    assert ANGULAR_STEP > 0.0


# -- validation ---------------------------------------------------------------------------------


def test_names_must_be_unique_and_non_empty():
    with pytest.raises(ValueError, match="'a' is already taken"):
        Scene(objects=[SceneObject("a"), SceneObject("a")])
    with pytest.raises(ValueError, match="name"):
        SceneObject("")
    with pytest.raises(ValueError, match="camera"):
        Scene(objects=[SceneObject("camera")], camera=Camera())
    scene = Scene(camera=Camera("cam"))
    with pytest.raises(ValueError, match="'cam'"):
        scene.add_object(SceneObject("cam"))
    assert "cam" not in scene.objects


def test_parents_and_targets_must_exist():
    scene = Scene(objects=[SceneObject("root")])
    with pytest.raises(ValueError, match="parent 'ghost'"):
        scene.add_object(SceneObject("child", parent="ghost"))
    with pytest.raises(ValueError, match="target 'ghost'"):
        scene.add_object(SceneObject("eye", orientation=LookAtOrientation("ghost")))
    with pytest.raises(ValueError, match="itself"):
        scene.add_object(SceneObject("eye", orientation=LookAtOrientation("eye")))
    with pytest.raises(ValueError, match="own parent"):
        SceneObject("loop", parent="loop")
    assert list(scene.objects) == ["root"]
    scene.add_object(SceneObject("child", parent="root"))
    assert list(scene.objects) == ["root", "child"]


def test_a_parent_cycle_is_refused_naming_its_objects():
    scene = Scene(
        objects=[SceneObject("a"), SceneObject("b", parent="a"), SceneObject("c", parent="b")]
    )
    scene.objects["a"].parent = "c"
    with pytest.raises(ValueError, match="cycle") as caught:
        scene.validate()
    for name in ("'a'", "'b'", "'c'"):
        assert name in str(caught.value)
    assert "'a' is a child of 'c'" in str(caught.value)
    with pytest.raises(ValueError, match="cycle"):
        scene.bake([1.0])


def test_looking_at_ones_own_descendant_is_a_cycle():
    a = SceneObject("a", orientation=LookAtOrientation("b"))
    b = SceneObject("b", parent="a", tracks={"x": constant(1.0)})
    with pytest.raises(ValueError, match="cycle") as caught:
        Scene(objects=[a, b])
    assert "'a' looks at 'b'" in str(caught.value) and "'b' is a child of 'a'" in str(caught.value)


def test_objects_may_be_given_in_any_order_to_the_constructor():
    scene = Scene(objects=[SceneObject("hand", parent="arm"), SceneObject("arm")])
    assert list(scene.objects) == ["hand", "arm"]
    assert set(scene.bake([1.0])) == {"hand", "arm"}


def test_removing_an_object_that_others_depend_on_is_refused():
    scene = arm_scene()
    scene.add_object(SceneObject("eye", orientation=LookAtOrientation("hand")))
    with pytest.raises(ValueError, match="'elbow'"):
        scene.remove_object("shoulder")
    with pytest.raises(ValueError, match="'eye'"):
        scene.remove_object("hand")
    with pytest.raises(ValueError, match="no object"):
        scene.remove_object("knee")
    scene.remove_object("eye")
    assert scene.remove_object("hand").name == "hand"
    assert list(scene.objects) == ["shoulder", "elbow"]


def test_objects_mapping_is_read_only():
    scene = arm_scene()
    with pytest.raises(TypeError):
        scene.objects["x"] = SceneObject("x")  # type: ignore[index]


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: SceneObject("a", position=(1, 2, 3)), "position"),
        (lambda: SceneObject("a", orientation=Quaternion.identity()), "orientation"),
        (lambda: SceneObject("a", tracks={"x": 3.0}), r"tracks\['x'\]"),
        (lambda: SceneObject("a", scale=0.0), "scale"),
        (lambda: Scene(fps=0), "fps"),
        (lambda: Scene(frame_range=(10, 1)), "frame_range"),
        (lambda: Scene(objects=[3]), "objects"),
        (lambda: Scene(camera=SceneObject("c")), "camera"),
    ],
)
def test_bad_arguments_are_refused_by_name(make, message):
    with pytest.raises(ValueError, match=message):
        make()


# -- files --------------------------------------------------------------------------------------


def test_load_and_save_delegate_to_scene_io(monkeypatch, tmp_path):
    calls = []
    fake = types.ModuleType("core.scene_io")
    fake.load_scene = lambda path: calls.append(("load", path)) or arm_scene()
    fake.save_scene = lambda scene, path: calls.append(("save", scene, path))
    monkeypatch.setitem(sys.modules, "core.scene_io", fake)
    path = tmp_path / "arm.json"
    scene = Scene.load(path)
    assert list(scene.objects) == ["shoulder", "elbow", "hand"]
    scene.save(path)
    assert calls == [("load", path), ("save", scene, path)]


def test_a_vertical_track_at_a_key_bakes_a_finite_rate_the_chord_over_the_next_frame():
    # circ-in ends vertical at frame 10 and circ-out starts vertical there: an instant jump.
    x = Track.from_keys([0, 10, 20], [0, 5, 0], interpolation=["circ-in", "circ-out", "circ-in"])
    assert np.isinf(x.evaluate(10.0, 1))
    scene = Scene(fps=24.0, frame_range=(0, 20), objects=[SceneObject("ball", tracks={"x": x})])
    frames = np.arange(0.0, 21.0)
    speed = scene.bake(frames)["ball"]["speed"]
    assert np.all(np.isfinite(speed))
    assert speed[10] == pytest.approx(abs(x.evaluate(11.0) - x.evaluate(10.0)))
    last = Track.from_keys([0, 10], [0, 5], interpolation="circ-in")  # vertical at its last key
    steep = Scene(fps=24.0, frame_range=(0, 10), objects=[SceneObject("b", tracks={"y": last})])
    end = steep.bake(np.array([10.0]))["b"]["speed"][0]
    assert end == pytest.approx(abs(last.evaluate(10.0) - last.evaluate(9.0)))
    assert speed[5] == pytest.approx(abs(x.evaluate(5.0, 1)))  # elsewhere: the derivative


def test_poses_are_the_baked_transforms_as_independent_arrays_and_quaternions():
    scene = rich_scene()
    baked = scene.bake([12.5])
    poses = scene.world_state(12.5).poses()
    assert poses.keys() == baked.keys()
    for name, (position, orientation) in poses.items():
        np.testing.assert_array_equal(position, baked[name]["position"][0], err_msg=name)
        expected = Quaternion(*baked[name]["orientation"][0])
        assert orientation == expected and type(orientation) is Quaternion, name
    first, second = list(poses)[:2]
    poses[first][0][:] = 1e9  # a caller's scribble stays its own
    assert not np.shares_memory(poses[first][0], poses[second][0])
    np.testing.assert_array_equal(
        scene.world_state(12.5).poses()[first][0], baked[first]["position"][0]
    )
