"""The atomic file writer: a file is always its old contents or its whole new contents.

``write_atomic(path, chunks)`` writes the chunks to a temporary file beside the target (named
``.NAME.<12 hex>.tmp``, mode 0666 less the umask, or the old file's mode), flushes and fsyncs it,
renames it over the target with ``os.replace`` and fsyncs the folder. A symbolic link is followed
(the file it points to is replaced). On any failure the temporary file is removed and the target
is untouched.
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
import stat
from collections.abc import Iterable
from os import PathLike

__all__ = ["write_atomic"]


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


def write_atomic(path: str | PathLike[str], chunks: Iterable[bytes]) -> None:
    """Write chunks to a temporary file beside path, fsync, rename over path, fsync the folder.

    On any failure the temporary file is removed and the target is untouched.
    """
    target = os.path.realpath(os.fspath(path))
    folder = os.path.dirname(target) or "."
    name = os.path.basename(target)
    temporary = os.path.join(folder, f".{name}.{secrets.token_hex(6)}.tmp")
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    fd = os.open(temporary, flags, 0o666)  # the umask applies, as for any new file
    try:
        with os.fdopen(fd, "wb") as handle:
            for chunk in chunks:
                handle.write(chunk)
            handle.flush()
            os.fsync(handle.fileno())
        with contextlib.suppress(FileNotFoundError):
            os.chmod(temporary, stat.S_IMODE(os.stat(target).st_mode))
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise
    _fsync_directory(folder)
