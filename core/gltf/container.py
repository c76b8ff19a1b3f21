"""glTF 2.0 containers: the binary .glb (a JSON chunk and a BIN chunk) and the .gltf JSON text
with its buffer embedded as a base64 data URI; and the builder of one binary buffer.

Written by hand rather than with a glTF library: a file is a JSON object and one buffer of
little-endian float32 and uint16 arrays, which numpy writes directly; the reader has to check
every index and size with the JSON path of the problem anyway, which a library does not do.
"""

from __future__ import annotations

import base64
import json
import struct
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "DATA_URI_PREFIX",
    "GLB_MAGIC",
    "BufferBuilder",
    "pack_glb",
    "pack_gltf",
]

GLB_MAGIC = b"glTF"
"""The first four bytes of a .glb file."""
GLB_VERSION = 2
CHUNK_JSON = 0x4E4F534A
CHUNK_BIN = 0x004E4942
DATA_URI_PREFIX = "data:application/octet-stream;base64,"
"""How a .gltf file written here embeds its buffer."""

FLOAT = 5126
UNSIGNED_SHORT = 5123
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
_TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}


def _padded(data: bytes, fill: bytes) -> bytes:
    return data + fill * (-len(data) % 4)


class BufferBuilder:
    """One binary buffer, its buffer views and accessors, appended to a glTF document dict."""

    def __init__(self, document: dict[str, Any]) -> None:
        self.document = document
        self._chunks: list[bytes] = []
        self._length = 0

    def _view(self, data: bytes, target: int | None) -> int:
        views = self.document.setdefault("bufferViews", [])
        view: dict[str, Any] = {"buffer": 0, "byteOffset": self._length, "byteLength": len(data)}
        if target is not None:
            view["target"] = target
        views.append(view)
        padded = _padded(data, b"\0")
        self._chunks.append(padded)
        self._length += len(padded)
        return len(views) - 1

    def floats(self, values: NDArray[Any], bounds: bool = False, target: int | None = None) -> int:
        """An accessor of float32 values (N,) or (N, d); min/max when ``bounds`` (required for
        animation inputs and positions). Returns its index."""
        a = np.ascontiguousarray(values, dtype="<f4")
        width = 1 if a.ndim == 1 else a.shape[1]
        accessor: dict[str, Any] = {
            "bufferView": self._view(a.tobytes(), target),
            "componentType": FLOAT,
            "count": int(a.shape[0]),
            "type": _TYPES[width],
        }
        if bounds:
            rows = a.reshape(a.shape[0], width).astype(np.float64)
            accessor["min"] = rows.min(axis=0).tolist()
            accessor["max"] = rows.max(axis=0).tolist()
        accessors = self.document.setdefault("accessors", [])
        accessors.append(accessor)
        return len(accessors) - 1

    def indices(self, values: NDArray[Any]) -> int:
        """An accessor of uint16 vertex indices. Returns its index."""
        a = np.ascontiguousarray(values, dtype="<u2").reshape(-1)
        accessors = self.document.setdefault("accessors", [])
        accessors.append(
            {
                "bufferView": self._view(a.tobytes(), ELEMENT_ARRAY_BUFFER),
                "componentType": UNSIGNED_SHORT,
                "count": int(a.size),
                "type": "SCALAR",
            }
        )
        return len(accessors) - 1

    def data(self) -> bytes:
        """The buffer's bytes (every view 4-byte aligned)."""
        return b"".join(self._chunks)


def _json_bytes(document: dict[str, Any]) -> bytes:
    return json.dumps(document, separators=(",", ":"), allow_nan=False).encode("utf-8")


def pack_glb(document: dict[str, Any], data: bytes) -> bytes:
    """A .glb file: the document (its buffers[0] the BIN chunk, without a uri) and the data."""
    doc = dict(document)
    doc["buffers"] = [{"byteLength": len(data)}] if data else []
    text = _padded(_json_bytes(doc), b" ")
    binary = _padded(data, b"\0")
    chunks = struct.pack("<II", len(text), CHUNK_JSON) + text
    if data:
        chunks += struct.pack("<II", len(binary), CHUNK_BIN) + binary
    return struct.pack("<4sII", GLB_MAGIC, GLB_VERSION, 12 + len(chunks)) + chunks


def pack_gltf(document: dict[str, Any], data: bytes) -> bytes:
    """A .gltf file: the document with the data embedded as a base64 data URI."""
    doc = dict(document)
    if data:
        uri = DATA_URI_PREFIX + base64.b64encode(data).decode("ascii")
        doc["buffers"] = [{"byteLength": len(data), "uri": uri}]
    return _json_bytes(doc) + b"\n"
