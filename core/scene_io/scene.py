"""The scene codec: the header (format, version, migrations), objects, the camera, names and
parent cycles; the kinds inside an object are the other codecs'.

Objects are a list in order, each with a unique "name"; parents and look-at targets refer to
names. A file newer than ``FORMAT_VERSION`` or of another format is refused before anything else
is read; an older one is migrated version by version (``_MIGRATIONS``) and then read as the
current one.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from core.expressions import Expression
from core.render import RenderSettings, is_colour
from core.scene import (
    DEFAULT_MODEL,
    DEFAULT_NEAR,
    FOV_CHANNEL,
    MODELS,
    VISIBLE_CHANNEL,
    Camera,
    Scene,
    SceneObject,
    expression_problems,
)
from core.scene_io.checks import (
    BigInteger,
    Problems,
    Reader,
    Where,
    positive,
    render,
    show,
    text_problem,
)
from core.scene_io.markers import markers_to_list, read_markers, read_preview_range
from core.scene_io.orientations import Scope, read_orientation, write_orientation
from core.scene_io.paths import PATHS
from core.scene_io.render import read_render, render_to_dict
from core.scene_io.shapes import read_shape, write_shape
from core.scene_io.timings import TIMINGS
from core.scene_io.tracks import EXPRESSION_FIELD, read_tracks, write_track
from core.timing import PathMotion
from core.transform import Transform

__all__ = [
    "CAMERA_FIELDS",
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "OBJECT_FIELDS",
    "OFFSET_FIELDS",
    "SCENE_FIELDS",
    "scene_from_dict",
    "scene_to_dict",
]

FORMAT_NAME = "inbetweener-scene"
"""The value of the "format" field of every scene file."""
FORMAT_VERSION = 1
"""The newest file version this program reads, and the one it writes."""

OBJECT_FIELDS = (
    "name", "parent", "parent_offset", "scale", "colour", "model", "size", "path", "timing",
    "orientation", "tracks", "shape",
)  # fmt: skip
"""The fields of an object (a camera has ``CAMERA_FIELDS`` too), in file order."""
CAMERA_FIELDS = ("fov", "near", "far")
"""A camera's own fields: the vertical field of view and the clipping distances."""
OFFSET_FIELDS = ("position", "orientation", "scale")
"""The fields of an object's "parent_offset", each optional (the identity's by default)."""
SCENE_FIELDS = (
    "format", "version", "fps", "frame_range", "objects", "camera", "render", "markers",
    "preview_range",
)  # fmt: skip
"""The top-level fields, in file order ("camera", "render", "markers" and "preview_range"
optional)."""

# One migration per version: _MIGRATIONS[n] turns a version-n document into version n + 1.
_MIGRATIONS: dict[int, Callable[[dict[str, Any]], dict[str, Any]]] = {}


def _field_of_view(x: float) -> bool:
    return 0.0 < x < 180.0


# --- reading ---------------------------------------------------------------------------------


