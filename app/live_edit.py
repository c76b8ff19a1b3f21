"""A gesture in progress: ``apply`` as the mouse moves, ``commit`` on release, ``cancel`` on Esc.

Every edit of the Document goes through a ``LiveEdit``, one-shot edits too (applied once, then
committed). ``apply(fn)`` puts the before-state back and calls ``fn(target)`` on it, so a drag
passes the TOTAL change since the press each time; ``fn`` returns the record of what it did:

- a track edit (``Document.begin_edit(text, obj, channel)``): fn gets the live ``Track`` and
  returns its ``TrackEdit`` (what every ``Track`` edit returns);
- several tracks (``begin_keys_edit``): fn gets a dict (object, channel) → ``Track`` and returns a
  dict (object, channel) → ``TrackEdit`` of the tracks it changed;
- an object (``begin_edit(text, obj)``): fn gets the live ``SceneObject`` and returns an
  ``ObjectEdit`` (what ``SceneObject.set_path``/``set_timing``/… return).

From those records the edit knows each step's change (the last total undone, the new one done),
remaps the key selection from the before-state's (``app.selection.remapped``: the one rule), and
refuses a locked track, whichever view asked. Commit pushes one ``EditCommand`` with snapshots and
records; cancel restores the before-state and selection.

An edit ended by the document (an undo, new/open, an overlapping edit) ignores further
``apply``/``commit``/``cancel`` calls: they return False, so a view whose drag was interrupted
simply stops editing.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import Any, Protocol

from app.changes import CANCEL, COMMIT, LIVE, DocumentChange
from app.commands import CommandHost, EditCommand, ObjectState, TrackState
from app.selection import HandleSelection, Selection, remapped, remapped_handles
from core.edits import ObjectEdit, TrackEdit
from core.scene import SceneObject
from core.track import Track, TrackDelta

__all__ = ["EditHost", "LiveEdit"]

TrackKey = tuple[str, str]
Edits = dict[str, ObjectEdit]


class EditHost(CommandHost, Protocol):
    """What a live edit needs of its document."""

    @property
    def selected_keys(self) -> Selection:
        """The current key selection (a copy)."""

    @property
    def selected_handles(self) -> HandleSelection:
        """The current handle selection (a copy)."""

    def track(self, obj: str, channel: str) -> Track:
        """The live track of obj's channel."""

    def scene_object(self, name: str) -> SceneObject:
        """The live object (or camera) called name."""

    def is_locked(self, obj: str, channel: str) -> bool:
        """Whether obj's channel refuses edits."""

    def edit_changed(
        self, change: DocumentChange, selection: Selection, handles: HandleSelection | None = None
    ) -> None:
        """A step, commit or cancel changed the model: set the selection (keys, and handles
        unless None), tell the views."""

    def edit_ended(self, edit: LiveEdit) -> None:
        """The edit is over (committed or cancelled)."""

    def push(self, command: EditCommand) -> None:
        """Put a finished edit on the undo stack."""


def _inverse(edits: Mapping[str, ObjectEdit]) -> Edits:
    return {name: edit.inverse() for name, edit in edits.items()}


def _then(first: Mapping[str, ObjectEdit], later: Mapping[str, ObjectEdit]) -> Edits:
    out = dict(first)
    for name, edit in later.items():
        out[name] = out[name].then(edit) if name in out else edit
    return out


