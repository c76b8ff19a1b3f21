"""The Document's motion operations: draw, convert and remove a path, set the orientation, add a
bank track; each one undo step that undoes exactly."""

from __future__ import annotations

import numpy as np
import pytest

from app.document import Document
from core.orientation import LookAtOrientation, PathOrientation
from core.paths import SplinePath
from core.scene import Scene, SceneObject
from core.scene_io import scene_to_dict
from core.timing import EaseTiming, PathMotion
from core.track import Track


@pytest.fixture
def doc(qtbot):
    scene = Scene(frame_range=(1.0, 49.0))
    scene.add_object(SceneObject("ball"))
    scene.add_object(SceneObject("target"))
    document = Document(scene)
    yield document
    document.deleteLater()


def _one_step_that_undoes(doc: Document, act) -> None:
    before = scene_to_dict(doc.scene)
    count = doc.undo_stack.count()
    act()
    assert doc.undo_stack.count() == count + 1
    after = scene_to_dict(doc.scene)
    assert after != before
    doc.undo()
    assert scene_to_dict(doc.scene) == before
    doc.redo()
    assert scene_to_dict(doc.scene) == after


def test_a_drawn_path_moves_an_object_with_a_sine_ease_over_the_scene(doc):
    _one_step_that_undoes(doc, lambda: doc.draw_path("ball", "linear", [(-5, 0, 0), (5, 0, 0)]))
    motion = doc.path_motion("ball")
    assert isinstance(motion.path, SplinePath) and motion.path.kind == "linear"
    assert motion.timing == EaseTiming("sine", 1.0, 49.0)
    ball = doc.scene_object("ball")
    np.testing.assert_allclose(
        ball.local_position([1.0, 25.0, 49.0]), [(-5, 0, 0), (0, 0, 0), (5, 0, 0)], atol=1e-9
    )
    assert doc.undo_stack.text(doc.undo_stack.index() - 1) == "Draw path"


def test_drawing_again_replaces_the_path_and_keeps_the_timing(doc):
    doc.draw_path("ball", "linear", [(-5, 0, 0), (5, 0, 0)])
    doc.set_timing("ball", EaseTiming("linear", 10.0, 20.0))
    doc.draw_path("ball", "catmull-rom", [(0, 0, 0), (1, 0, 1), (2, 0, 0)])
    motion = doc.path_motion("ball")
    assert motion.path.kind == "catmull-rom"
    assert motion.timing == EaseTiming("linear", 10.0, 20.0)


def test_a_conversion_keeps_the_points_and_the_same_kind_is_no_step(doc):
    doc.draw_path("ball", "natural", [(0, 0, 0), (1, 0, 2), (3, 0, 1)])
    _one_step_that_undoes(doc, lambda: doc.set_path_kind("ball", "bezier-chain"))
    path = doc.path_motion("ball").path
    np.testing.assert_allclose(path.points[::3], [(0, 0, 0), (1, 0, 2), (3, 0, 1)])
    count = doc.undo_stack.count()
    doc.set_path_kind("ball", "bezier-chain")
    assert doc.undo_stack.count() == count
    with pytest.raises(ValueError, match="kind: expected one of"):
        doc.set_path_kind("ball", "spiral")
    assert doc.undo_stack.count() == count


def test_removing_a_path_keys_where_the_object_stands_at_the_current_frame(doc):
    doc.draw_path("ball", "linear", [(-5, 1, 0), (5, 1, 0)])
    doc.set_current_frame(25.0)
    _one_step_that_undoes(doc, lambda: doc.remove_path("ball"))
    ball = doc.scene_object("ball")
    assert ball.position is None
    np.testing.assert_allclose(ball.local_position(25.0), (0, 1, 0), atol=1e-9)
    assert all(len(ball.tracks[c]) == 1 for c in "xyz")
    with pytest.raises(ValueError, match="obj: object 'ball' has no path"):
        doc.remove_path("ball")


def test_removing_a_path_shifts_the_offset_tracks_so_the_motion_is_kept_there(doc):
    doc.draw_path("ball", "linear", [(-5, 0, 0), (5, 0, 0)])
    bob = Track.from_keys([1.0, 25.0, 49.0], [0.0, 2.0, 0.0])
    doc.apply_edit("Bob", "ball", lambda o: o.set_track("y", bob))
    doc.set_current_frame(13.0)
    was = doc.scene_object("ball").local_position(np.array([1.0, 13.0, 25.0]))
    doc.remove_path("ball")
    now = doc.scene_object("ball").local_position(np.array([1.0, 13.0, 25.0]))
    np.testing.assert_allclose(now[1], was[1], atol=1e-9)  # frame 13 stays put
    np.testing.assert_allclose(now[:, 1], was[:, 1], atol=1e-9)  # the bob is unchanged in y


def test_orientation_modes_and_a_bank_track_are_one_step_each(doc):
    doc.draw_path("ball", "natural", [(0, 0, 0), (1, 0, 2), (3, 0, 1)])
    _one_step_that_undoes(doc, lambda: doc.set_orientation("ball", PathOrientation("frenet")))
    _one_step_that_undoes(doc, lambda: doc.set_orientation("ball", LookAtOrientation("target")))
    assert doc.scene_object("ball").look_at_target == "target"
    doc.set_current_frame(7.0)
    _one_step_that_undoes(doc, lambda: doc.add_bank_track("ball"))
    bank = doc.scene_object("ball").tracks["bank"]
    assert bank.frames.tolist() == [7.0] and bank.values.tolist() == [0.0]
    with pytest.raises(ValueError, match="has a bank channel already"):
        doc.add_bank_track("ball")
    with pytest.raises(ValueError, match="mode: expected an orientation mode"):
        doc.set_orientation("ball", "frenet")


def test_drawing_refuses_bad_points_without_a_step(doc):
    count = doc.undo_stack.count()
    with pytest.raises(ValueError, match="points: expected at least 2 points"):
        doc.draw_path("ball", "linear", [(0, 0, 0)])
    with pytest.raises(ValueError, match="no object named"):
        doc.draw_path("nobody", "linear", [(0, 0, 0), (1, 0, 0)])
    assert doc.undo_stack.count() == count
    assert not isinstance(doc.scene_object("ball").position, PathMotion)


def test_removing_the_path_of_an_object_turned_by_it_keeps_its_facing(doc):
    doc.draw_path("ball", "natural", [(0, 0, 0), (4, 1, 2), (8, 0, 0)])
    bank = Track.from_keys([1.0, 49.0], [0.0, 40.0])
    doc.set_orientation("ball", PathOrientation("rotation-minimizing", bank=bank))
    doc.set_current_frame(20.0)
    before = doc.scene.evaluate(20.0)["ball"]
    doc.remove_path("ball")
    after = doc.scene.evaluate(20.0)["ball"]
    np.testing.assert_allclose(after[0], before[0], atol=1e-9)
    assert abs(after[1].dot(before[1])) == pytest.approx(1.0, abs=1e-12)
    mode = doc.scene_object("ball").orientation
    assert mode.mode == "fixed" and mode.bank is not None
    doc.scene.evaluate(30.0)  # the scene still plays


def test_an_orientation_the_scene_cannot_turn_is_refused(doc):
    count = doc.undo_stack.count()
    with pytest.raises(ValueError, match="mode: a frenet orientation needs a path"):
        doc.set_orientation("ball", PathOrientation("frenet"))
    with pytest.raises(ValueError, match="nobody"):
        doc.set_orientation("ball", LookAtOrientation("nobody"))
    assert doc.undo_stack.count() == count
    assert doc.scene_object("ball").orientation.mode == "fixed"
