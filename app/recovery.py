"""Recovery files: unsaved work kept where a crash cannot take it — with its undo history.

While a document has unsaved changes the editor writes, every few seconds (``app.autosave``), a
recovery folder in the user's data directory, never the user's file. It holds the Document's
``history()``: the scene before the first undo step, every step (a track's ``TrackDelta``, an
object's before/after state, the settings, the selections) and the undo and clean indices. After
a crash the next start offers it: the recovered document is that scene with the steps replayed, and
its undo stack holds the same steps, so the work can still be undone step by step.

A folder, ``<recovery>/<session>/``:

- ``manifest.json``: ``{"format": "inbetweener-recovery", "version": 1, "file", "title",
  "written", "base": "base-<n>.json", "steps": [...], "index", "clean"}``, written last and
  atomically, so a folder is whole or its manifest still names the files of the last whole write;
- ``base-<n>.json``: the base scene in the scene file's layout without its channel tracks, and the
  name of each track's ``.npz``;
- ``t-*.npz``: track columns (``KEY_COLUMNS``, read-only numpy), ``d-*.npz``: track deltas,
  ``o-*.json``: object states (path, timing and orientation in the scene file's form), those of
  an organising step's arrangements too (``StructureState``).

Files are written once (a step never changes); files no manifest names are removed. Big arrays go
to ``.npz`` (a million keys: milliseconds to write, where their JSON takes seconds), and the
writing runs on a thread of its own: the arrays are read-only and never changed in place, so the
editor can go on editing while they are written.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import shutil
import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from app.commands import (
    EditCommand,
    ObjectState,
    Settings,
    SettingsState,
    StructureState,
    TrackState,
)
from app.selection import Selection
from core.edits import OBJECT_PARTS, ObjectEdit, SceneEdit, TrackEdit
from core.organise import Arrangement
from core.render import RenderSettings
from core.scene import DEFAULT_NEAR, Camera, Scene, SceneObject
from core.scene_io import (
    markers_from_list,
    markers_to_list,
    orientation_from_dict,
    orientation_to_dict,
    path_from_dict,
    path_to_dict,
    render_from_dict,
    render_to_dict,
    scene_from_dict,
    scene_to_dict,
    shape_from_dict,
    shape_to_dict,
    timing_from_dict,
    timing_to_dict,
    write_atomic,
)
from core.track import KEY_COLUMNS, Track, TrackDelta
from core.transform import Transform

__all__ = [
    "FORMAT",
    "VERSION",
    "Recovered",
    "RecoveryInfo",
    "RecoveryWriter",
    "find_recoveries",
    "read_recovery",
    "recovery_folder",
]

FORMAT = "inbetweener-recovery"
VERSION = 1
_MANIFEST = "manifest.json"


def recovery_folder() -> Path:
    """Where recovery folders live: ``inbetweener/recovery`` in the user's data directory (as
    Qt finds it per platform), or ``INBETWEENER_RECOVERY`` when set (tests point it elsewhere)."""
    chosen = os.environ.get("INBETWEENER_RECOVERY")
    if chosen:
        return Path(chosen)
    from PySide6.QtCore import QStandardPaths

    data = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.GenericDataLocation)
    return Path(data or Path.home()) / "inbetweener" / "recovery"


# --- writing -------------------------------------------------------------------------------------


def _track_arrays(track: Track) -> dict[str, np.ndarray]:
    """A track's columns as stored (handles not solved here: ``handles_computed`` says whether
    they are), so an autosave never solves a fresh scene's handles on the event loop."""
    columns, computed = track.stored_columns()
    arrays = {column.name: columns[column.name] for column in KEY_COLUMNS}
    arrays["extrapolation"] = np.array(track.extrapolation)
    arrays["smoothing"] = np.array(track.smoothing)
    arrays["handles_computed"] = np.array(computed)
    return arrays


