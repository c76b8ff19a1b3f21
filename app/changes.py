"""What the Document tells its views after every change: the edit records and the phase.

A ``DocumentChange`` carries, per object, the ``core.edits.ObjectEdit`` of the change (which parts
changed, each touched track's ``TrackEdit``, a path's ``PathEdit``), whether the scene settings
(fps, frame range) changed, the ``SceneEdit`` of an edit of the set of objects (added, removed,
renamed, re-parented, reordered), and the phase: a live drag step, a commit, a cancelled drag, an
undo or a redo. Views repaint from it, never by diffing copies of the model. Qt-free.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from core.edits import ObjectEdit, SceneEdit, TrackEdit

__all__ = ["CANCEL", "COMMIT", "LIVE", "PHASES", "REDO", "UNDO", "DocumentChange"]

LIVE = "live"
"""A step of a gesture in progress (a drag): more steps and a commit or cancel follow."""
COMMIT = "commit"
"""An edit became an undo step: a one-shot edit, or the end of a gesture."""
CANCEL = "cancel"
"""A gesture was abandoned: its before-state is back."""
UNDO = "undo"
REDO = "redo"
PHASES = (LIVE, COMMIT, CANCEL, UNDO, REDO)


@dataclass(frozen=True)
class DocumentChange:
    """One change of the document's scene, with the records of what changed (module doc).

    ``redraws`` is False for the commit that ends a gesture: the model did not change since its
    last live step (the records then describe the whole gesture), so a view that followed the
    steps has nothing to redraw, only what it defers until a gesture ends.
    """

    phase: str
    objects: Mapping[str, ObjectEdit] = field(default_factory=lambda: MappingProxyType({}))
    settings: bool = False
    redraws: bool = True
    structure: SceneEdit | None = None
    """The record of an organising edit (objects added, removed, renamed, re-parented,
    reordered: ``core.organise``), None for any other change."""

    def __post_init__(self) -> None:
        if self.phase not in PHASES:
            raise ValueError(f"phase: expected one of {', '.join(PHASES)}, got {self.phase!r}")
        object.__setattr__(self, "objects", MappingProxyType(dict(self.objects)))

    def touches(self, name: str) -> bool:
        """Whether the object called name changed."""
        return name in self.objects

    def parts(self, name: str) -> frozenset[str]:
        """What changed on the object called name (``core.edits.OBJECT_PARTS``; empty: nothing)."""
        edit = self.objects.get(name)
        return frozenset() if edit is None else edit.parts

    def track(self, name: str, channel: str) -> TrackEdit | None:
        """The record of the keys of name's channel, or None if that track did not change."""
        edit = self.objects.get(name)
        return None if edit is None else edit.tracks.get(channel)

    def tracks(self) -> Iterator[tuple[str, str, TrackEdit]]:
        """Every changed track as (object, channel, record)."""
        for name, edit in self.objects.items():
            for channel, record in edit.tracks.items():
                yield name, channel, record

    def key_edits(self) -> Iterator[tuple[str, str, TrackEdit]]:
        """(object, channel, record) of every existing track whose keys changed."""
        for name, edit in self.objects.items():
            if "keys" in edit.parts:
                for channel, record in edit.tracks.items():
                    yield name, channel, record

    def reshaped(self) -> list[str]:
        """The objects with a change other than their tracks' keys: path, timing, orientation,
        scale, the set of channels… (what a view that shows whole objects redraws)."""
        return [name for name, edit in self.objects.items() if edit.parts - {"keys"}]

    def dispatch(
        self,
        on_keys: Callable[[str, str], object] | None = None,
        on_object: Callable[[str], object] | None = None,
        on_settings: Callable[[], object] | None = None,
    ) -> None:
        """For a view that redraws whole tracks or objects: on_keys(object, channel) for each
        track whose keys changed, on_object(name) for each object changed otherwise
        (``reshaped``), on_settings() for fps and frame range; nothing for the commit that ends a
        gesture (``redraws`` False)."""
        if not self.redraws:
            return
        if on_keys is not None:
            for name, channel, _ in self.key_edits():
                on_keys(name, channel)
        if on_object is not None:
            for name in self.reshaped():
                on_object(name)
        if on_settings is not None and self.settings:
            on_settings()

    @property
    def live(self) -> bool:
        """Whether a gesture is still going on (more steps will follow)."""
        return self.phase == LIVE
