"""JSON text: parsing with line/column errors, and the readable emitter.

``parse`` turns the bytes (UTF-8, an optional byte order mark) or text of a scene file into plain
JSON values, or raises a ``SceneFileError`` for the whole document that says where it went wrong.
It keeps what the checks need to report in place: NaN/Infinity literals (``NonFinite``) and
fields given twice (``Object.duplicates``).

``emit`` writes objects one field per line, rows of numbers one per line and flat lists of
numbers on one line (by the C encoder, so large columns stay fast); floats by ``repr``, exact.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Mapping
from typing import Any

from core.scene_io.checks import NonFinite, SceneFileError

__all__ = ["Object", "emit", "encoded_chunks", "parse"]

_CHUNK = 1 << 20  # characters encoded per chunk when writing

_ENCODER = json.JSONEncoder(ensure_ascii=False, allow_nan=False, separators=(", ", ": "))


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


_DECODER = json.JSONDecoder(parse_constant=NonFinite, object_pairs_hook=Object)


def _whole(reason: str) -> SceneFileError:
    return SceneFileError([("", reason)])


def _location(text: str | bytes, position: int) -> str:
    """``line L, column C`` of a character (or byte) position, counted from 1."""
    newline = "\n" if isinstance(text, str) else b"\n"
    line = text.count(newline, 0, position) + 1  # type: ignore[arg-type]
    column = position - (text.rfind(newline, 0, position) + 1) + 1  # type: ignore[arg-type]
    return f"line {line}, column {column}"


def parse(raw: bytes | str) -> Any:
    """The JSON document, or a ``SceneFileError`` saying where (line and column) it is not valid
    JSON or not UTF-8."""
    if isinstance(raw, bytes):
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError as error:
            where = _location(raw, error.start)
            raise _whole(f"{where}: not UTF-8 text ({error.reason})") from None
    else:
        text = raw[1:] if raw.startswith("\ufeff") else raw
    try:
        return _DECODER.decode(text)
    except json.JSONDecodeError as error:
        reason = f"line {error.lineno}, column {error.colno}: not valid JSON ({error.msg})"
        if error.pos >= len(text.rstrip()):
            reason += "; the file ends too early (truncated?)"
        raise _whole(reason) from None
    except RecursionError:
        raise _whole("not valid JSON: nested too deeply") from None


def _numeric_rows(value: list[Any]) -> bool:
    return bool(value) and isinstance(value[0], list)


def emit(value: Any, pad: str, out: list[str]) -> None:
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
            emit(item, inner, out)
        out.append("\n" + pad + "}")
    elif isinstance(value, list) and value and isinstance(value[0], Mapping):
        inner = pad + "  "
        out.append("[")
        for i, item in enumerate(value):
            out.append(",\n" if i else "\n")
            out.append(inner)
            emit(item, inner, out)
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


def encoded_chunks(text: str) -> Iterator[bytes]:
    """The text as UTF-8, a megabyte of characters at a time (so a save holds one copy)."""
    for start in range(0, len(text), _CHUNK):
        yield text[start : start + _CHUNK].encode("utf-8")
