"""Undo commands of the editor: snapshot-based, one QUndoCommand class per kind of edit.

Every edit is applied first (live, by ``app.document.LiveEdit``) and then pushed; a command's
first ``redo`` (the one ``QUndoStack.push`` makes) therefore does nothing. Later undos and redos
put the recorded before/after snapshot back IN PLACE (the live Track or SceneObject keeps its
identity; views keep names anyway), restore the key selection of that moment and make the
document emit the precise change signals.

Kinds: ``TrackCommand`` (keys, handles, modes of one or more tracks), ``ObjectCommand`` (an
object's path, timing, orientation, scale, tracks added or removed), ``SceneSettingsCommand``
(fps and frame range).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from PySide6.QtGui import QUndoCommand

from core.scene import SceneObject
from core.track import Track

if TYPE_CHECKING:
    from app.document import Document

__all__ = [
    "ObjectCommand",
    "SceneSettingsCommand",
    "Selection",
    "TrackChange",
    "TrackCommand",
    "deep_snapshot",
    "restore_object",
    "restore_track",
    "snapshot_object",
    "snapshot_track",
]

Selection = dict[tuple[str, str], frozenset[int]]
"""Selected keys: (object name, channel) → key indices."""

_T = TypeVar("_T")


# --- snapshots -------------------------------------------------------------------------------


def deep_snapshot(value: _T) -> _T:
    """A deep copy that also keeps numpy arrays read-only where the original's were.

    Why: core freezes its columns (Track frames, path points); a plain ``copy.deepcopy`` would
    hand back writable arrays, so a restored object would not be exactly the original.
    """
    memo: dict[int, Any] = {}
    out = copy.deepcopy(value, memo)
    for original in memo.get(id(memo), ()):
        if isinstance(original, np.ndarray) and not original.flags.writeable:
            twin = memo.get(id(original))
            if isinstance(twin, np.ndarray):
                twin.flags.writeable = False
    return out


def snapshot_track(track: Track) -> Track:
    """An independent copy of a track's full state (``Track.copy``)."""
    return track.copy()


def restore_track(live: Track, snapshot: Track) -> None:
    """Put a snapshot's state into the live track in place (the snapshot stays untouched)."""
    live.restore(snapshot)


def snapshot_object(obj: SceneObject) -> SceneObject:
    """An independent deep copy of an object (path, timing, orientation, tracks, scale, fov)."""
    return deep_snapshot(obj)


def restore_object(live: SceneObject, snapshot: SceneObject) -> None:
    """Put a snapshot's state into the live object in place (the snapshot stays untouched)."""
    if type(live) is not type(snapshot) or live.name != snapshot.name:
        raise ValueError(
            f"snapshot: a {type(snapshot).__name__} {snapshot.name!r} cannot restore "
            f"{type(live).__name__} {live.name!r}"
        )
    fresh = deep_snapshot(snapshot)
    live.__dict__.clear()
    live.__dict__.update(fresh.__dict__)


# --- commands --------------------------------------------------------------------------------


@dataclass(frozen=True)
class TrackChange:
    """One track's states before and after an edit, by object name and channel."""

    obj: str
    channel: str
    before: Track
    after: Track


class _DocumentCommand(QUndoCommand):
    """Shared behaviour: skip the push's redo, restore selection, let the document emit."""

    def __init__(
        self,
        document: Document,
        text: str,
        selection_before: Mapping[tuple[str, str], frozenset[int]],
        selection_after: Mapping[tuple[str, str], frozenset[int]],
    ) -> None:
        super().__init__(text)
        self._document = document
        self._selection_before: Selection = dict(selection_before)
        self._selection_after: Selection = dict(selection_after)
        self._pushed = False

    def redo(self) -> None:
        """Re-apply the after-state (nothing on the push itself: the edit is already live)."""
        if not self._pushed:
            self._pushed = True
            return
        self._document._end_live_edits()
        self._put(after=True)

    def undo(self) -> None:
        """Put the before-state back exactly."""
        self._document._end_live_edits()
        self._put(after=False)

    def _put(self, after: bool) -> None:
        """Put the after- (or before-) state into the model; each command kind implements it
        (QUndoCommand's metaclass rules out abc.ABC here)."""
        raise NotImplementedError


class TrackCommand(_DocumentCommand):
    """Keys, handles, modes or interpolations of one or more tracks changed (e.g. "Move 3 keys")."""

    def __init__(
        self,
        document: Document,
        text: str,
        changes: Sequence[TrackChange],
        selection_before: Mapping[tuple[str, str], frozenset[int]],
        selection_after: Mapping[tuple[str, str], frozenset[int]],
    ) -> None:
        super().__init__(document, text, selection_before, selection_after)
        self.changes: tuple[TrackChange, ...] = tuple(changes)

    def _put(self, after: bool) -> None:
        document = self._document
        for change in self.changes:
            live = document.track(change.obj, change.channel)
            restore_track(live, change.after if after else change.before)
        document._emit_changes(
            tracks=[(c.obj, c.channel) for c in self.changes],
            selection=self._selection_after if after else self._selection_before,
        )


class ObjectCommand(_DocumentCommand):
    """An object's path, timing, orientation, scale or set of tracks changed."""

    def __init__(
        self,
        document: Document,
        text: str,
        obj: str,
        before: SceneObject,
        after: SceneObject,
        selection_before: Mapping[tuple[str, str], frozenset[int]],
        selection_after: Mapping[tuple[str, str], frozenset[int]],
    ) -> None:
        super().__init__(document, text, selection_before, selection_after)
        self.obj = obj
        self.before = before
        self.after = after

    def _put(self, after: bool) -> None:
        document = self._document
        restore_object(document.scene_object(self.obj), self.after if after else self.before)
        document._emit_changes(
            objects=[self.obj],
            selection=self._selection_after if after else self._selection_before,
        )


class SceneSettingsCommand(_DocumentCommand):
    """The scene's fps or frame range changed: states are (fps, (first, last))."""

    def __init__(
        self,
        document: Document,
        text: str,
        before: tuple[float, tuple[float, float]],
        after: tuple[float, tuple[float, float]],
        selection: Mapping[tuple[str, str], frozenset[int]],
    ) -> None:
        super().__init__(document, text, selection, selection)
        self.before = before
        self.after = after

    def _put(self, after: bool) -> None:
        fps, frame_range = self.after if after else self.before
        scene = self._document.scene
        scene.fps = fps
        scene.frame_range = frame_range
        self._document._emit_changes(settings=True)
