"""The ease profile's keys and context menu.

Home frames the timing (its frames and the whole s range), Esc cancels a drag; each key is the
view's only while it applies (Esc with no drag on reaches the window). A right-click opens a menu
with Home's command and the timing presets (what the preset selector offers).
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from typing import Protocol

from PySide6.QtCore import QObject
from PySide6.QtGui import QAction, QActionGroup
from PySide6.QtWidgets import QMenu, QWidget

from app.views.ease_view.model import PRESET_TIPS, PRESETS
from app.views.plot_items import ActionSpec, KeyActions

__all__ = ["EaseCommands", "EaseMenu", "ease_actions"]


class EaseCommands(Protocol):
    """What the ease profile's actions call (bound methods: the actions hold them weakly)."""

    @property
    def preset(self) -> str | None: ...

    def is_dragging(self) -> bool: ...

    def has_timing(self) -> bool: ...

    def fit(self) -> None: ...

    def cancel_drag(self) -> bool: ...

    def choose_preset(self, key: str) -> None: ...


def ease_actions(view: EaseCommands, owner: QWidget, watched: Sequence[QObject]) -> KeyActions:
    """The ease profile's commands ("frame", "cancel") with their keys taken over ``watched``."""
    specs = [
        ActionSpec("frame", "Frame timing", ("Home",), view.fit),
        ActionSpec("cancel", "Cancel drag", ("Esc",), view.cancel_drag, view.is_dragging),
    ]
    return KeyActions(owner, specs, watched)


class EaseMenu(QMenu):
    """The right-click menu: frame the timing, convert it to another preset."""

    def __init__(self, view: EaseCommands, actions: KeyActions, parent: QWidget) -> None:
        super().__init__(parent)
        self._view = weakref.ref(view)  # no menu ↔ view cycle of wrappers
        self._actions = actions
        self.setToolTipsVisible(True)
        self.addAction(actions.by_name["frame"])
        self.addSeparator()
        self.presets = self.addMenu("Timing")
        self.presets.setToolTipsVisible(True)
        group = QActionGroup(self)
        self.preset_actions: dict[str, QAction] = {}
        for key, label in PRESETS.items():
            action = self.presets.addAction(label)
            action.setCheckable(True)
            action.setData(key)
            action.setToolTip(PRESET_TIPS[key])
            group.addAction(action)
            self.preset_actions[key] = action
        group.triggered.connect(self._preset_chosen)
        self.aboutToShow.connect(self.refresh)

    def refresh(self) -> None:
        """Enable what applies and check the timing's preset (each time the menu opens)."""
        self._actions.refresh()
        view = self._view()
        preset = None if view is None else view.preset
        self.presets.setEnabled(view is not None and view.has_timing())
        for key, action in self.preset_actions.items():
            action.setChecked(key == preset)

    def _preset_chosen(self, action: QAction) -> None:
        view = self._view()
        if view is not None:
            view.choose_preset(str(action.data()))
