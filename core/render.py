"""Render settings: how a scene's frames are drawn to pictures (``inbetweener render``, File →
Render…), kept per scene in its file.

The image size in pixels, the background colour, and what is drawn besides the objects: the
ground grid, the motion paths, frame ticks along the paths (one per whole frame of the frame
range: the spacing an animator reads), the labels (object names, the caption and frame number) and
the axes (each object's local axes, the world axes in the corner). Pure data, no Qt: the
drawing is ``app.views.scene_painter``'s.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, fields, replace
from typing import Any

__all__ = ["DEFAULT_BACKGROUND", "DRAWN_PARTS", "MAX_RENDER_SIZE", "RenderSettings", "is_colour"]

DRAWN_PARTS = ("grid", "paths", "ticks", "labels", "axes")
"""The parts of a picture that can be switched off, in file order."""
DEFAULT_BACKGROUND = "#1e1f22"
"""The editor's background colour (``app.theme.BACKGROUND``; a test keeps them equal)."""
MAX_RENDER_SIZE = 8192
"""The widest and tallest picture a render makes (pixels)."""

_COLOUR = re.compile(r"#[0-9a-fA-F]{6}")


def is_colour(value: Any) -> bool:
    """Whether value is a colour as the settings hold it: "#rrggbb" (hex digits, any case)."""
    return isinstance(value, str) and _COLOUR.fullmatch(value) is not None


def _size(value: Any, label: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{label}: expected a whole number of pixels, got {value!r}")
    if not 1 <= value <= MAX_RENDER_SIZE:
        raise ValueError(f"{label}: expected 1 to {MAX_RENDER_SIZE} pixels, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class RenderSettings:
    """The picture a render makes: width × height pixels, a background "#rrggbb" and the drawn
    parts (``DRAWN_PARTS``), each on or off. Immutable: ``with_changes`` makes a changed copy."""

    width: int = 1280
    height: int = 720
    background: str = DEFAULT_BACKGROUND
    grid: bool = True
    paths: bool = True
    ticks: bool = True
    labels: bool = True
    axes: bool = True

    def __post_init__(self) -> None:
        _size(self.width, "width")
        _size(self.height, "height")
        if not is_colour(self.background):
            raise ValueError(
                f"background: expected a colour #rrggbb (e.g. #1e1f22), got {self.background!r}"
            )
        object.__setattr__(self, "background", self.background.lower())
        for part in DRAWN_PARTS:
            value = getattr(self, part)
            if not isinstance(value, bool):
                raise ValueError(f"{part}: expected true or false, got {value!r}")

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels."""
        return self.width, self.height

    def with_changes(self, **changes: Any) -> RenderSettings:
        """A copy with some fields changed (validated like a new one)."""
        names = {f.name for f in fields(self)}
        unknown = sorted(set(changes) - names)
        if unknown:
            expected = ", ".join(sorted(names))
            raise ValueError(f"{unknown[0]}: not a render setting (expected one of {expected})")
        return replace(self, **changes)
