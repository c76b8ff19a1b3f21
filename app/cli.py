"""The ``inbetweener`` command line: the editor, and the headless commands ``validate``, ``info``,
``bake``, ``export`` (glTF 2.0), ``import`` (glTF 2.0), ``run`` (a script, the program's
animation language: docs/scripting.md) and ``render`` (frames to PNG, GIF, MP4).

``inbetweener [SCENE]`` opens the editor on SCENE, or with no argument on the built-in example;
``inbetweener --screenshot PATH [SCENE] [--size WxH]`` renders the window offscreen to a PNG and
exits. A first argument that is not a command's name is a scene file.

Headless means no Qt: this module imports only the standard library and ``core`` (numpy and the
``core`` modules lazily, inside the commands; ``app.editor``, and with it Qt, only when the editor
starts), so ``inbetweener --version`` starts in a few tens of milliseconds and every command runs
on a machine without a display. ``render`` draws with the editor's viewport drawing, so it imports
Qt inside the command, after setting Qt's ``offscreen`` platform (no window, no display).

Exit codes: 0 ok; 2 bad input (a bad scene file, a missing or unwritable file, bad arguments —
argparse's own usage errors are 2 too); 1 an internal error (an unexpected exception: a short
message asking for a report; ``--debug`` prints the traceback).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import re
import sys
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any, TextIO

import core
from app.describe import describe_scene, frames_text
from app.scripting import ScriptError, checked_script_result, run_script
from app.scripting import problem_line as _problem_line

if TYPE_CHECKING:
    import numpy as np

    from core.scene import Scene

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_INTERNAL",
    "EXIT_OK",
    "MAX_BAKE_FRAMES",
    "MAX_WINDOW_SIZE",
    "InputError",
    "bake_columns",
    "bake_data",
    "bake_frames",
    "build_editor_parser",
    "build_parser",
    "format_bake_csv",
    "format_bake_json",
    "main",
    "parse_frame_range",
    "parse_window_size",
]

EXIT_OK = 0
"""Exit code: success."""
EXIT_INTERNAL = 1
"""Exit code: an unexpected error inside Inbetweener (a bug to report)."""
EXIT_BAD_INPUT = 2
"""Exit code: bad input — a bad scene file, a missing or unwritable file, bad arguments."""

MAX_BAKE_FRAMES = 10_000_000
"""The most frames one bake may sample (a typo in --step should not exhaust memory)."""
MAX_WINDOW_SIZE = 16384
"""The widest and tallest window --size accepts (pixels)."""
COMMANDS = ("validate", "info", "bake", "run", "export", "import", "render")
"""The headless commands; any other first argument is a scene file for the editor."""
_EDITOR_OPTIONS_WITH_VALUE = ("--screenshot", "--size")

_GRID_TOLERANCE = 1e-9
"""B belongs to the grid A, A + S, … when (B − A) / S is within this of a whole number."""


class InputError(Exception):
    """Bad input: each line is printed on stderr and the command exits with ``EXIT_BAD_INPUT``."""

    def __init__(self, lines: str | Iterable[str]) -> None:
        self.lines = [lines] if isinstance(lines, str) else list(lines)
        super().__init__("\n".join(self.lines))


# -- arguments --------------------------------------------------------------------------------


def parse_frame_range(text: str) -> tuple[float | None, float | None]:
    """``A:B`` (inclusive) as (A, B); either side may be left out (``A:``, ``:B``) to take the
    scene's first or last frame. Raises argparse.ArgumentTypeError with the reason."""
    parts = text.split(":")
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(
            f"expected FIRST:LAST (two frame numbers, inclusive, e.g. 1:100), got {text!r}"
        )
    bounds: list[float | None] = []
    for side, part in zip(("first", "last"), parts, strict=True):
        part = part.strip()
        if not part:
            bounds.append(None)
            continue
        try:
            value = float(part)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected FIRST:LAST with numbers, got {text!r} (the {side} frame {part!r} "
                "is not a number)"
            ) from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(
                f"expected FIRST:LAST with finite numbers, got {text!r}"
            )
        bounds.append(value)
    first, last = bounds
    if first is not None and last is not None and first > last:
        raise argparse.ArgumentTypeError(
            f"expected FIRST ≤ LAST, got {text!r} (the range is inclusive: {last:g}:{first:g}?)"
        )
    return first, last


def _step(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of frames, got {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"expected a finite number above 0, got {text!r}")
    return value


def parse_window_size(text: str) -> tuple[int, int]:
    """``WxH`` (e.g. 1280x800) as (W, H) in pixels, each 1 … MAX_WINDOW_SIZE. Raises
    argparse.ArgumentTypeError with the reason."""
    match = re.fullmatch(r"\s*(\d+)\s*[xX×]\s*(\d+)\s*", text)
    if match is None:
        raise argparse.ArgumentTypeError(
            f"expected WIDTHxHEIGHT in pixels (e.g. 1280x800), got {text!r}"
        )
    width, height = int(match[1]), int(match[2])
    if not (1 <= width <= MAX_WINDOW_SIZE and 1 <= height <= MAX_WINDOW_SIZE):
        raise argparse.ArgumentTypeError(
            f"expected a width and height from 1 to {MAX_WINDOW_SIZE} pixels, got {text!r}"
        )
    return width, height


def _add_editor_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--screenshot",
        metavar="PATH",
        help="render the editor window offscreen to the PNG file PATH and exit",
    )
    parser.add_argument(
        "--size",
        type=parse_window_size,
        metavar="WxH",
        help="window size in pixels, e.g. 1280x800 (the screenshot's default)",
    )


