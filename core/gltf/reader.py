"""Reading glTF 2.0 files (.glb and .gltf) into checked nodes, cameras and animation samplers.

Everything a node transform or an animation needs is checked and refused with the JSON path of
the problem (``GltfError``, e.g. ``animations[0].samplers[2].input: times not increasing at key 3
(0.5 then 0.5)``): a truncated container, indices out of range, accessors reaching past their
buffer view, wrong accessor sizes or types, NaN, times not increasing. Meshes, materials and
textures are not read. Channels this model cannot hold are kept in ``Asset.channels`` with
their target path; the importer decides and reports.
"""

from __future__ import annotations

import base64
import binascii
import json
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import unquote

import numpy as np

from core.curve import FloatArray
from core.gltf.container import CHUNK_BIN, CHUNK_JSON, GLB_MAGIC
from core.gltf.convert import quaternions_from_gltf, quaternions_to_gltf
from core.gltf.interpolate import INTERPOLATIONS, evaluate_sampler
from core.quaternion import Quaternion, multiply_rows, rotate_vectors

__all__ = [
    "MAX_GLTF_BYTES",
    "Asset",
    "Channel",
    "GltfError",
    "Node",
    "Sampler",
    "parse_bytes",
    "parse_document",
    "read_gltf",
]

MAX_GLTF_BYTES = 1 << 31
"""The largest file read (2 GiB)."""
TARGET_WIDTHS = {"translation": 3, "rotation": 4, "scale": 3}
"""Values per key of the node properties an animation can drive."""
_COMPONENTS: dict[int, tuple[str, float | None]] = {
    5120: ("i1", 127.0),
    5121: ("u1", 255.0),
    5122: ("<i2", 32767.0),
    5123: ("<u2", 65535.0),
    5125: ("<u4", None),
    5126: ("<f4", None),
}
_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
_FLOAT = 5126
_URI_PREFIXES = ("data:application/octet-stream;base64,", "data:application/gltf-buffer;base64,")


class GltfError(ValueError):
    """A glTF file this program refuses: ``path`` is the JSON path of the problem."""

    def __init__(self, path: str, reason: str) -> None:
        self.path = path
        self.reason = reason
        super().__init__(f"{path}: {reason}" if path else reason)


@dataclass
class Sampler:
    """An animation sampler, decoded: key times in seconds (k,), values (k, d) and, for
    CUBICSPLINE, in- and out-tangents (k, d) per second; rotations are glTF's (x, y, z, w)."""

    where: str
    interpolation: str
    rotation: bool
    times: FloatArray
    values: FloatArray
    in_tangents: FloatArray | None = None
    out_tangents: FloatArray | None = None

    def evaluate(self, at: FloatArray) -> FloatArray:
        """Values at times ``at`` (M,) in seconds, as the specification defines them."""
        return evaluate_sampler(
            self.interpolation,
            self.rotation,
            self.times,
            self.values,
            np.asarray(at, dtype=np.float64),
            self.in_tangents,
            self.out_tangents,
        )


@dataclass
class Channel:
    """An animation channel: its JSON path, the node it drives (None: none given), the target
    path ("translation", "rotation", "scale", "weights" or an extension's), and its sampler
    (None unless the target is translation, rotation or scale)."""

    where: str
    node: int | None
    target: str
    sampler: Sampler | None


@dataclass
class Node:
    """A node's name, hierarchy and rest TRS (rotation glTF's x, y, z, w), camera and mesh."""

    index: int
    name: str | None
    children: list[int]
    translation: FloatArray
    rotation: FloatArray
    scale: FloatArray
    camera: int | None = None
    mesh: int | None = None
    extras: Any = None
    parent: int | None = None
    problems: list[str] = field(default_factory=list)


