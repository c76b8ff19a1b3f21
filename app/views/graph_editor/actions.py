"""The graph editor's keymap (I, Delete/Backspace, T, V, Ctrl+E, Home, F, Ctrl+C/V, Esc, the
slider tools' Shift+letters, Alt+D, Shift+E) and its menus: interpolation, tangent mode, easing
mode, the Blend menu of slider tools, extrapolation, auto-handle smoothing and the key drags'
snapping.

A ``Keymap`` makes one QAction per command (text, shortcut, tooltip) and triggers it for the key
presses of the widgets it watches, so the keys work whenever the plot has the focus, whatever
the main window's own shortcuts are. The menus carry each choice's name as the action's data.
Where pasted keys go (``paste_targets``) is a plain rule, kept here with the keys that use it.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Iterable, Mapping
from functools import cache
from typing import TypeVar, cast

import numpy as np
from PySide6.QtCore import QEvent, QObject, QPointF, QRectF, Qt
from PySide6.QtGui import (
    QAction,
    QColor,
    QIcon,
    QKeyEvent,
    QKeySequence,
    QPainter,
    QPainterPath,
    QPen,
    QPixmap,
)
from PySide6.QtWidgets import QMenu, QWidget

from app.describe import (
    extrapolation_label,
    interpolation_label,
    smoothing_label,
    tangent_label,
)
from app.theme import ACCENT, GRID
from app.views.drag import SNAP_MODES
from app.views.graph_editor.sliders import SLIDER_TOOLS
from core.easing import EASING_FAMILIES, ease_value, resolve_easing
from core.track import EXTRAPOLATIONS, SMOOTHINGS, TANGENT_MODES

__all__ = [
    "COMMANDS",
    "EASING_LABELS",
    "SNAP_LABELS",
    "Keymap",
    "blend_menu",
    "check_menu",
    "easing_menu",
    "extrapolation_menu",
    "interpolation_icon",
    "interpolation_menu",
    "menu_action",
    "paste_targets",
    "smoothing_menu",
    "snapping_menu",
    "tangent_menu",
]

TrackKey = tuple[str, str]
T = TypeVar("T")

COMMANDS: tuple[tuple[str, str, str], ...] = (
    ("insert", "Insert key", "I"),
    ("delete", "Delete keys", "Delete"),
    ("interpolation", "Interpolation…", "T"),
    ("tangent", "Tangent mode…", "V"),
    ("easing", "Easing mode…", "Ctrl+E"),
    ("frame_all", "Frame all", "Home"),
    ("frame_selection", "Frame selection", "F"),
    ("copy", "Copy keys", "Ctrl+C"),
    ("paste", "Paste keys", "Ctrl+V"),
    ("cancel", "Cancel drag", "Esc"),
    ("blend", "Blend…", "Alt+D"),
    *((tool.name, tool.label, tool.shortcut) for tool in SLIDER_TOOLS),
    ("extrapolation", "Extrapolation…", "Shift+E"),
)
"""(name, text, shortcut) of every command, in the order of the tooltip (the slider tools are
named as in ``sliders.SLIDER_TOOLS``)."""
ALSO = {"Backspace": "delete"}
"""Further keys for a command (macOS keyboards have no Delete key)."""
GESTURE_HELP = (
    "Click: select key or handle (Shift adds, Ctrl toggles) · drag empty space: box select",
    "Drag a handle: move the selected handles",
    "Drag keys: snapped (Key ▸ Snapping; Ctrl frees, Shift locks axis) · Esc cancels",
    "Drag a curve between keys: pin it there (its keys' handles follow)",
    "Double-click curve: insert key · wheel: zoom · middle/right drag: pan",
)


class Keymap(QObject):
    """The commands as QActions, triggered by key presses on the watched widgets (module doc)."""

    def __init__(self, parent: QWidget, slots: Mapping[str, Callable[[], None]]) -> None:
        """slots: the function of every command in ``COMMANDS``, by name."""
        super().__init__(parent)
        self.actions: dict[str, QAction] = {}
        self._keys: dict[int, QAction] = {}
        for name, text, keys in COMMANDS:
            action = QAction(text, parent)
            sequence = QKeySequence(keys)
            native = sequence.toString(QKeySequence.SequenceFormat.NativeText)
            action.setToolTip(f"{text} ({native})")
            action.setShortcut(sequence)
            action.setShortcutContext(Qt.ShortcutContext.WidgetShortcut)
            action.triggered.connect(slots[name])
            self.actions[name] = action
            self._keys[_combined(sequence)] = action
        for keys, name in ALSO.items():
            self._keys[_combined(QKeySequence(keys))] = self.actions[name]

    def watch(self, *widgets: QWidget) -> None:
        """Take the key presses of these widgets."""
        for widget in widgets:
            widget.installEventFilter(self)

    def help_text(self) -> str:
        """The gestures and every command with its key, one per line (the plot's tooltip)."""
        lines = list(GESTURE_HELP)
        lines += [action.toolTip() for action in self.actions.values()]
        return "\n".join(lines)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Trigger the command of a key press (and claim its shortcut override)."""
        kind = event.type()
        if kind in (QEvent.Type.ShortcutOverride, QEvent.Type.KeyPress):
            combined = cast(QKeyEvent, event).keyCombination().toCombined()
            action = self._keys.get(combined)
            if action is not None:
                event.accept()
                if kind == QEvent.Type.KeyPress:
                    action.trigger()
                return True
        return super().eventFilter(watched, event)


def _combined(sequence: QKeySequence) -> int:
    """The key (with modifiers) of a one-key sequence, as ``QKeyCombination.toCombined``."""
    return sequence[0].toCombined()  # type: ignore[index]


# --- menus -----------------------------------------------------------------------------------


def _add_choice(
    menu: QMenu, name: str, text: str, icon: QIcon, apply: Callable[[str], object]
) -> QAction:
    action = menu.addAction(icon, text)
    action.setData(name)
    action.setObjectName(name)
    action.triggered.connect(lambda _checked=False, value=name: apply(value))
    return action


def interpolation_menu(parent: QWidget, apply: Callable[[str], None]) -> QMenu:
    """The T menu: constant, linear, Bézier, then each easing family's in / out / in-out, each
    with a picture of its curve; choosing one calls ``apply(name)``."""
    menu = QMenu("Interpolation", parent)
    menu.setToolTipsVisible(True)
    for name in ("constant", "linear", "bezier"):
        _add_choice(menu, name, interpolation_label(name), interpolation_icon(name), apply)
    menu.addSection("Easing")
    for family in EASING_FAMILIES:
        sub = menu.addMenu(interpolation_icon(f"{family}-in-out"), family.capitalize())
        for direction in ("in", "out", "in-out"):
            name = f"{family}-{direction}"
            _add_choice(sub, name, interpolation_label(name), interpolation_icon(name), apply)
    return menu


def tangent_menu(parent: QWidget, apply: Callable[[str], None]) -> QMenu:
    """The V menu: every tangent mode; choosing one calls ``apply(mode)``."""
    menu = QMenu("Tangent mode", parent)
    for mode in TANGENT_MODES:
        _add_choice(menu, mode, tangent_label(mode), QIcon(), apply)
    return menu


EASING_LABELS = {"in": "Ease In", "out": "Ease Out", "in-out": "Ease In and Out"}
"""The Easing menu's text of each easing direction."""


def easing_menu(parent: QWidget, apply: Callable[[str], None]) -> QMenu:
    """The Ctrl+E menu (Blender's Easing Mode): the direction of the chosen keys' easing
    segments, their family kept; choosing one calls ``apply(direction)``."""
    menu = QMenu("Easing", parent)
    menu.setToolTipsVisible(True)
    for direction, text in EASING_LABELS.items():
        icon = interpolation_icon(f"sine-{direction}")
        action = _add_choice(menu, direction, text, icon, apply)
        action.setToolTip(f"Easing segments of the selected keys eased {direction}, same family")
    return menu


def blend_menu(parent: QWidget, start: Callable[[str], object]) -> QMenu:
    """The Alt+D menu of slider tools (Blender's Key ▸ Blend); choosing one calls
    ``start(tool name)``."""
    menu = QMenu("Blend", parent)
    menu.setToolTipsVisible(True)
    for tool in SLIDER_TOOLS:
        action = _add_choice(menu, tool.name, tool.label, QIcon(), start)
        action.setShortcut(QKeySequence(tool.shortcut))
        action.setShortcutContext(Qt.ShortcutContext.WidgetShortcut)  # the keymap has the key
        action.setToolTip(tool.tip)
    return menu


def extrapolation_menu(parent: QWidget, apply: Callable[[str], None]) -> QMenu:
    """The Shift+E menu: every extrapolation mode, for both ends of the chosen channels;
    choosing one calls ``apply(mode)``. Its actions are checkable (``check_menu``)."""
    menu = QMenu("Extrapolation", parent)
    for mode in EXTRAPOLATIONS:
        _add_choice(menu, mode, extrapolation_label(mode), QIcon(), apply).setCheckable(True)
    return menu


def smoothing_menu(parent: QWidget, apply: Callable[[str], None]) -> QMenu:
    """Every auto-handle smoothing of the chosen channels; choosing one calls ``apply(name)``.
    Its actions are checkable (``check_menu``)."""
    menu = QMenu("Auto-handle smoothing", parent)
    for name in SMOOTHINGS:
        _add_choice(menu, name, smoothing_label(name), QIcon(), apply).setCheckable(True)
    return menu


SNAP_LABELS = {
    "frame": "Whole frames",
    "second": "Nearest second",
    "current-frame": "Current frame",
    "nearest-key": "Nearest key",
    "value-grid": "Whole frames and value grid",
    "none": "No snapping",
}
"""The Snapping menu's text of each ``app.views.drag.SNAP_MODES`` mode."""


def snapping_menu(parent: QWidget, apply: Callable[[str], None]) -> QMenu:
    """How key drags snap (``app.views.drag.key_snap``); choosing one calls ``apply(mode)``.
    Its actions are checkable (``check_menu``)."""
    menu = QMenu("Snapping", parent)
    for mode in SNAP_MODES:
        _add_choice(menu, mode, SNAP_LABELS[mode], QIcon(), apply).setCheckable(True)
    return menu


def check_menu(menu: QMenu, current: Collection[str]) -> None:
    """Check the one choice the targets share (none if they differ or there are none)."""
    only = next(iter(current)) if len(current) == 1 else None
    for action in menu.actions():
        if action.isCheckable():
            action.setChecked(action.data() == only)


def menu_action(menu: QMenu, name: str) -> QAction:
    """The action of a menu (or one of its submenus) that applies ``name``; KeyError if none."""
    for action in menu.actions():
        if action.data() == name:
            return action
        sub = action.menu()
        if isinstance(sub, QMenu):
            for inner in sub.actions():
                if inner.data() == name:
                    return inner
    raise KeyError(name)


@cache
def interpolation_icon(name: str, size: tuple[int, int] = (28, 18)) -> QIcon:
    """A small picture of a segment interpolation: its curve from (0, 0) to (1, 1) (drawn once:
    the graph editor's and the window's Key menus show the same)."""
    width, height = size
    pixmap = QPixmap(width, height)
    pixmap.fill(QColor(0, 0, 0, 0))
    t = np.linspace(0.0, 1.0, 48)
    if name == "constant":
        x = np.array([0.0, 1.0, 1.0])
        y = np.array([0.0, 0.0, 1.0])
    elif name == "linear":
        x, y = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    elif name == "bezier":
        x, y = t, t * t * (3.0 - 2.0 * t)
    else:
        family, direction = resolve_easing(name)
        x, y = t, np.asarray(ease_value(family, direction, t, 0.0, 1.0), dtype=np.float64)
    pad = 3.0
    px = pad + x * (width - 2.0 * pad)
    py = (height - pad) - y * (height - 2.0 * pad) * 0.8 - 0.1 * (height - 2.0 * pad)
    painter = QPainter(pixmap)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    painter.setPen(QPen(QColor(GRID), 1.0))
    painter.drawRect(QRectF(0.5, 0.5, width - 1.0, height - 1.0))
    painter.setPen(QPen(QColor(ACCENT), 1.5))
    path = QPainterPath(QPointF(px[0], py[0]))
    for a, b in zip(px[1:], py[1:], strict=True):
        path.lineTo(QPointF(a, b))
    painter.drawPath(path)
    painter.end()
    return QIcon(pixmap)


# --- where pasted keys go ----------------------------------------------------------------------


def paste_targets(
    clipboard: Mapping[TrackKey, T],
    objects: Iterable[str],
    listed: Collection[TrackKey],
    locked: Collection[TrackKey],
) -> dict[TrackKey, T]:
    """Where copied keys go: back into their own tracks if their object is listed; keys copied
    from one object that is not listed go into the same-named channels of every listed object;
    never into a track that is not listed or is locked."""
    shown = list(objects)
    sources = {obj for obj, _ in clipboard}
    targets: dict[TrackKey, T] = {}
    for (obj, channel), copied in clipboard.items():
        if obj in shown:
            keys = [(obj, channel)]
        elif len(sources) == 1:
            keys = [(other, channel) for other in shown]
        else:
            keys = []
        for key in keys:
            if key in listed and key not in locked:
                targets[key] = copied
    return targets