def _read_object(
    reader: Reader, data: Mapping[str, Any], where: Where, names: Mapping[str, Any], camera: bool
) -> SceneObject | None:
    before = reader.count
    optional = OBJECT_FIELDS[1:] + (CAMERA_FIELDS if camera else ())
    required = () if camera else ("name",)
    reader.fields(data, where, required, ("name", *optional) if camera else optional)
    name = data.get("name", "camera")
    named = isinstance(name, str) and bool(name)  # _names reported a bad one
    parent = data.get("parent")
    if parent is not None:
        parent = reader.string(parent, (*where, "parent"), "an object name or null")
        if parent is not None and parent == name:
            reader.problem((*where, "parent"), f"{show(name)} cannot be its own parent")
        elif parent is not None and parent not in names:
            reader.problem((*where, "parent"), f"no object named {show(parent)}")
    offset = None
    if "parent_offset" in data:
        offset = _read_offset(reader, data["parent_offset"], (*where, "parent_offset"))
    scale = 1.0
    if "scale" in data:
        value = reader.number(data["scale"], (*where, "scale"), "a finite number > 0", positive)
        scale = 1.0 if value is None else value
    curve = None
    motion = None
    if "path" in data:
        curve = PATHS.read(reader, data["path"], (*where, "path"))
        if "timing" not in data:
            reader.problem((*where, "timing"), "required field missing (an object with a path)")
    elif "timing" in data:
        reader.problem((*where, "timing"), "a timing needs a path (the object has none)")
    if "timing" in data and "path" in data:
        timing = TIMINGS.read(reader, data["timing"], (*where, "timing"), curve)
        if timing is not None and curve is not None:
            motion = reader.build((*where, "path"), PathMotion, curve, timing)
    orientation = None
    if "orientation" in data:
        found = data["orientation"]
        scope = Scope(has_path="path" in data, names=names)
        orientation = read_orientation(reader, found, (*where, "orientation"), scope)
        if (
            isinstance(found, Mapping)
            and found.get("mode") == "look-at"
            and isinstance(found.get("target"), str)
            and found["target"] == name
        ):
            reader.problem((*where, "orientation", "target"), "an object cannot look at itself")
    tracks = None
    expressions = None
    if "tracks" in data:
        channels = read_tracks(reader, data["tracks"], (*where, "tracks"))
        if channels is not None:
            tracks = {c: t for c, t in channels.items() if not isinstance(t, Expression)}
            expressions = {c: t for c, t in channels.items() if isinstance(t, Expression)}
    shape = None
    if "shape" in data:
        shape = read_shape(reader, data["shape"], (*where, "shape"))
    look = _read_look(reader, data, where)
    if tracks is not None:
        _check_channel_values(reader, tracks, (*where, "tracks"), camera)
    extra: dict[str, Any] = {}
    if camera:
        extra = _read_lens(reader, data, where)
    if reader.count != before or not named:
        return None
    if camera:
        cam: Camera | None = reader.build(
            where, Camera, name, parent, motion, orientation, tracks, scale,
            parent_offset=offset, expressions=expressions, **extra, **look,
        )  # fmt: skip
        if cam is not None:
            cam.shape = shape
        return cam
    built: SceneObject | None = reader.build(
        where, SceneObject, name, parent, motion, orientation, tracks, scale, offset, expressions,
        shape,
        **look,
    )  # fmt: skip
    return built


def _read_look(reader: Reader, data: Mapping[str, Any], where: Where) -> dict[str, Any]:
    """How an object is drawn: "colour" ("#rrggbb"), "model" (``MODELS``), "size" (> 0)."""
    look: dict[str, Any] = {}
    if "colour" in data:
        if is_colour(data["colour"]):
            look["colour"] = data["colour"]
        else:
            reason = f"expected a colour #rrggbb (e.g. #8b9bb4), got {show(data['colour'])}"
            reader.problem((*where, "colour"), reason)
    if "model" in data:
        if isinstance(data["model"], str) and data["model"] in MODELS:
            look["model"] = data["model"]
        else:
            reason = f"expected one of {', '.join(MODELS)}, got {show(data['model'])}"
            reader.problem((*where, "model"), reason)
    if "size" in data:
        size = reader.number(data["size"], (*where, "size"), "a finite number > 0", positive)
        if size is not None:
            look["size"] = size
    return look


def _read_lens(reader: Reader, data: Mapping[str, Any], where: Where) -> dict[str, Any]:
    """A camera's "fov" (degrees in (0, 180)), "near" and "far" (0 < near < far)."""
    lens: dict[str, Any] = {}
    if "fov" in data:
        fov = reader.number(
            data["fov"], (*where, "fov"), "a number of degrees in (0, 180)", _field_of_view
        )
        if fov is not None:
            lens["fov"] = fov
    for field in ("near", "far"):
        if field in data:
            value = reader.number(
                data[field], (*where, field), "a distance > 0 (scene units)", positive
            )
            if value is not None:
                lens[field] = value
    near, far = lens.get("near"), lens.get("far")
    if far is not None and not (near if near is not None else DEFAULT_NEAR) < far:
        shown = "the default near" if near is None else f"near ({show(data['near'])})"
        reader.problem((*where, "far"), f"expected a distance above {shown}, got {show(far)}")
    return lens