@dataclass
class Asset:
    """A read glTF file: the JSON, nodes, cameras (JSON), the nodes of the default scene, and
    every animation's channels in order."""

    json: dict[str, Any]
    nodes: list[Node]
    cameras: list[dict[str, Any]]
    scene_nodes: list[int]
    channels: list[Channel]

    def node_named(self, name: str) -> Node:
        """The first node called name; ValueError if none is."""
        for node in self.nodes:
            if node.name == name:
                return node
        raise ValueError(f"name: no node named {name!r}")

    def channel(self, name: str, target: str) -> Channel:
        """The first channel driving the node called name's target; ValueError if none does."""
        index = self.node_named(name).index
        for channel in self.channels:
            if channel.node == index and channel.target == target and channel.sampler:
                return channel
        raise ValueError(f"name: no {target} channel for node {name!r}")

    def local(self, node: Node, at: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The node's translation (M, 3), rotation (M, 4, glTF's order) and scale (M, 3) at times
        ``at``: the first channel driving each, else the rest value."""
        out: dict[str, FloatArray] = {
            "translation": np.tile(node.translation, (at.size, 1)),
            "rotation": np.tile(node.rotation, (at.size, 1)),
            "scale": np.tile(node.scale, (at.size, 1)),
        }
        done: set[str] = set()
        for channel in self.channels:
            if channel.node == node.index and channel.sampler and channel.target not in done:
                out[channel.target] = channel.sampler.evaluate(at)
                done.add(channel.target)
        return out["translation"], out["rotation"], out["scale"]

    def world(self, at: FloatArray) -> dict[str, tuple[FloatArray, FloatArray, FloatArray]]:
        """Named nodes' world translation, rotation (glTF's order) and scale at times ``at``,
        composed down the hierarchy as T·R·S matrices compose when scales are uniform."""
        at = np.asarray(at, dtype=np.float64)
        cache: dict[int, tuple[FloatArray, FloatArray, FloatArray]] = {}

        def world_of(i: int) -> tuple[FloatArray, FloatArray, FloatArray]:
            if i in cache:
                return cache[i]
            node = self.nodes[i]
            t, r, s = self.local(node, at)
            q = quaternions_from_gltf(r / np.linalg.norm(r, axis=1)[:, None])
            if node.parent is not None:
                pt, pq, ps = world_of(node.parent)
                t = pt + rotate_vectors(pq, ps * t)
                q = multiply_rows(q, pq)
                s = ps * s
            cache[i] = (t, q, s)
            return cache[i]

        out = {}
        for node in self.nodes:
            if node.name is not None and node.name not in out:
                t, q, s = world_of(node.index)
                out[node.name] = (t, quaternions_to_gltf(q), s)
        return out


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _index(value: Any, items: list[Any] | None, where: str, kind: str) -> int:
    count = 0 if items is None else len(items)
    if not _is_int(value) or not 0 <= value < count:
        raise GltfError(where, f"expected an index of {kind} (0 … {count - 1}), got {value!r}")
    return int(value)


def _numbers(value: Any, count: int, where: str) -> FloatArray:
    ok = isinstance(value, list) and len(value) == count
    if ok and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
        array = np.array(value, dtype=np.float64)
        if np.all(np.isfinite(array)):
            return array
    raise GltfError(where, f"expected {count} finite numbers, got {_short(value)}")


def _short(value: Any) -> str:
    text = json.dumps(value) if not isinstance(value, bytes) else repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _list(document: dict[str, Any], key: str) -> list[Any]:
    value = document.get(key, [])
    if not isinstance(value, list):
        raise GltfError(key, f"expected a list, got {_short(value)}")
    for i, item in enumerate(value):
        if not isinstance(item, dict):
            raise GltfError(f"{key}[{i}]", f"expected an object, got {_short(item)}")
    return value


def _unpack_glb(data: bytes) -> tuple[dict[str, Any], bytes | None]:
    if len(data) < 12:
        raise GltfError("", f"truncated: a .glb file has a 12-byte header, this one is {len(data)}")
    magic, version, length = struct.unpack_from("<4sII", data)
    if magic != GLB_MAGIC:
        raise GltfError("", "not a .glb file (no 'glTF' magic)")
    if version != 2:
        raise GltfError("", f"a .glb file of container version {version}, not 2")
    if length > len(data):
        raise GltfError("", f"truncated: the header says {length} bytes, the file has {len(data)}")
    offset, chunks = 12, list[tuple[int, bytes]]()
    while offset < length:
        if offset + 8 > length:
            raise GltfError("", f"truncated: a chunk header at byte {offset} is cut off")
        size, kind = struct.unpack_from("<II", data, offset)
        if offset + 8 + size > length:
            raise GltfError(
                "", f"truncated: chunk {len(chunks)} needs {size} bytes at byte {offset + 8}"
            )
        chunks.append((kind, data[offset + 8 : offset + 8 + size]))
        offset += 8 + size
    if not chunks or chunks[0][0] != CHUNK_JSON:
        raise GltfError("", "a .glb file whose first chunk is not JSON")
    binary = chunks[1][1] if len(chunks) > 1 and chunks[1][0] == CHUNK_BIN else None
    return _parse_json(chunks[0][1]), binary


def _parse_json(text: bytes) -> dict[str, Any]:
    try:
        document = json.loads(text.decode("utf-8"))
    except UnicodeDecodeError as error:
        raise GltfError(
            "", f"the JSON is not UTF-8 ({error.reason} at byte {error.start})"
        ) from None
    except json.JSONDecodeError as error:
        raise GltfError(
            "", f"not JSON: {error.msg} at line {error.lineno} column {error.colno}"
        ) from None
    if not isinstance(document, dict):
        raise GltfError("", f"expected a JSON object, got {type(document).__name__}")
    return document


def read_gltf(path: str | Path) -> Asset:
    """Read a .glb or .gltf file (external buffers next to it); GltfError names any problem."""
    file = Path(path)
    size = file.stat().st_size
    if size > MAX_GLTF_BYTES:
        raise GltfError("", f"{size} bytes is more than the {MAX_GLTF_BYTES} read")
    return parse_bytes(file.read_bytes(), file.parent)


def parse_bytes(data: bytes, folder: Path | None = None) -> Asset:
    """A .glb or .gltf file's bytes (told apart by the magic); ``folder`` holds external buffers."""
    if data[:4] == GLB_MAGIC:
        document, binary = _unpack_glb(data)
    else:
        document, binary = _parse_json(data), None
    return parse_document(document, binary, folder)


