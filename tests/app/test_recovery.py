"""Autosave and recovery: unsaved work comes back after a crash, with its undo history.

The oracle is the document itself: the recovered scene equals the one at the last autosave, bit
for bit (the scene file's form of it), and undoing every recovered step gives back the scene the
session started from, redoing them the recovered one again. The kill test runs an editor in a
child process, SIGKILLs it, and recovers what it left.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from app.autosave import Autosaver, RecoveryDialog, recover_into, recovery_text
from app.document import Document
from app.preferences import Preferences
from app.recovery import RecoveryWriter, find_recoveries
from core.render import RenderSettings
from core.scene import Marker
from core.scene_io import load_scene, scene_to_dict
from core.timing import EaseTiming
from tests import kill_editor
from tests.app.test_document import build_scene, set_path_point

ROOT = Path(__file__).resolve().parents[2]
SHOWCASE = ROOT / "resources" / "examples" / "showcase.json"


def _edit_a_lot(doc: Document) -> None:
    doc.insert_key("ball", "x", 14.0)
    doc.move_keys({("ball", "y"): [1]}, 3.0, 1.0)
    doc.move_path_point("cart", 1, [3.0, 1.0, 0.0])
    doc.set_timing("shuttle", EaseTiming("linear", 1, 40))
    doc.insert_key("drone", "z", 5.0, 2.0)  # a new channel
    doc.set_render_settings(RenderSettings(width=640, height=360, ticks=False))
    doc.set_fps(30.0)
    edit = doc.begin_edit("Move path point", "drone")
    for y in (1.0, 2.0):
        edit.apply(lambda o, y=y: set_path_point(o, 1, [4.0, 2.0 + y, 0.0]))
    edit.commit()
    doc.undo()
    doc.undo()
    doc.set_selected_keys({("ball", "x"): [0, 2]})
    doc.delete_keys({("ball", "x"): [0]})  # a push after undos drops the two undone steps


def _recovered(tmp_path: Path, doc: Document, title: str = "scene") -> Document:
    writer = RecoveryWriter(tmp_path)
    writer.write(doc, title)
    writer.wait()
    assert writer.last_error is None
    (info,) = find_recoveries(tmp_path)
    again = Document()
    recover_into(again, info)
    assert not info.folder.exists()  # recovered: this session keeps its own from now on
    return again


def test_recovered_work_is_the_same_scene_and_its_history_undoes_step_by_step(qtbot, tmp_path):
    doc = Document(build_scene())
    start = scene_to_dict(doc.scene)
    _edit_a_lot(doc)
    again = _recovered(tmp_path, doc)
    assert scene_to_dict(again.scene) == scene_to_dict(doc.scene)
    assert again.scene.render == RenderSettings(width=640, height=360, ticks=False)
    assert again.selected_keys == doc.selected_keys and again.modified
    texts = [doc.undo_stack.text(i) for i in range(doc.undo_stack.count())]
    assert [again.undo_stack.text(i) for i in range(again.undo_stack.count())] == texts
    states = []
    while doc.undo_stack.canUndo():
        doc.undo()
        again.undo()
        assert scene_to_dict(again.scene) == scene_to_dict(doc.scene)
        assert again.selected_keys == doc.selected_keys
        states.append(scene_to_dict(again.scene))
    assert scene_to_dict(again.scene) == start
    while again.undo_stack.canRedo():
        again.redo()
        doc.redo()
        assert scene_to_dict(again.scene) == scene_to_dict(doc.scene)


def test_the_undo_index_the_clean_state_and_the_file_come_back(qtbot, tmp_path):
    doc = Document(build_scene())
    path = tmp_path / "saved.json"
    doc.insert_key("ball", "x", 14.0)
    doc.save_file(path)
    doc.insert_key("ball", "x", 15.0)
    doc.insert_key("ball", "x", 16.0)
    doc.undo()  # one step redo-able at the crash
    again = _recovered(tmp_path / "recovery", doc, "saved.json")
    assert again.file_path == path
    assert again.undo_stack.index() == doc.undo_stack.index() == 2
    assert again.undo_stack.count() == 3 and again.undo_stack.cleanIndex() == 1
    assert scene_to_dict(again.scene) == scene_to_dict(doc.scene)
    again.undo()
    assert not again.modified  # back at the saved state
    again.redo()
    again.redo()
    doc.redo()
    assert scene_to_dict(again.scene) == scene_to_dict(doc.scene)


def test_the_writer_writes_a_step_once_and_shares_track_files(qtbot, tmp_path):
    doc = Document(load_scene(SHOWCASE))
    writer = RecoveryWriter(tmp_path)
    doc.move_path_point("glider", 1, [0.0, 1.0, 0.0])  # an object step: its tracks go along
    writer.write(doc, "showcase")
    writer.wait()
    files = {p.name: p.stat().st_mtime_ns for p in writer.path.iterdir()}
    base_tracks = sum(len(o.tracks) for o in doc.scene.nodes())
    glider_tracks = len(doc.scene.objects["glider"].tracks)
    # the glider's tracks are the base's columns, before and after: no file of their own
    assert sum(name.startswith("t-") for name in files) == base_tracks
    assert glider_tracks > 0
    doc.insert_key("glider", "bank", 30.0)
    writer.write(doc, "showcase")
    writer.wait()
    after = {p.name: p.stat().st_mtime_ns for p in writer.path.iterdir()}
    assert all(after[name] == stamp for name, stamp in files.items() if name != "manifest.json")
    assert len(after) == len(files) + 1  # the new step's delta
    doc.undo()
    doc.insert_key("glider", "bank", 50.0)  # the undone step's file goes with it
    writer.write(doc, "showcase")
    writer.wait()
    names = {p.name for p in writer.path.iterdir()}
    assert len(names) == len(files) + 1 and names != set(after)


def test_the_autosaver_writes_only_what_is_new_and_clears_after_a_save(qtbot, tmp_path):
    doc = Document(build_scene())
    saver = Autosaver(doc, lambda: "scene", Preferences(autosave_seconds=5), folder=tmp_path)
    assert saver.active and not saver.tick()  # nothing unsaved
    doc.insert_key("ball", "x", 14.0)
    assert saver.tick() and not saver.tick()  # the same work: nothing new to write
    saver.writer.wait()
    assert (saver.writer.path / "manifest.json").exists()
    doc.save_file(tmp_path / "saved.json")
    assert not saver.writer.path.exists()  # clean: the recovery folder goes
    saver.set_preferences(Preferences(autosave=False))
    assert not saver.active


def test_the_recovery_dialog_lists_and_recovers(qtbot, tmp_path):
    doc = Document(build_scene())
    doc.insert_key("ball", "x", 14.0)
    writer = RecoveryWriter(tmp_path)
    writer.write(doc, "ball scene")
    writer.wait()
    found = find_recoveries(tmp_path)
    text = recovery_text(found[0], now=found[0].written + 120.0)
    assert text.startswith("ball scene — ") and "(2 min ago)" in text
    assert "never saved" in text and "1 undo step" in text
    dialog = RecoveryDialog(found)
    qtbot.addWidget(dialog)
    QTimer.singleShot(0, dialog.recover_button.click)
    dialog.exec()
    assert dialog.chosen == found[0]
    dialog = RecoveryDialog(found)
    qtbot.addWidget(dialog)
    QTimer.singleShot(0, dialog.discard_button.click)
    dialog.exec()
    assert dialog.discarded == found and not found[0].folder.exists()


def test_an_editor_killed_mid_session_is_recovered_with_its_history(qtbot, tmp_path):
    """SIGKILL at random moments (between and during autosaves): every time, the recovery folder
    reads back to the scene of an autosave the child announced, and undoes to the file it opened
    (``tests.kill_editor``; its long mode kills 50)."""
    report = kill_editor.run(4, seed=7, folder=tmp_path)
    assert report.failures == [] and report.recovered == report.kills == 4, report.summary()
    assert min(report.steps) >= 1


@pytest.mark.parametrize("seconds", [5])
def test_the_window_autosaves_and_offers_recovery_at_the_next_start(
    qtbot, main_window, tmp_path, monkeypatch, seconds
):
    monkeypatch.setenv("INBETWEENER_RECOVERY", str(tmp_path))
    window = main_window()
    assert window.autosaver is not None
    window.apply_preferences(Preferences(autosave_seconds=seconds))
    window.document.insert_key("glider", "bank", 30.0)
    assert window.autosaver.tick()
    window.autosaver.writer.wait()
    state = scene_to_dict(window.document.scene)
    other = main_window(scene=None)  # the next start, after a crash of the first
    QTimer.singleShot(0, lambda: QApplication.activeModalWidget().recover_button.click())
    assert other.offer_recovery()
    assert scene_to_dict(other.document.scene) == state
    assert other.document.undo_stack.count() == 1 and other.document.modified
    assert "Recovered" in other.statusBar().currentMessage()


def test_a_tracks_smoothing_and_its_change_survive_recovery(qtbot, tmp_path):
    from app.recovery import _delta_arrays, _delta_from_arrays, _track_arrays, _track_from_arrays
    from core.track import Track, TrackDelta

    track = Track.from_keys([0, 4, 5, 12], [0, 3, -1, 2], tangent="auto")
    before = track.copy()
    record = track.set_smoothing("continuous-acceleration")
    assert _track_from_arrays(_track_arrays(track)) == track
    delta = _delta_from_arrays(_delta_arrays(TrackDelta.between(before, track, record)))
    assert delta.smoothing == ("none", "continuous-acceleration")
    undone = track.copy()
    undone.apply_delta(delta, forward=False)
    assert undone == before


def test_a_track_whose_handles_were_never_solved_is_written_as_is_and_comes_back_equal():
    from app.recovery import _track_arrays, _track_from_arrays
    from core.track import Track

    frames = [0.0, 3.0, 4.0, 10.0, 11.0]
    track = Track.from_keys(frames, [0, 2, -1, 5, 4], tangent=["auto", "free", "auto", "natural",
                            "auto-clamped"], left=[[f - 1, 0] for f in frames],
                            right=[[f + 1, 3] for f in frames])  # fmt: skip
    arrays = _track_arrays(track)
    assert not arrays["handles_computed"]  # the writer solved nothing
    again = _track_from_arrays(arrays)
    assert again == track  # both solve their handles now
    solved = _track_arrays(track)
    assert solved["handles_computed"] and _track_from_arrays(solved) == track


def test_organising_steps_and_parent_offsets_survive_recovery(qtbot, tmp_path):
    doc = Document(build_scene())
    start = scene_to_dict(doc.scene)
    doc.set_current_frame(12.0)
    doc.add_object("ball", parent="drone")
    doc.duplicate_objects(["ball", "cart"], animation=False)
    doc.rename_object("ball", "sphere")
    doc.reparent_object("cart", "drone")  # a parent offset keeps its world pose
    doc.delete_objects(["ball.001"], children="keep")
    doc.reorder_object("comet", 0)
    doc.undo()
    again = _recovered(tmp_path, doc)
    assert scene_to_dict(again.scene) == scene_to_dict(doc.scene)
    assert not again.scene.objects["cart"].parent_offset.is_identity
    assert again.undo_stack.index() == doc.undo_stack.index() == 5
    while doc.undo_stack.canUndo():
        doc.undo()
        again.undo()
        assert scene_to_dict(again.scene) == scene_to_dict(doc.scene)
    assert scene_to_dict(again.scene) == start
    while again.undo_stack.canRedo():
        again.redo()
        doc.redo()
        assert scene_to_dict(again.scene) == scene_to_dict(doc.scene)


def test_looks_clips_and_a_script_run_survive_recovery(qtbot, tmp_path):
    doc = Document(build_scene())
    start = scene_to_dict(doc.scene)
    doc.set_look("ball", colour="#e05a47", model="sphere", size=2.0)
    doc.set_camera_clip(0.5, 90.0)
    script = tmp_path / "look.py"
    script.write_text('scene.objects["cart"].set_look(model="box")\nscene.fps = 12\n', "utf-8")
    assert doc.run_script(script)
    again = _recovered(tmp_path / "recovery", doc)
    assert scene_to_dict(again.scene) == scene_to_dict(doc.scene)
    assert again.scene.objects["ball"].model == "sphere" and again.scene.camera.far == 90.0
    while again.undo_stack.canUndo():
        again.undo()
    assert scene_to_dict(again.scene) == start


def test_expression_channels_and_key_shapes_survive_recovery_with_their_steps(qtbot, tmp_path):
    """Object snapshots (an organising step, a channel edit) keep an object's expression
    channels and key shapes: recovered work has them, and undoing step by step gives each back."""
    from core.shape import Shape, ShapeKeys

    doc = Document(build_scene())
    start = scene_to_dict(doc.scene)
    doc.add_expression_channel("ball", "wobble", "0.5*sin(frame/8) + cart.y")
    square = Shape([[0, 0], [1, 0], [1, 1], [0, 1]], closed=True)
    diamond = Shape([[0.5, -0.2], [1.2, 0.5], [0.5, 1.2], [-0.2, 0.5]], closed=True)
    doc.set_shape("ball", ShapeKeys([1, 24], [square, diamond], interpolation="intrinsic"))
    doc.rename_object("ball", "puck")  # an organising step: snapshots of the object
    doc.set_expression("puck", "wobble", "cart.y * 2")
    middle = scene_to_dict(doc.scene)
    again = _recovered(tmp_path / "recovery", doc)
    assert scene_to_dict(again.scene) == middle
    assert again.scene.objects["puck"].expressions["wobble"].text == "cart.y * 2"
    assert again.scene.objects["puck"].shape is not None
    seen = [scene_to_dict(again.scene)]
    while again.undo_stack.canUndo():
        again.undo()
        seen.append(scene_to_dict(again.scene))
    assert seen[-1] == start
    assert any("wobble" in obj.get("tracks", {}) for s in seen for obj in s["objects"])


def test_markers_and_the_preview_range_survive_recovery_with_their_steps(qtbot, tmp_path):
    scene = build_scene()
    scene.markers = [Marker("start", 1.0)]
    doc = Document(scene)
    start = scene_to_dict(doc.scene)
    doc.add_marker(12.0, "contact")
    doc.move_marker("start", 4.0)
    doc.rename_marker("contact", "hit")
    doc.set_preview_range((5.0, 30.0))
    doc.delete_marker("start")
    again = _recovered(tmp_path / "recovery", doc)
    assert again.scene.markers == (Marker("hit", 12.0),)
    assert again.scene.preview_range == (5.0, 30.0)
    texts = [doc.undo_stack.text(i) for i in range(doc.undo_stack.count())]
    assert [again.undo_stack.text(i) for i in range(again.undo_stack.count())] == texts
    while again.undo_stack.canUndo():
        doc.undo()
        again.undo()
        assert again.scene.markers == doc.scene.markers
        assert again.scene.preview_range == doc.scene.preview_range
    assert scene_to_dict(again.scene) == start


def test_a_recovery_step_written_before_markers_were_kept_reads_with_none():
    from app.recovery import _settings_from_form

    render = {"size": [1280, 720]}
    before, after = _settings_from_form([[24, [1, 9], render], [30, [1, 9]]])
    assert before[3:] == ((), None) and after[3:] == ((), None)
    assert after[0] == 30.0 and after[2] == RenderSettings()
