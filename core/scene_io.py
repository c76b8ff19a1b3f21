"""Scene files: versioned JSON, validated in full on load, written atomically and losslessly.

The format is described for people in ``docs/scene-format.md`` and for tools by the JSON Schema
``resources/schema/inbetweener-scene-1.schema.json``: one JSON object ``{"format":
"inbetweener-scene", "version": 1, "fps", "frame_range", "objects": [...], "camera": {...}}``.
Objects are a list in order, each with a unique "name"; parents and look-at targets refer to
names. Tracks are stored as COLUMNS (``frames``, ``values``, optional ``left``/``right`` handles,
per-key names and parameters, a column of identical entries stored once), which the standard
library parses at several million numbers per second.

Loading (``load_scene``, ``scene_from_dict``, ``scene_from_json``) is a pure function: it reads,
validates everything it can and either returns a new ``Scene`` or raises ``SceneFileError`` with
every problem found as (JSON path, reason), e.g. ``objects[2].path.points[5]: expected 3 finite
numbers, got "abc"``. A file newer than ``FORMAT_VERSION`` or of another format is refused before
anything else is read. ``validate_file`` returns the problems instead of raising (for the CLI).

Saving (``save_scene``) writes a temporary file in the target's folder, flushes and fsyncs it,
renames it over the target with ``os.replace`` and fsyncs the folder: the old file survives any
failure, and the temporary file is removed. Floats are written with ``repr`` (shortest exact form),
so a save/load round trip gives bit-identical numbers.

Paths built by ``make_path`` (a ``SplinePath``, or a ``Bezier``) remember their kind and points and
are saved as such; a plain ``PiecewiseCubic`` built by a script is saved exactly as kind "cubic"
with its coefficients.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import re
import secrets
import stat
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from itertools import chain, pairwise
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from core.bezier import Bezier
from core.cubic import PiecewiseCubic
from core.curve import Curve, FloatArray
from core.easing import EASING_DIRECTIONS, EASING_FAMILIES
from core.handles import TANGENT_MODES
from core.orientation import (
    ORIENTATION_MODES,
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    OrientationMode,
    PathOrientation,
)
from core.paths import PATH_KINDS, SplinePath, make_path
from core.scene import Camera, Scene, SceneObject
from core.timing import EASE_KINDS, TIMING_KINDS, EaseTiming, PairTiming, PathMotion, TrackTiming
from core.track import EXTRAPOLATIONS, INTERPOLATIONS, Track

__all__ = [
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "MAX_PROBLEMS",
    "Problem",
    "SceneFileError",
    "format_problems",
    "load_scene",
    "path_from_dict",
    "path_to_dict",
    "save_scene",
    "scene_from_dict",
    "scene_from_json",
    "scene_to_dict",
    "scene_to_json",
    "track_from_dict",
    "track_to_dict",
    "validate_file",
]

FORMAT_NAME = "inbetweener-scene"
"""The value of the "format" field of every scene file."""
FORMAT_VERSION = 1
"""The newest file version this program reads, and the one it writes."""
MAX_PROBLEMS = 100
"""At most this many problems are listed; the rest are counted in one last line."""

Problem = tuple[str, str]
"""(JSON path such as ``objects[2].path.points[5]``, reason); path "" is the whole document."""

_DEFAULT_BACK, _DEFAULT_AMPLITUDE, _DEFAULT_PERIOD = 1.70158, 0.8, 4.1
_STORED_HANDLES = ("aligned", "free")
_CHUNK = 1 << 20  # characters written per chunk when saving

# One migration per version: _MIGRATIONS[n] turns a version-n document into version n + 1.
_MIGRATIONS: dict[int, Callable[[dict[str, Any]], dict[str, Any]]] = {}

_TRACK_FIELDS = (
    "frames",
    "values",
    "interpolation",
    "tangent",
    "extrapolation",
    "back",
    "amplitude",
    "period",
    "left",
    "right",
)
_OBJECT_FIELDS = ("name", "parent", "scale", "path", "timing", "orientation", "tracks")
_SCENE_FIELDS = ("format", "version", "fps", "frame_range", "objects", "camera")


# --- errors ----------------------------------------------------------------------------------


def format_problems(problems: Iterable[Problem]) -> str:
    """One line per problem: ``path: reason`` (just the reason for the whole document)."""
    return "\n".join(f"{path}: {reason}" if path else reason for path, reason in problems)


class SceneFileError(ValueError):
    """A scene file (or dict) that cannot be read or written: every problem as (path, reason).

    ``str(error)`` has one line per problem; ``source`` is the file's name when there is one.
    """

    def __init__(self, problems: Sequence[Problem], source: str | None = None) -> None:
        self.problems: list[Problem] = list(problems)
        self.source = source
        super().__init__(format_problems(self.problems))


class _NonFinite:
    """What a NaN, Infinity or -Infinity literal parses to: the validator reports it in place."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text


class _Object(dict[str, Any]):
    """A parsed JSON object that remembers the keys it was given more than once."""

    __slots__ = ("duplicates",)

    def __init__(self, pairs: list[tuple[str, Any]]) -> None:
        super().__init__(pairs)
        self.duplicates: tuple[str, ...] = ()
        if len(self) != len(pairs):
            seen: set[str] = set()
            twice: list[str] = []
            for key, _ in pairs:
                if key in seen and key not in twice:
                    twice.append(key)
                seen.add(key)
            self.duplicates = tuple(twice)


_DECODER = json.JSONDecoder(parse_constant=_NonFinite, object_pairs_hook=_Object)
_ENCODER = json.JSONEncoder(ensure_ascii=False, allow_nan=False, separators=(", ", ": "))
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _render(path: Sequence[str | int]) -> str:
    """``objects[2].path.points[5]``; keys that are not identifiers as ``tracks["wing flap"]``."""
    out: list[str] = []
    for part in path:
        if isinstance(part, int):
            out.append(f"[{part}]")
        elif _IDENTIFIER.match(part):
            out.append(f".{part}" if out else part)
        else:
            out.append(f"[{json.dumps(part, ensure_ascii=False)}]")
    return "".join(out)


