"""Dock title bars (app.dock_title): what Qt's own bar did (title, float, close, double-click
to float), without the style being asked for every dock's title in each layout pass."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPoint, Qt, QTimer
from PySide6.QtGui import QContextMenuEvent
from PySide6.QtWidgets import QApplication, QDockWidget, QProxyStyle, QStyle, QStyleFactory

from app.dock_title import DockTitle
from app.views.elided import ElidedLabel

DOCK_TITLE_METRICS = (
    QStyle.PixelMetric.PM_DockWidgetTitleMargin,
    QStyle.PixelMetric.PM_DockWidgetTitleBarButtonMargin,
    QStyle.PixelMetric.PM_DockWidgetFrameWidth,
)
OWN_WINDOWS = pytest.mark.qt_log_ignore("This plugin does not support")  # floated, a menu


class CountingStyle(QProxyStyle):
    """Fusion, counting the pixel metrics asked for."""

    def __init__(self) -> None:
        super().__init__(QStyleFactory.create("Fusion"))
        self.asked: dict[QStyle.PixelMetric, int] = {}

    def pixelMetric(self, metric, option=None, widget=None):
        self.asked[metric] = self.asked.get(metric, 0) + 1
        return super().pixelMetric(metric, option, widget)


def test_every_dock_shows_its_title_and_buttons(main_window):
    window = main_window()
    for key, dock in window.docks.items():
        title = dock.titleBarWidget()
        assert isinstance(title, DockTitle), key
        assert title.label.text() == dock.windowTitle(), key
        if dock.isVisible() and not dock.visibleRegion().isEmpty():
            assert title.isVisible(), key
            assert title.float_button.isVisible() and title.close_button.isVisible(), key
    dock = window.docks["outliner"]
    dock.setWindowTitle("Scene Outline")
    assert dock.titleBarWidget().label.text() == "Scene Outline"


@OWN_WINDOWS
def test_float_and_close_buttons_act_on_their_dock(main_window, qtbot):
    window = main_window()
    dock = window.docks["timeline"]
    title = dock.titleBarWidget()
    qtbot.mouseClick(title.float_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(dock.isFloating, timeout=2000)
    qtbot.mouseClick(title.float_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: not dock.isFloating(), timeout=2000)
    qtbot.mouseClick(title.close_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: not dock.isVisible(), timeout=2000)
    assert not window.docks["timeline"].toggleViewAction().isChecked()
    dock.toggleViewAction().trigger()
    qtbot.waitUntil(dock.isVisible, timeout=2000)


@OWN_WINDOWS
def test_right_clicking_the_title_lists_the_views_as_before(main_window, qtbot):
    window = main_window()
    label = window.docks["outliner"].titleBarWidget().label
    shown: list[list[str]] = []

    def read_and_close() -> None:  # the window's menu runs its own loop: look from inside it
        popup = QApplication.activePopupWidget()
        if popup is not None:
            shown.append([action.text() for action in popup.actions()])
            popup.close()

    QTimer.singleShot(100, read_and_close)
    at = QPoint(5, label.height() // 2)
    event = QContextMenuEvent(QContextMenuEvent.Reason.Mouse, at, label.mapToGlobal(at))
    QApplication.sendEvent(label, event)
    qtbot.waitUntil(lambda: bool(shown), timeout=2000)
    titles = {dock.windowTitle() for dock in window.docks.values()}
    assert titles <= set(shown[0])


@OWN_WINDOWS
def test_double_clicking_the_title_floats_the_dock_as_before(main_window, qtbot):
    window = main_window()
    dock = window.docks["outliner"]
    label = dock.titleBarWidget().label
    qtbot.mouseDClick(label, Qt.MouseButton.LeftButton, pos=QPoint(5, label.height() // 2))
    qtbot.waitUntil(dock.isFloating, timeout=2000)


def test_a_dock_without_a_feature_hides_its_button(main_window):
    window = main_window()
    dock = window.docks["history"]
    title = dock.titleBarWidget()
    dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable)
    assert title.float_button.isHidden() and title.close_button.isHidden()
    dock.setFeatures(
        QDockWidget.DockWidgetFeature.DockWidgetMovable
        | QDockWidget.DockWidgetFeature.DockWidgetClosable
    )
    assert title.float_button.isHidden() and not title.close_button.isHidden()


def test_a_long_title_elides_and_never_widens_its_dock(main_window, qtbot):
    window = main_window()
    dock = window.docks["outliner"]
    qtbot.wait(100)
    least = dock.minimumSizeHint().width()
    dock.setWindowTitle("An outliner title far longer than any dock in this window is wide " * 3)
    QApplication.processEvents()
    label = dock.titleBarWidget().label
    assert isinstance(label, ElidedLabel)
    assert dock.minimumSizeHint().width() == least
    assert label.is_elided()
    assert "far longer" in label.hover_text()


def test_a_layout_pass_no_longer_asks_the_style_for_each_docks_title(main_window):
    """Qt's own title bar asked for these metrics thousands of times in the window's layout
    passes after one added object (4,585 times the button margin here); the DockTitle's layout
    keeps its size until its font or text change."""
    window = main_window()
    app = QApplication.instance()
    style = CountingStyle()
    app.setStyle(style)  # the main_window fixture puts the application's look back
    for _ in range(5):
        QApplication.processEvents()
    style.asked.clear()
    window.document.add_object()
    for _ in range(5):
        QApplication.processEvents()
    asked = sum(style.asked.get(metric, 0) for metric in DOCK_TITLE_METRICS)
    assert asked < 50, style.asked
