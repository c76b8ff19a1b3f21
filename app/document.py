"""The Document: the open scene, its undo stack, the selection, the locks and the change signal.

It is the only door from the views into core. Views read ``document.scene`` freely but change it
only through the Document: one-shot edits (``insert_keys``, ``delete_keys``, ``move_path_point``,
...) or live edits for drags (``begin_edit`` → ``LiveEdit.apply`` as the mouse moves →
``commit`` on release, ``cancel`` on Esc; ``app.live_edit``). Every edit ends as one undo command
(``app.commands.EditCommand``) with a user-facing text, and every change — a drag step, a commit,
a cancel, an undo, a redo — is announced once by ``changed(DocumentChange)``, which carries the
edit records (``app.changes``): views repaint from those, never by diffing copies.
``sceneSettingsChanged`` is gone: a settings change is a ``DocumentChange`` with ``settings``.

``modified`` follows the undo stack's clean state: saving marks it clean, new/open clear it.
Objects and tracks are named, never held: views look them up by name after every signal.

The selection is view state kept here so every view agrees: the selected objects (the graph
editor shows all their tracks) with one active object among them (the views that show one object
show it), and the selected keys, which follow every edit by its records (``app.selection``).
Names that leave the scene leave the selection. A locked track (``set_locked``) refuses every
edit, from whichever view it comes.

Object operations (``add_object``, ``add_shape``, ``add_camera``, ``duplicate_objects``,
``delete_objects``, ``rename_object``, ``reparent_object``, ``move_objects``, ``reorder_object``)
change the set of objects through ``core.organise``; each is one undo step that keeps the
scene's arrangement before and after, and its ``DocumentChange`` carries the ``SceneEdit``
(renames carry the selection and the locks along).

Live edits end early when the document needs a consistent state: an undo or redo, new/open
cancel every open edit (the before-state comes back), a new edit of an overlapping target or a
save commits it.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
from PySide6.QtCore import QObject, QTimer, Signal
from PySide6.QtGui import QUndoStack

from app.changes import COMMIT, DocumentChange
from app.commands import (
    EditCommand,
    Settings,
    SettingsState,
    StructureState,
    put_settings,
    scene_settings,
)
from app.describe import (
    extrapolation_text,
    interpolation_label,
    key_count_text,
    key_tool_text,
    object_count_text,
    smoothing_label,
    tangent_label,
)
from app.live_edit import LiveEdit
from app.pose_cache import PoseCache
from app.pose_edit import keyed_with
from app.selection import (
    HANDLE_SIDES,
    HandleSelection,
    Selection,
    pruned,
    pruned_handles,
    remapped_handles,
)
from core import keytools, organise, validate
from core.easing import EASING_DIRECTIONS, EASING_FAMILIES
from core.edits import OBJECT_PARTS, ObjectEdit, SceneEdit, TrackEdit
from core.euler import (
    EULER_ORDERS,
    euler_curves,
    with_key_angles,
    with_key_inserted,
    without_key,
)
from core.expressions import parse
from core.organise import Arrangement, arrange
from core.orientation import (
    FixedOrientation,
    KeyedOrientation,
    OrientationContext,
    OrientationMode,
    PathOrientation,
)
from core.paths import (
    convert_path,
    insert_point,
    kind_of,
    move_point,
    path_from_points,
    remove_point,
)
from core.quaternion import Quaternion
from core.render import RenderSettings
from core.scene import (
    BANK_CHANNEL,
    BUILTIN_CHANNELS,
    FOV_CHANNEL,
    POSITION_CHANNELS,
    SCALE_CHANNEL,
    Camera,
    Marker,
    Scene,
    SceneObject,
)
from core.scene_io import load_scene, save_scene
from core.shape import ShapeKeys
from core.timing import EaseTiming, PathMotion, timing_span
from core.track import EXTRAPOLATIONS, SMOOTHINGS, KeyClipboard, Track, TrackDelta

__all__ = ["Document", "History", "LiveEdit", "Selection", "SelectionInput"]

POSE_WORK_SECONDS = 0.004
"""The most one idle-time turn spends evaluating planned frames (``Document.plan_poses``)."""
VALUES_AHEAD = 256
"""While playing, an object's place or track asked for at the current frame is evaluated for
this many of the planned frames in one vectorised pass (it costs about what one frame does)."""

SelectionInput = Mapping[tuple[str, str], Iterable[int]]
HandleInput = Mapping[tuple[str, str], Iterable[tuple[int, str]]]
TrackKey = tuple[str, str]


@dataclass(frozen=True)
class History:
    """The undo history as data: ``base`` (the scene before the first step, the Document's own:
    read it, never change it — copy it to replay steps on it; its
    ``base_serial`` changes whenever the base does: another scene, or steps the undo limit
    dropped), the ``steps`` bottom first, the undo ``index`` and the ``clean`` index (−1 when no
    state of the history is the saved one)."""

    base: Scene
    base_serial: int
    steps: list[EditCommand]
    index: int
    clean: int


def _changed_value(key: tuple[str, ...], change: DocumentChange) -> bool:
    """Whether a value ``Document._at_current`` keeps under key ("place", object) or ("keys",
    object, channel) can differ after change (``Document._forget_values``)."""
    if key[0] == "place":
        return True
    _, name, channel = key
    edit = change.objects.get(name)
    return edit is not None and ("channels" in edit.parts or channel in edit.tracks)


class Document(QObject):
    """The open scene with its undo stack, file path, selection, locks and current frame."""

    sceneReplaced = Signal()
    changed = Signal(object)
    """A ``DocumentChange``: what changed and in which phase (module doc)."""
    selectionChanged = Signal()
    currentFrameChanged = Signal(float)
    modifiedChanged = Signal(bool)
    pathChanged = Signal(object)
    locksChanged = Signal()
    activeChannelChanged = Signal()
    """The active channel (``active_channel``: the one the inspector's expression field edits)
    changed."""
    autoKeyChanged = Signal(bool)
    pendingChanged = Signal()
    """The unkeyed values (``pending``) changed: set by an edit with auto-key off, dropped by
    keying, reverting, a frame change or an edit of their track."""

    rotationViewChanged = Signal()
    """The selected rotation key or an object's Euler order changed (``selected_rotation_key``,
    ``euler_order``: view state)."""

    def __init__(
        self, scene: Scene | None = None, parent: QObject | None = None, undo_limit: int = 0
    ) -> None:
        """scene: the scene to edit (None: an empty one); unmodified, with no file; undo_limit:
        the most undo steps kept (0: no limit), which bounds the memory a long session takes."""
        super().__init__(parent)
        if scene is not None and not isinstance(scene, Scene):
            raise ValueError(f"scene: expected a Scene or None, got {type(scene).__name__}")
        self._scene = scene if scene is not None else Scene()
        self._undo_stack = QUndoStack(self)
        self._undo_limit = 0
        self.set_undo_limit(undo_limit)
        self._undo_stack.cleanChanged.connect(self._on_clean_changed)
        self._file_path: Path | None = None
        self._current_frame = float(self._scene.frame_range[0])
        self._selected_object: str | None = None
        self._selected_objects: tuple[str, ...] = ()
        self._selected_keys: Selection = {}
        self._selected_handles: HandleSelection = {}
        self._locked: set[TrackKey] = set()
        self._active_channel: TrackKey | None = None
        self._rotation_key: tuple[str, int] | None = None
        self._euler_orders: dict[str, str] = {}
        self._live: list[LiveEdit] = []
        self._poses = PoseCache()
        # Values at the current frame (below), by ("place", object) or ("keys", object, channel).
        self._at_frame: dict[tuple[str, ...], Any] = {}
        self._ahead: dict[tuple[str, ...], dict[float, Any]] = {}  # at the planned frames
        self._upcoming: tuple[float, ...] = ()  # the last plan (``plan_poses``)
        self._pose_work = QTimer(self)  # evaluates planned frames in idle moments
        self._pose_work.setInterval(0)
        self._pose_work.timeout.connect(self._work_on_poses)
        self._base = copy.deepcopy(self._scene)
        self._base_serial = 0
        self._history: list[EditCommand] = []  # the stack's commands, bottom first
        self._auto_key = False
        self._pending: dict[TrackKey, float] = {}
        self._pending_orientation: dict[str, Quaternion] = {}
        self._pending_poses: dict[str, tuple[Any, Any]] | None = None
        self._showing_unkeyed = False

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
    def undo_limit(self) -> int:
        """The most undo steps kept (0: no limit)."""
        return self._undo_limit

    def set_undo_limit(self, limit: int) -> None:
        """Keep at most limit undo steps (0: all). Qt changes a stack's limit only while it is
        empty: a limit set with steps on the stack applies from the next new scene or open."""
        if isinstance(limit, bool) or not isinstance(limit, int) or limit < 0:
            raise ValueError(f"limit: expected an integer ≥ 0, got {limit!r}")
        self._undo_limit = limit
        if self._undo_stack.count() == 0:
            self._undo_stack.setUndoLimit(limit)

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
        the same frame; after an edit only the edited objects and their dependents are evaluated
        again (``app.pose_cache``). Treat the poses as read-only."""
        f = float(self._current_frame if frame is None else frame)
        if f == self._current_frame and (self._pending or self._pending_orientation):
            return dict(self._poses_with_pending())
        return self._poses.poses(self._scene, f)

    def plan_poses(self, frames: Sequence[float]) -> None:
        """The frames about to be shown, likeliest first (playback's next ones, or paused those
        around the one moved to: ``Playback.nearby``): evaluated ahead, a few milliseconds at a
        time when the editor is idle (``app.pose_cache``)."""
        self._poses.plan(self._scene, frames)
        self._upcoming = tuple(map(float, frames))
        if not self._pose_work.isActive():
            self._pose_work.start()

    def _work_on_poses(self) -> None:
        if not self._poses.work(POSE_WORK_SECONDS):
            self._pose_work.stop()

    def local_position(self, name: str) -> Any:
        """The object's ``local_position`` at the current frame (3,), keyed values only; the
        path view, the inspector and others ask for it at every frame: evaluated once until
        the frame or anything in the scene changes (while playing, for the planned frames at
        once: ``VALUES_AHEAD``). Treat it as read-only."""
        obj = self.scene_object(name)
        return self._at_current(("place", name), obj.local_position)

    def keyed_value(self, name: str, channel: str) -> float:
        """The object's track ``channel`` at the current frame (its keys, not an unkeyed value),
        remembered as ``local_position`` is."""
        track = self.scene_object(name).tracks[channel]
        return float(self._at_current(("keys", name, channel), track.evaluate).reshape(-1)[0])

    def _at_current(self, key: tuple[str, ...], evaluate: Callable[[Any], Any]) -> Any:
        """evaluate(current frame), remembered under key until the frame or the scene changes.
        A frame playback planned is evaluated with the planned frames after it, in one pass."""
        value = self._at_frame.get(key)
        if value is not None:
            return value
        frame = self._current_frame
        ahead = self._ahead.get(key)
        if ahead is None or frame not in ahead:
            frames = self._upcoming
            if frame in frames:
                start = frames.index(frame)
                frames = frames[start : start + VALUES_AHEAD]
                values = np.asarray(evaluate(np.array(frames)))
                if len(self._ahead) > 64:  # objects selected one after another while playing
                    self._ahead.clear()
                ahead = self._ahead[key] = dict(zip(frames, values, strict=True))
            else:
                ahead = {frame: np.asarray(evaluate(frame))}
        value = self._at_frame[key] = ahead[frame]
        return value

    def set_current_frame(self, frame: float) -> None:
        """Set the current frame (not clamped to the frame range); emits if it changed."""
        value = validate.finite(frame, "frame")
        if value != self._current_frame:
            self.revert_pending()  # as Blender: a frame change shows the keyed values again
            self._current_frame = value
            self._at_frame.clear()
            self.currentFrameChanged.emit(value)

    # -- selection ----------------------------------------------------------------------------

    @property
    def selected_object(self) -> str | None:
        """The active object (or camera): the last one chosen of ``selected_objects``, or None.

        Views that show one object (path view, ease profile, inspector, timeline) show this one.
        """
        return self._selected_object

    def active_node(self) -> Any:
        """The active object (``selected_object``) itself, or None when there is none (or it is
        gone)."""
        name = self._selected_object
        if name is None:
            return None
        try:
            return self.scene_object(name)
        except ValueError:
            return None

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
            if not isinstance(name, str) or not self._exists(name):
                raise ValueError(f"names: no object named {name!r}")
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

    @property
    def selected_handles(self) -> HandleSelection:
        """Handles selected on their own: (object, channel) → (key index, "left"/"right") (a
        copy; a selected key stands for its handles too, ``app.selection``)."""
        return dict(self._selected_handles)

    def set_selection(self, keys: SelectionInput, handles: HandleInput) -> None:
        """Replace the key and the handle selection at once; emits once if either changed."""
        chosen = self._checked_selection(keys)
        picked = self._checked_handles(handles)
        if (chosen, picked) != (self._selected_keys, self._selected_handles):
            self._selected_keys, self._selected_handles = chosen, picked
            self.selectionChanged.emit()

    def set_selected_handles(self, mapping: HandleInput) -> None:
        """Replace the handle selection (the keys' stays); emits if it changed."""
        self.set_selection(self._selected_keys, mapping)

    def _checked_handles(self, mapping: HandleInput) -> HandleSelection:
        if not isinstance(mapping, Mapping):
            raise ValueError(f"handles: expected a mapping, got {type(mapping).__name__}")
        out: HandleSelection = {}
        for key, handles in mapping.items():
            if not (isinstance(key, tuple) and len(key) == 2):
                raise ValueError(f"handles: expected (object, channel) keys, got {key!r}")
            count = len(self.track(*key))
            chosen: set[tuple[int, str]] = set()
            for handle in handles:
                if not (isinstance(handle, tuple) and len(handle) == 2):
                    raise ValueError(f"handles: expected (key index, side) pairs, got {handle!r}")
                index, side = handle
                validate.choice(side, HANDLE_SIDES, "handle side")
                chosen.add((validate.index(index, count, "handle index"), side))
            if chosen:
                out[key] = frozenset(chosen)
        return out

    def _checked_selection(self, mapping: SelectionInput) -> Selection:
        """A selection with every key checked against its track: (object, channel) → indices."""
        if not isinstance(mapping, Mapping):
            raise ValueError(f"selection: expected a mapping, got {type(mapping).__name__}")
        out: Selection = {}
        for key, indices in mapping.items():
            if not (isinstance(key, tuple) and len(key) == 2):
                raise ValueError(f"selection: expected (object, channel) keys, got {key!r}")
            count = len(self.track(*key))
            chosen = frozenset(validate.index(i, count, "selection index") for i in indices)
            if chosen:
                out[key] = chosen
        return out

    # -- locks --------------------------------------------------------------------------------

    def is_locked(self, obj: str, channel: str) -> bool:
        """Whether obj's channel is locked: no edit changes it, from any view."""
        return (obj, channel) in self._locked

    @property
    def locked_tracks(self) -> frozenset[TrackKey]:
        """Every locked (object, channel)."""
        return frozenset(self._locked)

    def set_locked(self, obj: str, channel: str, locked: bool) -> None:
        """Lock or unlock obj's channel (not an undo step: it protects, it changes nothing)."""
        self.track(obj, channel)
        key = (obj, channel)
        if locked == (key in self._locked):
            return
        if locked:
            self._commit_overlapping([key])
            self._locked.add(key)
        else:
            self._locked.discard(key)
        self.locksChanged.emit()

    # -- lookups ------------------------------------------------------------------------------

    def scene_object(self, name: str) -> SceneObject:
        """The object (or the camera) called name; ValueError if there is none."""
        try:
            return self._scene.node(name)
        except ValueError:
            raise ValueError(f"obj: no object named {name!r}") from None

    def path_motion(self, name: str | None) -> PathMotion | None:
        """The path motion moving the object called name, or None (no such object, or it is
        placed by x/y/z tracks)."""
        if name is None or not self._exists(name):
            return None
        motion = self.scene_object(name).position
        return motion if isinstance(motion, PathMotion) else None

    def track(self, obj: str, channel: str) -> Track:
        """The track of obj's channel; ValueError if there is none."""
        track = self.scene_object(obj).tracks.get(channel)
        if track is None:
            raise ValueError(f"channel: object {obj!r} has no track {channel!r}")
        if not isinstance(track, Track):
            raise ValueError(f"channel: {obj!r}.{channel} is a {type(track).__name__}, not a Track")
        return track

    def _exists(self, name: str) -> bool:
        try:
            self._scene.node(name)
        except ValueError:
            return False
        return True

    def _key_count(self, obj: str, channel: str) -> int | None:
        if not self._exists(obj):
            return None
        track = self._scene.node(obj).tracks.get(channel)
        return None if track is None else len(track)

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

    def open_scene(self, scene: Scene, path: str | PathLike[str]) -> None:
        """Show a scene read from path elsewhere (``app.scene_loader``) as ``open_file`` would."""
        if not isinstance(scene, Scene):
            raise ValueError(f"scene: expected a Scene, got {type(scene).__name__}")
        self._replace(scene, Path(path))

    def recover(
        self,
        base: Scene,
        steps: Sequence[EditCommand],
        index: int,
        clean: int,
        path: str | PathLike[str] | None,
    ) -> None:
        """Open recovered work: ``base`` with ``steps`` replayed up to ``index``, the steps on the
        undo stack (redo-able past the index), clean at ``clean`` (−1: no saved state), the file
        ``path`` (``app.recovery``)."""
        if not 0 <= index <= len(steps) or not -1 <= clean <= len(steps):
            raise ValueError(f"index, clean: {index}, {clean} for {len(steps)} steps")
        start = copy.deepcopy(base)
        for step in steps:
            step.apply_to(base, after=True)
        self._replace(base, None if path is None else Path(path))
        self._base, self._base_serial = start, self._base_serial + 1
        stack = self._undo_stack
        if self._undo_limit and len(steps) > self._undo_limit:
            stack.setUndoLimit(0)  # every recovered step stays; the limit returns at new/open
        for step in steps:
            stack.push(step)  # its first redo does nothing: the scene already holds it
        self._history = list(steps)
        if clean < 0:
            stack.resetClean()
        else:
            stack.setIndex(clean)
            stack.setClean()
        stack.setIndex(index)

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
        self.end_live_edits()
        had_selection = (
            bool(self._selected_objects)
            or bool(self._selected_keys)
            or bool(self._selected_handles)
        )
        old_path, old_frame = self._file_path, self._current_frame
        self._scene = scene
        self._poses.changed()
        self._at_frame.clear()
        self._ahead.clear()
        self._drop_pending(lambda _key: True, emit=False)
        self._file_path = path
        self._selected_object = None
        self._selected_objects = ()
        self._selected_keys = {}
        self._selected_handles = {}
        had_locks = bool(self._locked)
        self._locked.clear()
        self._active_channel = None
        self._rotation_key = None
        self._euler_orders.clear()
        self._current_frame = float(scene.frame_range[0])
        self._undo_stack.clear()
        self._undo_stack.setUndoLimit(self._undo_limit)
        self._base = copy.deepcopy(scene)
        self._base_serial += 1
        self._history = []
        self.sceneReplaced.emit()
        if had_locks:
            self.locksChanged.emit()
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
        self.end_live_edits()
        self._undo_stack.undo()

    def redo(self) -> None:
        """Redo the next command (open live edits are cancelled first)."""
        self.end_live_edits()
        self._undo_stack.redo()

    # -- the hosts' side: what LiveEdit and EditCommand call -----------------------------------

    def end_live_edits(self) -> None:
        """Cancel every open live edit (before an undo, redo, new or open)."""
        for edit in list(self._live):
            edit.cancel()

    def put_states(
        self,
        tracks: Sequence[tuple[str, str, TrackDelta, bool]],
        objects: Sequence[tuple[str, SceneObject]],
        settings: Settings | None,
        structure: Arrangement | None = None,
    ) -> None:
        """Redo or undo track deltas and restore object snapshots, in place, and put an
        arrangement of the objects back (undo and redo)."""
        if structure is not None:
            arrange(self._scene, structure)
        for name, channel, delta, forward in tracks:
            self.track(name, channel).apply_delta(delta, forward)
        for name, obj in objects:
            self.scene_object(name).restore(obj)
        if settings is not None:
            put_settings(self._scene, settings)

    def announce(
        self, change: DocumentChange, selection: Selection, handles: HandleSelection | None = None
    ) -> None:
        """Set the key selection and the handle selection (None: the current one follows the
        change's records), keys and handles that no longer exist dropped, and emit the change,
        then selectionChanged if the selection changed."""
        before = (
            self._selected_object,
            self._selected_objects,
            self._selected_keys,
            self._selected_handles,
        )
        if change.structure is not None and change.structure.renamed:
            self._follow_renames(change.structure)
        self._selected_keys = pruned(selection, self._key_count)
        if handles is None:
            handles = remapped_handles(self._selected_handles, change)
        self._selected_handles = pruned_handles(handles, self._key_count)
        objects = tuple(name for name in self._selected_objects if self._exists(name))
        if objects != self._selected_objects:
            self._selected_objects = objects
            if self._selected_object not in objects:
                self._selected_object = objects[-1] if objects else None
        self._locked = {key for key in self._locked if self._key_count(*key) is not None}
        if change.settings:
            self._poses.changed()
        elif change.objects:
            self._poses.changed(change.objects)
        self._forget_values(change)
        self._pending_poses = None
        self._follow_pending(change)
        self.changed.emit(change)
        after = (
            self._selected_object,
            self._selected_objects,
            self._selected_keys,
            self._selected_handles,
        )
        if after != before:
            self.selectionChanged.emit()

    def _forget_values(self, change: DocumentChange) -> None:
        """Drop the values remembered at the current frame (``_at_current``) that a change can
        have changed: a track's keyed value goes with an edit of that track (or of its object's
        channels), every local position with any object's edit (an expression on x, y or z may
        read any object), everything with the settings or the objects' arrangement."""
        if change.settings or change.structure is not None:
            self._at_frame.clear()
            self._ahead.clear()
            return
        if not change.objects:
            return
        for cache in (self._at_frame, self._ahead):
            for key in [key for key in cache if _changed_value(key, change)]:
                del cache[key]

    def _follow_renames(self, edit: SceneEdit) -> None:
        """The selected objects, handles and the locks under the names a rename gave them."""
        names = edit.renamed
        objects = tuple(names.get(name, name) for name in self._selected_objects)
        self._selected_objects = objects
        if self._selected_object is not None:
            self._selected_object = names.get(self._selected_object, self._selected_object)
        self._locked = {(names.get(obj, obj), channel) for obj, channel in self._locked}
        self._euler_orders = {names.get(k, k): v for k, v in self._euler_orders.items()}
        if self._rotation_key is not None:
            obj, index = self._rotation_key
            self._rotation_key = (names.get(obj, obj), index)
        self._selected_handles = {
            (names.get(obj, obj), channel): handles
            for (obj, channel), handles in self._selected_handles.items()
        }

    def edit_changed(
        self, change: DocumentChange, selection: Selection, handles: HandleSelection | None = None
    ) -> None:
        """A live edit's step, commit or cancel (``app.live_edit.EditHost``)."""
        self.announce(change, selection, handles)

    def edit_ended(self, edit: LiveEdit) -> None:
        """A live edit is over: forget it."""
        if edit in self._live:
            self._live.remove(edit)

    def push(self, command: EditCommand) -> None:
        """Put a finished edit on the undo stack (and keep the history's base: the steps the
        undo limit drops from the bottom are applied to it)."""
        index = self._undo_stack.index()
        self._undo_stack.push(command)
        kept = self._history[:index]  # a push discards the steps that were undone
        stack = self._undo_stack
        bottom = stack.command(0) if stack.count() else None
        serial = getattr(bottom, "serial", command.serial)
        while kept and kept[0].serial != serial:
            kept.pop(0).apply_to(self._base, after=True)
            self._base_serial += 1
        self._history = [*kept, command]

    def history(self) -> History:
        """The undo history as data (``History``): what recovery files keep, so that recovered
        work can still be undone step by step."""
        return History(
            self._base,
            self._base_serial,
            list(self._history),
            self._undo_stack.index(),
            self._undo_stack.cleanIndex(),
        )

    # -- live edits ---------------------------------------------------------------------------

    def begin_edit(self, text: str, obj: str, channel: str | None = None) -> LiveEdit:
        """Open a live edit of obj's channel track (or of the object itself if channel is None).

        An open edit of an overlapping target is committed first; a locked track is refused.
        """
        self._commit_overlapping([(obj, channel)])
        edit = LiveEdit(self, text, obj, channel)
        self._live.append(edit)
        return edit

    def begin_keys_edit(self, text: str, channels: Iterable[TrackKey]) -> LiveEdit:
        """Open one live edit of several tracks (a drag of keys in several channels): fn gets a
        dict (object, channel) → live Track, and commit pushes one command for all of them."""
        pairs = list(channels)
        self._commit_overlapping(pairs)
        edit = LiveEdit(self, text, None, None, pairs)
        self._live.append(edit)
        return edit

    def apply_edit(
        self, text: str, obj: str, fn: Callable[[Any], Any], channel: str | None = None
    ) -> bool:
        """A one-shot edit by function (``LiveEdit``'s contract: fn returns its record), one undo
        step, announced once; fn raising changes nothing. Returns whether a command was pushed."""
        before = self._undo_stack.index()
        self._one_shot(text, fn, obj=obj, channel=channel)
        return self._undo_stack.index() != before

    def _one_shot(
        self,
        text: str,
        fn: Callable[[Any], Any],
        obj: str | None = None,
        channel: str | None = None,
        channels: Iterable[TrackKey] | None = None,
        select_targets: bool = False,
    ) -> LiveEdit:
        """A quiet live edit applied once and committed (the edit, for its records)."""
        pairs = None if channels is None else list(channels)
        self._commit_overlapping(pairs if pairs is not None else [(obj, channel)])
        edit = LiveEdit(self, text, obj, channel, pairs, select_targets=select_targets, quiet=True)
        self._live.append(edit)
        try:
            edit.apply(fn)
        except BaseException:
            edit.cancel()
            raise
        edit.commit()
        return edit

    def _commit_overlapping(self, targets: Iterable[tuple[str | None, str | None]]) -> None:
        for name, channel in targets:
            if name is None:
                continue
            for edit in list(self._live):
                if edit.overlaps(name, channel):
                    edit.commit()

    # -- one-shot key edits -------------------------------------------------------------------

    def _chosen(self, selection: SelectionInput) -> dict[TrackKey, list[int]]:
        """The selected keys per track, checked and sorted (empty tracks dropped)."""
        return {key: sorted(keys) for key, keys in self._checked_selection(selection).items()}

    def _edit_keys(
        self,
        text: str,
        chosen: Mapping[TrackKey, Any],
        fn: Callable[[Track, Any], TrackEdit],
        select_targets: bool = False,
    ) -> Selection:
        """fn(track, argument) on every chosen track, as one undo step; returns the keys the
        edit acted on, by track (``TrackEdit.targets``)."""
        if not chosen:
            return {}

        def edit(tracks: dict[TrackKey, Track]) -> dict[TrackKey, TrackEdit]:
            return {key: fn(tracks[key], argument) for key, argument in chosen.items()}

        done = self._one_shot(text, edit, channels=list(chosen), select_targets=select_targets)
        return {
            (name, channel): frozenset(record.targets.tolist())
            for name, object_edit in done.edits.items()
            for channel, record in object_edit.tracks.items()
        }

    def insert_keys(
        self,
        channels: Iterable[TrackKey],
        frame: float,
        value: float | None = None,
        cycle_aware: bool = True,
    ) -> Selection:
        """Insert a key at frame on each (object, channel) (on the curve if value is None) as one
        undo step, "Insert 3 keys"; the new keys become the selection of their tracks (a frame
        within KEY_MERGE of a key updates that key). cycle_aware: a frame in a cyclic repeat of
        a track keys the frame inside its cycle that shows there (``Track.cycle_key``), so the
        cycle stays (False: the key goes at frame, widening the cycle). Returns the new keys by
        track."""
        f = validate.finite(frame, "frame")
        v = None if value is None else validate.finite(value, "value")
        here = v is None and f == self._current_frame  # an unkeyed value is keyed as it shows
        chosen = {key: self._pending.get(key) if here else v for key in channels}
        for key in chosen:
            self.track(*key)
        return self._edit_keys(
            key_count_text("Insert", len(chosen)),
            chosen,
            lambda track, value: track.insert_key(
                *(track.cycle_key(f, value) if cycle_aware else (f, value))
            ),
            select_targets=True,
        )

    def insert_key(
        self,
        obj: str,
        channel: str,
        frame: float,
        value: float | None = None,
        cycle_aware: bool = True,
    ) -> int:
        """Insert a key (on the curve if value is None) and return its index: "Insert 1 key"
        (cycle_aware as ``insert_keys``).

        A frame within KEY_MERGE of a key updates that key. A channel without a track gets a new
        one-key track (value None: 1 for "scale", else 0). The new key becomes the selection of
        its track.
        """
        f = validate.finite(frame, "frame")
        v = None if value is None else validate.finite(value, "value")
        target = self.scene_object(obj)
        if channel in target.tracks:
            keys = self.insert_keys([(obj, channel)], f, v, cycle_aware)
            return sorted(keys[(obj, channel)])[0]
        if channel in target.expressions:
            raise ValueError(
                f"channel: {obj}.{channel} is an expression channel (Convert to Keys first)"
            )
        validate.name(channel, "channel")
        if v is None and f == self._current_frame:
            v = self._pending.get((obj, channel))
        start = v if v is not None else (1.0 if channel == SCALE_CHANNEL else 0.0)
        track = Track.from_keys([f], [start])

        def add(o: SceneObject) -> ObjectEdit:
            return o.set_track(channel, track)

        self._one_shot(key_count_text("Insert", 1), add, obj=obj, select_targets=True)
        return 0

    def delete_keys(self, selection: SelectionInput) -> None:
        """Delete keys of one or more tracks: "Delete 2 keys". A track that loses every key
        loses its channel too, in the same undo step (as Blender removes an emptied F-curve).

        Deleted keys leave the selection; the other selected keys follow their new indices.
        """
        chosen = self._chosen(selection)
        count = sum(len(rows) for rows in chosen.values())
        text = key_count_text("Delete", count)
        emptied = [key for key, rows in chosen.items() if len(rows) == len(self.track(*key))]
        if not emptied:
            self._edit_keys(text, chosen, Track.delete_keys)
            return
        for key in chosen:
            if self.is_locked(*key):
                raise ValueError(f"channel: {key[0]}.{key[1]} is locked")
        self._organise(text, lambda scene: organise.delete_keys(scene, chosen))

    def move_keys(self, selection: SelectionInput, dframe: float, dvalue: float) -> None:
        """Move keys of one or more tracks by (dframe, dvalue): "Move 2 keys"; the moved keys
        stay selected at their new indices."""
        df = validate.finite(dframe, "dframe")
        dv = validate.finite(dvalue, "dvalue")
        chosen = self._chosen(selection)
        count = sum(len(rows) for rows in chosen.values())
        self._edit_keys(
            key_count_text("Move", count), chosen, lambda track, rows: track.move_keys(rows, df, dv)
        )

    def set_interpolation(self, selection: SelectionInput, name: str) -> None:
        """Set the interpolation of the segments starting at the selected keys."""
        text = f"Set interpolation to {interpolation_label(name)}"
        self._edit_keys(
            text, self._chosen(selection), lambda track, rows: track.set_interpolation(rows, name)
        )

    def set_tangent(self, selection: SelectionInput, mode: str) -> None:
        """Set the tangent mode of the selected keys."""
        text = f"Set tangent to {tangent_label(mode)}"
        self._edit_keys(
            text, self._chosen(selection), lambda track, rows: track.set_tangent(rows, mode)
        )

    def set_easing(self, selection: SelectionInput, direction: str) -> None:
        """Set the direction ("in", "out", "in-out") of the easing segments that start at the
        selected keys, each keeping its family (Blender's Key ▸ Easing Mode); constant,
        linear and Bézier segments stay as they are. One undo step."""
        validate.choice(direction, EASING_DIRECTIONS, "direction")

        def ease(track: Track, rows: Any) -> TrackEdit:
            names = np.array(track.interpolations, dtype=object)[np.asarray(sorted(rows))]
            chosen = np.asarray(sorted(rows), dtype=np.intp)
            families = np.array([name.partition("-")[0] for name in names], dtype=object)
            record = TrackEdit.unchanged(len(track))
            for family in np.unique(families[np.isin(families, EASING_FAMILIES)]):
                step = track.set_interpolation(chosen[families == family], f"{family}-{direction}")
                record = record.then(step)
            return record

        label = {"in": "Ease In", "out": "Ease Out", "in-out": "Ease In and Out"}[direction]
        self._edit_keys(f"Set easing to {label}", self._chosen(selection), ease)

    # -- graph editor tools (issue 13 §2): channel settings and handle tools -------------------
    # Kept together here; each is one undo step through ``_edit_keys``, as set_tangent is.

    def _channels(self, channels: Iterable[TrackKey]) -> dict[TrackKey, None]:
        """The (object, channel) tracks, each checked, repeats dropped, in order."""
        if isinstance(channels, str) or not isinstance(channels, Iterable):
            raise ValueError(f"channels: expected (object, channel) pairs, got {channels!r}")
        chosen: dict[TrackKey, None] = {}
        for key in channels:
            if not (isinstance(key, tuple) and len(key) == 2):
                raise ValueError(f"channels: expected (object, channel) pairs, got {key!r}")
            self.track(*key)
            chosen[key] = None
        return chosen

    def set_extrapolation(
        self, channels: Iterable[TrackKey], before: str, after: str | None = None
    ) -> None:
        """Set the extrapolation of whole tracks (after None: the same both sides), one undo
        step: "Set extrapolation to Cycle"."""
        validate.choice(before, EXTRAPOLATIONS, "before")
        end = before if after is None else validate.choice(after, EXTRAPOLATIONS, "after")
        self._edit_keys(
            extrapolation_text(before, end),
            self._channels(channels),
            lambda track, _: track.set_extrapolation(before, end),
        )

    def set_smoothing(self, channels: Iterable[TrackKey], name: str) -> None:
        """Set the auto-handle smoothing of whole tracks (``SMOOTHINGS``), one undo step:
        "Set auto-handle smoothing to Continuous Acceleration"."""
        validate.choice(name, SMOOTHINGS, "name")
        self._edit_keys(
            f"Set auto-handle smoothing to {smoothing_label(name)}",
            self._channels(channels),
            lambda track, _: track.set_smoothing(name),
        )

    def flatten_handles(self, selection: SelectionInput) -> None:
        """Make the selected keys' handles horizontal, one undo step: "Flatten handles of 2
        keys" (``core.keytools``)."""
        chosen = self._chosen(selection)
        count = sum(len(rows) for rows in chosen.values())
        self._edit_keys(key_tool_text("Flatten handles", count), chosen, keytools.flatten_handles)

    def equalize_handles(self, selection: SelectionInput) -> None:
        """Give each selected key's two handles the same reach in frames, one undo step:
        "Equalize handles of 2 keys" (``core.keytools``)."""
        chosen = self._chosen(selection)
        count = sum(len(rows) for rows in chosen.values())
        self._edit_keys(key_tool_text("Equalize handles", count), chosen, keytools.equalize_handles)

    def replace_tracks(self, text: str, tracks: Mapping[TrackKey, Track]) -> None:
        """Make each (object, channel) track a copy of the given one (the graph editor's buffer
        curves swap this way), one undo step called ``text``."""
        chosen: dict[TrackKey, Track] = {}
        for key, track in tracks.items():
            if not isinstance(track, Track):
                raise ValueError(f"tracks: {key!r} maps to a {type(track).__name__}, not a Track")
            chosen[key] = track
        self._channels(chosen)
        self._edit_keys(text, chosen, lambda live, other: live.restore(other))

    # -- end of the graph editor tools ---------------------------------------------------------

    def paste(self, targets: Mapping[TrackKey, tuple[KeyClipboard, float]]) -> Selection:
        """Paste copied keys into several tracks as one undo step, each clipboard's first key at
        its frame: "Paste 5 keys"; the pasted keys become the selection of their tracks."""
        chosen: dict[TrackKey, tuple[KeyClipboard, float]] = {}
        for key, (clipboard, frame) in targets.items():
            if not isinstance(clipboard, KeyClipboard):
                raise ValueError(
                    f"clipboard: expected a KeyClipboard, got {type(clipboard).__name__}"
                )
            self.track(*key)
            if len(clipboard):
                chosen[key] = (clipboard, validate.finite(frame, "frame"))
        count = sum(len(clipboard) for clipboard, _ in chosen.values())
        return self._edit_keys(
            key_count_text("Paste", count),
            chosen,
            lambda track, pasted: track.paste_keys(*pasted),
            select_targets=True,
        )

    def paste_keys(
        self, obj: str, channel: str, clipboard: KeyClipboard, frame: float
    ) -> list[int]:
        """Paste copied keys into one track with the first at frame: "Paste 3 keys"; they become
        the selection of that channel. Returns their indices."""
        pasted = self.paste({(obj, channel): (clipboard, frame)})
        return sorted(pasted.get((obj, channel), frozenset()))

    # -- one-shot scene and object edits ------------------------------------------------------

    def _set_settings(
        self,
        text: str,
        fps: float,
        frame_range: tuple[float, float],
        render: RenderSettings | None = None,
        timeline: tuple[tuple[Marker, ...], tuple[float, float] | None] | None = None,
    ) -> None:
        """One undo step to these settings (timeline: the markers and the preview range);
        nothing when they are the same."""
        for edit in list(self._live):
            edit.commit()
        scene = self._scene
        before = scene_settings(scene)
        try:
            scene.fps = fps
            scene.frame_range = frame_range
            scene.render = scene.render if render is None else render
            if timeline is not None:
                scene.markers, scene.preview_range = timeline
        except ValueError:
            put_settings(scene, before)
            raise
        after = scene_settings(scene)
        if after == before:
            return
        selection = self.selected_keys
        state = SettingsState(before, after)
        command = EditCommand(
            self, text, {}, settings=state, selection_before=selection, selection_after=selection
        )
        self.push(command)
        self.announce(DocumentChange(COMMIT, settings=True), selection)

    def set_frame_range(self, start: float, end: float) -> None:
        """Set the scene's first and last frame (start ≤ end): "Set frame range"."""
        span = (validate.finite(start, "start"), validate.finite(end, "end"))
        self._set_settings("Set frame range", self._scene.fps, span)

    def set_render_settings(self, settings: RenderSettings) -> None:
        """Set how the scene's frames are rendered (size, background, drawn parts): "Set
        render settings"; nothing happens when they are the same."""
        if not isinstance(settings, RenderSettings):
            raise ValueError(f"settings: expected RenderSettings, got {settings!r}")
        scene = self._scene
        self._set_settings("Set render settings", scene.fps, scene.frame_range, settings)

    def set_fps(self, fps: float) -> None:
        """Set the frames per second (> 0): "Set frame rate"."""
        self._set_settings("Set frame rate", validate.finite(fps, "fps"), self._scene.frame_range)

    # -- the timeline's markers and preview range (kept in the scene, each edit one step) ------

    def _set_timeline(
        self, text: str, markers: Iterable[Marker], preview: tuple[float, float] | None
    ) -> None:
        scene = self._scene
        timeline = (tuple(markers), preview)
        self._set_settings(text, scene.fps, scene.frame_range, None, timeline)

    def _marker_index(self, name: str) -> int:
        for i, marker in enumerate(self._scene.markers):
            if marker.name == name:
                return i
        raise ValueError(f"marker: no marker {name!r}")

    def _free_marker_name(self, name: Any, old: str | None = None) -> str:
        if not isinstance(name, str) or not name.strip():
            raise ValueError(f"marker name: expected some text, got {name!r}")
        if name != old and any(m.name == name for m in self._scene.markers):
            raise ValueError(f"marker name: {name!r} is taken")
        return name

    def add_marker(self, frame: float | None = None, name: str | None = None) -> str:
        """A marker at ``frame`` (the current frame) named ``name`` (``F_<frame>`` made unique
        when None; a name in use is refused): "Add marker"; returns its name."""
        at = validate.finite(self._current_frame if frame is None else frame, "marker frame")
        if name is None:
            taken = {m.name for m in self._scene.markers}
            name = base = f"F_{at:g}"
            number = 1
            while name in taken:
                number += 1
                name = f"{base}.{number}"
        name = self._free_marker_name(name)
        markers = (*self._scene.markers, Marker(name, at))
        self._set_timeline(f"Add marker {name}", markers, self._scene.preview_range)
        return name

    def rename_marker(self, old: str, new: str) -> None:
        """Rename marker ``old`` to ``new`` (refused if another marker has it): "Rename marker"."""
        index = self._marker_index(old)
        new = self._free_marker_name(new, old)
        markers = list(self._scene.markers)
        markers[index] = Marker(new, markers[index].frame)
        self._set_timeline(f"Rename marker {old}", markers, self._scene.preview_range)

    def move_marker(self, name: str, frame: float) -> None:
        """Put marker ``name`` at ``frame``: "Move marker"."""
        index = self._marker_index(name)
        markers = list(self._scene.markers)
        markers[index] = Marker(name, validate.finite(frame, "marker frame"))
        self._set_timeline(f"Move marker {name}", markers, self._scene.preview_range)

    def delete_marker(self, name: str) -> None:
        """Remove marker ``name``: "Delete marker"."""
        index = self._marker_index(name)
        markers = [m for i, m in enumerate(self._scene.markers) if i != index]
        self._set_timeline(f"Delete marker {name}", markers, self._scene.preview_range)

    def set_preview_range(self, frames: tuple[float, float] | None) -> None:
        """Play (and loop) inside ``frames`` (first < last) or, with None, the whole frame range:
        "Set preview range" / "Clear preview range"."""
        text = "Clear preview range" if frames is None else "Set preview range"
        if frames is not None:
            frames = (validate.finite(frames[0], "preview start"),
                      validate.finite(frames[1], "preview end"))  # fmt: skip
            if not frames[0] < frames[1]:
                raise ValueError(f"preview range: expected first < last, got {frames!r}")
        self._set_timeline(text, self._scene.markers, frames)

    def _path_edit(self, text: str, obj: str, edit: Callable[[Any], tuple[Any, Any]]) -> None:
        def apply(o: SceneObject) -> ObjectEdit:
            motion = o.position
            if not isinstance(motion, PathMotion):
                raise ValueError(f"obj: object {o.name!r} has no path")
            return o.set_path(*edit(motion.path))

        self.apply_edit(text, obj, apply)

    def move_path_point(self, obj: str, index: int, point: Any) -> None:
        """Move a path point (``core.paths.move_point``): "Move path point"."""
        self._path_edit("Move path point", obj, lambda path: move_point(path, index, point))

    def add_path_point(self, obj: str, index: int, point: Any) -> None:
        """Insert a path point at index (``core.paths.insert_point``): "Add path point"."""
        self._path_edit("Add path point", obj, lambda path: insert_point(path, index, point))

    def delete_path_point(self, obj: str, index: int) -> None:
        """Delete a path point (``core.paths.remove_point``): "Delete path point"."""
        self._path_edit("Delete path point", obj, lambda path: remove_point(path, index))

    def set_shape(self, obj: str, keys: ShapeKeys | None, text: str = "Edit shape") -> None:
        """Give obj key shapes (``core.shape.ShapeKeys``; None removes them): one undo step."""
        self.apply_edit(text, obj, lambda o: o.set_shape(keys))

    def set_timing(self, obj: str, timing: Any) -> None:
        """Give obj's path motion a new timing: "Change ease" (an EaseTiming) or "Change timing"."""
        text = "Change ease" if isinstance(timing, EaseTiming) else "Change timing"
        self.apply_edit(text, obj, lambda o: o.set_timing(timing))

    # -- giving an object its motion (issue 10 §1): draw, convert and remove a path ---------

    def draw_path(self, obj: str, kind: str, points: Any) -> None:
        """Give obj a path of ``kind`` through the points drawn (``core.paths.path_from_points``):
        "Draw path". A path it had is replaced (its timing kept); an object without one moves
        along the new path with a sine ease over the scene's frames."""
        path = path_from_points(kind, points)
        start, end = timing_span(None, self._scene.frame_range)

        def apply(o: SceneObject) -> ObjectEdit:
            if isinstance(o.position, PathMotion):
                return o.set_path(path)
            o.position = PathMotion(path, EaseTiming("sine", start, end))
            return ObjectEdit.make(("path", "timing"))

        self.apply_edit("Draw path", obj, apply)

    def set_path_kind(self, obj: str, kind: str) -> None:
        """Turn obj's path into another kind keeping its points (``core.paths.convert_path``):
        "Convert path to natural"; the same kind changes nothing."""
        motion = self.path_motion(obj)
        if motion is not None and kind_of(motion.path) == kind:
            return
        self._path_edit(f"Convert path to {kind}", obj, lambda path: convert_path(path, kind))

    def remove_path(self, obj: str) -> None:
        """Take obj's path away, the object staying where it is at the current frame: "Remove
        path". Its x/y/z tracks, which were offsets from the path, are shifted by the path's
        point there; a channel without a track gets one key there (so the graph editor shows
        where the object now stands, and auto-key can go on from it)."""
        frame = self._current_frame

        def apply(o: SceneObject) -> ObjectEdit:
            motion = o.position
            if not isinstance(motion, PathMotion):
                raise ValueError(f"obj: object {o.name!r} has no path")
            point = np.zeros(3)
            here = np.asarray(motion.position(frame), dtype=np.float64).reshape(-1)
            point[: here.size] = here
            for channel in POSITION_CHANNELS:
                if channel in o.expressions:
                    raise ValueError(
                        f"obj: {o.name}.{channel} is an expression, which cannot take the path's "
                        "place; make it a keyed channel first"
                    )
            done = ObjectEdit.make(("path", "timing"))
            mode = o.orientation
            if isinstance(mode, PathOrientation):  # it turned with the path: it keeps facing so
                plain = PathOrientation(mode.mode, up=mode.up)  # its bank stays a bank
                facing = plain.orientations(frame, OrientationContext(motion=motion))
                done = done.then(o.set_orientation(FixedOrientation(facing, bank=mode.bank)))
            o.position = None
            for axis, channel in enumerate(POSITION_CHANNELS):
                old = o.tracks.get(channel)
                if old is None:
                    track = Track.from_keys([frame], [float(point[axis])])
                    done = done.then(o.set_track(channel, track))
                elif point[axis] != 0.0:
                    everything = list(range(len(old)))
                    done = done.then(
                        ObjectEdit.keys(channel, old.move_keys(everything, 0.0, point[axis]))
                    )
            return done

        self.apply_edit("Remove path", obj, apply)

    def set_orientation(self, obj: str, mode: OrientationMode) -> None:
        """Give obj another orientation mode (``core.orientation``): "Change orientation";
        refused (ValueError with the reason, nothing changed) if the scene cannot turn it so: a
        path mode without a path, a look-at target that is missing or looks back."""
        if not isinstance(mode, OrientationMode):
            raise ValueError(f"mode: expected an orientation mode, got {mode!r}")
        if isinstance(mode, PathOrientation) and self.path_motion(obj) is None:
            raise ValueError(f"mode: a {mode.mode} orientation needs a path; {obj!r} has none")
        frame = self._current_frame

        def apply(o: SceneObject) -> ObjectEdit:
            done = o.set_orientation(mode)
            self._scene.evaluate(frame)  # raises (and the edit is undone) if it cannot turn so
            return done

        self.apply_edit("Change orientation", obj, apply)

    def add_bank_track(self, obj: str) -> None:
        """Give obj a bank track (degrees about its forward axis) with one key of 0 at the
        current frame: "Add bank track"; refused if it has one."""
        frame = self._current_frame

        def apply(o: SceneObject) -> ObjectEdit:
            if BANK_CHANNEL in o.channels:
                raise ValueError(f"obj: object {o.name!r} has a bank channel already")
            return o.set_track(BANK_CHANNEL, Track.from_keys([frame], [0.0]))

        self.apply_edit("Add bank track", obj, apply)

    # -- object operations (core.organise): add, duplicate, delete, rename, re-parent ----------

    def _organise(
        self, text: str, fn: Callable[[Scene], SceneEdit], select: bool = False
    ) -> SceneEdit:
        """fn(scene) (a ``core.organise`` operation) as one undo step, announced with its
        ``SceneEdit``; fn raising changes nothing. select: the objects it added become the
        object selection."""
        for edit in list(self._live):
            edit.commit()
        scene = self._scene
        objects, camera = list(scene.objects.values()), scene.camera
        try:
            done = fn(scene)
        except BaseException:
            scene.arrange(objects, camera)  # the instances before are untouched (core.organise)
            raise
        if done.is_identity:
            return done
        before, after = organise.arrangements(objects, camera, scene)
        selection_before = self.selected_keys
        selection_after: Selection = {}
        for (obj, channel), keys in selection_before.items():
            name = done.rename(obj)
            changed = done.objects.get(obj)
            record = None if changed is None or name != obj else changed.tracks.get(channel)
            if record is not None:
                keys = record.remap(keys)
            if name is not None and keys:
                selection_after[name, channel] = frozenset(keys)
        command = EditCommand(
            self,
            text,
            {},
            selection_before=selection_before,
            selection_after=selection_after,
            structure=StructureState(before, after, done),
        )
        self.push(command)
        self.announce(DocumentChange(COMMIT, done.objects, structure=done), selection_after)
        if select and done.added:
            self.set_selected_objects(done.added)
        return done

    def add_object(self, name: str = "object", parent: str | None = None) -> str:
        """Add an empty object (the first free name from name: "object", "object.001", …) under
        parent (None: the world) and select it: "Add object". Returns its name."""
        done = self._organise(
            "Add object", lambda scene: organise.add_object(scene, name, parent), select=True
        )
        return done.added[0]

    def add_shape(self, name: str = "shape", parent: str | None = None) -> str:
        """Add an object drawn as its key shape, with a first key shape (a closed 12-point
        circle of radius 1 in its x-y plane) at the current frame, for the Shape view to edit,
        and select it: "Add shape" (names as ``add_object``). Returns its name."""
        frame = self._current_frame
        done = self._organise(
            "Add shape",
            lambda scene: organise.add_shape(scene, frame, name, parent),
            select=True,
        )
        return done.added[0]

    def add_camera(self, name: str = "camera", parent: str | None = None) -> str:
        """Give the scene its camera and select it: "Add camera" (refused if it has one)."""
        done = self._organise(
            "Add camera", lambda scene: organise.add_camera(scene, name, parent), select=True
        )
        return done.added[0]

    def duplicate_objects(self, names: Iterable[str], animation: bool = True) -> list[str]:
        """Duplicate objects ("ball" → "ball.001"), with their animation or standing still
        where they are at the current frame, and select the copies: "Duplicate 2 objects"."""
        chosen = list(dict.fromkeys(names))
        frame = self._current_frame
        done = self._organise(
            object_count_text("Duplicate", len(chosen)),
            lambda scene: organise.duplicate(scene, chosen, frame, animation),
            select=True,
        )
        return list(done.added)

    def duplicate_object(self, name: str, animation: bool = True) -> str:
        """Duplicate one object (``duplicate_objects``) and return the copy's name."""
        return self.duplicate_objects([name], animation)[0]

    def delete_objects(self, names: Iterable[str], children: str = "delete") -> list[str]:
        """Delete objects (or the camera): "Delete 2 objects"; children "delete" deletes their
        descendants too, "keep" re-parents them keeping their world pose at the current frame.
        Refused while an object that stays looks at one that goes. Returns the deleted names."""
        chosen = list(dict.fromkeys(names))
        frame = self._current_frame
        done = self._organise(
            object_count_text("Delete", len(chosen)),
            lambda scene: organise.delete(scene, chosen, frame, children),
        )
        return list(done.removed)

    def rename_object(self, old: str, new: str) -> None:
        """Rename an object or the camera: "Rename 'a' to 'b'"; its children, every look-at
        target, the selection and the locks follow. Refused (ValueError naming the reason) if
        another object has the name."""
        self._organise(f"Rename {old!r} to {new!r}", lambda scene: organise.rename(scene, old, new))

    def reparent_object(self, name: str, parent: str | None, keep_transform: bool = True) -> None:
        """Give an object a new parent (None: the world), keeping its world pose at the current
        frame (or its own pose, keep_transform False): "Parent 'a' to 'b'" / "Clear parent"."""
        frame = self._current_frame
        text = f"Clear parent of {name!r}" if parent is None else f"Parent {name!r} to {parent!r}"
        self._organise(
            text, lambda scene: organise.reparent(scene, name, parent, frame, keep_transform)
        )

    def move_objects(
        self, names: Iterable[str], parent: str | None, index: int | None = None
    ) -> None:
        """Re-parent several objects (a drop in the outliner), each keeping its world pose at
        the current frame, and with index put them there in the scene's order: "Move 2
        objects"."""
        chosen = list(dict.fromkeys(names))
        frame = self._current_frame
        self._organise(
            object_count_text("Move", len(chosen)),
            lambda scene: organise.move(scene, chosen, parent, frame, index),
        )

    def reorder_object(self, name: str, index: int) -> None:
        """Move an object to position index in the scene's order: "Reorder 'a'"."""
        self._organise(f"Reorder {name!r}", lambda scene: organise.reorder(scene, name, index))

    # -- channels (issue 10 §1, issue 11 §2): expression channels, bake to keys, delete, rename --
    # Each edit is one undo step on one object (an object snapshot), refused with a ValueError
    # naming the reason and changing nothing.

    @property
    def active_channel(self) -> TrackKey | None:
        """The (object, channel) last chosen in the graph editor's channel list (view state):
        the channel whose expression the inspector shows, or None."""
        key = self._active_channel
        if key is None or not self._exists(key[0]):
            return None
        return key if key[1] in self._scene.node(key[0]).channels else None

    def set_active_channel(self, key: TrackKey | None) -> None:
        """Make (object, channel) the active channel (None: none); emits activeChannelChanged
        when it changes."""
        if key is not None:
            obj, channel = key
            if channel not in self.scene_object(obj).channels:
                raise ValueError(f"key: object {obj!r} has no channel {channel!r}")
            key = (obj, channel)
        if key != self._active_channel:
            self._active_channel = key
            self.activeChannelChanged.emit()

    def is_builtin_channel(self, obj: str, channel: str) -> bool:
        """Whether obj's channel is one every object has (x, y, z, scale, bank; a camera's fov):
        it can be keyed or deleted, never renamed."""
        builtin = (*BUILTIN_CHANNELS, FOV_CHANNEL) if self._is_camera(obj) else BUILTIN_CHANNELS
        return channel in builtin

    def _is_camera(self, obj: str) -> bool:
        return isinstance(self.scene_object(obj), Camera)

    def _readers(self, obj: str, channel: str) -> list[str]:
        """The expression channels ("cam.x") that read obj's channel."""
        return [
            f"{node.name}.{name}"
            for node in self._scene.nodes()
            for name, expression in node.expressions.items()
            if any(
                r.object == obj and r.channel == channel and not r.world
                for r in expression.references
            )
        ]

    def _custom_name(self, obj: str, channel: Any, label: str) -> str:
        """A name a new or renamed custom channel may take: an identifier (expressions read it
        as ``obj.name``) that no channel of obj has and that is not a built-in channel."""
        if not isinstance(channel, str) or not channel.isidentifier() or channel == "world":
            raise ValueError(
                f"{label}: expected a channel name of letters, digits and _ (not starting with "
                f"a digit, not 'world'), got {channel!r}"
            )
        if self.is_builtin_channel(obj, channel):
            raise ValueError(f"{label}: {channel!r} is a built-in channel")
        if channel in self.scene_object(obj).channels:
            raise ValueError(f"{label}: object {obj!r} already has a channel {channel!r}")
        return channel

    def set_expression(self, obj: str, channel: str, text: str) -> bool:
        """Make obj's channel the expression ``text`` (a track on it is replaced): one undo step
        "Set expression of ball.y". A text that does not parse raises ``ExpressionError`` (its
        column and reason); one that reads an unknown channel or makes a cycle a ValueError;
        either way nothing changes. Returns whether anything changed (the same text: no)."""
        expression = parse(text)
        target = self.scene_object(obj)
        if target.expressions.get(channel) == expression:
            return False
        return self.apply_edit(
            f"Set expression of {obj}.{channel}",
            obj,
            lambda o: o.set_expression(channel, expression),
        )

    def add_expression_channel(self, obj: str, channel: str, text: str) -> None:
        """Give obj a new expression channel (a built-in one without a track, or a custom
        name): one undo step "Add expression channel ball.wobble"; refused if obj has the
        channel, or as ``set_expression``."""
        target = self.scene_object(obj)
        if not self.is_builtin_channel(obj, channel):
            self._custom_name(obj, channel, "channel")
        elif channel in target.channels:
            raise ValueError(f"channel: object {obj!r} already has a channel {channel!r}")
        expression = parse(text)
        self.apply_edit(
            f"Add expression channel {obj}.{channel}",
            obj,
            lambda o: o.set_expression(channel, expression),
        )

    def convert_to_keys(self, obj: str, channel: str, step: float = 1.0) -> int:
        """Bake obj's expression channel to a keyed track, a key every ``step`` frames over the
        scene's frame range (``Scene.to_keys``): one undo step "Convert ball.y to keys".
        Returns the number of keys."""
        size = validate.finite(step, "step")
        if size <= 0.0:
            raise ValueError(f"step: expected a number of frames above 0, got {step!r}")
        if channel not in self.scene_object(obj).expressions:
            raise ValueError(f"channel: {obj}.{channel} is not an expression channel")
        first, last = self._scene.frame_range
        if (last - first) / size > 1e6:
            raise ValueError(f"step: {size:g} frames gives more than a million keys")
        scene = self._scene
        self.apply_edit(
            f"Convert {obj}.{channel} to keys",
            obj,
            lambda o: scene.to_keys(f"{o.name}.{channel}", size),
        )
        return len(self.track(obj, channel))

    def delete_channel(self, obj: str, channel: str) -> None:
        """Remove obj's channel, its track or its expression: one undo step "Delete channel
        ball.wobble". Refused for a locked track, and for a custom channel an expression reads
        (built-in ones are still there to read: their rest value)."""
        target = self.scene_object(obj)
        if channel not in target.channels:
            raise ValueError(f"channel: object {obj!r} has no channel {channel!r}")
        if self.is_locked(obj, channel):
            raise ValueError(f"channel: {obj}.{channel} is locked")
        readers = [] if self.is_builtin_channel(obj, channel) else self._readers(obj, channel)
        if readers:
            raise ValueError(
                f"channel: {obj}.{channel} is read by the expression of {', '.join(readers)}"
            )
        self.apply_edit(f"Delete channel {obj}.{channel}", obj, lambda o: o.remove_track(channel))

    def rename_channel(self, obj: str, old: str, new: str) -> None:
        """Rename one of obj's custom channels (its keys or expression kept): one undo step
        "Rename channel ball.wobble to flap". Refused for built-in channels, a name obj has
        or a built-in one, a locked track, and a channel an expression reads."""
        target = self.scene_object(obj)
        if old not in target.channels:
            raise ValueError(f"old: object {obj!r} has no channel {old!r}")
        if self.is_builtin_channel(obj, old):
            raise ValueError(f"old: {old!r} is a built-in channel (it cannot be renamed)")
        name = self._custom_name(obj, new, "new")
        if self.is_locked(obj, old):
            raise ValueError(f"old: {obj}.{old} is locked")
        readers = self._readers(obj, old)
        if readers:
            raise ValueError(
                f"old: {obj}.{old} is read by the expression of {', '.join(readers)} "
                "(change it first)"
            )

        def rename(o: SceneObject) -> ObjectEdit:
            expression = o.expressions.get(old)
            if expression is not None:
                removed = o.remove_track(old)
                return removed.then(o.set_expression(name, expression))
            track = o.tracks[old]
            removed = o.remove_track(old)
            return removed.then(o.set_track(name, track))

        self.apply_edit(f"Rename channel {obj}.{old} to {name}", obj, rename)
        if self._active_channel == (obj, old):
            self.set_active_channel((obj, name))

    # -- auto-key and unkeyed values ------------------------------------------------------------
    #
    # An unkeyed value (a change of an animated channel made with auto-key off) is view state of
    # the session, kept here and not in the scene: it is not part of the animation (a frame change
    # drops it, as Blender's), it must never reach the saved file or the undo history, and every
    # view (the inspector's orange field, the viewport's marker and pose, the I key) reads it from
    # the one place. While some are pending, ``world_poses`` at the current frame shows them.

    @property
    def auto_key(self) -> bool:
        """Whether a changed value (inspector, viewport gizmo) is keyed at the current frame."""
        return self._auto_key

    def set_auto_key(self, on: bool) -> None:
        """Turn auto-key (the timeline's record toggle) on or off; emits if it changed."""
        if bool(on) != self._auto_key:
            self._auto_key = bool(on)
            self.autoKeyChanged.emit(self._auto_key)

    @property
    def pending(self) -> dict[TrackKey, float]:
        """(object, channel) → an unkeyed value shown at the current frame (a copy)."""
        return dict(self._pending)

    @property
    def pending_orientations(self) -> dict[str, Quaternion]:
        """Object → an unkeyed orientation (relative to its parent) of a keyed orientation."""
        return dict(self._pending_orientation)

    def has_pending(self, obj: str | None = None) -> bool:
        """Whether obj (None: any object) has an unkeyed value or orientation."""
        if obj is None:
            return bool(self._pending or self._pending_orientation)
        return obj in self._pending_orientation or any(name == obj for name, _ in self._pending)

    def set_pending(
        self,
        values: Mapping[TrackKey, float],
        orientations: Mapping[str, Quaternion] | None = None,
    ) -> None:
        """Show unkeyed values of keyed channels (and unkeyed orientations of keyed orientations)
        at the current frame, replacing those given; refused for a channel without keys."""
        checked: dict[TrackKey, float] = {}
        for (obj, channel), value in values.items():
            if channel not in self.scene_object(obj).tracks:
                raise ValueError(f"channel: {obj}.{channel} has no keys to differ from")
            checked[obj, channel] = validate.finite(value, f"{obj}.{channel}")
        turned: dict[str, Quaternion] = {}
        for obj, q in (orientations or {}).items():
            if not isinstance(self.scene_object(obj).orientation, KeyedOrientation):
                raise ValueError(f"orientation: {obj!r} has no orientation keys to differ from")
            turned[obj] = q if isinstance(q, Quaternion) else Quaternion.from_array(q)
        if not checked and not turned:
            return
        self._pending.update(checked)
        self._pending_orientation.update(turned)
        self._pending_changed()

    def revert_pending(self, obj: str | None = None) -> None:
        """Drop the unkeyed values of obj (None: of every object): the keyed ones show again."""
        self._drop_pending(lambda name: obj is None or name == obj)

    def key_pending(self, obj: str | None = None, channels: bool = True) -> None:
        """Key the unkeyed values of obj (None: every object) at the current frame: one undo step
        for the channels ("Insert 2 keys"; channels False leaves them), one for each keyed
        orientation ("Key orientation")."""
        frame = self._current_frame
        chosen = [key for key in self._pending if channels and (obj is None or key[0] == obj)]
        turned = {
            name: q for name, q in self._pending_orientation.items() if obj is None or name == obj
        }
        if chosen:
            self.insert_keys(chosen, frame)
        for name, q in turned.items():

            def key(o: SceneObject, q: Quaternion = q) -> ObjectEdit:
                return o.set_orientation(keyed_with(o.orientation, frame, q))

            self.apply_edit("Key orientation", name, key)

    def _pending_changed(self) -> None:
        self._pending_poses = None
        self.pendingChanged.emit()

    def _drop_pending(self, which: Callable[[str], bool], emit: bool = True) -> None:
        dropped = [key for key in self._pending if which(key[0])]
        turned = [name for name in self._pending_orientation if which(name)]
        for key in dropped:
            del self._pending[key]
        for name in turned:
            del self._pending_orientation[name]
        if (dropped or turned) and emit:
            self._pending_changed()

    def _follow_pending(self, change: DocumentChange) -> None:
        """An edit of a channel's keys (or of an orientation) ends its unkeyed value; so does
        the channel or the object going away."""
        if not self._pending and not self._pending_orientation:
            return
        gone = [
            key
            for key in self._pending
            if change.track(*key) is not None or self._key_count(*key) is None
        ]
        turned = [
            name
            for name in self._pending_orientation
            if "orientation" in change.parts(name)
            or not self._exists(name)
            or not isinstance(self.scene_object(name).orientation, KeyedOrientation)
        ]
        for key in gone:
            del self._pending[key]
        for name in turned:
            del self._pending_orientation[name]
        if gone or turned:
            self.pendingChanged.emit()

    def _poses_with_pending(self) -> dict[str, tuple[Any, Any]]:
        """World poses at the current frame with the unkeyed values in place of the keyed: the
        tracks and orientations are swapped for constants while the scene is evaluated, and put
        back (the scene is the same before and after)."""
        if self._pending_poses is not None:
            return self._pending_poses
        with self.showing_unkeyed():
            poses = self._scene.world_state(self._current_frame).poses()
        self._pending_poses = poses
        return poses

    @contextmanager
    def showing_unkeyed(self) -> Iterator[None]:
        """While inside, the scene shows the unkeyed values at the current frame: each pending
        channel's track is a constant of its value, each pending orientation fixed (the views
        draw a scale, a bank or a camera's zoom so); everything is put back on leaving, so the
        scene, its file and the undo history never hold them. Re-entrant."""
        if self._showing_unkeyed or not (self._pending or self._pending_orientation):
            yield
            return
        frame = self._current_frame
        swapped: list[tuple[SceneObject, str, Any]] = []
        turned: list[tuple[SceneObject, OrientationMode]] = []
        self._showing_unkeyed = True
        try:
            for (obj, channel), value in self._pending.items():
                target = self.scene_object(obj)
                swapped.append((target, channel, target.tracks[channel]))
                target.tracks[channel] = Track.from_keys([frame], [value])
            for obj, q in self._pending_orientation.items():
                target = self.scene_object(obj)
                turned.append((target, target.orientation))
                target.orientation = FixedOrientation(q, bank=target.orientation.bank)
            yield
        finally:
            for target, channel, track in swapped:
                target.tracks[channel] = track
            for target, mode in turned:
                target.orientation = mode
            self._showing_unkeyed = False

    def channel_value(self, obj: str, channel: str) -> float:
        """obj's channel at the current frame as it shows: its unkeyed value, else its track's
        value, else its rest value (1 for scale, a camera's constant fov for
        fov, else 0): what the inspector's channel fields show."""
        target = self.scene_object(obj)
        pending = self._pending.get((obj, channel))
        if pending is not None:
            return pending
        if channel in target.tracks:
            return self.keyed_value(obj, channel)
        if channel in target.expressions:
            raise ValueError(f"channel: {obj}.{channel} is an expression, not a value")
        if channel == SCALE_CHANNEL:
            return 1.0
        if channel == FOV_CHANNEL and isinstance(target, Camera):
            return float(target.fov)
        return 0.0

    def set_channel_value(self, obj: str, channel: str, value: float) -> None:
        """A value of obj's channel (its track's value) at the current frame: keyed there with
        auto-key on ("Insert 1 key"), else an unkeyed value of a keyed channel; a channel without
        keys gets a one-key track. (The inspector's x, y, z are the object's place, not channel
        values: they move it as the gizmo does, ``app.pose_edit.PoseEdit.move_own``.)"""
        v = validate.finite(value, "value")
        target = self.scene_object(obj)
        if channel in target.expressions:
            raise ValueError(f"channel: {obj}.{channel} is an expression, not a value")
        frame = self._current_frame
        if self._auto_key:
            self.insert_key(obj, channel, frame, v)
        elif channel in target.tracks:
            self.set_pending({(obj, channel): v})
        else:
            self.insert_key(obj, channel, frame, v)

    # -- scripts: ``inbetweener run``'s runner, on the current scene ---------------------------

    def run_script(self, path: str | PathLike[str]) -> bool:
        """Run the Python script at path on a copy of the scene (``app.scripting.run_script``, as
        ``inbetweener run`` does) and make what it leaves in ``scene`` the document's scene, as
        one undo step "Run script NAME" (the scene before and after). A ``ScriptError`` (its
        traceback; a non-zero ``sys.exit`` too) or a ValueError (what is wrong with the result,
        a line each) leaves the document as it was. Returns whether the scene changed."""
        from app.scripting import run_script_in_editor

        script, before, scene = self.prepare_script(path)
        return self.finish_script(script, before, run_script_in_editor(script, scene))

    def prepare_script(self, path: str | PathLike[str]) -> tuple[str, dict[str, Any], Scene]:
        """``run_script``'s first half: live edits committed, the script's path, the scene as it
        is (to compare the result with) and the copy the script runs on (in a worker thread,
        as the Script dock runs it, the document waiting; ``finish_script`` takes the result)."""
        from core.scene_io import scene_to_dict

        for edit in list(self._live):
            edit.commit()
        return os.fspath(path), scene_to_dict(self._scene), copy.deepcopy(self._scene)

    def finish_script(self, script: str, before: dict[str, Any], result: Any) -> bool:
        """``run_script``'s second half: the scene the script left, checked (a ValueError, a line
        a problem), made the document's scene as one undo step; whether it changed anything."""
        from app.scripting import checked_script_result
        from core.scene_io import scene_to_dict

        problems = checked_script_result(result, script)
        if problems:
            raise ValueError("\n".join(problems))
        if scene_to_dict(result) == before:
            return False
        self._adopt(f"Run script {Path(script).name}", result)
        return True

    def _adopt(self, text: str, result: Scene) -> None:
        """Make result's objects, camera and settings the scene's, as one undo step."""
        scene = self._scene
        objects, camera = list(scene.objects.values()), scene.camera
        settings_before: Settings = scene_settings(scene)
        settings_after: Settings = scene_settings(result)
        nodes, new_camera = list(result.objects.values()), result.camera
        result.arrange([], None)  # the nodes leave the script's scene for the document's
        scene.arrange(nodes, new_camera)
        put_settings(scene, settings_after)
        old_names = [node.name for node in (*objects, *([] if camera is None else [camera]))]
        new_names = [node.name for node in scene.nodes()]
        done = SceneEdit.make(
            added=[name for name in new_names if name not in old_names],
            removed=[name for name in old_names if name not in new_names],
            reordered=True,
            objects={name: ObjectEdit.make(OBJECT_PARTS) for name in new_names},
        )
        first, second = organise.arrangements(objects, camera, scene)
        settings = None
        if settings_after != settings_before:
            settings = SettingsState(settings_before, settings_after)
        command = EditCommand(
            self,
            text,
            {},
            settings=settings,
            selection_before=self.selected_keys,
            selection_after={},
            structure=StructureState(first, second, done),
        )
        self.push(command)
        change = DocumentChange(COMMIT, done.objects, settings=settings is not None, structure=done)
        self.announce(change, {})

    # -- how objects are drawn, and the camera's lens ------------------------------------------

    def set_look(
        self,
        obj: str,
        colour: str | None = None,
        model: str | None = None,
        size: float | None = None,
    ) -> None:
        """Change how obj is drawn (the arguments given, ``SceneObject.set_look``): "Set colour",
        "Set model" or "Set size" (or "Set look" for several); refused whole if one is bad."""
        given = [
            n for n, v in (("colour", colour), ("model", model), ("size", size)) if v is not None
        ]
        if not given:
            return
        text = f"Set {given[0]}" if len(given) == 1 else "Set look"
        self.apply_edit(text, obj, lambda o: o.set_look(colour, model, size))

    def set_fov(self, fov: float) -> None:
        """Set the camera's constant field of view in degrees (a fov channel still zooms over
        it): "Set fov"."""
        camera = self._scene.camera
        if camera is None:
            raise ValueError("camera: the scene has no camera")
        self.apply_edit("Set fov", camera.name, lambda c: c.set_fov(fov))

    def set_camera_clip(self, near: float, far: float | None) -> None:
        """Set the camera's near and far clipping distances (far None: no far clip): "Set clip"."""
        camera = self._scene.camera
        if camera is None:
            raise ValueError("camera: the scene has no camera")
        self.apply_edit("Set clip", camera.name, lambda c: c.set_clip(near, far))

    # -- keyed rotation as Euler angles (issue 10 §1) -------------------------------------------
    # Keys stay quaternions (``KeyedOrientation``); the graph editor and the inspector show and
    # take each key as Euler angles in degrees, in an order chosen per object (view state, not
    # in the file). The selected rotation key is view state too (a key of the orientation, not
    # of a track, so it lives beside the key selection).

    def keyed_orientation(self, obj: str) -> KeyedOrientation | None:
        """obj's orientation if it is keyed (mode "keys"), else None."""
        mode = self.scene_object(obj).orientation
        return mode if isinstance(mode, KeyedOrientation) else None

    def euler_order(self, obj: str) -> str:
        """The Euler order obj's rotation keys are shown and typed in ("xyz" unless chosen)."""
        return self._euler_orders.get(obj, "xyz")

    def set_euler_order(self, obj: str, order: str) -> None:
        """Show and take obj's rotation keys in this order (``core.euler.EULER_ORDERS``): the
        keys are unchanged, only how they read; emits rotationViewChanged."""
        self.scene_object(obj)
        validate.choice(order, EULER_ORDERS, "order")
        if order != self.euler_order(obj):
            self._euler_orders[obj] = order
            self.rotationViewChanged.emit()

    @property
    def selected_rotation_key(self) -> tuple[str, int] | None:
        """(object, key index) of the selected rotation key, or None (also once the key or the
        keyed orientation is gone)."""
        key = self._rotation_key
        if key is None or not self._exists(key[0]):
            return None
        mode = self.keyed_orientation(key[0])
        return key if mode is not None and key[1] < mode.frames.shape[0] else None

    def set_selected_rotation_key(self, obj: str | None, index: int | None = None) -> None:
        """Select key ``index`` of obj's keyed orientation (obj None: none); emits
        rotationViewChanged when it changes."""
        key: tuple[str, int] | None = None
        if obj is not None:
            mode = self.keyed_orientation(obj)
            if mode is None:
                raise ValueError(f"obj: {obj!r} has no keyed orientation")
            key = (obj, validate.index(index, mode.frames.shape[0], "index"))
        if key != self._rotation_key:
            self._rotation_key = key
            self.rotationViewChanged.emit()

    def rotation_key_angles(self, obj: str, index: int) -> Any:
        """Key ``index`` of obj's keyed orientation as Euler angles (x, y, z degrees, in obj's
        order) as the graph editor's curves read it there (continuous from the first key)."""
        mode = self.keyed_orientation(obj)
        if mode is None:
            raise ValueError(f"obj: {obj!r} has no keyed orientation")
        i = validate.index(index, mode.frames.shape[0], "index")
        return euler_curves(mode, self.euler_order(obj))[2][i]

    def set_rotation_key(
        self, obj: str, index: int, angles: Any, frame: float | None = None
    ) -> None:
        """Make key ``index`` of obj's keyed orientation the rotation of these Euler angles
        (x, y, z degrees in obj's order), and move it to ``frame`` if given: one undo step
        "Set rotation key"; refused (ValueError, nothing changed) for a frame past a
        neighbour."""
        mode = self.keyed_orientation(obj)
        if mode is None:
            raise ValueError(f"obj: {obj!r} has no keyed orientation")
        edited = with_key_angles(mode, index, angles, self.euler_order(obj), frame)
        self.apply_edit("Set rotation key", obj, lambda o: o.set_orientation(edited))

    def insert_rotation_key(self, obj: str, frame: float) -> int:
        """Key obj's keyed rotation at frame with the rotation that plays there: one undo step
        "Insert rotation key"; the key becomes the selected rotation key. Returns its index (a
        key already within KEY_MERGE of frame is selected, nothing inserted)."""
        mode = self.keyed_orientation(obj)
        if mode is None:
            raise ValueError(f"obj: {obj!r} has no keyed orientation")
        edited, index = with_key_inserted(mode, frame)
        if edited is not mode:
            self.apply_edit("Insert rotation key", obj, lambda o: o.set_orientation(edited))
        self.set_selected_rotation_key(obj, index)
        return index

    def delete_rotation_key(self, obj: str, index: int) -> None:
        """Remove key ``index`` of obj's keyed rotation: one undo step "Delete rotation key"
        (the last key leaves a fixed orientation at its rotation)."""
        mode = self.keyed_orientation(obj)
        if mode is None:
            raise ValueError(f"obj: {obj!r} has no keyed orientation")
        edited = without_key(mode, index)
        self.apply_edit("Delete rotation key", obj, lambda o: o.set_orientation(edited))
        self.set_selected_rotation_key(None)