class LiveEdit:
    """One edit of tracks or of an object, applied in steps, ended once (module doc)."""

    def __init__(
        self,
        host: EditHost,
        text: str,
        obj: str | None,
        channel: str | None,
        channels: Iterable[TrackKey] | None = None,
        *,
        select_targets: bool = False,
        quiet: bool = False,
    ) -> None:
        """Snapshot the target: obj's channel track, several (object, channel) tracks, or the
        object itself (channel None, channels None). ``select_targets``: the keys the edit acts
        on become the selection of their tracks (insert, paste). ``quiet``: a one-shot edit,
        announced once, by its commit."""
        if not isinstance(text, str) or not text:
            raise ValueError(f"text: expected a non-empty undo text, got {text!r}")
        self._host = host
        self._text = text
        self._select_targets = select_targets
        self._quiet = quiet
        self._active = True
        self._total: Edits = {}
        self._touched = False
        self._selection: Selection = host.selected_keys
        self._handles: HandleSelection = host.selected_handles
        self._object: SceneObject | None = None
        self._object_before: SceneObject | None = None
        self._tracks: dict[TrackKey, Track] = {}
        self._tracks_before: dict[TrackKey, Track] = {}
        self._single = channels is None and channel is not None
        if channels is None and channel is None:
            if obj is None:
                raise ValueError("obj: expected an object name")
            self._object = host.scene_object(obj)
            self._object_before = self._object.copy()
            return
        pairs = [(obj, channel)] if channels is None else list(channels)
        for name, ch in pairs:
            if not isinstance(name, str) or not isinstance(ch, str):
                raise ValueError(f"channels: expected (object name, channel) pairs, got {pairs}")
            if (name, ch) in self._tracks:
                continue
            track = host.track(name, ch)
            if host.is_locked(name, ch):
                raise ValueError(f"channel: {name}.{ch} is locked")
            self._tracks[name, ch] = track
            self._tracks_before[name, ch] = track.copy()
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
    def edits(self) -> dict[str, ObjectEdit]:
        """The records of the edit so far (from the before-state): object name → ObjectEdit."""
        return dict(self._total)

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

    def apply(self, fn: Callable[[Any], Any]) -> bool:
        """Restore the before-state, call fn(target), announce the step; False if the edit ended.

        If fn raises (or returns no record, or touches a locked track), the before-state is
        restored (and announced) and the error propagates; the edit stays open.
        """
        if not self._active:
            return False
        if self._touched:
            self._restore()
        try:
            total = self._records(fn(self.target))
        except BaseException:
            self._restore(whole=True)
            if self._touched:
                self._touched = False
                undone, self._total = _inverse(self._total), {}
                if not self._quiet:
                    self._host.edit_changed(
                        DocumentChange(LIVE, undone), self._selection, self._handles
                    )
            raise
        step = _then(_inverse(self._total), total) if self._touched else total
        self._total = total
        self._touched = True
        if not self._quiet:
            self._host.edit_changed(
                DocumentChange(LIVE, step), self._selection_now(), self._handles_now()
            )
        return True

    def commit(self) -> bool:
        """End the edit: push one undo command (none if nothing changed); False if none pushed."""
        if not self._active:
            return False
        self._close()
        if not self._touched:
            return False
        host = self._host
        tracks = []
        for (name, ch), live in self._tracks.items():
            before = self._tracks_before[name, ch]
            record = self._total[name].tracks.get(ch) if name in self._total else None
            if record is not None and before != live:
                tracks.append(TrackState(name, ch, TrackDelta.between(before, live, record)))
        objects = []
        if self._object is not None and self._object_before is not None:
            objects.append(ObjectState(self._object.name, self._object_before, self._object.copy()))
        if not tracks and not objects:
            # Nothing to undo (dragged back to the start, a key inserted where one is): the
            # views already show the model; only the selection may follow the edit.
            selection, handles = self._selection_now(), self._handles_now()
            if not self._quiet or (selection, handles) != (
                host.selected_keys,
                host.selected_handles,
            ):
                host.edit_changed(DocumentChange(CANCEL), selection, handles)
            return False
        selection, handles = self._selection_now(), self._handles_now()
        command = EditCommand(
            host,
            self._text,
            self._total,
            tracks,
            objects,
            None,
            self._selection,
            selection,
            handles_before=self._handles,
            handles_after=handles,
        )
        host.push(command)
        change = DocumentChange(COMMIT, self._total, redraws=self._quiet)
        host.edit_changed(change, selection, handles)
        return True

    def cancel(self) -> bool:
        """End the edit and put the before-state (and selection) back; no command."""
        if not self._active:
            return False
        self._close()
        if self._touched:
            self._restore()
            self._touched = False
            if not self._quiet:
                change = DocumentChange(CANCEL, _inverse(self._total))
                self._host.edit_changed(change, self._selection, self._handles)
        elif (self._selection, self._handles) != (
            self._host.selected_keys,
            self._host.selected_handles,
        ):
            self._host.edit_changed(DocumentChange(CANCEL), self._selection, self._handles)
        self._total = {}
        return True

    # -- internals --------------------------------------------------------------------------------

    def _selection_now(self) -> Selection:
        return remapped(self._selection, DocumentChange(LIVE, self._total), self._select_targets)

    def _handles_now(self) -> HandleSelection:
        """The handle selection from the start, through the edit so far (the same rule)."""
        return remapped_handles(self._handles, DocumentChange(LIVE, self._total))

    def _records(self, result: Any) -> Edits:
        """fn's result as object name → ObjectEdit, checked against the target and the locks."""
        if self._object is not None:
            if not isinstance(result, ObjectEdit):
                raise ValueError(
                    f"fn: an object edit returns an ObjectEdit, got {type(result).__name__}"
                )
            name = self._object.name
            for channel in result.tracks:
                if self._host.is_locked(name, channel):
                    raise ValueError(f"channel: {name}.{channel} is locked")
            return {name: result}
        if self._single:
            if not isinstance(result, TrackEdit):
                raise ValueError(
                    f"fn: a track edit returns its TrackEdit, got {type(result).__name__}"
                )
            result = {next(iter(self._tracks)): result}
        if not isinstance(result, Mapping):
            raise ValueError(
                "fn: an edit of several tracks returns {(object, channel): TrackEdit}, got "
                f"{type(result).__name__}"
            )
        out: Edits = {}
        for key, record in result.items():
            if key not in self._tracks or not isinstance(record, TrackEdit):
                raise ValueError(f"fn: expected a TrackEdit for a target track, got {key!r}")
            name, channel = key
            piece = ObjectEdit.keys(channel, record)
            out[name] = out[name].then(piece) if name in out else piece
        return out

    def _restore(self, whole: bool = False) -> None:
        """Put the before-state back: the parts the edit's record says it changed so far, or
        (whole: after fn raised, its changes unrecorded) everything."""
        if self._object is not None and self._object_before is not None:
            changed = None if whole else self._total.get(self._object.name)
            self._object.restore(self._object_before, changed)
        for key, live in self._tracks.items():
            live.restore(self._tracks_before[key])

    def _close(self) -> None:
        self._active = False
        self._host.edit_ended(self)