def build_editor_parser() -> argparse.ArgumentParser:
    """The argument parser of ``inbetweener [SCENE] [--screenshot PATH] [--size WxH]``."""
    parser = argparse.ArgumentParser(
        prog="inbetweener",
        description="Open the Inbetweener editor on SCENE (default: the built-in example).",
        epilog="The headless commands: inbetweener {validate,info,bake,run} --help.",
    )
    parser.add_argument("--version", action="version", version=f"inbetweener {core.__version__}")
    parser.add_argument("--debug", action="store_true", help="print the traceback of a crash")
    parser.add_argument(
        "scene", nargs="?", metavar="SCENE", help="a scene file (.json) to open in the editor"
    )
    _add_editor_options(parser)
    return parser


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``inbetweener`` command (its headless commands; its help
    also shows how to start the editor, which ``build_editor_parser`` parses)."""
    debug = argparse.ArgumentParser(add_help=False)
    debug.add_argument(
        "--debug",
        action="store_true",
        default=argparse.SUPPRESS,
        help="print the traceback of an internal error",
    )
    parser = argparse.ArgumentParser(
        prog="inbetweener",
        usage="%(prog)s [-h] [--version] [SCENE] [--screenshot PATH] [--size WxH]\n"
        "       %(prog)s COMMAND ...",
        description="Inbetweener: a curve editor for animators, and its headless command line. "
        "With no COMMAND it opens the editor on SCENE (a scene file, .json), or on the built-in "
        "example when no SCENE is given.",
        epilog="Exit codes: 0 ok, 2 bad input (scene file, arguments), 1 internal error.",
    )
    parser.add_argument("--version", action="version", version=f"inbetweener {core.__version__}")
    parser.add_argument("--debug", action="store_true", help=argparse.SUPPRESS)
    _add_editor_options(parser)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")

    validate = commands.add_parser(
        "validate",
        parents=[debug],
        help="check scene files",
        description="Check scene files: 'ok: FILE' on stdout for each good one; for a bad one, "
        "one line per problem on stderr ('FILE: json.path: reason') and exit code 2.",
    )
    validate.add_argument("scenes", nargs="+", metavar="SCENE", help="a scene file (.json)")
    validate.set_defaults(run=_run_validate)

    info = commands.add_parser(
        "info",
        parents=[debug],
        help="describe a scene",
        description="Describe a scene: fps, frame range, objects (parent, position, "
        "orientation, path length) and tracks (key counts, frame ranges).",
    )
    info.add_argument("scene", metavar="SCENE", help="a scene file (.json)")
    info.set_defaults(run=_run_info)

    bake = commands.add_parser(
        "bake",
        parents=[debug],
        help="sample a scene's world transforms and tracks at frames",
        description="Sample every object's world position, orientation (w, x, y, z, the seed's "
        "convention) and speed (scene units per frame), and every track, at the frames "
        "FIRST, FIRST + STEP, … up to LAST (inclusive).",
    )
    bake.add_argument("scene", metavar="SCENE", help="a scene file (.json)")
    bake.add_argument(
        "--frames",
        type=parse_frame_range,
        default=(None, None),
        metavar="FIRST:LAST",
        help="inclusive frame range (default: the scene's); a side may be left out (10:, :50)",
    )
    bake.add_argument(
        "--step",
        type=_step,
        default=1.0,
        metavar="S",
        help="frames between samples, may be fractional (default: 1)",
    )
    bake.add_argument(
        "--format", choices=("json", "csv"), default="json", help="output format (default: json)"
    )
    bake.add_argument(
        "-o",
        "--output",
        metavar="FILE",
        default="-",
        help="write to FILE (atomically) instead of stdout",
    )
    bake.set_defaults(run=_run_bake)
    _add_gltf_commands(commands, debug)
    _add_render_command(commands, debug)
    _add_run_command(commands, debug)
    return parser


def _add_run_command(commands: Any, debug: argparse.ArgumentParser) -> None:
    run = commands.add_parser(
        "run",
        parents=[debug],
        help="run a Python script on a scene (the animation language)",
        description="Run the Python script SCRIPT with the global 'scene': SCENE loaded, or a new "
        "empty core.scene.Scene. What the script leaves in 'scene' is validated and saved to "
        "OUT (exit 2 listing the problems if it is not a valid scene), or described as 'info' "
        "does without -o. A script error prints the script's traceback and exits 1. Running a "
        "script is the only command that runs code: see docs/scripting.md.",
    )
    run.add_argument("script", metavar="SCRIPT", help="a Python script (.py)")
    run.add_argument("scene", nargs="?", metavar="SCENE", help="a scene file (.json) to start from")
    run.add_argument(
        "-o", "--output", metavar="OUT", help="save the resulting scene to OUT (.json, atomically)"
    )
    run.add_argument(
        "--frames",
        type=parse_frame_range,
        default=(None, None),
        metavar="FIRST:LAST",
        help="set the scene's frame range before the script runs (a side may be left out)",
    )
    run.set_defaults(run=_run_run)


# -- scene files ------------------------------------------------------------------------------


def _os_reason(error: OSError) -> str:
    return error.strerror or str(error)


def _load(path: str) -> Scene:
    """The scene in ``path``; a bad or unreadable file raises InputError (one line per problem)."""
    from core.scene_io import SceneFileError, load_scene

    try:
        return load_scene(path)
    except SceneFileError as error:
        problems = list(error.problems) or [("", str(error))]
        raise InputError(_problem_line(path, p, r) for p, r in problems) from error
    except OSError as error:
        raise InputError(_problem_line(path, "", _os_reason(error))) from error


def _run_validate(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from core.scene_io import validate_file

    code = EXIT_OK
    for path in args.scenes:
        try:
            problems = validate_file(path)
        except OSError as error:
            problems = [("", _os_reason(error))]
        if problems:
            code = EXIT_BAD_INPUT
            for json_path, reason in problems:
                print(_problem_line(path, json_path, reason), file=err)
        else:
            print(f"ok: {path}", file=out)
    return code


# -- info -------------------------------------------------------------------------------------


def _run_info(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    scene = _load(args.scene)
    out.write(describe_scene(scene, args.scene))
    return EXIT_OK


# -- bake -------------------------------------------------------------------------------------


def bake_frames(first: float, last: float, step: float = 1.0) -> np.ndarray:
    """The frames first, first + step, … ≤ last (last included when it lands on the grid within
    a relative 1e-9 of a step, and then exactly ``last``). Raises InputError for too many."""
    import numpy as np

    if not (math.isfinite(step) and step > 0.0):
        raise InputError(f"--step: expected a finite number above 0, got {step!r}")
    if not first <= last:
        raise InputError(f"--frames: expected FIRST ≤ LAST, got {first!r}:{last!r}")
    intervals = (last - first) / step
    count = math.floor(intervals + _GRID_TOLERANCE) + 1
    if count > MAX_BAKE_FRAMES:
        raise InputError(
            f"--step: {frames_text(first, last)} in steps of {step:g} is {count} frames "
            f"(at most {MAX_BAKE_FRAMES} per bake)"
        )
    frames = first + step * np.arange(count, dtype=np.float64)
    if abs(intervals - (count - 1)) <= _GRID_TOLERANCE:
        frames[-1] = last
    return frames


def _baked_channels(scene: Scene, frames: np.ndarray) -> Iterator[tuple[str, str, np.ndarray]]:
    """(object, channel, values (N,)) of every channel the bake writes, objects in scene order
    then the camera: each keyed or expression channel ("visible" as the 0 or 1 it draws with, a
    camera's "fov" as it zooms), a camera's constant fov when it has no fov channel, the
    orientation mode's own bank track ("orientation.bank", degrees) and a distance-time track
    timing ("timing", the arc-length fraction the path motion uses)."""
    import numpy as np

    from core.scene import FOV_CHANNEL, VISIBLE_CHANNEL, Camera
    from core.timing import TrackTiming

    channels = scene.channels(frames)  # keyed tracks and expression channels
    for obj in scene.nodes():
        for channel, values in channels[obj.name].items():
            if channel == VISIBLE_CHANNEL:
                values = obj.visible(frames).astype(np.float64)
            elif channel == FOV_CHANNEL and isinstance(obj, Camera):
                values = obj.fov_at(frames)
            yield obj.name, channel, values
        if isinstance(obj, Camera) and FOV_CHANNEL not in channels[obj.name]:
            yield obj.name, FOV_CHANNEL, obj.fov_at(frames)
        bank = getattr(obj.orientation, "bank", None)
        if bank is not None:
            values = np.asarray(bank.evaluate(frames), dtype=np.float64).reshape(frames.shape)
            yield obj.name, "orientation.bank", values
        timing = getattr(obj.position, "timing", None)
        if isinstance(timing, TrackTiming):
            values = np.asarray(timing.evaluate(frames), dtype=np.float64).reshape(frames.shape)
            yield obj.name, "timing", values


def bake_data(scene: Scene, frames: np.ndarray) -> dict[str, Any]:
    """The bake of ``scene`` at ``frames``: {"fps", "frames", "objects": {name: {"position" (N, 3),
    "orientation" (N, 4), "speed" (N,), and "shape" (N, points, dim) for an object with key
    shapes}}, "tracks": {"NAME.CHANNEL": (N,)}} as numpy arrays;
    objects in scene order, then the camera; "tracks" holds every channel (``_baked_channels``);
    a track name already taken gets "#2", "#3", …"""

    baked = scene.bake(frames)
    objects = {
        name: {key: values[key] for key in ("position", "orientation", "speed")}
        for name, values in baked.items()
    }
    for name, outline in scene.shapes(frames).items():
        objects[name]["shape"] = outline  # (N, points, dim), in the object's own space
    tracks: dict[str, np.ndarray] = {}
    for name, channel, values in _baked_channels(scene, frames):
        key, number = f"{name}.{channel}", 2
        while key in tracks:  # object "a.b" channel "c" and object "a" channel "b.c"
            key, number = f"{name}.{channel}#{number}", number + 1
        tracks[key] = values
    return {"fps": scene.fps, "frames": frames, "objects": objects, "tracks": tracks}


def non_finite_bake(data: Mapping[str, Any]) -> list[tuple[str, str]]:
    """(JSON path, reason) of each baked array holding a value that is not finite (neither a
    JSON nor a CSV bake can hold one): the first such frame named. A speed is infinite where
    its timing's distance-time curve is vertical (a circ ease's end, or its middle in-out)."""
    import numpy as np

    frames = np.asarray(data["frames"], dtype=np.float64)
    arrays = [
        (f"objects.{name}.{field}", values)
        for name, baked in data["objects"].items()
        for field, values in baked.items()
    ]
    arrays += [(f"tracks.{key}", values) for key, values in data["tracks"].items()]
    problems = []
    for place, values in arrays:
        rows = np.asarray(values, dtype=np.float64).reshape(frames.size, -1)
        bad = ~np.isfinite(rows).all(axis=1)
        if bad.any():
            i = int(np.argmax(bad))
            value = float(rows[i][~np.isfinite(rows[i])][0])
            reason = f"{value!r} at frame {frames[i]:g}: a bake holds finite numbers only"
            if place.endswith(".speed"):
                reason += " (the timing's distance-time curve is vertical there: a circ ease)"
            problems.append((place, reason))
    return problems


def _json(value: Any, pad: str = "") -> str:
    """Mappings one entry per line (indented), arrays and numbers on one line each."""
    import json

    if isinstance(value, Mapping):
        if not value:
            return "{}"
        inner = pad + "  "
        entries = [
            f"{inner}{json.dumps(str(k), ensure_ascii=False)}: {_json(v, inner)}"
            for k, v in value.items()
        ]
        return "{\n" + ",\n".join(entries) + "\n" + pad + "}"
    if hasattr(value, "tolist"):
        value = value.tolist()
    return json.dumps(value, allow_nan=False)


def format_bake_json(data: Mapping[str, Any]) -> str:
    """The bake as JSON text, one line per array; floats exact (repr), NaN refused."""
    ordered = {
        "fps": float(data["fps"]),
        "frames": data["frames"],
        "objects": data["objects"],
        "tracks": data["tracks"],
    }
    return _json(ordered) + "\n"


_TRANSFORM_COLUMNS = ("x", "y", "z", "qw", "qx", "qy", "qz", "speed")


def bake_columns(data: Mapping[str, Any]) -> tuple[list[str], np.ndarray]:
    """CSV column names and a (frames, columns) table: frame; per object NAME.x, .y, .z, .qw,
    .qx, .qy, .qz, .speed (and for a shaped object NAME.shape[i].x, .y, .z per point); then a
    column per track, NAME.CHANNEL — or NAME.tracks.CHANNEL when that name is already taken (a
    track "x" besides the world x)."""
    import numpy as np

    names = ["frame"]
    columns = [np.asarray(data["frames"], dtype=np.float64)[:, None]]
    for name, baked in data["objects"].items():
        names += [f"{name}.{suffix}" for suffix in _TRANSFORM_COLUMNS]
        columns += [baked["position"], baked["orientation"], baked["speed"][:, None]]
        if "shape" in baked:
            outline = np.asarray(baked["shape"], dtype=np.float64)
            axes = "xyz"[: outline.shape[2]]
            names += [f"{name}.shape[{i}].{a}" for i in range(outline.shape[1]) for a in axes]
            columns.append(outline.reshape(outline.shape[0], -1))
    taken = set(names)
    for track_name, values in data["tracks"].items():
        column = track_name
        if column in taken:
            owner, _, channel = track_name.partition(".")
            column = f"{owner}.tracks.{channel}"
            number = 2
            while column in taken:
                column = f"{owner}.tracks.{channel}#{number}"
                number += 1
        taken.add(column)
        names.append(column)
        columns.append(values[:, None])
    return names, np.concatenate(columns, axis=1)


def format_bake_csv(data: Mapping[str, Any]) -> str:
    """The bake as CSV: a header, then one row per frame; floats exact (repr), NaN refused."""
    import csv
    import io

    import numpy as np

    names, table = bake_columns(data)
    if not np.all(np.isfinite(table)):
        raise ValueError("bake: non-finite values in the baked table")
    text = io.StringIO()
    csv.writer(text, lineterminator="\n").writerow(names)
    text.writelines(",".join(map(repr, row)) + "\n" for row in table.tolist())
    return text.getvalue()


def _run_bake(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    scene = _load(args.scene)
    first, last = args.frames
    scene_first, scene_last = scene.frame_range
    first = scene_first if first is None else first
    last = scene_last if last is None else last
    frames = bake_frames(first, last, args.step)
    data = bake_data(scene, frames)
    problems = non_finite_bake(data)
    if problems:
        raise InputError(_problem_line(args.scene, p, r) for p, r in problems)
    text = format_bake_csv(data) if args.format == "csv" else format_bake_json(data)
    if args.output == "-":
        out.write(text)
        out.flush()
        return EXIT_OK
    from core.scene_io import write_atomic

    step = 1 << 20  # characters encoded at a time: one copy of a large bake in memory
    chunks = (text[i : i + step].encode("utf-8") for i in range(0, len(text), step))
    try:
        write_atomic(args.output, chunks)
    except OSError as error:
        raise InputError(
            _problem_line(args.output, "", f"cannot write: {_os_reason(error)}")
        ) from error
    return EXIT_OK


# -- glTF export and import -------------------------------------------------------------------


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"expected a finite number above 0, got {text!r}")
    return value


def _add_gltf_commands(commands: Any, debug: argparse.ArgumentParser) -> None:
    """The ``export`` and ``import`` commands (glTF 2.0)."""
    export = commands.add_parser(
        "export",
        parents=[debug],
        help="write a scene as glTF 2.0 (.glb or .gltf)",
        description="Write the scene as glTF 2.0: a node per object (hierarchy as children, "
        "local TRS), the camera, a dart per object and one animation. Prints, per animated "
        "channel, the sampler kind, the key count and the largest deviation of the file from "
        "the scene at every frame and 8 sub-frames. For Blender use --sampling linear (its "
        "importer replaces CUBICSPLINE tangents by auto handles).",
    )
    export.add_argument("scene", metavar="SCENE", help="a scene file (.json)")
    export.add_argument(
        "-o",
        "--output",
        metavar="OUT",
        required=True,
        help="the file to write: OUT.glb (binary) or OUT.gltf (JSON, buffer embedded)",
    )
    export.add_argument(
        "--frames",
        type=parse_frame_range,
        default=(None, None),
        metavar="FIRST:LAST",
        help="inclusive frame range (default: the scene's); a side may be left out",
    )
    export.add_argument(
        "--sampling",
        choices=("auto", "linear", "cubic"),
        default="auto",
        help="auto: CUBICSPLINE where exact, else LINEAR keys within tolerance (default); "
        "linear: LINEAR (slerp) keys only; cubic: CUBICSPLINE only",
    )
    export.add_argument(
        "--tolerance",
        type=_positive,
        default=1e-4,
        metavar="T",
        help="largest deviation of translations and scales, scene units (default: 1e-4)",
    )
    export.add_argument(
        "--rotation-tolerance",
        type=_positive,
        default=0.01,
        metavar="DEG",
        help="largest deviation of rotations, degrees (default: 0.01)",
    )
    export.set_defaults(run=_run_export)

    imported = commands.add_parser(
        "import",
        parents=[debug],
        help="read a glTF 2.0 file (.glb or .gltf) into a scene file",
        description="Read glTF 2.0 nodes (objects, hierarchy, rest TRS), the first camera and "
        "the animation channels (tracks and keyed orientations) into a scene file; frame = "
        "time × fps. What the scene cannot hold is reported by name and skipped.",
    )
    imported.add_argument("gltf", metavar="IN", help="a .glb or .gltf file")
    imported.add_argument(
        "-o", "--output", metavar="OUT", required=True, help="the scene file to write (.json)"
    )
    imported.add_argument(
        "--fps", type=_positive, default=24.0, metavar="F", help="frames per second (default: 24)"
    )
    imported.set_defaults(run=_run_import)


def _gltf_output(path: str) -> bool:
    """Whether the output is binary (.glb); InputError unless it ends in .glb or .gltf."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in (".glb", ".gltf"):
        raise InputError(f"{path}: expected a .glb or .gltf file name")
    return suffix == ".glb"


