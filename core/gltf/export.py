"""A scene as a glTF 2.0 file: a node per object, the camera, a dart per object, one animation.

Each object (and the camera) is a node whose TRS is its transform in its parent's space at the
first exported frame (``Scene.transforms``), its children its child objects; each object's node
holds a child node (``ASSET_TURN``, ``extras.inbetweener = "model"``) with the viewport's dart as a
mesh facing glTF's +z, so the dart points along the object's forward. The camera is a perspective
camera (yfov in radians). The animation has a translation, rotation or scale channel for each of
those that changes over the frames, fitted by ``core.gltf.sampling``:

- ``auto``: CUBICSPLINE where a Hermite spline through the object's keys reproduces the channel
  exactly (Bézier segments with handles at thirds, linear segments, polynomial easings…), else
  LINEAR (slerp for rotations) keys, as few as keep every check frame within the tolerance;
- ``linear``: always the LINEAR keys;
- ``cubic``: CUBICSPLINE everywhere: the exact spline where there is one, else Hermite keys with
  the source's one-sided derivatives as tangents, thinned within the tolerance.

The fidelity of each channel is measured on the written file, read back by ``core.gltf.reader``,
against the scene's own evaluation at every check frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from os import PathLike
from typing import Any

import numpy as np

import core
from core.curve import FloatArray
from core.gltf.container import ARRAY_BUFFER, BufferBuilder, pack_glb, pack_gltf
from core.gltf.convert import (
    ASSET_TURN,
    quaternions_to_gltf,
    times_from_frames,
    yfov_from_fov,
)
from core.gltf.interpolate import align_hemisphere
from core.gltf.sampling import (
    EXACT,
    Fit,
    Fitter,
    check_frames,
    cubic_from_samples,
    fit_points,
)
from core.models import CLOSED_MODELS, MODEL_TRIANGLES
from core.scene import Camera, Scene, SceneObject
from core.track import Track

__all__ = [
    "DART_TRIANGLES",
    "DEFAULT_ROTATION_TOLERANCE",
    "DEFAULT_TOLERANCE",
    "MODEL_MARK",
    "SAMPLINGS",
    "ZNEAR",
    "ChannelFidelity",
    "GltfExport",
    "export_scene",
    "write_export",
]

SAMPLINGS = ("auto", "linear", "cubic")
"""The ``--sampling`` choices."""
DEFAULT_TOLERANCE = 1e-4
"""Largest deviation of a translation (scene units) or scale channel."""
DEFAULT_ROTATION_TOLERANCE = 0.01
"""Largest deviation of a rotation channel, degrees."""
ZNEAR = 0.05
"""A default camera's near plane (``core.scene.DEFAULT_NEAR``; a camera exports its own)."""
MODEL_MARK = "model"
"""``extras.inbetweener`` of the nodes that only hold an object's dart."""
DART_TRIANGLES = np.array(
    [
        [[0.0, 0.0, -1.0], [-0.8, 0.0, 0.7], [0.0, 0.0, 0.35]],
        [[0.0, 0.0, -1.0], [0.0, 0.0, 0.35], [0.8, 0.0, 0.7]],
        [[0.0, 0.0, -0.1], [0.0, 0.0, 0.7], [0.0, 0.5, 0.7]],
    ]
)
"""The viewport's dart in the object's own axes (nose along −z, fin up +y)."""
_STEP = 1e-3  # frames between the samples of a one-sided derivative (cubic tangents)
_STILL = 1e-12  # a channel changing by less than this × (1 + its size) is not animated


@dataclass(frozen=True)
class ChannelFidelity:
    """One animated channel as written: node, path, sampler kind, key count, the largest
    deviation measured on the file against the scene (units, or degrees for rotations), the
    tolerance it was fitted to, and whether the spline is exact."""

    node: str
    path: str
    interpolation: str
    keys: int
    deviation: float
    tolerance: float
    exact: bool

    @property
    def unit(self) -> str:
        """ "°" for rotations, "" for scale, "units" for translations."""
        return {"rotation": "°", "scale": ""}.get(self.path, "units")


