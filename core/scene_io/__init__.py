"""Scene files: versioned JSON, validated in full on load, written atomically and losslessly.

The format is described for people in ``docs/scene-format.md`` and for tools by the JSON Schema
``resources/schema/inbetweener-scene-1.schema.json``: one JSON object ``{"format":
"inbetweener-scene", "version": 1, "fps", "frame_range", "objects": [...], "camera": {...},
"render": {...}, "markers": [...], "preview_range": [first, last]}``.
Tracks are stored as COLUMNS, which the standard library parses at several million numbers per
second.

Loading (``load_scene``, ``scene_from_dict``, ``scene_from_json``) reads, validates everything
it can and either returns a new ``Scene`` or raises ``SceneFileError`` with every problem found
as (JSON path, reason), e.g. ``objects[2].path.points[5]: expected 3 finite numbers, got "abc"``;
it changes nothing but removing what killed saves left beside the file. ``validate_file``
returns the problems instead (for the CLI). Saving (``save_scene``) is atomic and keeps the
previous version as ``NAME.bak``; floats are written in their shortest exact spelling, so a
save/load round trip gives bit-identical numbers. The models know nothing of the file: this
package is the one reader and writer of every kind.

The package, one module per concern:

- ``checks``: problems with JSON paths (``SceneFileError``) and the generic ``Reader`` (fields,
  numbers, vectors, columns, names), which knows no kind of the format;
- ``json_text``: parsing with line/column errors and limits; the readable emitter;
- ``atomic``: the one atomic writer (also every output of the command line);
- ``kinds``: ``Kind`` and ``KindTable``, how a codec declares its kinds;
- one codec per part of a scene: ``tracks`` (columns derived from ``core.track.KEY_COLUMNS``),
  ``paths``, ``timings`` and ``orientations`` (a ``KindTable`` each), ``render`` (the render
  settings), ``markers`` (the timeline's markers and preview range), and ``scene`` (the
  header, versions and migrations, objects, the camera, names, parent cycles);
- ``files``: text and files (load, save, validate).

A new kind is one model class, one ``Kind`` in its codec's table and one schema entry. A timing
kind "bounce" of a model class ``BounceTiming(start, end, height)`` in ``core/timing.py``::

    # core/scene_io/timings.py, in the list of TIMINGS
    Kind("bounce", BounceTiming, ("start", "end", "height"), _read_bounce, _write_bounce)

    def _read_bounce(reader, data, where, path):
        start, end, height = (
            reader.number(data[name], (*where, name)) if name in data else None
            for name in ("start", "end", "height")
        )
        return Build(BounceTiming, (start, end, height))  # built only if nothing was wrong

    def _write_bounce(timing, problems, where, path):
        return {"start": timing.start, "end": timing.end, "height": timing.height}

and, in the schema, one more entry in ``$defs.timing.oneOf``. The table does the rest: the
object and field checks, building the model (its ValueError is a problem at the timing's path),
picking the kind that writes a ``BounceTiming``, and ``TIMING_KINDS``. Tests hold the rest
together: the schema and the table must name the same kinds, and the showcase example must use
every kind (so its builder in ``tests/test_examples.py`` gets a bouncing object, and
``docs/scene-format.md`` a table row).
"""

from __future__ import annotations

from core.scene_io.atomic import remove_stale_temporaries, write_atomic
from core.scene_io.checks import MAX_PROBLEMS, Problem, SceneFileError, format_problems
from core.scene_io.files import (
    load_scene,
    save_scene,
    scene_from_json,
    scene_to_json,
    validate_file,
)
from core.scene_io.json_text import MAX_CONTAINERS, MAX_DEPTH, MAX_SCENE_BYTES
from core.scene_io.markers import markers_from_list, markers_to_list
from core.scene_io.orientations import orientation_from_dict, orientation_to_dict
from core.scene_io.paths import path_from_dict, path_to_dict
from core.scene_io.render import render_from_dict, render_to_dict
from core.scene_io.scene import FORMAT_NAME, FORMAT_VERSION, scene_from_dict, scene_to_dict
from core.scene_io.shapes import shape_from_dict, shape_to_dict
from core.scene_io.timings import TIMING_KINDS, timing_from_dict, timing_to_dict
from core.scene_io.tracks import track_from_dict, track_to_dict

__all__ = [
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "MAX_CONTAINERS",
    "MAX_DEPTH",
    "MAX_PROBLEMS",
    "MAX_SCENE_BYTES",
    "TIMING_KINDS",
    "Problem",
    "SceneFileError",
    "format_problems",
    "load_scene",
    "markers_from_list",
    "markers_to_list",
    "orientation_from_dict",
    "orientation_to_dict",
    "path_from_dict",
    "path_to_dict",
    "remove_stale_temporaries",
    "render_from_dict",
    "render_to_dict",
    "save_scene",
    "scene_from_dict",
    "scene_from_json",
    "scene_to_dict",
    "scene_to_json",
    "shape_from_dict",
    "shape_to_dict",
    "timing_from_dict",
    "timing_to_dict",
    "track_from_dict",
    "track_to_dict",
    "validate_file",
    "write_atomic",
]
