"""The drag of a frame tick along a timed path, shared by the path view and the 3-D viewport.

Qt-free: the view hands over the path's drawn samples in its own 2-D coordinates (the path
view's plot coordinates, the viewport's pixels) with the tick's centre and the press. At every
move the tick's new place (its centre plus the pointer's total offset) is taken to the nearest
point of the drawn path (``core.retiming.fraction_nearest``), and the timing at the press is
re-solved so the object is there at the tick's frame (``core.retiming.timing_through``: an ease
keeps its kind when it can, a distance-time track gets its key at that frame moved or added):
one live edit (``app.views.drag.Drag``), one undo step on release, Esc restores the timing.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from app.views.drag import Drag, EditFn, EditSteps, Modifiers
from core.curve import FloatArray
from core.retiming import fraction_nearest, timing_through
from core.timing import PathMotion

__all__ = ["retime_text", "tick_drag"]


def retime_text(frame: float) -> str:
    """The undo text of a tick drag: "Retime frame 12"."""
    return f"Retime frame {frame:g}"


def tick_drag(
    edit: Any,
    motion: PathMotion,
    frame: float,
    samples: tuple[FloatArray, FloatArray],
    centre: tuple[float, float],
    press: tuple[float, float],
    report: Callable[[str], None] | None = None,
) -> Drag:
    """The drag of frame ``frame``'s tick (its centre at ``centre``) pressed at ``press``: the
    object is at the path point nearest the tick's new place at that frame (module doc).
    ``samples``: the drawn path's (u, 2-D points), in the coordinates of centre and press."""
    timing = motion.timing
    samples_u, samples_xy = samples

    def make(dx: float, dy: float, _modifiers: Modifiers) -> EditFn:
        at = (centre[0] + dx, centre[1] + dy)
        retimed = timing_through(timing, frame, fraction_nearest(motion, samples_u, samples_xy, at))
        return lambda target: target.set_timing(retimed)

    return Drag(edit, press, EditSteps(make, report))
