"""A glTF 2.0 file as a scene: nodes become objects, the first camera the scene camera, and each
animation's node channels tracks and keyed orientations.

- Hierarchy: a node's parent is its object's parent; its rest TRS is the object's transform when
  no channel drives it (translation as one-key x/y/z tracks, rotation as a fixed orientation,
  a uniform scale as the object's scale).
- Translation and scale channels become tracks ("x", "y", "z"; "scale"): LINEAR → linear keys,
  STEP → constant keys, CUBICSPLINE → free Bézier keys with handles at thirds of each segment,
  (Δf/3, Δf·m/3) from the key for a tangent m per frame, which is the Hermite segment exactly.
- Rotation channels become keyed orientations: LINEAR → slerp keys; STEP → each key held and a
  turn within ``STEP_HOLD`` frames before the next; CUBICSPLINE → slerp keys fitted to the spline
  within the rotation tolerance (every frame and 8 sub-frames, like the exporter), its largest
  deviation reported.
- Frame = time × fps. The frame range is the exporter's (scene extras) when the file is ours,
  else that of the keys.

What the scene cannot hold is reported by name and left out: non-uniform or non-positive scale,
morph target weights, channels of extension pointers or without a node, a second channel for
the same property, orthographic cameras. The nodes that only hold our own dart are skipped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from core.curve import FloatArray
from core.gltf.convert import fov_from_yfov, frames_from_times, quaternions_from_gltf
from core.gltf.export import DEFAULT_ROTATION_TOLERANCE, MODEL_MARK
from core.gltf.interpolate import align_hemisphere, angle_degrees
from core.gltf.reader import Asset, Channel, Node, Sampler, read_gltf
from core.gltf.sampling import Fitter, check_frames
from core.orientation import FixedOrientation, KeyedOrientation
from core.quaternion import Quaternion
from core.scene import DEFAULT_FOV, Camera, Scene, SceneObject
from core.track import Track

__all__ = [
    "DEFAULT_FPS",
    "STEP_HOLD",
    "ImportReport",
    "ImportedChannel",
    "import_gltf",
    "scene_from_asset",
]

DEFAULT_FPS = 24.0
"""Frames per second of an imported scene unless told (frame = time × fps)."""
STEP_HOLD = 1e-3
"""A STEP rotation turns to its next key within this many frames before it."""
_UNIFORM = 1e-6  # scale components equal within this relative difference are uniform


@dataclass(frozen=True)
class ImportedChannel:
    """One channel as imported: object, target path, the glTF interpolation, the keys written,
    and the largest deviation of the scene from the file's sampler (units or degrees)."""

    node: str
    path: str
    interpolation: str
    keys: int
    deviation: float


@dataclass
class ImportReport:
    """What an import made and what it left out (each skipped item a line naming it)."""

    channels: list[ImportedChannel] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    camera: str | None = None
    objects: int = 0


def import_gltf(
    path: str | PathLike[str],
    fps: float = DEFAULT_FPS,
    rotation_tolerance: float = DEFAULT_ROTATION_TOLERANCE,
) -> tuple[Scene, ImportReport]:
    """Read a .glb or .gltf file as a scene (``GltfError`` names what is wrong with a bad one)."""
    return scene_from_asset(read_gltf(Path(path)), fps, rotation_tolerance)


def _names(asset: Asset, kept: list[int]) -> dict[int, str]:
    names: dict[int, str] = {}
    taken: set[str] = set()
    for i in kept:
        base = asset.nodes[i].name or f"node{i}"
        name, number = base, 2
        while name in taken:
            name, number = f"{base}#{number}", number + 1
        taken.add(name)
        names[i] = name
    return names


def _is_ours(node: Node) -> bool:
    extras = node.extras
    return isinstance(extras, dict) and extras.get("inbetweener") == MODEL_MARK


