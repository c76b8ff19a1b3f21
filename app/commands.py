"""The editor's undo command: what an edit changed (track deltas, object snapshots) and its records.

Organising edits (``core.organise``) keep the
scene's arrangement of objects before and after (``StructureState``) instead.

Every edit is applied first (live, by ``app.live_edit.LiveEdit``) and then pushed as one
``EditCommand``; its first ``redo`` (the one ``QUndoStack.push`` makes) therefore does nothing.
Later undos and redos put the recorded state back IN PLACE (a track's ``TrackDelta`` undone or
redone, an object's before/after snapshot restored: the live Track or SceneObject keeps its
identity), restore the key selection of that moment, and announce the change with its records
(the inverse ones on undo) so views repaint exactly what changed.

A command knows nothing of the Document: it talks to a ``CommandHost`` (restore these states,
announce this change), so the two modules import each other in one direction only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from PySide6.QtGui import QUndoCommand

from app.changes import REDO, UNDO, DocumentChange
from app.selection import HandleSelection, Selection
from core.edits import ObjectEdit, SceneEdit
from core.organise import Arrangement, arrange
from core.render import RenderSettings
from core.scene import Marker, Scene, SceneObject
from core.track import TrackDelta

__all__ = [
    "CommandHost",
    "EditCommand",
    "ObjectState",
    "Settings",
    "SettingsState",
    "StructureState",
    "TrackState",
    "put_settings",
    "scene_settings",
]


@dataclass(frozen=True)
class TrackState:
    """What an edit did to one track, by object name and channel: a ``TrackDelta`` (the keys it
    touched, before and after), so an undo step of a long track stays small."""

    obj: str
    channel: str
    delta: TrackDelta


@dataclass(frozen=True)
class ObjectState:
    """One object's states before and after an edit."""

    obj: str
    before: SceneObject
    after: SceneObject


Settings = tuple[
    float, tuple[float, float], RenderSettings, tuple[Marker, ...], tuple[float, float] | None
]
"""The scene settings: fps, (first, last) frame, the render settings, the timeline's markers and
the preview range (None: none)."""


def scene_settings(scene: Scene) -> Settings:
    """The scene's settings as an undo step keeps them."""
    return (scene.fps, scene.frame_range, scene.render, scene.markers, scene.preview_range)


def put_settings(scene: Scene, settings: Settings) -> None:
    """Give the scene these settings (each validated by the scene)."""
    scene.fps, scene.frame_range, scene.render, scene.markers, scene.preview_range = settings


@dataclass(frozen=True)
class SettingsState:
    """The scene settings (``Settings``) before and after an edit."""

    before: Settings
    after: Settings


@dataclass(frozen=True)
class StructureState:
    """The scene's objects before and after an organising edit (``core.organise``: add,
    duplicate, delete, rename, re-parent, reorder) and the edit's record."""

    before: Arrangement
    after: Arrangement
    edit: SceneEdit


class CommandHost(Protocol):
    """What a command needs of the document it belongs to."""

    def end_live_edits(self) -> None:
        """Cancel every gesture in progress (an undo or redo needs a settled model)."""

    def put_states(
        self,
        tracks: Sequence[tuple[str, str, TrackDelta, bool]],
        objects: Sequence[tuple[str, SceneObject]],
        settings: Settings | None,
        structure: Arrangement | None = None,
    ) -> None:
        """Redo (True) or undo (False) these track deltas and restore these snapshots into the
        live model, in place; put an arrangement of the objects back."""

    def announce(
        self, change: DocumentChange, selection: Selection, handles: HandleSelection | None = None
    ) -> None:
        """Set the key selection (and the handle selection; None: the current one follows the
        change's records) and tell the views what changed."""


class EditCommand(QUndoCommand):
    """One undo step (e.g. "Move 3 keys"): snapshots of every changed track, object and the
    settings, the edit's records, and the key selection before and after it."""

    def __init__(
        self,
        host: CommandHost,
        text: str,
        edits: Mapping[str, ObjectEdit],
        tracks: Sequence[TrackState] = (),
        objects: Sequence[ObjectState] = (),
        settings: SettingsState | None = None,
        selection_before: Selection | None = None,
        selection_after: Selection | None = None,
        structure: StructureState | None = None,
        handles_before: HandleSelection | None = None,
        handles_after: HandleSelection | None = None,
    ) -> None:
        """handles_before / handles_after: the handle selection at either end (None: on undo or
        redo the handle selection then follows the records)."""
        super().__init__(text)
        self._host = host
        self.edits = dict(edits)
        if structure is not None:
            self.edits.update(structure.edit.objects)
        self.tracks = tuple(tracks)
        self.objects = tuple(objects)
        self.settings = settings
        self.structure = structure
        self.selection_before: Selection = dict(selection_before or {})
        self.selection_after: Selection = dict(selection_after or {})
        self.handles_before = None if handles_before is None else dict(handles_before)
        self.handles_after = None if handles_after is None else dict(handles_after)
        self._pushed = False
        EditCommand._serials += 1
        self.serial = EditCommand._serials
        """A number no other command of this process has (recovery files name commands by it)."""

    _serials = 0

    def apply_to(self, scene: Scene, after: bool = True) -> None:
        """Redo (after) or undo this step on another scene in the matching state (a copy: the
        history's base, a recovered scene), without the document."""
        if self.structure is not None:
            arrange(scene, self.structure.after if after else self.structure.before)
        for state in self.tracks:
            scene.node(state.obj).tracks[state.channel].apply_delta(state.delta, after)
        for obj in self.objects:
            scene.node(obj.obj).restore(obj.after if after else obj.before)
        if self.settings is not None:
            put_settings(scene, self.settings.after if after else self.settings.before)

    def redo(self) -> None:
        """Re-apply the after-state (nothing on the push itself: the edit is already live)."""
        if not self._pushed:
            self._pushed = True
            return
        self._put(after=True)

    def undo(self) -> None:
        """Put the before-state back exactly."""
        self._put(after=False)

    def _put(self, after: bool) -> None:
        host = self._host
        host.end_live_edits()
        host.put_states(
            [(t.obj, t.channel, t.delta, after) for t in self.tracks],
            [(o.obj, o.after if after else o.before) for o in self.objects],
            None
            if self.settings is None
            else (self.settings.after if after else self.settings.before),
            None
            if self.structure is None
            else (self.structure.after if after else self.structure.before),
        )
        edits = self.edits if after else {n: e.inverse() for n, e in self.edits.items()}
        structure = None
        if self.structure is not None:
            structure = self.structure.edit if after else self.structure.edit.inverse()
        change = DocumentChange(
            REDO if after else UNDO, edits, settings=self.settings is not None, structure=structure
        )
        host.announce(
            change,
            self.selection_after if after else self.selection_before,
            self.handles_after if after else self.handles_before,
        )
