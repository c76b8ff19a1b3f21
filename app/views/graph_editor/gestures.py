"""The graph editor's mouse gestures over (frame, value), Qt-free: click, key drag, handle drag,
box select and double-click insert, each turned into Document calls.

The Qt side (``editor``) says where the pointer is in (frame, value), how far it moved in pixels,
which ``Modifiers`` are held and what a press landed on (a ``Hit``, found by the items); this
module decides what that means (Blender's graph editor):

- a click on a key selects it: Shift adds, Ctrl toggles, a click on empty space clears; a
  click on a drawn handle selects that handle on its own (``app.selection``: without Shift or
  Ctrl the keys are deselected, the handle's key still shows its handles);
- a drag on a key moves every selected key of the editable tracks, one live edit across
  channels and objects, the grabbed key snapped by ``snapping`` (``app.views.drag.key_snap``:
  whole frames by default, nearest second, current frame, nearest other key, value grid or
  none) unless Ctrl is held,
  locked to the axis it starts along while Shift is held (pressing an unselected key first
  selects it, Shift adding it);
- a drag on a drawn handle moves every selected handle (pressing one not selected first
  selects it, Shift adding it, the keys kept), one live edit across tracks;
- a drag on a Bézier curve between two keys pins it (``core.keytools.pin_curve``): the curve's
  point at the pressed frame follows the pointer up and down, only the two keys' handles
  change, re-solved from the state at the press at every move;
- a drag on empty space draws a box whose keys replace the selection on release (Shift adds,
  Ctrl toggles), and the drawn handles inside it too while ``include_handles`` is on;
- Esc cancels: the model and the selection from before the press come back;
- a double-click on a curve inserts a key there, on a whole frame unless Ctrl is held.

Every drag runs on ``app.views.drag.Drag``: it hands the TOTAL offset since the press to the
live edit, and an edit the document ended early (an undo mid-drag) ends the gesture. Points and
offsets are in drawn units: a normalized or stacked track (``GestureView.value_map``) takes a
vertical offset back to its own values (``ValueMap.value_offset``), and a grabbed key snaps
where it is drawn.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from app.describe import key_count_text
from app.selection import HandleSelection, Selection, combined
from app.views.drag import SNAP_MODES, Drag, Modifiers, key_snap
from app.views.graph_editor.normalize import ValueMap
from core import keytools
from core.track import KEY_SNAP

__all__ = [
    "GestureDocument",
    "GestureView",
    "Gestures",
    "Hit",
    "Modifiers",
    "selection_mode",
]

TrackKey = tuple[str, str]
Point = tuple[float, float]


@dataclass(frozen=True)
class Hit:
    """What a press landed on: a key of a track, or the "left"/"right" handle of a selected key."""

    kind: str  # "key" or "handle"
    track: TrackKey
    index: int
    side: str | None = None


def selection_mode(modifiers: Modifiers) -> str:
    """How picked keys join the selection (``app.selection.combined``): Ctrl toggles, Shift
    adds, else they replace it."""
    if modifiers.ctrl:
        return "toggle"
    if modifiers.shift:
        return "add"
    return "replace"


class GestureDocument(Protocol):
    """What the gestures need of the Document."""

    @property
    def selected_keys(self) -> Selection: ...

    def set_selected_keys(self, mapping: Mapping[TrackKey, Iterable[int]]) -> None: ...

    @property
    def selected_handles(self) -> HandleSelection: ...

    def set_selection(
        self,
        keys: Mapping[TrackKey, Iterable[int]],
        handles: Mapping[TrackKey, Iterable[tuple[int, str]]],
    ) -> None: ...

    def track(self, obj: str, channel: str) -> Any: ...

    def begin_edit(self, text: str, obj: str, channel: str | None = None) -> Any: ...

    def begin_keys_edit(self, text: str, channels: Iterable[TrackKey]) -> Any: ...

    def insert_keys(
        self, channels: Iterable[TrackKey], frame: float, value: float | None = None
    ) -> Selection: ...

    @property
    def scene(self) -> Any: ...

    @property
    def current_frame(self) -> float: ...


class GestureView(Protocol):
    """What the gestures need of the view: which tracks may be edited, and box picking."""

    def editable(self, key: TrackKey) -> bool:
        """Whether the track is shown and unlocked (its keys can be picked and edited)."""
        ...

    def keys_in(self, first: Point, second: Point) -> Selection:
        """The editable tracks' keys inside the box with these opposite (frame, value) corners."""
        ...

    def handles_in(self, first: Point, second: Point) -> HandleSelection:
        """The editable tracks' drawn handles inside the box with these corners."""
        ...

    def key_frames(self, moving: Selection) -> Any:
        """The frames of the shown tracks' keys that are not in ``moving`` (snap targets)."""
        ...

    def value_step(self) -> float:
        """The value grid's spacing as drawn now (> 0)."""
        ...

    def value_map(self, key: TrackKey) -> ValueMap:
        """How the track's values are drawn (``normalize``: identity unless normalized)."""
        ...


