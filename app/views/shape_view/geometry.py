"""The shape view's edits and measures, Qt-free: each edit returns new ``ShapeKeys``.

Point indices of a key are the file's (``correspondences`` name them), so an edit that inserts or
removes a point renumbers the hints that name later points of that key, in the pair before it
(its second column) and the pair after it (its first); a hint on a removed point goes. Adding a
key between two others drops the hints of the pair it splits (they paired other outlines).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from core.shape import Shape, ShapeKeys

__all__ = [
    "HINT_COLOURS",
    "Pairs",
    "edge_at",
    "hint_colour",
    "inserted_point",
    "moved_point",
    "removed_key",
    "removed_point",
    "toggled_hint",
    "with_key",
]

Pairs = list[list[list[int]]]
"""The correspondences as lists: per key pair, its [i, j] hints."""

HINT_COLOURS = ("#ff6b6b", "#ffd93d", "#6bcB77", "#4d96ff", "#c77dff", "#ff9f45", "#2ec4b6")
"""Shape hints are numbered and coloured in turn (as Flash's shape hints)."""


def hint_colour(number: int) -> str:
    """The colour of hint number (0-based)."""
    return HINT_COLOURS[number % len(HINT_COLOURS)]


def _pairs(keys: ShapeKeys) -> Pairs:
    return [[list(pair) for pair in anchors] for anchors in keys.correspondences]


def _rebuilt(
    keys: ShapeKeys, frames: Any, shapes: list[Shape], pairs: Pairs | None = None
) -> ShapeKeys:
    """New keys like keys (interpolation, and the point count asked for while the hints leave
    room for it)."""
    hints = _pairs(keys) if pairs is None else pairs
    count = keys.requested_count
    if count is not None and count < max(len(h) + 2 for h in [*hints, []]):
        count = None
    return ShapeKeys(frames, shapes, hints, keys.interpolation, count)


def with_key(
    keys: ShapeKeys | None,
    frame: float,
    points: ArrayLike,
    closed: bool,
    interpolation: str = "intrinsic",
) -> ShapeKeys:
    """keys with a key shape at frame (replacing one there; the hints of a replaced key or of a
    split pair are dropped); None: the first key, with the given interpolation."""
    shape = Shape(points, closed)
    if keys is None:
        return ShapeKeys([frame], [shape], [], interpolation)
    frames = keys.frames.tolist()
    shapes = list(keys.shapes)
    pairs = _pairs(keys)
    if frame in frames:
        k = frames.index(frame)
        shapes[k] = shape
        if k > 0:
            pairs[k - 1] = []
        if k < len(pairs):
            pairs[k] = []
        return _rebuilt(keys, frames, shapes, pairs)
    k = int(np.searchsorted(keys.frames, frame))
    frames.insert(k, frame)
    shapes.insert(k, shape)
    if 0 < k < len(shapes) - 1:
        pairs[k - 1 : k] = [[], []]  # the pair the new key splits
    elif k == 0:
        pairs.insert(0, [])
    else:
        pairs.append([])
    return _rebuilt(keys, frames, shapes, pairs)


def removed_key(keys: ShapeKeys, k: int) -> ShapeKeys | None:
    """keys without key k (None when it was the only one); the hints next to it go."""
    if len(keys.shapes) == 1:
        return None
    frames = np.delete(keys.frames, k)
    shapes = [s for n, s in enumerate(keys.shapes) if n != k]
    pairs = _pairs(keys)
    if k == 0:
        del pairs[0]
    elif k == len(keys.shapes) - 1:
        del pairs[-1]
    else:
        pairs[k - 1 : k + 1] = [[]]
    return _rebuilt(keys, frames, shapes, pairs)


def moved_point(keys: ShapeKeys, k: int, i: int, point: ArrayLike) -> ShapeKeys:
    """keys with point i of key k at point (the view's 2 coordinates; a 3-D key keeps its z)."""
    shape = keys.shapes[k]
    points = shape.points.copy()
    given = np.asarray(point, dtype=np.float64)
    points[i, : given.shape[0]] = given
    shapes = list(keys.shapes)
    shapes[k] = Shape(points, shape.closed)
    return _rebuilt(keys, keys.frames, shapes)


def _renumbered(pairs: Pairs, k: int, change: Any) -> Pairs:
    """The hints with key k's indices passed through change(i) (None: the hint goes)."""
    out: Pairs = []
    for n, anchors in enumerate(pairs):
        kept = []
        for i, j in anchors:
            if n == k:
                i = change(i)
            if n == k - 1:
                j = change(j)
            if i is not None and j is not None:
                kept.append([i, j])
        out.append(kept)
    return out


def inserted_point(keys: ShapeKeys, k: int, i: int, point: ArrayLike) -> ShapeKeys:
    """keys with a new point i in key k (before the old point i), hints renumbered."""
    shape = keys.shapes[k]
    given = np.asarray(point, dtype=np.float64)
    row = np.zeros(shape.dim)
    row[: given.shape[0]] = given
    if shape.dim > given.shape[0]:  # a 3-D key: the new point takes its neighbours' depth
        row[given.shape[0] :] = shape.points[i - 1, given.shape[0] :]
    points = np.insert(shape.points, i, row, axis=0)
    shapes = list(keys.shapes)
    shapes[k] = Shape(points, shape.closed)
    pairs = _renumbered(_pairs(keys), k, lambda n: n + 1 if n >= i else n)
    return _rebuilt(keys, keys.frames, shapes, pairs)


def removed_point(keys: ShapeKeys, k: int, i: int) -> ShapeKeys:
    """keys without point i of key k (a hint on it goes, later ones are renumbered)."""
    shape = keys.shapes[k]
    shapes = list(keys.shapes)
    shapes[k] = Shape(np.delete(shape.points, i, axis=0), shape.closed)
    pairs = _renumbered(_pairs(keys), k, lambda n: None if n == i else n - 1 if n > i else n)
    return _rebuilt(keys, keys.frames, shapes, pairs)


def toggled_hint(keys: ShapeKeys, k: int, i: int, j: int) -> ShapeKeys:
    """keys with the hint [i, j] between key k and k+1 removed if it is there, else added
    (replacing hints that already used point i or point j)."""
    pairs = _pairs(keys)
    if [i, j] in pairs[k]:
        pairs[k].remove([i, j])
    else:
        pairs[k] = [pair for pair in pairs[k] if pair[0] != i and pair[1] != j] + [[i, j]]
    return _rebuilt(keys, keys.frames, list(keys.shapes), pairs)


def edge_at(points: ArrayLike, closed: bool, at: ArrayLike) -> tuple[int, float]:
    """(where a point inserted on the outline edge nearest to at goes, its distance): the index
    after the edge's first point, and the distance from at to that edge."""
    p = np.asarray(points, dtype=np.float64)[:, :2]
    q = np.asarray(at, dtype=np.float64)[:2]
    ring = np.vstack([p, p[:1]]) if closed else p
    a, b = ring[:-1], ring[1:]
    span = b - a
    length2 = np.einsum("ed,ed->e", span, span)
    t = np.divide(
        np.einsum("ed,ed->e", q - a, span), length2, out=np.zeros(len(a)), where=length2 > 0
    )
    nearest = a + np.clip(t, 0.0, 1.0)[:, np.newaxis] * span
    gaps = np.linalg.norm(nearest - q, axis=1)
    edge = int(np.argmin(gaps))
    return edge + 1, float(gaps[edge])
