"""ShowsSelectedObject: the views that show one object, the document's selected one (the path
view, the ease profile, the shape view), follow it the same way: a new scene shows its selection
again, a selection change shows another object only when it is another."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["ShowsSelectedObject"]


class ShowsSelectedObject:
    """Mixed into a view with ``_document``, ``_object`` (the name shown) and
    ``_show_object(name)``; ``follow_selection`` connects it."""

    _document: Any
    _object: str | None
    _show_object: Callable[[str | None], None]

    def follow_selection(self) -> None:
        """Show the selected object from now on, as it changes (and again in a new scene)."""
        self._document.sceneReplaced.connect(self._on_scene_replaced)
        self._document.selectionChanged.connect(self._on_selection)

    def _on_scene_replaced(self) -> None:
        self._show_object(self._document.selected_object)

    def _on_selection(self) -> None:
        name = self._document.selected_object
        if name != self._object:
            self._show_object(name)
