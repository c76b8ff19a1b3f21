"""A scene of a million keys in the editor (issue 8 §5): opened without stalling, and saved.

Run as ``python -m tests.benchmarks.big_scene`` (offscreen). The scene is 100 tracks × 10,000
keys on 10 objects (``tests.benchmarks.scene_files``'s, handles computed). Figures:

- open in the background: the main window opens the file with ``open_path`` (a file this big
  loads in another process, ``app.scene_loader``); a 5 ms timer ticks meanwhile, and the largest
  gap between two ticks, from the call until the scene is shown and one more second has passed
  (the views settle), is the event loop's worst stall. Target ≤ 100 ms (ratio = stall / 100 ms).
  The same open done in-process (``MainWindow.load``) is the reference: its stall is the whole
  load.
- save: ``Document.save_file`` of the scene with every handle stored (every key free), target
  ≤ 1 s (ratio = time / 1 s).
- autosave: after an edit of one track, the time ``Autosaver.tick`` holds the event loop
  (the rest runs on its thread), for the first write (the whole base scene) and for the next (one
  more step); target ≤ 50 ms (ratio = the worse / 50 ms); and how long the first write took.
"""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import sys
import tempfile
import time
from pathlib import Path

from PySide6.QtCore import QElapsedTimer, QEventLoop, QTimer
from PySide6.QtWidgets import QApplication

from app import theme
from app.document import Document
from app.main_window import MainWindow
from core.scene_io import save_scene
from tests.benchmarks._timing import best_time
from tests.benchmarks.scene_files import KEYS, _scene

STALL_TARGET_MS = 100.0
SAVE_TARGET_S = 1.0
AUTOSAVE_TARGET_MS = 50.0


class _Ticks:
    """A 5 ms timer that remembers the largest gap between its ticks."""

    def __init__(self) -> None:
        self.clock = QElapsedTimer()
        self.timer = QTimer()
        self.timer.setInterval(5)
        self.timer.timeout.connect(self._tick)
        self.last = 0
        self.worst = 0

    def _tick(self) -> None:
        now = self.clock.elapsed()
        self.worst = max(self.worst, now - self.last)
        self.last = now

    def start(self) -> None:
        self.clock.start()
        self.last = 0
        self.worst = 0
        self.timer.start()

    def stop(self) -> int:
        self.timer.stop()
        self._tick()
        return int(self.worst)


def _pump(app: QApplication, seconds: float) -> None:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        app.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 20)


def _window() -> MainWindow:
    window = MainWindow(Document(), persist_layout=False)
    window.resize(1280, 800)
    window.reset_layout()
    window.show()
    return window


def bench_open(app: QApplication, path: Path) -> dict:
    """The worst event-loop stall of a background open and of an in-process one."""
    window = _window()
    _pump(app, 0.5)
    ticks = _Ticks()
    started = time.perf_counter()
    ticks.start()
    assert window.open_path(path, ask=False)
    while window.loading is not None:
        app.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 20)
    shown = time.perf_counter() - started
    _pump(app, 1.0)
    background = ticks.stop()
    assert window.document.file_path == path, "the background open did not arrive"
    window.close()

    other = _window()
    _pump(app, 0.5)
    ticks.start()
    other.load(path)
    _pump(app, 1.0)
    in_process = ticks.stop()
    other.close()
    return {
        "background_open_s": shown,
        "background_worst_stall_ms": float(background),
        "background_stall_ratio": background / STALL_TARGET_MS,
        "in_process_worst_stall_ms": float(in_process),
    }


def bench_save(path: Path, keys: int) -> dict:
    """Saving the scene with every handle stored."""
    document = Document(_scene(keys, "free"))
    seconds = best_time(lambda: document.save_file(path), 3)
    return {"save_free_s": seconds, "save_ratio": seconds * (KEYS / keys) / SAVE_TARGET_S}


def bench_autosave(folder: Path, keys: int) -> dict:
    """The event-loop time of an autosave, first and next, of the scene after one-track edits."""
    from app.autosave import Autosaver
    from app.preferences import Preferences

    document = Document(_scene(keys, "auto"))
    obj = next(iter(document.scene.objects.values()))
    channel = next(iter(obj.tracks))
    saver = Autosaver(document, lambda: "big", Preferences(autosave=False), folder)
    writer = saver.writer
    held = []
    whole = 0.0
    for step in range(2):
        document.move_keys({(obj.name, channel): [step]}, 0.0, 0.25)
        started = time.perf_counter()
        assert saver.tick()
        held.append(time.perf_counter() - started)
        writer.wait()
        if step == 0:
            whole = time.perf_counter() - started
    assert writer.last_error is None, writer.last_error
    writer.remove()
    worst = max(held) * 1e3
    return {
        "autosave_first_ms": held[0] * 1e3,
        "autosave_next_ms": held[1] * 1e3,
        "autosave_first_written_s": whole,
        "autosave_ratio": worst * (KEYS / keys) / AUTOSAVE_TARGET_MS,
    }


def main(scale: float = 1.0) -> dict:
    """Run both figures at scale × 10,000 keys per track and print them."""
    keys = max(int(KEYS * scale), 10)
    app = QApplication.instance() or QApplication(sys.argv[:1])
    theme.apply_theme(app)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "big.json"
        save_scene(_scene(keys, "auto"), path)
        size_mb = path.stat().st_size / 1e6
        import app.main_window as main_window_module

        # At a small scale the file is small too: open it the background way all the same.
        threshold = main_window_module.BACKGROUND_BYTES
        main_window_module.BACKGROUND_BYTES = 1
        try:
            figures = {"keys": 100 * keys, "file_mb": size_mb, **bench_open(app, path)}
        finally:
            main_window_module.BACKGROUND_BYTES = threshold
        figures.update(bench_save(Path(folder) / "free.json", keys))
        figures.update(bench_autosave(Path(folder) / "recovery", keys))
    for name, value in figures.items():
        print(f"{name:>28}: {value:.4g}" if isinstance(value, float) else f"{name:>28}: {value}")
    return figures


if __name__ == "__main__":
    main()