def parse_document(
    document: dict[str, Any], binary: bytes | None = None, folder: Path | None = None
) -> Asset:
    """The checked asset of a glTF JSON document, its buffer 0 being ``binary`` if it has no uri."""
    asset = document.get("asset")
    version = asset.get("version") if isinstance(asset, dict) else None
    if not isinstance(version, str) or not version.startswith("2."):
        raise GltfError("asset.version", f"expected glTF 2.x, got {_short(version)}")
    buffers = _Buffers(document, binary, folder)
    nodes = _nodes(document)
    cameras = _list(document, "cameras")
    for node in nodes:
        if node.camera is not None:
            _index(node.camera, cameras, f"nodes[{node.index}].camera", "cameras")
    scenes = _list(document, "scenes")
    if scenes:
        chosen = document.get("scene", 0)
        where = "scene"
        i = _index(chosen, scenes, where, "scenes")
        roots = scenes[i].get("nodes", [])
        if not isinstance(roots, list):
            raise GltfError(f"scenes[{i}].nodes", f"expected a list, got {_short(roots)}")
        for j, root in enumerate(roots):
            _index(root, nodes, f"scenes[{i}].nodes[{j}]", "nodes")
        listed: list[int] = []
        stack = list(reversed(roots))
        while stack:
            n = stack.pop()
            listed.append(n)
            stack.extend(reversed(nodes[n].children))
        scene_nodes = sorted(set(listed))
    else:
        scene_nodes = list(range(len(nodes)))
    channels = _channels(document, buffers, nodes)
    return Asset(document, nodes, cameras, scene_nodes, channels)


