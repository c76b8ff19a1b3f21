"""The render settings codec: the scene's optional ``"render"`` object (``core.render``).

``{"size": [1280, 720], "background": "#1e1f22", "grid": true, "paths": true, "ticks": true,
"labels": true, "axes": true}``; every field is optional (a missing one takes its default) and the
object is written only when the settings differ from the defaults, so a scene that never set them
keeps its file as it was.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from core.render import DRAWN_PARTS, MAX_RENDER_SIZE, RenderSettings, is_colour
from core.scene_io.checks import Reader, Where, show

__all__ = ["RENDER_FIELDS", "read_render", "render_from_dict", "render_to_dict"]

RENDER_FIELDS = ("size", "background", *DRAWN_PARTS)
"""The fields of the "render" object, in file order."""


def _pixels(value: Any) -> bool:
    return type(value) is int and 1 <= value <= MAX_RENDER_SIZE


def read_render(reader: Reader, data: Any, where: Where) -> RenderSettings | None:
    """The settings in ``data`` (the "render" object), or None with every problem recorded."""
    before = reader.count
    if reader.fields(data, where, (), RENDER_FIELDS, "a render settings object") is None:
        return None
    assert isinstance(data, Mapping)
    changes: dict[str, Any] = {}
    if "size" in data:
        size = data["size"]
        if isinstance(size, list) and len(size) == 2 and all(_pixels(v) for v in size):
            changes["width"], changes["height"] = size
        else:
            reader.problem(
                (*where, "size"),
                f"expected [width, height], whole numbers of pixels from 1 to {MAX_RENDER_SIZE}, "
                f"got {show(size)}",
            )
    if "background" in data:
        background = data["background"]
        if is_colour(background):
            changes["background"] = background
        else:
            reason = f"expected a colour #rrggbb (e.g. #1e1f22), got {show(background)}"
            reader.problem((*where, "background"), reason)
    for part in DRAWN_PARTS:
        if part in data:
            if isinstance(data[part], bool):
                changes[part] = data[part]
            else:
                reader.problem((*where, part), f"expected true or false, got {show(data[part])}")
    if reader.count != before:
        return None
    built: RenderSettings | None = reader.build(where, RenderSettings, **changes)
    return built


def render_from_dict(data: Any) -> RenderSettings:
    """Render settings from the plain JSON of a "render" object, or a ``SceneFileError``."""
    reader = Reader()
    settings = read_render(reader, data, ())
    result: RenderSettings = reader.result(settings)
    return result


def render_to_dict(settings: RenderSettings) -> dict[str, Any]:
    """The settings as a "render" object, every field written (inverse of ``render_from_dict``)."""
    if not isinstance(settings, RenderSettings):
        raise ValueError(f"render: expected RenderSettings, got {type(settings).__name__}")
    out: dict[str, Any] = {"size": [settings.width, settings.height]}
    out["background"] = settings.background
    for part in DRAWN_PARTS:
        out[part] = getattr(settings, part)
    return out
