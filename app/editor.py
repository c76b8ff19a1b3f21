"""Start-up of the editor: the QApplication, the theme, the Document and the MainWindow.

``run_editor()`` opens the window on a scene file or, with none, on the built-in example
(``resources/examples/showcase.json``, found relative to this package). Screenshot mode renders
offscreen, loads the scene, shows the window, lets it paint, saves ``window.grab()`` as a PNG and
returns 0 without entering the event loop; it neither reads nor writes the saved layout.
"""

from __future__ import annotations

import ctypes
import gc
import os
import sys
import time
from pathlib import Path

from pyqtgraph.util.garbage_collector import GarbageCollector
from PySide6.QtCore import QEvent, QEventLoop, QObject, QTimer
from PySide6.QtWidgets import QApplication

from app import theme
from app.document import Document
from app.main_window import (
    APPLICATION,
    EXAMPLE_SCENE,
    ORGANIZATION,
    MainWindow,
    problem_lines,
)

__all__ = [
    "DEFAULT_SIZE",
    "EXAMPLE_SCENE",
    "collect_garbage_between_events",
    "keep_freed_memory",
    "run_editor",
]

DEFAULT_SIZE = (1280, 800)
"""Window size (pixels) of a screenshot when no size is given."""
_PAINT_TIMEOUT = 5.0  # seconds to wait for the first paint in screenshot mode
_SETTLE_MS = 100  # event-loop time after the first paint (deferred view updates, timers at 0)
_collector: GarbageCollector | None = None
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # glibc's mallopt parameters
_KEPT_FREE = 64 << 20  # bytes of freed heap kept for reuse, not given back to the system
_HEAP_LARGEST = 16 << 20  # blocks up to this size come from the heap, not from fresh mappings


def collect_garbage_between_events(interval: float = 1.0) -> GarbageCollector:
    """Python's cyclic garbage collected from a timer of the event loop, never in the middle of
    a paint (automatic collection off): a Qt item's wrapper freed while a view paints it crashes
    Qt (pyqtgraph's advice for Qt programs; it also keeps collection pauses out of drag steps).

    The first call also sets aside what is alive then (``gc.freeze``): the imported modules, their
    classes and functions, ~75,000 objects that live as long as the program. A full collection
    then walks only what was made since: ~2-8 ms here instead of ~85 ms, a pause the timer could
    otherwise put in the middle of a drag every minute or two."""
    global _collector
    if _collector is None:
        gc.freeze()
        _collector = GarbageCollector(interval=interval)
    return _collector


def keep_freed_memory() -> bool:
    """Keep freed memory in the process for the next edit step (glibc's malloc; elsewhere
    nothing is done): by default it hands the top of the heap back after every step and takes
    it again in the next, a few thousand fresh pages zeroed by the kernel per drag or slider
    step on a long track (its numpy arrays of a few hundred kB). True if it was set."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (AttributeError, OSError):  # not glibc
        return False
    done = mallopt(_M_MMAP_THRESHOLD, _HEAP_LARGEST) == 1
    return bool(mallopt(_M_TRIM_THRESHOLD, _KEPT_FREE) == 1 and done)


class _PaintWatcher(QObject):
    """Notes the first Paint event of the watched widget."""

    def __init__(self) -> None:
        super().__init__()
        self.painted = False

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Record a paint; never consume the event."""
        if event.type() == QEvent.Type.Paint:
            self.painted = True
        return False


def _application() -> QApplication:
    app = QApplication.instance()
    if app is None:
        app = QApplication(sys.argv[:1])
    assert isinstance(app, QApplication)
    app.setOrganizationName(ORGANIZATION)
    app.setApplicationName(APPLICATION)
    theme.apply_theme(app)
    collect_garbage_between_events()
    keep_freed_memory()
    return app


def _run_for(app: QApplication, milliseconds: int) -> None:
    loop = QEventLoop()
    QTimer.singleShot(milliseconds, loop.quit)
    loop.exec()


def _screenshot(app: QApplication, window: MainWindow, path: Path) -> int:
    watcher = _PaintWatcher()
    window.installEventFilter(watcher)
    window.show()
    deadline = time.monotonic() + _PAINT_TIMEOUT
    while not watcher.painted and time.monotonic() < deadline:
        app.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 50)
    window.removeEventFilter(watcher)
    _run_for(app, _SETTLE_MS)
    image = window.grab()
    ok = image.save(str(path), "PNG")
    _close(app, window)
    if not ok:
        print(f"{path}: cannot write the screenshot", file=sys.stderr)
        return 2
    return 0


def _close(app: QApplication, window: MainWindow) -> None:
    window.close()
    window.deleteLater()
    app.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    app.processEvents()


def run_editor(
    scene_path: str | os.PathLike[str] | None = None,
    screenshot: str | os.PathLike[str] | None = None,
    size: tuple[int, int] | None = None,
) -> int:
    """Open the editor on ``scene_path`` (None: the built-in example) and run it; returns the exit
    code. With ``screenshot``, render offscreen at ``size`` (default 1280×800), save the whole
    window as a PNG there and return 0 (2 if the scene or the PNG fails)."""
    if screenshot is not None:
        os.environ["QT_QPA_PLATFORM"] = "offscreen"
    app = _application()
    document = Document()
    window = MainWindow(document, persist_layout=screenshot is None)
    if screenshot is None:
        if size is not None:
            window.resize(*size)
        window.show()
        if scene_path is None:
            window.open_example(ask=False)
        else:
            window.open_path(scene_path, ask=False)
        QTimer.singleShot(0, window.offer_recovery)  # once the window shows
        code = app.exec()
        _close(app, window)
        return code
    window.resize(*(size if size is not None else DEFAULT_SIZE))
    window.reset_layout()
    try:
        if scene_path is None:
            window.load_example()
        else:
            window.load(scene_path)
    except (OSError, ValueError) as error:
        for line in problem_lines(error):
            print(f"{scene_path or EXAMPLE_SCENE}: {line}", file=sys.stderr)
        _close(app, window)
        return 2
    return _screenshot(app, window, Path(screenshot))
