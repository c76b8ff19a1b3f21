"""How the program names things for people: undo texts, menu labels, and short descriptions of
paths, timings, orientations and whole scenes.

Qt-free and light (core is imported inside the functions that need it), so the command line
(``inbetweener info``) and the editor's views say the same thing in the same words.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from core.scene import Scene

__all__ = [
    "describe_export",
    "describe_import",
    "describe_orientation",
    "describe_path",
    "describe_position",
    "describe_scene",
    "describe_timing",
    "export_rows",
    "extrapolation_label",
    "extrapolation_text",
    "frames_text",
    "interpolation_label",
    "key_count_text",
    "key_tool_text",
    "number_text",
    "object_count_text",
    "smoothing_label",
    "tangent_label",
]


def key_count_text(verb: str, count: int) -> str:
    """An undo text such as "Move 3 keys" or "Delete 1 key"."""
    return f"{verb} {count} key{'' if count == 1 else 's'}"


def object_count_text(verb: str, count: int) -> str:
    """An undo text such as "Duplicate 2 objects" or "Delete 1 object"."""
    return f"{verb} {count} object{'' if count == 1 else 's'}"


def interpolation_label(name: str) -> str:
    """The menu name of an interpolation: "Bézier", "Constant", "Sine In-Out", "Back In"."""
    from core.track import INTERPOLATIONS

    if name not in INTERPOLATIONS:
        raise ValueError(f"name: expected one of {', '.join(INTERPOLATIONS)}, got {name!r}")
    if name == "bezier":
        return "Bézier"
    family, _, direction = name.partition("-")
    label = family.capitalize()
    if direction:
        label += " " + "-".join(part.capitalize() for part in direction.split("-"))
    return label


def tangent_label(mode: str) -> str:
    """The menu name of a tangent mode: "Auto Clamped", "Natural", "Free"."""
    from core.handles import TANGENT_MODES

    if mode not in TANGENT_MODES:
        raise ValueError(f"mode: expected one of {', '.join(TANGENT_MODES)}, got {mode!r}")
    return " ".join(part.capitalize() for part in mode.split("-"))


def key_tool_text(tool: str, count: int) -> str:
    """The undo text of a key tool: "Breakdown of 3 keys", "Flatten handles of 1 key"."""
    return f"{tool} of {count} key{'' if count == 1 else 's'}"


def extrapolation_label(mode: str) -> str:
    """The menu name of an extrapolation mode: "Constant", "Cycle with Offset", "Oscillate"."""
    from core.handles import EXTRAPOLATIONS

    if mode not in EXTRAPOLATIONS:
        raise ValueError(f"mode: expected one of {', '.join(EXTRAPOLATIONS)}, got {mode!r}")
    return "Cycle with Offset" if mode == "cycle-offset" else mode.capitalize()


def extrapolation_text(before: str, after: str) -> str:
    """The undo text of an extrapolation change: "Set extrapolation to Cycle", or with two
    sides "Set extrapolation to Constant / Linear" (before / after)."""
    label = extrapolation_label(before)
    if after != before:
        label += " / " + extrapolation_label(after)
    return f"Set extrapolation to {label}"


def smoothing_label(name: str) -> str:
    """The menu name of an auto-handle smoothing: "None", "Continuous Acceleration"."""
    from core.handles import SMOOTHINGS

    if name not in SMOOTHINGS:
        raise ValueError(f"name: expected one of {', '.join(SMOOTHINGS)}, got {name!r}")
    return " ".join(part.capitalize() for part in name.split("-"))


def number_text(value: float) -> str:
    """A number for people: whole numbers without a decimal point, others to 6 digits."""
    return f"{value:.6g}"


def frames_text(first: float, last: float) -> str:
    """A frame range as "first:last"."""
    return f"{number_text(first)}:{number_text(last)}"


def _table(rows: Sequence[Sequence[str]], indent: str = "  ") -> list[str]:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    return [
        (indent + "  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True))).rstrip()
        for row in rows
    ]


def describe_path(path: Any) -> str:
    """A path in a few words: its kind and point count ("catmull-rom, 9 points")."""
    from core.bezier import Bezier
    from core.cubic import PiecewiseCubic

    kind = getattr(path, "kind", None)
    points = getattr(path, "points", None)
    if isinstance(kind, str) and points is not None:
        return f"{kind}, {len(points)} points"
    if isinstance(path, Bezier):
        return f"bezier, degree {path.degree}"
    if isinstance(path, PiecewiseCubic):
        count = path.segment_count
        return f"cubic, {count} segment{'s' if count != 1 else ''}"
    return type(path).__name__


def describe_timing(timing: Any) -> str:
    """A path timing in a few words: its kind and frames ("sine cruise 1:240")."""
    from core.timing import EaseTiming, PairTiming, TrackTiming

    first, last = (float(f) for f in timing.frame_range)
    frames = frames_text(first, last)
    if isinstance(timing, EaseTiming):
        if timing.speed_constraints is not None:
            _, (b1, b2), _ = timing.speed_constraints
            fastest = number_text(b1) if b1 == b2 else frames_text(b1, b2)
            return f"speed constraints {frames} (fastest {fastest})"
        return f"{timing.kind.replace('_', ' ')} {frames}"
    if isinstance(timing, PairTiming):
        return f"{'smooth ' if timing.smooth else ''}pairs {frames}"
    if isinstance(timing, TrackTiming):
        return f"track {frames}"
    return f"{type(timing).__name__} {frames}"


def describe_position(obj: Any) -> str:
    """Where an object's position comes from: its path and timing, its x/y/z tracks, or origin."""
    from core.scene import POSITION_CHANNELS

    channels = [c for c in POSITION_CHANNELS if c in obj.tracks]
    tracks = f"tracks {','.join(channels)}" if channels else ""
    computed = [c for c in POSITION_CHANNELS if c in getattr(obj, "expressions", {})]
    if computed:
        more = f"expressions {','.join(computed)}"
        tracks = f"{tracks} + {more}" if tracks else more
    if obj.position is None:
        return tracks or "origin"
    motion = obj.position
    text = f"path ({describe_path(motion.path)}), {describe_timing(motion.timing)}"
    return f"{text} + {tracks}" if tracks else text


