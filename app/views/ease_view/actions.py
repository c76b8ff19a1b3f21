"""The ease profile's keys.

Esc cancels a drag; it is the view's only while a drag is on (else it reaches the window).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

from PySide6.QtCore import QObject
from PySide6.QtWidgets import QWidget

from app.views.plot_items import ActionSpec, KeyActions

__all__ = ["EaseCommands", "ease_actions"]


class EaseCommands(Protocol):
    """What the ease profile's actions call (bound methods: the actions hold them weakly)."""

    def is_dragging(self) -> bool: ...

    def cancel_drag(self) -> bool: ...


def ease_actions(view: EaseCommands, owner: QWidget, watched: Sequence[QObject]) -> KeyActions:
    """The ease profile's commands ("cancel") with their keys taken over ``watched``."""
    specs = [
        ActionSpec("cancel", "Cancel drag", ("Esc",), view.cancel_drag, view.is_dragging),
    ]
    return KeyActions(owner, specs, watched)