def _nodes(document: dict[str, Any]) -> list[Node]:
    items = _list(document, "nodes")
    nodes: list[Node] = []
    for i, item in enumerate(items):
        where = f"nodes[{i}]"
        name = item.get("name")
        if name is not None and not isinstance(name, str):
            raise GltfError(f"{where}.name", f"expected a string, got {_short(name)}")
        children = item.get("children", [])
        if not isinstance(children, list):
            raise GltfError(f"{where}.children", f"expected a list, got {_short(children)}")
        kids = [_index(c, items, f"{where}.children[{j}]", "nodes") for j, c in enumerate(children)]
        node = Node(i, name or None, kids, np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), np.ones(3))
        if "matrix" in item:
            _decompose(node, _numbers(item["matrix"], 16, f"{where}.matrix"), where)
        if "translation" in item:
            node.translation = _numbers(item["translation"], 3, f"{where}.translation")
        if "rotation" in item:
            node.rotation = _unit(_numbers(item["rotation"], 4, f"{where}.rotation"), where)
        if "scale" in item:
            node.scale = _numbers(item["scale"], 3, f"{where}.scale")
        if "camera" in item:
            node.camera = item["camera"]
            if not _is_int(node.camera):
                raise GltfError(f"{where}.camera", f"expected an index, got {_short(node.camera)}")
        if "mesh" in item:
            node.mesh = item["mesh"] if _is_int(item["mesh"]) else None
        node.extras = item.get("extras")
        nodes.append(node)
    for node in nodes:
        for j, child in enumerate(node.children):
            if child == node.index or nodes[child].parent is not None:
                raise GltfError(
                    f"nodes[{node.index}].children[{j}]",
                    f"node {child} already has a parent (nodes form a tree)",
                )
            nodes[child].parent = node.index
    for node in nodes:  # a cycle of parents: walk up at most len(nodes) steps
        seen, up = 0, node.parent
        while up is not None:
            seen += 1
            if seen > len(nodes):
                raise GltfError(f"nodes[{node.index}]", "its ancestors form a cycle")
            up = nodes[up].parent
    return nodes


def _unit(q: FloatArray, where: str) -> FloatArray:
    norm = float(np.linalg.norm(q))
    if norm == 0.0:
        raise GltfError(f"{where}.rotation", "the zero quaternion is not a rotation")
    return q / norm


def _decompose(node: Node, m: FloatArray, where: str) -> None:
    matrix = m.reshape(4, 4).T  # column-major in the file
    node.translation = matrix[:3, 3].copy()
    scale = np.linalg.norm(matrix[:3, :3], axis=0)
    if np.any(scale == 0.0) or np.any(matrix[3] != [0.0, 0.0, 0.0, 1.0]):
        raise GltfError(f"{where}.matrix", "not an affine transform with a non-zero scale")
    rotation = matrix[:3, :3] / scale
    if np.linalg.det(rotation) < 0.0:
        rotation[:, 0] *= -1.0
        scale[0] *= -1.0
    try:
        q = Quaternion.from_matrix(rotation)
    except ValueError:
        node.problems.append(f"{where}.matrix: sheared, its rotation left out")
        q = Quaternion.identity()
    node.rotation = quaternions_to_gltf(q.as_array())
    node.scale = scale