@dataclass
class GltfExport:
    """An exported scene: the glTF document and its buffer, the channels' fidelity and the world
    deviation of every node read back (position units, orientation degrees)."""

    document: dict[str, Any]
    data: bytes
    channels: list[ChannelFidelity] = field(default_factory=list)
    world: dict[str, tuple[float, float]] = field(default_factory=dict)
    frames: tuple[float, float] = (0.0, 0.0)

    def to_bytes(self, binary: bool) -> bytes:
        """The file's bytes: .glb when ``binary``, else .gltf with the buffer embedded."""
        return pack_glb(self.document, self.data) if binary else pack_gltf(self.document, self.data)


def _unrolled(track: Track, first: float, last: float) -> FloatArray:
    """The track's key frames repeated by its cycle extrapolations over [first, last]."""
    frames = np.asarray(track.frames, dtype=np.float64)
    out = [frames]
    period = float(frames[-1] - frames[0])
    if period <= 0.0:
        return frames
    mirrored = frames[0] + frames[-1] - frames
    for side, mode in zip((-1, 1), track.extrapolation, strict=True):
        if mode not in ("cycle", "cycle-offset", "oscillate"):
            continue
        reach = (frames[0] - first) if side < 0 else (last - frames[-1])
        count = math.ceil(max(reach, 0.0) / period) + 1
        for k in range(1, min(count, 100_000) + 1):
            base = mirrored if (mode == "oscillate" and k % 2 == 1) else frames
            out.append(base + side * k * period)
    return np.unique(np.concatenate(out))


def _knots(obj: SceneObject, first: float, last: float) -> FloatArray:
    """Frames where the object's channels may change their formula: its keys, cycled on."""
    chunks = [obj.key_frames(), np.array([first, last])]
    chunks += [_unrolled(t, first, last) for t in obj.tracks.values() if isinstance(t, Track)]
    frames = np.unique(np.concatenate(chunks))
    return frames[(frames >= first) & (frames <= last)]


def _still(values: FloatArray) -> bool:
    return bool(np.max(np.abs(values - values[0])) <= _STILL * (1.0 + np.max(np.abs(values))))


