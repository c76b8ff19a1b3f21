"""Frames to pictures with no window: the viewport's drawing into a QImage, PNG files and movies.

``FrameRenderer`` draws a scene at a frame with ``app.views.scene_painter`` (the editor's
viewport drawing) into a ``QImage``, through the scene camera or a perspective view framed on the
whole scene. Each frame depends only on the scene, the settings and the frame, so a range cut into
pieces renders the same pictures as one run. ``RenderJob`` renders a list of frames one
``step()`` at a time into an output — PNG files (``FramesOutput``, written whole or not at all)
or a movie (``MovieOutput``: GIF or MP4) — so the command line loops over it and the editor's
Render dialog steps it from a timer without blocking its event loop.

Movies are encoded by the ffmpeg executable that the ``imageio-ffmpeg`` wheel carries: raw frames
go down a pipe to a separate process, which encodes on the other core while the next frame is
drawn. MP4 is H.264 (libx264) in yuv420p, whose chroma is halved in both directions: a movie's
width and height must be even (``even_size``). A GIF gets one palette made from all its frames
(palettegen/paletteuse), so that only what changes between frames is stored: ffmpeg keeps the
frames until the last has come (a GIF is a short clip, a few hundred small frames).
"""

from __future__ import annotations

import contextlib
import math
import os
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from collections import deque
from collections.abc import Iterable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from PySide6.QtGui import QGuiApplication, QImage, QPainter

from app.views.projection import OrbitCamera, View
from app.views.scene_painter import ScenePainter, camera_view
from core.curve import FloatArray
from core.quaternion import Quaternion
from core.render import RenderSettings
from core.scene import Scene
from core.scene_io.atomic import temporary_name

__all__ = [
    "MOVIE_KINDS",
    "FrameRenderer",
    "FramesOutput",
    "MovieOutput",
    "RenderJob",
    "encode_png",
    "ensure_application",
    "even_size",
    "fraction_digits",
    "frame_file_name",
    "frame_lattice",
    "image_array",
    "render_frames",
    "render_to_folder",
]

MOVIE_KINDS = ("gif", "mp4")
"""The movie formats a render writes."""
FRAME_DECIMALS = 9
"""Frames are drawn at first + k·step rounded to this many decimals, so that the same frame
reached from two starts (a range cut in halves) is the same number."""


def ensure_application() -> QGuiApplication:
    """The running Qt application, or a new one (a QApplication, so that widgets can follow in
    the same process, as in the tests; no window is ever shown)."""
    from PySide6.QtWidgets import QApplication

    app = QGuiApplication.instance()
    if app is None:
        app = QApplication([sys.argv[0] if sys.argv else "inbetweener"])
    assert isinstance(app, QGuiApplication)
    return app


def frame_lattice(first: float, step: float) -> tuple[float, float]:
    """(phase, step): the frames phase + m·step (m whole) that a range from first in steps of
    step lies on; every range of the same step and phase lies on the same lattice."""
    phase = round(first - step * math.floor(first / step + 1e-9), FRAME_DECIMALS)
    return (0.0 if abs(phase - step) < 1e-9 or abs(phase) < 1e-9 else phase), step


def lattice_index(frame: float, lattice: tuple[float, float]) -> int:
    """m for the lattice frame nearest to frame."""
    phase, step = lattice
    return round((frame - phase) / step)


def lattice_frame(m: int, lattice: tuple[float, float]) -> float:
    """The lattice's m-th frame, phase + m·step rounded to ``FRAME_DECIMALS`` decimals."""
    phase, step = lattice
    return round(phase + m * step, FRAME_DECIMALS)


def render_frames(first: float, last: float, step: float) -> list[float]:
    """first, first + step, … ≤ last (last included within 1e-9 of a step), as frames of the
    lattice of first and step (``frame_lattice``): the same numbers whatever range they are in."""
    lattice = frame_lattice(first, step)
    start = lattice_index(first, lattice)
    count = math.floor((last - first) / step + 1e-9) + 1
    return [lattice_frame(start + k, lattice) for k in range(max(0, count))]


