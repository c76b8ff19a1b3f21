"""The Document's channel operations (issue 10 §1, issue 11 §2): expression channels set, added
and baked to keys, channels deleted and renamed — each one undo step with an edit record, each
refusal a ValueError naming the reason with nothing changed."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.changes import DocumentChange
from app.document import Document
from core.expressions import ExpressionError
from core.scene import Camera, Scene, SceneObject
from core.scene_io import scene_to_dict
from core.track import Track


def build_scene() -> Scene:
    """A ball keyed on y, a drone whose x is an expression of the ball, and a camera."""
    scene = Scene(frame_range=(1.0, 48.0))
    scene.add_object(
        SceneObject(
            "ball",
            tracks={
                "y": Track.from_keys([1.0, 12.0, 24.0], [0.0, 5.0, 0.0]),
                "wobble": Track.from_keys([1.0, 10.0], [0.0, 1.0]),
            },
        )
    )
    scene.add_object(SceneObject("drone", expressions={"x": "2 * ball.y + 1"}))
    scene.camera = Camera("cam", fov=35.0)
    return scene


@pytest.fixture
def doc(qtbot):
    document = Document(build_scene())
    yield document
    document.deleteLater()


def state(document: Document) -> dict:
    return scene_to_dict(document.scene)


def last_text(document: Document) -> str:
    stack = document.undo_stack
    return stack.text(stack.index() - 1)


def changes_of(document: Document) -> list[DocumentChange]:
    seen: list[DocumentChange] = []
    document.changed.connect(seen.append)
    return seen


def check_one_undo_step(document: Document, before: dict, count: int) -> None:
    """The edit was one step: undo gives the before-state exactly, redo the after-state."""
    after = state(document)
    assert document.undo_stack.count() == count + 1
    document.undo()
    assert state(document) == before
    document.redo()
    assert state(document) == after


def test_set_expression_is_one_undo_step_with_a_channels_record(doc):
    before, seen = state(doc), changes_of(doc)
    assert doc.set_expression("drone", "x", "ball.y - 3")
    assert doc.scene.objects["drone"].expressions["x"].text == "ball.y - 3"
    assert last_text(doc) == "Set expression of drone.x"
    assert "channels" in seen[-1].parts("drone")
    frames = np.array([1.0, 12.0, 20.0])
    ball_y = doc.scene.objects["ball"].tracks["y"].evaluate(frames)
    np.testing.assert_allclose(doc.scene.channels(frames)["drone"]["x"], ball_y - 3.0)
    check_one_undo_step(doc, before, 0)
    assert not doc.set_expression("drone", "x", "ball.y - 3")  # the same text: no step
    assert doc.undo_stack.count() == 1


@pytest.mark.parametrize(
    ("text", "column", "reason"),
    [
        ("ball.y *", 9, "ends too early"),
        ("__import__('os')", 1, "__import__"),
        ("ball.y.real", 1, ""),
        ("9**9**9**9", None, "exponent"),
    ],
)
def test_an_expression_that_does_not_parse_is_refused_with_its_column(doc, text, column, reason):
    before = state(doc)
    with pytest.raises(ExpressionError) as caught:
        doc.set_expression("drone", "x", text)
    assert reason in caught.value.reason
    if column is not None:
        assert caught.value.column == column
    assert state(doc) == before and doc.undo_stack.count() == 0


def test_an_expression_reading_what_is_not_there_or_a_cycle_is_refused(doc):
    before = state(doc)
    with pytest.raises(ValueError, match="'ball' has no channel 'nope'"):
        doc.set_expression("drone", "x", "ball.nope")
    doc.add_expression_channel("ball", "z", "drone.x")
    before = state(doc)
    with pytest.raises(ValueError, match="dependency cycle"):
        doc.set_expression("drone", "x", "ball.z + 1")
    assert state(doc) == before and doc.undo_stack.count() == 1


def test_add_expression_channel_takes_custom_and_free_built_in_names_only(doc):
    doc.add_expression_channel("ball", "spin", "frame / 4")
    assert last_text(doc) == "Add expression channel ball.spin"
    doc.add_expression_channel("ball", "z", "ball.spin")
    assert set(doc.scene.objects["ball"].expressions) == {"spin", "z"}
    for name, match in (
        ("y", "already has a channel 'y'"),
        ("spin", "already has a channel 'spin'"),
        ("two words", "letters, digits and _"),
        ("world", "not 'world'"),
        ("", "letters, digits"),
    ):
        with pytest.raises(ValueError, match=match):
            doc.add_expression_channel("ball", name, "1")
    assert doc.undo_stack.count() == 2


def test_convert_to_keys_bakes_the_values_at_the_step_as_one_undo_step(doc):
    before, seen = state(doc), changes_of(doc)
    count = doc.convert_to_keys("drone", "x", 2.0)
    obj = doc.scene.objects["drone"]
    assert "x" not in obj.expressions and "x" in obj.tracks
    assert last_text(doc) == "Convert drone.x to keys"
    frames = np.arange(1.0, 48.0 + 1e-9, 2.0)
    assert count == frames.size
    np.testing.assert_array_equal(obj.tracks["x"].frames, frames)
    ball_y = doc.scene.objects["ball"].tracks["y"].evaluate(frames)
    np.testing.assert_allclose(obj.tracks["x"].values, 2.0 * ball_y + 1.0, atol=1e-12)
    record = seen[-1].track("drone", "x")
    assert record is not None and record.count == count and record.old_count == 0
    check_one_undo_step(doc, before, 0)


@pytest.mark.parametrize("step", [0.0, -1.0, float("nan"), float("inf")])
def test_convert_to_keys_refuses_a_step_that_is_not_a_positive_number(doc, step):
    with pytest.raises(ValueError, match="step"):
        doc.convert_to_keys("drone", "x", step)
    with pytest.raises(ValueError, match="not an expression channel"):
        doc.convert_to_keys("ball", "y")
    assert doc.undo_stack.count() == 0


def test_delete_channel_removes_a_track_or_an_expression_as_one_undo_step(doc):
    before = state(doc)
    doc.delete_channel("drone", "x")
    assert doc.scene.objects["drone"].channels == ()
    assert last_text(doc) == "Delete channel drone.x"
    check_one_undo_step(doc, before, 0)
    doc.delete_channel("ball", "y")  # read by nobody now; built-in anyway
    assert "y" not in doc.scene.objects["ball"].tracks


def test_delete_channel_is_refused_for_a_locked_or_read_custom_channel(doc):
    doc.set_expression("drone", "x", "ball.wobble")
    before = state(doc)
    with pytest.raises(ValueError, match=r"ball.wobble is read by the expression of drone.x"):
        doc.delete_channel("ball", "wobble")
    doc.set_locked("ball", "y", True)
    with pytest.raises(ValueError, match="locked"):
        doc.delete_channel("ball", "y")
    with pytest.raises(ValueError, match="no channel 'nope'"):
        doc.delete_channel("ball", "nope")
    assert state(doc) == before and doc.undo_stack.count() == 1


def test_rename_channel_keeps_the_keys_under_the_new_name(doc):
    before = state(doc)
    keys = doc.scene.objects["ball"].tracks["wobble"].copy()
    doc.rename_channel("ball", "wobble", "flap")
    tracks = doc.scene.objects["ball"].tracks
    assert "wobble" not in tracks and tracks["flap"] == keys
    assert last_text(doc) == "Rename channel ball.wobble to flap"
    check_one_undo_step(doc, before, 0)
    doc.add_expression_channel("drone", "spin", "frame")
    doc.set_active_channel(("drone", "spin"))
    doc.rename_channel("drone", "spin", "turn")
    assert doc.scene.objects["drone"].expressions["turn"].text == "frame"
    assert doc.active_channel == ("drone", "turn")


def test_rename_channel_refuses_built_in_names_duplicates_and_read_channels(doc):
    doc.set_expression("drone", "x", "ball.wobble")
    before = state(doc)
    for obj, old, new, match in (
        ("ball", "y", "height", "'y' is a built-in channel"),
        ("ball", "wobble", "y", "'y' is a built-in channel"),
        ("cam", "fov", "zoom", "has no channel 'fov'"),
        ("ball", "wobble", "bank", "'bank' is a built-in channel"),
        ("ball", "wobble", "wobble", "already has a channel 'wobble'"),
        ("ball", "wobble", "flap", "read by the expression of drone.x"),
        ("ball", "wobble", "9lives", "letters, digits"),
    ):
        with pytest.raises(ValueError, match=match):
            doc.rename_channel(obj, old, new)
    assert state(doc) == before and doc.undo_stack.count() == 1


def test_fov_is_built_in_for_a_camera_only(doc):
    assert doc.is_builtin_channel("cam", "fov")
    assert not doc.is_builtin_channel("ball", "fov")
    doc.insert_key("cam", "fov", 1.0, 35.0)
    with pytest.raises(ValueError, match="'fov' is a built-in channel"):
        doc.rename_channel("cam", "fov", "zoom")


def test_active_channel_is_view_state_that_leaves_with_its_channel(doc):
    seen: list[None] = []
    doc.activeChannelChanged.connect(lambda: seen.append(None))
    doc.set_active_channel(("drone", "x"))
    doc.set_active_channel(("drone", "x"))
    assert doc.active_channel == ("drone", "x") and len(seen) == 1
    with pytest.raises(ValueError, match="no channel 'q'"):
        doc.set_active_channel(("drone", "q"))
    doc.delete_channel("drone", "x")
    assert doc.active_channel is None
    doc.undo()
    assert doc.active_channel == ("drone", "x")
    doc.new_scene()
    assert doc.active_channel is None


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    k=st.floats(-10, 10, allow_nan=False, allow_infinity=False),
    c=st.floats(-10, 10, allow_nan=False, allow_infinity=False),
    step=st.sampled_from([0.5, 1.0, 3.0, 7.5]),
)
def test_converted_keys_match_the_expression_at_every_key(doc, k, c, step):
    """A connection ``ball.y * k + c`` baked at a step equals k·y + c at each key (numpy by
    hand), and undo puts the expression back."""
    before = state(doc)
    doc.set_expression("drone", "x", f"ball.y * {k!r} + {c!r}")
    doc.convert_to_keys("drone", "x", step)
    track = doc.scene.objects["drone"].tracks["x"]
    frames = np.asarray(track.frames)
    y = doc.scene.objects["ball"].tracks["y"].evaluate(frames)
    np.testing.assert_allclose(track.values, y * k + c, rtol=1e-12, atol=1e-9)
    doc.undo()
    doc.undo()
    assert state(doc) == before


def test_a_key_is_never_inserted_over_an_expression(doc):
    before = state(doc)
    with pytest.raises(ValueError, match=r"drone\.x is an expression channel"):
        doc.insert_key("drone", "x", 10.0)
    with pytest.raises(ValueError, match="no track 'x'"):
        doc.insert_keys([("drone", "x")], 10.0)
    assert state(doc) == before and doc.undo_stack.count() == 0
