"""The scene as text and as a file: ``scene_to_json``/``scene_from_json``, ``load_scene``,
``save_scene`` and ``validate_file``.

``load_scene`` reads only a regular file (a FIFO, a device or a socket is refused without
blocking on it; a folder raises ``IsADirectoryError``) of at most ``MAX_SCENE_BYTES``, and removes
the stale temporaries of interrupted saves beside it. ``save_scene`` writes through
``atomic.write_atomic``, keeping the previous version as ``NAME.bak``.
"""

from __future__ import annotations

import errno
import io
import os
import stat
from os import PathLike

from core.scene import Scene
from core.scene_io.atomic import remove_stale_temporaries, write_atomic
from core.scene_io.checks import Problem, SceneFileError
from core.scene_io.json_text import check_size, emit, joined_chunks, parse
from core.scene_io.scene import scene_from_dict, scene_to_dict

__all__ = ["load_scene", "save_scene", "scene_from_json", "scene_to_json", "validate_file"]

_joined_chunks = joined_chunks  # the save's chunker (a test makes it fail midway)

_KINDS = (
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _scene_pieces(scene: Scene) -> list[bytes]:
    """The scene file's UTF-8 bytes in pieces (readable layout, floats exact), ending in a
    newline; number columns go from their arrays to text without Python lists."""
    out: list[bytes] = []
    try:
        emit(scene_to_dict(scene, arrays=True), "", out)
    except ValueError as error:
        if isinstance(error, SceneFileError):
            raise
        raise SceneFileError([("", f"cannot write the scene: {error}")]) from error
    out.append(b"\n")
    return out


def scene_to_json(scene: Scene) -> str:
    """The scene file's text (UTF-8 JSON, readable layout, floats exact), ending in a newline."""
    return b"".join(_scene_pieces(scene)).decode("utf-8")


def scene_from_json(text: str | bytes) -> Scene:
    """Read a scene from the text (or UTF-8 bytes) of a scene file; see ``scene_from_dict``."""
    return scene_from_dict(parse(text))


def _refuse_special(mode: int, name: str) -> None:
    """Raise unless mode is a regular file's (a folder: the OS's own IsADirectoryError)."""
    if stat.S_ISREG(mode):
        return
    if stat.S_ISDIR(mode):
        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), name)
    kind = next((text for test, text in _KINDS if test(mode)), "not a regular file")
    raise SceneFileError([("", f"{kind}, not a scene file (only a regular file is read)")], name)


def _read_scene_file(name: str) -> bytes:
    """The bytes of a regular file of at most ``MAX_SCENE_BYTES``."""
    _refuse_special(os.stat(name).st_mode, name)  # a device is not even opened
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    fd = os.open(name, flags)  # non-blocking: a FIFO swapped in meanwhile cannot hang the open
    with open(fd, "rb") as handle:
        info = os.fstat(fd)
        _refuse_special(info.st_mode, name)
        check_size(info.st_size)
        data = handle.read(info.st_size + 1)
        if len(data) > info.st_size:  # it grew since: read on, to the limit
            rest = io.BytesIO()
            rest.write(data)
            while chunk := handle.read(1 << 20):
                rest.write(chunk)
                check_size(rest.tell())
            data = rest.getvalue()
    return data


def load_scene(path: str | PathLike[str]) -> Scene:
    """Read and validate a scene file; ``SceneFileError`` for its content (and for what is not a
    regular file, or is too large), OSError for I/O.

    Opening the file also removes the temporaries that interrupted saves left beside it.
    """
    name = os.fspath(path)
    try:
        raw = _read_scene_file(name)
    except SceneFileError as error:
        error.source = name
        raise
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
    write_atomic(path, _joined_chunks(_scene_pieces(scene)), backup=True)


def validate_file(path: str | PathLike[str]) -> list[Problem]:
    """Every problem of a scene file as (JSON path, reason); [] when it loads. For the CLI."""
    try:
        load_scene(path)
    except SceneFileError as error:
        return error.problems
    except OSError as error:
        return [("", f"cannot read {os.fspath(path)}: {error.strerror or error}")]
    return []
