"""Big scenes shown in steps: a view whose work on a big scene's arrival would hold the event
loop long does it one piece per turn (``next_turn``), drawing what is ready meanwhile.

Every view's steps wait in one queue, and one step runs per event-loop turn: two views' steps
never share a turn (each turn is one step and the paint it asks for), whoever queued them."""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable
from typing import Any

import shiboken6
from PySide6.QtCore import QCoreApplication, QObject, QTimer

BIG_SCENE_KEYS = 100_000
"""Keys from which a view spreads its first look at new objects over event-loop turns."""
_NEXT_TURN_MS = 1  # a real timer: Qt runs zero timers and the paints they post in one pass


def key_count(objects: Iterable[Any]) -> int:
    """How many keys the objects' tracks hold."""
    return sum(len(track) for obj in objects for track in obj.tracks.values())


def big(keys: int) -> bool:
    """True when a view should show this many keys in steps (``BIG_SCENE_KEYS``)."""
    return keys >= BIG_SCENE_KEYS


class _Turns(QObject):
    """The queue of steps, one run per turn of the event loop."""

    def __init__(self, parent: QObject | None) -> None:
        super().__init__(parent)
        self._steps: deque[tuple[QObject, Callable[[], None]]] = deque()
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(_NEXT_TURN_MS)
        self._timer.timeout.connect(self._run_one)

    def add(self, receiver: QObject, step: Callable[[], None]) -> None:
        self._steps.append((receiver, step))
        if not self._timer.isActive():
            self._timer.start()

    def _run_one(self) -> None:
        while self._steps:
            receiver, step = self._steps.popleft()
            if shiboken6.isValid(receiver):  # a view deleted meanwhile: its steps are dropped
                try:
                    step()
                finally:
                    if self._steps:
                        self._timer.start()
                return


_turns: _Turns | None = None


def next_turn(receiver: QObject, step: Callable[[], None]) -> None:
    """Run step in a later event-loop turn of its own, after the steps queued before it and
    after input and paints waiting now (never if receiver is deleted first)."""
    global _turns
    if _turns is None or not shiboken6.isValid(_turns):
        _turns = _Turns(QCoreApplication.instance())
    _turns.add(receiver, step)