def _track_from_arrays(arrays: Mapping[str, np.ndarray]) -> Track:
    columns: dict[str, Any] = {}
    for column in KEY_COLUMNS:
        data = np.asarray(arrays[column.name])
        columns[column.name] = (
            [column.names[int(c)] for c in data] if column.kind == "name" else data
        )
    extrapolation = [str(v) for v in arrays["extrapolation"]]
    smoothing = str(arrays["smoothing"]) if "smoothing" in arrays else "none"
    if "handles_computed" in arrays and not bool(arrays["handles_computed"]):
        frames, values = columns.pop("frames"), columns.pop("values")
        return Track.from_keys(
            frames, values, extrapolation=extrapolation, smoothing=smoothing, **columns
        )
    columns["extrapolation"] = extrapolation
    columns["smoothing"] = smoothing
    return Track.from_columns(columns)


def _delta_arrays(delta: TrackDelta) -> dict[str, np.ndarray]:
    record = delta.record
    arrays: dict[str, np.ndarray] = {
        "counts": np.array([record.old_count, record.count]),
        "added": record.added,
        "changed": record.changed,
        "targets": record.targets,
        "span": np.array([] if record.span is None else list(record.span), dtype=np.float64),
        "extrapolation": np.array([*delta.extrapolation[0], *delta.extrapolation[1]]),
        "smoothing": np.array(delta.smoothing),
        "before_rows": delta.before_rows,
        "after_rows": delta.after_rows,
    }
    if record.mapping is not None:
        arrays["mapping"] = record.mapping
    for name, data in delta.before.items():
        arrays[f"before.{name}"] = data
    for name, data in delta.after.items():
        arrays[f"after.{name}"] = data
    return arrays


def _delta_from_arrays(arrays: Mapping[str, np.ndarray]) -> TrackDelta:
    old_count, count = (int(v) for v in arrays["counts"])
    span = arrays["span"]
    record = TrackEdit.make(
        arrays.get("mapping"),
        count,
        arrays["added"],
        arrays["changed"],
        arrays["targets"],
        None if span.size == 0 else (float(span[0]), float(span[1])),
    )
    if record.old_count != old_count:
        raise ValueError(f"delta: {record.old_count} keys before, the file says {old_count}")
    extrapolation = [str(v) for v in arrays["extrapolation"]]
    smoothing = [str(v) for v in arrays["smoothing"]] if "smoothing" in arrays else ["none"] * 2
    names = [column.name for column in KEY_COLUMNS]
    return TrackDelta(
        record,
        ((extrapolation[0], extrapolation[1]), (extrapolation[2], extrapolation[3])),
        (smoothing[0], smoothing[1]),
        np.asarray(arrays["before_rows"], dtype=np.intp),
        {name: arrays[f"before.{name}"] for name in names},
        np.asarray(arrays["after_rows"], dtype=np.intp),
        {name: arrays[f"after.{name}"] for name in names},
    )


def _object_form(obj: SceneObject, track_file: Callable[[str, Track], str]) -> dict[str, Any]:
    """An object's state: everything in the scene file's forms, its tracks in .npz files."""
    out: dict[str, Any] = {
        "name": obj.name,
        "camera": isinstance(obj, Camera),
        "parent": obj.parent,
        "scale": obj.scale,
        "orientation": orientation_to_dict(obj.orientation),
        "tracks": {channel: track_file(channel, track) for channel, track in obj.tracks.items()},
    }
    if isinstance(obj, Camera):
        out["fov"] = obj.fov
        out["clip"] = [obj.near, obj.far]
    out["look"] = {"colour": obj.colour, "model": obj.model, "size": obj.size}
    if obj.expressions:
        out["expressions"] = {channel: e.text for channel, e in obj.expressions.items()}
    if obj.shape is not None:
        out["shape"] = shape_to_dict(obj.shape)
    offset = obj.parent_offset
    if not offset.is_identity:
        out["parent_offset"] = [offset.position.tolist(), offset.quaternion.tolist(), offset.scale]
    motion = obj.position
    if motion is not None:
        out["path"] = path_to_dict(motion.path)
        out["timing"] = timing_to_dict(motion.timing, motion.path)
        out["tolerance"] = motion.table.tolerance
    return out