def _check_channel_values(
    reader: Reader, tracks: Mapping[str, Any], where: Where, camera: bool
) -> None:
    """A "visible" track's keys are 0 or 1; a camera's "fov" keys are degrees in (0, 180)."""
    checks: list[tuple[str, str, Callable[[Any], Any]]] = [
        (VISIBLE_CHANNEL, "0 (hidden) or 1 (shown)", lambda v: (v == 0.0) | (v == 1.0)),
    ]
    if camera:
        checks.append((FOV_CHANNEL, "degrees in (0, 180)", lambda v: (v > 0.0) & (v < 180.0)))
    for channel, what, check in checks:
        track = tracks.get(channel)
        if track is None:
            continue
        values = np.asarray(track.values, dtype=np.float64)
        bad = np.flatnonzero(~check(values))
        if bad.size:
            index = int(bad[0])
            reader.problem(
                (*where, channel, "values", index), f"expected {what}, got {float(values[index])!r}"
            )


def _read_offset(reader: Reader, data: Any, where: Where) -> Transform | None:
    """An object's "parent_offset": {position, orientation, scale}, each optional."""
    before = reader.count
    if reader.fields(data, where, (), OFFSET_FIELDS) is None:
        return None
    position = orientation = None
    scale = 1.0
    if "position" in data:
        position = reader.vector(data["position"], (*where, "position"), 3, "[x, y, z]")
    if "orientation" in data:
        orientation = reader.vector(
            data["orientation"], (*where, "orientation"), 4, "[w, x, y, z]",
            nonzero="the zero quaternion is not a rotation",
        )  # fmt: skip
    if "scale" in data:
        value = reader.number(data["scale"], (*where, "scale"), "a finite number > 0", positive)
        scale = 1.0 if value is None else value
    if reader.count != before:
        return None
    built: Transform | None = reader.build(
        where, Transform, (0.0, 0.0, 0.0) if position is None else position, orientation, scale
    )
    return built


def _expression_problems(
    reader: Reader,
    objects: list[SceneObject | None],
    camera: SceneObject | None,
    names: Mapping[str, Any],
) -> None:
    """Report what expression channels read that is not there, and dependency cycles through
    them, at ``objects[i].tracks.CHANNEL.expression`` (with the column in the expression)."""
    nodes: dict[str, SceneObject] = {obj.name: obj for obj in objects if obj is not None}
    if camera is not None:
        nodes[camera.name] = camera
    for problem in expression_problems(nodes):
        at = (*names[problem.object], "tracks", problem.channel, EXPRESSION_FIELD)
        column = "" if problem.column is None else f"column {problem.column}: "
        reader.problem(at, f"{column}{problem.reason}")


def _header(reader: Reader, data: Any) -> bool:
    """Check format and version first: whether the rest can be read at all."""
    if not isinstance(data, Mapping):
        reader.problem((), f"expected a JSON object at the top level, got {show(data)}")
        return False
    if "format" not in data:
        reader.problem(("format",), f"required field missing (expected {show(FORMAT_NAME)})")
        return False
    if data["format"] != FORMAT_NAME:
        reader.problem(
            ("format",),
            f"expected {show(FORMAT_NAME)}, got {show(data['format'])}: not a scene file",
        )
        return False
    version = data.get("version")
    if "version" not in data:
        reader.problem(("version",), "required field missing")
        return False
    if isinstance(version, BigInteger) and not version.text.startswith("-"):
        version = math.inf  # an integer, just far too long to convert: newer than any
    elif isinstance(version, BigInteger):
        version = -math.inf
    elif type(version) is not int:
        shown = repr(version) if isinstance(version, float) else show(version)
        reader.problem(("version",), f"expected an integer, got {shown}")
        return False
    if version > FORMAT_VERSION:
        newer = show(data["version"]) if version == math.inf else str(version)
        reader.problem(
            ("version",),
            f"version {newer} is newer than this Inbetweener understands "
            f"({FORMAT_VERSION}); upgrade Inbetweener to open this file",
        )
        return False
    if version < 1:
        reader.problem(("version",), f"expected a version from 1 to {FORMAT_VERSION}")
        return False
    return True


