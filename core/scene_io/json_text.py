"""JSON text: parsing with line/column errors and limits, and the readable emitter.

``parse`` turns the bytes (UTF-8, an optional byte order mark) or text of a scene file into plain
JSON values, or raises a ``SceneFileError`` for the whole document that says where it went wrong.
It keeps what the checks need to report in place: NaN/Infinity literals (``NonFinite``), integer
literals longer than any float (``BigInteger``, never converted: Python refuses more than 4,300
digits and converts long ones in quadratic time) and fields given twice (``Object.duplicates``).

Limits, so that no input costs more than a large valid scene (documented in
``docs/scene-format.md``): ``MAX_SCENE_BYTES`` of text, ``MAX_DEPTH`` levels of nesting (the
format needs 6) and ``MAX_CONTAINERS`` lists and objects. They are checked before the parser
builds anything.

``emit`` writes objects one field per line, rows of numbers one per line and flat lists of
numbers on one line. Lists of numbers, the bulk of a big scene, are encoded by orjson (20× the
standard library's float formatting): each float as the shortest text that reads back as the
same double — the digits of ``repr``, spelled ``1e-7`` and ``0.00001`` where ``repr`` writes
``1e-07`` and ``1e-05``. Anything else, and any list orjson would write differently from the
standard library (a non-finite number, an integer beyond 64 bits), goes to the standard encoder.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np
import orjson

from core.scene_io.checks import BigInteger, NonFinite, SceneFileError

__all__ = [
    "MAX_CONTAINERS",
    "MAX_DEPTH",
    "MAX_SCENE_BYTES",
    "Object",
    "emit",
    "joined_chunks",
    "parse",
]

MAX_SCENE_BYTES = 512 * 2**20
"""The largest scene file read (512 MiB; 100 tracks × 10,000 keys with stored handles take
108 MB): a bound on the time and memory one load may take."""
MAX_DEPTH = 64
"""The deepest nesting of lists and objects accepted (the format needs 6)."""
MAX_CONTAINERS = 2**24
"""The most lists and objects a scene file may hold (16,777,216; a million keys with handles
written as pairs need 2 million): 512 MiB of ``[],`` would otherwise take 11 GB of memory."""

_INTEGER_DIGITS = 310
"""Integer literals longer than this (a float64 has at most 309 digits) are kept as text."""
_CHUNK = 1 << 20  # bytes per chunk written
_DEPTH_CHUNK = 1 << 24  # structural characters summed per numpy step

_ENCODER = json.JSONEncoder(ensure_ascii=False, allow_nan=False, separators=(", ", ": "))
_NOT_STRUCTURE = bytes(range(256)).translate(None, b'[]{}"\n')  # the bytes to delete
_STEP = np.zeros(256, dtype=np.int8)
_STEP[list(b"[{")] = 1
_STEP[list(b"]}")] = -1
_TOKENS = re.compile(rb'"(?:[^"\\]|\\.)*(?:"|\\?\Z)|[\[\]{}]', re.DOTALL)


class Object(dict[str, Any]):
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


def _integer(text: str) -> int | BigInteger:
    return int(text) if len(text) <= _INTEGER_DIGITS else BigInteger(text)


_DECODER = json.JSONDecoder(parse_constant=NonFinite, parse_int=_integer, object_pairs_hook=Object)


def _whole(reason: str) -> SceneFileError:
    return SceneFileError([("", reason)])


def _location(text: str | bytes, position: int) -> str:
    """``line L, column C`` of a character (or byte) position, columns counted from 1."""
    newline = "\n" if isinstance(text, str) else b"\n"
    line = text.count(newline, 0, position) + 1  # type: ignore[arg-type]
    start = text.rfind(newline, 0, position) + 1  # type: ignore[arg-type]
    if isinstance(text, bytes):
        return f"line {line}, column {len(text[start:position].decode('utf-8', 'replace')) + 1}"
    return f"line {line}, column {position - start + 1}"


def _megabytes(size: int) -> str:
    return f"{size / 2**20:,.0f} MiB" if size >= 2**20 else f"{size:,} bytes"


def check_size(size: int, what: str = "the file") -> None:
    """A ``SceneFileError`` if ``size`` bytes (or characters) is more than ``MAX_SCENE_BYTES``."""
    if size > MAX_SCENE_BYTES:
        raise _whole(
            f"{what} is {_megabytes(size)}, more than a scene file may have "
            f"({_megabytes(MAX_SCENE_BYTES)})"
        )


def _nesting(raw: bytes) -> tuple[int, int]:
    """(deepest nesting, number of lists and objects) of JSON bytes, strings left out.

    Escaped backslashes and quotes go first, then every byte but brackets, quotes and newlines,
    then the strings: what is left is short, and numpy sums it. Costs ~1 ms per MB."""
    if b"\\" in raw:
        raw = raw.replace(b"\\\\", b"").replace(b'\\"', b"")
    kept = raw.translate(None, _NOT_STRUCTURE)
    codes = np.frombuffer(kept, dtype=np.uint8)
    if b'"' in kept:
        # Drop the strings, quotes included (an unclosed one runs to the end): a byte is inside
        # one when an odd number of quotes precede it (vectorised: no match per string).
        quote = codes == ord('"')
        inside = (np.cumsum(quote, dtype=np.uint8) & 1).astype(bool)  # parity survives wrap
        codes = codes[~(inside | quote)]
    steps = _STEP[codes]
    deepest = depth = 0
    for start in range(0, steps.size, _DEPTH_CHUNK):
        levels = np.cumsum(steps[start : start + _DEPTH_CHUNK], dtype=np.int64) + depth
        deepest = max(deepest, int(levels.max()))
        depth = int(levels[-1])
    return deepest, int(np.count_nonzero(steps > 0))


def _too_deep_at(raw: bytes) -> int | None:
    """The byte offset of the first bracket nested deeper than ``MAX_DEPTH`` (for the message;
    only run once the document is known to be too deep)."""
    depth = 0
    for token in _TOKENS.finditer(raw):
        char = raw[token.start()]
        if char in b"[{":
            depth += 1
            if depth > MAX_DEPTH:
                return token.start()
        elif char in b"]}":
            depth -= 1
    return None


def _check_structure(raw: bytes) -> None:
    deepest, containers = _nesting(raw)
    if deepest > MAX_DEPTH:
        offset = _too_deep_at(raw)
        where = "" if offset is None else f"{_location(raw, offset)}: "
        raise _whole(
            f"{where}nested more than {MAX_DEPTH} levels deep (lists and objects in one another; "
            "a scene file needs 6)"
        )
    if containers > MAX_CONTAINERS:
        raise _whole(
            f"{containers:,} lists and objects, more than a scene file may have "
            f"({MAX_CONTAINERS:,})"
        )


def parse(raw: bytes | str) -> Any:
    """The JSON document, or a ``SceneFileError`` saying where (line and column) it is not valid
    JSON, not UTF-8, or over a limit."""
    if isinstance(raw, bytes):
        check_size(len(raw))
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError as error:
            where = _location(raw, error.start)
            raise _whole(f"{where}: not UTF-8 text ({error.reason})") from None
        data = raw
    else:
        text = raw[1:] if raw.startswith("\ufeff") else raw
        check_size(len(text), "the text")
        data = text.encode("utf-8", "surrogatepass")
    _check_structure(data)
    try:
        return _DECODER.decode(text)
    except json.JSONDecodeError as error:
        reason = f"line {error.lineno}, column {error.colno}: not valid JSON ({error.msg})"
        if error.pos >= len(text.rstrip()):
            reason += "; the file ends too early (truncated?)"
        raise _whole(reason) from None


def _numeric_rows(value: Any) -> bool:
    if isinstance(value, np.ndarray):
        return value.ndim == 2
    return bool(value) and isinstance(value[0], list)


def _numbers(value: list[Any] | np.ndarray) -> bytes | None:
    """A list or array of numbers (or rows of them) as JSON bytes with ", " between items, by
    orjson; None when it holds anything else or orjson would not write what the standard
    library does (NaN as null, an integer past 64 bits)."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "fiu" or not np.isfinite(value).all():
            return None
        # orjson writes a float64 array's items exactly as it writes the same Python floats
        data = orjson.dumps(np.ascontiguousarray(value), option=orjson.OPT_SERIALIZE_NUMPY)
    else:
        try:
            data = orjson.dumps(value)
        except orjson.JSONEncodeError:
            return None
        if b'"' in data or b"null" in data or b"{" in data:
            return None
    return data.replace(b",", b", ")