def _object_from_form(data: Mapping[str, Any], track: Callable[[str], Track]) -> SceneObject:
    from core.timing import PathMotion

    position = None
    if "path" in data:
        path = path_from_dict(data["path"])
        timing = timing_from_dict(data["timing"], path)
        position = PathMotion(path, timing, data.get("tolerance") or 1e-9)
    tracks = {channel: track(name) for channel, name in data["tracks"].items()}
    orientation = orientation_from_dict(data["orientation"])
    offset = None
    if "parent_offset" in data:
        offset = Transform(*data["parent_offset"])
    look = dict(data.get("look", {}))  # older recovery files: the default look
    expressions = data.get("expressions")
    node: SceneObject
    if data["camera"]:
        near, far = data.get("clip", (DEFAULT_NEAR, None))
        node = Camera(data["name"], data["parent"], position, orientation, tracks, data["scale"],
                      data["fov"], offset, expressions, near=near, far=far, **look)  # fmt: skip
    else:
        node = SceneObject(data["name"], data["parent"], position, orientation, tracks,
                           data["scale"], offset, expressions, **look)  # fmt: skip
    if "shape" in data:
        node.shape = shape_from_dict(data["shape"])
    return node


def _selection_form(selection: Selection) -> list[list[Any]]:
    return [[obj, channel, sorted(keys)] for (obj, channel), keys in sorted(selection.items())]


def _selection_from_form(data: Iterable[Any]) -> Selection:
    return {(str(o), str(c)): frozenset(int(i) for i in keys) for o, c, keys in data}


def _settings_form(settings: Settings) -> list[Any]:
    fps, frame_range, render, markers, preview = settings
    timeline = [markers_to_list(markers), None if preview is None else list(preview)]
    return [fps, list(frame_range), render_to_dict(render), *timeline]


def _settings_from_form(data: Any) -> tuple[Settings, Settings] | None:
    """Settings before and after a step; what a file from before they were kept lacks (the
    render settings, the markers and preview range) takes the defaults."""
    if data is None:
        return None

    def side(form: Sequence[Any]) -> Settings:
        render = render_from_dict(form[2]) if len(form) > 2 else RenderSettings()
        markers = markers_from_list(form[3]) if len(form) > 3 else ()
        preview = None
        if len(form) > 4 and form[4] is not None:
            preview = (float(form[4][0]), float(form[4][1]))
        frames = (float(form[1][0]), float(form[1][1]))
        return (float(form[0]), frames, render, markers, preview)

    return side(data[0]), side(data[1])


@dataclass
class _Job:
    """What one write puts on disk (made on the editor's thread, written on the writer's)."""

    json_files: dict[str, Any]
    npz_files: dict[str, dict[str, np.ndarray]]
    manifest: dict[str, Any]


