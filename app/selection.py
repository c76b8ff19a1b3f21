"""The key and handle selection: (object, channel) → key indices, and (object, channel) →
(key index, "left"/"right") handles, remapped by edit records in one place.

Qt-free. A selection is a plain dict; every function returns a new one. ``remapped`` is the one
rule by which selected keys follow an edit: through each changed track's ``TrackEdit`` (moved keys
stay selected at their new index, removed keys leave), and for edits that make keys (insert,
paste) the keys they made become the selection of their tracks. ``remapped_handles`` moves
selected handles with their keys the same way (a removed key's handles leave). A selected key
stands for its handles too (Blender's rule); the handle selection holds the handles picked on
their own. ``combined`` joins picks into either kind.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import TypeVar

from app.changes import DocumentChange

__all__ = [
    "HANDLE_SIDES",
    "HandleSelection",
    "Selection",
    "combined",
    "index_bounds",
    "pruned",
    "pruned_handles",
    "remapped",
    "remapped_handles",
]

Selection = dict[tuple[str, str], frozenset[int]]
"""Selected keys: (object name, channel) → key indices."""
Handle = tuple[int, str]
HandleSelection = dict[tuple[str, str], frozenset[Handle]]
"""Selected handles: (object name, channel) → (key index, "left" or "right")."""
HANDLE_SIDES = ("left", "right")
T = TypeVar("T")


def remapped(
    selection: Mapping[tuple[str, str], Iterable[int]],
    change: DocumentChange,
    select_targets: bool = False,
) -> Selection:
    """The selection after a change: each changed track's keys follow its record; with
    ``select_targets`` the keys the edit acted on are the whole selection of their tracks."""
    out: Selection = {key: frozenset(keys) for key, keys in selection.items() if keys}
    for name, channel, record in change.tracks():
        key = (name, channel)
        if select_targets and record.targets.size:
            out[key] = frozenset(record.targets.tolist())
        elif key in out:
            out[key] = record.remap(out[key])
        if not out.get(key):
            out.pop(key, None)
    return out


def remapped_handles(
    selection: Mapping[tuple[str, str], Iterable[Handle]], change: DocumentChange
) -> HandleSelection:
    """The handle selection after a change: each changed track's handles follow their keys by
    its record (a removed key's handles leave)."""
    out: HandleSelection = {
        key: frozenset(handles) for key, handles in selection.items() if handles
    }
    for name, channel, record in change.tracks():
        key = (name, channel)
        if key not in out:
            continue
        moved: set[Handle] = set()
        for side in HANDLE_SIDES:
            rows = [i for i, s in out[key] if s == side]
            moved.update((i, side) for i in record.remap(rows))
        if moved:
            out[key] = frozenset(moved)
        else:
            del out[key]
    return out


def pruned_handles(
    selection: Mapping[tuple[str, str], Iterable[Handle]], count: Callable[[str, str], int | None]
) -> HandleSelection:
    """The handle selection without handles of keys that no longer exist (``pruned``'s rule)."""
    out: HandleSelection = {}
    for key, handles in selection.items():
        size = count(*key)
        if size is None:
            continue
        valid = frozenset((i, side) for i, side in handles if 0 <= i < size)
        if valid:
            out[key] = valid
    return out


_BOUNDS: dict[int, tuple[frozenset[int], int, int]] = {}
_BOUNDS_KEPT = 8


def index_bounds(indices: frozenset[int]) -> tuple[int, int]:
    """The smallest and largest of a set of key indices, remembered for the last few sets
    (each step of a drag or slider checks the same long selection: found once, not each step;
    a set is immutable and held while remembered, so its entry cannot go stale)."""
    found = _BOUNDS.get(id(indices))
    if found is not None and found[0] is indices:
        return found[1], found[2]
    low, high = min(indices), max(indices)
    if len(_BOUNDS) >= _BOUNDS_KEPT:
        del _BOUNDS[next(iter(_BOUNDS))]
    _BOUNDS[id(indices)] = (indices, low, high)
    return low, high


def pruned(
    selection: Mapping[tuple[str, str], Iterable[int]], count: Callable[[str, str], int | None]
) -> Selection:
    """The selection without keys that no longer exist: ``count(object, channel)`` gives the
    track's key count, or None if there is no such track."""
    out: Selection = {}
    for key, indices in selection.items():
        size = count(*key)
        if size is None:
            continue
        if isinstance(indices, frozenset) and indices:
            low, high = index_bounds(indices)
            if low >= 0 and high < size:
                out[key] = indices  # all still there (a long selection is not rebuilt)
                continue
        valid = frozenset(i for i in indices if 0 <= i < size)
        if valid:
            out[key] = valid
    return out


def combined(
    current: Mapping[tuple[str, str], Iterable[T]],
    picked: Mapping[tuple[str, str], Iterable[T]],
    mode: str,
) -> dict[tuple[str, str], frozenset[T]]:
    """A new selection from picked keys (or handles): "replace" it, "add" to it, or "toggle"
    them."""
    if mode not in ("replace", "add", "toggle"):
        raise ValueError(f"mode: expected replace, add or toggle, got {mode!r}")
    if mode == "replace":
        return {key: frozenset(keys) for key, keys in picked.items() if keys}
    out = {key: frozenset(keys) for key, keys in current.items() if keys}
    for key, keys in picked.items():
        here = out.get(key, frozenset())
        joined = here | frozenset(keys) if mode == "add" else here ^ frozenset(keys)
        if joined:
            out[key] = joined
        else:
            out.pop(key, None)
    return out
