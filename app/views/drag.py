"""The one drag helper of every view: a press, moves, then a release (commit) or Esc (cancel).

Qt-free, so a gesture's rules are tested with plain numbers. A ``Drag`` works in the view's model
plane (frame and value, or a path view's projection): each ``move`` gets the pointer's model
position, its offset in pixels since the press and the ``Modifiers``; it works out the TOTAL
offset since the press — locked to one axis while Shift is held (the axis the pointer has moved
along most once it went ``lock_pixels`` away), snapped by the view's rule unless Ctrl is held —
and hands it to the view's ``apply``, which applies it to the ``LiveEdit`` (``edit.apply`` puts
the before-state back each time, so totals never accumulate rounding). ``finish`` commits the
edit as one undo step, ``cancel`` restores the before-state. An edit the document ended early
(an undo mid-drag) ends the drag: later moves do nothing.

``key_snap`` is the snap rule of a key drag by a snapping mode (``SNAP_MODES``, a graph editor
setting): whole frames, nearest second, the current frame, the nearest other key, whole frames
with the value on the grid, or none.

While a drag that edits runs, whoever called ``watch_drags`` (the main window) is told of each
move with its modifiers and of the end, to show them (``drag_hint``: "Shift: axis lock · Ctrl: no
snap · Esc: cancel", the held ones marked).

``EditSteps`` is the ``apply`` of a drag over one object edit: an offset the model refuses (a
``ValueError``: two path points on one spot, …) keeps the last offset it took, so the object stays
where it last could be instead of jumping back to the press, and the reason is reported once.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike

from core.edits import ObjectEdit

__all__ = [
    "SNAP_MODES",
    "Drag",
    "Edit",
    "EditFn",
    "EditSteps",
    "Modifiers",
    "drag_hint",
    "key_snap",
    "snap_to_whole",
    "watch_drags",
]

SNAP_MODES = ("frame", "second", "current-frame", "nearest-key", "value-grid", "none")
"""How a key drag snaps the grabbed key (``key_snap``)."""


@dataclass(frozen=True)
class Modifiers:
    """The keyboard modifiers held during a move (Shift: axis lock, Ctrl: no snapping)."""

    shift: bool = False
    ctrl: bool = False
    alt: bool = False


class Edit(Protocol):
    """What a drag drives (``app.live_edit.LiveEdit``)."""

    @property
    def active(self) -> bool: ...

    def commit(self) -> bool: ...

    def cancel(self) -> bool: ...


DragListener = Callable[["Drag | None", Modifiers], None]
"""Told of a move of a drag that edits (the drag and its modifiers) and, with None, of its end."""
_listeners: list[DragListener] = []


def watch_drags(listener: DragListener) -> Callable[[], None]:
    """Tell ``listener`` of every editing drag's moves and end; returns the function that stops
    telling it."""
    _listeners.append(listener)

    def unwatch() -> None:
        if listener in _listeners:
            _listeners.remove(listener)

    return unwatch


def _tell(drag: Drag | None, modifiers: Modifiers) -> None:
    for listener in list(_listeners):
        listener(drag, modifiers)


def drag_hint(drag: Drag, modifiers: Modifiers) -> str:
    """What the modifiers do during a drag, the held ones marked: "Shift: axis lock · Ctrl: no
    snap · Esc: cancel" (with Shift held and an axis chosen, "[Shift: axis lock on x]")."""
    lock = "Shift: axis lock"
    if modifiers.shift:
        lock = f"[{lock} on {drag.axis}]" if drag.axis else f"[{lock}]"
    snap = "[Ctrl: no snap]" if modifiers.ctrl else "Ctrl: no snap"
    return f"Dragging · {lock} · {snap} · Esc: cancel"


Snap = Callable[[float, float], tuple[float, float]]
Apply = Callable[[Any, float, float, Modifiers], bool]


def snap_to_whole(anchor: float) -> Snap:
    """A snap rule that keeps ``anchor + dx`` on a whole number (a key's frame) and dy free."""

    def snap(dx: float, dy: float) -> tuple[float, float]:
        return float(round(anchor + dx) - anchor), dy

    return snap


def key_snap(
    mode: str,
    anchor: tuple[float, float],
    *,
    fps: float = 24.0,
    current_frame: float = 0.0,
    key_frames: ArrayLike = (),
    value_step: float = 0.0,
) -> Snap | None:
    """The snap rule of a drag that grabbed a key at ``anchor`` (frame, value), by mode:
    "frame": its frame whole; "second": its frame on a whole second (a multiple of ``fps``);
    "current-frame": its frame the current frame; "nearest-key": its frame the nearest of
    ``key_frames`` (the keys not dragged; free if none); "value-grid": its frame whole and its
    value on a multiple of ``value_step`` (> 0); "none": no snap (None)."""
    if mode not in SNAP_MODES:
        raise ValueError(f"mode: expected one of {', '.join(SNAP_MODES)}, got {mode!r}")
    frame, value = float(anchor[0]), float(anchor[1])
    if mode == "none":
        return None
    if mode == "frame":
        return snap_to_whole(frame)
    if mode == "second":
        if not (math.isfinite(fps) and fps > 0.0):
            raise ValueError(f"fps: expected a finite number > 0, got {fps!r}")

        def second(dx: float, dy: float) -> tuple[float, float]:
            return float(round((frame + dx) / fps) * fps - frame), dy

        return second
    if mode == "current-frame":
        return lambda _dx, dy: (float(current_frame) - frame, dy)
    if mode == "nearest-key":
        frames = np.sort(np.asarray(key_frames, dtype=np.float64).ravel())
        if frames.size == 0:
            return None

        def nearest(dx: float, dy: float) -> tuple[float, float]:
            at = np.clip(np.searchsorted(frames, frame + dx), 1, frames.size) - 1
            pick = frames[at : at + 2]
            best = float(pick[np.argmin(np.abs(pick - (frame + dx)))])
            return best - frame, dy

        return nearest
    if not (math.isfinite(value_step) and value_step > 0.0):
        raise ValueError(f"value_step: expected a finite number > 0, got {value_step!r}")

    def grid(dx: float, dy: float) -> tuple[float, float]:
        snapped = round((value + dy) / value_step) * value_step
        return float(round(frame + dx) - frame), float(snapped - value)

    return grid


