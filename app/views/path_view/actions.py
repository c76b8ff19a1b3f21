"""The path view's keys and context menu.

Delete (or Backspace) removes the selected point, Home frames the path, Esc cancels a drag or a
drawing, Enter ends a drawing; each key is the view's only while it applies (Delete with no point
selected reaches the window). A right-click opens a menu with the same commands, drawing and
removing the path, its kind and the projections.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from typing import Protocol

from PySide6.QtCore import QObject
from PySide6.QtGui import QAction, QActionGroup
from PySide6.QtWidgets import QMenu, QWidget

from app.views.path_view.geometry import PROJECTION_LABELS
from app.views.path_view.gestures import PATH_KIND_LABELS
from app.views.plot_items import ActionSpec, KeyActions

__all__ = ["PathCommands", "PathMenu", "path_actions"]


class PathCommands(Protocol):
    """What the path view's actions call (bound methods: the actions hold them weakly)."""

    @property
    def projection(self) -> str: ...

    def has_selected_point(self) -> bool: ...

    def is_dragging(self) -> bool: ...

    def delete_selected_point(self) -> None: ...

    def fit(self) -> None: ...

    def cancel_drag(self) -> bool: ...

    def can_cancel(self) -> bool: ...

    def set_projection(self, name: str) -> None: ...

    def is_drawing(self) -> bool: ...

    def can_draw(self) -> bool: ...

    def start_drawing(self) -> None: ...

    def finish_drawing(self) -> bool: ...

    def has_path(self) -> bool: ...

    def remove_path(self) -> None: ...

    def set_path_kind(self, kind: str) -> None: ...

    @property
    def path_kind(self) -> str | None: ...


def path_actions(view: PathCommands, owner: QWidget, watched: Sequence[QObject]) -> KeyActions:
    """The path view's commands ("delete", "frame", "cancel", "finish", "draw", "remove_path")
    with their keys taken over ``watched`` (the plot and its viewport)."""
    specs = [
        ActionSpec(
            "delete",
            "Delete point",
            ("Delete", "Backspace"),  # macOS keyboards have no Delete key
            view.delete_selected_point,
            view.has_selected_point,
        ),
        ActionSpec("frame", "Frame path", ("Home",), view.fit),
        ActionSpec("cancel", "Cancel", ("Esc",), view.cancel_drag, view.can_cancel),
        ActionSpec(
            "finish", "Finish path", ("Return", "Enter"), view.finish_drawing, view.is_drawing
        ),
        ActionSpec("draw", "Draw path", (), view.start_drawing, view.can_draw),
        ActionSpec("remove_path", "Remove path", (), view.remove_path, view.has_path),
    ]
    return KeyActions(owner, specs, watched)


class PathMenu(QMenu):
    """The right-click menu: delete the point, frame the path, draw or remove the path, choose
    the projection."""

    def __init__(self, view: PathCommands, actions: KeyActions, parent: QWidget) -> None:
        super().__init__(parent)
        self._view = weakref.ref(view)  # no menu ↔ view cycle of wrappers
        self._actions = actions
        self.addAction(actions.by_name["delete"])
        self.addAction(actions.by_name["frame"])
        self.addSeparator()
        self.addAction(actions.by_name["draw"])
        self.addAction(actions.by_name["finish"])
        self.addAction(actions.by_name["remove_path"])
        self.kinds = self.addMenu("Kind")
        kind_group = QActionGroup(self)
        self.kind_actions: dict[str, QAction] = {}
        for name, label in PATH_KIND_LABELS.items():
            action = self.kinds.addAction(label)
            action.setCheckable(True)
            action.setData(name)
            kind_group.addAction(action)
            self.kind_actions[name] = action
        kind_group.triggered.connect(self._kind_chosen)
        self.addSeparator()
        projections = self.addMenu("Projection")
        group = QActionGroup(self)
        self.projection_actions: dict[str, QAction] = {}
        for name, label in PROJECTION_LABELS.items():
            action = projections.addAction(label)
            action.setCheckable(True)
            action.setData(name)
            group.addAction(action)
            self.projection_actions[name] = action
        group.triggered.connect(self._projection_chosen)
        self.aboutToShow.connect(self.refresh)

    def refresh(self) -> None:
        """Enable what applies and check the projection shown (each time the menu opens)."""
        self._actions.refresh()
        view = self._view()
        for name, action in self.projection_actions.items():
            action.setChecked(view is not None and name == view.projection)
        kind = None if view is None else view.path_kind
        for name, action in self.kind_actions.items():
            action.setChecked(name == kind)

    def _kind_chosen(self, action: QAction) -> None:
        view = self._view()
        if view is not None:
            view.set_path_kind(str(action.data()))

    def _projection_chosen(self, action: QAction) -> None:
        view = self._view()
        if view is not None:
            view.set_projection(str(action.data()))
