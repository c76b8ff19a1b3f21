"""Auto-key and unkeyed values: what a move or a turn changes (``app.pose_edit``, the Document).

Oracles: the world pose before plus the move (a rigid move of a child of a turned, scaled
parent included), scipy's Rotation composed after the world orientation for a turn, the path's
own evaluation shifted by the move, and the saved file of before for a scene with unkeyed values.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from app.document import Document
from app.pose_edit import PoseEdit, key_position, keyed_with, translated_path
from core.orientation import FixedOrientation, KeyedOrientation, LookAtOrientation
from core.paths import make_path
from core.quaternion import Quaternion
from core.scene import Scene, SceneObject
from core.scene_io import scene_to_dict
from core.timing import EaseTiming, PathMotion
from core.track import Track
from core.transform import Transform


def _scipy(q: Quaternion) -> Rotation:
    """The rotation q.rotate applies, as scipy's (checked against a vector, not assumed)."""
    basis = np.eye(3)
    turned = np.array([q.rotate(v) for v in basis])
    rotation, _ = Rotation.align_vectors(turned, basis)
    return rotation


def _document(*objects: SceneObject) -> Document:
    return Document(Scene(frame_range=(1.0, 24.0), objects=objects))


def _move(document: Document, name: str, *steps) -> bool:
    edit = PoseEdit(document, name, f"Move {name!r}")
    for step in steps:
        edit.move(np.asarray(step, dtype=float))
    return edit.commit()


def test_with_auto_key_a_drag_keys_the_axes_it_moved_at_the_current_frame_in_one_step():
    document = _document(SceneObject("ball"))
    document.set_auto_key(True)
    document.set_current_frame(12.0)
    assert _move(document, "ball", (0, 0.5, 0), (0, 1.5, 0), (0, 2.0, 0))
    track = document.scene.objects["ball"].tracks["y"]
    assert track.frames.tolist() == [12.0] and track.values.tolist() == [2.0]
    assert set(document.scene.objects["ball"].tracks) == {"y"}
    assert document.undo_stack.count() == 1
    assert document.undo_stack.text(0) == "Move 'ball'"
    document.undo()
    assert document.scene.objects["ball"].tracks == {}


def test_with_auto_key_off_an_animated_axis_gets_an_unkeyed_value_until_keyed_or_reverted():
    y = Track.from_keys([1.0, 24.0], [0.0, 0.0])
    document = _document(SceneObject("ball", tracks={"y": y}))
    before = scene_to_dict(document.scene)
    document.set_current_frame(12.0)
    assert not _move(document, "ball", (0, 3.0, 0))  # no undo step: the scene did not change
    assert document.undo_stack.count() == 0
    assert document.pending == {("ball", "y"): 3.0}
    np.testing.assert_allclose(document.world_poses()["ball"][0], [0, 3, 0])
    np.testing.assert_allclose(document.world_poses(11.0)["ball"][0], [0, 0, 0])
    assert scene_to_dict(document.scene) == before  # the file would not hold it
    document.set_current_frame(13.0)  # a frame change shows the keys again
    assert document.pending == {}
    np.testing.assert_allclose(document.world_poses()["ball"][0], [0, 0, 0])
    _move(document, "ball", (0, -1.0, 0))
    document.insert_key("ball", "y", 13.0)  # I: keys the value as it shows
    assert document.pending == {}
    assert document.scene.objects["ball"].tracks["y"].evaluate(13.0) == pytest.approx(-1.0)
    _move(document, "ball", (0, 5.0, 0))
    document.revert_pending()
    assert document.pending == {}
    assert document.scene.objects["ball"].tracks["y"].evaluate(13.0) == pytest.approx(-1.0)


def test_an_unkeyed_value_is_refused_for_a_channel_without_keys():
    document = _document(SceneObject("ball"))
    with pytest.raises(ValueError, match=r"channel: ball\.y has no keys to differ from"):
        document.set_pending({("ball", "y"): 1.0})


def test_a_drag_on_an_unanimated_object_moves_its_rest_place_and_a_child_follows_rigidly():
    parent = SceneObject(
        "arm", orientation=FixedOrientation(Quaternion.from_axis_angle([0, 0, 1], 0.7)), scale=2.0
    )
    child = SceneObject("hand", parent="arm", tracks={"x": Track.from_keys([1.0], [1.5])})
    document = _document(parent, child, SceneObject("box"))
    for name in ("box", "hand"):
        before = np.array(document.world_poses()[name][0])
        document.set_auto_key(name == "hand")
        assert _move(document, name, (0.25, -1.0, 3.0))
        np.testing.assert_allclose(
            document.world_poses()[name][0], before + np.array([0.25, -1.0, 3.0]), atol=1e-12
        )
    box = document.scene.objects["box"]
    assert box.tracks == {} and box.parent_offset.position.tolist() == [0.25, -1.0, 3.0]


