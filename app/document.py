"""The Document: the scene, its undo stack, the selection and the change signals.

It is the only door from the views into core. Views read ``document.scene`` freely but change it
only through the Document: one-shot edits (``insert_key``, ``delete_keys``, ...) or live edits
for drags (``begin_edit`` → ``LiveEdit.apply`` as the mouse moves → ``commit`` on release,
``cancel`` on Esc). Every edit ends as one QUndoCommand of ``app.commands`` with a user-facing
text; undo and redo restore snapshots in place and emit the same precise signals as the edit:
``trackChanged(object, channel)`` for keys, ``objectChanged(object)`` for paths, timings,
orientations and added/removed tracks, ``sceneSettingsChanged`` for fps and frame range.

``modified`` follows the undo stack's clean state: saving marks it clean, new/open clear it.
Objects and tracks are named, never held: views look them up by name after every signal.

The selection is view state kept here so every view agrees: the selected objects (the graph
editor shows all their tracks) with one active object among them (the views that show one object
show it), and the selected keys. Names that leave the scene leave the selection.

Live edits end early when the document needs a consistent state: an undo or redo, new/open
cancel every open edit (the before-state comes back), a new edit of an overlapping target or a
save commits it. An ended edit ignores further ``apply``/``commit``/``cancel`` calls (they
return False), so a view whose drag was interrupted simply stops editing.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Iterable, Mapping
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoStack

from app.commands import (
    ObjectCommand,
    SceneSettingsCommand,
    Selection,
    TrackChange,
    TrackCommand,
    restore_object,
    restore_track,
    snapshot_object,
    snapshot_track,
)
from core import validate
from core.paths import insert_point, move_point, remove_point
from core.scene import SCALE_CHANNEL, Scene, SceneObject, WorldState
from core.scene_io import load_scene, save_scene
from core.timing import EaseTiming, PathMotion
from core.track import INTERPOLATIONS, TANGENT_MODES, KeyClipboard, Track

__all__ = [
    "Document",
    "LiveEdit",
    "insert_path_point",
    "interpolation_label",
    "key_count_text",
    "remove_path_point",
    "set_object_timing",
    "set_path_point",
    "tangent_label",
]

SelectionInput = Mapping[tuple[str, str], Iterable[int]]


# --- user-facing texts -----------------------------------------------------------------------


def key_count_text(verb: str, count: int) -> str:
    """An undo text such as "Move 3 keys" or "Delete 1 key"."""
    return f"{verb} {count} key{'' if count == 1 else 's'}"


def interpolation_label(name: str) -> str:
    """The menu name of an interpolation: "Bézier", "Constant", "Sine In-Out", "Back In"."""
    if name not in INTERPOLATIONS:
        raise ValueError(f"name: expected one of {', '.join(INTERPOLATIONS)}, got {name!r}")
    if name == "bezier":
        return "Bézier"
    family, _, direction = name.partition("-")
    label = family.capitalize()
    if direction:
        label += " " + "-".join(part.capitalize() for part in direction.split("-"))
    return label


def tangent_label(mode: str) -> str:
    """The menu name of a tangent mode: "Auto Clamped", "Natural", "Free"."""
    if mode not in TANGENT_MODES:
        raise ValueError(f"mode: expected one of {', '.join(TANGENT_MODES)}, got {mode!r}")
    return " ".join(part.capitalize() for part in mode.split("-"))


# --- path edits on a SceneObject (usable inside LiveEdit.apply) ------------------------------


def _motion_of(target: SceneObject) -> PathMotion:
    motion = target.position
    if not isinstance(motion, PathMotion):
        raise ValueError(f"obj: object {target.name!r} has no path")
    return motion


def set_path_point(target: SceneObject, index: int, point: Any) -> None:
    """Move path point index of target to point (``core.paths.move_point``), timing kept."""
    motion = _motion_of(target)
    path, edit = move_point(motion.path, index, point)
    target.position = motion.on_path(path, edit.joint_map)


def insert_path_point(target: SceneObject, index: int, point: Any) -> None:
    """Insert a path point so that it becomes point number index (``core.paths.insert_point``)."""
    motion = _motion_of(target)
    path, edit = insert_point(motion.path, index, point)
    target.position = motion.on_path(path, edit.joint_map)


def remove_path_point(target: SceneObject, index: int) -> None:
    """Delete path point index (``core.paths.remove_point``)."""
    motion = _motion_of(target)
    path, edit = remove_point(motion.path, index)
    target.position = motion.on_path(path, edit.joint_map)


def set_object_timing(target: SceneObject, timing: Any) -> None:
    """Give target's path motion a new timing (a PairTiming is re-made for target's path)."""
    target.position = _motion_of(target).with_timing(timing)


# --- live edits ------------------------------------------------------------------------------


class LiveEdit:
    """A gesture in progress: apply() as the mouse moves, commit() on release, cancel() on Esc.

    ``apply(fn)`` restores the before-state and calls ``fn(target)`` on it, so pass the TOTAL
    change since the press each time. target: the live Track (a channel was given), the live
    SceneObject (no channel), or a dict (object, channel) → Track (``Document.begin_keys_edit``).
    """

    def __init__(
        self,
        document: Document,
        text: str,
        obj: str | None,
        channel: str | None,
        channels: Iterable[tuple[str, str]] | None = None,
    ) -> None:
        self._document = document
        self._text = text
        self._active = True
        self._touched = False
        self._selection: Selection = document.selected_keys
        self._object: SceneObject | None = None
        self._object_before: SceneObject | None = None
        self._tracks: dict[tuple[str, str], Track] = {}
        self._tracks_before: dict[tuple[str, str], Track] = {}
        self._single = channels is None and channel is not None
        if channels is None and channel is None:
            assert obj is not None
            self._object = document.scene_object(obj)
            self._object_before = snapshot_object(self._object)
        else:
            pairs = [(obj, channel)] if channels is None else list(channels)
            for name, ch in pairs:
                if name is None or ch is None:
                    raise ValueError("channels: expected (object name, channel) pairs")
                if (name, ch) in self._tracks:
                    continue
                track = document.track(name, ch)
                self._tracks[name, ch] = track
                self._tracks_before[name, ch] = snapshot_track(track)
            if not self._tracks:
                raise ValueError("channels: expected at least one (object name, channel)")

    @property
    def text(self) -> str:
        """The undo text of the command this edit will push."""
        return self._text

    @property
    def active(self) -> bool:
        """Whether the edit is still open (not committed, cancelled or ended by the document)."""
        return self._active

    @property
    def target(self) -> Any:
        """What fn receives: the live Track, SceneObject, or dict (object, channel) → Track."""
        if self._object is not None:
            return self._object
        if self._single:
            return next(iter(self._tracks.values()))
        return dict(self._tracks)

    def overlaps(self, obj: str, channel: str | None) -> bool:
        """Whether this edit touches that track (or, with channel None, anything of that object)."""
        if self._object is not None:
            return self._object.name == obj
        if channel is None:
            return any(name == obj for name, _ in self._tracks)
        return (obj, channel) in self._tracks

    def _names(self) -> tuple[list[tuple[str, str]], list[str]]:
        if self._object is not None:
            return [], [self._object.name]
        return list(self._tracks), []

    def _restore(self) -> None:
        if self._object is not None and self._object_before is not None:
            restore_object(self._object, self._object_before)
        for key, live in self._tracks.items():
            restore_track(live, self._tracks_before[key])

    def _emit(self, selection: Selection | None = None) -> None:
        tracks, objects = self._names()
        self._document._emit_changes(tracks=tracks, objects=objects, selection=selection)

    def apply(self, fn: Callable[[Any], object]) -> bool:
        """Restore the before-state, call fn(target), emit the change; False if the edit ended.

        If fn raises, the before-state is restored (and announced) and the error propagates;
        the edit stays open.
        """
        if not self._active:
            return False
        if self._touched:
            self._restore()
        try:
            fn(self.target)
        except BaseException:
            self._restore()
            self._touched = False
            self._emit()
            raise
        self._touched = True
        self._emit()
        return True

    def commit(self) -> bool:
        """End the edit: push one undo command (none if nothing changed); False if none pushed."""
        if not self._active:
            return False
        self._close()
        if not self._touched:
            return False
        document = self._document
        after_selection = document.selected_keys
        command: ObjectCommand | TrackCommand
        if self._object is not None and self._object_before is not None:
            command = ObjectCommand(
                document,
                self._text,
                self._object.name,
                self._object_before,
                snapshot_object(self._object),
                self._selection,
                after_selection,
            )
        else:
            changes = [
                TrackChange(name, ch, self._tracks_before[name, ch], snapshot_track(live))
                for (name, ch), live in self._tracks.items()
            ]
            changes = [c for c in changes if c.before != c.after]
            if not changes:
                return False
            command = TrackCommand(document, self._text, changes, self._selection, after_selection)
        document._push(command)
        return True

    def cancel(self) -> bool:
        """End the edit and put the before-state (and selection) back; no command."""
        if not self._active:
            return False
        self._close()
        if self._touched:
            self._restore()
            self._touched = False
            self._emit(selection=self._selection)
        elif self._selection != self._document.selected_keys:
            self._document._emit_changes(selection=self._selection)
        return True

    def _close(self) -> None:
        self._active = False
        self._document._forget(self)


# --- the document ----------------------------------------------------------------------------


def _finite(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name}: expected a number, got {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f"{name}: expected a finite number, got {value!r}")
    return number


class Document(QObject):
    """The open scene with its undo stack, file path, selection and current frame (module doc)."""

    sceneReplaced = Signal()
    trackChanged = Signal(str, str)
    objectChanged = Signal(str)
    sceneSettingsChanged = Signal()
    selectionChanged = Signal()
    currentFrameChanged = Signal(float)
    modifiedChanged = Signal(bool)
    pathChanged = Signal(object)

    def __init__(self, scene: Scene | None = None, parent: QObject | None = None) -> None:
        """scene: the scene to edit (None: an empty one); unmodified, with no file."""
        super().__init__(parent)
        if scene is not None and not isinstance(scene, Scene):
            raise ValueError(f"scene: expected a Scene or None, got {type(scene).__name__}")
        self._scene = scene if scene is not None else Scene()
        self._undo_stack = QUndoStack(self)
        self._undo_stack.cleanChanged.connect(self._on_clean_changed)
        self._file_path: Path | None = None
        self._current_frame = float(self._scene.frame_range[0])
        self._selected_object: str | None = None
        self._selected_objects: tuple[str, ...] = ()
        self._selected_keys: Selection = {}
        self._live: list[LiveEdit] = []
        self._world: WorldState | None = None
        self._world_poses: dict[str, tuple[Any, Any]] = {}
        self._stale: set[str] | None = None  # changed since _world; None: everything

    # -- state --------------------------------------------------------------------------------

    @property
    def scene(self) -> Scene:
        """The scene being edited (read it freely; change it only through the Document)."""
        return self._scene

    @property
    def undo_stack(self) -> QUndoStack:
        """The undo stack (for undo/redo actions and an undo view)."""
        return self._undo_stack

    @property
    def file_path(self) -> Path | None:
        """The file the scene was opened from or last saved to, or None."""
        return self._file_path

    @property
    def modified(self) -> bool:
        """Whether the scene differs from the last save/open (the undo stack is not clean)."""
        return not self._undo_stack.isClean()

    @property
    def current_frame(self) -> float:
        """The frame the views show."""
        return self._current_frame

    def world_poses(self, frame: float | None = None) -> dict[str, tuple[Any, Any]]:
        """``scene.evaluate(frame)`` (default: the current frame), shared by every view painting
        the same frame; after an edit at that frame only the edited objects and their dependents
        are evaluated again (``Scene.world_state``). Treat the poses as read-only."""
        f = float(self._current_frame if frame is None else frame)
        state, stale = self._world, self._stale
        if state is None or state.frame != f or stale is None:
            state = self._scene.world_state(f)
        elif stale:
            state = self._scene.world_state(f, state, stale)
        if state is not self._world:
            self._world, self._stale = state, set()
            self._world_poses = state.poses()
        return dict(self._world_poses)

    def _changed(self, objects: Iterable[str] | None = None) -> None:
        """Note a scene change: of the named objects, or (None) of anything."""
        if objects is None or self._stale is None:
            self._stale = None
        else:
            self._stale.update(objects)

    def set_current_frame(self, frame: float) -> None:
        """Set the current frame (not clamped to the frame range); emits if it changed."""
        value = _finite(frame, "frame")
        if value != self._current_frame:
            self._current_frame = value
            self.currentFrameChanged.emit(value)

    @property
    def selected_object(self) -> str | None:
        """The active object (or camera): the last one chosen of ``selected_objects``, or None.

        Views that show one object (path view, ease profile, inspector, timeline) show this one.
        """
        return self._selected_object

    @property
    def selected_objects(self) -> tuple[str, ...]:
        """The names of every selected object, in selection order; the active one among them."""
        return self._selected_objects

    def set_selected_object(self, name: str | None) -> None:
        """Select just that object by name (None: no object); emits selectionChanged if the
        selection changed."""
        if name is not None and not self._exists(name):
            raise ValueError(f"name: no object named {name!r}")
        self.set_selected_objects(() if name is None else (name,))

    def set_selected_objects(self, names: Iterable[str], active: str | None = None) -> None:
        """Select several objects (repeats dropped, order kept); active: the one the single-object
        views show (None: the last name). Emits selectionChanged once if anything changed."""
        if isinstance(names, str):
            raise ValueError(f"names: expected object names, got the string {names!r}")
        chosen: list[str] = []
        for name in names:
            if not isinstance(name, str):
                raise ValueError(f"names: expected object names, got {name!r}")
            try:
                self.scene_object(name)
            except ValueError:
                raise ValueError(f"names: no object named {name!r}") from None
            if name not in chosen:
                chosen.append(name)
        if active is None:
            active = chosen[-1] if chosen else None
        elif active not in chosen:
            raise ValueError(f"active: {active!r} is not one of the selected objects {chosen}")
        objects = tuple(chosen)
        if (objects, active) != (self._selected_objects, self._selected_object):
            self._selected_objects = objects
            self._selected_object = active
            self.selectionChanged.emit()

    @property
    def selected_keys(self) -> Selection:
        """Selected keys: (object, channel) → frozenset of key indices (a copy)."""
        return dict(self._selected_keys)

    def set_selected_keys(self, mapping: SelectionInput) -> None:
        """Replace the key selection; empty entries are dropped; emits if it changed."""
        selection = self._checked_selection(mapping)
        if selection != self._selected_keys:
            self._selected_keys = selection
            self.selectionChanged.emit()

    def _checked_selection(self, mapping: SelectionInput) -> Selection:
        if not isinstance(mapping, Mapping):
            raise ValueError(f"selection: expected a mapping, got {type(mapping).__name__}")
        out: Selection = {}
        for key, indices in mapping.items():
            if not (isinstance(key, tuple) and len(key) == 2):
                raise ValueError(f"selection: expected (object, channel) keys, got {key!r}")
            track = self.track(*key)
            chosen = frozenset(validate.index(i, len(track), "selection index") for i in indices)
            if chosen:
                out[key] = chosen
        return out

    # -- lookups ------------------------------------------------------------------------------

    def scene_object(self, name: str) -> SceneObject:
        """The object (or the camera) called name; ValueError if there is none."""
        obj = self._scene.objects.get(name)
        camera = self._scene.camera
        if obj is None and camera is not None and camera.name == name:
            obj = camera
        if obj is None:
            raise ValueError(f"obj: no object named {name!r}")
        return obj

    def path_motion(self, name: str | None) -> PathMotion | None:
        """The path motion moving the object called name, or None (no such object, or it is
        placed by x/y/z tracks)."""
        if name is None:
            return None
        try:
            motion = self.scene_object(name).position
        except ValueError:
            return None
        return motion if isinstance(motion, PathMotion) else None

    def track(self, obj: str, channel: str) -> Track:
        """The track of obj's channel; ValueError if there is none."""
        track = self.scene_object(obj).tracks.get(channel)
        if track is None:
            raise ValueError(f"channel: object {obj!r} has no track {channel!r}")
        if not isinstance(track, Track):
            raise ValueError(f"channel: {obj!r}.{channel} is a {type(track).__name__}, not a Track")
        return track

    # -- files --------------------------------------------------------------------------------

    def new_scene(self, scene: Scene | None = None) -> None:
        """Start over with scene (None: an empty one): no file, clean undo stack, no selection."""
        if scene is not None and not isinstance(scene, Scene):
            raise ValueError(f"scene: expected a Scene or None, got {type(scene).__name__}")
        self._replace(scene if scene is not None else Scene(), None)

    def open_file(self, path: str | PathLike[str]) -> None:
        """Open a scene file; on SceneFileError/OSError the document is left as it was."""
        target = Path(path)
        scene = load_scene(target)
        self._replace(scene, target)

    def save_file(self, path: str | PathLike[str] | None = None) -> None:
        """Save atomically to path (None: the current file) and mark clean; a failure raises and
        leaves the document modified, its path unchanged. Open live edits are committed first."""
        target = self._file_path if path is None else Path(path)
        if target is None:
            raise ValueError("path: the document has no file yet; give a path to save to")
        for edit in list(self._live):
            edit.commit()
        save_scene(self._scene, target)
        self._undo_stack.setClean()
        if target != self._file_path:
            self._file_path = target
            self.pathChanged.emit(target)

    def _replace(self, scene: Scene, path: Path | None) -> None:
        self._end_live_edits()
        had_selection = bool(self._selected_objects) or bool(self._selected_keys)
        old_path, old_frame = self._file_path, self._current_frame
        self._scene = scene
        self._changed()
        self._file_path = path
        self._selected_object = None
        self._selected_objects = ()
        self._selected_keys = {}
        self._current_frame = float(scene.frame_range[0])
        self._undo_stack.clear()
        self.sceneReplaced.emit()
        if path != old_path:
            self.pathChanged.emit(path)
        if had_selection:
            self.selectionChanged.emit()
        if self._current_frame != old_frame:
            self.currentFrameChanged.emit(self._current_frame)

    def _on_clean_changed(self, clean: bool) -> None:
        self.modifiedChanged.emit(not clean)

    # -- undo ---------------------------------------------------------------------------------

    def undo(self) -> None:
        """Undo the last command (open live edits are cancelled first)."""
        self._end_live_edits()
        self._undo_stack.undo()

    def redo(self) -> None:
        """Redo the next command (open live edits are cancelled first)."""
        self._end_live_edits()
        self._undo_stack.redo()

    # -- live edits ---------------------------------------------------------------------------

    def begin_edit(self, text: str, obj: str, channel: str | None = None) -> LiveEdit:
        """Open a live edit of obj's channel track (or of the object itself if channel is None).

        An open edit of an overlapping target is committed first.
        """
        self._check_text(text)
        self._commit_overlapping([(obj, channel)])
        edit = LiveEdit(self, text, obj, channel)
        self._live.append(edit)
        return edit

    def begin_keys_edit(self, text: str, channels: Iterable[tuple[str, str]]) -> LiveEdit:
        """Open one live edit of several tracks (a drag of keys in several channels): fn gets a
        dict (object, channel) → live Track, and commit pushes one command for all of them."""
        self._check_text(text)
        pairs = list(channels)
        self._commit_overlapping(pairs)
        edit = LiveEdit(self, text, None, None, pairs)
        self._live.append(edit)
        return edit

    def apply_edit(
        self, text: str, obj: str, fn: Callable[[Any], object], channel: str | None = None
    ) -> bool:
        """A one-shot edit by function: begin_edit, apply(fn), commit; fn raising cancels it.

        Returns whether a command was pushed (False when nothing changed).
        """
        edit = self.begin_edit(text, obj, channel)
        try:
            edit.apply(fn)
        except BaseException:
            edit.cancel()
            raise
        return edit.commit()

    def _check_text(self, text: str) -> None:
        if not isinstance(text, str) or not text:
            raise ValueError(f"text: expected a non-empty undo text, got {text!r}")

    def _commit_overlapping(self, targets: Iterable[tuple[str | None, str | None]]) -> None:
        for name, channel in targets:
            if name is None:
                continue
            for edit in list(self._live):
                if edit.overlaps(name, channel):
                    edit.commit()

    def _end_live_edits(self) -> None:
        """Cancel every open live edit (before an undo, redo, new or open)."""
        for edit in list(self._live):
            edit.cancel()

    def _forget(self, edit: LiveEdit) -> None:
        if edit in self._live:
            self._live.remove(edit)

    def _push(self, command: Any) -> None:
        self._undo_stack.push(command)

    def _emit_changes(
        self,
        tracks: Iterable[tuple[str, str]] = (),
        objects: Iterable[str] = (),
        settings: bool = False,
        selection: Selection | None = None,
    ) -> None:
        """Set the selection (if given), drop selected keys that no longer exist, then emit the
        change signals and selectionChanged if the selection changed."""
        before = (self._selected_object, self._selected_objects, self._selected_keys)
        if selection is not None:
            self._selected_keys = dict(selection)
        self._prune_selection()
        tracks, objects = list(tracks), list(objects)
        if settings:
            self._changed()
        elif tracks or objects:
            self._changed([name for name, _ in tracks] + objects)
        for name, channel in tracks:
            self.trackChanged.emit(name, channel)
        for name in objects:
            self.objectChanged.emit(name)
        if settings:
            self.sceneSettingsChanged.emit()
        if (self._selected_object, self._selected_objects, self._selected_keys) != before:
            self.selectionChanged.emit()

    def _exists(self, name: str) -> bool:
        try:
            self.scene_object(name)
        except ValueError:
            return False
        return True

    def _prune_selection(self) -> None:
        """Drop selected objects and keys that no longer exist (an active object that went
        passes the role to the last remaining one)."""
        objects = tuple(name for name in self._selected_objects if self._exists(name))
        if objects != self._selected_objects:
            self._selected_objects = objects
            if self._selected_object not in objects:
                self._selected_object = objects[-1] if objects else None
        kept: Selection = {}
        for (name, channel), indices in self._selected_keys.items():
            try:
                count = len(self.track(name, channel))
            except ValueError:
                continue
            valid = frozenset(i for i in indices if 0 <= i < count)
            if valid:
                kept[name, channel] = valid
        self._selected_keys = kept

    # -- one-shot key edits -------------------------------------------------------------------

    def _edit_tracks(
        self,
        text: str,
        selection: SelectionInput,
        fn: Callable[[Track, list[int]], object],
        selection_after: Callable[[dict[tuple[str, str], list[int]]], Selection] | None = None,
    ) -> None:
        """Apply fn(track, sorted indices) to every selected track as one command.

        selection_after(chosen) gives the key selection the command records as its result.
        """
        if not isinstance(selection, Mapping):
            raise ValueError(f"selection: expected a mapping, got {type(selection).__name__}")
        chosen: dict[tuple[str, str], list[int]] = {}
        for key, indices in selection.items():
            if not (isinstance(key, tuple) and len(key) == 2):
                raise ValueError(f"selection: expected (object, channel) keys, got {key!r}")
            track = self.track(*key)
            rows = sorted({validate.index(i, len(track), "selection index") for i in indices})
            if rows:
                chosen[key] = rows
        if not chosen:
            return
        edit = self.begin_keys_edit(text, list(chosen))
        try:
            edit.apply(lambda tracks: [fn(tracks[key], rows) for key, rows in chosen.items()])
        except BaseException:
            edit.cancel()
            raise
        if selection_after is not None:
            self._set_selection_quietly(selection_after(chosen))
        edit.commit()

    def _set_selection_quietly(self, selection: Selection) -> None:
        """Set the key selection without validation (an edit's own result) and announce it."""
        if selection != self._selected_keys:
            self._selected_keys = selection
            self._prune_selection()
            self.selectionChanged.emit()

    def insert_key(self, obj: str, channel: str, frame: float, value: float | None = None) -> int:
        """Insert a key (on the curve if value is None) and return its index: "Insert key".

        A frame within KEY_MERGE of a key updates that key. A channel without a track gets a new
        one-key track (value None: 1 for "scale", else 0). Selected keys after it renumber.
        """
        f = _finite(frame, "frame")
        v = None if value is None else _finite(value, "value")
        target = self.scene_object(obj)
        if channel not in target.tracks:
            if not isinstance(channel, str) or not channel:
                raise ValueError(f"channel: expected a non-empty name, got {channel!r}")
            start = v if v is not None else (1.0 if channel == SCALE_CHANNEL else 0.0)
            track = Track.from_keys([f], [start])

            def add(o: SceneObject) -> None:
                o.tracks[channel] = track

            self.apply_edit("Insert key", obj, add)
            return 0
        result: list[int] = []
        count = len(self.track(obj, channel))

        def insert(track: Track) -> None:
            result[:] = [track.insert_key(f, v).target]

        edit = self.begin_edit("Insert key", obj, channel)
        try:
            edit.apply(insert)
        except BaseException:
            edit.cancel()
            raise
        index = result[0]
        key = (obj, channel)
        if len(self.track(obj, channel)) > count and key in self._selected_keys:
            selection = self.selected_keys
            selection[key] = frozenset(i + (i >= index) for i in selection[key])
            self._set_selection_quietly(selection)
        edit.commit()
        return index

    def delete_keys(self, selection: SelectionInput) -> None:
        """Delete keys of one or more tracks: "Delete 2 keys" (a track keeps at least one).

        Deleted keys leave the selection; the other selected keys are renumbered.
        """
        if not isinstance(selection, Mapping):
            raise ValueError(f"selection: expected a mapping, got {type(selection).__name__}")
        count = sum(len(set(indices)) for indices in selection.values())
        selected = self.selected_keys  # before the edit prunes it

        def after(chosen: dict[tuple[str, str], list[int]]) -> Selection:
            out: Selection = {}
            for key, indices in selected.items():
                gone = chosen.get(key, [])
                kept = frozenset(
                    i - int(np.searchsorted(gone, i)) for i in indices if i not in gone
                )
                if kept:
                    out[key] = kept
            return out

        self._edit_tracks(
            key_count_text("Delete", count),
            selection,
            lambda track, rows: track.delete_keys(rows),
            after,
        )

    def set_interpolation(self, selection: SelectionInput, name: str) -> None:
        """Set the interpolation of the segments starting at the selected keys."""
        text = f"Set interpolation to {interpolation_label(name)}"
        self._edit_tracks(text, selection, lambda track, rows: track.set_interpolation(rows, name))

    def set_tangent(self, selection: SelectionInput, mode: str) -> None:
        """Set the tangent mode of the selected keys."""
        text = f"Set tangent to {tangent_label(mode)}"
        self._edit_tracks(text, selection, lambda track, rows: track.set_tangent(rows, mode))

    def paste_keys(
        self, obj: str, channel: str, clipboard: KeyClipboard, frame: float
    ) -> list[int]:
        """Paste copied keys with the first at frame: "Paste 3 keys"; they become the selection
        of that channel. Returns their indices."""
        if not isinstance(clipboard, KeyClipboard):
            raise ValueError(f"clipboard: expected a KeyClipboard, got {type(clipboard).__name__}")
        f = _finite(frame, "frame")
        if len(clipboard) == 0:
            return []
        result: list[int] = []

        def paste(track: Track) -> None:
            result[:] = track.paste_keys(clipboard, f).targets.tolist()

        edit = self.begin_edit(key_count_text("Paste", len(clipboard)), obj, channel)
        try:
            edit.apply(paste)
        except BaseException:
            edit.cancel()
            raise
        self._set_selection_quietly({(obj, channel): frozenset(result)})
        edit.commit()
        return list(result)

    # -- one-shot scene and object edits ------------------------------------------------------

    def _set_settings(self, text: str, fps: float, frame_range: tuple[float, float]) -> None:
        for edit in list(self._live):
            edit.commit()
        scene = self._scene
        before = (scene.fps, scene.frame_range)
        scene.fps = fps  # validates; nothing else changed yet
        try:
            scene.frame_range = frame_range
        except ValueError:
            scene.fps = before[0]
            raise
        after = (scene.fps, scene.frame_range)
        if after == before:
            return
        self._emit_changes(settings=True)
        self._push(SceneSettingsCommand(self, text, before, after, self.selected_keys))

    def set_frame_range(self, start: float, end: float) -> None:
        """Set the scene's first and last frame (start ≤ end): "Set frame range"."""
        self._set_settings(
            "Set frame range",
            self._scene.fps,
            (_finite(start, "start"), _finite(end, "end")),
        )

    def set_fps(self, fps: float) -> None:
        """Set the frames per second (> 0): "Set frame rate"."""
        self._set_settings("Set frame rate", _finite(fps, "fps"), self._scene.frame_range)

    def move_path_point(self, obj: str, index: int, point: Any) -> None:
        """Move a path point (``set_path_point``): "Move path point"."""
        self.apply_edit("Move path point", obj, lambda o: set_path_point(o, index, point))

    def add_path_point(self, obj: str, index: int, point: Any) -> None:
        """Insert a path point at index (``insert_path_point``): "Add path point"."""
        self.apply_edit("Add path point", obj, lambda o: insert_path_point(o, index, point))

    def delete_path_point(self, obj: str, index: int) -> None:
        """Delete a path point (``remove_path_point``): "Delete path point"."""
        self.apply_edit("Delete path point", obj, lambda o: remove_path_point(o, index))

    def set_timing(self, obj: str, timing: Any) -> None:
        """Give obj's path motion a new timing: "Change ease" (an EaseTiming) or "Change timing"."""
        text = "Change ease" if isinstance(timing, EaseTiming) else "Change timing"
        self.apply_edit(text, obj, lambda o: set_object_timing(o, timing))