def _handles(
    frames: FloatArray, values: FloatArray, tin: FloatArray, tout: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Bézier handles (k, 2) left and right reproducing the Hermite segments: tangents per frame."""
    gaps = np.diff(frames)
    before = np.concatenate([gaps[:1], gaps])  # the segment each left handle belongs to
    after = np.concatenate([gaps, gaps[-1:]])
    left = np.stack([frames - before / 3.0, values - before * tin / 3.0], axis=1)
    right = np.stack([frames + after / 3.0, values + after * tout / 3.0], axis=1)
    return left, right


def _track(
    sampler: Sampler, frames: FloatArray, values: FloatArray, column: int, fps: float
) -> Track:
    if sampler.interpolation == "CUBICSPLINE" and frames.size >= 2:
        assert sampler.in_tangents is not None and sampler.out_tangents is not None
        tin = sampler.in_tangents[:, column] / fps
        tout = sampler.out_tangents[:, column] / fps
        left, right = _handles(frames, values, tin, tout)
        return Track.from_keys(frames, values, "bezier", "free", left=left, right=right)
    kind = "constant" if sampler.interpolation == "STEP" else "linear"
    return Track.from_keys(frames, values, kind, "linear")


def _dense(frames: FloatArray) -> FloatArray:
    """Every frame and 8 sub-frames over the keys, and the keys: where a fit is checked."""
    first, last = float(frames[0]), float(frames[-1])
    return check_frames(first, last, frames)


def _probes(frames: FloatArray) -> FloatArray:
    """The keys and a quarter, half and three quarters of each segment: enough to measure a
    conversion that is exact by construction (a mistake shows inside every segment)."""
    inner = frames[:-1, None] + np.diff(frames)[:, None] * np.array([0.25, 0.5, 0.75])
    return np.sort(np.concatenate([frames, inner.ravel()]))


def scene_from_asset(
    asset: Asset, fps: float = DEFAULT_FPS, rotation_tolerance: float = DEFAULT_ROTATION_TOLERANCE
) -> tuple[Scene, ImportReport]:
    """The scene a read glTF asset describes, and the report of what was made and left out."""
    if not (math.isfinite(fps) and fps > 0.0):
        raise ValueError(f"fps: expected a finite number above 0, got {fps!r}")
    report = ImportReport()
    kept = [i for i in asset.scene_nodes if not _is_ours(asset.nodes[i])]
    names = _names(asset, kept)
    camera_node = None
    for i in kept:
        node = asset.nodes[i]
        if node.camera is None:
            continue
        kind = asset.cameras[node.camera].get("type")
        if kind == "perspective" and camera_node is None:
            camera_node = i
        elif kind != "perspective":
            report.skipped.append(
                f"nodes[{i}] ({names[i]!r}): {kind} camera (only perspective "
                "cameras are held), imported as an object"
            )
        else:
            report.skipped.append(
                f"nodes[{i}] ({names[i]!r}): a second camera, imported as an object"
            )
    meshes = [i for i in kept if asset.nodes[i].mesh is not None]
    if meshes:
        report.skipped.append(
            f"meshes of {len(meshes)} node(s) not imported (Inbetweener draws its own dart)"
        )

    driven: dict[tuple[int, str], Channel] = {}
    for channel in asset.channels:
        if channel.node is None:
            report.skipped.append(f"{channel.where}: no target node ({channel.target}), skipped")
            continue
        label = names.get(channel.node, f"node {channel.node}")
        if channel.target == "weights":
            report.skipped.append(f"{channel.where} ({label!r}): morph target weights, skipped")
        elif channel.sampler is None:
            report.skipped.append(
                f"{channel.where} ({label!r}): target {channel.target!r}, skipped"
            )
        elif channel.node not in names:
            if not _is_ours(asset.nodes[channel.node]):
                report.skipped.append(
                    f"{channel.where}: node {channel.node} is in no scene, skipped"
                )
        elif (channel.node, channel.target) in driven:
            first = driven[channel.node, channel.target].where
            report.skipped.append(
                f"{channel.where} ({label!r}): {channel.target} already driven by {first}, skipped"
            )
        else:
            driven[channel.node, channel.target] = channel

    key_frames: list[FloatArray] = []
    objects: list[SceneObject] = []
    camera: Camera | None = None
    for i in kept:
        node = asset.nodes[i]
        name = names[i]
        report.skipped.extend(f"{p} ({name!r})" for p in node.problems)
        parent = names.get(node.parent) if node.parent is not None else None
        tracks: dict[str, Track] = {}
        translation = driven.get((i, "translation"))
        if translation is not None and translation.sampler is not None:
            sampler = translation.sampler
            frames = frames_from_times(sampler.times, fps)
            key_frames.append(frames)
            for column, channel_name in enumerate("xyz"):
                tracks[channel_name] = _track(
                    sampler, frames, sampler.values[:, column], column, fps
                )
            report.channels.append(
                _measured(
                    name,
                    "translation",
                    sampler,
                    frames,
                    fps,
                    lambda f, t=tracks: np.stack([t[c].evaluate(f) for c in "xyz"], axis=1),
                )
            )
        else:
            for column, channel_name in enumerate("xyz"):
                if node.translation[column] != 0.0:
                    tracks[channel_name] = Track.from_keys([0.0], [node.translation[column]])
        scale = 1.0
        scaled = driven.get((i, "scale"))
        if scaled is not None and scaled.sampler is not None:
            sampler = scaled.sampler
            problem = _scale_problem(sampler.values)
            if problem:
                report.skipped.append(f"{scaled.where} ({name!r}): {problem}, skipped")
            else:
                frames = frames_from_times(sampler.times, fps)
                key_frames.append(frames)
                tracks["scale"] = _track(sampler, frames, sampler.values[:, 0], 0, fps)
                report.channels.append(
                    _measured(
                        name,
                        "scale",
                        sampler,
                        frames,
                        fps,
                        lambda f, t=tracks["scale"]: np.repeat(t.evaluate(f)[:, None], 3, axis=1),
                    )
                )
        else:
            problem = _scale_problem(node.scale[None, :])
            if problem:
                report.skipped.append(f"nodes[{i}].scale ({name!r}): {problem}, skipped")
            else:
                scale = float(node.scale[0])
        orientation: Any = FixedOrientation(Quaternion(*quaternions_from_gltf(node.rotation)))
        turned = driven.get((i, "rotation"))
        if turned is not None and turned.sampler is not None:
            orientation, keys, deviation, frames = _rotation(
                turned.sampler, fps, rotation_tolerance
            )
            key_frames.append(frames)
            report.channels.append(
                ImportedChannel(name, "rotation", turned.sampler.interpolation, keys, deviation)
            )
        if i == camera_node:
            yfov = asset.cameras[node.camera or 0].get("perspective", {}).get("yfov")
            fov = DEFAULT_FOV
            if isinstance(yfov, int | float) and 0.0 < yfov < math.pi:
                fov = fov_from_yfov(float(yfov))
            else:
                report.skipped.append(
                    f"cameras[{node.camera}].perspective.yfov: {yfov!r} is not a field of view, "
                    f"{DEFAULT_FOV:g}° used"
                )
            camera = Camera(name, parent, None, orientation, tracks, scale, fov)
            report.camera = name
        else:
            objects.append(SceneObject(name, parent, None, orientation, tracks, scale))
    report.objects = len(objects)
    frame_range = _frame_range(asset, fps, key_frames)
    return Scene(fps, frame_range, objects, camera), report


def _scale_problem(values: FloatArray) -> str | None:
    if np.any(values <= 0.0):
        return "a zero or negative scale (not held)"
    spread = np.max(np.abs(values - values[:, :1]) / values[:, :1])
    if spread > _UNIFORM:
        return "non-uniform scale (only uniform scale is held)"
    return None


def _measured(
    name: str, path: str, sampler: Sampler, frames: FloatArray, fps: float, ours: Any
) -> ImportedChannel:
    """The channel's report row: the scene's values against the sampler at the check frames."""
    if frames.size < 2:
        return ImportedChannel(name, path, sampler.interpolation, int(frames.size), 0.0)
    dense = _probes(frames)
    expected = sampler.evaluate(dense / fps)
    got = ours(dense)
    deviation = float(np.max(np.linalg.norm(got - expected, axis=1)))
    return ImportedChannel(name, path, sampler.interpolation, int(frames.size), deviation)


def _rotation(
    sampler: Sampler, fps: float, tolerance: float
) -> tuple[KeyedOrientation, int, float, FloatArray]:
    """A keyed orientation for a rotation sampler: keys, their count, the largest deviation (°)."""
    frames = frames_from_times(sampler.times, fps)
    ours = align_hemisphere(quaternions_from_gltf(sampler.values))
    if frames.size == 1:
        return KeyedOrientation(frames, ours), 1, 0.0, frames
    if sampler.interpolation == "LINEAR":
        keyed = KeyedOrientation(frames, ours)
    elif sampler.interpolation == "STEP":
        gaps = np.diff(frames)
        hold = np.minimum(STEP_HOLD, gaps / 2.0)
        held = frames[1:] - hold
        both = np.empty(2 * frames.size - 1)
        both[0::2], both[1::2] = frames, held
        quats = np.empty((both.size, 4))
        quats[0::2], quats[1::2] = ours, ours[:-1]
        keyed = KeyedOrientation(both, quats)
    else:
        dense = _dense(frames)
        source = align_hemisphere(quaternions_from_gltf(sampler.evaluate(dense / fps)))
        primary = np.searchsorted(dense, np.union1d(frames, np.round(dense)))
        primary = np.unique(np.clip(primary, 0, dense.size - 1))
        fit = Fitter(dense, source, True, fps, quantize=False).decimate(primary, tolerance)
        keyed = KeyedOrientation(dense[fit.index], source[fit.index])
    dense = _dense(frames) if sampler.interpolation == "CUBICSPLINE" else _probes(frames)
    if sampler.interpolation == "STEP":
        dense = dense[~np.isin(dense, frames)]
    expected = quaternions_from_gltf(sampler.evaluate(dense / fps))
    expected /= np.linalg.norm(expected, axis=1)[:, None]
    got = keyed.orientations(dense)
    deviation = float(np.max(angle_degrees(got, expected)))
    return keyed, int(keyed.frames.size), deviation, frames


def _frame_range(asset: Asset, fps: float, key_frames: list[FloatArray]) -> tuple[float, float]:
    """The exporter's frame range (in this fps) when the file is ours, else the keys'."""
    scenes = asset.json.get("scenes")
    chosen = asset.json.get("scene", 0)
    if isinstance(scenes, list) and isinstance(chosen, int) and 0 <= chosen < len(scenes):
        extras = scenes[chosen].get("extras")
        ours = extras.get("inbetweener") if isinstance(extras, dict) else None
        if isinstance(ours, dict):
            source_fps, frames = ours.get("fps"), ours.get("frames")
            numbers = isinstance(frames, list) and len(frames) == 2
            if numbers and isinstance(source_fps, int | float) and source_fps > 0:
                first, last = (float(f) / float(source_fps) * fps for f in frames or ())
                if math.isfinite(first) and math.isfinite(last) and first <= last:
                    return first, last
    if key_frames:
        every = np.concatenate(key_frames)
        return float(every.min()), float(every.max())
    return 0.0, 0.0
