"""The one atomic file writer: a file is always its old contents or its whole new contents.

``write_atomic(path, chunks)`` writes the chunks to a temporary file beside the target (named
``.NAME.<12 hex>.tmp``, mode 0666 less the umask, or the old file's mode), flushes and fsyncs it,
renames it over the target with ``os.replace`` and fsyncs the folder. A symbolic link is followed
(the file it points to is replaced). On any failure the temporary file is removed and the target
is untouched; an ``OSError`` names the file asked for (not the temporary) and says what failed,
with the original errno.

``backup=True`` (scene saves) keeps the previous version as ``NAME.bak``, one generation, like
Blender's ``.blend1``: before the rename, the old file gets a second name by a hard link (a copy
where the file system has none), which then replaces the old ``.bak`` with ``os.replace``. The
target itself is never absent: a crash at any moment leaves NAME whole (old or new) and NAME.bak
whole (the previous or the one before).

Stale temporaries, left by a save that was killed, are removed by the next write of the file and
by ``remove_stale_temporaries`` (which ``load_scene`` calls when it opens the file). A writer holds
an exclusive ``flock`` on its temporary file until the rename, so a live save's file is never
taken for stale (on systems without ``fcntl`` an open file simply cannot be removed).
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
import shutil
import stat
from collections.abc import Iterable
from os import PathLike

try:
    import fcntl
except ImportError:  # Windows: no advisory locks; an open file cannot be deleted there
    fcntl = None  # type: ignore[assignment]

__all__ = ["remove_stale_temporaries", "temporary_name", "write_atomic"]

_HEX = 12  # hex digits of a temporary file's random part


def temporary_name(target: str) -> str:
    """A fresh temporary path beside target: ``FOLDER/.NAME.<12 hex>.tmp``."""
    folder, name = os.path.split(target)
    return os.path.join(folder, f".{name}.{secrets.token_hex(_HEX // 2)}.tmp")


def _stale_pattern(name: str) -> re.Pattern[str]:
    return re.compile(rf"\.{re.escape(name)}\.[0-9a-f]{{{_HEX}}}\.tmp\Z")


def _lock(fd: int) -> bool:
    """Take an exclusive lock without waiting: False if another process holds one."""
    if fcntl is None:
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    except OSError:  # a file system without locks (some network mounts): treat as unlocked
        return True
    return True


def remove_stale_temporaries(target: str | PathLike[str]) -> list[str]:
    """Remove the temporaries of interrupted writes of target (``.NAME.<12 hex>.tmp`` beside
    it, regular files no live writer holds); returns the paths removed.

    Best effort: a folder that cannot be listed, or a file that cannot be removed, is left as it
    is (the cleanup of one write must not make another operation fail).
    """
    real = os.path.realpath(os.fspath(target))
    folder, name = os.path.split(real)
    pattern = _stale_pattern(name)
    removed: list[str] = []
    try:
        entries = list(os.scandir(folder or "."))
    except OSError:
        return removed
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
    for entry in entries:
        if not pattern.match(entry.name):
            continue
        try:
            if not entry.is_file(follow_symlinks=False):
                continue
            fd = os.open(entry.path, flags)
        except OSError:
            continue
        try:
            if _lock(fd):
                os.unlink(entry.path)
                removed.append(entry.path)
        except OSError:
            pass  # removed meanwhile, or not ours to remove: leave it
        finally:
            os.close(fd)
    return removed


def _failed(error: OSError, what: str, name: str) -> OSError:
    """The error again, naming the file asked for and saying what failed (same errno)."""
    reason = error.strerror or str(error)
    if error.errno is None:
        return OSError(f"cannot write {name}: {reason} ({what})")
    return OSError(error.errno, f"{reason} ({what})", name)


def _fsync_directory(folder: str) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return  # a platform without directory handles (Windows): the rename is what it offers
    try:
        os.fsync(fd)
    except OSError as error:
        if error.errno not in (errno.EINVAL, errno.ENOTSUP, errno.EBADF):
            raise
    finally:
        os.close(fd)


def _create_temporary(target: str) -> tuple[str, int]:
    """A new temporary file beside target, locked: (its path, its descriptor)."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    while True:
        temporary = temporary_name(target)
        fd = os.open(temporary, flags, 0o666)  # the umask applies, as for any new file
        if _lock(fd) and os.fstat(fd).st_nlink > 0:
            return temporary, fd
        # Another process's cleanup took it between the creation and the lock: a new one.
        os.close(fd)


