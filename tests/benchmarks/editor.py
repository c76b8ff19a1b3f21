"""The editor's speed (issue 4 §10): a drag step, playback and start-up, against their targets.

Run as ``python -m tests.benchmarks.editor`` (Qt renders offscreen unless QT_QPA_PLATFORM says
otherwise). The main window is 1280×800 with every dock visible, on the showcase scene plus an
object "dense" whose "bank" track has 10,000 keys, one per whole frame over 1…10,000 (a baked or
motion-captured channel: seven minutes at 24 fps), and whose Catmull-Rom path is timed over frames
1…1,000; the scene's frame range is widened to 1…1,000, so the path view draws 1,000 live ticks.
"dense" and one of its keys are selected through the document.

- Drag step: a real mouse move on a view's plot viewport during a drag (pressed on the on-screen
  pixel of a key in the graph editor, or of a path control point in the path view), then
  ``processEvents()`` (the model update and the views' own redraws) and ``window.repaint()`` (every
  visible dock painted, synchronously: an upper bound on what the app repaints). pyqtgraph drops
  moves closer than 10 ms, so each step starts ≥ 11 ms after the last (that wait is not timed),
  and every step is checked to have changed the model. Targets: median ≤ 16 ms, p95 ≤ 33 ms.
  The key (frame 501) is dragged twice: with the graph editor (and the frames it shares with the
  timeline) framed on all 10,000 keys, the worst case, whose figures are the key drag's; and on a
  200-frame window around the key, as an animator works ("zoomed"). The framing is put back after.
- Playback: the timeline's ``Playback`` on a hand-driven clock that advances one frame per step
  (so it shows every frame), each frame followed by the same processing and full repaint; the
  rate achieved, target ≥ 30 fps (ratio = 30 / fps). Then the same for a scene of 100 animated
  objects (``build_crowd``: paths, keys, look-ats, banks), target ≥ 60 fps (issue 10 §6).
- Scrub: the timeline's ruler pressed on frame 60 of the crowd just after an edit (nothing
  evaluated ahead), then dragged a frame a step, timed as a drag step; no target of its own
  (60 fps playback's frame, 16.7 ms, is the yardstick). Its first step finishes the block of
  frames planned around the press (there is no idle moment between the steps): the max.
- Organising: adding an object, duplicating "dense" (its 10,000 keys copied) and deleting one,
  each through the Document with the views following (timed as a drag step); target ≤ 50 ms.
- Start to first paint: a fresh interpreter (timed from just before it is spawned) builds the
  window the way ``run_editor`` does and notes the first Paint event of the window; target ≤ 1.5 s.
  The whole ``python -m app --screenshot`` run (settle time and PNG included) is an upper bound.
"""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np
from PySide6.QtCore import QEvent, QEventLoop, QPoint, Qt, QTimer
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from app import theme
from app.document import Document
from app.editor import collect_garbage_between_events, keep_freed_memory
from app.main_window import EXAMPLE_SCENE, MainWindow
from core.orientation import LookAtOrientation, PathOrientation
from core.paths import make_path
from core.scene import Camera, Scene, SceneObject
from core.scene_io import load_scene
from core.timing import EaseTiming, PathMotion
from core.track import Track
from tests.app._gui import PaintLog
from tests.benchmarks._timing import host_reference, machine

ROOT = Path(__file__).resolve().parents[2]
SIZE = (1280, 800)
KEYS = 10_000  # the dense track's keys, one per frame from frame 1
PATH_FRAMES = 1_000  # the path's timing and the scene's frame range: frames 1…1,000
DRAGGED_KEY = 500  # frame 501: inside the scene's frames
ZOOMED_FRAMES = 200
OBJECT, CHANNEL = "dense", "bank"
DRAG_STEPS = 100
PLAYBACK_FRAMES = 120
STEP_TARGET_MS = 16.0
P95_TARGET_MS = 33.0
FPS_TARGET = 30.0
STARTUP_TARGET_S = 1.5
ORGANISE_TARGET_MS = 50.0
MOVE_GAP_S = 0.011  # pyqtgraph's mouseRateLimit (100 per second) drops closer moves
LEFT = Qt.MouseButton.LeftButton
NO_MODIFIER = Qt.KeyboardModifier.NoModifier