def describe_orientation(mode: Any) -> str:
    """An orientation mode in a few words ("look-at glider", "keys (6, slerp)")."""
    name = mode.mode
    details = ""
    target = getattr(mode, "target", None)
    if name == "look-at" and target is not None:
        details = (
            f" {target}"
            if isinstance(target, str)
            else " (" + ", ".join(number_text(v) for v in target) + ")"
        )
    elif name == "keys":
        details = f" ({len(mode.frames)}, {mode.method})"
    elif name == "fixed":
        q = mode.quaternion.as_array()
        if not (q[0] == 1.0 and not q[1:].any()):
            details = " (" + ", ".join(number_text(v) for v in q) + ")"
    if getattr(mode, "bank", None) is not None:
        details += " + bank"
    return name + details


def _frame_of(marker: Any) -> float:
    return float(marker.frame)


def describe_scene(scene: Scene, title: str | None = None) -> str:
    """A person's summary of a scene (``inbetweener info``): fps, frame range, preview range and
    markers (by frame); per object its parent, position kind, orientation mode and path length;
    per track its keys and frames; per expression channel its expression; per shaped object its
    keys, points and interpolation."""
    first, last = scene.frame_range
    lines = [] if title is None else [f"scene: {title}"]
    lines.append(f"fps: {number_text(scene.fps)}")
    count = math.floor(last - first) + 1
    lines.append(
        f"frame range: {frames_text(first, last)} ({count} frame{'s' if count != 1 else ''})"
    )
    if scene.preview_range is not None:
        lines.append(f"preview range: {frames_text(*scene.preview_range)}")
    if scene.markers:
        lines.append(f"markers: {len(scene.markers)}")
        rows = [["name", "frame"]]
        rows += [[m.name, number_text(m.frame)] for m in sorted(scene.markers, key=_frame_of)]
        lines += _table(rows)
    nodes = scene.nodes()
    lines.append(f"objects: {len(nodes)}")
    if nodes:
        rows = [["name", "parent", "position", "orientation", "path length"]]
        for obj in nodes:
            name = obj.name
            if obj is scene.camera:
                name += f" (camera, fov {number_text(obj.fov)})"
            length = "-" if obj.position is None else number_text(float(obj.position.length))
            rows.append(
                [
                    name,
                    obj.parent or "-",
                    describe_position(obj),
                    describe_orientation(obj.orientation),
                    length,
                ]
            )
        lines += _table(rows)
    tracks = [(obj.name, channel, track) for obj in nodes for channel, track in obj.tracks.items()]
    lines.append(f"tracks: {len(tracks)}")
    if tracks:
        rows = [["name", "keys", "frames", "interpolation", "extrapolation"]]
        for owner, channel, track in tracks:
            start, end = track.frame_range
            kinds = list(dict.fromkeys(track.interpolations[:-1] or track.interpolations))
            before, after = track.extrapolation
            rows.append(
                [
                    f"{owner}.{channel}",
                    str(len(track)),
                    frames_text(float(start), float(end)),
                    ",".join(kinds),
                    before if before == after else f"{before},{after}",
                ]
            )
        lines += _table(rows)
    computed = [(obj.name, c, e) for obj in nodes for c, e in obj.expressions.items()]
    if computed:
        lines.append(f"expression channels: {len(computed)}")
        rows = [["name", "expression"]]
        rows += [[f"{owner}.{channel}", e.text] for owner, channel, e in computed]
        lines += _table(rows)
    shaped = [obj for obj in nodes if obj.shape is not None]
    if shaped:
        lines.append(f"shapes: {len(shaped)}")
        rows = [["name", "keys", "frames", "points", "interpolation"]]
        for obj in shaped:
            keys = obj.shape
            assert keys is not None
            frames = keys.frames
            rows.append(
                [
                    obj.name,
                    str(len(keys.shapes)),
                    frames_text(float(frames[0]), float(frames[-1])),
                    f"{keys.point_count} {'closed' if keys.closed else 'open'} {keys.dim}-D",
                    keys.interpolation,
                ]
            )
        lines += _table(rows)
    return "\n".join(lines) + "\n"