class Gestures:
    """The gesture in progress, if any, and the rules of each (module doc)."""

    def __init__(self, document: GestureDocument, view: GestureView) -> None:
        self._document = document
        self._view = view
        self._drag: Drag | None = None
        self._kind: str | None = None
        self._before: Selection = {}
        self._before_handles: HandleSelection = {}
        self._mode = "replace"
        self.include_handles = False
        """Whether a box select picks the drawn handles inside it too."""
        self._snapping = "frame"
        self._box: tuple[Point, Point] | None = None

    @property
    def snapping(self) -> str:
        """How a key drag snaps the grabbed key (``app.views.drag.SNAP_MODES``)."""
        return self._snapping

    @snapping.setter
    def snapping(self, mode: str) -> None:
        if mode not in SNAP_MODES:
            raise ValueError(f"snapping: expected one of {', '.join(SNAP_MODES)}, got {mode!r}")
        self._snapping = mode

    @property
    def kind(self) -> str | None:
        """The drag in progress: "keys", "handle", "pin", "box", or None."""
        return self._kind if self._drag is not None else None

    @property
    def box(self) -> tuple[Point, Point] | None:
        """The box being drawn, as (press, pointer) corners in (frame, value), or None."""
        return self._box

    # --- clicks ------------------------------------------------------------------------------

    def click(self, hit: Hit | None, modifiers: Modifiers) -> None:
        """A click: select the key or the handle hit (or clear), by the modifiers."""
        document = self._document
        mode = selection_mode(modifiers)
        keys, handles = document.selected_keys, document.selected_handles
        if hit is not None and hit.kind == "handle":
            picked = {hit.track: frozenset({(hit.index, str(hit.side))})}
            handles = combined(handles, picked, mode)
            keys = {} if mode == "replace" else keys
        else:
            chosen = {} if hit is None else {hit.track: frozenset({hit.index})}
            keys = combined(keys, chosen, mode)
            handles = {} if mode == "replace" else handles
        document.set_selection(keys, handles)

    def double_click(self, point: Point, curve: TrackKey | None, modifiers: Modifiers) -> None:
        """A double-click near a curve (None: none near): insert a key on it at the pointer's
        frame, rounded to a whole frame unless Ctrl is held."""
        if curve is None:
            return
        frame = float(point[0]) if modifiers.ctrl else float(round(point[0]))
        self._document.insert_keys([curve], frame)

    # --- drags -------------------------------------------------------------------------------

    def press(
        self, point: Point, hit: Hit | None, modifiers: Modifiers, curve: TrackKey | None = None
    ) -> None:
        """A drag starts at point on what was hit (None: empty space, a box select, unless
        ``curve`` names the track whose curve passes under the press: a pin where it can be)."""
        self.cancel()
        document = self._document
        self._before = document.selected_keys
        self._before_handles = document.selected_handles
        pin = self._pin_drag(point, curve) if hit is None and curve is not None else None
        if pin is not None:
            self._start("pin", pin)
        elif hit is None:
            self._mode = selection_mode(modifiers)
            self._box = (point, point)
            self._start("box", Drag(None, point, self._stretch_box))
        elif hit.kind == "handle":
            self._start("handle", self._handle_drag(point, hit, modifiers))
        else:
            self._start("keys", self._key_drag(point, hit, modifiers))

    def move(self, point: Point, pixels: Point, modifiers: Modifiers) -> bool:
        """The pointer moved to point, pixels from the press; False if no drag is going on (or
        its edit was ended by the document)."""
        drag = self._drag
        if drag is None:
            return False
        if self._kind != "keys":
            modifiers = Modifiers()  # a box or a handle follows the pointer freely
        if not drag.move(point, pixels, modifiers):
            self._end()
            return False
        return True

    def release(self, point: Point, pixels: Point, modifiers: Modifiers) -> None:
        """The button went up at point: a move or box drag ends as one undo step (or a new
        selection)."""
        if not self.move(point, pixels, modifiers):
            return
        drag, kind, box = self._drag, self._kind, self._box
        self._end()
        assert drag is not None
        if kind == "box" and box is not None:
            drag.finish()
            document = self._document
            picked = self._view.keys_in(*box)
            keys = combined(document.selected_keys, picked, self._mode)
            handles = document.selected_handles
            if self.include_handles:
                handles = combined(handles, self._view.handles_in(*box), self._mode)
            elif self._mode == "replace":
                handles = {}
            document.set_selection(keys, handles)
            return
        drag.finish()

    def cancel(self) -> bool:
        """Esc: abandon the drag; the model and the selection from before the press come back.
        False if no drag was going on."""
        drag = self._drag
        if drag is None:
            return False
        kind = self._kind
        self._end()
        edit = drag.edit
        live = edit is not None and edit.active
        drag.cancel()
        if kind != "box" and live:
            self._document.set_selection(self._before, self._before_handles)
        return True

    # --- internals ---------------------------------------------------------------------------

    def _start(self, kind: str, drag: Drag) -> None:
        self._kind = kind
        self._drag = drag

    def _end(self) -> None:
        self._drag = None
        self._kind = None
        self._box = None

    def _stretch_box(self, _edit: Any, dx: float, dy: float, _modifiers: Modifiers) -> bool:
        if self._box is not None:
            press = self._box[0]
            self._box = (press, (press[0] + dx, press[1] + dy))
        return True

    def _handle_drag(self, point: Point, hit: Hit, modifiers: Modifiers) -> Drag:
        """A drag of the selected handles of every editable track (the pressed one selected
        first if it was not): each follows the pointer's offset from where it was."""
        document = self._document
        handle = (hit.index, str(hit.side))
        if handle not in self._before_handles.get(hit.track, frozenset()):
            mode = "add" if modifiers.shift else "replace"
            picked = combined(self._before_handles, {hit.track: {handle}}, mode)
            document.set_selection(self._before, picked)
        rows = {
            key: sorted(handles)
            for key, handles in document.selected_handles.items()
            if self._view.editable(key)
        }
        starts = {}
        for key, handles in rows.items():
            track = document.track(*key)
            starts[key] = [
                (track.left_handles if side == "left" else track.right_handles)[index].copy()
                for index, side in handles
            ]
        count = sum(len(handles) for handles in rows.values())
        text = "Move handle" if count == 1 else f"Move {count} handles"
        edit = document.begin_keys_edit(text, list(rows))
        value_maps = {key: self._view.value_map(key) for key in rows}

        def apply(live: Any, dx: float, dy: float, _modifiers: Modifiers) -> bool:
            def move(tracks: dict[TrackKey, Any]) -> dict[TrackKey, Any]:
                out = {}
                for key, handles in rows.items():
                    track, record = tracks[key], None
                    offset = np.array([dx, value_maps[key].value_offset(dy)])
                    for (index, side), start in zip(handles, starts[key], strict=True):
                        step = track.set_handle(index, side, start + offset)
                        record = step if record is None else record.then(step)
                    out[key] = record
                return out

            return bool(live.apply(move))

        return Drag(edit, point, apply)

    def _pin_drag(self, point: Point, key: TrackKey) -> Drag | None:
        """A drag of the curve at the pressed frame (None where ``pin_curve`` cannot pin: not
        between two keys, on a key, or not a Bézier segment): the point under the press
        follows the pointer's vertical offset; a step the model refuses keeps the last one."""
        if not self._view.editable(key):
            return None
        track = self._document.track(*key)
        frame = float(point[0])
        frames = track.frames
        at = int(np.searchsorted(frames, frame))
        if not 0 < at < len(track) or track.interpolations[at - 1] != "bezier":
            return None
        if min(frame - frames[at - 1], frames[at] - frame) <= KEY_SNAP:
            return None
        start = float(track.evaluate(frame))
        edit = self._document.begin_edit("Pin curve", *key)
        last = [0.0]
        value_map = self._view.value_map(key)

        def apply(live: Any, _dx: float, drawn_dy: float, _modifiers: Modifiers) -> bool:
            dy = value_map.value_offset(drawn_dy)
            try:
                done = live.apply(lambda t: keytools.pin_curve(t, frame, start + dy))
            except ValueError:
                done = live.apply(lambda t: keytools.pin_curve(t, frame, start + last[0]))
            else:
                last[0] = dy
            return bool(done)

        return Drag(edit, point, apply)

    def _key_drag(self, point: Point, hit: Hit, modifiers: Modifiers) -> Drag:
        """A drag of the selected keys of every editable track, the grabbed key kept whole."""
        document = self._document
        key = hit.track
        if hit.index not in self._before.get(key, frozenset()):
            mode = "add" if modifiers.shift else "replace"
            document.set_selected_keys(combined(self._before, {key: {hit.index}}, mode))
        rows = {
            track: sorted(keys)
            for track, keys in document.selected_keys.items()
            if self._view.editable(track)
        }
        count = sum(len(chosen) for chosen in rows.values())
        edit = document.begin_keys_edit(key_count_text("Move", count), list(rows))
        grabbed = document.track(*key)
        value_maps = {track: self._view.value_map(track) for track in rows}
        drawn = self._view.value_map(key).drawn(float(grabbed.values[hit.index]))
        anchor = (float(grabbed.frames[hit.index]), float(drawn))
        mode = self._snapping
        snap = key_snap(
            mode,
            anchor,
            fps=float(document.scene.fps),
            current_frame=float(document.current_frame),
            key_frames=self._view.key_frames(document.selected_keys)
            if mode == "nearest-key"
            else (),
            value_step=self._view.value_step() if mode == "value-grid" else 0.0,
        )

        def apply(live: Any, dx: float, dy: float, _modifiers: Modifiers) -> bool:
            def move(tracks: dict[TrackKey, Any]) -> dict[TrackKey, Any]:
                return {
                    k: tracks[k].move_keys(chosen, dx, value_maps[k].value_offset(dy))
                    for k, chosen in rows.items()
                }

            return bool(live.apply(move))

        return Drag(edit, point, apply, snap=snap)
