"""The one atomic writer: a file is its whole old or whole new contents, a failure names the file
asked for and leaves no temporary, a save keeps one backup, and what killed saves leave behind is
removed by the next save or open."""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path
from typing import Any

import pytest

from core.scene import Scene, SceneObject
from core.scene_io import (
    load_scene,
    remove_stale_temporaries,
    save_scene,
    scene_to_json,
    write_atomic,
)
from core.track import Track
from tests import kill_saves

KILLS = int(os.environ.get("INBETWEENER_KILLS", "20"))
"""Saves the kill test kills (``INBETWEENER_KILLS=200 pytest -k killed`` for a longer run)."""


def _scene(value: float) -> Scene:
    return Scene(24.0, (1.0, 9.0), [SceneObject("a", tracks={"x": Track.from_keys([1], [value])})])


def _listing(folder: Path) -> list[str]:
    return sorted(os.listdir(folder))


def _old(tmp_path: Path) -> tuple[Path, bytes]:
    target = tmp_path / "scene.json"
    target.write_bytes(b"old contents")
    return target, target.read_bytes()


# --- what fails is named -------------------------------------------------------------------


def test_a_missing_folder_is_reported_for_the_file_asked_for(tmp_path):
    target = tmp_path / "no" / "such" / "scene.json"
    with pytest.raises(FileNotFoundError) as caught:
        write_atomic(target, [b"new"])
    error = caught.value
    assert error.errno == errno.ENOENT
    assert error.filename == str(target)
    assert f"creating a temporary file in {tmp_path / 'no' / 'such'}" in error.strerror
    assert ".tmp" not in str(error)


def test_a_path_under_a_regular_file_is_reported_for_the_file_asked_for(tmp_path):
    (tmp_path / "notes.txt").write_text("a file, not a folder")
    target = tmp_path / "notes.txt" / "scene.json"
    with pytest.raises(NotADirectoryError) as caught:
        save_scene(_scene(1.0), target)
    assert caught.value.errno == errno.ENOTDIR
    assert caught.value.filename == str(target)
    assert _listing(tmp_path) == ["notes.txt"]


def test_a_read_only_folder_is_reported_for_the_file_asked_for(tmp_path, monkeypatch):
    """EACCES as a read-only folder gives it (the tests run as root, who may write anywhere)."""
    target, before = _old(tmp_path)
    real_open = os.open

    def refuse(path: Any, flags: int, *args: Any) -> int:
        if flags & os.O_CREAT:
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), path)
        return real_open(path, flags, *args)

    monkeypatch.setattr(os, "open", refuse)
    with pytest.raises(PermissionError) as caught:
        save_scene(_scene(1.0), target)
    monkeypatch.undo()
    assert caught.value.filename == str(target)
    assert caught.value.strerror == (f"Permission denied (creating a temporary file in {tmp_path})")
    assert ".tmp" not in str(caught.value)
    assert target.read_bytes() == before
    assert _listing(tmp_path) == ["scene.json"]