class RecoveryWriter:
    """Keeps one document's recovery folder up to date (module doc). ``write`` returns at once;
    the files are written on a thread; ``remove`` deletes the folder (after a save or close)."""

    def __init__(self, folder: Path | None = None) -> None:
        self.root = recovery_folder() if folder is None else Path(folder)
        self.session = f"{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}-{secrets.token_hex(3)}"
        self._written: set[str] = set()
        self._tracks: dict[tuple[int, ...], tuple[dict[str, np.ndarray], str]] = {}
        self._base: tuple[int, str] | None = None  # (the history's base serial, its file)
        self._thread: threading.Thread | None = None
        self._lock = threading.Lock()
        self.last_error: BaseException | None = None

    @property
    def path(self) -> Path:
        """This session's folder."""
        return self.root / self.session

    def _track_file(self, job: _Job, prefix: str, track: Track) -> str:
        """The file of a track's columns: one already written if the same columns were (tracks
        copied for snapshots share their column arrays), else a new one."""
        arrays = _track_arrays(track)
        key = tuple(id(arrays[column.name]) for column in KEY_COLUMNS)
        known = self._tracks.get(key)
        if known is not None:
            return known[1]
        name = f"t-{prefix}.npz"
        self._tracks[key] = (arrays, name)  # the arrays kept alive: their ids stay theirs
        job.npz_files[name] = arrays
        return name

    def _object_file(self, job: _Job, prefix: str, obj: SceneObject) -> str:
        """The JSON file ``o-PREFIX.json`` of an object's state (its tracks in .npz files),
        written once."""
        name = f"o-{prefix}.json"
        if name not in self._written:

            def track_file(channel: str, track: Track) -> str:
                return self._track_file(job, f"{prefix}-{channel}", track)

            job.json_files[name] = _object_form(obj, track_file)
        return name

    def write(self, document: Any, title: str) -> None:
        """Write what changed since the last write, in the background (a write still running is
        waited for first: one at a time)."""
        self.wait()
        history = document.history()
        job = _Job({}, {}, {})
        if self._base is None or self._base[0] != history.base_serial:
            base_file = f"base-{history.base_serial}.json"
            job.json_files[base_file] = self._base_form(job, history.base, history.base_serial)
            self._base = (history.base_serial, base_file)
        steps = [self._step_form(job, step) for step in history.steps]
        job.manifest = {
            "format": FORMAT,
            "version": VERSION,
            "file": None if document.file_path is None else str(Path(document.file_path).resolve()),
            "title": title,
            "written": time.time(),
            "base": self._base[1],
            "steps": steps,
            "index": history.index,
            "clean": history.clean,
        }
        self._thread = threading.Thread(target=self._run, args=(job,), name="recovery", daemon=True)
        self._thread.start()

    def _base_form(self, job: _Job, base: Scene, serial: int) -> dict[str, Any]:
        """The base scene without its tracks (they go to ``.npz`` files); base stays as it is."""
        tracks: list[list[str]] = []
        for node in base.nodes():
            for channel, track in node.tracks.items():
                name = self._track_file(job, f"b{serial}-{len(tracks)}", track)
                tracks.append([node.name, channel, name])
        kept = {node.name: node.tracks for node in base.nodes()}
        try:
            for node in base.nodes():
                node.tracks = {}
            scene = scene_to_dict(base)
        finally:
            for node in base.nodes():
                node.tracks = kept[node.name]
        return {"scene": scene, "tracks": tracks}

    def _step_form(self, job: _Job, step: EditCommand) -> dict[str, Any]:
        serial = step.serial
        tracks: list[list[str]] = []
        for i, change in enumerate(step.tracks):
            name = f"d-{serial}-{i}.npz"
            if name not in self._written:
                job.npz_files[name] = _delta_arrays(change.delta)
            tracks.append([change.obj, change.channel, name])
        objects: list[list[str]] = []
        for i, state in enumerate(step.objects):
            files = [
                self._object_file(job, f"{serial}-{i}-{side}", obj)
                for side, obj in (("before", state.before), ("after", state.after))
            ]
            objects.append([state.obj, *files])
        structure = None
        if step.structure is not None:
            structure = self._structure_form(job, step.serial, step.structure)
        settings = None
        if step.settings is not None:
            settings = [_settings_form(step.settings.before), _settings_form(step.settings.after)]
        return {
            "serial": serial,
            "text": step.text(),
            "tracks": tracks,
            "objects": objects,
            "settings": settings,
            "structure": structure,
            "selection_before": _selection_form(step.selection_before),
            "selection_after": _selection_form(step.selection_after),
        }

    def _structure_form(self, job: _Job, serial: int, state: StructureState) -> dict[str, Any]:
        """An organising step: both arrangements (their snapshots in ``o-*.json`` files) and
        the record's names and parts."""
        sides: dict[str, Any] = {}
        for side, arrangement in (("before", state.before), ("after", state.after)):
            files = [
                self._object_file(job, f"{serial}-s{side}-{i}", obj)
                for i, obj in enumerate(arrangement.states.values())
            ]
            sides[side] = {
                "objects": list(arrangement.objects),
                "camera": arrangement.camera,
                "states": files,
            }
        edit = state.edit
        return {
            **sides,
            "added": list(edit.added),
            "removed": list(edit.removed),
            "renamed": [[old, new] for old, new in edit.renamed.items()],
            "reordered": edit.reordered,
            "parts": {name: sorted(e.parts) for name, e in edit.objects.items()},
        }

    def _run(self, job: _Job) -> None:
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            for name, arrays in job.npz_files.items():
                target = self.path / name
                with open(target, "wb") as handle:
                    np.savez(handle, allow_pickle=False, **arrays)  # type: ignore[arg-type]
                self._written.add(name)
            for name, data in job.json_files.items():
                (self.path / name).write_text(json.dumps(data), encoding="utf-8")
                self._written.add(name)
            text = json.dumps(job.manifest, indent=1)
            write_atomic(str(self.path / _MANIFEST), [text.encode("utf-8")])
            self._prune(job.manifest)
            self.last_error = None
        except OSError as error:  # a full disk: try again at the next write
            self.last_error = error

    def _prune(self, manifest: Mapping[str, Any]) -> None:
        """Remove the files no manifest names (a step undone and replaced, an old base)."""
        named = {_MANIFEST, manifest["base"]}
        base = json.loads((self.path / manifest["base"]).read_text(encoding="utf-8"))
        named.update(file for _, _, file in base["tracks"])
        for step in manifest["steps"]:
            named.update(file for _, _, file in step["tracks"])
            sides = [side for _, *pair in step["objects"] for side in pair]
            structure = step.get("structure")
            if structure is not None:
                sides += structure["before"]["states"] + structure["after"]["states"]
            named.update(sides)
            for side in sides:
                state = json.loads((self.path / side).read_text(encoding="utf-8"))
                named.update(state["tracks"].values())
        for entry in self.path.iterdir():
            if entry.name not in named:
                with contextlib.suppress(OSError):
                    entry.unlink()
                self._written.discard(entry.name)
        with self._lock:
            self._tracks = {k: v for k, v in self._tracks.items() if v[1] in named}

    def wait(self, timeout: float | None = None) -> None:
        """Wait for the write in progress, if any."""
        thread = self._thread
        if thread is not None:
            thread.join(timeout)

    def remove(self) -> None:
        """Delete this session's folder (the work was saved, or closed on purpose)."""
        self.wait()
        shutil.rmtree(self.path, ignore_errors=True)
        self._written.clear()
        self._tracks.clear()
        self._base = None


