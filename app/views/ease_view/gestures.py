"""The ease profile's gestures as rules over frames and values, Qt-free (napari's drag logic).

A parameter line (an ease's start and end, t1/t2 or k1/k2, a pair's frame) follows the pointer
along the frames, on whole frames unless Ctrl is held; the other parameters are pushed along,
never crossed, and an ease's start and end (or two pair frames) stay ``MIN_GAP`` frames apart
(``FREE_GAP`` with Ctrl): ``core.timing.with_parameter``. Lines on one frame split by the drag's
direction: left moves the first of them, right the last, so a drag never pushes the others along.
A custom track's key moves in frame and value, kept between its neighbours and in [0, 1]
(``core.timing.moved_timing_key``), on whole frames unless Ctrl is held. Each is an
``app.views.drag.Drag`` over the Document's live edit: one undo step, Esc cancels, Shift locks a
key drag to its frame or its value, an impossible position keeps the last one (``EditSteps``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from app.views.drag import Drag, EditFn, EditSteps, Modifiers, snap_to_whole
from core.timing import (
    TrackTiming,
    moved_timing_key,
    parameters_at,
    timing_parameters,
    with_parameter,
)

__all__ = [
    "FREE_GAP",
    "KEY_TEXT",
    "MIN_GAP",
    "check_in_range",
    "chosen_parameter",
    "key_drag",
    "line_text",
    "parameter_drag",
    "parameter_frame",
    "retimed",
]

MIN_GAP = 1.0
"""Least frames between an ease's start and end, or two pair frames, while snapping."""
FREE_GAP = 0.01
"""The same with Ctrl held (no snapping)."""
KEY_TEXT = "Move timing key"
Report = Callable[[str], None]


def line_text(name: str) -> str:
    """The undo text of a drag of parameter ``name``: a pair's frame retimes, the rest eases."""
    return "Change timing" if name.startswith("joint") else "Change ease"


def parameter_frame(timing: Any, name: str) -> float:
    """The frame of the timing's parameter called name (``core.timing.timing_parameters``)."""
    for parameter in timing_parameters(timing):
        if parameter.name == name:
            return float(parameter.frame)
    raise ValueError(f"name: the timing has no parameter {name!r}")


def chosen_parameter(timing: Any, name: str, dframe: float) -> str:
    """Which parameter a drag of ``name``'s line by ``dframe`` moves: itself, or of several on
    one frame the first (dragged left) or the last (dragged right)."""
    together = parameters_at(timing, name)
    if len(together) > 1 and dframe != 0.0:
        return together[0] if dframe < 0.0 else together[-1]
    return name


def retimed(timing: Any, name: str, dframe: float, free: bool) -> Any:
    """The timing with ``name``'s line dragged by ``dframe`` frames (module doc); ``free``: Ctrl
    (the smaller gap; the offset is not snapped here but by the drag)."""
    chosen = chosen_parameter(timing, name, dframe)
    frame = parameter_frame(timing, name) + dframe
    return with_parameter(timing, chosen, frame, FREE_GAP if free else MIN_GAP)


def check_in_range(frame: float, frame_range: tuple[float, float] | None) -> None:
    """Refuse (ValueError) a line or key moved to a frame the scene never plays."""
    if frame_range is None:
        return
    first, last = frame_range
    if not first <= frame <= last:
        raise ValueError(
            f"frame {frame:g} is outside the scene's frames {first:g}–{last:g}: it would never play"
        )


def parameter_drag(
    edit: Any,
    timing: Any,
    name: str,
    press: float,
    report: Report | None = None,
    frame_range: tuple[float, float] | None = None,
) -> Drag:
    """The drag of parameter ``name``'s line pressed at frame ``press``; the line's frame stays
    whole unless Ctrl is held, and inside ``frame_range`` (the scene's) when given: a frame
    outside is refused, the line stays at the last one it could take."""
    anchor = parameter_frame(timing, name)

    def make(dframe: float, _dvalue: float, modifiers: Modifiers) -> EditFn:
        check_in_range(anchor + dframe, frame_range)
        return lambda target: target.set_timing(
            retimed(target.position.timing, name, dframe, modifiers.ctrl)
        )

    return Drag(edit, (press, 0.0), EditSteps(make, report), snap=snap_to_whole(anchor))


def key_drag(
    edit: Any,
    timing: TrackTiming,
    index: int,
    press: tuple[float, float],
    report: Report | None = None,
    frame_range: tuple[float, float] | None = None,
) -> Drag:
    """The drag of key ``index`` of a distance-time track pressed at (frame, value) ``press``;
    a frame outside ``frame_range`` (the scene's), when given, is refused."""
    anchor = float(timing.track.frames[index])

    def make(dframe: float, dvalue: float, modifiers: Modifiers) -> EditFn:
        check_in_range(anchor + dframe, frame_range)

        def move(target: Any) -> Any:
            track = target.position.timing.track
            moved = moved_timing_key(track, index, dframe, dvalue, modifiers.ctrl)
            return target.set_timing(TrackTiming(moved))

        return move

    return Drag(edit, press, EditSteps(make, report), snap=snap_to_whole(anchor))
