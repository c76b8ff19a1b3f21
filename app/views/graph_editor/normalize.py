"""How the graph editor draws each curve's values: as they are, normalized to −1…1 (Blender's
Normalize), or stacked, each curve normalized into a horizontal band of its own. Qt-free.

A ``ValueMap`` is the affine map drawn = scale · value + offset of one track (scale > 0, so up
stays up); ``maps`` gives every shown track's. Normalization takes the track's lowest and
highest drawn point between its first and last key (keys, their shaping handles and the curve
between, ``Track.bounds``) to −1 and 1; a flat track is drawn at 0 at its own scale. Stacked
bands are ``BAND`` apart, the first listed track at the top (band 0 spans −1…1, band 1
−1 − BAND … 1 − BAND, and so on). Edits go back through ``ValueMap.value``/``value_offset``:
a pointer offset in drawn units is an offset of ``offset / scale`` in the track's values.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from core.track import Track

__all__ = [
    "BAND",
    "IDENTITY",
    "MODES",
    "ValueMap",
    "maps",
    "normalization",
    "range_normalization",
]

TrackKey = tuple[str, str]
MODES = ("off", "normalize", "stacked")
"""The graph editor's value display modes."""
BAND = 2.5
"""Stacked view: the drawn distance between one band's centre and the next (a band spans 2)."""
_FLAT = 1e-12  # a value range this small (relative to the values' size) counts as flat


@dataclass(frozen=True)
class ValueMap:
    """drawn = scale · value + offset (scale > 0)."""

    scale: float = 1.0
    offset: float = 0.0

    def drawn(self, value: float | np.ndarray) -> float | np.ndarray:
        """The drawn height of a value (or array of values)."""
        return self.scale * value + self.offset

    def value(self, drawn: float) -> float:
        """The value drawn at this height."""
        return (drawn - self.offset) / self.scale

    def value_offset(self, drawn_offset: float) -> float:
        """The value change a vertical offset in drawn units stands for."""
        return drawn_offset / self.scale

    def shifted(self, by: float) -> ValueMap:
        """The same map drawn ``by`` higher."""
        return ValueMap(self.scale, self.offset + by)


IDENTITY = ValueMap()


def normalization(track: Track) -> ValueMap:
    """The map that draws the track's lowest point at −1 and its highest at 1 (module doc); a
    flat track is drawn at 0 unscaled."""
    (_, low), (_, high) = track.bounds()
    return range_normalization(float(low), float(high))


def range_normalization(low: float, high: float) -> ValueMap:
    """The map that draws low at −1 and high at 1 (a curve that is no track, an expression's,
    by its values); a flat range is drawn at 0 unscaled, a range that is not finite as it is."""
    if not (np.isfinite(low) and np.isfinite(high)):
        return IDENTITY
    span = high - low
    if not np.isfinite(span) or span <= _FLAT * max(1.0, abs(low), abs(high)):
        return ValueMap(1.0, -0.5 * (low + high))
    scale = 2.0 / span
    return ValueMap(scale, -1.0 - scale * low)


def maps(
    tracks: Mapping[TrackKey, Track],
    mode: str,
    order: Iterable[TrackKey] | None = None,
    fixed: Mapping[TrackKey, ValueMap] | None = None,
    others: Mapping[TrackKey, ValueMap] | None = None,
) -> dict[TrackKey, ValueMap]:
    """The map of each track for the display mode (``MODES``); ``order``: the curves top to
    bottom for the stacked bands (default: the mapping's order, then ``others``'); ``fixed``:
    normalizations to keep instead of measuring again (auto-normalize off), where a track has
    one; ``others``: the normalizations of curves that are no tracks (expressions, Euler
    curves), measured by the caller and used as given, drawn with the tracks in every mode."""
    if mode not in MODES:
        raise ValueError(f"mode: expected one of {', '.join(MODES)}, got {mode!r}")
    more = dict(others or {})
    if mode == "off":
        return dict.fromkeys([*tracks, *more], IDENTITY)
    kept = fixed or {}
    normal = {key: kept.get(key) or normalization(track) for key, track in tracks.items()}
    normal.update(more)
    if mode == "normalize":
        return normal
    rows = [key for key in (normal if order is None else order) if key in normal]
    return {key: normal[key].shifted(-BAND * band) for band, key in enumerate(rows)}