def export_scene(
    scene: Scene,
    frames: tuple[float, float] | None = None,
    sampling: str = "auto",
    tolerance: float = DEFAULT_TOLERANCE,
    rotation_tolerance: float = DEFAULT_ROTATION_TOLERANCE,
) -> GltfExport:
    """The scene over ``frames`` (first, last; default its frame range) as a glTF document."""
    if sampling not in SAMPLINGS:
        raise ValueError(f"sampling: expected one of {', '.join(SAMPLINGS)}, got {sampling!r}")
    for name, value in (("tolerance", tolerance), ("rotation_tolerance", rotation_tolerance)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name}: expected a finite number above 0, got {value!r}")
    first, last = scene.frame_range if frames is None else frames
    if not (math.isfinite(first) and math.isfinite(last) and first <= last):
        raise ValueError(f"frames: expected first ≤ last, got {first!r}:{last!r}")
    fps = scene.fps
    nodes = scene.nodes()
    knots = {obj.name: _knots(obj, first, last) for obj in nodes}
    dense = check_frames(first, last, np.concatenate([np.empty(0), *knots.values()]))
    state = scene.transforms(dense)
    whole = first + np.arange(math.floor(last - first + 1e-9) + 1, dtype=np.float64)

    # Which channels move, and their sources at the check frames.
    sources: dict[tuple[str, str], FloatArray] = {}
    for obj in nodes:
        s = state[obj.name]
        channel_values = {
            "translation": s["local_position"],
            "rotation": align_hemisphere(s["local_orientation"]),
            "scale": s["local_scale"][:, None],
        }
        for path, values in channel_values.items():
            if dense.size > 1 and not _still(values):
                sources[obj.name, path] = values

    # Exact cubic candidates: the source's cubic on each knot segment, from four evaluations.
    exact_wanted = [
        key for key in sources if key[1] != "rotation" and sampling in ("auto", "cubic")
    ]
    exact_frames = {key: knots[key[0]] for key in exact_wanted if knots[key[0]].size >= 2}
    fits: dict[tuple[str, str], Fit] = {}
    if exact_frames:
        points = [fit_points(f[:-1], f[1:]).ravel() for f in exact_frames.values()]
        at = np.concatenate(points)
        fitted = scene.transforms(at)
        offset = 0
        for key, knot in exact_frames.items():
            count = 4 * (knot.size - 1)
            local = "local_position" if key[1] == "translation" else "local_scale"
            samples = fitted[key[0]][local][offset : offset + count]
            offset += count
            samples = samples.reshape(knot.size - 1, 4, -1)
            start, end = cubic_from_samples(knot[:-1], knot[1:], samples)
            index = np.searchsorted(dense, knot)
            m, d = sources[key].shape
            tin, tout = np.zeros((m, d)), np.zeros((m, d))
            tout[index[:-1]], tin[index[1:]] = start, end
            tin[index[0]], tout[index[-1]] = start[0], end[-1]
            source = sources[key]
            check = Fitter(dense, source, False, fps, False, tin, tout)
            scale = 1.0 + float(np.max(np.abs(source)))
            if check.fit(index, "CUBICSPLINE").error <= EXACT * scale:
                written = Fitter(dense, source, False, fps, True, tin, tout)
                fit = written.fit(index, "CUBICSPLINE", exact=True)
                if fit.error <= tolerance:
                    fits[key] = fit

    # The rest: LINEAR keys (or Hermite keys with the source's derivatives) within tolerance.
    rest = [key for key in sources if key not in fits]
    derivatives: dict[str, Any] = {}
    if sampling == "cubic" and rest:
        steps = np.array([-2.0, -1.0, 1.0, 2.0]) * _STEP
        shifted = scene.transforms((dense[None, :] + steps[:, None]).ravel())
        derivatives = shifted
    for key in rest:
        name, path = key
        source = sources[key]
        rotation = path == "rotation"
        primary = np.searchsorted(dense, np.union1d(whole, knots[name]))
        primary = np.unique(np.clip(primary, 0, dense.size - 1))
        primary = np.union1d(primary, [0, dense.size - 1])
        limit = rotation_tolerance if rotation else tolerance
        if sampling == "cubic":
            local = {"translation": "local_position", "rotation": "local_orientation"}.get(
                path, "local_scale"
            )
            rows = np.asarray(derivatives[name][local]).reshape(4, dense.size, -1)
            if rotation:  # the same hemisphere as the source at each frame
                sign = np.where(np.einsum("kij,ij->ki", rows, source) < 0.0, -1.0, 1.0)
                rows = rows * sign[..., None]
            back = (3.0 * source - 4.0 * rows[1] + rows[0]) / (2.0 * _STEP)
            ahead = (-3.0 * source + 4.0 * rows[2] - rows[3]) / (2.0 * _STEP)
            fitter = Fitter(dense, source, rotation, fps, True, back, ahead)
        else:
            fitter = Fitter(dense, source, rotation, fps)
        fits[key] = fitter.decimate(primary, limit)

    document, data = _document(scene, state, fits, fps, first, last)
    export = GltfExport(document, data, frames=(first, last))
    _measure(export, scene, dense, sources, state, fps, tolerance, rotation_tolerance, fits)
    return export


