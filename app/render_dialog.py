"""File → Render… and File → Playblast: the editor's renders, stepped from a timer.

``RenderDialog`` edits the scene's render settings (size, background, drawn parts; kept in the
file through ``Document.set_render_settings``, an undo step) and the job (frame range, step, view,
output: PNG frames, GIF or MP4, fps) and renders it with ``app.render``, the command line's
renderer. ``RenderRunner`` steps a ``RenderJob`` one frame per timer tick behind a progress dialog
with Cancel, so the event loop is never held for longer than one frame (a 1280×720 frame takes
a few tens of milliseconds); cancelling keeps the frames finished (a movie is made of them).
``playblast`` renders the scene's frame range through the viewport's current view at the size it
has on screen to an MP4 and opens it in the system's viewer (``QDesktopServices``).
"""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path
from typing import Any

from PySide6.QtCore import QObject, QRegularExpression, Qt, QTimer, QUrl, Signal
from PySide6.QtGui import QAction, QDesktopServices, QKeySequence, QRegularExpressionValidator
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QMenu,
    QProgressDialog,
    QPushButton,
    QSpinBox,
    QVBoxLayout,
    QWidget,
)

from app import render
from core.render import DRAWN_PARTS, MAX_RENDER_SIZE, RenderSettings

__all__ = ["OUTPUT_KINDS", "RenderDialog", "RenderRunner", "add_render_actions", "playblast"]

OUTPUT_KINDS = {"png": "PNG frames (a folder)", "gif": "GIF", "mp4": "MP4 (H.264)"}
"""Output kind → its name in the dialog."""
_PART_NAMES = {
    "grid": "Ground grid",
    "paths": "Motion paths",
    "ticks": "Frame ticks",
    "labels": "Labels and frame number",
    "axes": "Axes",
}


class RenderRunner(QObject):
    """Steps a ``RenderJob`` from a zero-interval timer (one frame a tick) with a progress dialog
    whose Cancel stops after the frame in hand; ``finished(done, total, cancelled)`` at the end,
    or ``failed(reason)``."""

    finished = Signal(int, int, bool)
    failed = Signal(str)

    def __init__(self, job: render.RenderJob, parent: QWidget, title: str) -> None:
        super().__init__(parent)
        self.job = job
        self.longest_step = 0.0
        """The longest time one tick held the event loop, in seconds."""
        total = len(job.frames)
        self.progress = QProgressDialog(f"{title}: frame 0 of {total}", "Cancel", 0, total, parent)
        self.progress.setWindowTitle(title)
        self.progress.setWindowModality(Qt.WindowModality.WindowModal)  # no edits meanwhile
        self.progress.setMinimumDuration(0)
        self.progress.setAutoClose(False)
        self.progress.setAutoReset(False)
        self.progress.canceled.connect(self.cancel)
        self._title = title
        self._timer = QTimer(self)
        self._timer.setInterval(0)
        self._timer.timeout.connect(self._tick)
        self._running = False
        self._in_tick = False

    @property
    def running(self) -> bool:
        """Whether frames are still being rendered."""
        return self._running

    def start(self) -> None:
        """Show the progress and render from the event loop."""
        self._running = True
        self.progress.setValue(0)
        self.progress.show()
        self._timer.start()

    def cancel(self) -> None:
        """Stop after the frame in hand; the finished ones are kept."""
        if self._running:
            self._end(cancelled=True)

    def _tick(self) -> None:
        if self._in_tick:  # a modal progress dialog's setValue processes events: not again
            return
        if self.progress.wasCanceled():
            self.cancel()
            return
        self._in_tick = True
        try:
            self._step()
        finally:
            self._in_tick = False

    def _step(self) -> None:
        job = self.job
        start = time.perf_counter()
        try:
            job.step()
        except (OSError, ValueError) as error:
            self._timer.stop()
            self._running = False
            job.abort()
            self.progress.close()
            self.failed.emit(str(error))
            return
        self.longest_step = max(self.longest_step, time.perf_counter() - start)
        total = len(job.frames)
        self.progress.setValue(job.done)
        self.progress.setLabelText(f"{self._title}: frame {job.done} of {total}")
        if job.finished:
            self._end(cancelled=False)

    def _end(self, cancelled: bool) -> None:
        self._timer.stop()
        self._running = False
        try:
            self.job.close()
        except OSError as error:
            self.progress.close()
            self.failed.emit(str(error))
            return
        self.progress.close()
        self.finished.emit(self.job.done, len(self.job.frames), cancelled)