def fraction_digits(first: float, step: float) -> int:
    """Decimals a frame's file name needs: 0 when every frame is whole (a whole first frame and
    step), else the fewest from 3 to 9 that write first and step exactly."""

    def whole(x: float, scale: float) -> bool:
        return abs(x * scale - round(x * scale)) <= 1e-9 * max(1.0, abs(x * scale))

    if whole(first, 1.0) and whole(step, 1.0):
        return 0
    for digits in range(3, FRAME_DECIMALS + 1):
        if whole(first, 10.0**digits) and whole(step, 10.0**digits):
            return digits
    return FRAME_DECIMALS


def frame_file_name(frame: float, digits: int = 0) -> str:
    """``frame_0012.png`` (the frame zero-padded to at least 4 digits), ``frame_0012.500.png``
    with 3 decimals, ``frame_-0003.png`` before frame 0."""
    text = f"{abs(frame):.{digits}f}"
    whole, _, fraction = text.partition(".")
    sign = "-" if frame < 0 and float(text) != 0.0 else ""
    return f"frame_{sign}{whole.zfill(4)}{'.' + fraction if fraction else ''}.png"


def even_size(width: int, height: int) -> tuple[int, int]:
    """The size rounded down to even numbers (yuv420p halves the chroma in both directions)."""
    return width - width % 2, height - height % 2


ENCODE_WORKERS = max(1, min(4, (os.cpu_count() or 2) - 1))
"""Threads encoding PNG files while the main thread draws (zlib works without the GIL): one core
is left to the drawing."""
PNG_LEVEL = 1
"""zlib level of the PNG files: the fastest (a flat background compresses well at any level)."""


def _png_chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def encode_png(image: QImage) -> bytes:
    """The image as an 8-bit RGB PNG (no filter, zlib ``PNG_LEVEL``, no metadata): the same
    pixels always give the same bytes. Safe to call from a worker thread: numpy and zlib do the
    work, without the GIL for the most part."""
    if image.format() != QImage.Format.Format_RGB32:
        image = image.convertToFormat(QImage.Format.Format_RGB32)
    width, height = image.width(), image.height()
    pixels = np.frombuffer(memoryview(image.constBits()), dtype=np.uint8)  # type: ignore[arg-type]
    pixels = pixels.reshape(height, image.bytesPerLine())[:, : 4 * width].reshape(height, width, 4)
    raw = np.zeros((height, 1 + 3 * width), dtype=np.uint8)  # a filter byte (0) per row
    rgb = raw[:, 1:].reshape(height, width, 3)
    if sys.byteorder == "little":  # 0xffRRGGBB in memory: B, G, R, 255
        rgb[...] = pixels[:, :, 2::-1]
    else:  # 255, R, G, B
        rgb[...] = pixels[:, :, 1:]
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"".join(
        [
            b"\x89PNG\r\n\x1a\n",
            _png_chunk(b"IHDR", header),
            _png_chunk(b"IDAT", zlib.compress(raw.data, PNG_LEVEL)),
            _png_chunk(b"IEND", b""),
        ]
    )


POSE_BLOCK = 64
"""Frames of the lattice evaluated together (``Scene.transforms``) when a render needs one."""


class _SceneSource:
    """A scene being rendered as a ``SceneSource``: nothing selected, the grid fixed by the
    poses at the scene's first frame (whatever range is rendered).

    Poses of lattice frames are evaluated a block of ``POSE_BLOCK`` at a time, and blocks are
    fixed on the lattice (block b holds frames m = b·POSE_BLOCK … (b + 1)·POSE_BLOCK − 1): a
    vectorised evaluation is exact for each frame only up to rounding that depends on the array
    it is part of, so every run evaluates a frame in the same array, and draws the same picture.
    Frames off the lattice are evaluated alone.
    """

    def __init__(self, scene: Scene, lattice: tuple[float, float]) -> None:
        self._scene = scene
        self._lattice = lattice
        self._blocks: dict[int, tuple[list[float], dict[str, dict[str, FloatArray]]]] = {}

    @property
    def scene(self) -> Scene:
        return self._scene

    @property
    def extent_frame(self) -> float:
        return self._scene.frame_range[0]

    @property
    def selected_object(self) -> str | None:
        return None

    def poses(self, frame: float) -> dict[str, tuple[FloatArray, Quaternion]]:
        m = lattice_index(frame, self._lattice)
        if lattice_frame(m, self._lattice) != frame or frame == self.extent_frame:
            return self._scene.evaluate(frame)
        block, index = divmod(m, POSE_BLOCK)
        if block not in self._blocks:
            start = block * POSE_BLOCK
            frames = [lattice_frame(start + k, self._lattice) for k in range(POSE_BLOCK)]
            if len(self._blocks) > 1:
                self._blocks.pop(next(iter(self._blocks)))
            self._blocks[block] = (frames, self._scene.transforms(np.array(frames)))
        _, transforms = self._blocks[block]
        return {
            name: (t["position"][index].copy(), Quaternion(*t["orientation"][index].tolist()))
            for name, t in transforms.items()
        }