def _write_meshes(
    document: dict[str, Any], buffers: BufferBuilder, meshes: dict[tuple[str, str], int]
) -> None:
    """A mesh per (model, colour) in ``meshes`` (its index there), each with a material of
    that colour (one-sided for a closed model), and one POSITION accessor per model."""
    positions: dict[str, int] = {}
    materials: dict[tuple[str, bool], int] = {}
    document["meshes"] = []
    document["materials"] = []
    for (model, colour), _ in sorted(meshes.items(), key=lambda item: item[1]):
        if model not in positions:
            turned = MODEL_TRIANGLES[model].reshape(-1, 3) * [-1.0, 1.0, -1.0]  # +z front
            positions[model] = buffers.floats(turned, bounds=True, target=ARRAY_BUFFER)
        closed = model in CLOSED_MODELS
        if (colour, closed) not in materials:
            materials[colour, closed] = len(document["materials"])
            rgb = [int(colour[i : i + 2], 16) / 255 for i in (1, 3, 5)]
            document["materials"].append(
                {
                    "name": colour,
                    "doubleSided": not closed,
                    "pbrMetallicRoughness": {
                        "baseColorFactor": [*rgb, 1.0],
                        "metallicFactor": 0.0,
                        "roughnessFactor": 0.8,
                    },
                }
            )
        material = materials[colour, closed]
        primitive = {"attributes": {"POSITION": positions[model]}, "material": material}
        document["meshes"].append({"name": model, "primitives": [primitive]})


def _perspective(camera: Camera, first: float) -> dict[str, float]:
    """The camera's glTF perspective: its field of view at the first frame (glTF cannot key a
    yfov), its near and, when it has one, its far clipping distance."""
    out = {"yfov": yfov_from_fov(camera.fov_at(first)), "znear": camera.near}
    if camera.far is not None:
        out["zfar"] = camera.far
    return out


def _document(
    scene: Scene,
    state: dict[str, dict[str, FloatArray]],
    fits: dict[tuple[str, str], Fit],
    fps: float,
    first: float,
    last: float,
) -> tuple[dict[str, Any], bytes]:
    nodes = scene.nodes()
    index = {obj.name: i for i, obj in enumerate(nodes)}
    document: dict[str, Any] = {
        "asset": {"version": "2.0", "generator": f"Inbetweener {core.__version__}"},
        "scene": 0,
    }
    buffers = BufferBuilder(document)
    gltf_nodes: list[dict[str, Any]] = []
    for obj in nodes:
        s = state[obj.name]
        node: dict[str, Any] = {"name": obj.name}
        translation = s["local_position"][0]
        rotation = quaternions_to_gltf(s["local_orientation"][0])
        scale = float(s["local_scale"][0])
        if np.any(translation != 0.0):
            node["translation"] = translation.tolist()
        if np.any(rotation != [0.0, 0.0, 0.0, 1.0]):
            node["rotation"] = rotation.tolist()
        if scale != 1.0:
            node["scale"] = [scale] * 3
        children = [index[c.name] for c in nodes if c.parent == obj.name]
        if isinstance(obj, Camera):
            node["camera"] = 0
            document["cameras"] = [
                {
                    "name": obj.name,
                    "type": "perspective",
                    "perspective": _perspective(obj, first),
                }
            ]
        node["children"] = children
        gltf_nodes.append(node)
    meshes: dict[tuple[str, str], int] = {}  # (model, colour) → mesh index
    for obj in nodes:
        if isinstance(obj, Camera) or not len(MODEL_TRIANGLES.get(obj.model, ())):
            continue
        mesh = meshes.setdefault((obj.model, obj.colour), len(meshes))
        gltf_nodes[index[obj.name]]["children"].append(len(gltf_nodes))
        model_node: dict[str, Any] = {
            "name": f"{obj.name} model",
            "mesh": mesh,
            "rotation": list(ASSET_TURN),
            "extras": {"inbetweener": MODEL_MARK},
        }
        if obj.size != 1.0:
            model_node["scale"] = [obj.size] * 3
        gltf_nodes.append(model_node)
    for node in gltf_nodes:
        if not node.get("children", True):
            del node["children"]
    document["nodes"] = gltf_nodes
    roots = [index[obj.name] for obj in nodes if obj.parent is None]
    document["scenes"] = [
        {
            "name": "scene",
            "nodes": roots,
            "extras": {"inbetweener": {"fps": fps, "frames": [first, last]}},
        }
    ]
    if meshes:
        _write_meshes(document, buffers, meshes)
    if fits:
        samplers: list[dict[str, Any]] = []
        channels: list[dict[str, Any]] = []
        inputs: dict[bytes, int] = {}
        for (name, path), fit in fits.items():
            times = np.asarray(times_from_frames(fit.frames, fps), dtype=np.float32)
            key = times.tobytes()
            if key not in inputs:
                inputs[key] = buffers.floats(times, bounds=True)
            values, tin, tout = fit.values, fit.in_tangents, fit.out_tangents
            if path == "rotation":
                aligned = align_hemisphere(values)
                sign = np.where(np.einsum("ij,ij->i", aligned, values) < 0.0, -1.0, 1.0)
                values = quaternions_to_gltf(aligned)
                if tin is not None and tout is not None:
                    tin = quaternions_to_gltf(tin * sign[:, None])
                    tout = quaternions_to_gltf(tout * sign[:, None])
            elif path == "scale":
                values = np.repeat(values, 3, axis=1)
                if tin is not None and tout is not None:
                    tin, tout = np.repeat(tin, 3, axis=1), np.repeat(tout, 3, axis=1)
            if fit.interpolation == "CUBICSPLINE":
                assert tin is not None and tout is not None
                triples = np.stack([tin * fps, values, tout * fps], axis=1)
                output = triples.reshape(-1, values.shape[1])
            else:
                output = values
            samplers.append(
                {
                    "input": inputs[key],
                    "interpolation": fit.interpolation,
                    "output": buffers.floats(output),
                }
            )
            channels.append(
                {"sampler": len(samplers) - 1, "target": {"node": index[name], "path": path}}
            )
        document["animations"] = [{"name": "animation", "channels": channels, "samplers": samplers}]
    data = buffers.data()
    if data:
        document["buffers"] = [{"byteLength": len(data)}]
    return document, data


