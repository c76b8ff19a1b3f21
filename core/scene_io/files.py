"""The scene as text and as a file: ``scene_to_json``/``scene_from_json``, ``load_scene``,
``save_scene`` and ``validate_file``.

``load_scene`` removes the stale temporaries of interrupted saves beside the file it opens;
``save_scene`` writes through ``atomic.write_atomic``, keeping the previous version as
``NAME.bak``.
"""

from __future__ import annotations

import os
from os import PathLike
from pathlib import Path

from core.scene import Scene
from core.scene_io.atomic import remove_stale_temporaries, write_atomic
from core.scene_io.checks import Problem, SceneFileError
from core.scene_io.json_text import emit, encoded_chunks, parse
from core.scene_io.scene import scene_from_dict, scene_to_dict

__all__ = ["load_scene", "save_scene", "scene_from_json", "scene_to_json", "validate_file"]

_encoded_chunks = encoded_chunks  # the save's encoder (a test makes it fail midway)


def scene_to_json(scene: Scene) -> str:
    """The scene file's text (UTF-8 JSON, readable layout, floats exact), ending in a newline."""
    out: list[str] = []
    try:
        emit(scene_to_dict(scene), "", out)
    except ValueError as error:
        if isinstance(error, SceneFileError):
            raise
        raise SceneFileError([("", f"cannot write the scene: {error}")]) from error
    out.append("\n")
    return "".join(out)


def scene_from_json(text: str | bytes) -> Scene:
    """Read a scene from the text (or UTF-8 bytes) of a scene file; see ``scene_from_dict``."""
    return scene_from_dict(parse(text))


def load_scene(path: str | PathLike[str]) -> Scene:
    """Read and validate a scene file; ``SceneFileError`` for its content, OSError for I/O.

    Opening the file also removes the temporaries that interrupted saves left beside it.
    """
    name = os.fspath(path)
    raw = Path(name).read_bytes()
    remove_stale_temporaries(name)
    try:
        return scene_from_json(raw)
    except SceneFileError as error:
        error.source = name
        raise


def save_scene(scene: Scene, path: str | PathLike[str]) -> None:
    """Write the scene to ``path`` atomically (``atomic.write_atomic``), keeping the previous
    version as ``NAME.bak``.

    A symbolic link is followed (the file it points to is replaced). On any error the old file is
    intact, no temporary file is left behind, and an OSError names ``path``.
    """
    text = scene_to_json(scene)
    write_atomic(path, _encoded_chunks(text), backup=True)


def validate_file(path: str | PathLike[str]) -> list[Problem]:
    """Every problem of a scene file as (JSON path, reason); [] when it loads. For the CLI."""
    try:
        load_scene(path)
    except SceneFileError as error:
        return error.problems
    except OSError as error:
        return [("", f"cannot read {os.fspath(path)}: {error.strerror or error}")]
    return []
