"""Opening a big scene file without stalling the editor: another process reads and checks it.

Parsing and checking a scene of a million keys takes seconds, all of it in calls that hold
Python's lock (the JSON decoder, the checks), so a thread would still freeze the window. A
``SceneLoad`` runs ``core.scene_io.load_scene`` in a child process (spawned, never forked: Qt's
threads do not survive a fork), which also computes every track's handles and evaluation tables.
The scene comes back through a pipe as a skeleton (the scene without its tracks) and one message
per track; a reader thread only receives bytes (reading a pipe releases the lock) and the window
unpickles them a few milliseconds at a time on its own timer, so no single step holds the event
loop long. Meanwhile the window shows the stages (``progress``) and may ``cancel``: the child is
then terminated and nothing changes. A refusal comes back as the same ``SceneFileError`` (or
``OSError``) an in-process load raises.
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import threading
import time
import traceback
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

from PySide6.QtCore import QObject, QTimer, Signal

__all__ = ["BACKGROUND_BYTES", "SceneLoad", "load_in_child"]

BACKGROUND_BYTES = 16 * 1024 * 1024
"""Files at least this big are opened in the background (smaller ones load in well under 100 ms
of the editor's time, in-process)."""
_POLL_MS = 15
_BUDGET_S = 0.012  # unpickling per timer tick, so a tick stays far below 100 ms

# Message tags: the first byte of every message.
_PROGRESS, _ERROR, _FILE_ERROR, _SKELETON, _TRACK, _DONE = b"P", b"E", b"F", b"S", b"T", b"D"


def _send(conn: Connection, tag: bytes, item: Any) -> None:
    conn.send_bytes(tag + pickle.dumps(item, protocol=pickle.HIGHEST_PROTOCOL))


def load_in_child(path: str, conn: Connection) -> None:
    """The child's work: load, warm every track's caches, send the skeleton then each track."""
    try:
        _send(conn, _PROGRESS, ("Reading and checking", -1.0))
        from core.scene_io import load_scene

        scene = load_scene(path)
        _send(conn, _PROGRESS, ("Preparing tracks", -1.0))
        tracks: list[tuple[str, str, Any]] = []
        for node in scene.nodes():
            for channel, track in node.tracks.items():
                frames = getattr(track, "frames", None)
                if callable(getattr(track, "evaluate", None)) and frames is not None:
                    track.evaluate(frames[:1])  # computes the handles and the segment tables
                tracks.append((node.name, channel, track))
            node.tracks = {}
        _send(conn, _SKELETON, (scene, len(tracks)))
        for item in tracks:
            _send(conn, _TRACK, item)
        conn.send_bytes(_DONE)
    except BaseException as error:  # everything goes back to the window, which decides
        from core.scene_io import SceneFileError

        if isinstance(error, SceneFileError):
            _send(conn, _FILE_ERROR, (error.problems, error.source))
        else:
            try:
                _send(conn, _ERROR, error)
            except Exception:
                _send(conn, _ERROR, RuntimeError("".join(traceback.format_exception(error))))
    finally:
        conn.close()


class SceneLoad(QObject):
    """One background load of a scene file (module doc). Start it with ``start``."""

    progress = Signal(str, float)
    """(stage, fraction done or −1 when unknown)."""
    finished = Signal(object)
    """The loaded Scene."""
    failed = Signal(object)
    """The exception (SceneFileError, OSError, …): nothing changed."""
    cancelled = Signal()

    def __init__(self, path: str | os.PathLike[str], parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.path = Path(path)
        self._process: Any = None
        self._conn: Connection | None = None
        self._reader: threading.Thread | None = None
        self._inbox: list[bytes] = []
        self._lost: BaseException | None = None
        self._lock = threading.Lock()
        self._timer = QTimer(self)
        self._timer.setInterval(_POLL_MS)
        self._timer.timeout.connect(self._poll)
        self._done = False
        self._scene: Any = None
        self._expected = 0
        self._received = 0

    @property
    def running(self) -> bool:
        """Whether the load is still going on."""
        return self._process is not None and not self._done

    def start(self) -> None:
        """Start the child process and the reader thread."""
        context = multiprocessing.get_context("spawn")
        parent_end, child_end = context.Pipe(duplex=False)
        self._conn = parent_end
        self._process = context.Process(
            target=load_in_child, args=(str(self.path), child_end), daemon=True
        )
        self._process.start()
        child_end.close()
        self._reader = threading.Thread(target=self._read, name="scene-load", daemon=True)
        self._reader.start()
        self._timer.start()
        self.progress.emit("Starting", -1.0)

    def _read(self) -> None:
        """Reader thread: raw messages into the inbox until the last one (no unpickling here)."""
        conn = self._conn
        assert conn is not None
        try:
            while True:
                message = conn.recv_bytes()
                with self._lock:
                    self._inbox.append(message)
                if message[:1] in (_DONE, _ERROR, _FILE_ERROR):
                    return
        except (EOFError, OSError) as error:
            with self._lock:
                self._lost = error

    def _poll(self) -> None:
        """Handle what arrived, unpickling for at most ``_BUDGET_S`` per tick."""
        started = time.perf_counter()
        while not self._done and time.perf_counter() - started < _BUDGET_S:
            with self._lock:
                message = self._inbox.pop(0) if self._inbox else None
                lost = self._lost
            if message is None:
                if lost is not None:
                    self._fail(OSError(f"the loading process ended unexpectedly ({lost})"))
                return
            self._handle(message)

    def _handle(self, message: bytes) -> None:
        tag, body = message[:1], message[1:]
        if tag == _DONE:
            scene = self._scene
            self._finish()
            self.finished.emit(scene)
            return
        item = pickle.loads(body)
        if tag == _PROGRESS:
            self.progress.emit(str(item[0]), float(item[1]))
        elif tag == _SKELETON:
            self._scene, self._expected = item
            self.progress.emit("Receiving tracks", 0.0 if self._expected else 1.0)
        elif tag == _TRACK:
            name, channel, track = item
            node = self._scene.node(name)
            node.tracks = {**node.tracks, channel: track}
            self._received += 1
            self.progress.emit("Receiving tracks", self._received / max(self._expected, 1))
        elif tag == _FILE_ERROR:
            from core.scene_io import SceneFileError

            self._fail(SceneFileError(item[0], item[1]))
        else:
            self._fail(item)

    def _fail(self, error: BaseException) -> None:
        self._finish()
        self.failed.emit(error)

    def cancel(self) -> None:
        """Stop the load: the child is terminated, no scene arrives, ``cancelled`` is emitted."""
        if self._done or self._process is None:
            return
        self._finish(terminate=True)
        self.cancelled.emit()

    def _finish(self, terminate: bool = False) -> None:
        self._done = True
        self._timer.stop()
        process = self._process
        if process is not None:
            if terminate and process.is_alive():
                process.terminate()
            # The child's exit (its interpreter's teardown) is waited for off the event loop.
            threading.Thread(target=process.join, args=(10.0,), daemon=True).start()
        if self._conn is not None:
            self._conn.close()