class RenderDialog(QDialog):
    """File → Render…: the scene's render settings, the frames, the view and the output."""

    rendered = Signal(str)
    """The output path, once a render ended (finished or cancelled)."""

    def __init__(self, document: Any, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Render")
        self._document = document
        self.runner: RenderRunner | None = None
        scene = document.scene
        settings: RenderSettings = scene.render

        picture = QGroupBox("Picture (kept in the scene)")
        form = QFormLayout(picture)
        self.width_box = QSpinBox(minimum=1, maximum=MAX_RENDER_SIZE, value=settings.width)
        self.height_box = QSpinBox(minimum=1, maximum=MAX_RENDER_SIZE, value=settings.height)
        size = QHBoxLayout()
        size.addWidget(self.width_box)
        size.addWidget(QLabel("×"))
        size.addWidget(self.height_box)
        form.addRow("Size (pixels)", size)
        self.background_edit = QLineEdit(settings.background)
        self.background_edit.setValidator(
            QRegularExpressionValidator(QRegularExpression("#[0-9a-fA-F]{0,6}"), self)
        )
        form.addRow("Background", self.background_edit)
        self.part_boxes: dict[str, QCheckBox] = {}
        for part in DRAWN_PARTS:
            box = QCheckBox(_PART_NAMES[part])
            box.setChecked(getattr(settings, part))
            self.part_boxes[part] = box
            form.addRow("", box)

        frames = QGroupBox("Frames")
        frame_form = QFormLayout(frames)
        first, last = scene.frame_range
        self.first_box = self._frame_box(first)
        self.last_box = self._frame_box(last)
        span = QHBoxLayout()
        span.addWidget(self.first_box)
        span.addWidget(QLabel("to"))
        span.addWidget(self.last_box)
        frame_form.addRow("Range", span)
        self.step_box = QDoubleSpinBox(minimum=0.001, maximum=1e6, decimals=3, value=1.0)
        frame_form.addRow("Step", self.step_box)
        self.view_combo = QComboBox()
        if scene.camera is not None:
            self.view_combo.addItem(f"Camera “{scene.camera.name}”", scene.camera.name)
        self.view_combo.addItem("Perspective (the whole scene)", None)
        frame_form.addRow("View", self.view_combo)

        output = QGroupBox("Output")
        out_form = QFormLayout(output)
        self.kind_combo = QComboBox()
        for kind, name in OUTPUT_KINDS.items():
            self.kind_combo.addItem(name, kind)
        out_form.addRow("Kind", self.kind_combo)
        self.path_edit = QLineEdit()
        self.path_edit.setMinimumWidth(260)
        browse = QPushButton("Browse…")
        browse.clicked.connect(self._browse)
        where = QHBoxLayout()
        where.addWidget(self.path_edit)
        where.addWidget(browse)
        out_form.addRow("Where", where)
        self.fps_box = QDoubleSpinBox(minimum=0.1, maximum=1000.0, decimals=3, value=scene.fps)
        out_form.addRow("Frames per second", self.fps_box)
        self.kind_combo.currentIndexChanged.connect(self._kind_changed)
        self._kind_changed()

        self.status = QLabel("")
        self.status.setWordWrap(True)
        buttons = QDialogButtonBox()
        self.render_button = buttons.addButton("Render", QDialogButtonBox.ButtonRole.AcceptRole)
        self.close_button = buttons.addButton(QDialogButtonBox.StandardButton.Close)
        self.render_button.clicked.connect(self.start)
        self.close_button.clicked.connect(self.reject)

        layout = QVBoxLayout(self)
        for group in (picture, frames, output):
            layout.addWidget(group)
        layout.addWidget(self.status)
        layout.addWidget(buttons)

    @staticmethod
    def _frame_box(value: float) -> QDoubleSpinBox:
        return QDoubleSpinBox(minimum=-1e9, maximum=1e9, decimals=3, value=value)

    def _kind_changed(self) -> None:
        self.fps_box.setEnabled(self.kind_combo.currentData() != "png")

    def _browse(self) -> None:
        kind = self.kind_combo.currentData()
        if kind == "png":
            path = QFileDialog.getExistingDirectory(self, "Render into the folder")
        else:
            path, _ = QFileDialog.getSaveFileName(
                self, "Render the movie", "", f"{kind.upper()} (*.{kind})"
            )
        if path:
            self.path_edit.setText(path)

    def settings(self) -> RenderSettings:
        """The picture settings as the dialog shows them (ValueError for a bad colour)."""
        return RenderSettings(
            width=self.width_box.value(),
            height=self.height_box.value(),
            background=self.background_edit.text(),
            **{part: box.isChecked() for part, box in self.part_boxes.items()},
        )

    def start(self) -> bool:
        """Keep the settings in the scene and start rendering; False (with the reason shown)
        when something is missing or wrong."""
        if self.runner is not None and self.runner.running:
            return False
        try:
            settings = self.settings()
        except ValueError as error:
            return self._refuse(str(error))
        kind = self.kind_combo.currentData()
        target = self.path_edit.text().strip()
        if not target:
            return self._refuse("Choose where the render goes.")
        first, last, step = self.first_box.value(), self.last_box.value(), self.step_box.value()
        if first > last:
            return self._refuse(f"The range runs backwards: {first:g} to {last:g}.")
        self._document.set_render_settings(settings)
        size = settings.size
        if kind == "mp4":
            size = render.even_size(*size)
            if min(size) < 2:
                return self._refuse("An MP4 needs at least 2×2 pixels.")
            settings = settings.with_changes(width=size[0], height=size[1])
        scene = self._document.scene
        lattice = render.frame_lattice(first, step)
        try:
            renderer = render.FrameRenderer(scene, settings, self.view_combo.currentData(), lattice)
            output: Any
            if kind == "png":
                Path(target).mkdir(parents=True, exist_ok=True)
                output = render.FramesOutput(target, render.fraction_digits(first, step))
            else:
                output = render.MovieOutput(target, kind, size, self.fps_box.value())
        except (OSError, ValueError) as error:
            return self._refuse(f"Cannot render to {target}: {error}")
        job = render.RenderJob(renderer, render.render_frames(first, last, step), output)
        self.runner = RenderRunner(job, self, "Rendering")
        self.runner.finished.connect(
            lambda done, total, cancelled: self._ended(target, done, total, cancelled)
        )
        self.runner.failed.connect(lambda reason: self._refuse(f"The render failed: {reason}"))
        self.status.setText("")
        self.render_button.setEnabled(False)
        self.runner.start()
        return True

    def _refuse(self, reason: str) -> bool:
        self.status.setText(reason)
        self.render_button.setEnabled(True)
        return False

    def _ended(self, target: str, done: int, total: int, cancelled: bool) -> None:
        self.render_button.setEnabled(True)
        if cancelled:
            self.status.setText(f"Cancelled: {done} of {total} frames kept in {target}.")
        else:
            self.status.setText(f"Rendered {done} frames to {target}.")
        self.rendered.emit(target)


def playblast(window: Any, folder: str | None = None) -> RenderRunner | None:
    """Render the frame range through the viewport's current view at its size on screen to an
    MP4 (in a new temporary folder unless ``folder``), then open it in the system's viewer."""
    viewport = window.views.get("viewport")
    if viewport is None:
        return None
    document = window.document
    scene = document.scene
    ratio = viewport.devicePixelRatioF()
    width, height = render.even_size(
        max(2, math.floor(viewport.width() * ratio)), max(2, math.floor(viewport.height() * ratio))
    )
    settings = scene.render.with_changes(width=width, height=height)
    camera = scene.camera.name if viewport.camera_view and scene.camera is not None else None
    view = None
    if camera is None:
        orbit = viewport.orbit
        view = orbit.view(width, height)
    place = Path(folder or tempfile.mkdtemp(prefix="inbetweener-playblast-"))
    name = (document.file_path.stem if document.file_path else "scene") + "-playblast.mp4"
    target = place / name
    first, last = scene.frame_range
    renderer = render.FrameRenderer(scene, settings, camera, render.frame_lattice(first, 1.0), view)
    output = render.MovieOutput(target, "mp4", (width, height), scene.fps)
    job = render.RenderJob(renderer, render.render_frames(first, last, 1.0), output)
    runner = RenderRunner(job, window, "Playblast")

    def ended(done: int, _total: int, _cancelled: bool) -> None:
        if done:
            QDesktopServices.openUrl(QUrl.fromLocalFile(str(target)))

    runner.finished.connect(ended)
    runner.start()
    return runner


def add_render_actions(window: Any, menu: QMenu) -> tuple[QAction, QAction]:
    """File → Render… (Ctrl+Shift+R, objectName "render") and File → Playblast (Ctrl+Shift+P,
    "playblast"), added to menu."""
    render_action = QAction("&Render…", window)
    render_action.setObjectName("render")
    render_action.setShortcut(QKeySequence("Ctrl+Shift+R"))
    render_action.setToolTip("Render frames to PNG files, a GIF or an MP4")
    playblast_action = QAction("&Playblast", window)
    playblast_action.setObjectName("playblast")
    playblast_action.setShortcut(QKeySequence("Ctrl+Shift+P"))
    playblast_action.setToolTip("Render the current view at its size and open the movie")

    def open_dialog() -> None:
        dialog = RenderDialog(window.document, window)
        window.render_dialog = dialog
        dialog.show()

    render_action.triggered.connect(open_dialog)
    playblast_action.triggered.connect(
        lambda: setattr(window, "playblast_runner", playblast(window))
    )
    menu.addAction(render_action)
    menu.addAction(playblast_action)
    return render_action, playblast_action