class Drag:
    """One drag in progress over an edit (module doc)."""

    def __init__(
        self,
        edit: Any,
        press: tuple[float, float],
        apply: Apply,
        snap: Snap | None = None,
        lock_pixels: float = 4.0,
    ) -> None:
        """edit: the LiveEdit (or None for a gesture that edits nothing, such as a box select);
        press: the model position of the press; apply(edit, dx, dy, modifiers): apply the total
        offset, False when the edit has ended; snap(dx, dy): the offset snapped."""
        self._edit = edit
        self._press = (float(press[0]), float(press[1]))
        self._apply = apply
        self._snap = snap
        self._lock_pixels = float(lock_pixels)
        self._axis: str | None = None
        self._moved = False
        self._active = True
        self._offset = (0.0, 0.0)

    @property
    def active(self) -> bool:
        """Whether the drag is still going on."""
        return self._active

    @property
    def edit(self) -> Any:
        """The edit the drag drives."""
        return self._edit

    @property
    def press(self) -> tuple[float, float]:
        """The model position of the press."""
        return self._press

    @property
    def axis(self) -> str | None:
        """The locked axis ("x" or "y") while Shift holds one, else None."""
        return self._axis

    @property
    def moved(self) -> bool:
        """Whether any move was applied."""
        return self._moved

    @property
    def offset(self) -> tuple[float, float]:
        """The last total offset applied (after lock and snap)."""
        return self._offset

    def offset_for(
        self, point: tuple[float, float], pixels: tuple[float, float], modifiers: Modifiers
    ) -> tuple[float, float]:
        """The total offset a move to point gives (and the axis lock it chooses)."""
        dx, dy = point[0] - self._press[0], point[1] - self._press[1]
        if modifiers.shift:
            if self._axis is None and max(abs(pixels[0]), abs(pixels[1])) >= self._lock_pixels:
                self._axis = "x" if abs(pixels[0]) >= abs(pixels[1]) else "y"
            if self._axis == "x":
                dy = 0.0
            elif self._axis == "y":
                dx = 0.0
        else:
            self._axis = None
        if self._snap is not None and not modifiers.ctrl:
            dx, dy = self._snap(dx, dy)
        return dx, dy

    def move(
        self,
        point: tuple[float, float],
        pixels: tuple[float, float] = (0.0, 0.0),
        modifiers: Modifiers = Modifiers(),
    ) -> bool:
        """Apply the total offset of a move to point; False if the drag (or its edit) ended."""
        if not self._active:
            return False
        offset = self.offset_for(point, pixels, modifiers)
        if self._edit is not None and not self._edit.active:
            self._end()
            return False
        if not self._apply(self._edit, offset[0], offset[1], modifiers):
            self._end()
            return False
        self._offset = offset
        self._moved = True
        if self._edit is not None:
            _tell(self, modifiers)
        return True

    def _end(self) -> None:
        was_told = self._active and self._moved and self._edit is not None
        self._active = False
        if was_told:
            _tell(None, Modifiers())

    def finish(self) -> bool:
        """Release: commit the edit (one undo step) if a move was applied, else cancel it.
        Returns whether an undo step was made."""
        if not self._active:
            return False
        self._end()
        if self._edit is None:
            return False
        if self._moved:
            return bool(self._edit.commit())
        self._edit.cancel()
        return False

    def cancel(self) -> bool:
        """Esc: abandon the drag, the before-state comes back. False if it had ended."""
        if not self._active:
            return False
        self._end()
        if self._edit is not None:
            self._edit.cancel()
        return True


EditFn = Callable[[Any], ObjectEdit]
"""What a ``LiveEdit.apply`` of an object calls: edit the live object, return the record."""


class EditSteps:
    """A ``Drag`` apply (module doc): ``make(dx, dy, modifiers)`` gives the edit of the object for
    an offset."""

    def __init__(
        self,
        make: Callable[[float, float, Modifiers], EditFn],
        report: Callable[[str], None] | None = None,
    ) -> None:
        """report(message): told when a step is refused (the model's reason) and, with "", when
        the steps are taken again."""
        self._make = make
        self._report = report
        self._last: tuple[float, float, Modifiers] | None = None
        self._refused = ""

    @property
    def refused(self) -> str:
        """Why the last step was refused ("" if it was taken)."""
        return self._refused

    def __call__(self, edit: Any, dx: float, dy: float, modifiers: Modifiers) -> bool:
        """Apply the offset (or keep the last one taken); False when the edit has ended."""
        try:
            applied = edit.apply(self._make(dx, dy, modifiers))
        except ValueError as error:
            self._say(str(error))
            if self._last is None:  # nothing taken yet: the before-state is back
                return bool(edit.active)
            return bool(edit.apply(self._make(*self._last)))
        self._last = (dx, dy, modifiers)
        self._say("")
        return bool(applied)

    def _say(self, message: str) -> None:
        if message != self._refused:
            self._refused = message
            if self._report is not None:
                self._report(message)