def _plain(value: Any) -> bytes:
    if isinstance(value, np.ndarray):
        value = value.tolist()
    return _ENCODER.encode(value).encode("utf-8")


def emit(value: Any, pad: str, out: list[bytes]) -> None:
    """Readable JSON as UTF-8 pieces: objects one field per line, rows of numbers one per line,
    flat lists of numbers on one line (lists and numpy arrays of numbers encoded by orjson, so
    large columns stay fast)."""
    if isinstance(value, Mapping) and value:
        inner = pad + "  "
        out.append(b"{")
        between = (",\n" + inner).encode()
        for i, (key, item) in enumerate(value.items()):
            out.append(between if i else b"\n" + inner.encode())
            out.append(_ENCODER.encode(key).encode("utf-8"))
            out.append(b": ")
            emit(item, inner, out)
        out.append(("\n" + pad + "}").encode())
    elif isinstance(value, list) and value and isinstance(value[0], Mapping):
        inner = pad + "  "
        out.append(b"[")
        between = (",\n" + inner).encode()
        for i, item in enumerate(value):
            out.append(between if i else b"\n" + inner.encode())
            emit(item, inner, out)
        out.append(("\n" + pad + "]").encode())
    elif isinstance(value, (list, np.ndarray)) and len(value) and _numeric_rows(value):
        data = _numbers(value)
        inner = pad + "  "
        if data is None:
            out.append(_plain(value))
        else:
            rows = data[1:-1].replace(b"], [", ("],\n" + inner + "[").encode())
            out.append(("[\n" + inner).encode() + rows + ("\n" + pad + "]").encode())
    elif isinstance(value, (list, np.ndarray)) and len(value):
        data = _numbers(value)
        out.append(_plain(value) if data is None else data)
    else:
        out.append(_plain(value))


def joined_chunks(pieces: list[bytes]) -> Iterator[bytes]:
    """The pieces joined into chunks of about a megabyte (few writes), consuming the list."""
    pieces.reverse()
    chunk: list[bytes] = []
    size = 0
    while pieces:
        piece = pieces.pop()
        chunk.append(piece)
        size += len(piece)
        if size >= _CHUNK:
            yield b"".join(chunk)
            chunk, size = [], 0
    if chunk:
        yield b"".join(chunk)