def _show(value: Any) -> str:
    """A short JSON-like rendering of a value for a message."""
    if value is None:
        return "null"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, _NonFinite):
        return value.text
    if isinstance(value, float):
        if math.isnan(value):
            return "NaN"
        if math.isinf(value):
            return "Infinity" if value > 0 else "-Infinity"
        if value.is_integer() and abs(value) < 1e15:
            return str(int(value))  # as the file most likely wrote it
        return repr(value)
    if isinstance(value, int):
        text = str(value)
        return text if len(text) <= 24 else f"{text[:10]}…({len(text)} digits)"
    if isinstance(value, str):
        text = json.dumps(value, ensure_ascii=False)
        return text if len(text) <= 42 else text[:40] + '…"'
    if isinstance(value, list):
        if len(value) <= 8 and not any(isinstance(x, list | Mapping) for x in value):
            text = "[" + ", ".join(map(_show, value)) + "]"
        else:
            try:
                text = json.dumps(value, ensure_ascii=False)
            except (TypeError, ValueError):
                text = ""
        if text and len(text) <= 42:
            return text
        return f"a list of {len(value)} items"
    if isinstance(value, Mapping):
        return "an object"
    return repr(value)


def _is_number(value: Any) -> bool:
    return type(value) is float or type(value) is int


def _choices(names: Iterable[str]) -> str:
    return ", ".join(names)


def _interpolation_choices() -> str:
    directions = ", ".join(f"FAMILY-{d}" for d in EASING_DIRECTIONS)
    return (
        f"constant, linear, bezier or {directions} with FAMILY one of {_choices(EASING_FAMILIES)}"
    )


# --- paths -----------------------------------------------------------------------------------


def path_to_dict(curve: Any) -> dict[str, Any]:
    """The file form of a path: {"kind", "points", ...}; a plain PiecewiseCubic as kind "cubic"."""
    if isinstance(curve, SplinePath):
        out: dict[str, Any] = {"kind": curve.kind, "points": curve.points.tolist()}
        if curve.tangents is not None:
            out["tangents"] = curve.tangents.tolist()
        if curve.kind == "catmull-rom":
            out["alpha"] = curve.alpha
        return out
    if isinstance(curve, Bezier):
        return {"kind": "bezier", "points": curve.control_points.tolist()}
    if isinstance(curve, PiecewiseCubic):
        return {"kind": "cubic", "coefficients": curve.coefficients.tolist()}
    raise ValueError(
        f"path: cannot store a {type(curve).__name__} path (expected a SplinePath, Bezier or "
        "PiecewiseCubic)"
    )


def path_from_dict(data: Any) -> Curve:
    """A path from its file form (``path_to_dict``), or a ``SceneFileError`` naming each problem."""
    reader = _Reader()
    curve = reader.path(data, ())
    return reader.result(curve)


# --- tracks ----------------------------------------------------------------------------------


def _same_bits(column: FloatArray) -> bool:
    """Whether every entry has the first one's exact bits (so -0.0 and 0.0 differ)."""
    bits = column.view(np.int64)
    return bool(np.all(bits == bits[0]))


def _compact_names(names: Sequence[str]) -> str | list[str]:
    first = names[0]
    return first if names.count(first) == len(names) else list(names)


def track_to_dict(track: Any) -> dict[str, Any]:
    """The file form of a track: columns, each stored once when all its entries are the same.

    back, amplitude and period are left out when every key has Blender's default; handles are
    written only when some key is aligned or free (the only modes that read stored handles), flat
    as [frame0, value0, frame1, value1, ...]: a third faster to parse than [[frame, value], ...]
    (which is read too).
    """
    if not isinstance(track, Track):
        to_columns = getattr(track, "to_columns", None)
        if not callable(to_columns):
            raise ValueError(f"track: cannot store a {type(track).__name__} (no to_columns())")
        track = Track.from_columns(to_columns())
    out: dict[str, Any] = {
        "frames": track.frames.tolist(),
        "values": track.values.tolist(),
        "interpolation": _compact_names(track.interpolations),
        "tangent": _compact_names(track.tangents),
    }
    before, after = track.extrapolation
    out["extrapolation"] = before if before == after else [before, after]
    for name, column, default in (
        ("back", track.backs, _DEFAULT_BACK),
        ("amplitude", track.amplitudes, _DEFAULT_AMPLITUDE),
        ("period", track.periods, _DEFAULT_PERIOD),
    ):
        if not _same_bits(column):
            out[name] = column.tolist()
        elif float(column[0]).hex() != default.hex():
            out[name] = float(column[0])
    if any(mode in _STORED_HANDLES for mode in track.tangents):
        out["left"] = track.left_handles.ravel().tolist()
        out["right"] = track.right_handles.ravel().tolist()
    return out


def track_from_dict(data: Any) -> Track:
    """A track from its file form (``track_to_dict``), or a ``SceneFileError`` naming each
    problem."""
    reader = _Reader()
    track = reader.track(data, ())
    return reader.result(track)


# --- writing ---------------------------------------------------------------------------------


def _timing_to_dict(timing: Any, path: Curve) -> dict[str, Any]:
    if isinstance(timing, TrackTiming):
        return {"kind": "track", "track": track_to_dict(timing.track)}
    if (
        isinstance(timing, PairTiming)
        and timing.path is not path
        and path_to_dict(timing.path) != path_to_dict(path)
    ):
        raise ValueError("timing: a pairs timing must belong to the object's own path")
    to_dict = getattr(timing, "to_dict", None)
    if not callable(to_dict):
        raise ValueError(f"timing: cannot store a {type(timing).__name__} timing (no to_dict())")
    out: dict[str, Any] = to_dict()
    return out


def _orientation_to_dict(mode: OrientationMode) -> dict[str, Any]:
    out = mode.to_dict()
    out.pop("bank", None)
    if out.get("up", 0) is None:
        del out["up"]
    if mode.bank is not None:
        out["bank"] = track_to_dict(mode.bank)
    return out


def _written(problems: list[Problem], where: str, write: Callable[..., Any], *args: Any) -> Any:
    """write(*args), a ValueError recorded as a problem at where (its own "name: " prefix cut)."""
    try:
        return write(*args)
    except ValueError as error:
        reason = str(error)
        head, _, rest = reason.partition(": ")
        known = ("path", "timing", "track", "columns")
        problems.append((where, rest if head in known and rest else reason))
        return None


def _object_to_dict(obj: SceneObject, where: str, problems: list[Problem]) -> dict[str, Any]:
    out: dict[str, Any] = {"name": obj.name}
    if obj.parent is not None:
        out["parent"] = obj.parent
    if obj.scale != 1.0:
        out["scale"] = obj.scale
    motion = obj.position
    if motion is not None:
        if hasattr(motion, "timing"):
            out["path"] = _written(problems, f"{where}.path", path_to_dict, motion.path)
            out["timing"] = _written(
                problems, f"{where}.timing", _timing_to_dict, motion.timing, motion.path
            )
        else:
            problems.append((f"{where}.path", f"cannot store a {type(motion).__name__} position"))
    out["orientation"] = _written(
        problems, f"{where}.orientation", _orientation_to_dict, obj.orientation
    )
    if isinstance(obj, Camera):
        out["fov"] = obj.fov
    if obj.tracks:
        out["tracks"] = {
            channel: _written(
                problems, f"{where}.{_render(('tracks', channel))}", track_to_dict, track
            )
            for channel, track in obj.tracks.items()
        }
    return out