def test_a_drag_on_an_object_on_a_path_translates_the_path():
    path = make_path("catmull-rom", [[0, 0, 0], [4, 1, 0], [8, 0, 2]])
    obj = SceneObject("glider", position=PathMotion(path, EaseTiming("linear", 1.0, 24.0)))
    document = _document(obj)
    document.set_auto_key(True)  # a path is not keyed: it moves
    assert _move(document, "glider", (1.0, 2.0, -0.5))
    moved = document.scene.objects["glider"]
    u = np.linspace(0.0, float(path.domain[1]), 17)
    np.testing.assert_allclose(
        moved.position.path.evaluate(u), path.evaluate(u) + np.array([1, 2, -0.5])
    )
    assert moved.tracks == {}
    shifted, _ = translated_path(make_path("bezier", [[0, 0], [1, 1], [2, 0]]), [1.0, 1.0])
    np.testing.assert_allclose(shifted.control_points, [[1, 1], [2, 2], [3, 1]])


def test_a_turn_of_a_fixed_orientation_changes_it_so_the_world_turns_after_its_pose():
    parent = SceneObject(
        "arm", orientation=FixedOrientation(Quaternion.from_axis_angle([1, 0, 0], 0.4))
    )
    child = SceneObject(
        "hand",
        parent="arm",
        orientation=FixedOrientation(Quaternion.from_axis_angle([0, 1, 0], 1.0)),
    )
    document = _document(parent, child)
    world_before = document.world_poses()["hand"][1]
    edit = PoseEdit(document, "hand", "Rotate 'hand'")
    edit.turn([0, 0, 1], 0.3)
    edit.turn([0, 0, 1], 0.9)
    assert edit.commit() and document.undo_stack.count() == 1
    assert isinstance(document.scene.objects["hand"].orientation, FixedOrientation)
    expected = Rotation.from_rotvec([0, 0, 0.9]) * _scipy(world_before)
    got = _scipy(document.world_poses()["hand"][1])
    assert (got.inv() * expected).magnitude() < 1e-9


def test_a_turn_of_a_keyed_orientation_keys_it_with_auto_key_or_stays_unkeyed():
    keys = KeyedOrientation([1.0, 24.0], [[1, 0, 0, 0], [1, 0, 0, 0]])
    document = _document(SceneObject("top", orientation=keys))
    document.set_current_frame(10.0)
    edit = PoseEdit(document, "top", "Rotate 'top'")
    edit.turn([0, 1, 0], 0.5)
    assert not edit.commit()
    assert set(document.pending_orientations) == {"top"}
    turned = _scipy(document.world_poses()["top"][1])
    assert (turned.inv() * Rotation.from_rotvec([0, 0.5, 0])).magnitude() < 1e-9
    document.key_pending()
    mode = document.scene.objects["top"].orientation
    assert mode.frames.tolist() == [1.0, 10.0, 24.0] and document.pending_orientations == {}
    document.set_auto_key(True)
    edit = PoseEdit(document, "top", "Rotate 'top'")
    edit.turn([0, 1, 0], -0.5)
    assert edit.commit()
    mode = document.scene.objects["top"].orientation
    assert mode.frames.tolist() == [1.0, 10.0, 24.0]  # the key at 10 replaced
    np.testing.assert_allclose(np.abs(mode.quaternions[1]), [1, 0, 0, 0], atol=1e-12)
    with pytest.raises(ValueError, match="expected keyed orientation"):
        keyed_with(FixedOrientation(), 1.0, Quaternion.identity())


def test_a_turn_is_refused_where_the_orientation_mode_sets_it():
    document = _document(SceneObject("eye", orientation=LookAtOrientation([0, 0, 5])))
    edit = PoseEdit(document, "eye", "Rotate 'eye'")
    assert not edit.can_turn
    with pytest.raises(ValueError, match="'eye' has a look-at orientation, set by its mode"):
        edit.turn([0, 1, 0], 0.5)
    edit.cancel()
    assert document.undo_stack.count() == 0


def test_cancel_puts_back_the_model_and_the_unkeyed_values():
    y = Track.from_keys([1.0, 24.0], [0.0, 4.0])
    document = _document(SceneObject("ball", tracks={"y": y}))
    document.set_pending({("ball", "y"): 1.0})
    edit = PoseEdit(document, "ball", "Move 'ball'")
    edit.move([2.0, 3.0, 0.0])  # x moves the rest place, y the unkeyed value
    assert document.pending == {("ball", "y"): 4.0}
    assert document.scene.objects["ball"].parent_offset.position.tolist() == [2.0, 0.0, 0.0]
    edit.cancel()
    assert document.pending == {("ball", "y"): 1.0}
    assert document.scene.objects["ball"].parent_offset == Transform()
    assert document.undo_stack.count() == 0