class _Buffers:
    """Buffers read on first use and accessors decoded with every range checked."""

    def __init__(self, document: dict[str, Any], binary: bytes | None, folder: Path | None):
        self.document = document
        self.binary = binary
        self.folder = folder
        self.buffers = _list(document, "buffers")
        self.views = _list(document, "bufferViews")
        self.accessors = _list(document, "accessors")
        self._data: dict[int, bytes] = {}

    def buffer(self, i: int) -> bytes:
        if i in self._data:
            return self._data[i]
        where = f"buffers[{i}]"
        item = self.buffers[i]
        length = item.get("byteLength")
        if not _is_int(length) or length < 0:
            raise GltfError(f"{where}.byteLength", f"expected a byte count, got {_short(length)}")
        uri = item.get("uri")
        if uri is None:
            if i != 0 or self.binary is None:
                raise GltfError(f"{where}.uri", "no uri and no .glb binary chunk to stand for it")
            data = self.binary
        elif not isinstance(uri, str):
            raise GltfError(f"{where}.uri", f"expected a string, got {_short(uri)}")
        elif uri.startswith("data:"):
            prefix = next((p for p in _URI_PREFIXES if uri.startswith(p)), None)
            if prefix is None:
                raise GltfError(f"{where}.uri", "a data URI that is not base64 octet-stream")
            try:
                data = base64.b64decode(uri[len(prefix) :], validate=True)
            except (binascii.Error, ValueError) as error:
                raise GltfError(f"{where}.uri", f"bad base64 data: {error}") from None
        else:
            if self.folder is None:
                raise GltfError(f"{where}.uri", f"an external file {uri!r} and no folder to read")
            file = self.folder / unquote(uri)
            try:
                data = file.read_bytes()
            except OSError as error:
                raise GltfError(
                    f"{where}.uri", f"cannot read {uri!r}: {error.strerror or error}"
                ) from None
        if len(data) < length:
            raise GltfError(
                f"{where}.byteLength", f"truncated: {length} bytes declared, {len(data)} present"
            )
        self._data[i] = data
        return data

    def accessor(self, i: int, use: str) -> tuple[FloatArray, dict[str, Any]]:
        """Accessor i as float64 rows (count, width) (normalised integers mapped as the spec
        says) and its JSON; ``use`` is the JSON path that refers to it (errors name both)."""
        where = f"accessors[{i}]"
        item = self.accessors[i]
        component = item.get("componentType")
        if component not in _COMPONENTS:
            raise GltfError(f"{use}: {where}.componentType", f"unknown type {_short(component)}")
        kind = item.get("type")
        if kind not in _WIDTHS:
            raise GltfError(f"{use}: {where}.type", f"unknown type {_short(kind)}")
        count = item.get("count")
        if not _is_int(count) or count < 1:
            raise GltfError(f"{use}: {where}.count", f"expected a count ≥ 1, got {_short(count)}")
        if "sparse" in item:
            raise GltfError(f"{use}: {where}.sparse", "sparse accessors are not supported")
        dtype, scale = _COMPONENTS[component]
        width = _WIDTHS[kind]
        if "bufferView" not in item:
            return np.zeros((count, width)), item
        v = _index(item["bufferView"], self.views, f"{use}: {where}.bufferView", "bufferViews")
        view = self.views[v]
        vwhere = f"bufferViews[{v}]"
        b = _index(view.get("buffer"), self.buffers, f"{use}: {vwhere}.buffer", "buffers")
        data = self.buffer(b)
        view_offset = view.get("byteOffset", 0)
        view_length = view.get("byteLength")
        offset = item.get("byteOffset", 0)
        for value, name in ((view_offset, f"{vwhere}.byteOffset"), (offset, f"{where}.byteOffset")):
            if not _is_int(value) or value < 0:
                raise GltfError(f"{use}: {name}", f"expected a byte offset, got {_short(value)}")
        if not _is_int(view_length) or view_length < 1:
            raise GltfError(
                f"{use}: {vwhere}.byteLength", f"expected a byte count, got {_short(view_length)}"
            )
        if view_offset + view_length > len(data):
            raise GltfError(
                f"{use}: {vwhere}",
                f"bytes {view_offset} … {view_offset + view_length} reach past buffer {b}'s "
                f"{len(data)}",
            )
        item_size = np.dtype(dtype).itemsize
        element = item_size * width
        stride = view.get("byteStride", element)
        if not _is_int(stride) or stride < element:
            raise GltfError(
                f"{use}: {vwhere}.byteStride", f"expected ≥ {element} bytes, got {_short(stride)}"
            )
        need = offset + stride * (count - 1) + element
        if need > view_length:
            raise GltfError(
                f"{use}: {where}",
                f"{count} {kind} values need {need} bytes of {vwhere}, which has {view_length}",
            )
        rows = np.ndarray(
            (count, width),
            dtype=dtype,
            buffer=data,
            offset=view_offset + offset,
            strides=(stride, item_size),
        ).astype(np.float64)
        if scale is not None and item.get("normalized"):
            rows = np.maximum(rows / scale, -1.0)
        if not np.all(np.isfinite(rows)):
            bad = int(np.argmax(~np.all(np.isfinite(rows), axis=1)))
            raise GltfError(use, f"{where} has a non-finite value (NaN or infinity) at row {bad}")
        return rows, item


