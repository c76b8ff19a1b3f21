"""The graph editor: the selected objects' tracks as curves of value over frame, edited by mouse.

``editor.GraphEditor`` is the widget (with its channel list, keymap and menus, for now); each
shown track is an ``items.TrackItem``, which draws it, hit-tests its keys and handles and
repaints from edit records (``follow``), never by diffing a copy; ``gestures`` decides, Qt-free,
what a click, a key or handle drag, a box select and a double-click mean, as Document calls
over (frame, value). Importing this package does not import Qt: ``GraphEditor`` is loaded on
first use, so ``gestures`` is tested without it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from app.views.graph_editor.editor import GraphEditor

__all__ = ["GraphEditor"]


def __getattr__(name: str) -> Any:
    """``GraphEditor`` on first use (the editor module imports Qt; ``gestures`` does not)."""
    if name == "GraphEditor":
        from app.views.graph_editor.editor import GraphEditor

        return GraphEditor
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
