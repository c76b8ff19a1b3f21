"""The slider tools through the GUI: one live step of each on 10,000 selected keys, in the
editor at 1280×800 with every dock visible (the graph editor's curve, keys and handles
repainted, the other views following the change).

A step is one real mouse move over the plot while the slider runs, then the event loop until
the posted repaints are done; each step is checked to change the model and to repaint the plot.
Target (issue 13 §4): at most 50 ms per live step. Figures: the median and the fastest step's
wall time, and the median CPU time of this process (less disturbed by other work on a shared
machine); ratios are medians against the target (below 1 meets it). Run as
``python -m tests.benchmarks.slider``.
"""

from __future__ import annotations

import time

import numpy as np
from PySide6.QtCore import QEventLoop, QPoint, QTimer
from PySide6.QtGui import QCursor
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from app.document import Document
from app.main_window import MainWindow
from app.views.graph_editor.sliders import SLIDER_TOOLS
from core.scene import Scene, SceneObject
from core.track import Track
from tests.app._gui import PaintLog
from tests.benchmarks.editor import _application, _close, _restore_look

SELECTED = 10_000
STEP_TARGET_MS = 50.0
SIZE = (1280, 800)
OBJECT, CHANNEL = "dense", "value"
MOVE_GAP_S = 0.012  # pyqtgraph and Qt merge moves closer than ~10 ms


def build_scene(selected: int) -> Scene:
    """One object with a key on every frame of a wavy curve: ``selected`` keys and 100 more on
    each side (the tools' unselected neighbours)."""
    count = selected + 200
    frames = np.arange(count, dtype=np.float64)
    values = np.sin(frames / 30.0) + 0.3 * np.sin(frames / 7.0)
    track = Track.from_keys(frames, values)
    return Scene(
        frame_range=(0.0, float(count)), objects=[SceneObject(OBJECT, tracks={CHANNEL: track})]
    )


def _run_for(milliseconds: int) -> None:
    loop = QEventLoop()
    QTimer.singleShot(milliseconds, loop.quit)
    loop.exec()


def _prepare(window: MainWindow, selected: int) -> None:
    window.resize(*SIZE)
    document = window.document
    document.new_scene(build_scene(selected))
    document.set_selected_object(OBJECT)
    window.show()
    _run_for(200)
    editor = window.views["graph_editor"]
    editor.frame_all()
    document.set_selected_keys({(OBJECT, CHANNEL): range(100, 100 + selected)})
    _run_for(100)
    if editor.track_item(CHANNEL) is None:
        raise RuntimeError("the graph editor does not show the dense track")


def bench_tool(window: MainWindow, name: str, steps: int) -> dict:
    """Start the tool at the plot's centre and time ``steps`` mouse moves; cancel."""
    editor = window.views["graph_editor"]
    viewport = editor.plot.viewport()
    centre = QPoint(viewport.width() // 2, viewport.height() // 2)
    QCursor.setPos(viewport.mapToGlobal(centre))
    if not editor.start_slider(name):
        raise RuntimeError(f"{name}: no slider started")
    QApplication.processEvents()
    document = window.document
    paints = PaintLog(viewport)
    wall, cpu = [], []
    previous = document.track(OBJECT, CHANNEL).values.copy()
    unchanged = 0
    last = time.perf_counter()
    for i in range(steps):
        offset = 6 + 3 * (i % 20)  # never back where the last step was
        wait = last + MOVE_GAP_S - time.perf_counter()
        if wait > 0:
            time.sleep(wait)
        begin, begin_cpu = time.perf_counter(), time.process_time()
        last = begin
        QTest.mouseMove(viewport, centre + QPoint(offset, 0))  # right: inside every range
        QApplication.processEvents()
        wall.append(time.perf_counter() - begin)
        cpu.append(time.process_time() - begin_cpu)
        now = document.track(OBJECT, CHANNEL).values
        unchanged += bool(np.array_equal(now, previous))
        previous = now.copy()
    paints.stop()
    editor.slider.cancel()
    QApplication.processEvents()
    if unchanged:
        raise RuntimeError(f"{name}: {unchanged} of {steps} steps left the keys unchanged")
    if paints.count(viewport) < steps:
        raise RuntimeError(f"{name}: the plot painted {paints.count(viewport)} times in {steps}")
    ms, cpu_ms = np.array(wall) * 1e3, np.array(cpu) * 1e3
    median = float(np.median(ms))
    return {
        "median_ms": median,
        "fastest_ms": float(ms.min()),
        "cpu_median_ms": float(np.median(cpu_ms)),
        "median_ratio": median / STEP_TARGET_MS,
    }


def main(scale: float = 1.0) -> dict:
    """Time every slider tool's live step; print and return the figures."""
    selected = max(20, round(SELECTED * scale))
    steps = max(4, int(30 * scale)) if scale < 1.0 else 30
    app, look = _application()
    window = MainWindow(Document(), persist_layout=False)
    results: dict = {"selected_keys": selected, "tools": {}}
    try:
        _prepare(window, selected)
        for tool in SLIDER_TOOLS:
            results["tools"][tool.name] = bench_tool(window, tool.name, steps)
    finally:
        _close(window)
        del window
        _restore_look(app, look)
    print(
        f"slider tools through the GUI ({QApplication.platformName()}, {SIZE[0]}x{SIZE[1]}, "
        f"every dock): one live step on {selected:,} selected keys, {steps} steps each"
    )
    for name, f in results["tools"].items():
        print(
            f"  {name:20s} median {f['median_ms']:7.2f} ms (ratio to 50 ms "
            f"{f['median_ratio']:5.2f})  fastest {f['fastest_ms']:7.2f} ms  "
            f"CPU median {f['cpu_median_ms']:7.2f} ms"
        )
    worst = max(f["median_ratio"] for f in results["tools"].values())
    results["worst_median_ratio"] = worst
    print(f"  worst median ratio {worst:.2f} (target: each ≤ 50 ms per live step)")
    return results


if __name__ == "__main__":
    main()