def test_a_full_disk_is_reported_for_the_file_asked_for(tmp_path, monkeypatch):
    """ENOSPC after half of the first chunk, as a disk that fills up gives it."""
    target, before = _old(tmp_path)
    real_write = os.write
    writes: list[int] = []

    def fill(fd: int, data: Any) -> int:
        if writes:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        writes.append(fd)
        return real_write(fd, bytes(data[: len(data) // 2]))

    monkeypatch.setattr(os, "write", fill)
    with pytest.raises(OSError) as caught:
        save_scene(_scene(1.0), target)
    monkeypatch.undo()
    assert writes, "the disk did not fill up midway"
    assert caught.value.errno == errno.ENOSPC
    assert caught.value.filename == str(target)
    assert caught.value.strerror == "No space left on device (writing the new contents)"
    assert target.read_bytes() == before
    assert _listing(tmp_path) == ["scene.json"]


def test_a_folder_or_a_device_is_not_replaced(tmp_path):
    with pytest.raises(IsADirectoryError) as caught:
        write_atomic(tmp_path, [b"x"])
    assert caught.value.filename == str(tmp_path)
    with pytest.raises(OSError) as caught:
        write_atomic("/dev/null", [b"x"])
    assert caught.value.errno == errno.EINVAL
    assert caught.value.strerror == "Not a regular file (checking /dev/null)"
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


# --- one generation of backup --------------------------------------------------------------


def test_a_save_keeps_the_previous_version_as_bak(tmp_path):
    target = tmp_path / "scene.json"
    texts = [scene_to_json(_scene(value)).encode() for value in (1.0, 2.0, 3.0)]
    save_scene(_scene(1.0), target)
    assert _listing(tmp_path) == ["scene.json"]
    target.chmod(0o640)
    save_scene(_scene(2.0), target)
    backup = tmp_path / "scene.json.bak"
    assert (target.read_bytes(), backup.read_bytes()) == (texts[1], texts[0])
    save_scene(_scene(3.0), target)
    assert (target.read_bytes(), backup.read_bytes()) == (texts[2], texts[1])
    assert _listing(tmp_path) == ["scene.json", "scene.json.bak"]
    assert stat.S_IMODE(target.stat().st_mode) == stat.S_IMODE(backup.stat().st_mode) == 0o640


def test_the_backup_is_a_copy_where_the_file_system_has_no_hard_links(tmp_path, monkeypatch):
    target = tmp_path / "scene.json"
    save_scene(_scene(1.0), target)
    old = target.read_bytes()

    def no_links(*args: Any, **kwargs: Any) -> None:
        raise OSError(errno.EPERM, os.strerror(errno.EPERM))

    monkeypatch.setattr(os, "link", no_links)
    save_scene(_scene(2.0), target)
    assert (tmp_path / "scene.json.bak").read_bytes() == old
    assert target.read_bytes() == scene_to_json(_scene(2.0)).encode()
    assert _listing(tmp_path) == ["scene.json", "scene.json.bak"]


def test_a_failure_after_the_backup_leaves_the_file_whole_and_no_temporary(tmp_path, monkeypatch):
    target = tmp_path / "scene.json"
    save_scene(_scene(1.0), target)
    old = target.read_bytes()
    real_replace = os.replace

    def fail_on_the_scene(source: Any, destination: Any) -> None:
        if str(destination) == str(target):
            raise OSError(errno.EIO, os.strerror(errno.EIO))
        real_replace(source, destination)

    monkeypatch.setattr(os, "replace", fail_on_the_scene)
    with pytest.raises(OSError) as caught:
        save_scene(_scene(2.0), target)
    monkeypatch.undo()
    assert caught.value.strerror == f"Input/output error (renaming the new file over {target})"
    assert target.read_bytes() == old
    assert (tmp_path / "scene.json.bak").read_bytes() == old
    assert _listing(tmp_path) == ["scene.json", "scene.json.bak"]


def test_a_save_after_one_killed_between_backup_and_rename_keeps_both_and_leaves_nothing(tmp_path):
    """Killed there, NAME.bak is a second name of NAME (rename() between two names of one file
    does nothing, so a naive next save would leave its link behind): found by the kill test."""
    target = tmp_path / "scene.json"
    save_scene(_scene(1.0), target)
    old = target.read_bytes()
    os.link(target, tmp_path / "scene.json.bak")  # what the killed save left
    save_scene(_scene(2.0), target)
    assert (tmp_path / "scene.json.bak").read_bytes() == old
    assert target.read_bytes() == scene_to_json(_scene(2.0)).encode()
    assert _listing(tmp_path) == ["scene.json", "scene.json.bak"]
    assert os.stat(target).st_nlink == os.stat(tmp_path / "scene.json.bak").st_nlink == 1


def test_the_backup_of_a_linked_scene_is_beside_the_file_it_points_to(tmp_path):
    real = tmp_path / "real" / "scene.json"
    real.parent.mkdir()
    save_scene(_scene(1.0), real)
    link = tmp_path / "link.json"
    link.symlink_to(real)
    save_scene(_scene(2.0), link)
    assert link.is_symlink()
    assert (real.parent / "scene.json.bak").read_bytes() == scene_to_json(_scene(1.0)).encode()
    assert _listing(tmp_path) == ["link.json", "real"]


def test_a_plain_atomic_write_keeps_no_backup(tmp_path):
    target, _ = _old(tmp_path)
    write_atomic(target, [b"new ", b"contents"])
    assert target.read_bytes() == b"new contents"
    assert _listing(tmp_path) == ["scene.json"]


# --- stale temporaries ---------------------------------------------------------------------

_OURS = (".scene.json.0123456789ab.tmp", ".scene.json.ffffffffffff.tmp")
_NOT_OURS = (
    ".scene.json.0123.tmp",  # not 12 hex digits
    ".scene.json.0123456789AB.tmp",  # not lower-case hex, as secrets.token_hex writes
    ".other.json.0123456789ab.tmp",  # another file's
    "scene.json.tmp",
    ".scene.json.0123456789ab.tmp.keep",
)


def _litter(folder: Path) -> None:
    for name in (*_OURS, *_NOT_OURS):
        (folder / name).write_bytes(b"half a save")


def test_the_next_save_removes_the_temporaries_of_killed_saves_and_nothing_else(tmp_path):
    target = tmp_path / "scene.json"
    _litter(tmp_path)
    save_scene(_scene(1.0), target)
    assert _listing(tmp_path) == sorted(["scene.json", *_NOT_OURS])


def test_opening_a_scene_removes_the_temporaries_of_killed_saves(tmp_path):
    target = tmp_path / "scene.json"
    save_scene(_scene(1.0), target)
    _litter(tmp_path)
    load_scene(target)
    assert _listing(tmp_path) == sorted(["scene.json", *_NOT_OURS])


def test_a_temporary_a_live_save_holds_is_left_alone(tmp_path):
    fcntl = pytest.importorskip("fcntl")
    target = tmp_path / "scene.json"
    held = tmp_path / _OURS[0]
    with open(held, "wb") as handle:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        assert remove_stale_temporaries(target) == []
        assert held.exists()
    assert remove_stale_temporaries(target) == [str(held)]
    assert not held.exists()


def test_a_symbolic_link_named_like_a_temporary_is_left_alone(tmp_path):
    (tmp_path / "elsewhere").write_text("not ours")
    (tmp_path / _OURS[0]).symlink_to(tmp_path / "elsewhere")
    assert remove_stale_temporaries(tmp_path / "scene.json") == []
    assert (tmp_path / _OURS[0]).is_symlink()


# --- killed saves ----------------------------------------------------------------------------


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the kill test forks its savers (POSIX)")
def test_a_killed_save_leaves_the_old_or_the_new_file_whole_and_no_temporary_after(tmp_path):
    report = kill_saves.run(KILLS, seed=KILLS, folder=tmp_path)
    assert report.problems == [], report.summary()
    assert report.kills == report.old + report.new == KILLS, report.summary()
    assert report.in_write > 0, f"no kill fell while a temporary file existed: {report.summary()}"