def scene_to_dict(scene: Scene) -> dict[str, Any]:
    """The scene as plain JSON types in the file layout (inverse of ``scene_from_dict``).

    What cannot be stored raises a ``SceneFileError`` naming each place, as loading does.
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene: expected a Scene, got {type(scene).__name__}")
    problems: list[Problem] = []
    objects = [
        _object_to_dict(obj, f"objects[{index}]", problems)
        for index, obj in enumerate(scene.objects.values())
    ]
    out: dict[str, Any] = {
        "format": FORMAT_NAME,
        "version": FORMAT_VERSION,
        "fps": scene.fps,
        "frame_range": list(scene.frame_range),
        "objects": objects,
    }
    if scene.camera is not None:
        out["camera"] = _object_to_dict(scene.camera, "camera", problems)
    if problems:
        raise SceneFileError(problems)
    return out


def _numeric_rows(value: list[Any]) -> bool:
    return bool(value) and isinstance(value[0], list)


def _emit(value: Any, pad: str, out: list[str]) -> None:
    """Readable JSON: objects one field per line, rows of numbers one per line, flat lists of
    numbers on one line (written by the C encoder, so large columns stay fast)."""
    if isinstance(value, Mapping) and value:
        inner = pad + "  "
        out.append("{")
        for i, (key, item) in enumerate(value.items()):
            out.append(",\n" if i else "\n")
            out.append(inner)
            out.append(_ENCODER.encode(key))
            out.append(": ")
            _emit(item, inner, out)
        out.append("\n" + pad + "}")
    elif isinstance(value, list) and value and isinstance(value[0], Mapping):
        inner = pad + "  "
        out.append("[")
        for i, item in enumerate(value):
            out.append(",\n" if i else "\n")
            out.append(inner)
            _emit(item, inner, out)
        out.append("\n" + pad + "]")
    elif isinstance(value, list) and _numeric_rows(value):
        text = _ENCODER.encode(value)
        inner = pad + "  "
        if '"' in text:
            out.append(text)
        else:
            rows = text[1:-1].replace("], [", "],\n" + inner + "[")
            out.append("[\n" + inner + rows + "\n" + pad + "]")
    else:
        out.append(_ENCODER.encode(value))


def scene_to_json(scene: Scene) -> str:
    """The scene file's text (UTF-8 JSON, readable layout, floats exact), ending in a newline."""
    out: list[str] = []
    try:
        _emit(scene_to_dict(scene), "", out)
    except ValueError as error:
        if isinstance(error, SceneFileError):
            raise
        raise SceneFileError([("", f"cannot write the scene: {error}")]) from error
    out.append("\n")
    return "".join(out)


def _encoded_chunks(text: str) -> Iterator[bytes]:
    for start in range(0, len(text), _CHUNK):
        yield text[start : start + _CHUNK].encode("utf-8")


def _fsync_directory(folder: str) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return  # a platform without directory handles (Windows): the rename is what it offers
    try:
        os.fsync(fd)
    except OSError as error:
        if error.errno not in (errno.EINVAL, errno.ENOTSUP, errno.EBADF):
            raise
    finally:
        os.close(fd)


def _write_atomic(target: str, chunks: Iterable[bytes]) -> None:
    """Write chunks to a temporary file beside target, fsync, rename over target, fsync the folder.

    On any failure the temporary file is removed and target is untouched.
    """
    folder = os.path.dirname(target) or "."
    name = os.path.basename(target)
    temporary = os.path.join(folder, f".{name}.{secrets.token_hex(6)}.tmp")
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    fd = os.open(temporary, flags, 0o666)  # the umask applies, as for any new file
    try:
        with os.fdopen(fd, "wb") as handle:
            for chunk in chunks:
                handle.write(chunk)
            handle.flush()
            os.fsync(handle.fileno())
        with contextlib.suppress(FileNotFoundError):
            os.chmod(temporary, stat.S_IMODE(os.stat(target).st_mode))
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise
    _fsync_directory(folder)


def save_scene(scene: Scene, path: str | PathLike[str]) -> None:
    """Write the scene to ``path`` atomically (temp file, fsync, rename, fsync of the folder).

    A symbolic link is followed (the file it points to is replaced). On any error the old file is
    intact and no temporary file is left behind.
    """
    text = scene_to_json(scene)
    target = os.path.realpath(os.fspath(path))
    _write_atomic(target, _encoded_chunks(text))


# --- reading ---------------------------------------------------------------------------------


def _location(text: str | bytes, position: int) -> str:
    newline = "\n" if isinstance(text, str) else b"\n"
    line = text.count(newline, 0, position) + 1  # type: ignore[arg-type]
    column = position - (text.rfind(newline, 0, position) + 1) + 1  # type: ignore[arg-type]
    return f"line {line}, column {column}"


def _parse(raw: bytes | str) -> Any:
    """The JSON document, or a SceneFileError giving the line and column of the syntax error."""
    if isinstance(raw, bytes):
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError as error:
            where = _location(raw, error.start)
            raise SceneFileError([("", f"{where}: not UTF-8 text ({error.reason})")]) from None
    else:
        text = raw[1:] if raw.startswith("\ufeff") else raw
    try:
        return _DECODER.decode(text)
    except json.JSONDecodeError as error:
        reason = f"line {error.lineno}, column {error.colno}: not valid JSON ({error.msg})"
        if error.pos >= len(text.rstrip()):
            reason += "; the file ends too early (truncated?)"
        raise SceneFileError([("", reason)]) from None
    except RecursionError:
        raise SceneFileError([("", "not valid JSON: nested too deeply")]) from None


def scene_from_json(text: str | bytes) -> Scene:
    """Read a scene from the text (or UTF-8 bytes) of a scene file; see ``scene_from_dict``."""
    return scene_from_dict(_parse(text))


def scene_from_dict(data: Any) -> Scene:
    """A new Scene from a parsed scene file, or a ``SceneFileError`` listing every problem.

    Pure: nothing outside the returned scene is created or changed.
    """
    reader = _Reader()
    scene = reader.scene(data)
    return reader.result(scene)


