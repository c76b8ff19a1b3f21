"""The path codec: one ``Kind`` per path kind of ``core.paths.PATH_KINDS``.

A path is stored as what the animator edits: its kind and points (tangents for hermite, alpha for
catmull-rom), as ``core.paths.make_path`` builds it; a ``Bezier`` of any degree as kind "bezier";
a plain ``PiecewiseCubic`` built by a script exactly, as kind "cubic" with its coefficients.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from core.bezier import Bezier
from core.cubic import PiecewiseCubic
from core.curve import Curve
from core.paths import SPLINE_KINDS, SplinePath, make_path
from core.scene_io.checks import Problems, Reader, Where, show, unit_interval
from core.scene_io.kinds import Build, Kind, KindTable

__all__ = ["PATHS", "path_from_dict", "path_to_dict"]


def _read_points(
    reader: Reader, data: Mapping[str, Any], where: Where, kind: str
) -> tuple[Any, Any, float]:
    """(points, tangents, alpha) of a kind built by ``make_path``; None where a problem was."""
    minimum = 4 if kind == "bezier-chain" else 2
    points = None
    if "points" in data:
        points = reader.rows(
            data["points"], (*where, "points"), (3, 2), "points", min_count=minimum
        )
    if points is not None and kind == "bezier-chain" and (points.shape[0] - 1) % 3:
        reader.problem(
            (*where, "points"),
            f"a bezier-chain needs 3n + 1 points (4, 7, 10, …), got {points.shape[0]}",
        )
    tangents = None
    if kind == "hermite" and "tangents" in data and points is not None:
        tangents = reader.rows(
            data["tangents"],
            (*where, "tangents"),
            points.shape[1],
            "tangents",
            count=points.shape[0],
        )
    alpha = 0.0
    if kind == "catmull-rom" and "alpha" in data:
        value = reader.number(data["alpha"], (*where, "alpha"), "a number in [0, 1]", unit_interval)
        alpha = 0.0 if value is None else value
    return points, tangents, alpha


def _made(kind: str) -> Kind:
    """A kind that ``make_path`` builds from points (a SplinePath, or a Bezier)."""

    def read(reader: Reader, data: Mapping[str, Any], where: Where, context: Any) -> Build | None:
        points, tangents, alpha = _read_points(reader, data, where, kind)
        return None if points is None else Build(make_path, (kind, points, tangents, alpha))

    def write(path: Any, problems: Problems, where: Where, context: Any) -> dict[str, Any]:
        if isinstance(path, Bezier):
            return {"points": path.control_points.tolist()}
        out: dict[str, Any] = {"points": path.points.tolist()}
        if path.tangents is not None:
            out["tangents"] = path.tangents.tolist()
        if kind == "catmull-rom":
            out["alpha"] = path.alpha
        return out

    required = ("points", "tangents") if kind == "hermite" else ("points",)
    optional = ("alpha",) if kind == "catmull-rom" else ()
    if kind == "bezier":
        return Kind(kind, Bezier, required, read, write, optional)
    return Kind(
        kind,
        SplinePath,
        required,
        read,
        write,
        optional,
        writes=lambda path: isinstance(path, SplinePath) and path.kind == kind,
    )


def _read_cubic(reader: Reader, data: Mapping[str, Any], where: Where, context: Any) -> Any:
    if "coefficients" not in data:
        return None
    at = (*where, "coefficients")
    value = data["coefficients"]
    if not isinstance(value, list) or not value:
        reader.problem(at, f"expected a list of segments, got {show(value)}")
        return None
    before = reader.count
    segments = []
    for i, segment in enumerate(value):
        rows = reader.rows(segment, (*at, i), (3, 2), "coefficient rows a, b, c, d", count=4)
        if rows is not None:
            segments.append(rows)
    if reader.count != before:
        return None
    if len({rows.shape[1] for rows in segments}) != 1:
        reader.problem(at, "expected every segment to have the same dimension")
        return None
    return Build(PiecewiseCubic, (np.stack(segments),), at=at)


def _write_cubic(path: Any, problems: Problems, where: Where, context: Any) -> dict[str, Any]:
    return {"coefficients": path.coefficients.tolist()}


PATHS = KindTable(
    "kind",
    "path kind",
    "a path object",
    [
        *(_made(kind) for kind in SPLINE_KINDS),
        _made("bezier"),
        Kind("cubic", PiecewiseCubic, ("coefficients",), _read_cubic, _write_cubic),
    ],
)
"""The path kinds, in ``core.paths.PATH_KINDS`` order."""


def path_to_dict(curve: Any) -> dict[str, Any]:
    """The file form of a path: {"kind", "points", ...}; a plain PiecewiseCubic as kind "cubic".

    A ``SceneFileError`` if it cannot be stored (a curve of another class).
    """
    problems = Problems()
    out = PATHS.write(curve, problems, ())
    result: dict[str, Any] = problems.result(out)
    return result


def path_from_dict(data: Any) -> Curve:
    """A path from its file form (``path_to_dict``), or a ``SceneFileError`` naming each problem."""
    reader = Reader()
    curve = PATHS.read(reader, data, ())
    result: Curve = reader.result(curve)
    return result