def _write_all(fd: int, chunks: Iterable[bytes]) -> None:
    for chunk in chunks:
        view = memoryview(chunk)
        while view:
            written = os.write(fd, view)
            view = view[written:]


def _same_file(first: str, second: str) -> bool:
    try:
        return os.path.samefile(first, second)
    except OSError:
        return False


def _keep_backup(target: str) -> None:
    """Give the current target a second name and move it over ``target.bak`` atomically."""
    backup = target + ".bak"
    if _same_file(target, backup):
        # A save killed between these two steps left NAME.bak as a second name of NAME: it
        # already holds this version (and rename() would do nothing between two such names).
        return
    link = temporary_name(target)
    try:
        os.link(target, link, follow_symlinks=False)
    except OSError as error:
        if error.errno == errno.ENOENT:
            return  # no old file: nothing to keep
        _copy(target, link)  # no hard links here (FAT, some network shares)
    try:
        os.replace(link, backup)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(link)  # still there if the replace failed, or did nothing (same file)


def _copy(source: str, copy: str) -> None:
    """A synced copy of source with its permissions, at a new path."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    fd = os.open(copy, flags, 0o600)
    try:
        with open(source, "rb") as original, open(fd, "wb", closefd=False) as out:
            shutil.copyfileobj(original, out, 1 << 20)
            out.flush()
            os.fsync(fd)
        shutil.copymode(source, copy)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(copy)
        raise
    finally:
        os.close(fd)


class _Stage:
    """What the writer is doing, for the message of an error."""

    def __init__(self) -> None:
        self.doing = "starting"


def write_atomic(
    path: str | PathLike[str], chunks: Iterable[bytes], *, backup: bool = False
) -> None:
    """Write the chunks to path atomically (see the module doc); ``backup`` keeps NAME.bak.

    Raises an ``OSError`` naming ``path`` for a failure of the system (the target untouched and
    no temporary left), and whatever the chunks raise, unchanged.
    """
    name = os.fspath(path)
    target = os.path.realpath(name)
    folder = os.path.dirname(target) or "."
    stage = _Stage()
    try:
        stage.doing = f"checking {target}"
        try:
            mode: int | None = os.stat(target).st_mode
        except (FileNotFoundError, NotADirectoryError):
            mode = None  # a new file (creating it says what is wrong with the folder)
        if mode is not None and stat.S_ISDIR(mode):
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), target)
        if mode is not None and not stat.S_ISREG(mode):
            # A device or a pipe is not replaced by a file (as root, /dev/null would be).
            raise OSError(errno.EINVAL, "Not a regular file", target)
        remove_stale_temporaries(target)
        stage.doing = f"creating a temporary file in {folder}"
        temporary, fd = _create_temporary(target)
        try:
            stage.doing = "writing the new contents"
            _write_all(fd, chunks)
            stage.doing = "flushing the new contents to the disk"
            os.fsync(fd)
            if mode is not None:
                stage.doing = "giving the new file the old one's permissions"
                os.chmod(temporary, stat.S_IMODE(mode))
            if backup and mode is not None:
                stage.doing = f"keeping the previous version as {target}.bak"
                _keep_backup(target)
            stage.doing = f"renaming the new file over {target}"
            os.replace(temporary, target)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(temporary)
            raise
        finally:
            os.close(fd)
        stage.doing = f"syncing the folder {folder}"
        _fsync_directory(folder)
    except OSError as error:
        raise _failed(error, stage.doing, name) from error