def test_insert_position_key_keys_x_y_z_as_they_show_in_one_step():
    y = Track.from_keys([1.0, 24.0], [0.0, 4.0])
    document = _document(SceneObject("ball", tracks={"y": y}))
    document.set_current_frame(5.0)
    document.set_pending({("ball", "y"): 9.0})
    assert key_position(document, "ball")
    ball = document.scene.objects["ball"]
    assert {c: float(t.evaluate(5.0)) for c, t in ball.tracks.items()} == {
        "x": 0.0,
        "y": 9.0,
        "z": 0.0,
    }
    assert document.undo_stack.count() == 1 and document.undo_stack.text(0) == "Insert 3 keys"


def test_a_typed_channel_value_keys_or_stays_unkeyed_by_auto_key():
    y = Track.from_keys([1.0, 24.0], [0.0, 4.0])
    document = _document(SceneObject("ball", tracks={"y": y}))
    document.set_channel_value("ball", "y", 7.0)
    assert document.pending == {("ball", "y"): 7.0}
    document.set_channel_value("ball", "wing", 2.0)  # no keys: a one-key track
    assert document.scene.objects["ball"].tracks["wing"].values.tolist() == [2.0]
    np.testing.assert_allclose(document.world_poses()["ball"][0], [0.0, 7.0, 0.0])
    document.set_auto_key(True)
    document.set_channel_value("ball", "y", 5.0)
    assert document.pending == {}
    assert float(document.scene.objects["ball"].tracks["y"].evaluate(1.0)) == 5.0
    with pytest.raises(ValueError, match="value: expected a finite number"):
        document.set_channel_value("ball", "y", float("nan"))


def test_insert_position_key_on_a_path_keys_the_offsets_it_has_as_offsets():
    path = make_path("linear", [[0, 0, 0], [10, 0, 0]])
    bob = Track.from_keys([1.0, 24.0], [0.0, 1.0])
    obj = SceneObject(
        "glider", position=PathMotion(path, EaseTiming("linear", 1.0, 24.0)), tracks={"y": bob}
    )
    document = _document(obj)
    document.set_current_frame(12.0)
    before = np.array(document.world_poses()["glider"][0])
    assert key_position(document, "glider")
    glider = document.scene.objects["glider"]
    assert set(glider.tracks) == {"y"} and 12.0 in glider.tracks["y"].frames
    np.testing.assert_allclose(document.world_poses()["glider"][0], before, atol=1e-12)


def test_showing_unkeyed_puts_the_values_in_the_scene_only_while_inside():
    from core.scene import Camera

    scale = Track.from_keys([1.0, 24.0], [1.0, 3.0])
    fov = Track.from_keys([1.0, 24.0], [40.0, 40.0])
    camera = Camera("cam", tracks={"fov": fov})
    document = Document(
        Scene(frame_range=(1.0, 24.0), objects=[SceneObject("ball", tracks={"scale": scale})],
              camera=camera)
    )  # fmt: skip
    document.set_current_frame(12.5)
    saved = scene_to_dict(document.scene)
    with document.showing_unkeyed():  # nothing pending: the scene as it is
        assert float(document.scene_object("ball").local_scale(12.5)) == pytest.approx(2.0)
    document.set_pending({("ball", "scale"): 5.0, ("cam", "fov"): 20.0})
    assert document.channel_value("ball", "scale") == 5.0
    with document.showing_unkeyed():
        assert float(document.scene_object("ball").local_scale(12.5)) == 5.0
        assert document.scene.camera.fov_at(12.5) == 20.0
        with document.showing_unkeyed():  # re-entrant
            assert document.scene.camera.fov_at(12.5) == 20.0
        assert float(document.scene_object("ball").local_scale(12.5)) == 5.0
    assert scene_to_dict(document.scene) == saved
    with pytest.raises(RuntimeError), document.showing_unkeyed():
        raise RuntimeError("a paint that failed")
    assert scene_to_dict(document.scene) == saved  # put back all the same
    assert document.scene.camera.fov_at(12.5) == 40.0


def test_a_channel_value_is_the_unkeyed_then_the_keyed_then_the_rest_value():
    from core.scene import Camera

    y = Track.from_keys([1.0, 24.0], [0.0, 23.0], interpolation="linear")
    document = Document(
        Scene(frame_range=(1.0, 24.0), objects=[SceneObject("ball", tracks={"y": y},
              expressions={"glow": "frame * 2"})], camera=Camera("cam", fov=35.0))
    )  # fmt: skip
    document.set_current_frame(5.0)
    assert document.channel_value("ball", "y") == pytest.approx(4.0)
    document.set_pending({("ball", "y"): -1.0})
    assert document.channel_value("ball", "y") == -1.0
    rest = [document.channel_value(*key) for key in (("ball", "scale"), ("ball", "bank"))]
    assert rest == [1.0, 0.0]
    assert document.channel_value("cam", "fov") == 35.0
    with pytest.raises(ValueError, match=r"channel: ball\.glow is an expression"):
        document.channel_value("ball", "glow")
    with pytest.raises(ValueError, match="obj: no object named 'nobody'"):
        document.channel_value("nobody", "x")
