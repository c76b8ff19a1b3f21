"""The orientation codec: one ``Kind`` per mode of ``core.orientation.ORIENTATION_MODES``.

Every mode may carry a ``bank`` track (degrees about the local forward axis), read and written
here for all of them; ``null`` or no field means no bank. The context of a read is what the scene
knows: whether the object has a path (frenet and rotation-minimizing need one) and the names of
the objects (a look-at target by name must exist); ``orientation_from_dict`` knows neither and
checks neither.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from core.orientation import (
    KEY_METHODS,
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    OrientationMode,
    PathOrientation,
)
from core.scene_io.checks import Problems, Reader, Where, show
from core.scene_io.kinds import Build, Kind, KindTable
from core.scene_io.tracks import read_track, write_track

__all__ = [
    "ORIENTATIONS",
    "Scope",
    "orientation_from_dict",
    "orientation_to_dict",
    "read_orientation",
    "write_orientation",
]

_ZERO_QUATERNION = "the zero quaternion is not a rotation"
_ZERO_UP = "the zero vector has no direction"


@dataclass(frozen=True)
class Scope:
    """What the scene tells an orientation's read: has_path (None: unknown, not checked) and
    the object names (None: not checked)."""

    has_path: bool | None = None
    names: Mapping[str, Any] | None = None


_Read = Callable[[Reader, Mapping[str, Any], Where, Scope, Any], "Build | None"]


def _with_bank(read: _Read) -> Callable[[Reader, Mapping[str, Any], Where, Any], Build | None]:
    """A kind's read that first reads the shared bank track and passes it on."""

    def reading(reader: Reader, data: Mapping[str, Any], where: Where, scope: Any) -> Build | None:
        bank = None
        if data.get("bank") is not None:
            bank = read_track(reader, data["bank"], (*where, "bank"))
        return read(reader, data, where, scope or Scope(), bank)

    return reading


def _read_fixed(
    reader: Reader, data: Mapping[str, Any], where: Where, scope: Scope, bank: Any
) -> Build:
    q = None
    if "quaternion" in data:
        q = reader.vector(
            data["quaternion"],
            (*where, "quaternion"),
            4,
            "4 finite numbers (w, x, y, z)",
            _ZERO_QUATERNION,
        )
    return Build(FixedOrientation, (q, bank))


def _write_fixed(mode: Any, problems: Problems, where: Where, context: Any) -> dict[str, Any]:
    return {"quaternion": mode.quaternion.as_array().tolist()}


def _read_keys(
    reader: Reader, data: Mapping[str, Any], where: Where, scope: Scope, bank: Any
) -> Build:
    frames = rows = None
    if "frames" in data:
        frames = reader.numbers(data["frames"], (*where, "frames"), what="frames", min_count=1)
    if frames is not None:
        keys = frames
        reader.each(
            np.flatnonzero(np.diff(keys) <= 0.0).tolist(),
            lambda i: (
                (*where, "frames", i + 1),
                f"expected increasing frames, got {show(float(keys[i + 1]))} after "
                f"{show(float(keys[i]))}",
            ),
        )
    if "quaternions" in data:
        count = None if frames is None else int(frames.size)
        rows = reader.rows(
            data["quaternions"], (*where, "quaternions"), 4, "quaternions [w, x, y, z]", count=count
        )
        if rows is not None:
            reader.each(
                np.flatnonzero(~np.any(rows, axis=1)).tolist(),
                lambda i: ((*where, "quaternions", i), _ZERO_QUATERNION),
            )
    method = data.get("method", "slerp")
    if "method" in data:
        method = reader.choice(method, (*where, "method"), KEY_METHODS, "key method")
    return Build(KeyedOrientation, (frames, rows, method, bank))


def _write_keys(mode: Any, problems: Problems, where: Where, context: Any) -> dict[str, Any]:
    return {
        "frames": mode.frames.tolist(),
        "quaternions": mode.quaternions.tolist(),
        "method": mode.method,
    }


