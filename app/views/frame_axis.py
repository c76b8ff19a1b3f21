"""The frames shown across the window: one axis the timeline, graph editor and ease profile share.

Zoom or pan any view drawn over frames and the others follow, so a frame sits at the same place
in each (when their docks line up, the main window also aligns the pixels). A ``FrameAxis`` holds
the visible (first, last) frames; ``link_view_box`` ties a pyqtgraph ViewBox's x range to it.
"""

from __future__ import annotations

import math
from typing import Any

from PySide6.QtCore import QObject, Signal

__all__ = ["FrameAxis", "link_view_box"]


class FrameAxis(QObject):
    """The visible frame range shared by the views over frames (module doc)."""

    rangeChanged = Signal(float, float)
    """The visible (first, last) frames changed."""

    def __init__(self, first: float = 0.0, last: float = 100.0, parent: QObject | None = None):
        super().__init__(parent)
        self._range = (float(first), float(last))
        self._setting = False
        self._again = False
        self._held = 0
        self._pending = False

    @property
    def range(self) -> tuple[float, float]:
        """The visible (first, last) frames."""
        return self._range

    def set_range(self, first: float, last: float) -> None:
        """Show frames first … last everywhere (first < last, finite); emits if it changed.

        A view that answers the signal with another range (its limits refuse this one) makes
        that the range: it is announced once more after the others heard the first, no more.
        """
        a, b = float(first), float(last)
        if not (math.isfinite(a) and math.isfinite(b) and a < b):
            raise ValueError(f"first, last: expected finite first < last, got {first!r}, {last!r}")
        if self._held:
            self._range, self._pending = (a, b), True
            return
        if (a, b) == self._range:
            return
        self._range = (a, b)
        if self._setting:
            self._again = True
            return
        self._setting = True
        try:
            self.rangeChanged.emit(a, b)
            if self._again:
                self._again = False
                self.rangeChanged.emit(*self._range)
        finally:
            self._setting = False
            self._again = False

    @property
    def held(self) -> bool:
        """Whether the range is held back (``hold``): a view then frames through ``set_range``,
        not its own box, so its box moves once, on release."""
        return self._held > 0

    def hold(self) -> None:
        """Hold the range back: until the matching ``release``, set_range only notes the last
        range asked for, so several views that frame in turn (a new selection) move the others
        once, to where the last one put it, not through every range in between."""
        self._held += 1

    def release(self) -> None:
        """End a ``hold``; the outermost one announces the range last asked for, if any was."""
        if not self._held:
            return
        self._held -= 1
        if self._held or not self._pending:
            return
        self._pending = False
        first, last = self._range
        self._range = (math.nan, math.nan)  # announced even if it is the range held from
        self.set_range(first, last)


def link_view_box(axis: FrameAxis, box: Any) -> None:
    """Keep a pyqtgraph ViewBox's x range and the frame axis together, either way round (the
    box may refuse a range, by its limits: the axis then takes what the box shows)."""
    state = {"busy": False}

    def from_box(*_: Any) -> None:
        if state["busy"]:
            return
        low, high = box.viewRange()[0]
        if low < high:
            axis.set_range(low, high)

    def from_axis(first: float, last: float) -> None:
        state["busy"] = True
        try:
            box.setXRange(first, last, padding=0.0)
        finally:
            state["busy"] = False
        low, high = box.viewRange()[0]
        if (low, high) != (first, last) and low < high:
            axis.set_range(low, high)

    box.sigXRangeChanged.connect(from_box)
    axis.rangeChanged.connect(from_axis)