def _names(reader: Reader, objects: list[Any], camera: Any) -> dict[str, Any]:
    """Object name → its path; reports missing, bad and duplicate names."""
    names: dict[str, Any] = {}
    entries: list[tuple[Where, Any]] = [(("objects", i), item) for i, item in enumerate(objects)]
    if isinstance(camera, Mapping):
        entries.append((("camera",), camera))
    for where, item in entries:
        if not isinstance(item, Mapping) or ("name" not in item and where != ("camera",)):
            continue
        name = item.get("name", "camera")
        if reader.string(name, (*where, "name")) is None:
            continue
        if name in names:
            reader.problem(
                (*where, "name"), f"duplicate name {show(name)} (also {render(names[name])})"
            )
        else:
            names[name] = where
    return names


def _order_key(where: Where) -> tuple[int, int]:
    return (1, 0) if where[0] == "camera" else (0, int(where[1]))


def _parent_cycles(reader: Reader, objects: list[Any], camera: Any) -> None:
    """Report each parent cycle once, at its member that comes first in the file.

    One walk up the parents per object, stopping at an object an earlier walk passed: linear in
    the number of objects, however long the chains."""
    parents: dict[str, tuple[str, Where]] = {}
    entries: list[tuple[Where, Any]] = [(("objects", i), item) for i, item in enumerate(objects)]
    entries.append((("camera",), camera))
    for where, item in entries:
        if isinstance(item, Mapping):
            name, parent = item.get("name", "camera"), item.get("parent")
            if isinstance(name, str) and isinstance(parent, str) and name != parent:
                parents.setdefault(name, (parent, where))
    walked: dict[str, int] = {}  # name → the walk that passed it
    for walk, start in enumerate(parents):
        chain_names: list[str] = []
        current = start
        while current in parents and current not in walked:
            walked[current] = walk
            chain_names.append(current)
            current = parents[current][0]
        if walked.get(current) != walk:
            continue  # the top of a chain, or where an earlier walk went on (its cycle is known)
        loop = chain_names[chain_names.index(current) :]
        first = min(loop, key=lambda n: _order_key(parents[n][1]))
        at = loop.index(first)
        ordered = loop[at:] + loop[:at]
        shown = " → ".join(show(n) for n in [*ordered, ordered[0]])
        reader.problem((*parents[first][1], "parent"), f"parent cycle: {shown}")


def _read_scene(reader: Reader, data: Any) -> Scene | None:
    if not _header(reader, data):
        return None
    version = data["version"]
    while version < FORMAT_VERSION:
        data = _MIGRATIONS[version](dict(data))
        version += 1
    reader.fields(data, (), SCENE_FIELDS[:5], SCENE_FIELDS[5:])
    fps = None
    if "fps" in data:
        fps = reader.number(data["fps"], ("fps",), "a finite number > 0", positive)
    frame_range = None
    if "frame_range" in data:
        frame_range = reader.vector(
            data["frame_range"], ("frame_range",), 2, "[first, last] frames"
        )
        if frame_range is not None and not frame_range[0] <= frame_range[1]:
            reader.problem(
                ("frame_range",), f"expected first ≤ last, got {show(data['frame_range'])}"
            )
    objects_data = data.get("objects", [])
    if not isinstance(objects_data, list):
        reader.problem(("objects",), f"expected a list of objects, got {show(objects_data)}")
        objects_data = []
    camera_data = data.get("camera")
    names = _names(reader, objects_data, camera_data)
    objects: list[SceneObject | None] = []
    for i, item in enumerate(objects_data):
        if isinstance(item, Mapping):
            objects.append(_read_object(reader, item, ("objects", i), names, camera=False))
        else:
            reader.problem(("objects", i), f"expected an object, got {show(item)}")
    camera = None
    if camera_data is not None:
        if isinstance(camera_data, Mapping):
            camera = _read_object(reader, camera_data, ("camera",), names, camera=True)
        else:
            reader.problem(("camera",), f"expected an object or null, got {show(camera_data)}")
    _parent_cycles(reader, objects_data, camera_data)
    render_settings = None
    if "render" in data:
        render_settings = read_render(reader, data["render"], ("render",))
    markers = None
    if "markers" in data:
        markers = read_markers(reader, data["markers"], ("markers",))
    preview = None
    if "preview_range" in data:
        preview = read_preview_range(reader, data["preview_range"], ("preview_range",))
    if reader.count:
        return None
    _expression_problems(reader, objects, camera, names)
    if reader.count:
        return None
    assert frame_range is not None
    built: Scene | None = reader.build(
        ("objects",), Scene, fps, (frame_range[0], frame_range[1]), objects, camera
    )
    if built is not None and render_settings is not None:
        built.render = render_settings
    if built is not None:
        built.markers = markers or ()
        built.preview_range = preview
    return built


