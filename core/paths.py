"""Spatial motion paths as an animator edits them: the kinds, their points, and pure edits.

A path of one of the editable kinds remembers how it was made, so it can be stored and edited by
its points rather than its coefficients: ``SplinePath`` (natural, catmull-rom, hermite,
bezier-chain, linear; one ``PiecewiseCubic`` each, ``P(u) = U·M·G``) and ``core.bezier.Bezier``
(one curve of any degree, kind "bezier"). A plain ``PiecewiseCubic`` (kind "cubic", raw
coefficients) can be timed, drawn and stored but has no points to edit.

Edits never change a path in place: ``move_point``, ``insert_point``, ``remove_point`` and
``set_tangent`` return the new path and a ``core.edits.PathEdit`` (where each old point and
joint went), which ``core.timing.PathMotion.on_path`` uses to carry a timing over to the new path.

``path_from_points`` makes a path of any kind from points an animator clicked, and
``convert_path`` turns a path into another kind keeping its points (the points on the curve:
through points, a bezier-chain's anchors, a single Bézier's control points).

Joints are where segments meet, u = 0, 1, …, segment_count: point j of a through-points kind,
anchor 3j of a bezier-chain, and the two ends of a single Bézier.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from core import validate
from core.bezier import Bezier
from core.cubic import PiecewiseCubic
from core.curve import Curve, FloatArray, as_points
from core.edits import PathEdit
from core.splines import bezier_chain, catmull_rom, hermite, linear, natural_cubic

__all__ = [
    "HANDLE",
    "PATH_KINDS",
    "POINT",
    "SPLINE_KINDS",
    "ControlPoints",
    "SplinePath",
    "control_points",
    "convert_path",
    "hermite_handles",
    "insert_point",
    "insertion_index",
    "joint_count",
    "make_path",
    "move_point",
    "path_from_points",
    "remove_point",
    "set_tangent",
]

SPLINE_KINDS = ("natural", "catmull-rom", "hermite", "bezier-chain", "linear")
"""The kinds of ``SplinePath``: a piecewise cubic made from points."""
PATH_KINDS = (*SPLINE_KINDS, "bezier", "cubic")
"""Every path kind a scene holds; "cubic" stores raw coefficients (a script's PiecewiseCubic)."""

POINT, HANDLE = 0, 1
"""Roles of a path's control points: on the curve, or a Bézier handle off it."""


class SplinePath(PiecewiseCubic):
    """A ``PiecewiseCubic`` that remembers how it was made: its kind, points, tangents, alpha.

    Why: a scene file stores what the animator edits (the points) rather than coefficients.
    Kinds: natural, catmull-rom (alpha), hermite (tangents), bezier-chain, linear.
    """

    __slots__ = ("_alpha", "_kind", "_points", "_tangents")

    def __init__(
        self,
        kind: str,
        points: ArrayLike,
        tangents: ArrayLike | None = None,
        alpha: float = 0.0,
    ) -> None:
        validate.choice(kind, SPLINE_KINDS, "kind")
        p = np.array(as_points(points), dtype=np.float64)
        t: FloatArray | None = None
        if kind == "hermite":
            if tangents is None:
                raise ValueError("tangents: a hermite path needs one tangent per point")
            t = np.array(as_points(tangents, "tangents"), dtype=np.float64)
            curve = hermite(p, t)
        elif tangents is not None:
            raise ValueError(f"tangents: only a hermite path has tangents, not a {kind} path")
        elif kind == "natural":
            curve = natural_cubic(p)
        elif kind == "catmull-rom":
            curve = catmull_rom(p, alpha)
        elif kind == "bezier-chain":
            curve = bezier_chain(p)
        else:
            curve = linear(p)
        if kind != "catmull-rom" and alpha != 0.0:
            raise ValueError(f"alpha: only a catmull-rom path has alpha, not a {kind} path")
        super().__init__(curve.coefficients)
        p.flags.writeable = False
        if t is not None:
            t.flags.writeable = False
        self._kind = kind
        self._points = p
        self._tangents = t
        self._alpha = float(alpha)

    @property
    def kind(self) -> str:
        """How the path was made (one of natural, catmull-rom, hermite, bezier-chain, linear)."""
        return self._kind

    @property
    def points(self) -> FloatArray:
        """The points (control points for a bezier-chain), read-only (k, dim)."""
        return self._points

    @property
    def tangents(self) -> FloatArray | None:
        """A hermite path's tangents (read-only (k, dim)), else None."""
        return self._tangents

    @property
    def alpha(self) -> float:
        """A catmull-rom path's knot exponent (0 uniform, 0.5 centripetal, 1 chordal)."""
        return self._alpha

    def __repr__(self) -> str:
        return f"SplinePath({self._kind!r}, points={self._points.shape[0]}, dim={self.dim})"


def make_path(
    kind: str, points: ArrayLike, tangents: ArrayLike | None = None, alpha: float = 0.0
) -> Curve:
    """A spatial path of an editable kind: a ``SplinePath``, or a ``Bezier`` for kind "bezier"."""
    if kind == "bezier":
        if tangents is not None or alpha != 0.0:
            raise ValueError("kind: a bezier path has control points only")
        return Bezier(points)
    return SplinePath(kind, points, tangents, alpha)


def kind_of(path: Any) -> str:
    """The kind of a path: its SplinePath kind, "bezier", "cubic" (other piecewise cubics) or
    "other" (a curve made by a script that has no stored form)."""
    if isinstance(path, SplinePath):
        return path.kind
    if isinstance(path, Bezier):
        return "bezier"
    if isinstance(path, PiecewiseCubic):
        return "cubic"
    return "other"


def joint_count(path: Any) -> int:
    """How many joints (segment ends) a path has: segment_count + 1 (a single Bézier: 2)."""
    count = getattr(path, "segment_count", 1)
    return (int(count) if isinstance(count, int) and count >= 1 else 1) + 1


# --- what the user grabs -------------------------------------------------------------------------


@dataclass(frozen=True)
class ControlPoints:
    """What the user can grab on a path: its points and, for a Hermite path, tangent handles."""

    kind: str
    points: FloatArray  # (k, dim): through points, or Bézier control points
    roles: tuple[int, ...]  # POINT or HANDLE per point
    tangents: FloatArray | None  # (k, dim) for a Hermite path
    polygon: bool  # draw the control polygon (Bézier kinds)
    editable: bool  # the points can be moved (kinds made from points)


def control_points(path: Any) -> ControlPoints:
    """The grabbable points of a path of any kind; a raw cubic shows its joints, read-only."""
    if isinstance(path, SplinePath):
        points = np.asarray(path.points)
        k = points.shape[0]
        if path.kind == "bezier-chain":
            roles = tuple(POINT if i % 3 == 0 else HANDLE for i in range(k))
            return ControlPoints(path.kind, points, roles, None, True, True)
        tangents = None if path.tangents is None else np.asarray(path.tangents)
        return ControlPoints(path.kind, points, (POINT,) * k, tangents, False, True)
    if isinstance(path, Bezier):
        points = np.asarray(path.control_points)
        k = points.shape[0]
        roles = tuple(POINT if i in (0, k - 1) else HANDLE for i in range(k))
        return ControlPoints("bezier", points, roles, None, True, True)
    if isinstance(path, PiecewiseCubic):
        points = path.points_at_joints()
        return ControlPoints("cubic", points, (POINT,) * points.shape[0], None, False, False)
    return ControlPoints("other", np.zeros((0, 3)), (), None, False, False)


def hermite_handles(points: FloatArray, tangents: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(incoming, outgoing) handles p ∓ t/3 of a Hermite path: its Bézier-equivalent handles."""
    return points - tangents / 3.0, points + tangents / 3.0


def insertion_index(path: Any, u: float, at_end: int) -> int:
    """Where a point added near path parameter u goes among the control points.

    ``at_end`` is −1 to extend before the first point, +1 after the last, 0 to split the segment
    holding u; a bezier-chain takes a new anchor between the segment's two (a multiple of 3). A
    single Bézier curve inserts by its control polygon instead (the caller chooses the edge).
    """
    geometry = control_points(path)
    k = geometry.points.shape[0]
    if at_end < 0:
        return 0
    if at_end > 0:
        return k
    segments = joint_count(path) - 1
    segment = int(np.clip(np.floor(u), 0, max(segments - 1, 0)))
    if geometry.kind == "bezier-chain":
        return 3 * (segment + 1)
    return min(segment + 1, k)


# --- pure edits -------------------------------------------------------------------------------


def _parts(path: Any) -> tuple[str, FloatArray, FloatArray | None, float]:
    """(kind, points copy, tangents copy or None, alpha) of an editable path, or raise."""
    if isinstance(path, SplinePath):
        tangents = None if path.tangents is None else np.array(path.tangents)
        return path.kind, np.array(path.points), tangents, path.alpha
    if isinstance(path, Bezier):
        return "bezier", np.array(path.control_points), None, 0.0
    raise ValueError(
        f"path: a {type(path).__name__} path has no editable points (only paths made by make_path)"
    )


def _joints_of(kind: str, count: int) -> int:
    """Joints of a path of kind with count control points."""
    if kind == "bezier":
        return 2
    if kind == "bezier-chain":
        return (count - 1) // 3 + 1
    return count


def move_point(path: Any, index: int, point: Any) -> tuple[Curve, PathEdit]:
    """The path with control point index at point, its kind kept.

    On a bezier-chain an anchor (index a multiple of 3) carries its two handles along.
    """
    kind, points, tangents, alpha = _parts(path)
    count, dim = points.shape
    i = validate.index(index, count, "index")
    p = validate.vector(point, dim, "point")
    changed = [i]
    if kind == "bezier-chain" and i % 3 == 0:
        low, high = max(i - 1, 0), min(i + 2, count)
        points[low:high] += p - points[i]
        changed = list(range(low, high))
    points[i] = p
    joints = _joints_of(kind, count)
    edit = PathEdit.make(np.arange(count), np.arange(joints), changed, count, joints)
    return make_path(kind, points, tangents, alpha), edit


def insert_point(path: Any, index: int, point: Any) -> tuple[Curve, PathEdit]:
    """The path with a new control point that becomes point number index (0 ≤ index ≤ count).

    A hermite point gets the Catmull-Rom tangent (next − previous) / 2 (an end: the end's
    tangent). A bezier-chain takes a new anchor with its two handles: index is the anchor's new
    point number, a multiple of 3 up to count + 2 (appending); its handles lie along the chord of
    its neighbouring anchors (at an end: a straight segment to the old end). A single Bézier
    gains a control point (its degree rises), its joints stay the two ends.
    """
    kind, points, tangents, alpha = _parts(path)
    count, dim = points.shape
    last = count + 2 if kind == "bezier-chain" else count
    i = validate.index(index, last + 1, "index")
    p = validate.vector(point, dim, "point")
    old_joints = _joints_of(kind, count)
    if kind == "bezier-chain":
        if i % 3:
            raise ValueError(f"index: a bezier-chain anchor goes at a multiple of 3, got {i}")
        if i == 0:
            step = (points[0] - p) / 3.0
            points = np.concatenate([[p, p + step, p + 2.0 * step], points])
            point_map = np.arange(count) + 3
            added = [0, 1, 2]
        elif i == last:
            step = (p - points[-1]) / 3.0
            points = np.concatenate([points, [points[-1] + step, points[-1] + 2.0 * step, p]])
            point_map = np.arange(count)
            added = [count, count + 1, count + 2]
        else:
            d = (points[i] - points[i - 3]) / 6.0
            points = np.concatenate([points[: i - 1], [p - d, p, p + d], points[i - 1 :]])
            point_map = np.arange(count) + 3 * (np.arange(count) >= i - 1)
            added = [i - 1, i, i + 1]
        j = i // 3
    else:
        points = np.insert(points, i, p, axis=0)
        if tangents is not None:
            if i == 0:
                t = tangents[0]
            elif i >= count:
                t = tangents[-1]
            else:
                t = (points[i + 1] - points[i - 1]) / 2.0
            tangents = np.insert(tangents, i, t, axis=0)
        point_map = np.arange(count) + (np.arange(count) >= i)
        added = [i]
        j = i
    if kind == "bezier":
        joint_map = np.arange(2)
    else:
        joint_map = np.arange(old_joints) + (np.arange(old_joints) >= j)
    count = points.shape[0]
    edit = PathEdit.make(point_map, joint_map, added, count, _joints_of(kind, count))
    return make_path(kind, points, tangents, alpha), edit


def remove_point(path: Any, index: int) -> tuple[Curve, PathEdit]:
    """The path without control point index (a bezier-chain: an anchor with its handles); at
    least 2 points (2 anchors) remain."""
    kind, points, tangents, alpha = _parts(path)
    count = points.shape[0]
    i = validate.index(index, count, "index")
    old_joints = _joints_of(kind, count)
    if kind == "bezier-chain":
        if i % 3:
            raise ValueError(f"index: only a bezier-chain anchor (a multiple of 3) goes, got {i}")
        if count <= 4:
            raise ValueError("index: a bezier-chain keeps at least 2 anchors")
        if i == 0:
            gone = [0, 1, 2]
        elif i == count - 1:
            gone = [count - 3, count - 2, count - 1]
        else:
            gone = [i - 1, i, i + 1]
        j = i // 3
    else:
        if count <= 2:
            raise ValueError("index: a path keeps at least 2 points")
        gone = [i]
        if tangents is not None:
            tangents = np.delete(tangents, i, axis=0)
        j = i
    points = np.delete(points, gone, axis=0)
    keep = np.ones(count, dtype=bool)
    keep[gone] = False
    point_map = np.full(count, -1)
    point_map[keep] = np.arange(int(keep.sum()))
    if kind == "bezier":
        joint_map = np.arange(2)
    else:
        joint_map = np.arange(old_joints) - (np.arange(old_joints) > j)
        joint_map[j] = -1
    left = points.shape[0]
    edit = PathEdit.make(point_map, joint_map, (), left, _joints_of(kind, left))
    return make_path(kind, points, tangents, alpha), edit


def set_tangent(path: Any, index: int, tangent: Any) -> tuple[Curve, PathEdit]:
    """The Hermite path with the tangent at point index replaced."""
    kind, points, tangents, alpha = _parts(path)
    if tangents is None:
        raise ValueError(f"path: a {kind} path has no tangents to set")
    count, dim = points.shape
    i = validate.index(index, count, "index")
    given = validate.finite_array(tangent, "tangent", (None,))
    if given.size < dim:
        raise ValueError(f"tangent: expected {dim} finite numbers, got {given.size}")
    tangents[i] = given[:dim]
    edit = PathEdit.make(np.arange(count), np.arange(count), [i], count, count)
    return make_path(kind, points, tangents, alpha), edit


# --- drawing and converting ---------------------------------------------------------------------


def _kept_points(path: Any) -> tuple[FloatArray, bool]:
    """(the points a conversion keeps, whether they are the path's joints u = 0, 1, …)."""
    if isinstance(path, SplinePath):
        points = np.array(path.points)
        return (points[::3] if path.kind == "bezier-chain" else points), True
    if isinstance(path, Bezier):
        return np.array(path.control_points), False
    if isinstance(path, PiecewiseCubic):
        return path.points_at_joints(), True
    raise ValueError(f"path: a {type(path).__name__} path has no points to keep")


def _end_tangents(path: PiecewiseCubic) -> tuple[FloatArray, FloatArray]:
    """(dP/du at the start, at the end) of each segment (segments, dim): one-sided at joints."""
    a, b, c = (path.coefficients[:, i] for i in range(3))
    return c, 3.0 * a + 2.0 * b + c


def convert_path(path: Any, kind: str) -> tuple[Curve, PathEdit]:
    """The path as another kind, keeping its points (module doc), and the record of the change.

    Where the kept points are the path's joints, a bezier-chain gets the handles of each cubic
    segment (the same curve, exactly) and a hermite path the derivatives at the joints (their
    mean where a corner has two: the same curve when the path is C1). Otherwise (a single
    Bézier's control points) both take the Catmull-Rom tangents through the points. A kind the
    path already has returns the path itself.
    """
    validate.choice(kind, (*SPLINE_KINDS, "bezier"), "kind")
    old_kind = kind_of(path)
    points, at_joints = _kept_points(path)
    old_count = control_points(path).points.shape[0]
    old_joints = joint_count(path)
    if old_kind == kind:
        return path, PathEdit.unchanged(old_count, old_joints)
    k = points.shape[0]
    if k < 2:
        raise ValueError(f"path: a {kind} path needs at least 2 points, this one keeps {k}")
    source = path if at_joints and isinstance(path, PiecewiseCubic) else catmull_rom(points)
    new: Curve
    if kind == "bezier":
        new = Bezier(points)
    elif kind == "hermite":
        start, end = _end_tangents(source)
        tangents = np.vstack([start[:1], 0.5 * (end[:-1] + start[1:]), end[-1:]])
        new = SplinePath("hermite", points, tangents)
    elif kind == "bezier-chain":
        start, end = _end_tangents(source)
        chain = np.empty((3 * (k - 1) + 1, points.shape[1]))
        chain[0::3] = points
        chain[1::3] = points[:-1] + start / 3.0
        chain[2::3] = points[1:] - end / 3.0
        new = SplinePath("bezier-chain", chain)
    else:
        new = SplinePath(kind, points)
    # Old control point → new: kept points keep their order; handles (and a Bézier's inner
    # control points, when joints change) have no counterpart among the new joints.
    kept_old = np.arange(old_count)[::3] if old_kind == "bezier-chain" else np.arange(old_count)
    kept_new = np.arange(k) * 3 if kind == "bezier-chain" else np.arange(k)
    point_map = np.full(old_count, -1)
    point_map[kept_old] = kept_new
    new_joints = joint_count(new)
    if old_joints == new_joints:
        joint_map = np.arange(old_joints)
    else:  # to or from a single Bézier: only the two ends are joints of both
        joint_map = np.full(old_joints, -1)
        joint_map[0], joint_map[-1] = 0, new_joints - 1
    changed = np.setdiff1d(np.arange(control_points(new).points.shape[0]), kept_new)
    return new, PathEdit.make(
        point_map, joint_map, changed, len(control_points(new).roles), new_joints
    )


def path_from_points(kind: str, points: ArrayLike) -> Curve:
    """A path of ``kind`` through points an animator placed (at least 2): the through-points
    kinds pass through them, a bezier-chain has them as anchors with Catmull-Rom handles (a
    hermite path: Catmull-Rom tangents), a single Bézier has them as control points."""
    validate.choice(kind, (*SPLINE_KINDS, "bezier"), "kind")
    p = np.array(as_points(points), dtype=np.float64)
    if kind in ("hermite", "bezier-chain"):
        return convert_path(SplinePath("catmull-rom", p), kind)[0]
    return make_path(kind, p)
