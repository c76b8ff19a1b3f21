"""The graph editor's slider tools, Qt-free: which tools there are, how the pointer sets a
tool's factor, and one slider interaction over the Document.

A slider tool (Blender 4's graph-editor blend sliders, tweenMachine) is a ``core.keytools``
function of the selected keys and a factor. ``SLIDER_TOOLS`` names each with its menu text,
shortcut, the factor's range and where the slider starts (the tool's neutral factor, or for
Ease its symmetric S-curve; for Breakdown halfway).

A ``SliderSession`` is one interaction: it opens ONE live edit of every track with selected
keys (``Document.begin_keys_edit``), so the whole interaction is one undo step; every factor
change re-runs the tool on each track from the state at the start (``LiveEdit.apply`` restores
it first), never on the previous step's result; ``commit`` pushes the undo step, ``cancel``
brings the tracks back bit for bit. The pointer's travel sets the factor: ``SLIDER_PIXELS``
sweep a tool's whole range, clamped to it unless overshoot is on (Shift); a digit key n sets
n × 10 % (Time Offset, whose factor is in frames: n frames), and later travel continues from
there. Held Ctrl makes the travel ten times finer (``FINE``), from where the factor is.

A factor can be typed too (Blender's numeric input while a slider runs): ``parse_factor``
reads "0.35" (the factor itself: 35 %), "35%" (a percentage) or "-20" (Time Offset: frames),
and refuses anything else with the reason.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from app.describe import key_tool_text
from core import keytools
from core.edits import TrackEdit
from core.track import Track

__all__ = [
    "FINE",
    "SLIDER_PIXELS",
    "SLIDER_TOOLS",
    "SliderDocument",
    "SliderSession",
    "SliderTool",
    "parse_factor",
    "slider_tool",
]

TrackKey = tuple[str, str]

SLIDER_PIXELS = 400.0
"""The pointer's travel (pixels, left to right) that sweeps a tool's whole factor range."""
FINE = 0.1
"""How much of the factor a pixel of travel moves while Ctrl is held (fine steps)."""


@dataclass(frozen=True)
class SliderTool:
    """One slider tool: ``run(track, rows, factor)`` edits a track and returns its record."""

    name: str
    label: str
    shortcut: str
    low: float
    high: float
    start: float
    run: Callable[[Track, NDArray[np.intp], float], TrackEdit]
    tip: str
    unit: str = "%"  # "%" (the factor shown × 100) or "frames"

    def clamped(self, factor: float) -> float:
        """The factor held inside the tool's range."""
        return min(max(factor, self.low), self.high)

    def preset(self, digit: int) -> float:
        """The factor of digit key 1–9: 10 %–90 % (frames tools: that many frames)."""
        if isinstance(digit, bool) or not isinstance(digit, int) or not 1 <= digit <= 9:
            raise ValueError(f"digit: expected 1 … 9, got {digit!r}")
        return float(digit) if self.unit == "frames" else digit / 10.0

    def text(self, factor: float) -> str:
        """The factor as the overlay shows it: "62 %" or "-3.5 frames"."""
        if self.unit == "frames":
            return f"{factor:.1f} frames"
        return f"{factor * 100.0:.0f} %"


def _time_offset(track: Track, rows: NDArray[np.intp], frames: float) -> TrackEdit:
    return keytools.time_offset(track, rows, frames)


SLIDER_TOOLS: tuple[SliderTool, ...] = (
    SliderTool(
        "breakdown", "Breakdown", "Shift+B", 0.0, 1.0, 0.5, keytools.breakdown,
        "Place the keys between their neighbours' values (0 %: previous, 100 %: next)",
    ),
    SliderTool(
        "blend_to_neighbour", "Blend to Neighbour", "Shift+N", -1.0, 1.0, 0.0,
        keytools.blend_to_neighbour,
        "Blend the keys towards the previous (−) or next (+) neighbour's value",
    ),
    SliderTool(
        "blend_to_default", "Blend to Default", "Shift+D", 0.0, 1.0, 0.0,
        keytools.blend_to_default, "Blend the keys towards the default value 0",
    ),
    SliderTool(
        "ease", "Ease", "Shift+A", -1.0, 1.0, 0.0, keytools.ease_keys,
        "Put the keys on an S-curve between their neighbours, eased in (−) or out (+)",
    ),
    SliderTool(
        "push_pull", "Push / Pull", "Shift+P", 0.0, 2.0, 1.0, keytools.push_pull,
        "Flatten (< 100 %) or exaggerate (> 100 %) the keys against their neighbours' line",
    ),
    SliderTool(
        "blend_offset", "Blend Offset", "Shift+O", -1.0, 1.0, 0.0, keytools.blend_offset,
        "Shift each run of keys to meet the previous (−) or next (+) neighbour",
    ),
    SliderTool(
        "scale_average", "Scale Average", "Shift+M", 0.0, 2.0, 1.0, keytools.scale_average,
        "Scale each run of keys about its mean value",
    ),
    SliderTool(
        "time_offset", "Time Offset", "Shift+T", -10.0, 10.0, 0.0, _time_offset,
        "Slide the curve under the keys by frames, the keys' frames kept",
        unit="frames",
    ),
)  # fmt: skip
"""Every slider tool, in the order of the Key menu's Blend section."""