def _path_mode(name: str) -> Kind:
    """frenet or rotation-minimizing: forward along the path, an optional up vector."""

    def read(
        reader: Reader, data: Mapping[str, Any], where: Where, scope: Scope, bank: Any
    ) -> Build:
        up = None
        if data.get("up") is not None:
            up = reader.vector(data["up"], (*where, "up"), 3, nonzero=_ZERO_UP)
        if scope.has_path is False:
            reader.problem((*where, "mode"), f"{show(name)} needs a path; the object has none")
        return Build(PathOrientation, (name, up, bank))

    def write(mode: Any, problems: Problems, where: Where, context: Any) -> dict[str, Any]:
        return {} if mode.up is None else {"up": mode.up.tolist()}

    return Kind(
        name,
        PathOrientation,
        (),
        _with_bank(read),
        write,
        ("up",),
        writes=lambda mode: isinstance(mode, PathOrientation) and mode.mode == name,
    )


def _read_look_at(
    reader: Reader, data: Mapping[str, Any], where: Where, scope: Scope, bank: Any
) -> Build:
    target: Any = data.get("target")
    if isinstance(target, str) and target:
        if scope.names is not None and target not in scope.names:
            reader.problem((*where, "target"), f"no object named {show(target)}")
    elif "target" in data:
        target = reader.vector(target, (*where, "target"), 3, "an object name or 3 finite numbers")
    up: Any = np.array([0.0, 1.0, 0.0])
    if "up" in data:
        up = reader.vector(data["up"], (*where, "up"), 3, nonzero=_ZERO_UP)
    return Build(LookAtOrientation, (target, up, bank))


def _write_look_at(mode: Any, problems: Problems, where: Where, context: Any) -> dict[str, Any]:
    target = mode.target
    return {
        "target": target if isinstance(target, str) else target.tolist(),
        "up": mode.up.tolist(),
    }


ORIENTATIONS = KindTable(
    "mode",
    "orientation mode",
    "an orientation object",
    [
        Kind("fixed", FixedOrientation, ("quaternion",), _with_bank(_read_fixed), _write_fixed),
        Kind(
            "keys",
            KeyedOrientation,
            ("frames", "quaternions"),
            _with_bank(_read_keys),
            _write_keys,
            ("method",),
        ),
        _path_mode("frenet"),
        _path_mode("rotation-minimizing"),
        Kind(
            "look-at",
            LookAtOrientation,
            ("target",),
            _with_bank(_read_look_at),
            _write_look_at,
            ("up",),
        ),
    ],
    shared=("bank",),
)
"""The orientation modes, in ``ORIENTATION_MODES`` order; a read's context is a ``Scope``."""


def read_orientation(
    reader: Reader, data: Any, where: Where, scope: Scope | None = None
) -> OrientationMode | None:
    """An orientation mode (with its bank), or None with every problem recorded."""
    mode: OrientationMode | None = ORIENTATIONS.read(reader, data, where, scope or Scope())
    return mode


def write_orientation(mode: Any, problems: Problems, where: Where) -> dict[str, Any] | None:
    """The file form of an orientation mode: {"mode", its fields…, "bank" if it has one}."""
    out = ORIENTATIONS.write(mode, problems, where)
    bank = getattr(mode, "bank", None)
    if out is None or bank is None:
        return out
    track = write_track(bank, problems, (*where, "bank"))
    return None if track is None else {**out, "bank": track}


def orientation_to_dict(mode: Any) -> dict[str, Any]:
    """The file form of an orientation mode; a ``SceneFileError`` if it cannot be stored."""
    problems = Problems()
    out = write_orientation(mode, problems, ())
    result: dict[str, Any] = problems.result(out)
    return result


def orientation_from_dict(data: Any) -> OrientationMode:
    """An orientation mode from its file form, or a ``SceneFileError`` naming each problem
    (without a scene, a look-at target name and the need of a path are not checked)."""
    reader = Reader()
    mode = read_orientation(reader, data, ())
    result: OrientationMode = reader.result(mode)
    return result