# --- reading ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class RecoveryInfo:
    """A recovery folder found at start-up: what the recovery dialog lists."""

    folder: Path
    title: str
    file: Path | None
    written: float
    steps: int

    @property
    def newer_than_file(self) -> float | None:
        """Seconds the recovered work is newer than its saved file (None: no file, or gone)."""
        if self.file is None:
            return None
        try:
            return self.written - self.file.stat().st_mtime
        except OSError:
            return None


def find_recoveries(root: Path | None = None, exclude: Iterable[Path] = ()) -> list[RecoveryInfo]:
    """Every readable recovery folder, newest first (``exclude``: this session's own)."""
    folder = recovery_folder() if root is None else Path(root)
    skipped = {Path(p).resolve() for p in exclude}
    found = []
    if not folder.is_dir():
        return []
    for entry in folder.iterdir():
        if entry.resolve() in skipped:
            continue
        try:
            manifest = json.loads((entry / _MANIFEST).read_text(encoding="utf-8"))
            if manifest.get("format") != FORMAT or manifest.get("version") != VERSION:
                continue
            file = manifest.get("file")
            found.append(
                RecoveryInfo(
                    entry,
                    str(manifest.get("title", entry.name)),
                    None if file is None else Path(file),
                    float(manifest["written"]),
                    len(manifest["steps"]),
                )
            )
        except (OSError, ValueError, KeyError, TypeError):
            continue
    return sorted(found, key=lambda info: info.written, reverse=True)