def scene_from_dict(data: Any) -> Scene:
    """A new Scene from a parsed scene file, or a ``SceneFileError`` listing every problem.

    Pure: nothing outside the returned scene is created or changed.
    """
    reader = Reader()
    scene = _read_scene(reader, data)
    result: Scene = reader.result(scene)
    return result


# --- writing ---------------------------------------------------------------------------------


def _name_problem(problems: Problems, where: Where, text: Any) -> None:
    if isinstance(text, str):
        reason = text_problem(text)
        if reason is not None:
            problems.problem(where, f"cannot store {show(text)}: {reason}")


def _write_object(obj: SceneObject, problems: Problems, where: Where) -> dict[str, Any]:
    out: dict[str, Any] = {"name": obj.name}
    _name_problem(problems, (*where, "name"), obj.name)
    if obj.parent is not None:
        out["parent"] = obj.parent
    offset = obj.parent_offset
    if not offset.is_identity:
        out["parent_offset"] = {
            "position": offset.position.tolist(),
            "orientation": offset.quaternion.tolist(),
            "scale": offset.scale,
        }
    if obj.scale != 1.0:
        out["scale"] = obj.scale
    if obj.colour != obj.default_colour:
        out["colour"] = obj.colour
    if obj.model != DEFAULT_MODEL:
        out["model"] = obj.model
    if obj.size != 1.0:
        out["size"] = obj.size
    motion = obj.position
    if motion is not None:
        if hasattr(motion, "timing"):
            out["path"] = PATHS.write(motion.path, problems, (*where, "path"))
            out["timing"] = TIMINGS.write(motion.timing, problems, (*where, "timing"), motion.path)
        else:
            problems.problem((*where, "path"), f"cannot store a {type(motion).__name__} position")
    out["orientation"] = write_orientation(obj.orientation, problems, (*where, "orientation"))
    if isinstance(obj, Camera):
        out["fov"] = obj.fov
        if obj.near != DEFAULT_NEAR:
            out["near"] = obj.near
        if obj.far is not None:
            out["far"] = obj.far
    if obj.tracks or obj.expressions:
        tracks: dict[str, Any] = {}
        for channel, track in [*obj.tracks.items(), *obj.expressions.items()]:
            at = (*where, "tracks", channel)
            _name_problem(problems, at, channel)
            if channel in tracks:
                problems.problem(at, "the channel is both keyed and an expression")
            tracks[channel] = write_track(track, problems, at)
        out["tracks"] = tracks
    if obj.shape is not None:
        out["shape"] = write_shape(obj.shape, problems, (*where, "shape"))
    return out


def scene_to_dict(scene: Scene, *, arrays: bool = False) -> dict[str, Any]:
    """The scene as plain JSON types in the file layout (inverse of ``scene_from_dict``);
    arrays: track columns stay numpy arrays (for the file writer, which encodes them directly).

    What cannot be stored raises a ``SceneFileError`` naming each place, as loading does.
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene: expected a Scene, got {type(scene).__name__}")
    problems = Problems(arrays)
    objects = [
        _write_object(obj, problems, ("objects", index))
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
        out["camera"] = _write_object(scene.camera, problems, ("camera",))
    if scene.render != RenderSettings():
        out["render"] = render_to_dict(scene.render)
    if scene.markers:
        out["markers"] = markers_to_list(scene.markers, problems)
    if scene.preview_range is not None:
        out["preview_range"] = list(scene.preview_range)
    result: dict[str, Any] = problems.result(out)
    return result