def slider_tool(name: str) -> SliderTool:
    """The slider tool called name (``SLIDER_TOOLS``)."""
    for tool in SLIDER_TOOLS:
        if tool.name == name:
            return tool
    names = ", ".join(tool.name for tool in SLIDER_TOOLS)
    raise ValueError(f"name: expected one of {names}, got {name!r}")


def parse_factor(text: str, tool: SliderTool) -> float:
    """The factor typed as ``text`` for ``tool``: a number is the factor itself (frames for a
    frames tool), a number with "%" a percentage (not for a frames tool); ValueError with the
    reason otherwise. Typed factors are not held to the tool's range (typing is deliberate)."""
    body = text.strip()
    percent = body.endswith("%")
    if percent:
        body = body[:-1].strip()
        if tool.unit == "frames":
            raise ValueError(f"typed factor: {tool.label} takes frames, not a percentage")
    try:
        number = float(body)
    except ValueError:
        raise ValueError(f"typed factor: {text!r} is not a number") from None
    if not np.isfinite(number):
        raise ValueError(f"typed factor: {text!r} is not a finite number")
    return number / 100.0 if percent else number


class SliderDocument(Protocol):
    """What a slider needs of the Document."""

    def begin_keys_edit(self, text: str, channels: Iterable[TrackKey]) -> Any: ...


class SliderSession:
    """One slider interaction over the selected keys of several tracks (module doc)."""

    def __init__(
        self,
        document: SliderDocument,
        tool: SliderTool,
        rows: Mapping[TrackKey, Iterable[int]],
        pointer: float = 0.0,
    ) -> None:
        """rows: the keys to change, by (object, channel), none empty; pointer: the pointer's x
        (pixels) at the start, from which its travel counts."""
        # Sorted integer arrays: the tools check them at once (a list is checked key by key).
        chosen = {key: np.array(sorted(keys), dtype=np.intp) for key, keys in rows.items()}
        if not chosen or not all(keys.size for keys in chosen.values()):
            raise ValueError("rows: expected the selected keys of at least one track")
        self.tool = tool
        self._rows = chosen
        count = sum(keys.size for keys in chosen.values())
        self._edit = document.begin_keys_edit(key_tool_text(tool.label, count), list(chosen))
        self._anchor = (float(pointer), tool.start)
        self._pointer = float(pointer)
        self._fine = False
        self._factor = tool.start
        self.set_factor(tool.start)

    @property
    def factor(self) -> float:
        """The factor applied now."""
        return self._factor

    @property
    def pointer(self) -> float:
        """The pointer's last x (pixels)."""
        return self._pointer

    @property
    def active(self) -> bool:
        """Whether the interaction is still open (not committed, cancelled or ended by the
        document, e.g. by an undo)."""
        return bool(self._edit.active)

    @property
    def edit(self) -> Any:
        """The live edit (``app.live_edit.LiveEdit``)."""
        return self._edit

    def set_factor(self, factor: float) -> bool:
        """Re-run the tool with this factor from the start state; False if the edit ended."""
        rows, run = self._rows, self.tool.run

        def step(tracks: dict[TrackKey, Track]) -> dict[TrackKey, TrackEdit]:
            return {key: run(tracks[key], keys, factor) for key, keys in rows.items()}

        if not self._edit.apply(step):
            return False
        self._factor = float(factor)
        return True

    def point(self, pointer: float, overshoot: bool = False, fine: bool = False) -> bool:
        """The pointer is at x = pointer (pixels): its travel since the anchor sets the factor,
        ``FINE`` times as much while ``fine`` (Ctrl; a change of it re-anchors where the
        pointer and factor are), clamped to the tool's range unless ``overshoot``; False if
        the edit ended."""
        if fine != self._fine:
            self._fine = fine
            self._anchor = (self._pointer, self._factor)
        self._pointer = float(pointer)
        x, start = self._anchor
        tool = self.tool
        travel = (self._pointer - x) / SLIDER_PIXELS * (tool.high - tool.low)
        factor = start + travel * (FINE if fine else 1.0)
        return self.set_factor(factor if overshoot else tool.clamped(factor))

    def preset(self, digit: int) -> bool:
        """Digit key 1–9 (``SliderTool.preset``); later travel continues from it."""
        return self.typed(self.tool.preset(digit))

    def typed(self, factor: float) -> bool:
        """Apply a typed (or preset) factor as it is; later travel continues from it."""
        self._anchor = (self._pointer, float(factor))
        return self.set_factor(float(factor))

    def commit(self) -> bool:
        """End the interaction as one undo step (none if nothing changed)."""
        return bool(self._edit.commit())

    def cancel(self) -> bool:
        """End the interaction; the tracks come back as they were at the start."""
        return bool(self._edit.cancel())