def _run_export(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from app.describe import describe_export
    from core.gltf import export_scene
    from core.scene_io import write_atomic

    binary = _gltf_output(args.output)
    scene = _load(args.scene)
    first, last = args.frames
    scene_first, scene_last = scene.frame_range
    first = scene_first if first is None else first
    last = scene_last if last is None else last
    if first > last:
        raise InputError(f"--frames: expected FIRST ≤ LAST, got {first:g}:{last:g}")
    export = export_scene(
        scene, (first, last), args.sampling, args.tolerance, args.rotation_tolerance
    )
    try:
        write_atomic(args.output, [export.to_bytes(binary)])
    except OSError as error:
        raise InputError(
            _problem_line(args.output, "", f"cannot write: {_os_reason(error)}")
        ) from error
    out.write(describe_export(export, args.output))
    over = [c for c in export.channels if c.deviation > c.tolerance]
    for c in over:
        print(
            f"warning: {c.node} {c.path}: deviation {c.deviation:.3g} above the tolerance "
            f"{c.tolerance:g} (a jump in the curve, or float32 rounding)",
            file=err,
        )
    return EXIT_OK


def _run_import(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from app.describe import describe_import
    from core.gltf import GltfError, import_gltf
    from core.scene_io import save_scene

    try:
        scene, report = import_gltf(args.gltf, fps=args.fps)
    except GltfError as error:
        raise InputError(_problem_line(args.gltf, error.path, error.reason)) from error
    except OSError as error:
        raise InputError(_problem_line(args.gltf, "", _os_reason(error))) from error
    try:
        save_scene(scene, args.output)
    except OSError as error:
        raise InputError(
            _problem_line(args.output, "", f"cannot write: {_os_reason(error)}")
        ) from error
    out.write(describe_import(report, args.gltf))
    return EXIT_OK


# -- render -----------------------------------------------------------------------------------

_PARTS_HELP = {
    "grid": "the ground grid",
    "paths": "the motion paths",
    "ticks": "a tick on each path at every whole frame",
    "labels": "names, caption and frame number",
    "axes": "local axes and the world axes",
}


def _colour(text: str) -> str:
    if not re.fullmatch(r"#[0-9a-fA-F]{6}", text):
        raise argparse.ArgumentTypeError(f"expected a colour #rrggbb (e.g. #1e1f22), got {text!r}")
    return text


def _add_render_command(commands: Any, debug: argparse.ArgumentParser) -> None:
    """The ``render`` command: frames drawn as the viewport draws them, to PNG files or a movie."""
    render = commands.add_parser(
        "render",
        parents=[debug],
        help="draw frames to PNG files, a GIF or an MP4, with no window",
        description="Draw the frames FIRST, FIRST + STEP, … LAST as the editor's viewport draws "
        "them, offscreen (no window, no display), through the scene camera unless --view "
        "perspective is given. --out DIR writes DIR/frame_NNNN.png (frame_0012.500.png when the "
        "step or the first frame is fractional); the same command gives the same bytes, and a "
        "range rendered in pieces gives the same files as one run. --gif and --mp4 write a "
        "movie at the scene's fps (or --fps). The scene's render settings apply; the flags "
        "override them. Ctrl+C stops, keeping the frames finished.",
    )
    render.add_argument("scene", metavar="SCENE", help="a scene file (.json)")
    render.add_argument(
        "--frames",
        type=parse_frame_range,
        required=True,
        metavar="FIRST:LAST",
        help="inclusive frame range; a side may be left out for the scene's (10:, :50, :)",
    )
    render.add_argument(
        "--step", type=_step, default=1.0, metavar="S", help="frames between pictures (default: 1)"
    )
    render.add_argument(
        "--size",
        dest="render_size",
        type=_render_size,
        metavar="WxH",
        help="picture size in pixels (default: the scene's render size, 1280x720)",
    )
    looking = render.add_mutually_exclusive_group()
    looking.add_argument(
        "--camera", metavar="NAME", help="look through the camera NAME (default: the scene's)"
    )
    looking.add_argument(
        "--view",
        choices=("perspective",),
        help="perspective: the viewport's free view, framed on the whole scene",
    )
    output = render.add_mutually_exclusive_group(required=True)
    output.add_argument("--out", metavar="DIR", help="write one PNG per frame into DIR")
    output.add_argument("--gif", metavar="FILE", help="write an animated GIF")
    output.add_argument("--mp4", metavar="FILE", help="write an H.264 MP4 (yuv420p: even size)")
    render.add_argument(
        "--fps",
        type=_positive,
        metavar="F",
        help="frames per second of a GIF or MP4 (default: the scene's)",
    )
    render.add_argument("--background", type=_colour, metavar="#RRGGBB", help="background colour")
    for part, what in _PARTS_HELP.items():
        render.add_argument(
            f"--{part}",
            action=argparse.BooleanOptionalAction,
            default=None,
            help=f"draw {what} or not (default: the scene's setting)",
        )
    render.set_defaults(run=_run_render)


def _render_size(text: str) -> tuple[int, int]:
    from core.render import MAX_RENDER_SIZE

    width, height = parse_window_size(text)
    if width > MAX_RENDER_SIZE or height > MAX_RENDER_SIZE:
        raise argparse.ArgumentTypeError(
            f"expected a width and height from 1 to {MAX_RENDER_SIZE} pixels, got {text!r}"
        )
    return width, height


def _duration(seconds: float) -> str:
    seconds = max(0, round(seconds))
    return (
        f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"
        if seconds >= 3600
        else (f"{seconds // 60}:{seconds % 60:02d}")
    )


class _Progress:
    """A one-line progress bar on a terminal: frames done, frames per second, time left (at
    most ten updates a second; nothing when the stream is not a terminal)."""

    def __init__(self, total: int, stream: TextIO) -> None:
        import time

        self.total = total
        self.stream = stream
        self.shown = bool(getattr(stream, "isatty", lambda: False)())
        self.start = time.perf_counter()
        self._last = -1.0

    def line(self, done: int) -> str:
        """The progress text after done frames."""
        import time

        elapsed = time.perf_counter() - self.start
        rate = done / elapsed if elapsed > 0 and done else 0.0
        left = (self.total - done) / rate if rate > 0 else 0.0
        width = 24
        filled = width * done // max(1, self.total)
        bar = "#" * filled + "." * (width - filled)
        return f"[{bar}] {done}/{self.total} frames  {rate:.1f} frames/s  {_duration(left)} left"

    def update(self, done: int) -> None:
        """Show done frames (throttled)."""
        import time

        if not self.shown:
            return
        now = time.perf_counter()
        if done < self.total and now - self._last < 0.1:
            return
        self._last = now
        self.stream.write("\r" + self.line(done))
        self.stream.flush()

    def end(self) -> None:
        """Leave the line."""
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


def _render_settings(args: argparse.Namespace, scene: Scene) -> Any:
    changes: dict[str, Any] = {}
    if args.render_size is not None:
        changes["width"], changes["height"] = args.render_size
    if args.background is not None:
        changes["background"] = args.background
    for part in _PARTS_HELP:
        if getattr(args, part) is not None:
            changes[part] = getattr(args, part)
    return scene.render.with_changes(**changes)


def _writable_folder(path: str) -> None:
    if os.path.isdir(path):
        return
    if os.path.exists(path):
        raise InputError(_problem_line(path, "", "is a file, not a folder (--out takes a folder)"))
    try:
        os.makedirs(path)
    except OSError as error:
        reason = f"cannot make the folder: {_os_reason(error)}"
        raise InputError(_problem_line(path, "", reason)) from error


def _movie_target(path: str) -> None:
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise InputError(_problem_line(path, "", "is a folder, not a file"))
    if not os.path.isdir(folder):
        raise InputError(_problem_line(path, "", f"no such folder: {folder}"))


def _run_render(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    import time

    if args.fps is not None and args.out is not None:
        raise InputError("--fps: only a movie (--gif, --mp4) has a frame rate; --out writes PNGs")
    scene = _load(args.scene)
    first, last = args.frames
    scene_first, scene_last = scene.frame_range
    first = scene_first if first is None else first
    last = scene_last if last is None else last
    if first > last:
        raise InputError(f"--frames: expected FIRST ≤ LAST, got {first:g}:{last:g}")
    bake_frames(first, last, args.step)  # the same limits as a bake
    settings = _render_settings(args, scene)
    camera: str | None = None
    if args.camera is not None:
        if scene.camera is None or scene.camera.name != args.camera:
            have = (
                "the scene has no camera; use --view perspective"
                if scene.camera is None
                else f"the scene's camera is {scene.camera.name!r}"
            )
            raise InputError(f"--camera: no camera named {args.camera!r} ({have})")
        camera = args.camera
    elif args.view is None:
        if scene.camera is not None:
            camera = scene.camera.name
        else:
            print("note: the scene has no camera: rendering the perspective view", file=err)
    kind = "png" if args.out is not None else ("gif" if args.gif is not None else "mp4")
    target = args.out if args.out is not None else (args.gif or args.mp4)
    if kind == "mp4":
        width, height = settings.width - settings.width % 2, settings.height - settings.height % 2
        if width < 2 or height < 2:
            raise InputError(
                f"--size: an mp4 needs at least 2×2 pixels, got {settings.width}×{settings.height}"
            )
        if (width, height) != settings.size:
            print(
                f"note: {settings.width}×{settings.height} rounded down to {width}×{height} "
                "(an mp4 in yuv420p needs an even width and height)",
                file=err,
            )
            settings = settings.with_changes(width=width, height=height)
    if kind == "png":
        _writable_folder(target)
    else:
        _movie_target(target)

    os.environ["QT_QPA_PLATFORM"] = "offscreen"  # before Qt starts: no window, no display
    from app import render

    frames = render.render_frames(first, last, args.step)
    renderer = render.FrameRenderer(scene, settings, camera, render.frame_lattice(first, args.step))
    output: Any
    try:
        if kind == "png":
            output = render.FramesOutput(target, render.fraction_digits(first, args.step))
        else:
            fps = scene.fps if args.fps is None else args.fps
            output = render.MovieOutput(target, kind, settings.size, fps)
    except OSError as error:
        raise InputError(_problem_line(target, "", _os_reason(error))) from error
    job = render.RenderJob(renderer, frames, output)
    progress = _Progress(len(frames), err)
    start = time.perf_counter()
    interrupted = False
    try:
        try:
            while not job.finished:
                job.step()
                progress.update(job.done)
        except KeyboardInterrupt:
            interrupted = True
        job.close()
    except OSError as error:
        job.abort()
        progress.end()
        raise InputError(_problem_line(target, "", _os_reason(error))) from error
    except BaseException:
        job.abort()
        progress.end()
        raise
    progress.end()
    seconds = time.perf_counter() - start
    rate = job.done / seconds if seconds > 0 else 0.0
    where = f"{target}{os.sep}" if kind == "png" else target
    if interrupted:
        print(f"interrupted: {job.done} of {len(frames)} frames kept in {where}", file=err)
        return 130
    plural = "" if job.done == 1 else "s"
    print(
        f"rendered {job.done} frame{plural} ({settings.width}×{settings.height}) to {where} in "
        f"{seconds:.1f} s ({rate:.1f} frames/s)",
        file=out,
    )
    return EXIT_OK


# -- run --------------------------------------------------------------------------------------


def _run_run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from core.scene import Scene

    if not os.path.isfile(args.script):
        reason = "is a folder, not a script" if os.path.isdir(args.script) else "no such file"
        raise InputError(_problem_line(args.script, "", reason))
    scene = Scene() if args.scene is None else _load(args.scene)
    first, last = args.frames
    if first is not None or last is not None:
        old_first, old_last = scene.frame_range
        first = old_first if first is None else first
        last = old_last if last is None else last
        try:
            scene.frame_range = (first, last)
        except ValueError as error:
            raise InputError(f"--frames: {error}".replace("frame_range: ", "")) from error
    try:
        result = run_script(args.script, scene)
    except ScriptError as error:
        out.flush()
        err.write("".join(error.lines))
        return EXIT_INTERNAL
    except SystemExit as error:  # a non-zero exit code: nothing is saved
        out.flush()
        if isinstance(error.code, int):
            return error.code
        print(error.code, file=err)
        return EXIT_INTERNAL
    problems = checked_script_result(result, args.script)
    if problems:
        raise InputError(problems)
    if args.output is None:
        out.write(describe_scene(result, args.script))
        return EXIT_OK
    from core.scene_io import save_scene

    try:
        save_scene(result, args.output)
    except OSError as error:
        raise InputError(
            _problem_line(args.output, "", f"cannot write: {_os_reason(error)}")
        ) from error
    return EXIT_OK


# -- main -------------------------------------------------------------------------------------


def _internal_error(error: BaseException, debug: bool, err: TextIO) -> None:
    import traceback

    if debug:
        traceback.print_exception(error, file=err)
    detail = str(error).splitlines()[0] if str(error) else ""
    print(
        f"inbetweener: internal error: {type(error).__name__}{': ' if detail else ''}{detail}",
        file=err,
    )
    print("please report this bug with the command, the scene file and this message", file=err)
    if not debug:
        print("(run with --debug to see the traceback)", file=err)


def _negative_frames(argv: Sequence[str]) -> list[str]:
    """``--frames -10:20`` as ``--frames=-10:20``: argparse would take ``-10:20`` for an option."""
    out: list[str] = []
    for arg in argv:
        if out and out[-1] == "--frames" and re.match(r"-[\d.]", arg) and "--" not in out:
            out[-1] = f"--frames={arg}"
        else:
            out.append(arg)
    return out


def _positionals(argv: Sequence[str]) -> list[str]:
    """The arguments before a command's own ones that are not options: where a command name
    would be (options' values — ``--screenshot PATH``, ``--size WxH`` — are skipped)."""
    found: list[str] = []
    tokens = iter(argv)
    for token in tokens:
        if token == "--":
            found.extend(tokens)
            break
        if token in _EDITOR_OPTIONS_WITH_VALUE:
            next(tokens, None)
        elif not token.startswith("-") or token == "-":
            found.append(token)
            if token in COMMANDS:
                break
    return found


def _wants_editor(argv: Sequence[str]) -> bool:
    """No command given: start the editor (help goes to the full parser, and two or more
    positionals without a command are a mistyped command, reported as such)."""
    positionals = _positionals(argv)
    if positionals and positionals[0] in COMMANDS:
        return False
    if not positionals:
        return not any(token in ("-h", "--help") for token in argv)
    return len(positionals) == 1


def _start_editor(scene: str | None, screenshot: str | None, size: tuple[int, int] | None) -> int:
    """Import the editor (Qt) now, and run it."""
    from app.editor import run_editor

    return run_editor(scene, screenshot=screenshot, size=size)


def _run_editor(argv: Sequence[str], err: TextIO) -> int:
    args = build_editor_parser().parse_args(argv)
    if args.scene is not None:
        if not os.path.exists(args.scene):
            print(_problem_line(args.scene, "", "no such file"), file=err)
            return EXIT_BAD_INPUT
        if os.path.isdir(args.scene):
            print(_problem_line(args.scene, "", "is a folder, not a scene file"), file=err)
            return EXIT_BAD_INPUT
    try:
        return _start_editor(args.scene, args.screenshot, args.size)
    except KeyboardInterrupt:
        return 130
    except ImportError as error:
        print(f"inbetweener: the editor cannot start: {error}", file=err)
        print("(the headless commands validate, info and bake work without it)", file=err)
        return EXIT_INTERNAL
    except Exception as error:
        _internal_error(error, args.debug, err)
        return EXIT_INTERNAL


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the process exit code (argparse exits 2 on bad usage)."""
    arguments = list(sys.argv[1:] if argv is None else argv)
    out, err = sys.stdout, sys.stderr
    for stream in (out, err):
        # A file name that is not UTF-8 reaches us with surrogates: print them escaped
        # ("\udcff"), never as bytes that are not UTF-8 nor as an encoding error.
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            reconfigure(errors="backslashreplace")
    if _wants_editor(arguments):
        return _run_editor(arguments, err)
    parser = build_parser()
    args = parser.parse_args(_negative_frames(arguments))
    if args.command is None:  # only --debug, say: nothing to do
        parser.print_usage(err)
        return EXIT_BAD_INPUT
    if args.screenshot is not None or args.size is not None:
        parser.error("--screenshot and --size start the editor: leave out the command")
    run: Callable[[argparse.Namespace, TextIO, TextIO], int] = args.run
    try:
        return run(args, out, err)
    except InputError as error:
        for line in error.lines:
            print(line, file=err)
        return EXIT_BAD_INPUT
    except BrokenPipeError:
        # The reader went away (``| head``): stop quietly, and point stdout at devnull so that
        # Python's flush at exit does not complain about the closed pipe.
        with contextlib.suppress(OSError, ValueError, AttributeError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_INTERNAL
    except KeyboardInterrupt:
        return 130
    except Exception as error:
        _internal_error(error, args.debug, err)
        return EXIT_INTERNAL


if __name__ == "__main__":
    raise SystemExit(main())