def _measure(
    export: GltfExport,
    scene: Scene,
    dense: FloatArray,
    sources: dict[tuple[str, str], FloatArray],
    state: dict[str, dict[str, FloatArray]],
    fps: float,
    tolerance: float,
    rotation_tolerance: float,
    fits: dict[tuple[str, str], Fit],
) -> None:
    """Read the document back and measure each channel and each node's world transform."""
    from core.gltf.interpolate import angle_degrees
    from core.gltf.reader import parse_document

    asset = parse_document(export.document, export.data)
    at = times_from_frames(dense, fps)
    for (name, path), fit in fits.items():
        sampler = asset.channel(name, path).sampler
        assert sampler is not None
        values = sampler.evaluate(at)
        source = sources[name, path]
        if path == "rotation":
            deviation = angle_degrees(
                _ours(values), source / np.linalg.norm(source, axis=1)[:, None]
            )
        elif path == "scale":
            deviation = np.max(np.abs(values - source), axis=1)
        else:
            deviation = np.linalg.norm(values - source, axis=1)
        export.channels.append(
            ChannelFidelity(
                name,
                path,
                fit.interpolation,
                int(fit.index.size),
                float(deviation.max()),
                rotation_tolerance if path == "rotation" else tolerance,
                fit.exact,
            )
        )
    world = asset.world(at)
    for obj in scene.nodes():
        position, orientation, _ = world[obj.name]
        s = state[obj.name]
        export.world[obj.name] = (
            float(np.linalg.norm(position - s["position"], axis=1).max()),
            float(angle_degrees(_ours(orientation), s["orientation"]).max()),
        )


def _ours(gltf_rotations: FloatArray) -> FloatArray:
    from core.gltf.convert import quaternions_from_gltf

    return quaternions_from_gltf(gltf_rotations)


def write_export(export: GltfExport, path: str | PathLike[str]) -> None:
    """Write the export atomically: .glb binary, .gltf JSON with the buffer embedded."""
    from core.scene_io import write_atomic

    binary = str(path).lower().endswith(".glb")
    write_atomic(path, [export.to_bytes(binary)])