def load_scene(path: str | PathLike[str]) -> Scene:
    """Read and validate a scene file; ``SceneFileError`` for its content, OSError for I/O."""
    name = os.fspath(path)
    raw = Path(name).read_bytes()
    try:
        return scene_from_json(raw)
    except SceneFileError as error:
        error.source = name
        raise


def validate_file(path: str | PathLike[str]) -> list[Problem]:
    """Every problem of a scene file as (JSON path, reason); [] when it loads. For the CLI."""
    try:
        load_scene(path)
    except SceneFileError as error:
        return error.problems
    except OSError as error:
        return [("", f"cannot read {os.fspath(path)}: {error.strerror or error}")]
    return []


class _Reader:
    """Validates a parsed document and builds the model, collecting every problem."""

    def __init__(self) -> None:
        self.problems: list[Problem] = []
        self.omitted = 0

    # -- bookkeeping --------------------------------------------------------------------------

    def problem(self, path: Sequence[str | int], reason: str) -> None:
        if len(self.problems) < MAX_PROBLEMS:
            self.problems.append((_render(path), reason))
        else:
            self.omitted += 1

    @property
    def count(self) -> int:
        return len(self.problems) + self.omitted

    def result(self, value: Any) -> Any:
        if self.count:
            problems = list(self.problems)
            if self.omitted:
                problems.append(("", f"… and {self.omitted} more problems"))
            raise SceneFileError(problems)
        return value

    def build(
        self, path: Sequence[str | int], factory: Callable[..., Any], *args: Any, **kwargs: Any
    ) -> Any:
        """factory(*args, **kwargs), a ValueError from core turned into a problem at path."""
        try:
            return factory(*args, **kwargs)
        except (ValueError, TypeError, ArithmeticError) as error:
            self.problem(path, str(error))
            return None

    def fields(
        self,
        data: Any,
        path: tuple[str | int, ...],
        required: Sequence[str],
        optional: Sequence[str],
        what: str = "an object",
    ) -> Mapping[str, Any] | None:
        """data as an object with the required fields and no others, or None (reported)."""
        if not isinstance(data, Mapping):
            self.problem(path, f"expected {what}, got {_show(data)}")
            return None
        for key in getattr(data, "duplicates", ()):
            self.problem((*path, key), "given twice (each field may appear once)")
        for name in required:
            if name not in data:
                self.problem((*path, name), "required field missing")
        allowed = (*required, *optional)
        for key in data:
            if key not in allowed:
                self.problem((*path, key), f"unknown field (expected {_choices(allowed)})")
        return data

    # -- scalars ------------------------------------------------------------------------------

    def number(
        self,
        value: Any,
        path: tuple[str | int, ...],
        what: str = "a finite number",
        check: Callable[[float], bool] | None = None,
    ) -> float | None:
        if _is_number(value):
            try:
                number = float(value)
            except OverflowError:
                number = math.inf
            if math.isfinite(number) and (check is None or check(number)):
                return number
        self.problem(path, f"expected {what}, got {_show(value)}")
        return None

    def string(
        self, value: Any, path: tuple[str | int, ...], what: str = "a non-empty string"
    ) -> str | None:
        if isinstance(value, str) and value:
            return value
        self.problem(path, f"expected {what}, got {_show(value)}")
        return None

    def choice(
        self, value: Any, path: tuple[str | int, ...], allowed: Sequence[str], what: str
    ) -> str | None:
        if isinstance(value, str) and value in allowed:
            return value
        if isinstance(value, str):
            self.problem(path, f"unknown {what} {_show(value)} (expected {_choices(allowed)})")
        else:
            self.problem(path, f"expected a {what} name, got {_show(value)}")
        return None

    def vector(
        self,
        value: Any,
        path: tuple[str | int, ...],
        size: int,
        what: str | None = None,
        nonzero: str | None = None,
    ) -> FloatArray | None:
        """A list of size finite numbers; ``nonzero`` is the reason to give for all zeros."""
        if (
            isinstance(value, list)
            and len(value) == size
            and all(_is_number(x) and math.isfinite(_as_float(x)) for x in value)
        ):
            array = np.array(value, dtype=np.float64)
            if nonzero is not None and not np.any(array):
                self.problem(path, nonzero)
                return None
            return array
        self.problem(path, f"expected {what or f'{size} finite numbers'}, got {_show(value)}")
        return None

    # -- columns ------------------------------------------------------------------------------

    def numbers(
        self,
        value: Any,
        path: tuple[str | int, ...],
        count: int | None = None,
        what: str = "numbers",
        min_count: int = 0,
    ) -> FloatArray | None:
        """A list of finite numbers (count of them if given), as a float64 array."""
        if not isinstance(value, list):
            self.problem(path, f"expected a list of {what}, got {_show(value)}")
            return None
        if count is not None and len(value) != count:
            self.problem(path, f"expected {count} {what} (one per key), got {len(value)}")
            return None
        if len(value) < min_count:
            self.problem(path, f"expected at least {min_count} {what}, got {len(value)}")
            return None
        if set(map(type, value)) <= {float, int}:
            try:
                array = np.array(value, dtype=np.float64)
            except OverflowError:
                array = None
            if array is not None and np.all(np.isfinite(array)):
                return array
        before = self.count
        for i, item in enumerate(value):
            self.number(item, (*path, i))
        if self.count == before:  # only integers too large for a float64 (cannot happen above)
            self.problem(path, "expected finite numbers")
        return None

    def rows(
        self,
        value: Any,
        path: tuple[str | int, ...],
        width: int | tuple[int, ...],
        what: str,
        count: int | None = None,
        min_count: int = 0,
        flat_ok: bool = False,
    ) -> FloatArray | None:
        """A list of rows of ``width`` finite numbers as a (k, width) array; width may be a tuple
        of choices (all rows then share the first good row's width). ``flat_ok``: a flat list of
        count × width numbers is accepted too."""
        if not isinstance(value, list):
            self.problem(path, f"expected a list of {what}, got {_show(value)}")
            return None
        if (
            flat_ok
            and count is not None
            and count > 0
            and len(value) == 2 * count
            and not isinstance(value[0], list)
        ):
            numbers = self.numbers(value, path, what="numbers")
            return None if numbers is None else numbers.reshape(count, 2)
        if count is not None and len(value) != count:
            self.problem(path, f"expected {count} {what} (one per key), got {len(value)}")
            return None
        if len(value) < min_count:
            self.problem(path, f"expected at least {min_count} {what}, got {len(value)}")
            return None
        widths = (width,) if isinstance(width, int) else width
        lengths = set(map(len, value)) if set(map(type, value)) == {list} else set()
        if len(lengths) == 1 and next(iter(lengths)) in widths:
            flat = list(chain.from_iterable(value))
            if set(map(type, flat)) <= {float, int}:
                try:
                    array = np.array(value, dtype=np.float64)
                except OverflowError:
                    array = None
                if array is not None and np.all(np.isfinite(array)):
                    return array
        size = widths[-1]
        for row in value:
            if isinstance(row, list) and len(row) in widths:
                size = len(row)
                break
        for i, row in enumerate(value):
            good = (
                isinstance(row, list)
                and len(row) == size
                and all(_is_number(x) and math.isfinite(_as_float(x)) for x in row)
            )
            if not good:
                self.problem((*path, i), f"expected {size} finite numbers, got {_show(row)}")
        return None

    def names(
        self,
        value: Any,
        path: tuple[str | int, ...],
        count: int,
        allowed: Sequence[str],
        what: str,
        choices: str,
    ) -> str | tuple[str, ...] | None:
        """One name (for every key) or a list of count names, each in allowed."""
        if isinstance(value, str):
            if value in allowed:
                return value
            self.problem(path, f"unknown {what} {_show(value)} (expected {choices})")
            return None
        if not isinstance(value, list):
            self.problem(path, f"expected a {what} name or a list of them, got {_show(value)}")
            return None
        if len(value) != count:
            self.problem(path, f"expected {count} {what} names (one per key), got {len(value)}")
            return None
        if set(map(type, value)) <= {str} and set(value) <= set(allowed):
            return tuple(value)
        for i, item in enumerate(value):
            if not (isinstance(item, str) and item in allowed):
                if isinstance(item, str):
                    self.problem((*path, i), f"unknown {what} {_show(item)} (expected {choices})")
                else:
                    self.problem((*path, i), f"expected a {what} name, got {_show(item)}")
        return None

    def parameter(
        self,
        value: Any,
        path: tuple[str | int, ...],
        count: int,
        what: str,
        check: Callable[[float], bool] | None = None,
    ) -> float | FloatArray | None:
        """One number for every key, or a list of count numbers."""
        if not isinstance(value, list):
            return self.number(value, path, what, check)
        array = self.numbers(value, path, count)
        if array is None or check is None:
            return array
        bad = [i for i, x in enumerate(array.tolist()) if not check(x)]
        for i in bad:
            self.problem((*path, i), f"expected {what}, got {_show(float(array[i]))}")
        return None if bad else array

    # -- tracks -------------------------------------------------------------------------------

    def track(self, data: Any, path: tuple[str | int, ...]) -> Track | None:
        before = self.count
        d = self.fields(data, path, ("frames", "values"), _TRACK_FIELDS[2:], "a track object")
        if d is None or "frames" not in d:
            return None
        frames = self.numbers(d["frames"], (*path, "frames"), what="frames", min_count=1)
        if frames is None:
            return None
        steps = np.diff(frames)
        for i in np.flatnonzero(steps <= 0.0).tolist():
            here, previous = _show(float(frames[i + 1])), _show(float(frames[i]))
            if steps[i] == 0.0:
                reason = f"duplicate key frame {here} (frames[{i}] is the same frame)"
            else:
                reason = f"key frames out of order: {here} after {previous} (sort keys by frame)"
            self.problem((*path, "frames", i + 1), reason)
        k = int(frames.size)
        values = self.numbers(d.get("values"), (*path, "values"), k) if "values" in d else None
        options: dict[str, Any] = {}
        if "interpolation" in d:
            options["interpolation"] = self.names(
                d["interpolation"],
                (*path, "interpolation"),
                k,
                INTERPOLATIONS,
                "interpolation",
                _interpolation_choices(),
            )
        if "tangent" in d:
            options["tangent"] = self.names(
                d["tangent"],
                (*path, "tangent"),
                k,
                TANGENT_MODES,
                "tangent mode",
                _choices(TANGENT_MODES),
            )
        if "extrapolation" in d:
            options["extrapolation"] = self.extrapolation(d["extrapolation"], path)
        for name, what, check in (
            ("back", "a finite number", None),
            ("amplitude", "a finite number ≥ 0", _non_negative),
            ("period", "a finite number", None),
        ):
            if name in d:
                options[name] = self.parameter(d[name], (*path, name), k, what, check)
        for side in ("left", "right"):
            if side in d:
                options[side] = self.rows(
                    d[side], (*path, side), 2, "[frame, value] handles", count=k, flat_ok=True
                )
        if self.count != before or values is None:
            return None
        tangents = options.get("tangent", "auto-clamped")
        modes = (tangents,) if isinstance(tangents, str) else tangents
        if not any(mode in _STORED_HANDLES for mode in modes):
            # Only aligned and free keys read stored handles: give placeholders, and the
            # computed handles are made once, when first needed.
            zeros = np.zeros((k, 2))
            options.setdefault("left", zeros)
            options.setdefault("right", zeros)
        built: Track | None = self.build(path, _track, frames, values, options)
        return built

    def extrapolation(self, value: Any, path: tuple[str | int, ...]) -> Any:
        where = (*path, "extrapolation")
        if isinstance(value, list):
            if len(value) != 2:
                self.problem(where, f"expected a name or [before, after], got {_show(value)}")
                return None
            pair = [
                self.choice(item, (*where, i), EXTRAPOLATIONS, "extrapolation")
                for i, item in enumerate(value)
            ]
            return None if None in pair else (pair[0], pair[1])
        if not isinstance(value, str):
            self.problem(where, f"expected a name or [before, after], got {_show(value)}")
            return None
        return self.choice(value, where, EXTRAPOLATIONS, "extrapolation")

    def tracks(self, data: Any, path: tuple[str | int, ...]) -> dict[str, Track] | None:
        if not isinstance(data, Mapping):
            self.problem(path, f"expected an object (channel name → track), got {_show(data)}")
            return None
        for key in getattr(data, "duplicates", ()):
            self.problem((*path, key), "given twice (each channel may appear once)")
        out: dict[str, Track] = {}
        failed = False
        for channel, item in data.items():
            if not channel:
                self.problem(path, "a channel name must be a non-empty string")
                failed = True
                continue
            track = self.track(item, (*path, channel))
            if track is None:
                failed = True
            else:
                out[channel] = track
        return None if failed else out

    # -- paths and timing ---------------------------------------------------------------------

    def path(self, data: Any, path: tuple[str | int, ...]) -> Curve | None:
        if not isinstance(data, Mapping):
            self.problem(path, f"expected a path object, got {_show(data)}")
            return None
        if "kind" not in data:
            self.problem((*path, "kind"), f"required field missing (one of {_choices(PATH_KINDS)})")
            return None
        kind = self.choice(data["kind"], (*path, "kind"), PATH_KINDS, "path kind")
        if kind is None:
            return None
        before = self.count
        if kind == "cubic":
            self.fields(data, path, ("kind", "coefficients"), ())
            if "coefficients" in data:
                return self.coefficients(data["coefficients"], (*path, "coefficients"))
            return None
        optional = {"catmull-rom": ("alpha",), "hermite": ("tangents",)}.get(kind, ())
        required = ("kind", "points", "tangents") if kind == "hermite" else ("kind", "points")
        self.fields(data, path, required, tuple(o for o in optional if o not in required))
        minimum = 4 if kind == "bezier-chain" else 2
        points = None
        if "points" in data:
            points = self.rows(
                data["points"], (*path, "points"), (3, 2), "points", min_count=minimum
            )
        if points is not None and kind == "bezier-chain" and (points.shape[0] - 1) % 3:
            self.problem(
                (*path, "points"),
                f"a bezier-chain needs 3n + 1 points (4, 7, 10, …), got {points.shape[0]}",
            )
        tangents = None
        if kind == "hermite" and "tangents" in data and points is not None:
            tangents = self.rows(
                data["tangents"],
                (*path, "tangents"),
                points.shape[1],
                "tangents",
                count=points.shape[0],
            )
        alpha = 0.0
        if kind == "catmull-rom" and "alpha" in data:
            value = self.number(
                data["alpha"], (*path, "alpha"), "a number in [0, 1]", _unit_interval
            )
            alpha = 0.0 if value is None else value
        if self.count != before or points is None:
            return None
        curve: Curve | None = self.build(path, make_path, kind, points, tangents, alpha)
        return curve

    def coefficients(self, value: Any, path: tuple[str | int, ...]) -> Curve | None:
        if not isinstance(value, list) or not value:
            self.problem(path, f"expected a list of segments, got {_show(value)}")
            return None
        before = self.count
        segments = []
        for i, segment in enumerate(value):
            rows = self.rows(segment, (*path, i), (3, 2), "coefficient rows a, b, c, d", count=4)
            if rows is not None:
                segments.append(rows)
        if self.count != before:
            return None
        if len({rows.shape[1] for rows in segments}) != 1:
            self.problem(path, "expected every segment to have the same dimension")
            return None
        curve: Curve | None = self.build(path, PiecewiseCubic, np.stack(segments))
        return curve

    def timing(self, data: Any, path: tuple[str | int, ...], curve: Curve | None) -> Any:
        if not isinstance(data, Mapping):
            self.problem(path, f"expected a timing object, got {_show(data)}")
            return None
        if "kind" not in data:
            self.problem(
                (*path, "kind"), f"required field missing (one of {_choices(TIMING_KINDS)})"
            )
            return None
        kind = self.choice(data["kind"], (*path, "kind"), TIMING_KINDS, "timing kind")
        if kind is None:
            return None
        before = self.count
        if kind in EASE_KINDS:
            names = {"sine_cruise": ("k1", "k2"), "constant_acceleration": ("t1", "t2")}
            params = names.get(kind, ())
            self.fields(data, path, ("kind", "start", "end", *params), ())
            start = self.number(data.get("start"), (*path, "start")) if "start" in data else None
            end = self.number(data.get("end"), (*path, "end")) if "end" in data else None
            if start is not None and end is not None and not start < end:
                self.problem((*path, "end"), f"expected end > start ({_show(start)})")
            values = {}
            for name in params:
                if name in data:
                    values[name] = self.number(
                        data[name], (*path, name), "a number in [0, 1]", _unit_interval
                    )
            if params and all(values.get(name) is not None for name in params):
                a, b = (values[name] for name in params)
                assert a is not None and b is not None
                if not a <= b:
                    first, second = params
                    self.problem(
                        (*path, first),
                        f"expected 0 ≤ {first} ≤ {second} ≤ 1, got {first}={_show(a)}, "
                        f"{second}={_show(b)}",
                    )
            if self.count != before:
                return None
            return self.build(path, EaseTiming, kind, start, end, **values)
        if kind == "speed_constraints":
            self.fields(data, path, ("kind", "rest", "fastest", "stop"), ())
            rest = self.number(data.get("rest"), (*path, "rest")) if "rest" in data else None
            stop = self.number(data.get("stop"), (*path, "stop")) if "stop" in data else None
            fastest: Any = None
            if "fastest" in data:
                value = data["fastest"]
                if isinstance(value, list):
                    pair = self.vector(
                        value, (*path, "fastest"), 2, "a frame or [first, last] frames"
                    )
                    fastest = None if pair is None else (float(pair[0]), float(pair[1]))
                else:
                    fastest = self.number(value, (*path, "fastest"), "a frame or [first, last]")
            if rest is not None and stop is not None and not rest < stop:
                self.problem((*path, "stop"), f"expected stop > rest ({_show(rest)})")
            elif rest is not None and stop is not None and fastest is not None:
                b1, b2 = fastest if isinstance(fastest, tuple) else (fastest, fastest)
                if not rest <= b1 <= b2 <= stop:
                    self.problem(
                        (*path, "fastest"),
                        f"expected rest ≤ fastest ≤ stop (first ≤ last), got rest={_show(rest)}, "
                        f"fastest={_show(data['fastest'])}, stop={_show(stop)}",
                    )
            if self.count != before:
                return None
            return self.build(path, EaseTiming.from_speed_constraints, rest, fastest, stop)
        if kind == "track":
            self.fields(data, path, ("kind", "track"), ())
            track = self.track(data["track"], (*path, "track")) if "track" in data else None
            if self.count != before or track is None:
                return None
            return self.build(path, TrackTiming, track)
        self.fields(data, path, ("kind", "frames"), ("smooth",))
        smooth = data.get("smooth", False)
        if not isinstance(smooth, bool):
            self.problem((*path, "smooth"), f"expected true or false, got {_show(smooth)}")
        frames = self.pair_frames(data.get("frames"), (*path, "frames"), curve)
        if self.count != before or curve is None or frames is None:
            return None
        return self.build(path, PairTiming, curve, frames, smooth)

    def pair_frames(
        self, value: Any, path: tuple[str | int, ...], curve: Curve | None
    ) -> list[float | None] | None:
        if not isinstance(value, list):
            self.problem(path, f"expected a list of frames (or null), got {_show(value)}")
            return None
        if curve is not None:
            joints = getattr(curve, "segment_count", 1) + 1
            if len(value) != joints:
                self.problem(
                    path,
                    f"expected {joints} entries (one per path joint: a frame or null), "
                    f"got {len(value)}",
                )
                return None
        out: list[float | None] = []
        for i, item in enumerate(value):
            out.append(
                None
                if item is None
                else self.number(item, (*path, i), "a finite frame number or null")
            )
        if len(out) < 2:
            self.problem(path, "expected at least 2 entries (the first and last joints)")
            return None
        for i in (0, len(out) - 1):
            if value[i] is None:
                self.problem((*path, i), "the first and last joints need a frame, got null")
        given = [(i, f) for i, f in enumerate(out) if f is not None]
        for (_, a), (j, b) in pairwise(given):
            if not b > a:
                self.problem(
                    (*path, j), f"expected frames to increase, got {_show(b)} after {_show(a)}"
                )
        return out

    # -- orientation --------------------------------------------------------------------------

    def orientation(
        self, data: Any, path: tuple[str | int, ...], has_path: bool, names: Mapping[str, Any]
    ) -> tuple[OrientationMode | None, str | None]:
        """The mode and, for a look-at of an object, the target's name."""
        if not isinstance(data, Mapping):
            self.problem(path, f"expected an orientation object, got {_show(data)}")
            return None, None
        if "mode" not in data:
            self.problem(
                (*path, "mode"), f"required field missing (one of {_choices(ORIENTATION_MODES)})"
            )
            return None, None
        mode = self.choice(data["mode"], (*path, "mode"), ORIENTATION_MODES, "orientation mode")
        if mode is None:
            return None, None
        before = self.count
        fields = {
            "fixed": (("mode", "quaternion"), ()),
            "keys": (("mode", "frames", "quaternions"), ("method",)),
            "frenet": (("mode",), ("up",)),
            "rotation-minimizing": (("mode",), ("up",)),
            "look-at": (("mode", "target"), ("up",)),
        }[mode]
        self.fields(data, path, fields[0], (*fields[1], "bank"))
        bank = None
        if data.get("bank") is not None:
            bank = self.track(data["bank"], (*path, "bank"))
        target_name = None
        mode_object: OrientationMode | None = None
        zero_q = "the zero quaternion is not a rotation"
        zero_up = "the zero vector has no direction"
        if mode == "fixed":
            q = None
            if "quaternion" in data:
                q = self.vector(
                    data["quaternion"],
                    (*path, "quaternion"),
                    4,
                    "4 finite numbers (w, x, y, z)",
                    zero_q,
                )
            if self.count == before:
                mode_object = self.build(path, FixedOrientation, q, bank)
        elif mode == "keys":
            frames = rows = None
            if "frames" in data:
                frames = self.numbers(data["frames"], (*path, "frames"), what="frames", min_count=1)
            if frames is not None:
                for i in np.flatnonzero(np.diff(frames) <= 0.0).tolist():
                    self.problem(
                        (*path, "frames", i + 1),
                        f"expected increasing frames, got {_show(float(frames[i + 1]))} after "
                        f"{_show(float(frames[i]))}",
                    )
            if "quaternions" in data:
                count = None if frames is None else int(frames.size)
                rows = self.rows(
                    data["quaternions"],
                    (*path, "quaternions"),
                    4,
                    "quaternions [w, x, y, z]",
                    count=count,
                )
                if rows is not None:
                    for i in np.flatnonzero(~np.any(rows, axis=1)).tolist():
                        self.problem((*path, "quaternions", i), zero_q)
            method = data.get("method", "slerp")
            if "method" in data:
                method = self.choice(method, (*path, "method"), ("slerp", "squad"), "key method")
            if self.count == before:
                mode_object = self.build(path, KeyedOrientation, frames, rows, method, bank)
        elif mode in ("frenet", "rotation-minimizing"):
            up = None
            if data.get("up") is not None:
                up = self.vector(data["up"], (*path, "up"), 3, nonzero=zero_up)
            if not has_path:
                self.problem((*path, "mode"), f"{_show(mode)} needs a path; the object has none")
            if self.count == before:
                mode_object = self.build(path, PathOrientation, mode, up, bank)
        else:
            target: Any = data.get("target")
            if isinstance(target, str) and target:
                if target not in names:
                    self.problem((*path, "target"), f"no object named {_show(target)}")
                target_name = target
            elif "target" in data:
                target = self.vector(
                    target, (*path, "target"), 3, "an object name or 3 finite numbers"
                )
            up = np.array([0.0, 1.0, 0.0])
            if "up" in data:
                up = self.vector(data["up"], (*path, "up"), 3, nonzero=zero_up)
            if self.count == before:
                mode_object = self.build(path, LookAtOrientation, target, up, bank)
        return mode_object, target_name

    # -- objects and scene --------------------------------------------------------------------

    def scene_object(
        self,
        data: Mapping[str, Any],
        path: tuple[str | int, ...],
        names: Mapping[str, Any],
        camera: bool,
    ) -> SceneObject | None:
        before = self.count
        optional = _OBJECT_FIELDS[1:] + (("fov",) if camera else ())
        required = () if camera else ("name",)
        self.fields(data, path, required, ("name", *optional) if camera else optional)
        name = data.get("name", "camera")
        named = isinstance(name, str) and bool(name)  # names_of reported a bad one
        parent = data.get("parent")
        if parent is not None:
            parent = self.string(parent, (*path, "parent"), "an object name or null")
            if parent is not None and parent == name:
                self.problem((*path, "parent"), f"{_show(name)} cannot be its own parent")
            elif parent is not None and parent not in names:
                self.problem((*path, "parent"), f"no object named {_show(parent)}")
        scale = 1.0
        if "scale" in data:
            value = self.number(data["scale"], (*path, "scale"), "a finite number > 0", _positive)
            scale = 1.0 if value is None else value
        curve = None
        motion = None
        if "path" in data:
            curve = self.path(data["path"], (*path, "path"))
            if "timing" not in data:
                self.problem((*path, "timing"), "required field missing (an object with a path)")
        elif "timing" in data:
            self.problem((*path, "timing"), "a timing needs a path (the object has none)")
        if "timing" in data and "path" in data:
            timing = self.timing(data["timing"], (*path, "timing"), curve)
            if timing is not None and curve is not None:
                motion = self.build((*path, "path"), PathMotion, curve, timing)
        orientation = None
        if "orientation" in data:
            orientation, target = self.orientation(
                data["orientation"], (*path, "orientation"), "path" in data, names
            )
            if target is not None and target == name:
                self.problem((*path, "orientation", "target"), "an object cannot look at itself")
        tracks = None
        if "tracks" in data:
            tracks = self.tracks(data["tracks"], (*path, "tracks"))
        fov = None
        if camera and "fov" in data:
            fov = self.number(
                data["fov"], (*path, "fov"), "a number of degrees in (0, 180)", _field_of_view
            )
        if self.count != before or not named:
            return None
        if camera:
            extra = {} if fov is None else {"fov": fov}
            return self.build(
                path, Camera, name, parent, motion, orientation, tracks, scale, **extra
            )
        return self.build(path, SceneObject, name, parent, motion, orientation, tracks, scale)

    def header(self, data: Any) -> bool:
        """Check format and version first: whether the rest can be read at all."""
        if not isinstance(data, Mapping):
            self.problem((), f"expected a JSON object at the top level, got {_show(data)}")
            return False
        if "format" not in data:
            self.problem(("format",), f"required field missing (expected {_show(FORMAT_NAME)})")
            return False
        if data["format"] != FORMAT_NAME:
            self.problem(
                ("format",),
                f"expected {_show(FORMAT_NAME)}, got {_show(data['format'])}: not a scene file",
            )
            return False
        version = data.get("version")
        if "version" not in data:
            self.problem(("version",), "required field missing")
            return False
        if type(version) is not int:
            shown = repr(version) if isinstance(version, float) else _show(version)
            self.problem(("version",), f"expected an integer, got {shown}")
            return False
        if version > FORMAT_VERSION:
            self.problem(
                ("version",),
                f"version {version} is newer than this Inbetweener understands "
                f"({FORMAT_VERSION}); upgrade Inbetweener to open this file",
            )
            return False
        if version < 1:
            self.problem(("version",), f"expected a version from 1 to {FORMAT_VERSION}")
            return False
        return True

    def scene(self, data: Any) -> Scene | None:
        if not self.header(data):
            return None
        version = data["version"]
        while version < FORMAT_VERSION:
            data = _MIGRATIONS[version](dict(data))
            version += 1
        self.fields(data, (), _SCENE_FIELDS[:5], _SCENE_FIELDS[5:])
        fps = None
        if "fps" in data:
            fps = self.number(data["fps"], ("fps",), "a finite number > 0", _positive)
        frame_range = None
        if "frame_range" in data:
            frame_range = self.vector(
                data["frame_range"], ("frame_range",), 2, "[first, last] frames"
            )
            if frame_range is not None and not frame_range[0] <= frame_range[1]:
                self.problem(
                    ("frame_range",),
                    f"expected first ≤ last, got {_show(data['frame_range'])}",
                )
        objects_data = data.get("objects", [])
        if not isinstance(objects_data, list):
            self.problem(("objects",), f"expected a list of objects, got {_show(objects_data)}")
            objects_data = []
        camera_data = data.get("camera")
        names = self.names_of(objects_data, camera_data)
        objects: list[SceneObject | None] = []
        for i, item in enumerate(objects_data):
            if isinstance(item, Mapping):
                objects.append(self.scene_object(item, ("objects", i), names, camera=False))
            else:
                self.problem(("objects", i), f"expected an object, got {_show(item)}")
        camera = None
        if camera_data is not None:
            if isinstance(camera_data, Mapping):
                camera = self.scene_object(camera_data, ("camera",), names, camera=True)
            else:
                self.problem(("camera",), f"expected an object or null, got {_show(camera_data)}")
        self.parent_cycles(objects_data, camera_data)
        if self.count:
            return None
        assert frame_range is not None
        built: Scene | None = self.build(
            ("objects",), Scene, fps, (frame_range[0], frame_range[1]), objects, camera
        )
        return built

    def names_of(self, objects: list[Any], camera: Any) -> dict[str, Any]:
        """Object name → its path; reports missing, bad and duplicate names."""
        names: dict[str, Any] = {}
        entries: list[tuple[tuple[str | int, ...], Any]] = [
            (("objects", i), item) for i, item in enumerate(objects)
        ]
        if isinstance(camera, Mapping):
            entries.append((("camera",), camera))
        for path, item in entries:
            if not isinstance(item, Mapping) or ("name" not in item and path != ("camera",)):
                continue
            name = item.get("name", "camera")
            if self.string(name, (*path, "name")) is None:
                continue
            if name in names:
                self.problem(
                    (*path, "name"), f"duplicate name {_show(name)} (also {_render(names[name])})"
                )
            else:
                names[name] = path
        return names

    def parent_cycles(self, objects: list[Any], camera: Any) -> None:
        parents: dict[str, tuple[str, tuple[str | int, ...]]] = {}
        entries: list[tuple[tuple[str | int, ...], Any]] = [
            (("objects", i), item) for i, item in enumerate(objects)
        ]
        entries.append((("camera",), camera))
        for path, item in entries:
            if isinstance(item, Mapping):
                name, parent = item.get("name", "camera"), item.get("parent")
                if isinstance(name, str) and isinstance(parent, str) and name != parent:
                    parents.setdefault(name, (parent, path))
        reported: set[str] = set()
        for start in parents:
            chain_names = [start]
            current = start
            while current in parents and parents[current][0] not in chain_names:
                current = parents[current][0]
                chain_names.append(current)
            if current in parents and parents[current][0] in chain_names:
                loop = chain_names[chain_names.index(parents[current][0]) :]
                if not reported.intersection(loop):
                    reported.update(loop)
                    first = min(loop, key=lambda n: _order_key(parents[n][1]))
                    at = loop.index(first)
                    ordered = loop[at:] + loop[:at]
                    shown = " → ".join(_show(n) for n in [*ordered, ordered[0]])
                    self.problem((*parents[first][1], "parent"), f"parent cycle: {shown}")


def _order_key(path: tuple[str | int, ...]) -> tuple[int, int]:
    return (1, 0) if path[0] == "camera" else (0, int(path[1]))


def _track(frames: FloatArray, values: FloatArray, options: dict[str, Any]) -> Track:
    return Track.from_keys(frames, values, **options)


def _as_float(value: Any) -> float:
    try:
        return float(value)
    except OverflowError:
        return math.inf


def _positive(x: float) -> bool:
    return x > 0.0


def _non_negative(x: float) -> bool:
    return x >= 0.0


def _unit_interval(x: float) -> bool:
    return 0.0 <= x <= 1.0


def _field_of_view(x: float) -> bool:
    return 0.0 < x < 180.0
