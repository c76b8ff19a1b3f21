"""The shape codec: an object's key shapes (``core.shape.ShapeKeys``) in the file.

``"shape": {"keys": [{"frame": F, "points": [[x, y], ...], "closed": B}, ...],
"correspondences": [[[i, j], ...], ...], "interpolation": "linear|spline|intrinsic",
"count": N}``: keys in frame order, one list of anchor pairs per consecutive key pair (point i
of key k, point j of key k+1; the field may be left out when no pair has anchors),
"interpolation" linear by default, "count" the common point count when it is not the default
(the largest key's). A fault of the model is reported at its JSON path (``keys[2].frame``,
``correspondences[0][1]``).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from core.scene_io.checks import Problems, Reader, Where, show
from core.shape import INTERPOLATIONS, MAX_SHAPE_POINTS, Shape, ShapeKeys

__all__ = [
    "KEY_FIELDS",
    "SHAPE_FIELDS",
    "read_shape",
    "shape_from_dict",
    "shape_to_dict",
    "write_shape",
]

SHAPE_FIELDS = ("keys", "correspondences", "interpolation", "count")
"""The fields of an object's "shape", in file order ("keys" required)."""
KEY_FIELDS = ("frame", "points", "closed")
"""The fields of a key shape ("closed" optional, false by default)."""

_LABEL = re.compile(
    r"(frames|shapes|correspondences|count|interpolation|points)((?:\[\d+\])*): (.*)\Z", re.S
)


def _integer(value: Any) -> bool:
    return type(value) is int


def _read_key(reader: Reader, data: Any, where: Where) -> tuple[float, Shape] | None:
    before = reader.count
    if reader.fields(data, where, ("frame", "points"), ("closed",), "a key shape object") is None:
        return None
    frame = reader.number(data["frame"], (*where, "frame")) if "frame" in data else None
    closed = data.get("closed", False)
    if not isinstance(closed, bool):
        reader.problem((*where, "closed"), f"expected true or false, got {show(closed)}")
        closed = False
    points = None
    if "points" in data:
        at = (*where, "points")
        points = reader.rows(data["points"], at, (2, 3), "points", min_count=3 if closed else 2)
        if points is not None and len(points) > MAX_SHAPE_POINTS:
            reader.problem(at, f"expected at most {MAX_SHAPE_POINTS} points, got {len(points)}")
            points = None
    if reader.count != before or frame is None or points is None:
        return None
    try:
        return frame, Shape(points, closed)
    except ValueError as error:
        _model_problem(reader, where, error)
        return None


def _read_correspondences(reader: Reader, data: Any, where: Where, pairs: int) -> list[Any] | None:
    if not isinstance(data, list):
        reader.problem(where, f"expected a list of anchor-pair lists, got {show(data)}")
        return None
    if len(data) != pairs:
        reader.problem(
            where,
            f"expected {pairs} lists of anchor pairs (one per consecutive key pair), "
            f"got {len(data)}",
        )
        return None
    before = reader.count
    for k, anchors in enumerate(data):
        if not isinstance(anchors, list):
            reader.problem(
                (*where, k), f"expected a list of [i, j] anchor pairs, got {show(anchors)}"
            )
            continue
        for n, pair in enumerate(anchors):
            good = isinstance(pair, list) and len(pair) == 2 and all(map(_integer, pair))
            if not good:
                reader.problem(
                    (*where, k, n),
                    f"expected an anchor pair [i, j] of point indices, got {show(pair)}",
                )
    return data if reader.count == before else None


def _model_problem(reader: Reader, where: Where, error: ValueError) -> None:
    """A ValueError of Shape or ShapeKeys at its JSON path (its labels are the constructor's)."""
    found = _LABEL.match(str(error))
    if found is None:
        reader.problem(where, str(error))
        return
    label, indices, reason = found.groups()
    numbers = [int(i) for i in re.findall(r"\d+", indices)]
    if label in ("frames", "shapes"):
        at: Where = (
            *where,
            "keys",
            *numbers[:1],
            *(("frame",) if label == "frames" and numbers else ()),
        )
    else:
        at = (*where, label, *numbers)
    reader.problem(at, reason.replace("shapes[", "keys["))


def read_shape(reader: Reader, data: Any, where: Where) -> ShapeKeys | None:
    """The key shapes of an object's "shape" field, or None with the problems recorded."""
    before = reader.count
    if reader.fields(data, where, ("keys",), SHAPE_FIELDS[1:], "a shape object") is None:
        return None
    assert isinstance(data, Mapping)
    keys = data.get("keys")
    found: list[tuple[float, Shape] | None] = []
    if "keys" in data:
        if not isinstance(keys, list) or not keys:
            reader.problem(
                (*where, "keys"), f"expected a list of key shapes (at least one), got {show(keys)}"
            )
        else:
            found = [_read_key(reader, key, (*where, "keys", i)) for i, key in enumerate(keys)]
    interpolation = "linear"
    if "interpolation" in data:
        interpolation = (
            reader.choice(
                data["interpolation"],
                (*where, "interpolation"),
                INTERPOLATIONS,
                "shape interpolation",
            )
            or "linear"
        )
    count = None
    if "count" in data:
        value = data["count"]
        if not (_integer(value) and 2 <= value <= MAX_SHAPE_POINTS):
            reader.problem(
                (*where, "count"),
                f"expected a point count from 2 to {MAX_SHAPE_POINTS}, got {show(value)}",
            )
        else:
            count = value
    correspondences = None
    if "correspondences" in data and found:
        correspondences = _read_correspondences(
            reader, data["correspondences"], (*where, "correspondences"), len(found) - 1
        )
    if reader.count != before or not found or any(key is None for key in found):
        return None
    frames = [key[0] for key in found if key is not None]
    shapes = [key[1] for key in found if key is not None]
    try:
        return ShapeKeys(frames, shapes, correspondences, interpolation, count)
    except ValueError as error:
        _model_problem(reader, where, error)
        return None


def write_shape(keys: Any, problems: Problems, where: Where) -> dict[str, Any] | None:
    """The file form of ``ShapeKeys`` (the inverse of ``read_shape``)."""
    if not isinstance(keys, ShapeKeys):
        problems.problem(where, f"cannot store a {type(keys).__name__} shape")
        return None
    out: dict[str, Any] = {
        "keys": [
            {"frame": float(frame), "points": shape.points.tolist(), "closed": shape.closed}
            for frame, shape in zip(keys.frames.tolist(), keys.shapes, strict=True)
        ]
    }
    if any(keys.correspondences):
        out["correspondences"] = [[list(pair) for pair in pairs] for pairs in keys.correspondences]
    out["interpolation"] = keys.interpolation
    if keys.requested_count is not None:
        out["count"] = keys.requested_count
    return out


def shape_to_dict(keys: Any) -> dict[str, Any]:
    """The file form of key shapes; a ``SceneFileError`` if they cannot be stored."""
    problems = Problems()
    out = write_shape(keys, problems, ())
    result: dict[str, Any] = problems.result(out)
    return result


def shape_from_dict(data: Any) -> ShapeKeys:
    """Key shapes from their file form, or a ``SceneFileError`` naming each problem."""
    reader = Reader()
    keys = read_shape(reader, data, ())
    result: ShapeKeys = reader.result(keys)
    return result
