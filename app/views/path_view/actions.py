"""The path view's keys.

Delete (or Backspace) removes the selected point, Home frames the path, Esc cancels a drag; each
key is the view's only while it applies (Delete with no point selected reaches the window).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

from PySide6.QtCore import QObject
from PySide6.QtWidgets import QWidget

from app.views.plot_items import ActionSpec, KeyActions

__all__ = ["PathCommands", "path_actions"]


class PathCommands(Protocol):
    """What the path view's actions call (bound methods: the actions hold them weakly)."""

    def has_selected_point(self) -> bool: ...

    def is_dragging(self) -> bool: ...

    def delete_selected_point(self) -> None: ...

    def fit(self) -> None: ...

    def cancel_drag(self) -> bool: ...


def path_actions(view: PathCommands, owner: QWidget, watched: Sequence[QObject]) -> KeyActions:
    """The path view's commands ("delete", "frame", "cancel") with their keys taken over
    ``watched`` (the plot and its viewport)."""
    specs = [
        ActionSpec(
            "delete",
            "Delete point",
            ("Delete", "Backspace"),  # macOS keyboards have no Delete key
            view.delete_selected_point,
            view.has_selected_point,
        ),
        ActionSpec("frame", "Frame path", ("Home",), view.fit),
        ActionSpec("cancel", "Cancel drag", ("Esc",), view.cancel_drag, view.is_dragging),
    ]
    return KeyActions(owner, specs, watched)