def _channels(document: dict[str, Any], buffers: _Buffers, nodes: list[Node]) -> list[Channel]:
    out: list[Channel] = []
    for a, animation in enumerate(_list(document, "animations")):
        where = f"animations[{a}]"
        samplers = animation.get("samplers", [])
        channels = animation.get("channels", [])
        for key, items in (("samplers", samplers), ("channels", channels)):
            if not isinstance(items, list) or not all(isinstance(x, dict) for x in items):
                raise GltfError(
                    f"{where}.{key}", f"expected a list of objects, got {_short(items)}"
                )
        decoded: dict[tuple[int, str], Sampler] = {}
        for c, channel in enumerate(channels):
            cwhere = f"{where}.channels[{c}]"
            s = _index(
                channel.get("sampler"), samplers, f"{cwhere}.sampler", "this animation's samplers"
            )
            target = channel.get("target")
            if not isinstance(target, dict):
                raise GltfError(f"{cwhere}.target", f"expected an object, got {_short(target)}")
            path = target.get("path")
            if not isinstance(path, str):
                raise GltfError(f"{cwhere}.target.path", f"expected a string, got {_short(path)}")
            node = target.get("node")
            if node is not None:
                node = _index(node, nodes, f"{cwhere}.target.node", "nodes")
            sampler = None
            if path in TARGET_WIDTHS and node is not None:
                if (s, path) not in decoded:
                    decoded[s, path] = _sampler(
                        samplers[s], f"{where}.samplers[{s}]", path, buffers
                    )
                sampler = decoded[s, path]
            else:
                _times(samplers[s], f"{where}.samplers[{s}]", buffers)
            out.append(Channel(cwhere, node, path, sampler))
    return out


def _times(item: dict[str, Any], where: str, buffers: _Buffers) -> FloatArray:
    use = f"{where}.input"
    i = _index(item.get("input"), buffers.accessors, use, "accessors")
    rows, accessor = buffers.accessor(i, use)
    if accessor.get("componentType") != _FLOAT or rows.shape[1] != 1:
        raise GltfError(use, f"accessors[{i}]: times must be SCALAR floats")
    times = rows[:, 0]
    steps = np.diff(times)
    if np.any(steps <= 0.0):
        k = int(np.argmax(steps <= 0.0))
        raise GltfError(
            use, f"times not increasing at key {k + 1} ({times[k]:g} then {times[k + 1]:g})"
        )
    return times


def _sampler(item: dict[str, Any], where: str, target: str, buffers: _Buffers) -> Sampler:
    interpolation = item.get("interpolation", "LINEAR")
    if interpolation not in INTERPOLATIONS:
        raise GltfError(
            f"{where}.interpolation",
            f"expected one of {', '.join(INTERPOLATIONS)}, got {_short(interpolation)}",
        )
    times = _times(item, where, buffers)
    use = f"{where}.output"
    i = _index(item.get("output"), buffers.accessors, use, "accessors")
    rows, accessor = buffers.accessor(i, use)
    width = TARGET_WIDTHS[target]
    cubic = interpolation == "CUBICSPLINE"
    expected = times.size * (3 if cubic else 1)
    if rows.shape[1] != width:
        raise GltfError(
            use, f"accessors[{i}] is {accessor.get('type')}, a {target} needs VEC{width}"
        )
    if target != "rotation" and accessor.get("componentType") != _FLOAT:
        raise GltfError(use, f"accessors[{i}]: a {target} must be floats")
    if rows.shape[0] != expected:
        reason = f"3 × {times.size} keys = {expected}" if cubic else f"{expected}, one per key"
        raise GltfError(use, f"accessors[{i}] has {rows.shape[0]} values, expected {reason}")
    if cubic and times.size < 2:
        raise GltfError(use, "CUBICSPLINE needs at least two keys")
    if cubic:
        rows = rows.reshape(times.size, 3, width)
        values, tin, tout = rows[:, 1].copy(), rows[:, 0].copy(), rows[:, 2].copy()
    else:
        values, tin, tout = rows, None, None
    if target == "rotation":
        norms = np.linalg.norm(values, axis=1)
        if np.any(norms == 0.0):
            k = int(np.argmax(norms == 0.0))
            raise GltfError(use, f"key {k}: the zero quaternion is not a rotation")
        values = values / norms[:, None] if not cubic else values
    return Sampler(where, interpolation, target == "rotation", times, values, tin, tout)
