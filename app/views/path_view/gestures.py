"""The path view's gestures as rules over model coordinates, Qt-free (napari's drag logic).

A drag of a control point moves it within the projection's plane (the depth stays); a drag of a
Hermite handle (p ∓ t/3) sets that point's tangent so the handle follows the pointer; both are an
``app.views.drag.Drag`` over the Document's live edit (one undo step, Esc cancels, Shift locks the
axis moved along most, a position the path refuses keeps the last one: ``EditSteps``). An
Alt+click adds a point where it was clicked, at the depth of the path there: inside the path in
the segment it is nearest (a single Bézier: after the nearest control-polygon edge), beyond an end
as a new end. Delete removes the selected point; on a bezier-chain a selected handle's anchor,
since a handle only comes and goes with its anchor.

A drag of the tick of frame f along the path retimes the motion so the object is where the
pointer is (its nearest path point) at f (``app.views.tick_drag``, which the viewport's tick
drag shares: an ease re-solved keeping its kind when it can, a distance-time track's key at f
moved or added), re-solved from the timing at the press at every move: one live edit, the
other ticks following.

Drawing a path: each click puts a point where it was clicked in the projection's plane, at the
depth of the plane through the object (``drawn_point``); the points become a path of the chosen
kind (``PATH_KIND_LABELS``) in one undo step when the drawing ends.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from app.views.drag import Drag, EditFn, EditSteps, Modifiers
from app.views.path_view.geometry import nearest_edge, nearest_sample, padded, project
from app.views.tick_drag import retime_text, tick_drag
from core.curve import FloatArray
from core.paths import ControlPoints, insertion_index, move_point, set_tangent

__all__ = [
    "PATH_KIND_LABELS",
    "POINT_TEXT",
    "TANGENT_TEXT",
    "deleted_point",
    "depth_axis",
    "drawn_point",
    "handle_drag",
    "handle_of",
    "insertion",
    "moved_in_plane",
    "point_drag",
    "require_editable",
    "retime_text",
    "tick_drag",
]

PATH_KIND_LABELS = {
    "linear": "Linear",
    "natural": "Natural cubic",
    "hermite": "Hermite",
    "catmull-rom": "Catmull-Rom",
    "bezier-chain": "Bézier chain",
    "bezier": "Bézier curve",
}
"""The kinds a path is drawn as or converted to (``core.paths``) → how the view names them."""
POINT_TEXT = "Move path point"
TANGENT_TEXT = "Move tangent"
Report = Callable[[str], None]


def require_editable(geometry: ControlPoints) -> None:
    """Raise ValueError (the animator's reason) unless the path's points can be edited."""
    if not geometry.editable:
        raise ValueError(f"a {geometry.kind} path has no editable points")


def moved_in_plane(
    origin: ArrayLike, projection: tuple[int, int], dx: float, dy: float
) -> FloatArray:
    """A model point (2 or 3 numbers) moved by (dx, dy) within the projection's plane."""
    start = np.asarray(origin, dtype=np.float64).reshape(-1)
    moved = padded(start)[0].copy()
    horizontal, vertical = projection
    moved[horizontal] += dx
    moved[vertical] += dy
    return moved[: start.size]


def point_drag(
    edit: Any,
    geometry: ControlPoints,
    index: int,
    projection: tuple[int, int],
    press: tuple[float, float],
    report: Report | None = None,
) -> Drag:
    """The drag of control point ``index`` (a bezier-chain anchor carries its handles) pressed at
    ``press`` (plot coordinates): the point follows the pointer's total offset in the plane."""
    require_editable(geometry)
    origin = np.array(geometry.points[index], dtype=np.float64)

    def make(dx: float, dy: float, _modifiers: Modifiers) -> EditFn:
        point = moved_in_plane(origin, projection, dx, dy)
        return lambda target: target.set_path(*move_point(target.position.path, index, point))

    return Drag(edit, press, EditSteps(make, report))


def handle_of(index: int, count: int) -> tuple[int, float]:
    """(point, side) of handle ``index`` of a Hermite path's 2·count handles: the first count
    are the incoming ones (side −1, at p − t/3), then the outgoing ones (+1, at p + t/3)."""
    if not 0 <= index < 2 * count:
        raise ValueError(f"index: expected a handle 0 … {2 * count - 1}, got {index}")
    return index % count, (-1.0 if index < count else 1.0)


def handle_drag(
    edit: Any,
    geometry: ControlPoints,
    index: int,
    projection: tuple[int, int],
    press: tuple[float, float],
    report: Report | None = None,
) -> Drag:
    """The drag of Hermite handle ``index`` (``handle_of``): the tangent becomes 3 · side ·
    (handle − point), so the handle stays under the pointer and the opposite one mirrors it."""
    require_editable(geometry)
    if geometry.tangents is None:
        raise ValueError(f"a {geometry.kind} path has no tangent handles")
    point, side = handle_of(index, geometry.points.shape[0])
    base = np.array(geometry.points[point], dtype=np.float64)
    handle = base + side * np.asarray(geometry.tangents[point], dtype=np.float64) / 3.0

    def make(dx: float, dy: float, _modifiers: Modifiers) -> EditFn:
        tangent = side * 3.0 * (moved_in_plane(handle, projection, dx, dy) - base)
        return lambda target: target.set_path(*set_tangent(target.position.path, point, tangent))

    return Drag(edit, press, EditSteps(make, report))


def insertion(
    path: Any,
    geometry: ControlPoints,
    samples_u: FloatArray,
    samples_xy: FloatArray,
    projection: tuple[int, int],
    at: ArrayLike,
) -> tuple[int, FloatArray]:
    """(index, point) of the point an Alt+click at ``at`` (plot coordinates) adds (module doc).

    ``samples_u``/``samples_xy``: the drawn samples of the path (parameters and projected
    points). The new point lies at ``at`` in the plane, at the depth of the sample nearest the
    click (beyond an end: of that end's control point).
    """
    require_editable(geometry)
    click = np.asarray(at, dtype=np.float64).reshape(2)
    xy = samples_xy
    nearest, _ = nearest_sample(xy, click)
    at_end = 0
    if nearest == 0 and np.dot(click - xy[0], xy[0] - xy[1]) > 0.0:
        at_end = -1
    elif nearest == len(xy) - 1 and np.dot(click - xy[-1], xy[-1] - xy[-2]) > 0.0:
        at_end = 1
    u = float(samples_u[nearest])
    if geometry.kind == "bezier" and at_end == 0:
        index = nearest_edge(project(geometry.points, projection), click) + 1
    else:
        index = insertion_index(path, u, at_end)
    if at_end:
        point = padded(geometry.points[[0 if at_end < 0 else -1]])[0]
    else:
        point = padded(np.asarray(path.evaluate(u)).reshape(1, -1))[0]
    point[projection[0]], point[projection[1]] = click
    return index, point[: geometry.points.shape[1]]


def deleted_point(geometry: ControlPoints, selected: int) -> int:
    """The control point Delete removes when ``selected`` is: itself, or on a bezier-chain the
    anchor of a selected handle (its handles go with it)."""
    require_editable(geometry)
    count = geometry.points.shape[0]
    if not 0 <= selected < count:
        raise ValueError(f"selected: expected a point 0 … {count - 1}, got {selected}")
    if geometry.kind == "bezier-chain":
        return 3 * round(selected / 3)
    return selected


def depth_axis(projection: tuple[int, int]) -> int:
    """The model axis a projection does not show (top: y, front: z, side: x)."""
    return 3 - projection[0] - projection[1]


def drawn_point(at: ArrayLike, projection: tuple[int, int], depth: float) -> FloatArray:
    """The 3-D point a click at ``at`` (plot coordinates) draws: in the projection's plane at
    ``depth`` along the axis it does not show."""
    click = np.asarray(at, dtype=np.float64).reshape(2)
    point = np.zeros(3)
    point[depth_axis(projection)] = depth
    point[projection[0]], point[projection[1]] = click
    return point
