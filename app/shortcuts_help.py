"""Help → Keyboard shortcuts: every shortcut of the window and its views, in a searchable list.

The rows are read from the actions themselves (``shortcut_rows``), so the list never drifts from
what the keys do: each action with a shortcut under the window, with the view it works in (the
view's dock title) or "Everywhere" for the window's own.
"""

from __future__ import annotations

from collections.abc import Mapping

from PySide6.QtCore import QObject, Qt
from PySide6.QtGui import QAction, QGuiApplication, QKeySequence
from PySide6.QtWidgets import (
    QDialog,
    QHeaderView,
    QLayout,
    QLineEdit,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

__all__ = ["ShortcutsWindow", "shortcut_rows"]

Row = tuple[str, str, str]
"""(keys, command, where)."""


def _where(action: QAction, views: Mapping[QObject, str]) -> str:
    owner: QObject | None = action.parent()
    while owner is not None:
        if owner in views:
            return views[owner]
        owner = owner.parent()
    return "Everywhere"


def shortcut_rows(window: QWidget, views: Mapping[QObject, str]) -> list[Row]:
    """(keys, command, where) of every action under window with a shortcut, sorted by where and
    command; views: each view widget → the name shown for it."""
    rows: set[Row] = set()
    for action in window.findChildren(QAction):
        keys = [k for k in action.shortcuts() if not k.isEmpty()]
        if not keys:
            continue
        text = action.text().replace("&", "").rstrip("…").strip() or action.toolTip()
        shown = ", ".join(k.toString(QKeySequence.SequenceFormat.NativeText) for k in keys)
        rows.add((shown, text, _where(action, views)))
    return sorted(rows, key=lambda row: (row[2] != "Everywhere", row[2], row[1].lower()))


class ShortcutsWindow(QDialog):
    """The list of shortcuts with a search field: typing filters the rows (any column)."""

    def __init__(self, rows: list[Row], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("shortcutsWindow")
        self.setWindowTitle("Keyboard shortcuts")
        self.search = QLineEdit(self)
        self.search.setObjectName("shortcutSearch")
        self.search.setPlaceholderText("Search shortcuts (a key, a command or a view)")
        self.search.setClearButtonEnabled(True)
        self.table = QTableWidget(len(rows), 3, self)
        self.table.setObjectName("shortcutTable")
        self.table.setHorizontalHeaderLabels(["Keys", "Command", "Where"])
        self.table.verticalHeader().hide()
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.table.setSelectionBehavior(QTableWidget.SelectionBehavior.SelectRows)
        header = self.table.horizontalHeader()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(2, QHeaderView.ResizeMode.ResizeToContents)
        for r, row in enumerate(rows):
            for c, text in enumerate(row):
                item = QTableWidgetItem(text)
                item.setToolTip(text)
                self.table.setItem(r, c, item)
        layout = QVBoxLayout(self)
        if QGuiApplication.platformName() == "offscreen":
            layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)  # (it warns)
        layout.addWidget(self.search)
        layout.addWidget(self.table)
        self.search.textChanged.connect(self.filter)
        self.resize(560, 520)
        self.search.setFocus(Qt.FocusReason.OtherFocusReason)

    def filter(self, text: str) -> None:
        """Show only the rows with text in one of their cells (case-insensitive)."""
        wanted = text.strip().lower()
        for r in range(self.table.rowCount()):
            cells = [self.table.item(r, c) for c in range(3)]
            found = any(wanted in cell.text().lower() for cell in cells if cell is not None)
            self.table.setRowHidden(r, bool(wanted) and not found)

    def shown_rows(self) -> list[Row]:
        """The rows the filter leaves visible."""
        out: list[Row] = []
        for r in range(self.table.rowCount()):
            if not self.table.isRowHidden(r):
                cells = [self.table.item(r, c) for c in range(3)]
                keys, command, where = (cell.text() if cell else "" for cell in cells)
                out.append((keys, command, where))
        return out