class FrameRenderer:
    """Draws frames of a scene into QImages of ``settings.size`` pixels (module doc).

    camera: the name of the scene's camera to look through, or None for the perspective view
    framed on the whole scene (the viewport's default view); lattice: the (phase, step) of the
    frames that will be asked for (``frame_lattice``), whose poses are evaluated in blocks;
    view: one fixed view for every frame instead of the framed perspective (a playblast of the
    viewport's free view).
    """

    def __init__(
        self,
        scene: Scene,
        settings: RenderSettings | None = None,
        camera: str | None = None,
        lattice: tuple[float, float] = (0.0, 1.0),
        view: View | None = None,
    ) -> None:
        ensure_application()
        self.scene = scene
        self.settings = scene.render if settings is None else settings
        if camera is not None and (scene.camera is None or scene.camera.name != camera):
            have = "it has none" if scene.camera is None else f"its camera is {scene.camera.name!r}"
            raise ValueError(f"camera: the scene has no camera named {camera!r} ({have})")
        self.camera = camera
        self.painter = ScenePainter(_SceneSource(scene, lattice), self.settings)
        self._orbit: View | None = view

    def view(self, frame: float) -> View:
        """The projection of frame: the camera's at that frame, or the framed perspective."""
        width, height = self.settings.size
        camera = self.scene.camera
        if self.camera is not None and camera is not None:
            pose = self.painter.source.poses(frame)[camera.name]
            return camera_view(camera, pose, frame, width, height)
        if self._orbit is None:
            orbit = OrbitCamera()
            orbit.frame(self.painter.extent_points(), width / height)
            self._orbit = orbit.view(width, height)
        return self._orbit

    def render(self, frame: float, view: View | None = None) -> QImage:
        """The picture of frame (through ``view`` if given, else ``self.view(frame)``)."""
        view = self.view(frame) if view is None else view
        image = QImage(int(view.width), int(view.height), QImage.Format.Format_RGB32)
        painter = QPainter(image)
        try:
            self.painter.paint(painter, view, frame, through_camera=self.camera is not None)
        finally:
            painter.end()
        return image


class Output(Protocol):
    """Where a ``RenderJob`` puts its pictures."""

    def write(self, frame: float, image: QImage) -> None:
        """Keep the picture of frame."""

    def close(self) -> None:
        """Finish: every picture written so far is kept (a movie is made of them)."""

    def abort(self) -> None:
        """Give up after an error: what is half-written goes (finished PNG files stay)."""


