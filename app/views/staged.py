"""Big scenes shown in steps: a view whose work on a big scene's arrival would hold the event
loop long does it one piece per turn (``next_turn``), drawing what is ready meanwhile."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from PySide6.QtCore import QObject, QTimer

BIG_SCENE_KEYS = 100_000
"""Keys from which a view spreads its first look at new objects over event-loop turns."""
_NEXT_TURN_MS = 1  # a real timer: Qt runs zero timers and the paints they post in one pass


def key_count(objects: Iterable[Any]) -> int:
    """How many keys the objects' tracks hold."""
    return sum(len(track) for obj in objects for track in obj.tracks.values())


def big(keys: int) -> bool:
    """True when a view should show this many keys in steps (``BIG_SCENE_KEYS``)."""
    return keys >= BIG_SCENE_KEYS


def next_turn(receiver: QObject, step: Callable[[], None]) -> None:
    """Run step in a later event-loop turn, after input and paints waiting now (and never if
    receiver is deleted first)."""
    QTimer.singleShot(_NEXT_TURN_MS, receiver, step)