@dataclass
class Recovered:
    """A recovery folder read back: the base scene, the steps (EditCommand data), the indices."""

    base: Scene
    steps: list[dict[str, Any]]
    index: int
    clean: int
    file: Path | None


def read_recovery(info: RecoveryInfo | Path) -> Recovered:
    """Read a recovery folder (``ValueError``/``OSError`` if it cannot be)."""
    folder = info.folder if isinstance(info, RecoveryInfo) else Path(info)
    manifest = json.loads((folder / _MANIFEST).read_text(encoding="utf-8"))
    if manifest.get("format") != FORMAT or manifest.get("version") != VERSION:
        raise ValueError(f"{folder}: not a recovery folder of this version")

    def arrays(name: str) -> dict[str, np.ndarray]:
        with np.load(folder / name, allow_pickle=False) as data:
            return {key: data[key] for key in data.files}

    def track(name: str) -> Track:
        return _track_from_arrays(arrays(name))

    base_form = json.loads((folder / manifest["base"]).read_text(encoding="utf-8"))
    base = scene_from_dict(base_form["scene"])
    for obj, channel, name in base_form["tracks"]:
        node = base.node(obj)
        node.tracks = {**node.tracks, channel: track(name)}
    steps = []
    for step in manifest["steps"]:
        objects = []
        for obj, before, after in step["objects"]:
            states = []
            for side in (before, after):
                form = json.loads((folder / side).read_text(encoding="utf-8"))
                states.append(_object_from_form(form, track))
            objects.append((obj, *states))
        structure = step.get("structure")
        if structure is not None:
            structure = _structure_from_form(structure, folder, track)
        steps.append(
            {
                "text": step["text"],
                "structure": structure,
                "tracks": [(o, c, _delta_from_arrays(arrays(n))) for o, c, n in step["tracks"]],
                "objects": objects,
                "settings": _settings_from_form(step["settings"]),
                "selection_before": _selection_from_form(step["selection_before"]),
                "selection_after": _selection_from_form(step["selection_after"]),
            }
        )
    file = manifest.get("file")
    return Recovered(base, steps, int(manifest["index"]), int(manifest["clean"]),
                     None if file is None else Path(file))  # fmt: skip


def _structure_from_form(
    data: Mapping[str, Any], folder: Path, track: Callable[[str], Track]
) -> StructureState:
    sides = []
    for side in ("before", "after"):
        form = data[side]
        states = {}
        for file in form["states"]:
            obj = _object_from_form(json.loads((folder / file).read_text(encoding="utf-8")), track)
            states[obj.name] = obj
        sides.append(Arrangement(tuple(form["objects"]), form["camera"], MappingProxyType(states)))
    edit = SceneEdit.make(
        data["added"],
        data["removed"],
        {str(old): str(new) for old, new in data["renamed"]},
        bool(data["reordered"]),
        {name: ObjectEdit.make(parts) for name, parts in data["parts"].items()},
    )
    return StructureState(sides[0], sides[1], edit)


def step_command(host: Any, step: Mapping[str, Any]) -> EditCommand:
    """An undo step of the recovered document from a step read back."""
    edits: dict[str, ObjectEdit] = {}
    for obj, channel, delta in step["tracks"]:
        piece = ObjectEdit.keys(channel, delta.record)
        edits[obj] = edits[obj].then(piece) if obj in edits else piece
    for obj, _before, _after in step["objects"]:
        edits[obj] = ObjectEdit.make(OBJECT_PARTS)
    settings = None if step["settings"] is None else SettingsState(*step["settings"])
    return EditCommand(
        host,
        step["text"],
        edits,
        [TrackState(obj, channel, delta) for obj, channel, delta in step["tracks"]],
        [ObjectState(obj, before, after) for obj, before, after in step["objects"]],
        settings,
        step["selection_before"],
        step["selection_after"],
        step.get("structure"),
    )
