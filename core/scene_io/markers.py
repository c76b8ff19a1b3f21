"""The timeline codec: the scene's optional ``"markers"`` and ``"preview_range"`` fields.

``"markers": [{"name": "contact", "frame": 12}, …]`` (names unique, in the order kept) and
``"preview_range": [first, last]`` (first < last), as Blender keeps them in its .blend file.
Each is written only when there is something to keep, so a scene without them keeps its file as
it was, and a file without them loads with no markers and no preview range.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from core import validate
from core.scene import Marker
from core.scene_io.checks import Problems, Reader, Where, render, show, text_problem

__all__ = [
    "MARKER_FIELDS",
    "markers_from_list",
    "markers_to_list",
    "read_markers",
    "read_preview_range",
]

MARKER_FIELDS = ("name", "frame")
"""The fields of one marker, in file order (both required)."""


def _frame(value: float) -> bool:
    return abs(value) <= validate.MAX_FRAME


def read_markers(reader: Reader, data: Any, where: Where) -> tuple[Marker, ...] | None:
    """The markers in ``data`` (the "markers" list), or None with every problem recorded."""
    if not isinstance(data, list):
        reader.problem(where, f"expected a list of markers, got {show(data)}")
        return None
    before = reader.count
    markers: list[Marker] = []
    seen: dict[str, Where] = {}
    for i, item in enumerate(data):
        at = (*where, i)
        if reader.fields(item, at, MARKER_FIELDS, (), "a marker {name, frame}") is None:
            continue
        assert isinstance(item, Mapping)
        name = reader.string(item["name"], (*at, "name")) if "name" in item else None
        frame = None
        if "frame" in item:
            what = f"a finite frame within ±{validate.MAX_FRAME:g}"
            frame = reader.number(item["frame"], (*at, "frame"), what, _frame)
        if name is not None and name in seen:
            reader.problem(
                (*at, "name"), f"duplicate marker name {show(name)} (also {render(seen[name])})"
            )
            continue
        if name is not None:
            seen[name] = at
        if name is not None and frame is not None:
            markers.append(Marker(name, frame))
    if reader.count != before:
        return None
    return tuple(markers)


def read_preview_range(reader: Reader, data: Any, where: Where) -> tuple[float, float] | None:
    """The preview range in ``data`` ([first, last], first < last), or None (reported)."""
    pair = reader.vector(data, where, 2, "[first, last] frames")
    if pair is None:
        return None
    first, last = float(pair[0]), float(pair[1])
    if not (_frame(first) and _frame(last)):
        reader.problem(where, f"expected frames within ±{validate.MAX_FRAME:g}, got {show(data)}")
        return None
    if not first < last:
        reader.problem(where, f"expected first < last, got {show(data)}")
        return None
    return first, last


def markers_from_list(data: Any) -> tuple[Marker, ...]:
    """Markers from the plain JSON of a "markers" list, or a ``SceneFileError``."""
    reader = Reader()
    markers = read_markers(reader, data, ())
    result: tuple[Marker, ...] = reader.result(markers)
    return result


def markers_to_list(
    markers: Sequence[Marker], problems: Problems | None = None, where: Where = ("markers",)
) -> list[dict[str, Any]]:
    """The markers as a "markers" list (inverse of ``markers_from_list``); a name a UTF-8 file
    cannot hold is a problem at its place."""
    out: list[dict[str, Any]] = []
    for i, marker in enumerate(markers):
        if not isinstance(marker, Marker):
            raise ValueError(f"markers[{i}]: expected a Marker, got {marker!r}")
        reason = text_problem(marker.name)
        if reason is not None and problems is not None:
            problems.problem((*where, i, "name"), f"cannot store {show(marker.name)}: {reason}")
        out.append({"name": marker.name, "frame": marker.frame})
    return out
