"""Edit records: what an edit of a track or a path did, so nobody has to diff to find out.

Every editing method of ``core.track.Track`` returns a ``TrackEdit``; the path edits of
``core.paths`` return the new path with a ``PathEdit``. A record is small and frozen. It says
where each old key (or point) went, which keys are new, which changed, and for a track the frames
whose values may differ. An edit of the scene's set of objects (add, delete, rename, re-parent,
reorder: ``core.organise``) returns a ``SceneEdit``. Editors remap a selection by key index with
``remap`` and repaint only ``span``; records compose (``then``) and invert (``inverse``), so a
drag that restores its before-state and re-applies the total change on every step still reports
the step's change.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from core.validate import sorted_distinct

__all__ = [
    "MOTION_PARTS",
    "OBJECT_PARTS",
    "ObjectEdit",
    "PathEdit",
    "SceneEdit",
    "TrackEdit",
    "union_span",
]

IndexArray = NDArray[np.intp]
Span = tuple[float, float]
EVERYWHERE: Span = (-math.inf, math.inf)


def _frozen_indices(values: Any) -> IndexArray:
    array = np.array(values, dtype=np.intp).reshape(-1)
    array.flags.writeable = False
    return array


def _sorted_unique(values: Any) -> IndexArray:
    return _frozen_indices(sorted_distinct(np.asarray(values, dtype=np.intp).reshape(-1)))


def union_span(a: Span | None, b: Span | None) -> Span | None:
    """The smallest frame interval holding both (None: nothing changed)."""
    if a is None:
        return b
    if b is None:
        return a
    return (min(a[0], b[0]), max(a[1], b[1]))


def _increasing(rows: IndexArray) -> bool:
    return rows.size < 2 or bool(np.all(rows[1:] > rows[:-1]))


def _union(a: IndexArray, b: IndexArray) -> IndexArray:
    """``np.union1d``, without its hash or full sort in the usual case of increasing index
    arrays (equal ones, one empty, or a linear merge of two sorted runs)."""
    if not (_increasing(a) and _increasing(b)):
        return np.union1d(a, b)
    if b.size == 0 or (a.size == b.size and np.array_equal(a, b)):
        return a
    if a.size == 0:
        return b
    merged = np.concatenate([a, b])
    merged.sort(kind="stable")  # two sorted runs: a merge
    keep = np.ones(merged.size, dtype=bool)
    keep[1:] = merged[1:] != merged[:-1]
    return merged[keep]


def _difference(a: IndexArray, b: IndexArray) -> IndexArray:
    """``np.setdiff1d``, at once when nothing is taken away from an increasing array."""
    if b.size == 0 and _increasing(a):
        return a
    return np.setdiff1d(a, b)


def _mapped(index_map: IndexArray, rows: IndexArray) -> IndexArray:
    """The new indices of old rows that survive."""
    if rows.size == 0:
        return rows
    new = index_map[rows]
    return new[new >= 0]


def _inverse_map(index_map: IndexArray, count: int) -> IndexArray:
    out = np.full(count, -1, dtype=np.intp)
    kept = np.flatnonzero(index_map >= 0)
    out[index_map[kept]] = kept
    return out


@dataclass(frozen=True, eq=False)
class TrackEdit:
    """What one edit did to a track's keys (indices are key indices).

    ``index_map[old]`` is the key's index after the edit, −1 if it was removed; ``added`` are the
    new indices of keys that did not exist before, ``changed`` those of surviving keys whose data
    (frame, value, handles, modes, parameters) differ; ``targets`` the keys the edit was asked to
    act on, after it (the moved, inserted, pasted or re-moded keys: what a selection follows).
    ``span`` is the frame interval outside which the curve is unchanged (±inf for the
    extrapolated ends, everywhere for cycles), or None when no value changed. An edit that keeps
    every key in place stores no map (``mapping`` None), so a record of a long track stays small.
    """

    mapping: IndexArray | None
    old_count: int
    count: int
    added: IndexArray
    changed: IndexArray
    targets: IndexArray
    span: Span | None

    @classmethod
    def make(
        cls,
        index_map: Any,
        count: int,
        added: Any = (),
        changed: Any = (),
        targets: Any = (),
        span: Span | None = None,
    ) -> TrackEdit:
        """A record from plain sequences (sorted and frozen here); index_map None: every key kept
        in place."""
        mapping: IndexArray | None
        if index_map is None:
            mapping, old_count = None, int(count)
        else:
            mapping = _frozen_indices(index_map)
            old_count = int(mapping.size)
            if old_count == int(count) and bool(np.all(mapping == np.arange(old_count))):
                mapping = None
        return cls(
            mapping,
            old_count,
            int(count),
            _sorted_unique(added),
            _sorted_unique(changed),
            _sorted_unique(targets),
            None if span is None else (float(span[0]), float(span[1])),
        )

    @classmethod
    def unchanged(cls, count: int) -> TrackEdit:
        """The record of an edit that changed nothing."""
        return cls.make(None, count)

    @classmethod
    def replaced(cls, old_count: int, count: int, targets: Any = ()) -> TrackEdit:
        """Every key replaced (a restore, a rebuild, a new track): nothing is known to be kept."""
        return cls.make(
            np.full(old_count, -1), count, added=np.arange(count), targets=targets, span=EVERYWHERE
        )

    @property
    def target(self) -> int:
        """The one key the edit acted on (the key ``insert_key`` made or updated)."""
        if self.targets.size != 1:
            raise ValueError(f"targets: expected one key, the edit acted on {self.targets.size}")
        return int(self.targets[0])

    @property
    def index_map(self) -> IndexArray:
        """Old key index → new key index (−1: removed), read-only."""
        if self.mapping is not None:
            return self.mapping
        identity = np.arange(self.count, dtype=np.intp)
        identity.flags.writeable = False
        return identity

    @property
    def removed(self) -> IndexArray:
        """Old indices of the keys the edit removed."""
        if self.mapping is None:
            return np.empty(0, dtype=np.intp)
        return np.flatnonzero(self.mapping < 0)

    @property
    def touched(self) -> IndexArray:
        """New indices of every key that is new or changed."""
        return _union(self.added, self.changed)

    @property
    def is_identity(self) -> bool:
        """Whether the edit changed nothing at all."""
        return (
            self.mapping is None
            and self.added.size == 0
            and self.changed.size == 0
            and self.span is None
        )

    def remap(self, keys: Iterable[int]) -> frozenset[int]:
        """Old key indices → their indices after the edit (removed keys are dropped)."""
        if isinstance(keys, set | frozenset | list | tuple):
            rows = np.fromiter(keys, dtype=np.intp, count=len(keys))
        else:
            rows = np.fromiter((int(i) for i in keys), dtype=np.intp)
        kept = rows[(rows >= 0) & (rows < self.old_count)]
        if self.mapping is None:
            if isinstance(keys, frozenset) and kept.size == rows.size:
                return keys  # every key kept where it was (a long selection is not rebuilt)
            return frozenset(kept.tolist())
        return frozenset(_mapped(self.mapping, kept).tolist())

    def then(self, later: TrackEdit) -> TrackEdit:
        """This edit followed by ``later`` (which starts from this edit's result), as one."""
        if later.old_count != self.count:
            raise ValueError(
                f"later: starts from {later.old_count} keys, this edit leaves {self.count}"
            )
        if self.mapping is None:
            index_map = later.mapping
        elif later.mapping is None:
            index_map = self.mapping
        elif later.mapping.size == 0:  # this edit left no keys: nothing of before survives
            index_map = np.full_like(self.mapping, -1)
        else:
            index_map = np.where(self.mapping >= 0, later.mapping[np.maximum(self.mapping, 0)], -1)
        added = _union(later.added, _mapped(later.index_map, self.added))
        changed = _difference(_union(later.changed, _mapped(later.index_map, self.changed)), added)
        targets = _union(later.targets, _mapped(later.index_map, self.targets))
        return TrackEdit.make(
            index_map,
            later.count,
            added,
            changed,
            targets,
            union_span(self.span, later.span),
        )

    def inverse(self) -> TrackEdit:
        """The edit that undoes this one (keys removed here come back as added)."""
        if self.mapping is None:
            return TrackEdit(
                None, self.count, self.count, self.added, self.changed, self.targets, self.span
            )
        back = _inverse_map(self.mapping, self.count)
        return TrackEdit.make(
            back,
            self.old_count,
            added=self.removed,
            changed=_mapped(back, self.changed),
            targets=_mapped(back, self.targets),
            span=self.span,
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, TrackEdit):
            return NotImplemented
        return (
            (self.old_count, self.count) == (other.old_count, other.count)
            and self.span == other.span
            and all(
                np.array_equal(a, b)
                for a, b in (
                    (self.index_map, other.index_map),
                    (self.added, other.added),
                    (self.changed, other.changed),
                    (self.targets, other.targets),
                )
            )
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"TrackEdit(keys {self.old_count}→{self.count}, added={self.added.tolist()}, "
            f"removed={self.removed.tolist()}, changed={self.changed.tolist()}, "
            f"targets={self.targets.tolist()}, span={self.span})"
        )


@dataclass(frozen=True, eq=False)
class PathEdit:
    """What one edit did to a path's points and joints.

    ``point_map[old]`` is an old control point's index in the new path (−1: removed);
    ``joint_map[old]`` likewise for joints (the points between segments, u = 0, 1, …), which
    position-time pairs are attached to; ``changed`` are the new indices of points that moved or
    are new; ``points`` and ``joints`` the new path's counts.
    """

    point_map: IndexArray
    joint_map: IndexArray
    changed: IndexArray
    points: int
    joints: int

    @classmethod
    def make(
        cls, point_map: Any, joint_map: Any, changed: Any, points: int, joints: int
    ) -> PathEdit:
        """A record from plain sequences (frozen here)."""
        return cls(
            _frozen_indices(point_map),
            _frozen_indices(joint_map),
            _sorted_unique(changed),
            int(points),
            int(joints),
        )

    @classmethod
    def unchanged(cls, points: int, joints: int) -> PathEdit:
        """The record of an edit that moved nothing."""
        return cls.make(np.arange(points), np.arange(joints), (), points, joints)

    @property
    def joints_kept(self) -> bool:
        """Whether every joint stayed where it was (no joint added, removed or renumbered)."""
        return self.joints == self.joint_map.size and bool(
            np.all(self.joint_map == np.arange(self.joint_map.size))
        )

    def remap(self, points: Iterable[int]) -> frozenset[int]:
        """Old point indices → their indices after the edit (removed points are dropped)."""
        rows = np.fromiter((int(i) for i in points), dtype=np.intp)
        rows = rows[(rows >= 0) & (rows < self.point_map.size)]
        return frozenset(_mapped(self.point_map, rows).tolist())

    def then(self, later: PathEdit) -> PathEdit:
        """This edit followed by ``later`` (which starts from this edit's result), as one."""
        if later.point_map.size != self.points or later.joint_map.size != self.joints:
            raise ValueError(
                f"later: starts from {later.point_map.size} points, this edit leaves {self.points}"
            )
        points = np.where(self.point_map >= 0, later.point_map[np.maximum(self.point_map, 0)], -1)
        joints = np.where(self.joint_map >= 0, later.joint_map[np.maximum(self.joint_map, 0)], -1)
        changed = np.union1d(later.changed, _mapped(later.point_map, self.changed))
        return PathEdit.make(points, joints, changed, later.points, later.joints)

    def inverse(self) -> PathEdit:
        """The edit that undoes this one (points removed here come back as changed)."""
        back = _inverse_map(self.point_map, self.points)
        changed = np.union1d(_mapped(back, self.changed), np.flatnonzero(self.point_map < 0))
        return PathEdit.make(
            back,
            _inverse_map(self.joint_map, self.joints),
            changed,
            self.point_map.size,
            self.joint_map.size,
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, PathEdit):
            return NotImplemented
        return (self.points, self.joints) == (other.points, other.joints) and all(
            np.array_equal(a, b)
            for a, b in (
                (self.point_map, other.point_map),
                (self.joint_map, other.joint_map),
                (self.changed, other.changed),
            )
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"PathEdit(points={self.point_map.tolist()}, joints={self.joint_map.tolist()}, "
            f"changed={self.changed.tolist()})"
        )


OBJECT_PARTS = (
    "keys", "channels", "path", "timing", "orientation", "scale", "fov", "parent", "shape",
    "look",
)  # fmt: skip
"""What an object edit can change: the keys of existing tracks, the set of channels, the path, its
timing, the orientation, the scale, a camera's field of view, the parent, the key shapes, and how
it is drawn (colour, model, size; a camera's near and far clip)."""
MOTION_PARTS = frozenset({"path", "timing"})
"""The ``OBJECT_PARTS`` of an object's motion: an edit of only these (a path drag's step, a
retiming) leaves the rest of the object as it was, so a view refreshes its motion alone."""


@dataclass(frozen=True, eq=False)
class ObjectEdit:
    """What one edit changed on a scene object: which ``OBJECT_PARTS``, and records of the pieces.

    ``tracks`` maps each touched channel to its ``TrackEdit`` (a track added or removed: a
    ``TrackEdit.replaced`` from or to 0 keys, with "channels" in parts); ``path`` is the
    ``PathEdit`` of a point edit (None when the path was replaced whole, or not changed).
    """

    parts: frozenset[str]
    tracks: Mapping[str, TrackEdit]
    path: PathEdit | None = None

    @classmethod
    def make(
        cls,
        parts: Iterable[str],
        tracks: Mapping[str, TrackEdit] | None = None,
        path: PathEdit | None = None,
    ) -> ObjectEdit:
        """A record of the given parts (checked against ``OBJECT_PARTS``)."""
        chosen = frozenset(parts)
        unknown = sorted(chosen - set(OBJECT_PARTS))
        if unknown:
            raise ValueError(f"parts: unknown part {unknown[0]!r} (expected {OBJECT_PARTS})")
        return cls(chosen, MappingProxyType(dict(tracks or {})), path)

    @classmethod
    def keys(cls, channel: str, record: TrackEdit) -> ObjectEdit:
        """The keys of one track changed as ``record`` says."""
        return cls.make(("keys",), {channel: record})

    def then(self, later: ObjectEdit) -> ObjectEdit:
        """This edit followed by ``later``, as one (records of a piece compose where they meet;
        a piece replaced whole stays replaced)."""
        tracks = dict(self.tracks)
        for channel, record in later.tracks.items():
            earlier = tracks.get(channel)
            if earlier is not None and earlier.count == record.old_count:
                record = earlier.then(record)
            tracks[channel] = record
        path: PathEdit | None
        if "path" not in later.parts:
            path = self.path
        elif "path" not in self.parts:
            path = later.path
        elif self.path is not None and later.path is not None:
            path = self.path.then(later.path)
        else:
            path = None
        return ObjectEdit.make(self.parts | later.parts, tracks, path)

    def inverse(self) -> ObjectEdit:
        """The edit that undoes this one."""
        tracks = {channel: record.inverse() for channel, record in self.tracks.items()}
        path = None if self.path is None else self.path.inverse()
        return ObjectEdit.make(self.parts, tracks, path)

    def __repr__(self) -> str:
        parts = ", ".join(p for p in OBJECT_PARTS if p in self.parts)
        return f"ObjectEdit({parts}; tracks={dict(self.tracks)}, path={self.path})"


@dataclass(frozen=True, eq=False)
class SceneEdit:
    """What an edit of the scene's objects did: the names ``added`` and ``removed``, the objects
    ``renamed`` (old → new name), whether the order of the objects changed, and ``objects``: the
    ``ObjectEdit`` of every name the edit touched (an added, removed or renamed object — under its
    old and its new name — with every part; a child re-parented with "parent"; an object whose
    look-at target was renamed with "orientation", one whose expressions read it with
    "channels")."""

    added: tuple[str, ...] = ()
    removed: tuple[str, ...] = ()
    renamed: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    reordered: bool = False
    objects: Mapping[str, ObjectEdit] = field(default_factory=lambda: MappingProxyType({}))

    @classmethod
    def make(
        cls,
        added: Iterable[str] = (),
        removed: Iterable[str] = (),
        renamed: Mapping[str, str] | None = None,
        reordered: bool = False,
        objects: Mapping[str, ObjectEdit] | None = None,
    ) -> SceneEdit:
        """A record; added, removed and the renamed ones get an every-part ``ObjectEdit``."""
        names = dict(renamed or {})
        edits = dict(objects or {})
        everything = ObjectEdit.make(OBJECT_PARTS)
        for name in (*added, *removed, *names, *names.values()):
            edits[name] = everything
        return cls(
            tuple(added), tuple(removed), MappingProxyType(names), bool(reordered),
            MappingProxyType(edits),
        )  # fmt: skip

    @property
    def is_identity(self) -> bool:
        """Whether the edit changed nothing."""
        return not (self.added or self.removed or self.renamed or self.reordered or self.objects)

    def rename(self, name: str) -> str | None:
        """What the object called name (before the edit) is called after it (None: removed)."""
        if name in self.removed:
            return None
        return self.renamed.get(name, name)

    def inverse(self) -> SceneEdit:
        """The edit that undoes this one."""
        return SceneEdit(
            self.removed,
            self.added,
            MappingProxyType({new: old for old, new in self.renamed.items()}),
            self.reordered,
            MappingProxyType({name: edit.inverse() for name, edit in self.objects.items()}),
        )

    def __repr__(self) -> str:
        return (
            f"SceneEdit(added={list(self.added)}, removed={list(self.removed)}, "
            f"renamed={dict(self.renamed)}, reordered={self.reordered}, "
            f"objects={sorted(self.objects)})"
        )
