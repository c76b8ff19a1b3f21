"""The one drawing of a scene at a frame: what the 3D viewport shows and every render is.

``ScenePainter`` paints, with QPainter through a ``View`` (``app.views.projection``), the
background, the ground grid (y = 0, the scene's up is +y), every path as a thin polyline with a
tick at each whole frame, each object as its model (``MODEL_MESHES``: by default a small dart,
nose along its local forward −z, a fin along its local up +y; or a box, a sphere, its axes alone
or nothing) in its colour and size with its local axes x/y/z in red/green/blue, the scene camera
as a frustum (unless looking through it), names, a caption and the world axes — each part
switched by ``core.render.RenderSettings``; an object (or camera) whose "visible" channel is 0 at
the frame is not drawn, and the view through the camera takes its fov channel and clip
(``camera_view``). It draws onto any paint device: the ``Viewport`` widget, and a
``QImage`` with no window at all (``app.render``), so the editor's view and a render are one
drawing. Every pen is 1-px cosmetic (design.md §6).

What it draws comes from a ``SceneSource``: the scene, the poses at a frame, the selection and
the frame that fixes the grid's extent. Local paths, ticks and scales are cached until
``invalidate`` says an object changed. For the widget, the background, ground grid and still root
paths can be drawn into a cached pixmap (``layered``), redrawn only when they change (view, size,
bounds, selection, a path); a path that just changed, and every child's path (carried by its
moving parent), is drawn over it at each paint, with the models. Every frame depends only on the
scene and the frame (never on what was drawn before): a render of frames in two halves draws the
same pictures as one run. For the viewport, ``timing_ticks`` places the selected timed path's
frame ticks (coloured by speed; placed again only when the view, the timing or the parent's pose
changed) and ``draw_timing_ticks`` draws them; ``path_samples`` is the path a tick drag follows.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cache, lru_cache
from typing import Any, Protocol, cast

import numpy as np
import pyqtgraph as pg
import pyqtgraph.functions as fn
import shiboken6
from PySide6.QtCore import QLineF, QPointF, QRectF, QSize, Qt
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QFontMetrics,
    QPainter,
    QPen,
    QPixmap,
    QPolygonF,
    QStaticText,
)

from app import theme
from app.views.path_view.geometry import SPEED_BINS, curve_samples
from app.views.path_view.items import SPEED_COLOURS
from app.views.projection import View, nice_step
from core.curve import FloatArray
from core.models import CLOSED_MODELS, DART
from core.models import MODEL_TRIANGLES as MODEL_TRIANGLES_OF
from core.orientation import LOCAL_RIGHT, LOCAL_UP, world_axes
from core.quaternion import Quaternion, rotate_vectors
from core.render import RenderSettings
from core.scene import (
    DEFAULT_COLOUR,
    POSITION_CHANNELS,
    SCALE_CHANNEL,
    VISIBLE_CHANNEL,
    Camera,
    Scene,
    SceneObject,
)
from core.timing import EaseTiming

__all__ = [
    "AXIS_LENGTH",
    "FRUSTUM_DEPTH",
    "MAX_TICKS",
    "MIN_GRID_EXTENT",
    "MIN_MODEL_PIXELS",
    "MODEL_LENGTH",
    "MODEL_MESHES",
    "MODEL_TRIANGLES",
    "ScenePainter",
    "SceneSource",
    "TimingTicks",
    "camera_view",
]

MODEL_TRIANGLES = DART
"""The default object model in local coordinates (unit size × the object's world scale): a dart
whose nose points along LOCAL_FORWARD (−z), wings along ±x, a fin along +y (``core.models``)."""


def _shading(name: str, triangles: FloatArray) -> FloatArray:
    """Each triangle's shading kind (``MODEL_MESHES``)."""
    if name == "dart":
        return np.array([0, 0, 1])
    return np.full(triangles.shape[0], 2 if name in CLOSED_MODELS else 0)


MODEL_MESHES: dict[str, tuple[FloatArray, FloatArray]] = {
    name: (triangles, _shading(name, triangles)) for name, triangles in MODEL_TRIANGLES_OF.items()
}
"""Each model of ``core.scene.MODELS`` as local triangles (T, 3, 3) and each triangle's shading:
0 a wing (lighter seen from the local up side), 1 the dart's fin, 2 a face of a closed model
(drawn when it faces the eye, lit by ``_LIGHT``). "axes" is the local axes alone, drawn even
when the axes are switched off; a model not here is drawn as "none" (its name only)."""
_LIGHT = np.array([0.35, 1.0, 0.55]) / np.linalg.norm([0.35, 1.0, 0.55])
_SHADES = 24  # lights of closed models are rounded to this many steps (brushes are cached)
MODEL_LENGTH = 1.7
"""Nose-to-tail length of the model in local units."""
MIN_MODEL_PIXELS = 30.0
"""A model (or camera frustum) that would look smaller than this many pixels is drawn enlarged
to this size, so every object stays readable from afar; close up it is true to scale."""
AXIS_LENGTH = 1.4
"""Length of the drawn local axes, in local units (× world scale)."""
FRUSTUM_DEPTH = 3.0
"""Depth of the drawn camera frustum in scene units (× the camera's scale)."""
MIN_GRID_EXTENT = 10.0
"""The ground grid spans at least this many scene units (a small scene still gets a floor)."""
MAX_TICKS = 1000
"""At most this many frame ticks per path (a longer range ticks every k-th frame)."""
TICK_PIXELS = 2.5
"""Half the length of a frame tick across its path, in pixels (less where the ticks are closer
than about three pixels apart)."""

_MODEL_FILL = DEFAULT_COLOUR
_PATH_COLOR = "#5d6270"
_TICK_COLOR = "#8a909c"

_TRACK_PATH_SAMPLES = 1000  # samples of a path drawn from x/y/z tracks (two per frame, at most)
_TICK_DELTA = 0.25  # frames either side of a tick that give its direction along the path
TIMING_TICK_PIXELS = 4.0
"""Half the length of a timing tick (the selected timed path's, ``timing_ticks``) in pixels;
every 10th frame's is twice as long."""
_TIMING_DU = 1e-3  # of the path's domain either side of a timing tick: its direction
MIN_TIMING_TICK_GAP = 3.0
"""Timing ticks closer than this many pixels apart on average along the path as seen are
thinned to every 2nd, 5th, 10th, 20th… frame (as the graph editor's velocity ticks stop under
3 px): a band of ticks shows no spacing, and their spacing is the speed."""


def _ticked_range(frame_range: tuple[float, float]) -> tuple[int, int, int]:
    """(first, last, step): the whole frames of a frame range that get a tick, every one (step
    1) or every k-th past ``MAX_TICKS``; last < first when the range holds no whole frame."""
    start, stop = math.ceil(frame_range[0]), math.floor(frame_range[1])
    return start, stop, max(1, math.ceil((stop - start + 1) / MAX_TICKS))


@dataclass(frozen=True)
class TimingTicks:
    """The frame ticks of the selected object's timed path as one paint drew them (pixels):
    where the object is at each frame, the spacing coloured by speed (as the path view's)."""

    name: str
    frames: FloatArray
    """(F,) the frames ticked: every whole frame of the scene (every k-th past ``MAX_TICKS``), or
    where those stand under ``MIN_TIMING_TICK_GAP`` px apart, the multiples of a step of 2, 5,
    10, 20… frames."""
    centres: FloatArray
    """(F, 2) the object's place on its path at each frame (NaN behind the eye)."""
    ends: FloatArray
    """(2F, 2) each tick's two ends, across the path."""
    bins: Any
    """(F,) each tick's speed colour, 0 (slow) … ``SPEED_BINS`` − 1 (the fastest)."""
    lines: FloatArray = field(default_factory=lambda: np.zeros((0, 4)))
    """(K, 4) the drawn ticks (x1, y1, x2, y2), those seen end-on or behind the eye left out,
    grouped by speed colour (frame order within a colour)."""
    batches: tuple[tuple[int, int, int], ...] = ()
    """(speed colour, first, end) of each colour's rows of ``lines``: what is drawn, in order."""


@dataclass(frozen=True, eq=False)
class _ModelBatch:
    """The parts of the models' batch that a frame does not change (``_model_batch``): per
    object its own size; per triangle its object, its local corners, its shading kind and its
    base colour (an index into ``base_names``); the rows to rotate; which objects show axes."""

    own: FloatArray
    owner: Any
    triangles: FloatArray
    shading: Any
    closed: Any
    vertex_owner: Any
    row_of: Any
    axes_local: FloatArray
    base_names: list[str]
    base_of: Any
    axes: Any


@cache
def _speed_pens() -> tuple[QPen, ...]:
    """The path view's speed colours (``SPEED_COLOURS`` over ``SPEED_BINS`` steps) as pens."""
    colours = pg.ColorMap(np.linspace(0.0, 1.0, len(SPEED_COLOURS)), list(SPEED_COLOURS))
    return tuple(
        _make_pen(colour) for colour in colours.map(np.linspace(0.0, 1.0, SPEED_BINS), "qcolor")
    )


class SceneSource(Protocol):
    """Where a ``ScenePainter`` takes the scene from (the document, or a scene being rendered)."""

    @property
    def scene(self) -> Scene:
        """The scene to draw."""

    @property
    def extent_frame(self) -> float:
        """The frame whose poses, with the paths, fix the ground grid's extent and the framing."""

    @property
    def selected_object(self) -> str | None:
        """The object drawn highlighted, or None."""

    def poses(self, frame: float) -> dict[str, tuple[FloatArray, Quaternion]]:
        """World (position, orientation) of every object and the camera at frame."""


def _shown(obj: SceneObject, frame: float) -> bool:
    """Whether the object is drawn at frame (its "visible" channel; shown without one)."""
    if VISIBLE_CHANNEL not in obj.tracks and VISIBLE_CHANNEL not in obj.expressions:
        return True
    return bool(obj.visible(frame))


def camera_view(
    camera: Camera, pose: tuple[FloatArray, Quaternion], frame: float, width: float, height: float
) -> View:
    """The projection through the scene camera at frame (its pose there, its fov channel, its
    near and far clip) into a width × height image: the viewport's and every render's."""
    position, q = pose
    right, up, forward = world_axes(q)
    far = math.inf if camera.far is None else camera.far
    fov = float(camera.fov_at(frame))
    return View(position, right, up, forward, fov, width, height, camera.near, far)


def _make_pen(color: str | QColor, alpha: float = 1.0) -> QPen:
    c = QColor(color)
    c.setAlphaF(alpha)
    pen = QPen(c, 1.0)
    pen.setCosmetic(True)
    return pen


@cache
def outlines_closed(obj: Any) -> bool:
    """Whether the object's key shapes are closed loops (an outline drawn back to its start)."""
    return bool(obj.shape is not None and obj.shape.closed)


@lru_cache(maxsize=256)
def _pen(color: str, alpha: float = 1.0) -> QPen:
    """A 1-px cosmetic pen of color (a name or #rgb) at alpha, made once (painters copy it)."""
    return _make_pen(color, alpha)


def polygon_of(points: FloatArray) -> QPolygonF:
    """Pixel points (N, 2) as a QPolygonF, filled from the array in one copy (no QPointF each)."""
    polygon = fn.create_qpolygonf(points.shape[0])
    fn.ndarray_from_qpolygonf(polygon)[:] = points
    return polygon


@cache
def _selected_path_pen() -> QPen:
    """The selected path's: opaque and wider than the layer's plain 1-px line it is drawn over."""
    pen = _make_pen(theme.ACCENT)
    pen.setWidthF(1.6)
    return pen


def _shaded(color: str, factor: float) -> QColor:
    c = QColor(color)
    return QColor.fromRgbF(c.redF() * factor, c.greenF() * factor, c.blueF() * factor)


@cache
def _model_brush(color: str, light: float) -> QBrush:
    return QBrush(_shaded(color, light))


@cache
def _model_outline(color: str) -> QPen:
    return _make_pen(_shaded(color, 0.45))


@cache
def _face_outline(color: str, light: float) -> QPen:
    return _make_pen(_shaded(color, light))


_LABEL_COLOR = QColor(theme.TEXT_DIM)
_LABEL_SELECTED = QColor(theme.SELECTION)
_AXES_LOCAL = np.array([LOCAL_RIGHT, LOCAL_UP, (0.0, 0.0, 1.0)], dtype=np.float64)
"""The drawn local axes: +x red, +y green, +z (the back, since forward is −z) blue."""
_AXES_COLORS = (theme.X_COLOR, theme.Y_COLOR, theme.Z_COLOR)


def _view_key(view: View) -> tuple:
    """Everything that fixes a view's projection, comparable with ==."""
    axes = np.concatenate([view.eye, view.right, view.up, view.forward]).tobytes()
    return (axes, view.fov, view.width, view.height, view.near, view.far)


def _padded3(points: Any) -> FloatArray:
    a = np.asarray(points, dtype=np.float64)
    a = a.reshape(a.shape[0], -1)
    if a.shape[1] == 2:
        a = np.concatenate([a, np.zeros((a.shape[0], 1))], axis=1)
    return a


LABEL_NUDGES = 4
"""Lines a label is moved down past the labels drawn before it; one still covered is not drawn."""
_LABEL_GAP = 4.0  # pixels kept clear between two labels side by side
_LABEL_CELL = 48.0  # pixels: the side of the cells labels are filed under for overlap tests


def _meets(
    cells: dict[tuple[int, int], list[tuple[float, float, float, float]]],
    columns: range,
    left: float,
    top: float,
    right: float,
    bottom: float,
) -> tuple[float, float, float, float] | None:
    """A label filed in ``cells`` that the box (left, top, right, bottom), which lies in the
    cell ``columns``, meets (looked for in the cells it covers only), or None. A label meets a
    box only where both are filed: in a cell the box covers."""
    rows = range(math.floor(top / _LABEL_CELL), math.floor(bottom / _LABEL_CELL) + 1)
    for i in columns:
        for j in rows:
            for box in cells.get((i, j), ()):
                a, b, c, d = box
                if a < right and left < c and b < bottom and top < d:
                    return box
    return None


def draw_segments(painter: QPainter, a: FloatArray, b: FloatArray) -> None:
    """Draw the 2-D segments a[i]–b[i] with the painter's (cosmetic) pen: ``draw_lines``, the
    same pixels as a QPainterPath of them, without building one."""
    draw_lines(painter, np.concatenate([a, b], axis=1))


def draw_lines(painter: QPainter, lines: FloatArray) -> None:
    """Draw segments (K, 4) rows x1, y1, x2, y2 with the painter's pen, straight from the array
    (no QPainterPath built; with a cosmetic pen the same pixels as a path of the segments)."""
    rows = np.ascontiguousarray(lines, dtype=np.float64)
    if rows.shape[0]:
        address = rows.__array_interface__["data"][0]  # (``rows.ctypes`` imports ctypes each call)
        first = cast(QLineF, shiboken6.wrapInstance(address, QLineF))  # views rows[0]
        painter.drawLines(first, int(rows.shape[0]))


class ScenePainter:
    """Draws a ``SceneSource``'s scene at a frame through a ``View`` (module doc)."""

    def __init__(self, source: SceneSource, settings: RenderSettings | None = None) -> None:
        self.source = source
        self.settings = RenderSettings() if settings is None else settings
        """What is drawn (the size in it is the caller's business: the view has its own)."""
        self.font = QFont()
        """The font of the caption; names and axis letters are a point smaller."""
        self.layer_renders = 0
        """How many times the cached layer (background, ground grid, still root paths) was drawn."""
        self.layer_paths: tuple[str, ...] = ()
        """The paths in the cached layer; every other path is drawn on top of it at each paint."""
        self.drawn_poses: dict[str, tuple[FloatArray, Quaternion]] = {}
        self.drawn_shapes: dict[str, FloatArray] = {}
        """Object name → the in-between outline as drawn by the last paint, (points, 2) pixels."""
        """Object name → (world position, orientation) as drawn by the last paint."""
        self.drawn_frame: float | None = None
        """The frame the last paint showed."""
        self.screen_origins: dict[str, tuple[float, float]] = {}
        """Object name → its origin's pixel position in the last paint (where it is clicked)."""
        self.last_view: View | None = None
        """The view of the last paint."""
        self._local_paths: dict[str, FloatArray | None] = {}
        self._local_ticks: dict[str, FloatArray | None] = {}
        self._timing_local: dict[
            str, tuple[int, tuple[FloatArray, FloatArray, Any, FloatArray, Any] | None]
        ] = {}  # name → (the frames' step, the ticks' local data)
        self._tick_step: tuple[tuple, int, int] | None = None  # (view key, path serial, step)
        self._timing_drawn: tuple[tuple, Any, TimingTicks] | None = None
        self._path_serials: dict[str, int] = {}
        self._serial = 0
        self._live_paths: set[str] = set()
        self._edited_paths: set[str] = set()  # paths changed since the last paint
        # name → (view key, points, their clipped segments): a path that did not move or change
        # is not clipped again while the view stays (a still, selected path at every frame).
        self._clipped: dict[str, tuple[tuple, FloatArray, tuple[FloatArray, FloatArray]]] = {}
        self._camera_drawn: tuple[tuple, FloatArray, FloatArray, float, float] | None = None
        self._models_batch: tuple[tuple, _ModelBatch, tuple] | None = None
        self._layer: QPixmap | None = None
        self._layer_key: tuple | None = None
        self._layer_contents: tuple = ()
        self._layer_version: tuple = ()  # (paths version, path serial, node names) of it
        self._paths_version = 0  # counts invalidate calls (what the layer's paths depend on)
        self._scales_key: tuple | None = None
        self._scales: dict[str, float] | None = None
        self._local_scales: dict[str, float] = {}
        self._tracked_scales: set[str] = set()  # local scales that a "scale" track varies
        self._text_widths: dict[tuple[str, str], int] = {}
        self._label_style: tuple[str, QFontMetrics] = ("", QFontMetrics(self.font))
        self._box: tuple[FloatArray, FloatArray] | None = None
        self._pose_points: FloatArray | None = None
        self._path_boxes: dict[str, tuple[int, FloatArray, FloatArray]] = {}
        self._static_texts: dict[str, QStaticText] = {}
        self._label_cells: dict[tuple[int, int], list[tuple[float, float, float, float]]] = {}
        self.drawn_labels: dict[str, tuple[float, float, float, float]] = {}
        """Name → (left, top, right, bottom) of each label the last paint drew."""
        self._size = (1.0, 1.0)
        self._small: tuple[QFont, QFont] | None = None
        self._ease_rate: tuple[EaseTiming, FloatArray, FloatArray] | None = None

    # -- cached geometry ----------------------------------------------------------------------

    def invalidate(self, name: str | None) -> None:
        """Forget cached geometry: one object's path (name) or everything (None). A path that
        changed is drawn over the cached layer (not into it) until the layer is next redrawn."""
        self._paths_version += 1
        if name is None:
            self._local_paths.clear()
            self._local_ticks.clear()
            self._timing_local.clear()
            self._live_paths.clear()
            self._edited_paths.clear()
        else:
            self._local_paths.pop(name, None)
            self._local_ticks.pop(name, None)
            self._timing_local.pop(name, None)
            self._live_paths.add(name)
            self._edited_paths.add(name)
        self.forget_scale(name)
        self.forget_bounds()

    def forget_bounds(self) -> None:
        """Measure the bounds again (a scale or a rotation moved what the grid must span)."""
        self._pose_points = self._box = None

    def forget_ticks(self, name: str) -> None:
        """Place the object's frame ticks again (its timing changed, not its path)."""
        self._local_ticks.pop(name, None)
        self._timing_local.pop(name, None)

    def forget_scale(self, name: str | None) -> None:
        """Evaluate the object's local scale (None: every one's) again; world scales follow."""
        if name is None:
            self._local_scales.clear()
            self._tracked_scales.clear()
        else:
            self._local_scales.pop(name, None)
            self._tracked_scales.discard(name)
        self._scales = None

    def nodes(self) -> dict[str, Any]:
        """Every object and the camera by name."""
        scene = self.source.scene
        nodes = dict(scene.objects)
        if scene.camera is not None:
            nodes[scene.camera.name] = scene.camera
        return nodes

    def _local_path(self, obj: Any) -> FloatArray | None:
        """Samples (N, 3) of the object's path in its parent's space, cached until it changes:
        the spatial path of a path motion, else the x/y/z tracks over the frame range."""
        if obj.name in self._local_paths:
            return self._local_paths[obj.name]
        points: FloatArray | None = None
        motion = obj.position
        if motion is not None:
            path = motion.path
            u0, u1 = path.domain
            segments = len(getattr(path, "coefficients", ())) or 16
            count = int(min(4096, max(256, 24 * segments)))
            points = _padded3(path.evaluate(np.linspace(u0, u1, count)))
        elif any(c in obj.tracks for c in POSITION_CHANNELS):
            first, last = self.source.scene.frame_range
            count = int(min(_TRACK_PATH_SAMPLES, max(2, 2 * (last - first) + 1)))
            points = _padded3(obj.local_position(np.linspace(first, last, count)))
            if np.ptp(points, axis=0).max() == 0.0:
                points = None  # a still object has no path to draw
        offset = obj.parent_offset
        if points is not None and not offset.is_identity:
            points = offset.apply(points)  # from the object's own space into its parent's
        self._local_paths[obj.name] = points
        self._serial += 1
        self._path_serials[obj.name] = self._serial
        return points

    def _local_tick_points(self, obj: Any) -> FloatArray | None:
        """(N, 3, 3): the object's position at each whole frame of the frame range (every k-th
        past ``MAX_TICKS``) and a quarter frame before and after it, in its parent's space; None
        for an object without a path."""
        if obj.name in self._local_ticks:
            return self._local_ticks[obj.name]
        ticks: FloatArray | None = None
        if self._local_path(obj) is not None:
            start, stop, every = _ticked_range(self.source.scene.frame_range)
            if stop >= start:
                frames = np.arange(start, stop + 1, every, dtype=np.float64)
                around = frames[:, None] + np.array([0.0, -_TICK_DELTA, _TICK_DELTA])[None, :]
                points = _padded3(obj.local_position(around.reshape(-1)))
                offset = obj.parent_offset
                if not offset.is_identity:
                    points = offset.apply(points)  # into the parent's space, as the path
                ticks = points.reshape(-1, 3, 3)
        self._local_ticks[obj.name] = ticks
        return ticks

    def world_scales(self, frame: float, nodes: dict[str, Any]) -> dict[str, float]:
        """Every object's world scale at ``frame``; a local scale is kept until the object
        changes, or the frame does where a "scale" track varies it (evaluating it is the costly
        part): without one anywhere, a new frame keeps the world scales as they are."""
        key = (frame, id(self.source.scene))
        if key != self._scales_key:
            if self._scales_key is None or key[1] != self._scales_key[1]:  # another scene
                self.forget_scale(None)
            elif self._tracked_scales:
                for name in self._tracked_scales:
                    self._local_scales.pop(name, None)
                self._tracked_scales.clear()
                self._scales = None
            self._scales_key = key
        if self._scales is not None and self._scales.keys() == nodes.keys():
            return self._scales
        local, scales = self._local_scales, {}

        def scale_of(name: str) -> float:
            if name not in scales:
                obj = nodes[name]
                own = local.get(name)
                if own is None:  # without a "scale" track it is the constant (core.scene)
                    tracked = SCALE_CHANNEL in obj.tracks
                    own = float(obj.local_scale(frame)) if tracked else obj.scale
                    own = local[name] = own * obj.parent_offset.scale
                    if tracked:
                        self._tracked_scales.add(name)
                scales[name] = own if obj.parent is None else own * scale_of(obj.parent)
            return scales[name]

        for name in nodes:
            scale_of(name)
        self._scales = scales
        return scales

    def _carried(
        self,
        obj: Any,
        local: FloatArray,
        poses: dict[str, tuple[FloatArray, Quaternion]],
        scales: dict[str, float],
    ) -> FloatArray:
        """Points in the object's parent's space (…, 3) in the world, by the parent's pose."""
        if obj.parent is None:
            return local
        p, q = poses[obj.parent]
        flat = local.reshape(-1, 3)
        return (p + rotate_vectors(q.as_array(), scales[obj.parent] * flat)).reshape(local.shape)

    def _moving_paths(
        self,
        nodes: dict[str, Any],
        poses: dict[str, tuple[FloatArray, Quaternion]],
        scales: dict[str, float],
        cached: frozenset[str],
    ) -> dict[str, FloatArray]:
        """World paths not in the cached layer: a child's is carried by its parent's current pose,
        a root path that just changed is its own."""
        out: dict[str, FloatArray] = {}
        for name, obj in nodes.items():
            if name in cached:
                continue
            local = self._local_path(obj)
            if local is not None:
                out[name] = self._carried(obj, local, poses, scales)
        return out

    def _pose_extent(self) -> FloatArray:
        """The origin and the space around every object's position at the source's extent frame
        (M, 3); kept until the scene changes (so the grid stays put during playback)."""
        if self._pose_points is None:
            frame = float(self.source.extent_frame)
            poses = self.source.poses(frame)
            scales = self.world_scales(frame, self.nodes())
            positions = np.array([p for p, _ in poses.values()]).reshape(-1, 1, 3)
            sizes = np.array([scales[name] for name in poses]).reshape(-1, 1, 1)
            box = np.concatenate([np.eye(3), -np.eye(3)]) * AXIS_LENGTH  # room for models
            around = (positions + sizes * box).reshape(-1, 3)
            outlines = [  # an object with key shapes: room for every key outline
                self._placed_outline(obj, poses[name], scales[name])
                for name, obj in self.source.scene.objects.items()
                if obj.shape is not None and name in poses
            ]
            self._pose_points = np.concatenate([np.zeros((1, 3)), around, *outlines])
        return self._pose_points

    @staticmethod
    def _placed_outline(
        obj: Any, pose: tuple[FloatArray, Quaternion], scale: float, points: Any = None
    ) -> FloatArray:
        """Shape points of obj (None: every key shape's) in the world, placed by its pose × its
        size and world scale, (M, 3)."""
        if points is None:
            points = np.concatenate([np.asarray(k.points) for k in obj.shape.shapes])
        points = np.asarray(points, dtype=np.float64)
        local = np.zeros((points.shape[0], 3))
        local[:, : points.shape[1]] = points
        origin, turn = pose
        return np.asarray(origin) + rotate_vectors(turn.as_array(), obj.size * scale * local)

    def _root_paths(self) -> dict[str, FloatArray]:
        """The samples of every root object's path (its parent's space is the world)."""
        out: dict[str, FloatArray] = {}
        for name, obj in self.nodes().items():
            if obj.parent is None and (local := self._local_path(obj)) is not None:
                out[name] = local
        return out

    def prepare_framing_step(self) -> bool:
        """Compute one more piece of what framing needs (the pose extent, then one root path a
        call); False once all is there. A big scene's framing spreads over event-loop turns."""
        if self._pose_points is None:
            self._pose_extent()
            return True
        for name, obj in self.nodes().items():
            if obj.parent is None and name not in self._local_paths:
                self._local_path(obj)
                return True
        return False

    def extent_points(self) -> FloatArray:
        """``_pose_extent`` and every root path's samples (M, 3): what framing must show."""
        return np.concatenate([self._pose_extent(), *self._root_paths().values()])

    def bounds(self) -> tuple[FloatArray, FloatArray]:
        """The box around ``extent_points`` (each path's own box is kept with its samples)."""
        if self._box is None:
            points = self._pose_extent()
            lows, highs = [points.min(axis=0)], [points.max(axis=0)]
            for name, local in self._root_paths().items():
                serial = self._path_serials[name]
                cached = self._path_boxes.get(name)
                if cached is None or cached[0] != serial:
                    cached = self._path_boxes[name] = (serial, local.min(axis=0), local.max(axis=0))
                lows.append(cached[1])
                highs.append(cached[2])
            self._box = (np.min(lows, axis=0), np.max(highs, axis=0))
        return self._box

    # -- painting -----------------------------------------------------------------------------

    def paint(
        self,
        painter: QPainter,
        view: View,
        frame: float,
        through_camera: bool = False,
        layered: bool = False,
        dpr: float = 1.0,
    ) -> None:
        """Draw the scene at frame through view onto the painter's device (view.width ×
        view.height pixels): through_camera leaves out the camera's frustum and names it in the
        caption; layered keeps the background, grid and still paths in a cached pixmap."""
        settings = self.settings
        scene = self.source.scene
        frame = float(frame)
        poses = self.source.poses(frame)
        nodes = self.nodes()
        scales = self.world_scales(frame, nodes)
        self._size = (float(view.width), float(view.height))
        if layered:
            painter.drawPixmap(0, 0, self._layer_for(view, nodes, dpr))
            cached = frozenset(self.layer_paths)
        else:
            self.layer_paths = ()
            self._layer = self._layer_key = None
            painter.fillRect(QRectF(0.0, 0.0, view.width, view.height), QColor(settings.background))
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
            if settings.grid:
                self._draw_grid(painter, view)
            cached = frozenset()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        self.last_view = view
        self.screen_origins = {}
        self._label_cells = {}
        self.drawn_labels = {}
        if settings.paths:
            moving = self._moving_paths(nodes, poses, scales, cached)
            selected = self.source.selected_object
            if selected in cached and (local := self._local_path(nodes[selected])) is not None:
                moving[selected] = local  # a still root path: the layer's, highlighted over it
            self._draw_paths(painter, view, moving)
        if settings.ticks:
            self._draw_ticks(painter, view, nodes, poses, scales)
        painter.setFont(self._small_font())
        metrics = painter.fontMetrics()
        self._label_style = (painter.font().key(), metrics)
        camera = scene.camera
        if camera is not None and not through_camera and _shown(camera, frame):
            pose = poses[camera.name]
            self._draw_camera(painter, view, *pose, scales[camera.name], camera, frame)
        models = {n: poses[n] for n, obj in scene.objects.items() if _shown(obj, frame)}
        self._draw_models(painter, view, models, scales)
        self._draw_shapes(painter, view, models, scales, frame)
        if settings.labels:
            self._draw_hud(painter, frame, camera if through_camera else None)
        if settings.axes:
            self._draw_axes_gizmo(painter, view)
        self.drawn_poses = {n: (np.array(p), q) for n, (p, q) in poses.items()}
        self.drawn_frame = frame
        self._edited_paths.clear()

    def _layer_for(self, view: View, nodes: dict[str, Any], dpr: float) -> QPixmap:
        """The background, ground grid and still root paths as seen through ``view``, redrawn
        only when the view, the size, the bounds, the selection or one of those paths changed.
        Redrawn anyway, it takes back every root path but those changed since the last paint
        (a path being dragged, which may move the grid's bounds at any step, stays over it)."""
        key = (_view_key(view), dpr, self.grid_spec(), self.settings)
        layer = self._layer
        names = tuple(nodes)
        if (
            layer is not None
            and key == self._layer_key
            and self._layer_version
            == (
                self._paths_version,
                self._serial,
                names,
            )
        ):
            return layer  # no path came, went or changed since: the same contents
        if key != self._layer_key:
            self._live_paths &= self._edited_paths
        paths: dict[str, FloatArray] = {}
        if self.settings.paths:
            for name, obj in nodes.items():
                if obj.parent is None and name not in self._live_paths:
                    points = self._local_path(obj)
                    if points is not None:
                        paths[name] = points
        contents = tuple((name, self._path_serials[name]) for name in paths)
        if layer is None or key != self._layer_key or contents != self._layer_contents:
            layer = self._render_layer(view, dpr, paths)
            self._layer_key, self._layer_contents = key, contents
        self._layer_version = (self._paths_version, self._serial, names)
        return layer

    def _render_layer(self, view: View, dpr: float, paths: dict[str, FloatArray]) -> QPixmap:
        size = QSize(math.ceil(view.width * dpr), math.ceil(view.height * dpr))
        layer = self._layer
        if layer is None or layer.size() != size or layer.devicePixelRatio() != dpr:
            layer = QPixmap(size)
            layer.setDevicePixelRatio(dpr)
            self._layer = layer
        layer.fill(QColor(self.settings.background))
        painter = QPainter(layer)
        try:
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
            if self.settings.grid:
                self._draw_grid(painter, view)
            self._draw_paths(painter, view, paths, highlight=False)
        finally:
            painter.end()
        self.layer_renders += 1
        self.layer_paths = tuple(paths)
        return layer

    def grid_spec(self) -> tuple[float, int, int, int, int]:
        """The ground grid as (step, i0, i1, k0, k1): lines x = i·step (i0 ≤ i ≤ i1) and
        z = k·step. Whole steps around the bounds, so a drag that moves the bounds a little
        keeps the same grid (and the cached layer)."""
        low, high = self.bounds()
        extent = float(max(high[0] - low[0], high[2] - low[2], MIN_GRID_EXTENT))
        centre = 0.5 * (low + high)
        low = np.minimum(low, centre - 0.5 * extent)
        high = np.maximum(high, centre + 0.5 * extent)
        step = nice_step(extent, 12.0)
        i0, i1 = math.floor(low[0] / step) - 1, math.ceil(high[0] / step) + 1
        k0, k1 = math.floor(low[2] / step) - 1, math.ceil(high[2] / step) + 1
        return step, i0, i1, k0, k1

    def _grid_segments(self) -> tuple[FloatArray, FloatArray, FloatArray, float]:
        """World segments (a, b) of the ground grid, their kind (0 minor, 1 major, 2 the z axis,
        3 the x axis) and the grid's extent; lines are cut into pieces so they can fade."""
        step, i0, i1, k0, k1 = self.grid_spec()
        extent = float(max(i1 - i0, k1 - k0) - 2) * step  # the bounds, rounded out to steps
        pieces = 12
        t = np.linspace(0.0, 1.0, pieces + 1)
        a_list, b_list, kind = [], [], []
        for index, lo, hi, axis in (
            (np.arange(i0, i1 + 1), k0 * step, k1 * step, 0),
            (np.arange(k0, k1 + 1), i0 * step, i1 * step, 2),
        ):
            pts = np.zeros((index.shape[0], pieces + 1, 3))
            pts[:, :, axis] = (index * step)[:, None]
            pts[:, :, 2 - axis] = (lo + (hi - lo) * t)[None, :]
            a_list.append(pts[:, :-1].reshape(-1, 3))
            b_list.append(pts[:, 1:].reshape(-1, 3))
            # Constant x = 0 is the z axis (blue), constant z = 0 the x axis (red).
            code = np.where(index == 0, 2 if axis == 0 else 3, np.where(index % 5 == 0, 1, 0))
            kind.append(np.repeat(code, pieces))
        return np.concatenate(a_list), np.concatenate(b_list), np.concatenate(kind), extent

    def _draw_grid(self, painter: QPainter, view: View) -> None:
        a, b, kinds, extent = self._grid_segments()
        step, i0, i1, k0, k1 = self.grid_spec()
        centre = np.array([0.5 * (i0 + i1) * step, 0.0, 0.5 * (k0 + k1) * step])
        # Fade with distance from the eye: the far grid would crowd towards the horizon.
        distance = np.linalg.norm(0.5 * (a + b) - view.eye, axis=1)
        reach = max(float(np.linalg.norm(view.eye - centre)), extent) * 1.6
        levels = np.minimum((np.clip(1.0 - distance / reach, 0.0, 1.0) * 4).astype(np.intp), 3)
        pa, pb, kept = view.clip_segments_kept(a, b)
        kinds, levels = kinds[kept], levels[kept]
        colours = {0: theme.GRID, 1: "#4a4e57", 2: theme.Z_COLOR, 3: theme.X_COLOR}
        strength = {0: 0.55, 1: 0.8, 2: 0.45, 3: 0.45}
        for code, colour in colours.items():
            for level in range(1, 4):
                mask = (kinds == code) & (levels == level)
                if mask.any():
                    painter.setPen(_pen(colour, strength[code] * (0.25 + 0.25 * level)))
                    draw_segments(painter, pa[mask], pb[mask])

    def _draw_paths(
        self, painter: QPainter, view: View, paths: dict[str, FloatArray], highlight: bool = True
    ) -> None:
        """Every path as one batch of clipped segments (with ``highlight``, the selected one in
        the accent colour, a little wider: drawn over the layer's plain line it hides it)."""
        selected = self.source.selected_object if highlight else None
        plain: list[tuple[FloatArray, FloatArray]] = []
        key = _view_key(view)
        clipped = self._clipped
        if len(clipped) > 4 * len(paths) + 64:  # names gone from the scene
            clipped.clear()
        for name, points in paths.items():
            kept = clipped.get(name)
            if kept is not None and kept[1] is points and kept[0] == key:
                pa, pb = kept[2]
            else:
                pa, pb = view.clip_polyline(points)
                clipped[name] = (key, points, (pa, pb))
            if pa.shape[0] == 0:
                continue
            if name == selected:
                painter.setPen(_selected_path_pen())
                draw_segments(painter, pa, pb)
            else:
                plain.append((pa, pb))
        if plain:
            painter.setPen(_pen(_PATH_COLOR, 1.0))
            starts, ends = zip(*plain, strict=True)
            draw_segments(painter, np.concatenate(starts), np.concatenate(ends))

    def _draw_ticks(
        self,
        painter: QPainter,
        view: View,
        nodes: dict[str, Any],
        poses: dict[str, tuple[FloatArray, Quaternion]],
        scales: dict[str, float],
    ) -> None:
        """A short mark across each path at every whole frame: the spacing of the motion."""
        selected = self.source.selected_object
        worlds: list[FloatArray] = []
        owners: list[bool] = []
        for name, obj in nodes.items():
            local = self._local_tick_points(obj)
            if local is not None:
                worlds.append(self._carried(obj, local, poses, scales).reshape(-1, 3))
                owners.append(name == selected)
        if not worlds:
            return
        counts = [w.shape[0] // 3 for w in worlds]
        xy, _ = view.project(np.concatenate(worlds))
        xy = xy.reshape(-1, 3, 2)
        along = xy[:, 2] - xy[:, 1]
        length = np.hypot(along[:, 0], along[:, 1])
        keep = np.isfinite(xy).all(axis=(1, 2)) & (length > 1e-9)
        chosen = np.repeat(np.array(owners), counts)
        with np.errstate(divide="ignore", invalid="ignore"):
            # Shorter where the ticks crowd (a slow stretch reads as a darker line, not a rope).
            half = np.clip(0.8 * length, 0.75, TICK_PIXELS)
            across = np.stack([-along[:, 1], along[:, 0]], axis=1) * (half / length)[:, None]
        centre = xy[:, 0]
        for highlighted, colour in ((False, _TICK_COLOR), (True, theme.ACCENT)):
            mask = keep & (chosen == highlighted)
            if mask.any():
                painter.setPen(_pen(colour, 0.6))
                draw_segments(painter, centre[mask] - across[mask], centre[mask] + across[mask])

    def _timing_ticks_local(
        self, obj: Any, step: int
    ) -> tuple[FloatArray, FloatArray, Any, FloatArray, Any] | None:
        """(frames (F,), points (F, 3, 3): on the path at each frame and a little before and
        after it along the path, in the parent's space, speed bins (F,), half lengths in pixels
        (F,), the frames' order by bin (F,)) of a timed path's ticks ``step`` frames apart
        (``_timing_tick_step``), kept until the object, its timing or the step changes; None
        without a timed path."""
        kept = self._timing_local.get(obj.name)
        if kept is not None and kept[0] == step:
            return kept[1]
        out = None
        motion = getattr(obj, "position", None)
        start, stop, every = _ticked_range(self.source.scene.frame_range)
        if motion is not None and stop >= start:
            frames = np.arange(start, stop + 1, every, dtype=np.float64)
            thinned = step != every  # the multiples of the step, every 10th tick long
            if thinned and every > 1:
                first_tick = math.ceil(start / step) * step
                frames = np.arange(first_tick, stop + 1, step, dtype=np.float64)
            # On the path at each frame (as the path view's ticks: computed once), then either side.
            u = np.asarray(motion.u_at(frames), dtype=np.float64)
            placed = motion.position(frames)
            if thinned and every == 1:  # picked from the frames the path view asks too
                pick = np.flatnonzero(frames % step == 0)
                frames, u, placed = frames[pick], u[pick], placed[pick]
            long_every = 10 * step if thinned else 10
            u0, u1 = (float(v) for v in motion.path.domain)
            du = _TIMING_DU * (u1 - u0)
            sides = np.stack([np.maximum(u - du, u0), np.minimum(u + du, u1)], axis=1)
            points = np.empty((frames.size, 3, 3))
            points[:, 0] = _padded3(placed)
            points[:, 1:] = _padded3(motion.path.evaluate(sides.reshape(-1))).reshape(-1, 2, 3)
            offset = obj.parent_offset
            if not offset.is_identity:
                points = offset.apply(points.reshape(-1, 3)).reshape(-1, 3, 3)
            speed = np.abs(self._speed(motion, frames))
            top = float(speed.max(initial=0.0))
            scaled = speed / top if top > 0.0 else np.zeros_like(speed)
            bins = np.clip((scaled * SPEED_BINS).astype(np.intp), 0, SPEED_BINS - 1)
            long = np.round(frames) % long_every == 0
            half = np.where(long, 2.0, 1.0) * TIMING_TICK_PIXELS
            out = (frames, points, bins, half, np.argsort(bins, kind="stable"))
        self._timing_local[obj.name] = (step, out)
        return out

    def _timing_tick_step(
        self,
        obj: Any,
        view: View,
        key: tuple,
        poses: dict[str, tuple[FloatArray, Quaternion]],
        scales: dict[str, float],
    ) -> int:
        """Frames between the timing ticks drawn through view: the frame range's own step
        (``MAX_TICKS``), or the first of 2, 5, 10, 20… frames past it at which the ticks stand
        ``MIN_TIMING_TICK_GAP`` px apart on average along the path as seen; kept while the
        view (``key``: it holds the parent's pose) and the path stay."""
        start, stop, every = _ticked_range(self.source.scene.frame_range)
        local = self._local_path(obj)
        if local is None or stop < start:
            return every
        serial = self._path_serials[obj.name]
        kept = self._tick_step
        if kept is not None and kept[0] == key and kept[1] == serial:
            return kept[2]
        xy, _ = view.project(self._carried(obj, local, poses, scales))
        gaps = np.hypot(*np.diff(xy, axis=0).T)
        length = float(gaps[np.isfinite(gaps)].sum())
        needed = MIN_TIMING_TICK_GAP * (stop - start + 1) / length if length > 0.0 else 0.0
        step = every if needed <= every else round(nice_step(needed, 1.0))  # (past every)
        self._tick_step = (key, serial, step)
        return step

    def _speed(self, motion: Any, frames: FloatArray) -> FloatArray:
        """``motion.speed(frames)``: L · ds/dframe. An ease (immutable) keeps its ds/dframe at
        these frames for the next motion with it: a path edit keeps the timing, not L."""
        timing = motion.timing
        if not isinstance(timing, EaseTiming):
            return np.asarray(motion.speed(frames), dtype=np.float64)
        kept = self._ease_rate
        if kept is None or kept[0] is not timing or not np.array_equal(kept[1], frames):
            rate = np.asarray(timing.evaluate(frames, 1), dtype=np.float64).reshape(frames.shape)
            self._ease_rate = kept = (timing, frames, rate)
        return kept[2] * motion.length  # as PathMotion.speed computes it

    def timing_ticks(self, view: View, frame: float) -> TimingTicks | None:
        """The selected object's timed-path ticks through view at frame (its parent's pose
        carries them), or None (no selection, no timed path, no whole frame in the range)."""
        name = self.source.selected_object
        obj = self.source.scene.objects.get(name) if name is not None else None
        if obj is None or getattr(obj, "position", None) is None:
            return None
        poses = self.source.poses(frame)
        scales = self.world_scales(frame, self.nodes())
        carrier = None  # what places the ticks besides the view: the parent's pose
        if obj.parent is not None:
            p, q = poses[obj.parent]
            carrier = (np.asarray(p).tobytes(), q.as_array().tobytes(), scales[obj.parent])
        key = (_view_key(view), obj.name, carrier)
        local = self._timing_ticks_local(obj, self._timing_tick_step(obj, view, key, poses, scales))
        if local is None:
            return None
        frames, points, bins, half, by_bin = local
        cached = self._timing_drawn
        if cached is not None and cached[0] == key and cached[1] is local:
            return cached[2]  # playback with a still view: nothing to place again
        world = self._carried(obj, points, poses, scales)
        xy, _ = view.project(world.reshape(-1, 3))
        xy = xy.reshape(-1, 3, 2)
        along = xy[:, 2] - xy[:, 1]
        length = np.hypot(along[:, 0], along[:, 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            across = np.stack([-along[:, 1], along[:, 0]], axis=1) * (half / length)[:, None]
        across[~(length > 1e-9)] = np.nan  # seen end-on: no direction across
        centres = xy[:, 0]
        ends = np.empty((2 * frames.size, 2))
        ends[0::2], ends[1::2] = centres - across, centres + across
        rows = ends.reshape(-1, 4)
        finite = np.all(np.isfinite(rows), axis=1)
        kept = by_bin[finite[by_bin]]  # by colour, in frame order within one
        counts = np.bincount(bins[kept], minlength=SPEED_BINS)
        stops = np.cumsum(counts)
        batches = tuple(
            (int(index), int(stops[index] - counts[index]), int(stops[index]))
            for index in np.flatnonzero(counts)
        )
        ticks = TimingTicks(obj.name, frames, centres, ends, bins, rows[kept], batches)
        self._timing_drawn = (key, local, ticks)
        return ticks

    def path_samples(self, view: View, name: str, frame: float) -> tuple[FloatArray, FloatArray]:
        """(u (N,), pixels (N, 2)) of object name's timed path through view at frame: what a
        tick drag projects the pointer onto (NaN behind the eye)."""
        obj = self.source.scene.objects[name]
        motion = obj.position
        if motion is None:
            raise ValueError(f"object {name!r}: has no motion path")
        u, points = curve_samples(motion.path)
        offset = obj.parent_offset
        if not offset.is_identity:
            points = offset.apply(points)
        poses = self.source.poses(frame)
        world = self._carried(obj, points, poses, self.world_scales(frame, self.nodes()))
        xy, _ = view.project(world)
        return u, xy

    def draw_timing_ticks(
        self, painter: QPainter, ticks: TimingTicks, marked: float | None = None
    ) -> None:
        """Draw the ticks, a batch of 1-px segments per speed colour, and a ring on the tick of
        frame ``marked`` (the one a drag retimes)."""
        pens = _speed_pens()
        for index, first, end in ticks.batches:
            painter.setPen(pens[index])
            draw_lines(painter, ticks.lines[first:end])
        if marked is None:
            return
        at = np.flatnonzero(np.abs(ticks.frames - marked) < 1e-9)
        if at.size and np.isfinite(ticks.centres[at[0]]).all():
            painter.setPen(_pen(theme.SELECTION))
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawEllipse(QPointF(*ticks.centres[at[0]]), 5.0, 5.0)

    def _draw_camera(
        self,
        painter: QPainter,
        view: View,
        position: FloatArray,
        q: Quaternion,
        scale: float,
        camera: Any,
        frame: float,
    ) -> None:
        fov = camera.fov_at(frame)
        key = (_view_key(view), np.asarray(position).tobytes(), tuple(q), scale, camera.size, fov)
        drawn = self._camera_drawn
        if drawn is None or drawn[0] != key:  # else a still camera in a still view: as before
            aspect = max(view.width, 1) / max(view.height, 1)
            scale *= camera.size
            depth = FRUSTUM_DEPTH * scale * self._boost(view, position, FRUSTUM_DEPTH * scale)
            hh = depth * math.tan(math.radians(fov) / 2.0)
            hw = hh * aspect
            local = np.array(
                [
                    [0.0, 0.0, 0.0],
                    [-hw, -hh, -depth],
                    [hw, -hh, -depth],
                    [hw, hh, -depth],
                    [-hw, hh, -depth],
                    [-0.5 * hw, 1.15 * hh, -depth],
                    [0.5 * hw, 1.15 * hh, -depth],
                    [0.0, 1.6 * hh, -depth],
                ]
            )
            world = position + rotate_vectors(q.as_array(), local)
            edges = [(0, 1), (0, 2), (0, 3), (0, 4), (1, 2), (2, 3), (3, 4), (4, 1)]
            edges += [(5, 6), (6, 7), (7, 5)]  # the "up" triangle above the frame
            idx = np.array(edges)
            pa, pb = view.clip_segments(world[idx[:, 0]], world[idx[:, 1]])
            ((x, y),) = view.project(np.asarray(position)[None])[0].tolist()
            self._camera_drawn = drawn = (key, pa, pb, x, y)
        _, pa, pb, x, y = drawn
        selected = self.source.selected_object == camera.name
        painter.setPen(_pen(theme.SELECTION if selected else camera.colour, 0.9))
        if pa.shape[0]:
            draw_segments(painter, pa, pb)
        self._draw_labels(painter, [(camera.name, x, y)], camera.name if selected else None)

    def _boost(self, view: View, position: FloatArray, size: float) -> float:
        """How much to enlarge a mark of world size ``size`` at ``position`` so that it spans at
        least MIN_MODEL_PIXELS (1 when it is already that big: then it is drawn true to scale)."""
        point = np.asarray(position, dtype=np.float64).reshape(1, 3)
        return float(self._boosts(view, point, np.array([size]))[0])

    @staticmethod
    def _boosts(view: View, positions: FloatArray, sizes: FloatArray) -> FloatArray:
        """``_boost`` of marks at positions (N, 3) of world sizes (N,)."""
        depth = view.to_camera(positions)[:, 2]
        near = (depth >= view.near) & (sizes > 0.0)
        pixels = view.focal * sizes / np.where(near, depth, 1.0)
        with np.errstate(divide="ignore"):
            return np.where(near, np.maximum(1.0, MIN_MODEL_PIXELS / pixels), 1.0)

    def _draw_models(
        self,
        painter: QPainter,
        view: View,
        poses: dict[str, tuple[FloatArray, Quaternion]],
        scales: dict[str, float],
    ) -> None:
        """Every object's model (``MODEL_MESHES``: depth-sorted triangles in its colour, × its
        size), local axes and label, in one batch."""
        if not poses:
            return
        selected = self.source.selected_object
        names = list(poses)
        n = len(names)
        batch = self._model_batch(names, selected)
        owner, triangles, shading, vertex_owner = (
            batch.owner,
            batch.triangles,
            batch.shading,
            batch.vertex_owner,
        )
        origins = np.array([poses[k][0] for k in names], dtype=np.float64).reshape(n, 3)
        rows = np.array([tuple(poses[k][1]) for k in names], dtype=np.float64).reshape(n, 4)
        world_scales = np.array([scales[k] for k in names]) * batch.own
        sizes = world_scales * self._boosts(view, origins, MODEL_LENGTH * world_scales)
        # One rotation for the model vertices and the 3 axis directions of every object.
        local = np.concatenate([sizes[vertex_owner, None] * triangles, batch.axes_local])
        turned = rotate_vectors(rows[batch.row_of], local)
        split = triangles.shape[0]
        world = (origins[vertex_owner] + turned[:split]).reshape(-1, 3, 3)
        directions = turned[split:].reshape(n, 3, 3)
        xy, depth = view.project(world.reshape(-1, 3))
        xy = xy.reshape(-1, 3, 2)
        depth = depth.reshape(-1, 3)
        # Wings: the top (local up) side is lighter than the underside; the fin is in between.
        first = world[:, 0, :]
        to_eye = view.eye - first
        facing = np.einsum("tj,tj->t", directions[owner, 1], to_eye) > 0.0
        light = np.where(facing, 1.0, 0.55)
        light[shading == 1] = 0.8
        closed = batch.closed
        front = np.ones(light.shape, dtype=bool)
        if closed.any():
            normal = np.cross(world[:, 1] - world[:, 0], world[:, 2] - world[:, 0])
            lit = np.einsum("tj,j->t", normal, _LIGHT) / np.maximum(
                np.linalg.norm(normal, axis=1), 1e-300
            )
            shade = np.round((0.45 + 0.55 * np.clip(lit, 0.0, 1.0)) * _SHADES) / _SHADES
            light = np.where(closed, shade, light)
            front = ~closed | (np.einsum("tj,tj->t", normal, to_eye) > 0.0)
        inside = np.all(depth >= view.near, axis=1) & np.all(depth <= view.far, axis=1)
        visible = np.flatnonzero(inside & front)
        order = visible[np.argsort(-depth[visible].mean(axis=1), kind="stable")]
        # Each triangle's style (its object's base colour, its light, closed or not), the few
        # distinct ones made into a brush and pen once; then one draw per triangle, in depth order.
        base_names, base_of = batch.base_names, batch.base_of
        # A drawn triangle's style as one number: 2·(2·base + closed) + light, light in (0, 1].
        kind = base_of[order] * 2 + closed[order]
        _, first, style = np.unique(
            kind * 2.0 + light[order], return_index=True, return_inverse=True
        )
        styles = []
        for t in order[first].tolist():
            base, face, shade = base_names[base_of[t]], closed[t], float(light[t])
            # A closed model's faces are outlined in their own shade: a solid, not a wireframe.
            outline = _face_outline(base, shade) if face else _model_outline(base)
            styles.append((_model_brush(base, shade), outline))
        polygon = fn.create_qpolygonf(3)
        corners = fn.ndarray_from_qpolygonf(polygon)
        last = -1
        drawn = xy[order]
        for t, k in enumerate(style.reshape(-1).tolist()):
            if k != last:
                last = k
                painter.setBrush(styles[k][0])
                painter.setPen(styles[k][1])
            corners[:] = drawn[t]
            painter.drawPolygon(polygon)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        axes = batch.axes
        if axes.any():
            tips = origins[:, None, :] + (AXIS_LENGTH * sizes)[:, None, None] * directions
            starts = np.repeat(origins[:, None, :], 3, axis=1)
            tips, starts = tips[axes], starts[axes]
            pa, pb, kept = view.clip_segments_kept(starts.reshape(-1, 3), tips.reshape(-1, 3))
            axis_of = np.tile(np.arange(3), int(axes.sum()))[kept]
            for axis, colour in enumerate(_AXES_COLORS):
                mask = axis_of == axis
                if mask.any():
                    painter.setPen(_pen(colour))
                    draw_segments(painter, pa[mask], pb[mask])
        placed = zip(names, view.project(origins)[0].tolist(), strict=True)
        labels = [(name, x, y) for name, (x, y) in placed]
        labels.sort(key=lambda label: label[0] != selected)  # the selected one's always shows
        self._draw_labels(painter, labels, selected)

    def _model_batch(self, names: list[str], selected: str | None) -> _ModelBatch:
        """What drawing the models of these objects takes besides their poses (meshes, owners,
        base colours, axes), kept until one of their looks, the selection or the axes setting
        changes (the looks are compared again only after an ``invalidate``: every edit of an
        object calls it): a played frame only places and sorts the triangles."""
        objects = self.source.scene.objects
        seen = (self._paths_version, tuple(names), selected, self.settings.axes)
        cached = self._models_batch
        if cached is not None and cached[2] == seen:
            return cached[1]  # nothing invalidated since: the same looks
        looks = tuple(
            (k, o.model, o.colour, o.size) if (o := objects.get(k)) is not None else (k,)
            for k in names
        )
        key = (looks, selected, self.settings.axes)
        if cached is not None and cached[0] == key:
            self._models_batch = (key, cached[1], seen)
            return cached[1]
        n = len(names)
        models = [objects[k].model if k in objects else "none" for k in names]
        meshes = [MODEL_MESHES.get(model, MODEL_MESHES["none"]) for model in models]
        own = np.array([objects[k].size if k in objects else 1.0 for k in names])
        counts = np.array([mesh.shape[0] for mesh, _ in meshes], dtype=np.intp)
        owner = np.repeat(np.arange(n), counts)  # the object of each triangle
        triangles = np.concatenate([mesh for mesh, _ in meshes]).reshape(-1, 3)
        shading = np.concatenate([kinds for _, kinds in meshes]).astype(np.intp)
        vertex_owner = np.repeat(owner, 3)
        colours = [objects[k].colour if k in objects else _MODEL_FILL for k in names]
        bases = [
            theme.SELECTION if k == selected else c for k, c in zip(names, colours, strict=True)
        ]
        base_names = list(dict.fromkeys(bases))
        axes = np.array([self.settings.axes or m == "axes" for m in models]) & ~np.isin(
            models, ("none", "shape")
        )
        batch = _ModelBatch(
            own=own,
            owner=owner,
            triangles=triangles,
            shading=shading,
            closed=shading == 2,
            vertex_owner=vertex_owner,
            row_of=np.concatenate([vertex_owner, np.repeat(np.arange(n), 3)]),
            axes_local=np.tile(_AXES_LOCAL, (n, 1)),
            base_names=base_names,
            base_of=np.array([base_names.index(b) for b in bases], dtype=np.intp)[owner],
            axes=axes,
        )
        self._models_batch = (key, batch, seen)
        return batch

    def _draw_shapes(
        self,
        painter: QPainter,
        view: View,
        poses: dict[str, tuple[FloatArray, Quaternion]],
        scales: dict[str, float],
        frame: float,
    ) -> None:
        """Each shown object's key-shape in-between at frame (``Scene.shapes``), in its own
        space (× its size and world scale, turned and placed by its pose), in its colour."""
        self.drawn_shapes = {}
        objects = self.source.scene.objects
        shaped = [n for n in poses if n in objects and objects[n].shape is not None]
        if not shaped:
            return
        outlines = self.source.scene.shapes(frame)
        selected = self.source.selected_object
        for name in shaped:
            obj = objects[name]
            world = self._placed_outline(obj, poses[name], scales[name], outlines[name])
            xy, depth = view.project(world)
            if not np.all(depth >= view.near):
                continue  # behind the eye in part: not drawn (as a model's triangle would not)
            self.drawn_shapes[name] = xy
            ring = [QPointF(x, y) for x, y in xy.tolist()]
            if outlines_closed(obj) and ring:
                ring.append(ring[0])
            painter.setPen(_pen(theme.SELECTION if name == selected else obj.colour))
            painter.drawPolyline(ring)

    def _draw_labels(
        self, painter: QPainter, labels: Iterable[tuple[str, float, float]], selected: str | None
    ) -> None:
        """Each object's name beside its projected origin (x, y) (NaN: not drawn), in order,
        nudged down past labels already drawn (left out if ``LABEL_NUDGES`` lines do not clear
        them); the painter's font is ``_small_font`` (see ``_label_style``). The origins are
        kept in ``screen_origins`` (for clicks) even when labels are off. A crowd has a hundred
        labels a paint: the loop keeps what it looks up in locals."""
        width, height = self._size
        origins = self.screen_origins
        show = self.settings.labels
        font_key, metrics = self._label_style
        line = float(metrics.height())
        rise = 7.0 + metrics.ascent()
        widths = self._text_widths
        cells = self._label_cells
        drawn = self.drawn_labels
        shadow = QColor(self.settings.background)
        floor = math.floor
        for name, x, y in labels:
            if not (math.isfinite(x) and math.isfinite(y)):
                continue
            if not (-50 < x < width + 50 and -50 < y < height + 50):
                continue
            origins[name] = (x, y)
            if not show:
                continue
            advance = widths.get((font_key, name))
            if advance is None:
                if len(widths) > 256:
                    widths.clear()
                advance = widths[font_key, name] = metrics.horizontalAdvance(name)
            left, top = x + 9.0, y - rise
            if left + advance > width - 2:  # keep it inside: put it left of the object
                left = x - 9.0 - advance
            top = max(top, 2.0)
            right = left + advance
            near_left, near_right = left - _LABEL_GAP, right + _LABEL_GAP  # never run together
            columns = range(floor(near_left / _LABEL_CELL), floor(near_right / _LABEL_CELL) + 1)
            met = None
            for _ in range(LABEL_NUDGES):
                bottom = top + line
                # The label met last still meets this place if it reaches below it (it is
                # across it already): then no other need be looked for.
                if met is None or not (met[1] < bottom and top < met[3]):
                    met = _meets(cells, columns, near_left, top, near_right, bottom)
                    if met is None:
                        break
                top += line
            else:
                continue  # crowded out: a pile of names is unreadable anyway
            box = (left, top, right, top + line)
            rows = range(floor(top / _LABEL_CELL), floor(box[3] / _LABEL_CELL) + 1)
            for i in range(floor(left / _LABEL_CELL), floor(right / _LABEL_CELL) + 1):
                for j in rows:
                    cells.setdefault((i, j), []).append(box)
            drawn[name] = box
            text = self._static_text(name)
            painter.setPen(shadow)  # a shadow keeps it legible
            painter.drawStaticText(QPointF(left + 1.0, top + 1.0), text)
            painter.setPen(_LABEL_SELECTED if name == selected else _LABEL_COLOR)
            painter.drawStaticText(QPointF(left, top), text)

    def _static_text(self, text: str) -> QStaticText:
        """A laid-out text kept for the next paints (labels and titles repeat every paint)."""
        static = self._static_texts.get(text)
        if static is None:
            if len(self._static_texts) > 256:  # a title per camera fov: keep the cache small
                self._static_texts.clear()
            static = self._static_texts[text] = QStaticText(text)
        return static

    def _small_font(self) -> QFont:
        """The names' and axis letters' font: ``font`` a point smaller (made again only when
        ``font`` changed)."""
        kept = self._small
        if kept is None or kept[0] != self.font:
            font = QFont(self.font)
            font.setPointSizeF(max(7.0, font.pointSizeF() - 1.0))
            self._small = kept = (QFont(self.font), font)
        return kept[1]

    def _draw_hud(self, painter: QPainter, frame: float, camera: Any) -> None:
        """The caption (the camera looked through, or "Perspective") and the frame number."""
        painter.setFont(self.font)
        metrics = painter.fontMetrics()
        if camera is not None:
            title = f"Camera “{camera.name}” · {camera.fov_at(frame):g}° fov"
        else:
            title = "Perspective"
        painter.setPen(QColor(theme.TEXT))
        painter.drawStaticText(QPointF(10, 8), self._static_text(title))  # baseline: 8 + ascent
        painter.setPen(QColor(theme.TEXT_DIM))
        height = self._size[1]
        painter.drawText(QPointF(10, height - 8 - metrics.descent()), f"Frame {frame:g}")

    def _draw_axes_gizmo(self, painter: QPainter, view: View) -> None:
        """World x/y/z as seen from the view, in the bottom-right corner."""
        width, height = self._size
        cx, cy, r = width - 34.0, height - 34.0, 20.0
        painter.setFont(self._small_font())
        rights, ups = view.right.tolist(), view.up.tolist()
        for axis, (colour, label) in enumerate(zip(_AXES_COLORS, "xyz", strict=True)):
            ex, ey = rights[axis], -ups[axis]  # the world axis' components on screen
            painter.setPen(_pen(colour))
            painter.drawLine(QPointF(cx, cy), QPointF(cx + r * ex, cy + r * ey))
            box = QRectF(cx + 1.35 * r * ex - 6, cy + 1.35 * r * ey - 8, 12, 16)
            painter.drawText(box, Qt.AlignmentFlag.AlignCenter, label)