def _deviation_text(value: float, unit: str) -> str:
    return f"{value:.3g}{unit}" if unit in ("°", "") else f"{value:.3g} {unit}"


def export_rows(export: Any) -> list[list[str]]:
    """The fidelity table of a glTF export (``core.gltf.GltfExport``): a header, then per animated
    channel the node, the channel, the sampler kind, the key count, the largest deviation measured
    on the file against the scene, and the tolerance."""
    rows = [["node", "channel", "sampler", "keys", "max deviation", "tolerance"]]
    for c in export.channels:
        kind = f"{c.interpolation} (exact)" if c.exact else c.interpolation
        rows.append(
            [
                c.node,
                c.path,
                kind,
                str(c.keys),
                _deviation_text(c.deviation, c.unit),
                _deviation_text(c.tolerance, c.unit),
            ]
        )
    return rows


def describe_export(export: Any, title: str) -> str:
    """What ``inbetweener export`` prints: the file, the frames, the fidelity table, and the world
    transforms of the file read back against the scene's bake."""
    lines = [f"exported: {title} (frames {frames_text(*export.frames)})"]
    if export.channels:
        lines += _table(export_rows(export))
    else:
        lines.append("  no animated channel (every node keeps its rest pose)")
    if export.world:
        position = max(p for p, _ in export.world.values())
        angle = max(a for _, a in export.world.values())
        lines.append(
            f"world transforms read back against the bake: position ≤ {position:.3g} units, "
            f"orientation ≤ {angle:.3g}°"
        )
    return "\n".join(lines) + "\n"


def describe_import(report: Any, title: str) -> str:
    """What ``inbetweener import`` prints: objects and camera made, a table of the channels (node,
    channel, glTF sampler, keys, largest deviation from the file), and every skipped item."""
    camera = f", camera {report.camera!r}" if report.camera else ", no camera"
    lines = [f"imported: {title}: {report.objects} object(s){camera}"]
    if report.channels:
        rows = [["node", "channel", "sampler", "keys", "max deviation"]]
        for c in report.channels:
            unit = {"rotation": "°", "scale": ""}.get(c.path, "units")
            rows.append(
                [c.node, c.path, c.interpolation, str(c.keys), _deviation_text(c.deviation, unit)]
            )
        lines += _table(rows)
    lines += [f"skipped: {line}" for line in report.skipped]
    return "\n".join(lines) + "\n"
