"""While playback runs, the plots draw their curves from pixmaps of themselves.

During playback only the playheads move in the graph editor, the path view and the ease view;
each frame repaints the strips they cross, and every curve crossing a strip is painted again
there. Qt's device-coordinate cache keeps an item's drawing as a pixmap and blits it instead:
the same pixels for a curve (tested), not for a point set, whose symbols are pixmaps blended
once more (a level off in places), so point sets are drawn as ever. Any change of an item (new
data, a zoom, a pan) draws it again, so the pixmaps follow every edit by themselves. Out of
playback the cache is off: a dragged curve changes at every step, and drawing it into a pixmap
first would only add work. The pixmaps share ``QPixmapCache``: items are cached only while their
pixmaps fit in ``BUDGET_SHARE`` of it, so a graph of many curves cannot evict and redraw its
pixmaps at every frame (costing more than drawing the curves). (The graph editor's tracks keep
a pixmap of their own always.)
"""

from __future__ import annotations

import weakref

import pyqtgraph as pg
import shiboken6
from PySide6.QtGui import QPixmapCache
from PySide6.QtWidgets import QGraphicsItem, QWidget

__all__ = ["BUDGET_SHARE", "CACHED_KINDS", "PlaybackPixmaps"]

CACHED_KINDS: tuple[type[QGraphicsItem], ...] = (pg.PlotCurveItem,)
"""The items drawn from a pixmap while playing: curves (a playhead, a moving dot or a label
changes every frame and is drawn as ever)."""
BUDGET_SHARE = 0.5
"""The share of ``QPixmapCache``'s limit the playback pixmaps may take together."""

_CACHED = QGraphicsItem.CacheMode.DeviceCoordinateCache
_NONE = QGraphicsItem.CacheMode.NoCache


class PlaybackPixmaps:
    """Turns the device-coordinate cache on for the shown plots' curves in a window when
    playback starts (``set_playing(True)``), and off again when it stops."""

    def __init__(self, window: QWidget) -> None:
        self._window = weakref.ref(window)  # (the window keeps this: no cycle to collect)
        self.cached: list[QGraphicsItem] = []
        """The items drawn from their pixmaps now (empty out of playback)."""

    def set_playing(self, playing: bool) -> None:
        """Cache the items as playback starts; draw them directly again as it stops."""
        self._release()
        if playing:
            self._cache()

    def _cache(self) -> None:
        window = self._window()
        if window is None:
            return
        budget = QPixmapCache.cacheLimit() * 1024.0 * BUDGET_SHARE  # (the limit is in KiB)
        for view in window.findChildren(pg.GraphicsView):
            if not view.isVisible():
                continue
            shown = view.viewport().rect()
            scale = float(view.devicePixelRatioF()) ** 2
            for item in view.scene().items():
                if (
                    not isinstance(item, CACHED_KINDS)
                    or not item.isVisible()
                    or item.cacheMode() != _NONE
                ):
                    continue
                area = view.mapFromScene(item.sceneBoundingRect()).boundingRect() & shown
                size = 4.0 * scale * area.width() * area.height()
                if area.isEmpty() or size > budget:
                    continue  # (nothing shown to keep, or more than the cache holds)
                budget -= size
                item.setCacheMode(_CACHED)
                self.cached.append(item)

    def _release(self) -> None:
        for item in self.cached:
            if shiboken6.isValid(item):  # (an item deleted while playing is gone)
                item.setCacheMode(_NONE)
        self.cached = []