class FramesOutput:
    """One PNG per frame in a folder, ``frame_file_name(frame, digits)``, encoded on worker
    threads while the next frames are drawn; each file is written to a temporary name and
    renamed, so an interrupted render leaves only whole pictures."""

    def __init__(
        self, folder: str | os.PathLike[str], digits: int = 0, workers: int = ENCODE_WORKERS
    ) -> None:
        self.folder = Path(folder)
        self.digits = digits
        self.written: list[Path] = []
        """The files written, in order of completion."""
        self.encode_seconds = 0.0
        """Time spent encoding and writing, summed over the workers."""
        self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="png")
        self._pending: deque[Future[Path]] = deque()
        self._limit = 2 * workers

    def path(self, frame: float) -> Path:
        """Where the picture of frame goes."""
        return self.folder / frame_file_name(frame, self.digits)

    def _save(self, target: Path, image: QImage) -> Path:
        start = time.perf_counter()
        temporary = temporary_name(str(target))
        try:
            with open(temporary, "wb") as file:
                file.write(encode_png(image))
            os.replace(temporary, target)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(temporary)
            raise
        self.encode_seconds += time.perf_counter() - start
        return target

    def _collect(self, keep: int) -> None:
        while len(self._pending) > keep:
            self.written.append(self._pending.popleft().result())

    def write(self, frame: float, image: QImage) -> None:
        """Hand the picture to a worker (waiting while too many are queued); a failed write of
        an earlier picture raises here."""
        self._pending.append(self._pool.submit(self._save, self.path(frame), image))
        self._collect(self._limit)

    def close(self) -> None:
        """Wait for the pictures handed over (all of them are written) and stop the workers."""
        try:
            self._collect(0)
        finally:
            self._pool.shutdown(wait=True)

    def abort(self) -> None:
        """Let the queued pictures finish (they are whole frames), then stop the workers."""
        for future in self._pending:
            with contextlib.suppress(Exception):
                self.written.append(future.result())
        self._pending.clear()
        self._pool.shutdown(wait=True)


def ffmpeg_executable() -> str:
    """The ffmpeg the imageio-ffmpeg wheel carries (or IMAGEIO_FFMPEG_EXE, if set)."""
    import imageio_ffmpeg

    exe: str = imageio_ffmpeg.get_ffmpeg_exe()
    return exe


_GIF_FILTER = (
    "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=none:diff_mode=rectangle"
)


