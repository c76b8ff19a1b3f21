"""While playback runs the plots draw their curves from pixmaps: the same pixels as drawn
directly, at many frames and after an edit made while playing; out of playback nothing is
cached. (The graph editor's tracks keep a pixmap always: its curves take no part.)"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
import pytest
from PySide6.QtGui import QPixmapCache
from PySide6.QtWidgets import QApplication, QGraphicsItem

from app.views.playback_pixmaps import CACHED_KINDS
from core.timing import EaseTiming

PLOTS = ("graph_editor", "path_view", "ease_view")
CACHED = QGraphicsItem.CacheMode.DeviceCoordinateCache
NONE = QGraphicsItem.CacheMode.NoCache


def _grabs(window) -> dict[str, bytes]:
    QApplication.processEvents()
    out = {}
    for key in PLOTS:
        image = window.views[key].grab().toImage()
        out[key] = bytes(np.frombuffer(image.constBits(), np.uint8, image.sizeInBytes()))
    return out


def _scenes(window, key: str) -> set:
    return {view.scene() for view in window.views[key].findChildren(pg.GraphicsView)}


def _held_playback(window, frame: float):
    """The timeline's playback started at ``frame`` on a clock that stands still."""
    playback = window.views["timeline"].playback
    window.document.set_current_frame(frame)
    playback.clock = lambda: 100.0
    playback.play()
    QApplication.processEvents()
    assert playback.playing and window.document.current_frame == frame
    return playback


def _showcase(main_window, qtbot):
    """The editor on the showcase, its first object selected (a fixture returning the window
    would hold it past the leak check)."""
    window = main_window()
    qtbot.waitExposed(window)
    shown: list[dict[str, bytes]] = []

    def settled() -> bool:  # (the plots frame their contents over a few turns of the loop)
        shown.append(_grabs(window))
        return len(shown) > 1 and shown[-1] == shown[-2]

    qtbot.waitUntil(settled, timeout=5000)
    return window


@pytest.mark.parametrize("frame", [1.0, 30.0, 77.0, 140.0])
def test_playing_draws_the_plots_from_pixmaps_with_the_same_pixels(main_window, qtbot, frame):
    window = _showcase(main_window, qtbot)
    window.document.set_current_frame(frame)
    direct = _grabs(window)
    playback = _held_playback(window, frame)
    cached = list(window.playback_pixmaps.cached)
    assert cached and all(isinstance(item, CACHED_KINDS) for item in cached)
    assert all(item.cacheMode() == CACHED for item in cached)
    for key in ("path_view", "ease_view"):  # both plots take part
        assert any(item.scene() in _scenes(window, key) for item in cached), key
    assert _grabs(window) == direct
    playback.pause()
    assert window.playback_pixmaps.cached == []
    assert all(item.cacheMode() == NONE for item in cached)


def test_an_edit_while_playing_is_drawn_as_it_would_be_without_pixmaps(main_window, qtbot):
    """A path point and a timing changed while playing show at once in the cached curves (Qt
    drops an item's pixmap when the item changes), as the plots show them once playback stops."""
    window = _showcase(main_window, qtbot)
    document = window.document
    name = document.selected_object
    playback = _held_playback(window, 30.0)
    cached = list(window.playback_pixmaps.cached)
    before = _grabs(window)
    point = np.array(document.scene.objects[name].position.path.points[2])
    document.move_path_point(name, 2, point + 4.0)
    moved = _grabs(window)
    assert moved["path_view"] != before["path_view"]  # the new path shows
    document.set_timing(name, EaseTiming("sine", 10.0, 200.0))
    playing = _grabs(window)
    assert playing["ease_view"] != moved["ease_view"]  # and the new ease
    assert all(item.cacheMode() == CACHED for item in cached)  # (cached all along)
    playback.pause()
    document.set_current_frame(30.0)
    assert _grabs(window) == playing


def test_items_whose_pixmaps_would_not_fit_the_pixmap_cache_are_drawn_directly(main_window, qtbot):
    window = _showcase(main_window, qtbot)
    limit = QPixmapCache.cacheLimit()
    try:
        QPixmapCache.setCacheLimit(0)  # no room for any pixmap
        playback = _held_playback(window, 30.0)
        assert window.playback_pixmaps.cached == []
        playback.pause()
    finally:
        QPixmapCache.setCacheLimit(limit)