def build_scene():
    """The showcase scene plus "dense": 10,000 "bank" keys over frames 1…10,000 and a path
    timed over frames 1…1,000, the scene's frame range."""
    scene = load_scene(EXAMPLE_SCENE)
    rng = np.random.default_rng(4)
    frames = np.arange(1.0, KEYS + 1.0)
    values = 30.0 * np.sin(frames / 40.0) + rng.normal(scale=4.0, size=KEYS)
    angles = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False)
    points = np.column_stack(
        [25.0 * np.cos(angles), 8.0 + 3.0 * np.sin(3 * angles), 18.0 * np.sin(angles)]
    )
    motion = PathMotion(
        make_path("catmull-rom", points, alpha=0.5), EaseTiming("sine", 1.0, float(PATH_FRAMES))
    )
    dense = SceneObject(OBJECT, position=motion, tracks={CHANNEL: Track.from_keys(frames, values)})
    objects = [*scene.objects.values(), dense]
    return Scene(fps=scene.fps, frame_range=(1.0, float(PATH_FRAMES)), objects=objects)


CROWD = 100
CROWD_FPS_TARGET = 60.0
SCRUB_FROM = 60.0  # the crowd's scrub starts here and moves a frame a step (100 steps: to 160)


def build_crowd() -> Scene:
    """100 animated objects over frames 1…240 at the showcase's fps, a camera on the middle: 50
    on Catmull-Rom paths (eased, turned by the path, every fifth rotation-minimising, every
    seventh banking), 50 keyed on x/y/z and bank (12 keys each; every tenth looks at the first)."""
    showcase = load_scene(EXAMPLE_SCENE)
    rng = np.random.default_rng(7)
    objects = []
    for i in range(CROWD // 2):
        angles = np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False) + rng.uniform(0, 1)
        radius = rng.uniform(5.0, 30.0)
        points = np.column_stack(
            [radius * np.cos(angles), rng.uniform(-4, 4, 8) + 6.0, radius * np.sin(angles)]
        )
        timing = EaseTiming("sine", 1.0 + i % 10, 240.0 - i % 7)
        mode = "rotation-minimizing" if i % 5 == 0 else "frenet"
        up = None if mode == "rotation-minimizing" else (0.0, 1.0, 0.0)
        tracks = {}
        if i % 7 == 0:
            tracks["bank"] = Track.from_keys([1.0, 120.0, 240.0], [0.0, 30.0, -10.0])
        objects.append(
            SceneObject(
                f"flyer_{i:02d}",
                position=PathMotion(make_path("catmull-rom", points, alpha=0.5), timing),
                orientation=PathOrientation(mode, up=up),
                tracks=tracks,
            )
        )
    frames = np.linspace(1.0, 240.0, 12)
    for i in range(CROWD // 2):
        tracks = {
            axis: Track.from_keys(frames, rng.uniform(-20.0, 20.0, frames.size))
            for axis in ("x", "y", "z")
        }
        tracks["bank"] = Track.from_keys(frames, rng.uniform(-45.0, 45.0, frames.size))
        orientation = LookAtOrientation("flyer_00") if i % 10 == 0 else None
        objects.append(SceneObject(f"walker_{i:02d}", orientation=orientation, tracks=tracks))
    at = {
        axis: Track.from_keys([1.0], [v]) for axis, v in zip("xyz", (0.0, 25.0, 60.0), strict=True)
    }
    camera = Camera("camera", orientation=LookAtOrientation((0.0, 5.0, 0.0)), tracks=at)
    return Scene(fps=showcase.fps, frame_range=(1.0, 240.0), objects=objects, camera=camera)


def _run_for(milliseconds: int) -> None:
    loop = QEventLoop()
    QTimer.singleShot(milliseconds, loop.quit)
    loop.exec()


def _refresh(window: MainWindow, full: bool) -> None:
    """Let the model update and the changed views repaint (the posted updates); with ``full``,
    then paint the whole window again, every visible dock, synchronously."""
    QApplication.processEvents()
    if full:
        window.repaint()


def _figures(times_s: list[float]) -> dict:
    ms = np.array(times_s) * 1e3
    median = float(np.median(ms))
    p95 = float(np.percentile(ms, 95))
    return {
        "steps": len(ms),
        "median_ms": median,
        "p95_ms": p95,
        "max_ms": float(ms.max()),
        "median_ratio": median / STEP_TARGET_MS,
        "p95_ratio": p95 / P95_TARGET_MS,
    }


def _drag(window: MainWindow, widget, start: QPoint, steps: int, probe, full: bool) -> list[float]:
    """Press at ``start``, move once to start the drag, time ``steps`` moves (each checked to
    change ``probe()`` and to repaint ``widget``), release; the times in seconds."""
    QTest.mousePress(widget, LEFT, NO_MODIFIER, start)
    _refresh(window, full)
    time.sleep(MOVE_GAP_S)
    QTest.mouseMove(widget, start + QPoint(0, -8))
    _refresh(window, full)
    paints = PaintLog(widget)
    last_move = time.perf_counter()
    previous = probe()
    times = []
    unchanged = 0
    for i in range(steps):
        phase = i % 40
        offset = 2 * (phase if phase < 20 else 40 - phase)  # a triangle wave, never repeating
        pos = start + QPoint(0, -10 - offset)  # vertical: a value drag, frames kept
        wait = last_move + MOVE_GAP_S - time.perf_counter()
        if wait > 0:
            time.sleep(wait)
        begin = time.perf_counter()
        last_move = begin
        QTest.mouseMove(widget, pos)
        _refresh(window, full)
        times.append(time.perf_counter() - begin)
        now = probe()
        unchanged += bool(np.array_equal(now, previous))
        previous = now
    paints.stop()
    time.sleep(MOVE_GAP_S)
    QTest.mouseRelease(widget, LEFT, NO_MODIFIER, pos)
    _refresh(window, full)
    if unchanged:
        stack = window.document.undo_stack
        raise RuntimeError(
            f"{unchanged} of {steps} drag steps left the model unchanged (last undo step: "
            f"{stack.text(stack.count() - 1)!r})"
        )
    if paints.count(widget) < steps:
        painted = paints.count(widget)
        raise RuntimeError(f"the dragged view painted {painted} times in {steps} steps")
    return times


def bench_key_drag(window: MainWindow, steps: int, full: bool) -> dict:
    """Drag key ``DRAGGED_KEY`` of the 10,000-key track in the graph editor, framed on all keys
    (these figures) and on a 200-frame window around it (``zoomed``); the framing put back."""
    editor = window.views["graph_editor"]
    view_box = editor.view_box
    shown = view_box.viewRange()
    try:
        editor.frame_all()
        QApplication.processEvents()
        framed_all = _key_drag_steps(window, steps, full)
        frame = float(window.document.track(OBJECT, CHANNEL).frames[DRAGGED_KEY])
        half = ZOOMED_FRAMES / 2.0
        view_box.setXRange(frame - half, frame + half, padding=0.0)
        QApplication.processEvents()
        zoomed = _key_drag_steps(window, steps, full)
    finally:
        view_box.setRange(xRange=shown[0], yRange=shown[1], padding=0.0)
        QApplication.processEvents()
    return {**framed_all, "zoomed": zoomed}


def _key_drag_steps(window: MainWindow, steps: int, full: bool) -> dict:
    """One drag of key ``DRAGGED_KEY`` in the graph editor as it is framed; its figures."""
    document = window.document
    editor = window.views["graph_editor"]
    # Another key selected: at 10,000 keys a selected key's handles lie within a pixel of it and
    # the press could grab a handle instead; pressing the unselected key selects and drags it.
    document.set_selected_keys({(OBJECT, CHANNEL): frozenset({DRAGGED_KEY + 500})})
    QApplication.processEvents()
    track = document.track(OBJECT, CHANNEL)
    index = DRAGGED_KEY
    start = editor.view_to_widget(float(track.frames[index]), float(track.values[index]))
    viewport = editor.plot.viewport()
    if not viewport.rect().contains(start):
        raise RuntimeError(f"key {index} is off the graph editor's plot ({start})")

    def probe():
        return document.track(OBJECT, CHANNEL).values.copy()

    before = document.undo_stack.count()
    times = _drag(window, viewport, start, steps, probe, full)
    if document.undo_stack.count() != before + 1:
        raise RuntimeError("the key drag did not push one undo step")
    if document.undo_stack.text(before) != "Move 1 key":
        raise RuntimeError(f"the drag was {document.undo_stack.text(before)!r}, not a key move")
    return _figures(times)


def bench_path_drag(window: MainWindow, steps: int, full: bool) -> dict:
    """Drag a control point of the selected object's path in the path view (1,000 live ticks)."""
    document = window.document
    view = window.views["path_view"]
    points = np.array(document.scene.objects[OBJECT].position.path.points)
    start = view.pixel_of(points[3])
    viewport = view.plot.viewport()
    if not viewport.rect().contains(start):
        raise RuntimeError(f"path point 3 is off the path view's plot ({start})")

    def probe():
        return view.tick_positions().copy()

    ticks = len(view.tick_positions())
    before = document.undo_stack.count()
    times = _drag(window, viewport, start, steps, probe, full)
    if document.undo_stack.count() != before + 1:
        raise RuntimeError("the path point drag did not push one undo step")
    return {"ticks": ticks, **_figures(times)}


def bench_playback(window: MainWindow, frames: int, full: bool, target: float = FPS_TARGET) -> dict:
    """The timeline's Playback on a clock advanced one frame per step; every view repainted."""
    document = window.document
    playback = window.views["timeline"].playback
    fps = document.scene.fps
    first = document.scene.frame_range[0]
    clock = [0.0]
    original = playback.clock
    playback.clock = lambda: clock[0]
    try:
        document.set_current_frame(first)
        playback.play()
        _refresh(window, full)
        times = []
        for i in range(1, frames + 1):
            begin = time.perf_counter()
            clock[0] = (i + 0.5) / fps
            playback.advance()
            _refresh(window, full)
            times.append(time.perf_counter() - begin)
        shown = document.current_frame - first
    finally:
        playback.pause()
        playback.clock = original
    if shown != frames:
        raise RuntimeError(f"playback showed frame {first + shown}, expected {first + frames}")
    total = sum(times)
    achieved = frames / total
    return {
        "frames": frames,
        "fps": achieved,
        "median_frame_ms": 1e3 * statistics.median(times),
        "max_frame_ms": 1e3 * max(times),
        "fps_ratio": target / achieved,
        "target_fps": target,
    }


def bench_crowd_playback(window: MainWindow, frames: int, full: bool) -> dict:
    """Playback (as ``bench_playback``) of the 100-object crowd, "flyer_00" selected."""
    document = window.document
    document.new_scene(build_crowd())
    document.set_selected_object("flyer_00")
    _run_for(150)
    if len(document.scene.objects) != CROWD:
        raise RuntimeError(f"the crowd has {len(document.scene.objects)} objects")
    return {"objects": CROWD, **bench_playback(window, frames, full, CROWD_FPS_TARGET)}


def bench_crowd_scrub(window: MainWindow, steps: int, full: bool) -> dict:
    """The timeline's ruler pressed and dragged a frame a step over the 100-object crowd,
    paused, just after an edit (nothing evaluated ahead: the press evaluates its frame, the
    frames around it are then evaluated in one block, ``Playback.nearby``, which the first step
    finishes, there being no idle moment between the steps)."""
    document = window.document
    document.new_scene(build_crowd())
    document.set_selected_object("flyer_00")
    _run_for(150)  # (its first frames are evaluated ahead meanwhile: the edit drops them)
    document.rename_object("flyer_00", "flyer_00_renamed")
    document.undo()
    ruler = window.views["timeline"].ruler
    first = SCRUB_FROM
    y = ruler.height() // 2
    QTest.mousePress(ruler, LEFT, NO_MODIFIER, QPoint(round(ruler.frame_to_x(first)), y))
    _refresh(window, full)
    times = []
    last_move = time.perf_counter()
    for i in range(1, steps + 1):
        wait = last_move + MOVE_GAP_S - time.perf_counter()
        if wait > 0:
            time.sleep(wait)
        begin = time.perf_counter()
        last_move = begin
        QTest.mouseMove(ruler, QPoint(round(ruler.frame_to_x(first + i)), y))
        _refresh(window, full)
        times.append(time.perf_counter() - begin)
        if document.current_frame != first + i:
            raise RuntimeError(f"the scrub showed frame {document.current_frame}, not {first + i}")
    QTest.mouseRelease(ruler, LEFT, NO_MODIFIER, QPoint(round(ruler.frame_to_x(first + steps)), y))
    _refresh(window, full)
    figures = {k: v for k, v in _figures(times).items() if "ratio" not in k}  # no target
    return {"objects": CROWD, **figures}


def bench_organise(window: MainWindow, repeats: int, full: bool) -> dict:
    """Add, duplicate (the 10,000-key "dense") and delete an object through the Document, each
    with the views following (as a drag step is timed); undone between runs, untimed."""
    document = window.document
    operations = {
        "add": lambda: document.add_object(),
        "duplicate": lambda: document.duplicate_objects([OBJECT]),
        "delete": lambda: document.delete_objects(["beacon"]),
    }
    out: dict = {}
    objects, active, keys = (
        document.selected_objects,
        document.selected_object,
        document.selected_keys,
    )
    for name, run in operations.items():
        times = []
        for _ in range(repeats):
            before = document.undo_stack.index()
            begin = time.perf_counter()
            run()
            _refresh(window, full)
            times.append(time.perf_counter() - begin)
            if document.undo_stack.index() != before + 1:
                raise RuntimeError(f"{name} did not push one undo step")
            document.undo()
            document.set_selected_objects(objects, active)  # as the other benchmarks expect
            document.set_selected_keys(keys)
            _refresh(window, full)
        median = 1e3 * statistics.median(times)
        out[name] = {"median_ms": median, "max_ms": 1e3 * max(times)}
    worst = max(f["median_ms"] for f in out.values())
    return {**out, "repeats": repeats, "median_ratio": worst / ORGANISE_TARGET_MS}


_PROBE = textwrap.dedent(
    """
    import os, sys, time
    os.environ["QT_QPA_PLATFORM"] = "offscreen"
    from PySide6.QtCore import QEvent, QEventLoop, QObject
    from app.document import Document
    from app.editor import _application
    from app.main_window import MainWindow

    class Watcher(QObject):
        painted = None
        def eventFilter(self, watched, event):
            if event.type() == QEvent.Type.Paint and self.painted is None:
                self.painted = time.time()
            return False

    app = _application()
    window = MainWindow(Document(), persist_layout=False)
    window.resize({width}, {height})
    window.reset_layout()
    window.load_example()
    watcher = Watcher()
    window.installEventFilter(watcher)
    window.show()
    deadline = time.monotonic() + 10.0
    while watcher.painted is None and time.monotonic() < deadline:
        app.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 50)
    window.removeEventFilter(watcher)
    print(repr(watcher.painted))
    window.close()
    window.deleteLater()
    app.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    app.processEvents()
    """
)


_BYTECODE = tempfile.mkdtemp(prefix="inbetweener-bench-pycache-")


def _child_env() -> dict:
    """The children's environment: offscreen, and bytecode cached (in a folder of the run, not
    the tree) even where PYTHONDONTWRITEBYTECODE is set, as an installed program's is: the first
    run compiles, the best of the others is the start-up a user sees."""
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", PYTHONPYCACHEPREFIX=_BYTECODE)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    return env


def _check_quiet(what: str, run: subprocess.CompletedProcess) -> None:
    if run.returncode != 0 or run.stderr.strip():
        raise RuntimeError(f"{what} exited {run.returncode}: {run.stderr.strip()}")


def bench_startup(repeats: int) -> dict:
    """Process start → first paint of the main window, best of ``repeats`` fresh interpreters;
    and the whole screenshot command as an upper bound."""
    code = _PROBE.format(width=SIZE[0], height=SIZE[1])
    paints = []
    for _ in range(repeats):
        spawned = time.time()
        run = subprocess.run(
            [sys.executable, "-c", code],
            cwd=ROOT,
            env=_child_env(),
            capture_output=True,
            text=True,
            timeout=60,
        )
        _check_quiet("the start-up probe", run)
        painted = float(run.stdout.strip().splitlines()[-1])
        paints.append(painted - spawned)
    totals = []
    with tempfile.TemporaryDirectory() as folder:
        shot = Path(folder) / "editor.png"
        for _ in range(repeats):
            begin = time.perf_counter()
            run = subprocess.run(
                [sys.executable, "-m", "app", "--screenshot", str(shot), "--size", "1280x800"],
                cwd=ROOT,
                env=_child_env(),
                capture_output=True,
                text=True,
                timeout=60,
            )
            totals.append(time.perf_counter() - begin)
            _check_quiet("the screenshot command", run)
    first_paint = min(paints)
    return {
        "repeats": repeats,
        "first_paint_s": first_paint,
        "screenshot_command_s": min(totals),
        "first_paint_ratio": first_paint / STARTUP_TARGET_S,
    }


def _application() -> tuple[QApplication, tuple]:
    """The QApplication (made if needed) with the editor's theme, and its look before it."""
    import pyqtgraph as pg

    app = QApplication.instance() or QApplication(sys.argv[:1])
    assert isinstance(app, QApplication)
    look = (
        app.style().name(),
        app.palette(),
        app.styleSheet(),
        {name: pg.getConfigOption(name) for name in ("background", "foreground")},
    )
    theme.apply_theme(app)
    collect_garbage_between_events()  # as the editor does
    keep_freed_memory()
    return app, look


def _restore_look(app: QApplication, look: tuple) -> None:
    """Put the application's look back (later code in the same process sees it unchanged)."""
    import pyqtgraph as pg

    style, palette, sheet, plot_colours = look
    app.setStyleSheet(sheet)
    app.setStyle(style)
    app.setPalette(palette)
    pg.setConfigOptions(**plot_colours)


def _prepare(window: MainWindow) -> None:
    """The benchmark scene at 1280×800, "dense" selected, shown and settled; every dock visible."""
    window.resize(*SIZE)
    window.document.new_scene(build_scene())
    window.document.set_selected_object(OBJECT)
    window.document.set_selected_keys({(OBJECT, CHANNEL): frozenset({KEYS // 10})})
    window.show()
    for _ in range(50):
        QApplication.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 20)
        handle = window.windowHandle()
        if handle is not None and handle.isExposed():
            break
    _run_for(150)  # deferred dock sizing and pyqtgraph's posted layout requests
    hidden = {key for key, dock in window.docks.items() if not dock.isVisible()}
    if hidden - {"history"}:  # the undo history is tabbed behind the inspector by design
        raise RuntimeError(f"docks not visible: {sorted(hidden)}")
    if window.views["graph_editor"].object_name != OBJECT:
        raise RuntimeError("the graph editor does not show the 10,000-key object")
    if (window.width(), window.height()) != SIZE:
        raise RuntimeError(f"the window is {window.width()}×{window.height()}, not 1280×800")


def _close(window: MainWindow) -> None:
    window.document.undo_stack.setClean()  # discard the benchmark's edits without asking
    window.close()
    window.deleteLater()
    QApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    QApplication.processEvents()


def main(scale: float = 1.0) -> dict:
    """Drag steps ~int(100 · scale) (≥ 5), playback ~int(120 · scale) frames (≥ 10), each with
    the app's own repaints and again with a full window repaint per step; start-up best of 3
    (1 below scale 0.5); print and return the figures."""
    steps = max(5, int(DRAG_STEPS * scale))
    frames = max(10, int(PLAYBACK_FRAMES * scale))
    host = {"machine": machine(), "reference_ms_before": host_reference()}
    app, look = _application()
    window = MainWindow(Document(), persist_layout=False)
    runs: dict[str, dict] = {}
    try:
        _prepare(window)
        size = (window.width(), window.height())
        for full, suffix in ((False, ""), (True, "_full_repaint")):
            runs["key_drag" + suffix] = bench_key_drag(window, steps, full)
            runs["path_drag" + suffix] = bench_path_drag(window, steps, full)
            runs["playback" + suffix] = bench_playback(window, frames, full)
        for full, suffix in ((False, ""), (True, "_full_repaint")):  # it undoes steps
            runs["organise" + suffix] = bench_organise(window, max(3, steps // 10), full)
        for full, suffix in ((False, ""), (True, "_full_repaint")):  # last: a new scene
            runs["crowd_playback" + suffix] = bench_crowd_playback(window, frames, full)
            runs["crowd_scrub" + suffix] = bench_crowd_scrub(window, steps, full)
    finally:
        _close(window)
        del window
        _restore_look(app, look)
    startup = bench_startup(3 if scale >= 0.5 else 1)
    host["reference_ms_after"] = host_reference()
    result: dict = {"window": f"{size[0]}x{size[1]}", **runs, "startup": startup, "host": host}
    for suffix in ("", "_full_repaint"):
        key, path, play = (runs[name + suffix] for name in ("key_drag", "path_drag", "playback"))
        result["drag_median_ratio" + suffix] = key["median_ratio"]
        result["drag_p95_ratio" + suffix] = key["p95_ratio"]
        result["drag_zoomed_median_ratio" + suffix] = key["zoomed"]["median_ratio"]
        result["drag_zoomed_p95_ratio" + suffix] = key["zoomed"]["p95_ratio"]
        result["path_drag_median_ratio" + suffix] = path["median_ratio"]
        result["path_drag_p95_ratio" + suffix] = path["p95_ratio"]
        result["playback_ratio" + suffix] = play["fps_ratio"]
        result["organise_ratio" + suffix] = runs["organise" + suffix]["median_ratio"]
        result["crowd_playback_ratio" + suffix] = runs["crowd_playback" + suffix]["fps_ratio"]
    result["startup_ratio"] = startup["first_paint_ratio"]

    print(
        f"editor at {result['window']} ({QApplication.platformName()}), every dock visible: "
        f"showcase + a {KEYS:,}-key track, a path with {runs['path_drag']['ticks']} live ticks"
    )
    for suffix, how in (
        ("", "the app's own repaints (processEvents)"),
        ("_full_repaint", "then window.repaint() (every dock again: upper bound)"),
    ):
        print(f"  {how}:")
        drags = (
            ("key drag, all keys", runs["key_drag" + suffix]),
            ("key drag, 200 frames", runs["key_drag" + suffix]["zoomed"]),
            ("path point drag step", runs["path_drag" + suffix]),
        )
        for label, f in drags:
            print(
                f"    {label:21s} median {f['median_ms']:7.2f} ms (ratio {f['median_ratio']:5.2f})"
                f"  p95 {f['p95_ms']:7.2f} ms (ratio {f['p95_ratio']:5.2f})"
                f"  max {f['max_ms']:7.2f} ms, {f['steps']} steps"
            )
        f = runs["playback" + suffix]
        print(
            f"    {'playback':21s} {f['fps']:7.1f} fps (ratio 30 / fps {f['fps_ratio']:5.2f})"
            f"  median frame {f['median_frame_ms']:.2f} ms, {f['frames']} frames"
        )
        f = runs["crowd_playback" + suffix]
        print(
            f"    {'playback, 100 objects':21s} {f['fps']:7.1f} fps"
            f" (ratio 60 / fps {f['fps_ratio']:5.2f})"
            f"  median frame {f['median_frame_ms']:.2f} ms, {f['frames']} frames"
        )
        f = runs["crowd_scrub" + suffix]
        print(
            f"    {'scrub, 100 objects':21s} median {f['median_ms']:7.2f} ms"
            f"  p95 {f['p95_ms']:7.2f} ms  max {f['max_ms']:7.2f} ms, {f['steps']} frames"
            f" (no target of its own; 60 fps playback is {1e3 / CROWD_FPS_TARGET:.1f} ms a frame)"
        )
        f = runs["organise" + suffix]
        timed = "  ".join(f"{k} {f[k]['median_ms']:.2f} ms" for k in ("add", "duplicate", "delete"))
        print(f"    {'organise (median)':21s} {timed} (ratio {f['median_ratio']:5.2f})")
    print(
        f"  start to first paint    {startup['first_paint_s']:7.3f} s "
        f"(ratio {startup['first_paint_ratio']:.2f}); whole screenshot command "
        f"{startup['screenshot_command_s']:.3f} s (best of {startup['repeats']})"
    )
    print(
        "  targets: drag median ≤ 16 ms, p95 ≤ 33 ms; playback ≥ 30 fps, 100 objects ≥ 60 fps;"
        " first paint ≤ 1.5 s;"
        " add/duplicate/delete an object ≤ 50 ms"
    )
    before, after = host["reference_ms_before"], host["reference_ms_after"]
    print(
        f"  machine: {host['machine']} (at the start); host reference workload {before:.1f} ms"
        f" before the runs, {after:.1f} ms after (best of 5, no code of ours: figures of runs"
        " at other times scale with it)"
    )
    return result


if __name__ == "__main__":
    main()