class MovieOutput:
    """A GIF or MP4 movie at fps, encoded by ffmpeg from raw frames sent down a pipe; written to
    a temporary file beside the target and renamed when closed."""

    def __init__(
        self, path: str | os.PathLike[str], kind: str, size: tuple[int, int], fps: float
    ) -> None:
        if kind not in MOVIE_KINDS:
            raise ValueError(f"kind: expected one of {', '.join(MOVIE_KINDS)}, got {kind!r}")
        width, height = size
        if kind == "mp4" and (width % 2 or height % 2):
            raise ValueError(f"size: an mp4 needs an even width and height, got {width}×{height}")
        if not (math.isfinite(fps) and fps > 0):
            raise ValueError(f"fps: expected a finite number above 0, got {fps!r}")
        self.path = Path(path)
        self.kind = kind
        self.size = (width, height)
        self.fps = fps
        self.frames = 0
        """Frames sent to the encoder so far."""
        self.encode_seconds = 0.0
        """Time spent handing frames to the encoder (waiting for it when it lags)."""
        self._temporary = temporary_name(str(self.path))
        rate = Fraction(repr(float(fps))).limit_denominator(100_000)
        pixel_format = "bgra" if sys.byteorder == "little" else "argb"  # QImage RGB32 in memory
        command = [
            ffmpeg_executable(),
            "-hide_banner",
            "-loglevel",
            "error",
            "-y",
            "-f",
            "rawvideo",
            "-pix_fmt",
            pixel_format,
            "-s",
            f"{width}x{height}",
            "-framerate",
            f"{rate.numerator}/{rate.denominator}",
            "-i",
            "-",
            "-an",
        ]
        if kind == "mp4":
            command += ["-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "18"]
            command += ["-preset", "fast", "-movflags", "+faststart", "-f", "mp4"]
        else:
            command += ["-vf", _GIF_FILTER, "-loop", "0", "-f", "gif"]
        command.append(self._temporary)
        self._log = tempfile.TemporaryFile()  # noqa: SIM115 (closed in close or abort)
        # A session of its own: Ctrl+C in the terminal stops the render, not the encoder, which
        # then finishes the movie from the frames it has.
        self._process = subprocess.Popen(
            command,
            stdin=subprocess.PIPE,
            stdout=subprocess.DEVNULL,
            stderr=self._log,
            start_new_session=True,
        )

    def write(self, frame: float, image: QImage) -> None:
        """Send the picture to the encoder."""
        start = time.perf_counter()
        if (image.width(), image.height()) != self.size:
            raise ValueError(
                f"frame {frame:g}: expected a {self.size[0]}×{self.size[1]} picture, "
                f"got {image.width()}×{image.height()}"
            )
        if image.format() != QImage.Format.Format_RGB32:
            image = image.convertToFormat(QImage.Format.Format_RGB32)
        stdin = self._process.stdin
        assert stdin is not None
        try:
            stdin.write(memoryview(image.constBits()).tobytes())  # type: ignore[arg-type]
        except BrokenPipeError:
            raise OSError(f"{self.path}: the encoder stopped: {self._errors()}") from None
        self.frames += 1
        self.encode_seconds += time.perf_counter() - start

    def _errors(self) -> str:
        self._process.wait()
        self._log.seek(0)
        text = self._log.read().decode("utf-8", "replace").strip()
        return text.splitlines()[-1] if text else f"ffmpeg exit code {self._process.returncode}"

    def close(self) -> None:
        """Finish the movie from the frames sent and put it in place (no frames: no movie)."""
        stdin = self._process.stdin
        assert stdin is not None
        with contextlib.suppress(BrokenPipeError):
            stdin.close()
        code = self._process.wait()
        try:
            if code != 0:
                raise OSError(f"{self.path}: the encoder failed: {self._errors()}")
            if self.frames == 0:
                raise OSError(f"{self.path}: no frames to make a movie of")
            os.replace(self._temporary, self.path)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(self._temporary)
            raise
        finally:
            self._log.close()

    def abort(self) -> None:
        """Stop the encoder and remove the unfinished movie."""
        with contextlib.suppress(OSError):
            self._process.kill()
        self._process.wait()
        self._log.close()
        with contextlib.suppress(OSError):
            os.unlink(self._temporary)


@dataclass
class RenderJob:
    """Render ``frames`` with ``renderer`` into ``output`` one ``step()`` at a time."""

    renderer: FrameRenderer
    frames: Sequence[float]
    output: Any
    done: int = 0
    draw_seconds: float = 0.0

    @property
    def finished(self) -> bool:
        """Whether every frame is rendered."""
        return self.done >= len(self.frames)

    def step(self) -> float:
        """Render and write the next frame; returns it."""
        frame = self.frames[self.done]
        start = time.perf_counter()
        image = self.renderer.render(frame)
        self.draw_seconds += time.perf_counter() - start
        self.output.write(frame, image)
        self.done += 1
        return frame

    def close(self) -> None:
        """Finish the output with the frames rendered so far."""
        self.output.close()

    def abort(self) -> None:
        """Give up: the output's unfinished part goes."""
        self.output.abort()


def render_to_folder(
    scene: Scene,
    frames: Iterable[float],
    folder: str | os.PathLike[str],
    *,
    perspective: bool = False,
    settings: RenderSettings | None = None,
) -> list[Path]:
    """Render frames of scene as PNG files in folder (made if missing), named as
    ``inbetweener render --out`` names them, through the scene's camera (or the framed
    perspective view when it has none or ``perspective``); the files in frame order. The
    animation language's "producing and storing frames", for scripts."""
    chosen = [float(f) for f in frames]
    if not chosen:
        raise ValueError("frames: expected at least one frame")
    target = Path(folder)
    target.mkdir(parents=True, exist_ok=True)
    camera = None if perspective or scene.camera is None else scene.camera.name
    renderer = FrameRenderer(scene, settings, camera)
    digits = 0 if all(f.is_integer() for f in chosen) else 3
    output = FramesOutput(target, digits)
    try:
        for frame in chosen:
            output.write(frame, renderer.render(frame))
    except BaseException:
        output.abort()
        raise
    output.close()
    return [output.path(frame) for frame in chosen]


def image_array(image: QImage) -> np.ndarray:
    """The picture's pixels as an (height, width, 3) uint8 RGB array (for tests and checks)."""
    rgb = image.convertToFormat(QImage.Format.Format_RGB888)
    line = rgb.bytesPerLine()
    data = np.frombuffer(memoryview(rgb.constBits()), dtype=np.uint8)  # type: ignore[arg-type]
    return (
        data.reshape(rgb.height(), line)[:, : 3 * rgb.width()]
        .reshape(rgb.height(), rgb.width(), 3)
        .copy()
    )
