"""The Key menu's handle tools, Qt-free: flatten the selected keys' handles, or give each key's
two handles the same reach in time.

Both work through ``Track.set_keys`` (so their record is the Track's own) and keep the curve
smooth where it was: a computed key (auto, auto-clamped, natural) becomes "aligned" with the
handles it gets, a "linear" (vector) key becomes "free", an aligned or free key keeps its mode;
"flat" keys are left as they are (already flat, their lengths are computed). A handle's "length"
is its reach in frames: frames and values have different units, so a length in the plane would
change with the zoom.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from core import validate
from core.edits import TrackEdit
from core.track import Track

__all__ = ["equalize_handles", "flatten_handles"]

_COMPUTED = ("auto", "auto-clamped", "natural")


def _modes(track: Track, rows: np.ndarray) -> list[str]:
    """The tangent mode each key takes once its handles are set by hand."""
    out = []
    for row in rows.tolist():
        mode = track.tangents[row]
        out.append("aligned" if mode in _COMPUTED else "free" if mode == "linear" else mode)
    return out


def _editable_rows(track: Track, keys: Iterable[int] | int) -> np.ndarray:
    rows = validate.indices(keys, len(track), "keys")
    flat = np.array([track.tangents[r] == "flat" for r in rows.tolist()], dtype=bool)
    return rows[~flat] if rows.size else rows


def flatten_handles(track: Track, keys: Iterable[int] | int) -> TrackEdit:
    """Make the selected keys' handles horizontal (each keeps its reach in frames): the curve is
    level at those keys (module doc: the modes)."""
    rows = _editable_rows(track, keys)
    if rows.size == 0:
        return TrackEdit.unchanged(len(track))
    values = np.asarray(track.values)[rows]
    left = np.array(track.left_handles[rows])
    right = np.array(track.right_handles[rows])
    left[:, 1] = values
    right[:, 1] = values
    return track.set_keys(rows, left=left, right=right, tangent=_modes(track, rows))


def equalize_handles(track: Track, keys: Iterable[int] | int) -> TrackEdit:
    """Give each selected key's two handles the same reach in frames, the mean of the two, each
    along its own slope (a handle of no reach takes the other's slope), so the key's tangent is
    kept and its ease balanced (module doc: the modes)."""
    rows = _editable_rows(track, keys)
    if rows.size == 0:
        return TrackEdit.unchanged(len(track))
    frames = np.asarray(track.frames)[rows]
    values = np.asarray(track.values)[rows]
    left = np.array(track.left_handles[rows])
    right = np.array(track.right_handles[rows])
    back = np.column_stack([frames, values]) - left  # key − left handle: points forward
    ahead = right - np.column_stack([frames, values])
    reach_left, reach_right = back[:, 0], ahead[:, 0]
    mean = 0.5 * (reach_left + reach_right)
    slope_left = np.divide(back[:, 1], reach_left, out=np.zeros_like(mean), where=reach_left > 0)
    slope_right = np.divide(
        ahead[:, 1], reach_right, out=np.zeros_like(mean), where=reach_right > 0
    )
    slope_left = np.where(reach_left > 0, slope_left, slope_right)
    slope_right = np.where(reach_right > 0, slope_right, slope_left)
    new_left = np.column_stack([frames - mean, values - mean * slope_left])
    new_right = np.column_stack([frames + mean, values + mean * slope_right])
    return track.set_keys(rows, left=new_left, right=new_right, tangent=_modes(track, rows))
