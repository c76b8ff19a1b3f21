"""DockTitle: a dock's title bar, the title then its float and close buttons (their padding is
``app.theme.STYLESHEET``'s; the bar paints its own background in the theme's colours).

Qt's own title bar, drawn through a style sheet, asks the style for its height and least width
each time the main window lays its docks out, several thousand times a pass (about a third of
adding an object went there). This bar is an ordinary widget: its layout computes its size once,
until its font or text changes. Mouse presses it does not take go to the dock as before, so it
still drags, docks and floats (double-click) the dock.
"""

from __future__ import annotations

from PySide6.QtCore import QSize, Qt
from PySide6.QtGui import QColor, QIcon, QPainter, QPaintEvent
from PySide6.QtWidgets import QDockWidget, QHBoxLayout, QStyle, QToolButton, QWidget

from app import theme
from app.views.elided import ElidedLabel

__all__ = ["BUTTON_ICON", "DockTitle", "install_title"]

BUTTON_ICON = 10
"""The float and close buttons' icon size in pixels (Qt's own title bar's)."""


class DockTitle(QWidget):
    """The title bar of ``dock``: its window title (elided, whole on hover), float, close."""

    def __init__(self, dock: QDockWidget) -> None:
        super().__init__(dock)
        self.setObjectName(f"{dock.objectName()}_title")
        layout = QHBoxLayout(self)
        layout.setContentsMargins(10, 3, 3, 3)  # where Qt's own bar put its text and buttons
        layout.setSpacing(6)
        self.label = ElidedLabel(dock.windowTitle(), self)
        self.label.setObjectName("dock_title_text")
        layout.addWidget(self.label, 1)
        style = dock.style()
        self.float_button = self._button(
            style.standardIcon(QStyle.StandardPixmap.SP_TitleBarNormalButton),
            "Float or dock this view (or double-click the title)",
        )
        self.close_button = self._button(
            style.standardIcon(QStyle.StandardPixmap.SP_TitleBarCloseButton),
            "Hide this view (View menu shows it again)",
        )
        layout.addWidget(self.float_button)
        layout.addWidget(self.close_button)
        self.float_button.clicked.connect(lambda: dock.setFloating(not dock.isFloating()))
        self.close_button.clicked.connect(dock.close)
        dock.windowTitleChanged.connect(self.label.setText)
        dock.featuresChanged.connect(self._show_buttons)
        self._show_buttons(dock.features())

    def _button(self, icon: QIcon, tooltip: str) -> QToolButton:
        button = QToolButton(self)
        button.setIcon(icon)
        button.setIconSize(QSize(BUTTON_ICON, BUTTON_ICON))
        button.setAutoRaise(True)
        button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        button.setToolTip(tooltip)
        return button

    def _show_buttons(self, features: QDockWidget.DockWidgetFeature) -> None:
        feature = QDockWidget.DockWidgetFeature
        self.float_button.setVisible(bool(features & feature.DockWidgetFloatable))
        self.close_button.setVisible(bool(features & feature.DockWidgetClosable))

    def paintEvent(self, event: QPaintEvent) -> None:
        painter = QPainter(self)
        rect = self.rect()
        painter.fillRect(rect, QColor(theme.PANEL_LIGHT))
        painter.fillRect(rect.x(), rect.bottom(), rect.width(), 1, QColor(theme.BACKGROUND))
        painter.end()


def install_title(dock: QDockWidget) -> DockTitle:
    """Give ``dock`` a DockTitle for its title bar; returns it."""
    title = DockTitle(dock)
    dock.setTitleBarWidget(title)
    return title
