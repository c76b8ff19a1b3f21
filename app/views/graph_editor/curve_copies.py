"""Still copies of curves drawn under the live ones: ghost curves and Maya's buffer curves.

Ghosts (Blender's ghost curves) are view state only: ``ghost(keys)`` snapshots those tracks,
drawn faint in their colour until ``clear_ghosts``. A buffer curve (Maya's buffer curve
snapshot) is a copy of a track kept per (object, channel): ``snapshot(keys)`` takes it,
``swap(keys)`` exchanges the track with it as one undo step (``Document.replace_tracks``), the
track's old state becoming the buffer. The buffer follows the undo stack: undoing a swap puts
the swapped-in curve back in the buffer, redoing it the old one, so a swap and its undo always
leave the curve and its buffer as the two states they were (a new snapshot of a track ends
that link for its track). Buffers are drawn grey and dashed while shown.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np
import pyqtgraph as pg
import shiboken6
from PySide6.QtCore import QObject, Qt
from PySide6.QtGui import QColor, QTransform

from app.document import Document
from app.theme import TEXT_DIM
from core.track import Track

__all__ = ["BUFFER_COLOUR", "GHOST_ALPHA", "CurveCopies", "StillCurve"]

TrackKey = tuple[str, str]
GHOST_ALPHA = 70  # of 255: ghosts are the track's colour this opaque
BUFFER_COLOUR = TEXT_DIM


class StillCurve(pg.PlotCurveItem):
    """A fixed copy of a track, drawn across the visible frames (two samples per pixel, the
    keys' frames among them), sampled again when the view's range changes."""

    def __init__(self, track: Track, pen: object) -> None:
        super().__init__(pen=pen, antialias=True)
        self.track = track
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)

    def viewRangeChanged(self) -> None:
        """Sample the copy again for the visible frames."""
        super().viewRangeChanged()
        self.resample()

    def resample(self) -> None:
        """Evaluate the copy over the visible frames (vectorised)."""
        view = self.getViewBox()
        frames = np.asarray(self.track.frames)
        if view is None:
            lo, hi, width = float(frames[0]), float(frames[-1]), 400.0
        else:
            rect = view.viewRect()
            lo, hi, width = rect.left(), rect.right(), max(float(view.width()), 16.0)
        grid = np.linspace(lo, hi, int(min(max(2.0 * width, 64.0), 16384.0)))
        inside = frames[(frames > lo) & (frames < hi)]
        t = np.union1d(grid, inside) if inside.size else grid
        self.setData(t, np.clip(np.asarray(self.track.evaluate(t)), -1e12, 1e12))


@dataclass
class _Swap:
    """A swap on the undo stack: each track's state before and after it, and which of the two
    its buffer holds now."""

    states: dict[TrackKey, tuple[Track, Track]]
    applied: bool = True


@dataclass
class _Drawn:
    ghosts: dict[TrackKey, StillCurve] = field(default_factory=dict)
    buffers: dict[TrackKey, StillCurve] = field(default_factory=dict)


class CurveCopies(QObject):
    """The ghost and buffer curves of one graph editor (module doc): what they are, and their
    items in the editor's view box."""

    def __init__(
        self, document: Document, view_box: pg.ViewBox, colour: Callable[[TrackKey], str]
    ) -> None:
        """colour(key): the track's colour."""
        super().__init__(view_box)
        self._document = document
        self._view_box = view_box
        self._colour = colour
        self._ghosts: dict[TrackKey, Track] = {}
        self._buffers: dict[TrackKey, Track] = {}
        self._swaps: dict[int, _Swap] = {}
        self._shown: list[TrackKey] = []
        self._buffers_shown = True
        self._drawn = _Drawn()
        self.transform_of: Callable[[TrackKey], QTransform] | None = None
        """How a track's copies are drawn (the editor's normalization), or None: as they are."""
        document.undo_stack.indexChanged.connect(self._follow_undo)

    # --- state ---------------------------------------------------------------------------------

    @property
    def ghosts(self) -> dict[TrackKey, Track]:
        """The ghost curves, by track (copies: do not change them)."""
        return dict(self._ghosts)

    @property
    def buffers(self) -> dict[TrackKey, Track]:
        """The buffer curves, by track (copies: do not change them)."""
        return dict(self._buffers)

    @property
    def buffers_shown(self) -> bool:
        """Whether the buffer curves are drawn."""
        return self._buffers_shown

    def drawn(self) -> tuple[dict[TrackKey, StillCurve], dict[TrackKey, StillCurve]]:
        """The ghost and buffer items in the view now, by track."""
        return dict(self._drawn.ghosts), dict(self._drawn.buffers)

    # --- commands ------------------------------------------------------------------------------

    def ghost(self, keys: Iterable[TrackKey]) -> None:
        """Snapshot these tracks as the ghost curves (replacing any earlier ghosts)."""
        self._ghosts = {key: self._document.track(*key).copy() for key in keys}
        self.redraw()

    def clear_ghosts(self) -> None:
        """Remove every ghost curve."""
        self._ghosts = {}
        self.redraw()

    def snapshot(self, keys: Iterable[TrackKey]) -> None:
        """Copy these tracks into their buffers."""
        for key in keys:
            self._buffers[key] = self._document.track(*key).copy()
            for swap in self._swaps.values():
                swap.states.pop(key, None)
        self.redraw()

    def swap(self, keys: Iterable[TrackKey]) -> bool:
        """Exchange these tracks with their buffers (those that have one), one undo step
        "Swap buffer curves"; False if none had a buffer or nothing changed."""
        document = self._document
        chosen = [key for key in keys if key in self._buffers]
        if not chosen:
            return False
        states = {key: (document.track(*key).copy(), self._buffers[key]) for key in chosen}
        stack = document.undo_stack
        before = stack.index()
        document.replace_tracks(
            "Swap buffer curves", {key: new for key, (_, new) in states.items()}
        )
        if stack.index() == before:
            return False
        command = stack.command(stack.index() - 1)
        self._swaps[int(getattr(command, "serial", -1))] = _Swap(states)
        for key, (old, _) in states.items():
            self._buffers[key] = old
        self.redraw()
        return True

    def set_buffers_shown(self, shown: bool) -> None:
        """Draw the buffer curves or not."""
        self._buffers_shown = bool(shown)
        self.redraw()

    def forget(self) -> None:
        """Drop every ghost and buffer (another scene)."""
        self._ghosts, self._buffers, self._swaps = {}, {}, {}
        self.redraw()

    # --- drawing -------------------------------------------------------------------------------

    def show_for(self, keys: Iterable[TrackKey]) -> None:
        """Draw the copies of these tracks only (the editor's shown tracks)."""
        self._shown = list(keys)
        self.redraw()

    def redraw(self) -> None:
        """Make the items match the copies of the shown tracks."""
        old = self._drawn
        self._drawn = _Drawn()
        for key in self._shown:
            ghost = self._ghosts.get(key)
            if ghost is not None:
                colour = QColor(self._colour(key))
                colour.setAlpha(GHOST_ALPHA)
                self._drawn.ghosts[key] = self._item(key, ghost, pg.mkPen(colour, width=1.5))
            buffer = self._buffers.get(key)
            if buffer is not None and self._buffers_shown:
                pen = pg.mkPen(BUFFER_COLOUR, width=1, style=Qt.PenStyle.DashLine)
                self._drawn.buffers[key] = self._item(key, buffer, pen)
        for item in (*old.ghosts.values(), *old.buffers.values()):
            self._view_box.removeItem(item)

    def _item(self, key: TrackKey, track: Track, pen: object) -> StillCurve:
        item = StillCurve(track, pen)
        if self.transform_of is not None:
            item.setTransform(self.transform_of(key))
        item.setZValue(2)  # under the live curves (10), over the grid
        self._view_box.addItem(item, ignoreBounds=True)
        item.resample()
        return item

    # --- following the undo stack -----------------------------------------------------------------

    def _follow_undo(self, index: int) -> None:
        """A swap undone puts its swapped-in curves back in the buffers, redone the old ones."""
        stack = self._document.undo_stack
        if not self._swaps or not shiboken6.isValid(stack):
            return  # nothing to follow, or the stack is being deleted with its document
        position = {int(getattr(stack.command(i), "serial", -1)): i for i in range(stack.count())}
        changed = False
        for serial, swap in list(self._swaps.items()):
            at = position.get(serial)
            if at is None:
                del self._swaps[serial]
                continue
            applied = at < index
            if applied != swap.applied:
                swap.applied = applied
                for key, (old, new) in swap.states.items():
                    self._buffers[key] = old if applied else new
                changed = True
        if changed:
            self.redraw()
