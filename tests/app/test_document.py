"""The Document: one-shot and live edits as undo commands, exact undo, signals, files."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app import document as document_module
from app.changes import COMMIT, LIVE, REDO, UNDO, DocumentChange
from app.describe import interpolation_label, key_count_text, tangent_label
from app.document import Document
from core.cubic import PiecewiseCubic
from core.edits import ObjectEdit
from core.orientation import LookAtOrientation, PathOrientation
from core.paths import insert_point, make_path, move_point, remove_point
from core.render import RenderSettings
from core.scene import Camera, Scene, SceneObject
from core.scene_io import SceneFileError, load_scene, save_scene, scene_to_dict
from core.shape import Shape, ShapeKeys
from core.splines import natural_cubic
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming
from core.track import Track, TrackEdit

ROOT = Path(__file__).resolve().parents[2]
SHOWCASE = ROOT / "resources" / "examples" / "showcase.json"
BAD = ROOT / "tests" / "data" / "bad"

SIGNALS = (
    "sceneReplaced",
    "selectionChanged",
    "currentFrameChanged",
    "modifiedChanged",
    "pathChanged",
)


def build_scene() -> Scene:
    """A small scene with every path kind, pair/ease/track timings, tracks and a camera."""
    hermite = make_path(
        "hermite",
        [[0, 0, 0], [4, 2, 0], [8, 0, 1], [12, 3, 0]],
        tangents=[[2, 0, 0], [2, 1, 0], [2, -1, 0], [2, 0, 0]],
    )
    linear = make_path("linear", [[0, 0, 0], [3, 0, 0], [3, 4, 0], [7, 4, 0]])
    chain = make_path(
        "bezier-chain",
        [[0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0], [5, -2, 0], [7, -2, 0], [8, 0, 0]],
    )
    bezier = make_path("bezier", [[0, 0, 0], [2, 5, 0], [6, 5, 1], [8, 0, 0]])
    natural = make_path("natural", [[0, 0, 0], [2, 1, 0], [4, 0, 2], [6, 1, 0], [8, 0, 0]])
    rom = make_path("catmull-rom", [[0, 5, 10], [5, 6, 10], [10, 5, 12]], alpha=0.5)
    objects = [
        SceneObject(
            "ball",
            tracks={
                "x": Track.from_keys([1, 10, 20, 30], [0.0, 2.0, 1.0, 3.0]),
                "y": Track.from_keys([1, 15, 30], [0.0, 5.0, 0.0], interpolation="linear"),
                "scale": Track.from_keys([1, 30], [1.0, 2.0]),
            },
        ),
        SceneObject(
            "drone",
            position=PathMotion(hermite, PairTiming(hermite, [1, None, 30, 48], smooth=True)),
            orientation=PathOrientation("frenet", up=[0, 1, 0]),
            tracks={"bank": Track.from_keys([1, 24, 48], [0.0, 20.0, 0.0])},
        ),
        SceneObject("cart", position=PathMotion(linear, PairTiming(linear, [1, 10, 30, 48]))),
        SceneObject("shuttle", position=PathMotion(chain, EaseTiming("sine", 1, 48))),
        SceneObject(
            "balloon",
            position=PathMotion(bezier, TrackTiming(Track.from_keys([1, 24, 48], [0.0, 0.4, 1.0]))),
        ),
        SceneObject(
            "comet",
            position=PathMotion(natural, EaseTiming("sine_cruise", 1, 48, k1=0.2, k2=0.8)),
            orientation=LookAtOrientation("ball"),
        ),
    ]
    camera = Camera(
        "camera",
        position=PathMotion(rom, EaseTiming("linear", 1, 48)),
        orientation=LookAtOrientation("ball"),
        fov=35.0,
    )
    return Scene(fps=24.0, frame_range=(1.0, 48.0), objects=objects, camera=camera)


class Recorder:
    """Every signal of a document as (name, *arguments), in order; a ``changed`` signal as one
    event per thing it redraws: ("keys", object, channel) for a track's keys, ("object", name)
    for an object's other parts, ("settings",) for fps and frame range. ``changes`` keeps the
    DocumentChange objects themselves."""

    def __init__(self, document: Document) -> None:
        self.events: list[tuple[object, ...]] = []
        self.changes: list[DocumentChange] = []
        for name in SIGNALS:
            getattr(document, name).connect(
                lambda *args, _name=name: self.events.append((_name, *args))
            )
        document.changed.connect(self._changed)

    def _changed(self, change: DocumentChange) -> None:
        self.changes.append(change)
        if not change.redraws:
            return
        for name, channel, _ in change.key_edits():
            self.events.append(("keys", name, channel))
        for name in change.reshaped():
            self.events.append(("object", name))
        if change.settings:
            self.events.append(("settings",))

    def clear(self) -> None:
        self.events.clear()
        self.changes.clear()

    def named(self, *names: str) -> list[tuple[object, ...]]:
        return [e for e in self.events if e[0] in names]


def set_path_point(obj: SceneObject, index: int, point) -> ObjectEdit:
    return obj.set_path(*move_point(obj.position.path, index, point))


def insert_path_point(obj: SceneObject, index: int, point) -> ObjectEdit:
    return obj.set_path(*insert_point(obj.position.path, index, point))


def remove_path_point(obj: SceneObject, index: int) -> ObjectEdit:
    return obj.set_path(*remove_point(obj.position.path, index))


@pytest.fixture
def doc(qtbot):
    document = Document(build_scene())
    yield document
    document.deleteLater()


@pytest.fixture
def rec(doc):
    return Recorder(doc)


def state(document: Document) -> dict:
    return scene_to_dict(document.scene)


def undo_texts(document: Document) -> list[str]:
    stack = document.undo_stack
    return [stack.text(i) for i in range(stack.count())]


def check_undo_redo(document: Document, before: dict, after: dict) -> None:
    """Undo gives back the before-state exactly, redo the after-state."""
    document.undo()
    assert state(document) == before
    document.redo()
    assert state(document) == after


# --- texts ---------------------------------------------------------------------------------


def test_labels_and_key_count_texts_read_as_menu_entries():
    assert interpolation_label("sine-in-out") == "Sine In-Out"
    assert interpolation_label("back-in") == "Back In"
    assert interpolation_label("bezier") == "Bézier"
    assert interpolation_label("constant") == "Constant"
    assert tangent_label("auto-clamped") == "Auto Clamped"
    assert key_count_text("Move", 3) == "Move 3 keys"
    assert key_count_text("Delete", 1) == "Delete 1 key"
    with pytest.raises(ValueError, match="name"):
        interpolation_label("wobbly")


# --- one-shot key edits --------------------------------------------------------------------


def test_insert_key_is_one_undo_step_that_undo_restores_exactly(doc, rec):
    track = doc.track("ball", "x")
    before_track, before = track.copy(), state(doc)
    on_curve = track.evaluate(14.0)
    index = doc.insert_key("ball", "x", 14.0)
    assert index == 2
    assert len(track) == 5
    assert track.values[2] == pytest.approx(on_curve, abs=1e-12)
    assert undo_texts(doc) == ["Insert 1 key"]
    assert rec.named("keys") == [("keys", "ball", "x")]
    after_track, after = track.copy(), state(doc)
    doc.undo()
    assert doc.track("ball", "x") == before_track
    assert doc.track("ball", "x") is track  # restored in place
    doc.redo()
    assert track == after_track
    check_undo_redo(doc, before, after)


def test_insert_key_with_a_value_on_a_missing_channel_adds_a_track(doc, rec):
    before = state(doc)
    assert doc.insert_key("ball", "z", 5.0, 2.5) == 0
    assert doc.track("ball", "z").values.tolist() == [2.5]
    assert undo_texts(doc) == ["Insert 1 key"]
    assert rec.named("object", "keys") == [("object", "ball")]
    after = state(doc)
    doc.undo()
    assert "z" not in doc.scene_object("ball").tracks
    assert state(doc) == before
    doc.redo()
    assert state(doc) == after


def test_a_new_scale_track_starts_at_one(doc):
    doc.insert_key("drone", "scale", 3.0)
    assert doc.track("drone", "scale").values.tolist() == [1.0]


def test_an_inserted_key_becomes_the_selection_of_its_track_also_after_undo_and_redo(doc):
    doc.set_selected_keys({("ball", "x"): [1, 3], ("ball", "y"): [0]})
    doc.insert_key("ball", "x", 14.0)
    after = {("ball", "x"): frozenset({2}), ("ball", "y"): frozenset({0})}
    assert doc.selected_keys == after
    doc.undo()
    assert doc.selected_keys == {("ball", "x"): frozenset({1, 3}), ("ball", "y"): frozenset({0})}
    doc.redo()
    assert doc.selected_keys == after


def test_insert_keys_in_several_channels_is_one_step_selecting_every_new_key(doc):
    doc.set_selected_keys({("ball", "x"): [0]})
    made = doc.insert_keys([("ball", "x"), ("ball", "y"), ("drone", "bank")], 12.0)
    assert made == {
        ("ball", "x"): frozenset({2}),
        ("ball", "y"): frozenset({1}),
        ("drone", "bank"): frozenset({1}),
    }
    assert doc.selected_keys == made
    assert undo_texts(doc) == ["Insert 3 keys"]
    doc.undo()
    assert doc.selected_keys == {("ball", "x"): frozenset({0})}
    doc.redo()
    assert doc.selected_keys == made


def test_moved_keys_stay_selected_at_their_new_indices_through_undo_and_redo(doc):
    doc.set_selected_keys({("ball", "x"): [1]})  # key 1 at frame 10
    doc.move_keys({("ball", "x"): [1]}, 15.0, 0.0)  # to 25, past the key at 20
    assert doc.track("ball", "x").frames.tolist() == [1, 20, 25, 30]
    assert doc.selected_keys == {("ball", "x"): frozenset({2})}
    doc.undo()
    assert doc.selected_keys == {("ball", "x"): frozenset({1})}
    doc.redo()
    assert doc.selected_keys == {("ball", "x"): frozenset({2})}


def test_every_change_carries_its_records_and_phase(doc, rec):
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    edit.apply(lambda t: t.move_keys([1], 2.0, 0.0))
    edit.apply(lambda t: t.move_keys([1], 3.0, 0.0))
    edit.commit()
    doc.undo()
    doc.redo()
    phases = [change.phase for change in rec.changes]
    assert phases == [LIVE, LIVE, COMMIT, UNDO, REDO]
    first, second, commit, undo, redo = rec.changes
    # key 1 moves the auto-clamped handles of keys 0 (an end) and 2: the curve changes from the
    # extrapolation before key 0 to key 3 at frame 30, not after it
    assert first.track("ball", "x").span == second.track("ball", "x").span == (-np.inf, 30.0)
    assert first.track("ball", "x").changed.tolist() == [0, 1, 2]
    assert not commit.redraws and commit.track("ball", "x").targets.tolist() == [1]
    assert undo.track("ball", "x").span == redo.track("ball", "x").span == (-np.inf, 30.0)
    assert rec.named("keys") == [("keys", "ball", "x")] * 4


def test_a_locked_track_refuses_every_edit(doc):
    doc.set_locked("ball", "x", True)
    assert doc.is_locked("ball", "x") and doc.locked_tracks == {("ball", "x")}
    before = doc.track("ball", "x").copy()
    for attempt in (
        lambda: doc.insert_key("ball", "x", 14.0),
        lambda: doc.delete_keys({("ball", "x"): [1]}),
        lambda: doc.move_keys({("ball", "x"): [1]}, 1.0, 0.0),
        lambda: doc.set_interpolation({("ball", "x"): [1]}, "linear"),
        lambda: doc.begin_edit("Move 1 key", "ball", "x"),
        lambda: doc.begin_keys_edit("Move 2 keys", [("ball", "y"), ("ball", "x")]),
        lambda: doc.apply_edit(
            "Bank", "ball", lambda o: ObjectEdit.keys("x", o.tracks["x"].move_keys([0], 0, 1))
        ),
    ):
        with pytest.raises(ValueError, match=r"channel: ball\.x is locked"):
            attempt()
    assert doc.track("ball", "x") == before and undo_texts(doc) == []
    doc.set_locked("ball", "x", False)
    doc.insert_key("ball", "x", 14.0)
    assert len(doc.track("ball", "x")) == 5


def test_insert_key_on_an_existing_frame_without_a_value_pushes_nothing(doc):
    assert doc.insert_key("ball", "x", 10.0) == 1
    assert undo_texts(doc) == []
    assert not doc.modified


def test_delete_keys_in_two_channels_is_one_undo_step(doc, rec):
    before = state(doc)
    doc.set_selected_keys({("ball", "x"): [1, 2, 3], ("ball", "y"): [1]})
    rec.clear()
    doc.delete_keys({("ball", "x"): [1], ("ball", "y"): [1]})
    assert doc.track("ball", "x").frames.tolist() == [1, 20, 30]
    assert doc.track("ball", "y").frames.tolist() == [1, 30]
    assert undo_texts(doc) == ["Delete 2 keys"]
    # The deleted keys leave the selection; the others are renumbered.
    assert doc.selected_keys == {("ball", "x"): frozenset({1, 2})}
    assert set(rec.named("keys")) == {
        ("keys", "ball", "x"),
        ("keys", "ball", "y"),
    }
    after = state(doc)
    doc.undo()
    assert state(doc) == before
    assert doc.selected_keys == {("ball", "x"): frozenset({1, 2, 3}), ("ball", "y"): {1}}
    doc.redo()
    assert state(doc) == after
    assert doc.selected_keys == {("ball", "x"): frozenset({1, 2})}


def test_a_bad_index_beside_an_emptied_track_changes_nothing(doc, rec):
    before = state(doc)
    with pytest.raises(ValueError, match="index"):
        doc.delete_keys({("ball", "y"): [0, 1, 2], ("ball", "x"): [0, 9]})
    assert state(doc) == before
    assert undo_texts(doc) == []
    assert not doc.modified


def test_an_unknown_channel_or_index_is_refused_by_name(doc):
    with pytest.raises(ValueError, match="channel"):
        doc.delete_keys({("ball", "nope"): [0]})
    with pytest.raises(ValueError, match="obj"):
        doc.delete_keys({("ghost", "x"): [0]})
    with pytest.raises(ValueError, match="selection index"):
        doc.set_interpolation({("ball", "x"): [7]}, "linear")
    assert undo_texts(doc) == []


def test_set_interpolation_names_the_preset_and_undoes_exactly(doc, rec):
    before = state(doc)
    doc.set_interpolation({("ball", "x"): [0, 2]}, "sine-in-out")
    assert doc.track("ball", "x").interpolations == (
        "sine-in-out",
        "bezier",
        "sine-in-out",
        "bezier",
    )
    assert undo_texts(doc) == ["Set interpolation to Sine In-Out"]
    assert rec.named("keys") == [("keys", "ball", "x")]
    check_undo_redo(doc, before, state(doc))


def test_set_tangent_is_one_undo_step(doc):
    before = state(doc)
    doc.set_tangent({("ball", "x"): [1], ("drone", "bank"): [0, 1]}, "flat")
    assert doc.track("ball", "x").tangents[1] == "flat"
    assert doc.track("drone", "bank").tangents[:2] == ("flat", "flat")
    assert undo_texts(doc) == ["Set tangent to Flat"]
    check_undo_redo(doc, before, state(doc))


def test_an_empty_selection_pushes_nothing(doc):
    doc.delete_keys({})
    doc.set_tangent({("ball", "x"): []}, "flat")
    assert undo_texts(doc) == []


def test_paste_keys_selects_the_pasted_keys(doc):
    before = state(doc)
    clipboard = doc.track("ball", "x").copy_keys([1, 2])
    pasted = doc.paste_keys("ball", "y", clipboard, 40.0)
    assert pasted == [3, 4]
    assert doc.track("ball", "y").frames.tolist() == [1, 15, 30, 40, 50]
    assert doc.selected_keys == {("ball", "y"): frozenset({3, 4})}
    assert undo_texts(doc) == ["Paste 2 keys"]
    check_undo_redo(doc, before, state(doc))


# --- scene settings ------------------------------------------------------------------------


def test_set_frame_range_and_fps_are_undoable_settings(doc, rec):
    doc.set_frame_range(5, 60)
    doc.set_fps(30)
    assert doc.scene.frame_range == (5.0, 60.0)
    assert doc.scene.fps == 30.0
    assert undo_texts(doc) == ["Set frame range", "Set frame rate"]
    assert rec.named("settings") == [("settings",)] * 2
    rec.clear()
    doc.undo()
    assert doc.scene.fps == 24.0
    doc.undo()
    assert doc.scene.frame_range == (1.0, 48.0)
    assert rec.named("settings") == [("settings",)] * 2
    doc.redo()
    assert doc.scene.frame_range == (5.0, 60.0)


def test_bad_settings_raise_and_push_nothing(doc):
    with pytest.raises(ValueError, match="frame_range"):
        doc.set_frame_range(10, 5)
    with pytest.raises(ValueError, match="fps"):
        doc.set_fps(0)
    with pytest.raises(ValueError, match="start"):
        doc.set_frame_range(float("nan"), 5)
    doc.set_frame_range(1, 48)  # unchanged: no step
    assert undo_texts(doc) == []
    assert doc.scene.frame_range == (1.0, 48.0)
    assert doc.scene.fps == 24.0


# --- live edits ----------------------------------------------------------------------------


def test_a_drag_with_many_moves_is_one_undo_step_of_the_total_offset(doc, rec):
    track = doc.track("ball", "x")
    before_track = track.copy()
    edit = doc.begin_edit("Move 2 keys", "ball", "x")
    for step in range(1, 6):
        assert edit.apply(lambda t, s=step: t.move_keys([1, 2], 0.5 * s, 0.1 * s))
    assert rec.named("keys") == [("keys", "ball", "x")] * 5
    assert edit.commit()
    expected = before_track.copy()
    expected.move_keys([1, 2], 2.5, 0.5)
    assert track == expected  # the last total offset, not the sum of the five
    assert undo_texts(doc) == ["Move 2 keys"]
    doc.undo()
    assert track == before_track
    doc.redo()
    assert track == expected


def test_two_drags_are_two_undo_steps(doc):
    track = doc.track("ball", "x")
    first = track.copy()
    for dframe in (1.0, 2.0):
        edit = doc.begin_edit("Move 1 key", "ball", "x")
        edit.apply(lambda t, d=dframe: t.move_keys([1], d, 0.0))
        edit.commit()
    assert undo_texts(doc) == ["Move 1 key", "Move 1 key"]
    assert track.frames[1] == 13.0
    doc.undo()
    assert track.frames[1] == 11.0
    doc.undo()
    assert track == first


def test_cancel_restores_the_before_state_and_pushes_nothing(doc, rec):
    before = state(doc)
    doc.set_selected_keys({("ball", "x"): [1]})
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    edit.apply(lambda t: t.move_keys([1], 15.0, 1.0))  # passes key 2: new index 2
    doc.set_selected_keys({("ball", "x"): [2]})
    rec.clear()
    assert edit.cancel()
    assert state(doc) == before
    assert doc.selected_keys == {("ball", "x"): frozenset({1})}
    assert rec.named("keys") == [("keys", "ball", "x")]
    assert rec.named("selectionChanged") == [("selectionChanged",)]
    assert undo_texts(doc) == []
    assert not doc.modified
    assert not edit.active
    assert not edit.apply(lambda t: t.move_keys([1], 1.0, 0.0))
    assert not edit.commit()
    assert state(doc) == before


def test_a_click_without_a_drag_or_a_drag_back_pushes_nothing(doc):
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    assert not edit.commit()
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    edit.apply(lambda t: t.move_keys([1], 3.0, 0.0))
    edit.apply(lambda t: t.move_keys([1], 0.0, 0.0))
    assert not edit.commit()
    assert undo_texts(doc) == []


def test_a_failing_apply_restores_the_before_state_and_keeps_the_edit_open(doc):
    track = doc.track("ball", "x")
    before = track.copy()
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    edit.apply(lambda t: t.move_keys([1], 1.0, 0.0))

    def bad(t: Track) -> TrackEdit:
        t.move_keys([1], 1.0, 0.0)
        raise ValueError("boom")

    with pytest.raises(ValueError, match="boom"):
        edit.apply(bad)
    assert track == before
    assert edit.active
    edit.apply(lambda t: t.move_keys([1], 2.0, 0.0))
    assert edit.commit()
    assert track.frames[1] == 12.0


def test_undo_during_a_drag_cancels_the_drag_first(doc):
    doc.insert_key("ball", "x", 14.0)
    after_insert = doc.track("ball", "x").copy()
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    edit.apply(lambda t: t.move_keys([0], 1.0, 0.0))
    doc.undo_stack.undo()  # as the Undo action does, bypassing Document.undo
    assert not edit.active
    assert len(doc.track("ball", "x")) == 4
    assert not edit.apply(lambda t: t.move_keys([0], 2.0, 0.0))
    assert not edit.commit()
    doc.redo()
    assert doc.track("ball", "x") == after_insert
    assert undo_texts(doc) == ["Insert 1 key"]


def test_a_keys_edit_over_several_channels_is_one_step(doc, rec):
    before = state(doc)
    edit = doc.begin_keys_edit("Move 3 keys", [("ball", "x"), ("ball", "y")])
    for step in (1.0, 2.0):
        edit.apply(
            lambda tracks, s=step: {
                ("ball", "x"): tracks["ball", "x"].move_keys([1, 2], 0.0, s),
                ("ball", "y"): tracks["ball", "y"].move_keys([1], 0.0, s),
            }
        )
    edit.commit()
    assert undo_texts(doc) == ["Move 3 keys"]
    assert doc.track("ball", "y").values[1] == 7.0
    after = state(doc)
    rec.clear()
    doc.undo()
    assert state(doc) == before
    assert set(rec.named("keys")) == {
        ("keys", "ball", "x"),
        ("keys", "ball", "y"),
    }
    doc.redo()
    assert state(doc) == after


def test_beginning_an_overlapping_edit_commits_the_open_one(doc):
    first = doc.begin_edit("Move 1 key", "ball", "x")
    first.apply(lambda t: t.move_keys([1], 1.0, 0.0))
    other = doc.begin_edit("Move 1 key", "ball", "y")  # another track: both stay open
    assert first.active and other.active
    second = doc.begin_edit("Move 1 key", "ball", "x")
    assert not first.active
    assert undo_texts(doc) == ["Move 1 key"]
    second.cancel()
    other.cancel()


def test_undo_and_redo_emit_the_precise_signals(doc, rec):
    doc.insert_key("ball", "y", 20.0)
    doc.move_path_point("cart", 1, [3.0, 1.0, 0.0])
    rec.clear()
    doc.undo()
    doc.undo()
    doc.redo()
    doc.redo()
    changes = rec.named("keys", "object")
    assert changes == [
        ("object", "cart"),
        ("keys", "ball", "y"),
        ("keys", "ball", "y"),
        ("object", "cart"),
    ]
    assert not rec.named("sceneReplaced", "settings")


# --- object edits --------------------------------------------------------------------------


def test_an_object_snapshot_restores_every_object_exactly_in_place():
    scene = load_scene(SHOWCASE)
    before = scene_to_dict(scene)
    nodes = [*scene.objects.values(), scene.camera]
    snapshots = [obj.copy() for obj in nodes]
    for obj in nodes:
        obj.tracks = {}
        obj.scale = 3.0
        if obj.position is not None:
            set_object_timing_linear(obj)
    assert scene_to_dict(scene) != before
    for obj, snap in zip(nodes, snapshots, strict=True):
        obj.restore(snap)
    assert scene_to_dict(scene) == before
    assert all(a is b for a, b in zip(nodes, [*scene.objects.values(), scene.camera], strict=True))


def set_object_timing_linear(obj: SceneObject) -> None:
    obj.position = PathMotion(obj.position.path, EaseTiming("linear", 1, 2))


def test_snapshots_keep_core_arrays_read_only(doc):
    snap = doc.scene_object("ball").copy()
    assert not snap.tracks["x"].frames.flags.writeable
    assert not doc.scene_object("cart").copy().position.path.points.flags.writeable
    doc.move_path_point("cart", 0, [1.0, 0.0, 0.0])
    doc.undo()
    assert not doc.scene_object("cart").position.path.points.flags.writeable
    assert not doc.track("ball", "x").frames.flags.writeable


def test_an_object_drag_is_one_step_and_undo_restores_the_object_in_place(doc, rec):
    cart = doc.scene_object("cart")
    before = state(doc)
    edit = doc.begin_edit("Move path point", "cart")
    for y in (1.0, 2.0, 3.0):
        edit.apply(lambda o, y=y: set_path_point(o, 2, [3.0, 4.0 + y, 0.0]))
    assert edit.commit()
    assert rec.named("object") == [("object", "cart")] * 3
    assert cart.position.path.points[2].tolist() == [3.0, 7.0, 0.0]
    assert undo_texts(doc) == ["Move path point"]
    after = state(doc)
    doc.undo()
    assert doc.scene_object("cart") is cart
    assert state(doc) == before
    doc.redo()
    assert state(doc) == after


def test_a_drag_step_that_raises_puts_back_what_it_changed_unrecorded(doc, rec):
    """Steps restore the parts their records name; a step that raises has no record, so the
    whole object is restored (here it had keyed x before failing), and the edit stays open."""
    cart = doc.scene_object("cart")
    before = state(doc)
    edit = doc.begin_edit("Move path point", "cart")
    edit.apply(lambda o: set_path_point(o, 2, [3.0, 5.0, 0.0]))

    def fails(o: SceneObject) -> None:
        o.set_track("x", Track.from_keys([1.0, 5.0], [0.0, 9.0]))
        raise RuntimeError("half done")

    with pytest.raises(RuntimeError, match="half done"):
        edit.apply(fails)
    assert state(doc) == before and "x" not in cart.tracks
    edit.apply(lambda o: set_path_point(o, 2, [3.0, 6.0, 0.0]))
    assert edit.commit()
    doc.undo()
    assert state(doc) == before


@pytest.mark.parametrize("name", ["drone", "cart", "shuttle", "balloon", "comet", "camera"])
def test_path_point_edits_keep_the_kind_and_timing_and_undo_exactly(doc, name):
    obj = doc.scene_object(name)
    path = obj.position.path
    kind = getattr(path, "kind", "bezier")
    timing_kind = type(obj.position.timing)
    points = path.control_points if kind == "bezier" else path.points
    count = points.shape[0]
    at = 3 if kind == "bezier-chain" else 1
    before = state(doc)
    doc.move_path_point(name, at, points[at] + 0.25)
    doc.add_path_point(name, at, (points[at - 1] + points[at]) / 2.0 + [0.0, 0.5, 0.0])
    new_path = doc.scene_object(name).position.path
    new_points = new_path.control_points if kind == "bezier" else new_path.points
    assert new_points.shape[0] == count + (3 if kind == "bezier-chain" else 1)
    doc.delete_path_point(name, 0)
    motion = doc.scene_object(name).position
    assert getattr(motion.path, "kind", "bezier") == kind
    assert type(motion.timing) is timing_kind
    if isinstance(motion.timing, PairTiming):
        assert motion.timing.path is motion.path
    assert undo_texts(doc) == ["Move path point", "Add path point", "Delete path point"]
    after = state(doc)
    doc.undo()
    doc.undo()
    doc.undo()
    assert state(doc) == before
    doc.redo()
    doc.redo()
    doc.redo()
    assert state(doc) == after
    json.dumps(after)  # still a valid file form


def test_pair_timing_frames_follow_inserted_and_deleted_joints(doc):
    obj = doc.scene_object("cart")  # linear, frames [1, 10, 30, 48]
    insert_path_point(obj, 2, [3.0, 2.0, 0.0])
    assert obj.position.timing.frames == [1.0, 10.0, None, 30.0, 48.0]
    insert_path_point(obj, 0, [-1.0, 0.0, 0.0])
    assert obj.position.timing.frames == [1.0, None, 10.0, None, 30.0, 48.0]
    insert_path_point(obj, 6, [9.0, 4.0, 0.0])
    assert obj.position.timing.frames == [1.0, None, 10.0, None, 30.0, None, 48.0]
    remove_path_point(obj, 6)
    assert obj.position.timing.frames == [1.0, None, 10.0, None, 30.0, 48.0]
    remove_path_point(obj, 0)
    assert obj.position.timing.frames == [1.0, 10.0, None, 30.0, 48.0]
    remove_path_point(obj, 2)
    assert obj.position.timing.frames == [1.0, 10.0, 30.0, 48.0]
    assert obj.position.timing.frame_range == (1.0, 48.0)


def test_a_bezier_chain_anchor_carries_its_handles(doc):
    obj = doc.scene_object("shuttle")
    points = obj.position.path.points.copy()
    up = np.array([0.0, 1.0, 0.0])
    set_path_point(obj, 3, points[3] + up)
    moved = obj.position.path.points
    assert np.array_equal(moved[2:5], points[2:5] + up)
    assert np.array_equal(moved[[0, 1, 5, 6]], points[[0, 1, 5, 6]])
    set_path_point(obj, 1, [9.0, 9.0, 9.0])  # a handle moves alone
    assert obj.position.path.points[1].tolist() == [9.0, 9.0, 9.0]
    assert np.array_equal(obj.position.path.points[[0, 2]], moved[[0, 2]])


def test_a_bezier_chain_takes_anchors_with_handles_and_keeps_two(doc):
    obj = doc.scene_object("shuttle")
    insert_path_point(obj, 3, [2.0, 3.0, 0.0])
    points = obj.position.path.points
    assert points.shape[0] == 10
    assert points[3].tolist() == [2.0, 3.0, 0.0]
    assert np.array_equal(points[2] + points[4], 2.0 * points[3])  # handles symmetric about it
    insert_path_point(obj, 12, [10.0, 0.0, 0.0])  # append
    assert obj.position.path.points[-1].tolist() == [10.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="multiple of 3"):
        insert_path_point(obj, 4, [0.0, 0.0, 0.0])
    for _ in range(3):
        remove_path_point(obj, 3)
    assert obj.position.path.points.shape[0] == 4
    with pytest.raises(ValueError, match="2 anchors"):
        remove_path_point(obj, 0)


def test_path_edits_refuse_bad_arguments_without_a_step(doc):
    before = state(doc)
    with pytest.raises(ValueError, match="point"):
        doc.move_path_point("cart", 1, [1.0, 2.0])
    with pytest.raises(ValueError, match="index"):
        doc.move_path_point("cart", 9, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="no path"):
        doc.move_path_point("ball", 0, [1.0, 2.0, 3.0])
    for _ in range(2):
        doc.delete_path_point("cart", 0)
    with pytest.raises(ValueError, match="at least 2"):
        doc.delete_path_point("cart", 0)
    doc.undo()
    doc.undo()
    assert state(doc) == before


def test_a_raw_cubic_path_has_no_editable_points():
    path = natural_cubic([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0]])
    assert type(path) is PiecewiseCubic
    obj = SceneObject("raw", position=PathMotion(path, EaseTiming("linear", 1, 10)))
    with pytest.raises(ValueError, match="editable"):
        set_path_point(obj, 0, [0.0, 0.0])


def test_set_timing_changes_the_ease_in_one_undoable_step(doc, rec):
    before = state(doc)
    doc.set_timing("shuttle", EaseTiming("constant_acceleration", 5, 40, t1=0.3, t2=0.6))
    assert doc.scene_object("shuttle").position.timing.frame_range == (5.0, 40.0)
    assert undo_texts(doc) == ["Change ease"]
    assert rec.named("object") == [("object", "shuttle")]
    check_undo_redo(doc, before, state(doc))


def test_a_pair_timing_is_remade_for_the_objects_own_path(doc):
    other = make_path("linear", [[0, 0, 0], [1, 0, 0], [2, 0, 0], [9, 0, 0]])
    doc.set_timing("cart", PairTiming(other, [1, 5, 20, 48]))
    motion = doc.scene_object("cart").position
    assert motion.timing.path is motion.path
    assert motion.timing.frames == [1.0, 5.0, 20.0, 48.0]
    assert undo_texts(doc) == ["Change timing"]


def test_apply_edit_edits_an_object_by_function(doc):
    assert doc.apply_edit("Set fov", "camera", lambda cam: cam.set_fov(50.0))
    assert doc.scene.camera.fov == 50.0
    doc.undo()
    assert doc.scene.camera.fov == 35.0
    with pytest.raises(ValueError, match="fov"):
        doc.apply_edit("Set fov", "camera", lambda cam: cam.set_fov(500.0))
    assert doc.scene.camera.fov == 35.0
    assert undo_texts(doc) == ["Set fov"]


# --- modified flag and the clean state -----------------------------------------------------


def test_modified_follows_the_undo_stacks_clean_state(doc, rec, tmp_path):
    assert not doc.modified
    doc.insert_key("ball", "x", 14.0)
    assert doc.modified
    doc.undo()
    assert not doc.modified
    doc.redo()
    assert doc.modified
    doc.save_file(tmp_path / "scene.json")
    assert not doc.modified and doc.undo_stack.isClean()
    doc.undo()
    assert doc.modified
    doc.redo()
    assert not doc.modified
    assert rec.named("modifiedChanged") == [
        ("modifiedChanged", True),
        ("modifiedChanged", False),
        ("modifiedChanged", True),
        ("modifiedChanged", False),
        ("modifiedChanged", True),
        ("modifiedChanged", False),
    ]


def test_a_live_edit_in_progress_does_not_count_until_committed(doc, qtbot):
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    edit.apply(lambda t: t.move_keys([1], 1.0, 0.0))
    assert not doc.modified
    with qtbot.waitSignal(doc.modifiedChanged, check_params_cb=lambda m: m is True):
        edit.commit()
    assert doc.modified


# --- files ---------------------------------------------------------------------------------


def test_save_then_reopen_gives_the_identical_scene(doc, rec, tmp_path):
    doc.insert_key("ball", "x", 14.0)
    doc.add_path_point("drone", 1, [2.0, 2.0, 0.0])
    target = tmp_path / "saved.json"
    doc.save_file(target)
    assert doc.file_path == target
    assert ("pathChanged", target) in rec.events
    saved = state(doc)
    other = Document()
    other.open_file(target)
    assert scene_to_dict(other.scene) == saved
    assert other.file_path == target
    assert not other.modified
    other.deleteLater()


def test_save_without_a_path_uses_the_documents_file(doc, tmp_path):
    with pytest.raises(ValueError, match="path"):
        doc.save_file()
    target = tmp_path / "a.json"
    doc.save_file(target)
    doc.set_fps(25)
    doc.save_file()
    assert load_scene(target).fps == 25.0
    assert not doc.modified


def test_a_failed_save_raises_and_keeps_the_document_modified(doc, rec, tmp_path, monkeypatch):
    doc.insert_key("ball", "x", 14.0)
    rec.clear()

    def failing(scene, path):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(document_module, "save_scene", failing)
    with pytest.raises(OSError, match="No space"):
        doc.save_file(tmp_path / "full.json")
    assert doc.modified
    assert doc.file_path is None
    assert not (tmp_path / "full.json").exists()
    assert rec.named("modifiedChanged", "pathChanged") == []


def test_open_replaces_everything_and_clears_the_stack(doc, rec, tmp_path):
    target = tmp_path / "other.json"
    save_scene(build_scene(), target)
    doc.insert_key("ball", "x", 14.0)
    doc.set_selected_object("ball")
    doc.set_selected_keys({("ball", "x"): [0]})
    doc.set_current_frame(30.0)
    old_scene = doc.scene
    rec.clear()
    doc.open_file(target)
    assert doc.scene is not old_scene
    assert doc.undo_stack.count() == 0
    assert not doc.modified
    assert doc.file_path == target
    assert doc.selected_object is None and doc.selected_keys == {}
    assert doc.current_frame == 1.0
    names = [event[0] for event in rec.events]
    assert names[names.index("sceneReplaced") :] == [
        "sceneReplaced",
        "pathChanged",
        "selectionChanged",
        "currentFrameChanged",
    ]
    assert ("modifiedChanged", False) in rec.events


@pytest.mark.parametrize(
    "name", ["truncated_json.json", "future_version.json", "parent_cycle.json", "missing_fps.json"]
)
def test_opening_a_bad_file_raises_and_leaves_the_document_untouched(doc, rec, tmp_path, name):
    doc.insert_key("ball", "x", 14.0)
    doc.set_selected_keys({("ball", "x"): [2]})
    edit = doc.begin_edit("Move 1 key", "ball", "y")
    edit.apply(lambda t: t.move_keys([1], 1.0, 0.0))
    scene, before = doc.scene, state(doc)
    rec.clear()
    with pytest.raises(SceneFileError):
        doc.open_file(BAD / name)
    with pytest.raises(OSError):
        doc.open_file(tmp_path / "missing.json")
    assert doc.scene is scene
    assert state(doc) == before
    assert undo_texts(doc) == ["Insert 1 key"]
    assert doc.modified
    assert doc.file_path is None
    assert doc.selected_keys == {("ball", "x"): frozenset({2})}
    assert edit.active
    assert rec.events == []
    edit.cancel()


def test_new_scene_starts_over(doc, rec):
    doc.insert_key("ball", "x", 14.0)
    rec.clear()
    doc.new_scene()
    assert doc.scene.objects == {}
    assert doc.undo_stack.count() == 0
    assert not doc.modified
    assert rec.named("sceneReplaced") == [("sceneReplaced",)]
    fresh = build_scene()
    doc.new_scene(fresh)
    assert doc.scene is fresh


# --- selection and current frame -----------------------------------------------------------


def test_selection_setters_validate_and_emit_only_on_change(doc, rec):
    doc.set_selected_object("camera")
    doc.set_selected_object("camera")
    doc.set_selected_keys({("ball", "x"): [0, 1], ("ball", "y"): []})
    doc.set_selected_keys({("ball", "x"): {1, 0}})
    assert rec.named("selectionChanged") == [("selectionChanged",)] * 2
    assert doc.selected_keys == {("ball", "x"): frozenset({0, 1})}
    with pytest.raises(ValueError, match="obj"):
        doc.set_selected_object("ghost")
    with pytest.raises(ValueError, match="selection index"):
        doc.set_selected_keys({("ball", "x"): [4]})
    with pytest.raises(ValueError, match="channel"):
        doc.set_selected_keys({("ball", "w"): [0]})
    copy = doc.selected_keys
    copy.clear()
    assert doc.selected_keys  # a copy: the document's selection is untouched


def test_several_objects_are_selected_in_order_without_repeats_the_last_active(doc, rec):
    doc.set_selected_objects(["drone", "ball", "drone", "camera"])
    assert doc.selected_objects == ("drone", "ball", "camera")
    assert doc.selected_object == "camera"
    assert rec.named("selectionChanged") == [("selectionChanged",)]
    doc.set_selected_objects(("drone", "ball", "camera"))  # the same selection: no signal
    assert len(rec.named("selectionChanged")) == 1


def test_the_active_object_can_be_named_and_must_be_selected(doc, rec):
    doc.set_selected_objects(["ball", "drone", "cart"], active="drone")
    assert doc.selected_objects == ("ball", "drone", "cart")
    assert doc.selected_object == "drone"
    doc.set_selected_objects(["ball", "drone", "cart"], active="cart")  # only the active changes
    assert doc.selected_object == "cart"
    assert rec.named("selectionChanged") == [("selectionChanged",)] * 2
    with pytest.raises(ValueError, match="active"):
        doc.set_selected_objects(["ball"], active="drone")
    assert doc.selected_objects == ("ball", "drone", "cart")


def test_selecting_objects_refuses_unknown_names_and_changes_nothing(doc, rec):
    doc.set_selected_objects(["ball", "drone"])
    rec.clear()
    with pytest.raises(ValueError, match="names: no object named 'ghost'"):
        doc.set_selected_objects(["ball", "ghost"])
    with pytest.raises(ValueError, match="names"):
        doc.set_selected_objects("ball")  # a string is not a list of names
    with pytest.raises(ValueError, match="names"):
        doc.set_selected_objects([None])
    assert doc.selected_objects == ("ball", "drone") and doc.selected_object == "drone"
    assert rec.events == []


def test_selecting_one_object_selects_just_that_one_and_none_clears(doc, rec):
    doc.set_selected_objects(["ball", "drone"])
    doc.set_selected_object("ball")
    assert doc.selected_objects == ("ball",) and doc.selected_object == "ball"
    doc.set_selected_object(None)
    assert doc.selected_objects == () and doc.selected_object is None
    doc.set_selected_objects([])
    assert rec.named("selectionChanged") == [("selectionChanged",)] * 3


def test_object_selection_leaves_the_key_selection_alone(doc):
    doc.set_selected_keys({("ball", "x"): [1]})
    doc.set_selected_objects(["drone", "ball"])
    assert doc.selected_keys == {("ball", "x"): frozenset({1})}


def test_new_and_open_clear_the_object_selection(doc, rec, tmp_path):
    doc.set_selected_objects(["ball", "drone"])
    doc.new_scene(build_scene())
    assert doc.selected_objects == () and doc.selected_object is None
    assert rec.named("selectionChanged")[-1] == ("selectionChanged",)
    target = tmp_path / "scene.json"
    save_scene(build_scene(), target)
    doc.set_selected_objects(["cart", "comet"])
    doc.open_file(target)
    assert doc.selected_objects == () and doc.selected_object is None


def test_an_object_that_leaves_the_scene_leaves_the_selection_at_the_next_change(doc, rec):
    doc.set_selected_objects(["ball", "cart", "drone"], active="cart")
    doc.insert_key("ball", "x", 14.0)
    doc.scene.remove_object("cart")  # as an object-deleting edit would
    rec.clear()
    doc.undo()
    assert doc.selected_objects == ("ball", "drone")
    assert doc.selected_object == "drone"  # the active one went: the last remaining takes over
    assert rec.named("selectionChanged") == [("selectionChanged",)]
    doc.scene.remove_object("drone")
    doc.redo()
    assert doc.selected_objects == ("ball",) and doc.selected_object == "ball"


def test_keys_that_no_longer_exist_leave_the_selection(doc, rec):
    doc.set_selected_keys({("ball", "x"): [3]})
    edit = doc.begin_edit("Delete 1 key", "ball", "x")
    rec.clear()
    edit.apply(lambda t: t.delete_keys([3]))
    assert doc.selected_keys == {}
    assert rec.named("selectionChanged") == [("selectionChanged",)]
    edit.cancel()
    assert doc.selected_keys == {("ball", "x"): frozenset({3})}


def test_set_current_frame_emits_only_when_it_changes(doc, rec):
    doc.set_current_frame(12.5)
    doc.set_current_frame(12.5)
    doc.set_current_frame(-100)  # not clamped
    assert rec.named("currentFrameChanged") == [
        ("currentFrameChanged", 12.5),
        ("currentFrameChanged", -100.0),
    ]
    with pytest.raises(ValueError, match="frame"):
        doc.set_current_frame(float("inf"))


# --- properties ----------------------------------------------------------------------------

EDITS = st.sampled_from(["insert", "delete", "drag", "interpolation", "path", "timing", "fps"])


@settings(
    deadline=None, max_examples=25, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    edits=st.lists(
        st.tuples(EDITS, st.floats(0.0, 1.0), st.floats(-2.0, 2.0)), min_size=1, max_size=8
    )
)
def test_undoing_any_edit_sequence_gives_back_the_start_and_redo_the_end(qtbot, edits):
    doc = Document(build_scene())
    start = state(doc)
    pushed = 0
    for kind, where, amount in edits:
        track = doc.track("ball", "x")
        key = int(where * (len(track) - 1))
        count = doc.undo_stack.count()
        if kind == "insert":
            doc.insert_key("ball", "x", 1.0 + 40.0 * where, amount)
        elif kind == "delete" and len(track) > 1:
            doc.delete_keys({("ball", "x"): [key]})
        elif kind == "drag":
            edit = doc.begin_edit("Move 1 key", "ball", "x")
            for step in (0.25, 0.5, 1.0):
                edit.apply(lambda t, s=step * amount, k=key: t.move_keys([k], 0.0, s))
            edit.commit()
        elif kind == "interpolation":
            doc.set_interpolation({("ball", "x"): [key]}, "back-in-out" if amount > 0 else "linear")
        elif kind == "path":
            doc.move_path_point("drone", int(where * 3), [amount, 1.0, 0.0])
        elif kind == "timing":
            doc.set_timing("shuttle", EaseTiming("sine", 1.0, 10.0 + 30.0 * where))
        elif kind == "fps":
            doc.set_fps(24.0 + amount)
        pushed += doc.undo_stack.count() - count
    end = state(doc)
    assert doc.undo_stack.count() == pushed
    while doc.undo_stack.canUndo():
        doc.undo()
    assert state(doc) == start
    assert not doc.modified
    while doc.undo_stack.canRedo():
        doc.redo()
    assert state(doc) == end
    doc.deleteLater()


def test_moving_a_point_of_every_showcase_path_undoes_exactly(qtbot):
    doc = Document(load_scene(SHOWCASE))
    start = state(doc)
    nodes = [*doc.scene.objects.values(), doc.scene.camera]
    moved = [obj.name for obj in nodes if isinstance(obj.position, PathMotion)]
    for name in moved:
        path = doc.scene_object(name).position.path
        points = path.points if hasattr(path, "points") else path.control_points
        doc.move_path_point(name, 1, points[1] + 0.5)
    assert doc.undo_stack.count() == len(moved) >= 5
    end = state(doc)
    for _ in moved:
        doc.undo()
    assert state(doc) == start
    for _ in moved:
        doc.redo()
    assert state(doc) == end
    doc.deleteLater()


# --- the shared pose cache -------------------------------------------------------------------


def ball_x(document: Document, frame: float | None = None) -> float:
    return float(document.world_poses(frame)["ball"][0][0])


def test_world_poses_is_the_scenes_evaluation_at_the_current_or_given_frame(doc):
    doc.set_current_frame(12.5)
    for frame, poses in ((12.5, doc.world_poses()), (30.0, doc.world_poses(30.0))):
        expected = doc.scene.evaluate(frame)
        assert poses.keys() == expected.keys()
        for name, (position, q) in expected.items():
            np.testing.assert_array_equal(poses[name][0], position)
            assert poses[name][1] == q
    assert doc.world_poses(0.0).keys() == doc.scene.evaluate(0.0).keys()  # 0 is not "current"
    np.testing.assert_array_equal(
        doc.world_poses(0.0)["ball"][0], doc.scene.evaluate(0.0)["ball"][0]
    )


def test_world_poses_is_evaluated_once_per_frame_and_change(doc, monkeypatch):
    calls = []
    world_state = doc.scene.world_state
    monkeypatch.setattr(
        doc.scene,
        "world_state",
        lambda f, previous=None, changed=(): calls.append(f) or world_state(f, previous, changed),
    )
    doc.world_poses()
    doc.world_poses()
    doc.world_poses(doc.current_frame)
    assert calls == [1.0]
    doc.world_poses(2.0)
    assert calls == [1.0, 2.0]
    doc.set_selected_object("ball")  # selection is not a scene change
    doc.world_poses(2.0)
    assert calls == [1.0, 2.0]


def test_local_position_and_keyed_value_follow_frames_edits_undo_and_new_scenes(doc):
    def fresh():
        ball = doc.scene.objects["ball"]
        frame = doc.current_frame
        return ball.local_position(frame), float(ball.tracks["x"].evaluate(frame))

    def shown():
        return doc.local_position("ball"), doc.keyed_value("ball", "x")

    def same():
        (place, x), (expected_place, expected_x) = shown(), fresh()
        np.testing.assert_array_equal(place, expected_place)
        assert x == expected_x

    doc.set_current_frame(10.0)
    same()
    before = shown()
    doc.set_current_frame(11.0)
    same()
    assert shown()[1] != before[1]
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    edit.apply(lambda t: t.move_keys([1], 0.0, 5.0))
    same()  # a live step is announced: not the value before it
    edit.apply(lambda t: t.move_keys([1], 0.0, 2.0))
    same()
    edit.commit()
    doc.undo()
    same()
    doc.new_scene(build_scene())
    same()


def test_an_object_called_local_keeps_its_keyed_values_apart_from_another_objects_place():
    """The remembered values of an object "local"'s track x and of an object "x"'s place are
    two (they once shared a key: the place of "x" read back as local.x's value)."""
    scene = Scene(
        frame_range=(1.0, 10.0),
        objects=[
            SceneObject("local", tracks={"x": Track.from_keys([1.0, 10.0], [7.0, 7.0])}),
            SceneObject("x", tracks={"y": Track.from_keys([1.0, 10.0], [2.0, 2.0])}),
        ],
    )
    document = Document(scene)
    try:
        assert document.keyed_value("local", "x") == 7.0
        np.testing.assert_array_equal(document.local_position("x"), [0.0, 2.0, 0.0])
        assert document.keyed_value("local", "x") == 7.0
    finally:
        document.deleteLater()


def _moved_key(track: Track) -> TrackEdit:
    return track.move_keys([1], 0.0, 1.0)


def test_a_keyed_value_is_kept_through_edits_of_other_tracks_and_paths(doc, monkeypatch):
    """``keyed_value`` remembers a track's value at the current frame until that track (or its
    object's channels, the settings, the arrangement) changes; what it shows after every kind
    of edit, and its undo, is the track's value then."""
    doc.set_current_frame(12.0)
    evaluated: list[int] = []
    evaluate = Track.evaluate

    def counted(self, at, *args, **kwargs):
        evaluated.append(id(self))
        return evaluate(self, at, *args, **kwargs)

    monkeypatch.setattr(Track, "evaluate", counted)

    def shown_after(edit) -> bool:
        """Apply edit, check the shown x against the track's, undo, check again; whether the
        value was evaluated again after the edit."""
        doc.keyed_value("ball", "x")
        evaluated.clear()
        edit()
        x = doc.keyed_value("ball", "x")
        again = bool(evaluated)
        assert x == float(evaluate(doc.scene.objects["ball"].tracks["x"], 12.0))
        doc.undo()
        assert doc.keyed_value("ball", "x") == float(evaluate(doc.track("ball", "x"), 12.0))
        return again

    assert not shown_after(lambda: doc.move_path_point("cart", 1, [3.0, 1.0, 0.0]))
    assert not shown_after(lambda: doc.apply_edit("Key y", "ball", _moved_key, "y"))
    assert shown_after(lambda: doc.apply_edit("Key x", "ball", _moved_key, "x"))
    assert shown_after(
        lambda: doc.apply_edit(
            "Replace x", "ball", lambda o: o.set_track("x", Track.from_keys([1, 20], [7.0, 8.0]))
        )
    )
    assert shown_after(lambda: doc.apply_edit("Remove y", "ball", lambda o: o.remove_track("y")))
    assert shown_after(lambda: doc.set_fps(30.0))


def test_while_playing_local_position_and_keyed_value_are_evaluated_for_the_planned_frames(
    doc, monkeypatch
):
    """Playback plans frames 11…40 at frame 10: the ball's place and x track are evaluated for
    the planned frames in one pass each, not once a frame, to a single frame's evaluation's
    values; an edit while playing is shown at the next frame."""
    ball = doc.scene.objects["ball"]
    track = ball.tracks["x"]
    frames = [float(f) for f in range(11, 41)]
    places = [ball.local_position(f) for f in frames]
    xs = [float(track.evaluate(f)) for f in frames]
    sizes: list[int] = []
    evaluate = type(track).evaluate

    def counted(self, at, *args, **kwargs):
        sizes.append(int(np.size(at)))
        return evaluate(self, at, *args, **kwargs)

    monkeypatch.setattr(type(track), "evaluate", counted)
    doc.set_current_frame(10.0)
    doc.plan_poses(frames)
    for frame, place, x in zip(frames, places, xs, strict=True):
        doc.set_current_frame(frame)
        np.testing.assert_allclose(doc.local_position("ball"), place, rtol=1e-12, atol=1e-12)
        assert doc.keyed_value("ball", "x") == pytest.approx(x, rel=1e-12, abs=1e-12)
    assert sizes and set(sizes) == {len(frames)}  # tracks evaluated once, for every frame planned
    monkeypatch.undo()
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    edit.apply(lambda t: t.move_keys([1], 0.0, 5.0))
    edit.commit()
    moved = doc.scene.objects["ball"]
    doc.set_current_frame(12.0)  # planned before the edit: evaluated again, with it
    np.testing.assert_allclose(doc.local_position("ball"), moved.local_position(12.0), atol=1e-12)
    assert doc.keyed_value("ball", "x") == pytest.approx(float(moved.tracks["x"].evaluate(12.0)))


def test_world_poses_after_an_edit_re_evaluates_only_what_changed(doc, monkeypatch):
    doc.set_current_frame(10.0)
    doc.world_poses()
    calls = []
    world_state = doc.scene.world_state
    monkeypatch.setattr(
        doc.scene,
        "world_state",
        lambda f, previous=None, changed=(): (
            calls.append((f, previous is not None, set(changed)))
            or world_state(f, previous, changed)
        ),
    )
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    edit.apply(lambda t: t.move_keys([1], 0.0, 5.0))
    poses = doc.world_poses()
    edit.commit()
    assert calls == [(10.0, True, {"ball"})]
    for name, (position, q) in doc.scene.evaluate(10.0).items():
        np.testing.assert_array_equal(poses[name][0], position)
        assert poses[name][1] == q
    calls.clear()
    doc.set_fps(30.0)  # a settings change: everything again
    doc.world_poses()
    doc.set_current_frame(11.0)  # another frame: everything again
    doc.world_poses()
    assert calls == [(10.0, False, set()), (11.0, False, set())]


def test_world_poses_follows_edits_undo_redo_live_edits_and_new_scenes(doc):
    doc.set_current_frame(10.0)
    assert ball_x(doc) == 2.0
    doc.insert_key("ball", "x", 10.0, 7.0)  # a one-shot edit replaces the key's value
    assert ball_x(doc) == 7.0
    doc.undo()
    assert ball_x(doc) == 2.0
    doc.redo()
    assert ball_x(doc) == 7.0
    edit = doc.begin_edit("Move 1 key", "ball", "x")
    for value in (1.0, 3.0):
        edit.apply(lambda t, v=value: t.move_keys([1], 0.0, v - 7.0))
        assert ball_x(doc) == value
    edit.cancel()
    assert ball_x(doc) == 7.0
    doc.set_fps(30.0)
    assert ball_x(doc) == 7.0
    scene = Scene(objects=[SceneObject("ball", tracks={"x": Track.from_keys([1, 20], [5.0, 5.0])})])
    doc.new_scene(scene)
    assert ball_x(doc, 10.0) == 5.0
    assert doc.world_poses().keys() == {"ball"}


def test_path_motion_names_the_object_moved_along_a_path_or_none():
    from pathlib import Path

    from core.scene import Scene
    from core.timing import PathMotion

    scene = Scene.load(Path(__file__).parents[2] / "resources" / "examples" / "showcase.json")
    document = Document(scene)
    assert isinstance(document.path_motion("glider"), PathMotion)
    assert document.path_motion("no such object") is None
    assert document.path_motion(None) is None


# --- every edit: one undo step, exact undo and redo of the model and the selection -------------

SELECTED = {("ball", "x"): {1, 3}, ("ball", "y"): {1}, ("drone", "bank"): {0}}


def _clipboard(document: Document):
    return document.track("ball", "x").copy_keys([1, 2])


def _live_keys(document: Document) -> None:
    edit = document.begin_keys_edit("Move 2 keys", [("ball", "x"), ("ball", "y")])
    for step in (1.0, 2.0):
        edit.apply(
            lambda tracks, s=step: {
                ("ball", "x"): tracks["ball", "x"].move_keys([1], 12.0 * s, 0.5),
                ("ball", "y"): tracks["ball", "y"].move_keys([1], -2.0 * s, 1.0),
            }
        )
    edit.commit()


def _live_object(document: Document) -> None:
    edit = document.begin_edit("Move path point", "cart")
    for y in (1.0, 2.0):
        edit.apply(lambda o, y=y: set_path_point(o, 2, [3.0, 4.0 + y, 0.0]))
    edit.commit()


EDITS = {
    "set_look": lambda d: d.set_look("ball", colour="#ff0000", size=2.0),
    "set_fov": lambda d: d.set_fov(22.0),
    "set_camera_clip": lambda d: d.set_camera_clip(0.5, 80.0),
    "insert_keys": lambda d: d.insert_keys([("ball", "x"), ("drone", "bank")], 12.0),
    "insert_key": lambda d: d.insert_key("ball", "y", 7.0),
    "insert_key_new_channel": lambda d: d.insert_key("cart", "bank", 3.0, 10.0),
    "delete_keys": lambda d: d.delete_keys({("ball", "x"): [0, 1], ("ball", "y"): [1]}),
    "move_keys": lambda d: d.move_keys({("ball", "x"): [1]}, 15.0, 1.0),
    "set_interpolation": lambda d: d.set_interpolation({("ball", "x"): [1, 2]}, "back-out"),
    "set_tangent": lambda d: d.set_tangent({("ball", "x"): [1], ("ball", "y"): [0]}, "flat"),
    "set_extrapolation": lambda d: d.set_extrapolation([("ball", "x"), ("ball", "y")], "cycle"),
    "set_smoothing": lambda d: d.set_smoothing([("ball", "x")], "continuous-acceleration"),
    "flatten_handles": lambda d: d.flatten_handles({("ball", "x"): [1], ("ball", "y"): [0]}),
    "equalize_handles": lambda d: d.equalize_handles({("ball", "x"): [0, 1]}),
    "replace_tracks": lambda d: d.replace_tracks(
        "Swap buffer curves", {("ball", "x"): d.track("ball", "y").copy()}
    ),
    "paste": lambda d: d.paste(
        {("ball", "y"): (_clipboard(d), 40.0), ("drone", "bank"): (_clipboard(d), 5.0)}
    ),
    "paste_keys": lambda d: d.paste_keys("ball", "x", _clipboard(d), 21.0),
    "set_frame_range": lambda d: d.set_frame_range(0.0, 60.0),
    "set_fps": lambda d: d.set_fps(30.0),
    "add_marker": lambda d: d.add_marker(12.0, "contact"),
    "set_preview_range": lambda d: d.set_preview_range((5.0, 20.0)),
    "set_render_settings": lambda d: d.set_render_settings(
        RenderSettings(width=640, height=480, background="#000000", grid=False)
    ),
    "move_path_point": lambda d: d.move_path_point("drone", 1, [4.0, 3.0, 0.0]),
    "add_path_point": lambda d: d.add_path_point("cart", 2, [3.0, 2.0, 0.0]),
    "delete_path_point": lambda d: d.delete_path_point("cart", 1),
    "set_timing": lambda d: d.set_timing("shuttle", EaseTiming("linear", 1, 40)),
    "draw_path": lambda d: d.draw_path("ball", "linear", [(0.0, 0.0, 0.0), (1.0, 2.0, 3.0)]),
    "set_path_kind": lambda d: d.set_path_kind("cart", "bezier-chain"),
    "remove_path": lambda d: d.remove_path("drone"),
    "set_orientation": lambda d: d.set_orientation("ball", LookAtOrientation("drone")),
    "add_bank_track": lambda d: d.add_bank_track("cart"),
    "set_shape": lambda d: d.set_shape(
        "ball", ShapeKeys([1, 9], [Shape([[0, 0], [1, 0]]), Shape([[0, 1], [2, 2], [3, 1]])])
    ),
    "apply_edit": lambda d: d.apply_edit("Set fov", "camera", lambda cam: cam.set_fov(20.0)),
    "begin_keys_edit": _live_keys,
    "begin_edit": _live_object,
    "add_object": lambda d: d.add_object("ball", parent="drone"),
    "duplicate_objects": lambda d: d.duplicate_objects(["ball", "comet"], animation=False),
    "duplicate_object": lambda d: d.duplicate_object("drone"),
    "delete_objects": lambda d: d.delete_objects(["camera", "cart"]),
    "rename_object": lambda d: d.rename_object("ball", "sphere"),
    "reparent_object": lambda d: d.reparent_object("cart", "drone"),
    "reorder_object": lambda d: d.reorder_object("comet", 0),
    "move_objects": lambda d: d.move_objects(["cart", "shuttle"], "drone", 0),
    "set_expression": lambda d: d.set_expression("ball", "x", "ball.y * 2 + sin(frame / 4)"),
    "add_expression_channel": lambda d: d.add_expression_channel("drone", "lift", "ball.y + 1"),
    "delete_channel": lambda d: d.delete_channel("ball", "scale"),
    "delete_keys_emptying_a_track": lambda d: d.delete_keys(
        {("ball", "scale"): [0, 1], ("ball", "x"): [1], ("drone", "bank"): [0]}
    ),
}
EDITS["set_channel_value"] = lambda d: d.set_channel_value("cart", "glow", 0.5)
EDITS["add_shape"] = lambda d: d.add_shape("ball", parent="drone")
EDITS["key_pending"] = lambda d: (d.set_pending({("ball", "x"): 3.0}), d.key_pending())
EDITS_TESTED_ALONE = {"add_camera", "convert_to_keys", "rename_channel", "set_easing", "run_script"}
EDITS_TESTED_ALONE |= {"set_rotation_key", "insert_rotation_key", "delete_rotation_key"}
EDITS_TESTED_ALONE |= {"rename_marker", "move_marker", "delete_marker"}  # test_timeline_settings
EDITS_TESTED_ALONE |= {"finish_script"}  # run_script's second half, as the Script dock runs it
"""Edits that need a scene of their own (tested below, in test_channel_operations, or run_script
and finish_script in tests/app/test_script_dock.py; one undo step each too)."""

NOT_EDITS = {
    "scene",
    "undo_limit",
    "history",
    "set_undo_limit",
    "undo_stack",
    "file_path",
    "modified",
    "current_frame",
    "world_poses",
    "local_position",
    "keyed_value",
    "plan_poses",
    "set_current_frame",
    "selected_object",
    "selected_objects",
    "active_node",
    "set_selected_object",
    "set_selected_objects",
    "selected_keys",
    "set_selected_keys",
    "selected_handles",
    "set_selected_handles",
    "set_selection",
    "is_locked",
    "locked_tracks",
    "set_locked",
    "scene_object",
    "path_motion",
    "track",
    "new_scene",
    "open_file",
    "open_scene",
    "recover",
    "save_file",
    "undo",
    "redo",
    "end_live_edits",
    "put_states",
    "announce",
    "edit_changed",
    "edit_ended",
    "push",
    "active_channel",
    "set_active_channel",
    "activeChannelChanged",
    "is_builtin_channel",
    "auto_key",
    "set_auto_key",
    "pending",
    "pending_orientations",
    "has_pending",
    "set_pending",
    "revert_pending",
    "keyed_orientation",
    "euler_order",
    "set_euler_order",
    "selected_rotation_key",
    "set_selected_rotation_key",
    "rotation_key_angles",
    "rotationViewChanged",
    "showing_unkeyed",
    "channel_value",
    "prepare_script",
}
"""Public Document members that are not edits (queries, selection, files, the hosts' side)."""


def test_every_public_document_method_is_an_edit_tested_below_or_named_as_not_one():
    public = {
        name
        for name, value in vars(Document).items()
        if not name.startswith("_") and (callable(value) or isinstance(value, property))
    }
    public -= {"sceneReplaced", "changed", "selectionChanged", "currentFrameChanged"}
    public -= {"modifiedChanged", "pathChanged", "locksChanged", "staticMetaObject"}
    public -= {"autoKeyChanged", "pendingChanged"}
    covered = {name.removesuffix("_new_channel") for name in EDITS} | NOT_EDITS
    covered |= EDITS_TESTED_ALONE
    assert public - covered == set(), "a new Document method: add it to EDITS or NOT_EDITS"


@pytest.mark.parametrize("name", sorted(EDITS))
def test_every_edit_is_one_step_that_undo_and_redo_restore_with_its_selection(doc, name):
    doc.set_selected_keys(SELECTED)
    before, selection_before = state(doc), doc.selected_keys
    EDITS[name](doc)
    after, selection_after = state(doc), doc.selected_keys
    assert after != before, f"{name} changed nothing"
    assert doc.undo_stack.count() == 1 and doc.modified
    for _ in range(2):
        doc.undo()
        assert state(doc) == before
        assert doc.selected_keys == selection_before
        doc.redo()
        assert state(doc) == after
        assert doc.selected_keys == selection_after


def test_set_easing_is_one_step_that_undo_and_redo_restore_with_its_selection(qapp):
    eased = Track.from_keys([1.0, 5.0, 9.0], [0.0, 2.0, 1.0], interpolation="quad-in")
    doc = Document(Scene(objects=[SceneObject("ball", tracks={"x": eased})]))
    doc.set_selected_keys({("ball", "x"): {0, 1}})
    before, selection = doc.track("ball", "x").copy(), doc.selected_keys
    doc.set_easing(selection, "in-out")
    after = doc.track("ball", "x").copy()
    assert after.interpolations == ("quad-in-out", "quad-in-out", "quad-in")
    assert doc.undo_stack.count() == 1 and doc.modified
    for _ in range(2):
        doc.undo()
        assert doc.track("ball", "x") == before and doc.selected_keys == selection
        doc.redo()
        assert doc.track("ball", "x") == after and doc.selected_keys == selection


def test_the_undo_limit_applies_now_on_an_empty_stack_or_from_the_next_open(doc, tmp_path):
    doc.set_undo_limit(2)
    for frame in (3.0, 4.0, 5.0):
        doc.insert_key("ball", "x", frame)
    assert doc.undo_stack.count() == 2 and doc.undo_limit == 2
    doc.set_undo_limit(1)  # steps on the stack: kept as they are until the next new/open
    assert doc.undo_stack.undoLimit() == 2
    doc.new_scene(build_scene())
    assert doc.undo_stack.undoLimit() == 1
    with pytest.raises(ValueError, match="limit: expected an integer ≥ 0"):
        doc.set_undo_limit(-1)


def test_an_object_drag_keeps_its_tracks_as_the_same_objects(doc):
    track = doc.track("drone", "bank")
    edit = doc.begin_edit("Move path point", "drone")
    for y in (1.0, 2.0):
        edit.apply(lambda o, y=y: set_path_point(o, 1, [4.0, 2.0 + y, 0.0]))
    edit.commit()
    doc.undo()
    doc.redo()
    assert doc.track("drone", "bank") is track


def _replayed(doc: Document) -> dict:
    history = doc.history()
    base = copy.deepcopy(history.base)
    for command in history.steps[: history.index]:
        command.apply_to(base, after=True)
    return scene_to_dict(base)


def test_the_history_replays_from_its_base_to_the_scene_also_past_the_undo_limit():
    doc = Document(build_scene(), undo_limit=3)
    original = state(doc)
    edits = [
        lambda: doc.insert_key("ball", "x", 14.0),
        lambda: doc.move_path_point("cart", 1, [3.0, 1.0, 0.0]),
        lambda: doc.set_fps(30.0),
        lambda: doc.delete_keys({("ball", "y"): [1]}),
        lambda: doc.set_timing("shuttle", EaseTiming("linear", 1, 40)),
    ]
    for edit in edits:
        edit()
        assert _replayed(doc) == state(doc)
    history = doc.history()
    assert len(history.steps) == 3 and history.index == 3 and history.clean == -1
    assert scene_to_dict(history.base) != original  # the base moved past the two dropped
    assert history.base_serial == Document(build_scene()).history().base_serial + 2
    doc.undo()
    assert _replayed(doc) == state(doc)
    doc.insert_key("ball", "x", 3.0)  # a push after an undo drops the undone step
    assert len(doc.history().steps) == 3 and _replayed(doc) == state(doc)


# --- object operations ---------------------------------------------------------------------


def test_rename_object_is_one_step_that_children_targets_selection_and_locks_follow(doc, rec):
    doc.set_selected_objects(["drone", "ball"])
    doc.set_selected_keys({("ball", "x"): [1]})
    doc.set_locked("ball", "y", True)
    doc.add_object("kid", parent="ball")
    doc.set_selected_objects(["drone", "ball"])
    rec.clear()
    doc.rename_object("ball", "sphere")
    assert undo_texts(doc)[-1] == "Rename 'ball' to 'sphere'"
    assert next(iter(doc.scene.objects)) == "sphere"
    assert doc.scene.objects["kid"].parent == "sphere"
    assert doc.scene.objects["comet"].look_at_target == "sphere"
    assert doc.scene.camera is not None and doc.scene.camera.look_at_target == "sphere"
    assert doc.selected_objects == ("drone", "sphere") and doc.selected_object == "sphere"
    assert doc.selected_keys == {("sphere", "x"): frozenset({1})}
    assert doc.locked_tracks == {("sphere", "y")}
    (change,) = rec.changes
    assert change.structure is not None and dict(change.structure.renamed) == {"ball": "sphere"}
    assert {"ball", "sphere", "kid", "comet", "camera"} <= set(change.objects)
    doc.undo()
    assert "ball" in doc.scene.objects and doc.scene.objects["kid"].parent == "ball"
    assert doc.selected_objects == ("drone", "ball") and doc.locked_tracks == {("ball", "y")}
    assert doc.selected_keys == {("ball", "x"): frozenset({1})}


def test_rename_object_refuses_a_taken_name_and_pushes_nothing(doc):
    with pytest.raises(ValueError, match="new: the name 'drone' is already taken"):
        doc.rename_object("ball", "drone")
    doc.rename_object("ball", "ball")  # the same name: nothing to undo
    assert doc.undo_stack.count() == 0 and "ball" in doc.scene.objects


def test_added_and_duplicated_objects_are_selected_and_named_after_their_originals(doc):
    assert doc.add_object() == "object" and doc.selected_objects == ("object",)
    assert doc.add_object() == "object.001"
    assert doc.duplicate_objects(["ball", "drone"]) == ["ball.001", "drone.001"]
    assert doc.selected_objects == ("ball.001", "drone.001")
    assert undo_texts(doc) == ["Add object", "Add object", "Duplicate 2 objects"]
    doc.undo()
    assert doc.selected_objects == () and "ball.001" not in doc.scene.objects


def test_add_camera_is_one_step_and_refused_while_the_scene_has_one(doc):
    with pytest.raises(ValueError, match="the scene has a camera already"):
        doc.add_camera()
    doc.delete_objects(["camera"])
    before = state(doc)
    assert doc.add_camera("eye") == "eye" and doc.selected_object == "eye"
    after = state(doc)
    assert undo_texts(doc) == ["Delete 1 object", "Add camera"]
    check_undo_redo(doc, before, after)


def test_reparent_and_delete_keep_the_world_pose_at_the_current_frame(doc):
    doc.set_current_frame(17.0)
    before = doc.world_poses()
    doc.reparent_object("cart", "drone")
    doc.reparent_object("ball", "cart")
    assert undo_texts(doc) == ["Parent 'cart' to 'drone'", "Parent 'ball' to 'cart'"]
    doc.delete_objects(["cart"], children="keep")
    assert doc.scene.objects["ball"].parent == "drone"
    after = doc.world_poses()
    for name in ("ball", "drone"):
        assert np.allclose(after[name][0], before[name][0], atol=1e-9)
        assert abs(abs(after[name][1].dot(before[name][1])) - 1.0) < 1e-12
    doc.reparent_object("ball", None)
    assert undo_texts(doc)[-1] == "Clear parent of 'ball'"
    assert np.allclose(doc.world_poses()["ball"][0], before["ball"][0], atol=1e-9)


def test_deleting_a_looked_at_object_is_refused_with_the_reason(doc):
    with pytest.raises(ValueError, match="'comet' looks at 'ball'"):
        doc.delete_objects(["ball"])
    assert doc.undo_stack.count() == 0


def test_an_organising_edit_commits_an_open_drag_first(doc):
    edit = doc.begin_edit("Move path point", "drone")
    edit.apply(lambda o: set_path_point(o, 1, [4.0, 3.0, 0.0]))
    doc.rename_object("drone", "quad")
    assert not edit.active
    assert undo_texts(doc) == ["Move path point", "Rename 'drone' to 'quad'"]
    assert doc.scene.objects["quad"].position.path.points[1].tolist() == [4.0, 3.0, 0.0]


def test_deleting_every_key_of_a_track_removes_its_channel_in_one_step(doc, rec):
    doc.set_selected_keys({("ball", "scale"): [0, 1], ("ball", "x"): [1, 3], ("ball", "y"): [0]})
    rec.clear()
    doc.delete_keys({("ball", "scale"): [0, 1], ("ball", "x"): [1]})
    ball = doc.scene.objects["ball"]
    assert "scale" not in ball.tracks and list(ball.tracks["x"].frames) == [1.0, 20.0, 30.0]
    assert undo_texts(doc) == ["Delete 3 keys"]
    assert doc.selected_keys == {("ball", "x"): frozenset({2}), ("ball", "y"): frozenset({0})}
    (change,) = rec.changes
    assert "channels" in change.parts("ball") and change.track("ball", "scale").count == 0
    doc.undo()
    assert len(doc.scene.objects["ball"].tracks["scale"]) == 2
    assert doc.selected_keys[("ball", "scale")] == frozenset({0, 1})
    doc.set_locked("ball", "y", True)
    with pytest.raises(ValueError, match=r"ball\.y is locked"):
        doc.delete_keys({("ball", "y"): [0, 1, 2]})
    assert "y" in doc.scene.objects["ball"].tracks


def test_a_key_in_a_cyclic_repeat_goes_inside_the_cycle_unless_asked_otherwise(qtbot):
    doc = Document(
        load_scene(Path(__file__).resolve().parents[2] / "resources/examples/showcase.json")
    )
    flap = doc.scene.objects["glider"].tracks["wing_flap"]  # keys 1, 7, 13; cycles
    index = doc.insert_key("glider", "wing_flap", 20.0, 0.5)
    assert flap.frame_range == (1.0, 13.0) and float(flap.frames[index]) == 8.0
    assert float(flap.evaluate(20.0)) == 0.5
    doc.insert_key("glider", "wing_flap", 20.0, 0.5, cycle_aware=False)
    assert flap.frame_range == (1.0, 20.0)
    doc.deleteLater()


def test_the_shared_poses_follow_every_object_operation_undo_and_redo(doc):
    doc.set_current_frame(21.0)
    doc.world_poses()  # cached: later edits re-evaluate only what they touched

    def same():
        fresh = doc.scene.evaluate(21.0)
        cached = doc.world_poses()
        assert set(cached) == set(fresh)
        for name, (p, q) in fresh.items():
            assert np.array_equal(cached[name][0], p) and cached[name][1] == q, name

    steps = [
        lambda: doc.add_object("kid", parent="ball"),
        lambda: doc.rename_object("ball", "sphere"),
        lambda: doc.reparent_object("cart", "sphere"),
        lambda: doc.add_object("rotor", parent="drone"),
        lambda: doc.duplicate_objects(["cart"], animation=False),
        lambda: doc.delete_objects(["drone"], children="keep"),
        lambda: doc.reparent_object("cart", None),
        lambda: doc.delete_keys({("sphere", "scale"): [0, 1]}),
    ]
    for step in steps:
        step()
        same()
    for _ in steps:
        doc.undo()
        same()
    for _ in steps:
        doc.redo()
        same()


def test_handle_selection_is_checked_and_follows_its_keys_through_edits(doc):
    x = doc.track("ball", "x")
    count = len(x)
    with pytest.raises(ValueError, match="handle side"):
        doc.set_selected_handles({("ball", "x"): [(0, "up")]})
    with pytest.raises(ValueError, match="handle index"):
        doc.set_selected_handles({("ball", "x"): [(count, "left")]})
    with pytest.raises(ValueError, match="key index, side"):
        doc.set_selected_handles({("ball", "x"): [0]})
    doc.set_selection({("ball", "x"): [0]}, {("ball", "x"): [(1, "left"), (2, "right")]})
    assert doc.selected_keys == {("ball", "x"): frozenset({0})}
    assert doc.selected_handles == {("ball", "x"): frozenset({(1, "left"), (2, "right")})}
    # key 1 moves past key 2: its handle follows it to index 2, key 2's to index 1
    gap = float(x.frames[2] - x.frames[1])
    doc.move_keys({("ball", "x"): [1]}, gap + 1.0, 0.0)
    assert doc.selected_handles == {("ball", "x"): frozenset({(2, "left"), (1, "right")})}
    doc.delete_keys({("ball", "x"): [2]})
    assert doc.selected_handles == {("ball", "x"): frozenset({(1, "right")})}
    doc.new_scene(build_scene())
    assert doc.selected_handles == {}


def test_renaming_an_object_an_expression_reads_rewrites_it_and_undo_puts_it_back(doc):
    doc.apply_edit("Clear x", "ball", lambda o: o.remove_track("x"))
    assert doc.set_expression("ball", "x", "cart.world.x + 1")
    before = state(doc)
    doc.rename_object("cart", "wagon")
    assert doc.scene.objects["ball"].expressions["x"].text == "wagon.world.x + 1"
    doc.undo()
    assert state(doc) == before
    assert doc.scene.objects["ball"].expressions["x"].text == "cart.world.x + 1"
