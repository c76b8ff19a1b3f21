"""The layout serves the curve editor: the graph editor's plot is wide at small window sizes,
names never widen a dock, presets and a maximised view (through the real window)."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, Qt
from PySide6.QtGui import QAction, QFontMetrics, QImage, QPainter
from PySide6.QtWidgets import QApplication, QScrollArea, QTabBar

from app.main_window import LAYOUTS, MainWindow
from app.views.elided import ElidedLabel
from tests.app._gui import send_mouse

LONG = "a_glider_with_a_name_much_longer_than_any_dock_should_ever_be_made_wide_for_" * 2


def _areas(window: MainWindow) -> dict[str, int]:
    """Each dock on screen (a tab behind another is not) and its area in pixels."""
    return {
        key: dock.width() * dock.height()
        for key, dock in window.docks.items()
        if dock.isVisible() and not dock.visibleRegion().isEmpty()
    }


def _settled(qtbot, window: MainWindow) -> None:
    def clipped() -> list[str]:
        return [
            key
            for key, dock in window.docks.items()
            if dock.isVisible()
            and dock.widget().width() < dock.widget().minimumSizeHint().width() - 1
        ]

    qtbot.waitUntil(lambda: not clipped(), timeout=3000)
    qtbot.wait(200)  # the docks are sized for the shown window once it has painted


@pytest.mark.parametrize(("size", "least"), [((1024, 700), 400), ((1280, 800), 600)])
def test_graph_plot_is_wide_and_every_control_fits_at_small_sizes(main_window, qtbot, size, least):
    window = main_window(size=size)
    _settled(qtbot, window)
    plot = window.views["graph_editor"].plot
    assert plot.isVisible()
    assert plot.width() >= least, f"graph plot is {plot.width()} px wide at {size}"
    areas = _areas(window)
    assert max(areas, key=areas.__getitem__) == "graph_editor"
    for key, dock in window.docks.items():
        if not dock.isVisible():
            continue
        widget = dock.widget()
        hint = widget.minimumSizeHint()
        assert widget.width() >= hint.width() - 1, key
        assert widget.height() >= hint.height() - 1, key
        assert dock.geometry().right() <= window.width(), key
        for scroll in widget.findChildren(QScrollArea):  # the inspector's column, …
            if scroll.isVisible() and scroll.widget() is not None:
                need = scroll.widget().minimumSizeHint().width()
                room = scroll.viewport().width()
                assert need <= room, f"{key}: its content needs {need} px of {room}: cut off"
    path_view = window.views["path_view"]
    for control in (
        path_view.projection_box,
        path_view.equal_ticks_box,
        path_view.speed_colour_box,
    ):
        right = control.mapTo(path_view, QPoint(control.width(), 0)).x()
        assert control.isVisible() and right <= path_view.width(), control.text()


def test_a_long_object_name_widens_no_dock_and_is_elided_with_a_tooltip(main_window, qtbot):
    window = main_window(size=(1024, 700))
    _settled(qtbot, window)
    before = {key: dock.width() for key, dock in window.docks.items()}
    window.document.rename_object("glider", LONG)
    window.document.set_selected_object(LONG)
    qtbot.wait(100)
    after = {key: dock.width() for key, dock in window.docks.items()}
    assert after == before, (before, after)
    for key in ("path_view", "ease_view"):
        title = window.views[key].title_label
        assert isinstance(title, ElidedLabel)
        assert title.is_elided()
        assert title.shown_text().endswith("…") and len(title.shown_text()) < len(LONG)
        assert LONG in title.hover_text()
    assert window.views["graph_editor"].plot.width() >= 400


def test_elided_label_shows_short_text_whole_and_keeps_its_own_tooltip(qtbot):
    label = ElidedLabel("<b>ball</b> on a path")
    qtbot.addWidget(label)
    label.setToolTip("the view's hint")
    label.resize(400, 20)
    assert not label.is_elided()
    assert label.shown_text() == "ball on a path"
    assert label.hover_text() == "the view's hint"
    label.resize(40, 20)
    assert label.is_elided()
    assert label.hover_text() == "ball on a path\nthe view's hint"
    assert label.minimumSizeHint().width() == 1


def test_elided_label_measures_its_text_again_when_the_text_font_or_format_changes(qtbot):
    """The measured width is kept between paints; each input of it measures anew (against a
    fresh label of the same text and font, the oracle)."""
    label = ElidedLabel("<b>ball</b> on a path")
    qtbot.addWidget(label)

    def fresh_width() -> int:
        other = ElidedLabel(label.text())
        qtbot.addWidget(other)
        other.setFont(label.font())
        other.setTextFormat(label.textFormat())
        return other.sizeHint().width()

    short = label.sizeHint().width()
    assert short == fresh_width()
    label.setText("<b>ball</b> on a much longer path than before")
    assert label.sizeHint().width() == fresh_width() > short
    font = label.font()
    font.setPointSizeF(font.pointSizeF() * 2)
    label.setFont(font)
    assert label.sizeHint().width() == fresh_width()
    label.setTextFormat(Qt.TextFormat.PlainText)  # the tags are now drawn as text
    assert label.sizeHint().width() == fresh_width()


@pytest.mark.parametrize(
    ("name", "largest"),
    [("animation", "graph_editor"), ("path", "path_view"), ("review", "viewport")],
)
def test_each_layout_preset_from_the_view_menu_puts_its_view_first(
    main_window, qtbot, name, largest
):
    window = main_window(size=(1280, 800))
    found = window.findChild(QAction, f"layout_{name}")
    assert found is not None
    menus = [a for a in window.view_menu.actions() if a.menu() is not None]
    assert any(found in a.menu().actions() for a in menus)
    found.trigger()
    assert window.layout_name == name
    qtbot.wait(100)
    areas = _areas(window)
    assert max(areas, key=areas.__getitem__) == largest
    assert window.docks["timeline"].isVisible()


def test_an_unknown_layout_is_refused_by_name(main_window):
    window = main_window(show=False)
    with pytest.raises(ValueError, match="layout: expected one of animation, path, review"):
        window.apply_layout("cinema")
    assert LAYOUTS == ("animation", "path", "review")


def test_maximize_shows_the_view_alone_and_again_puts_the_docks_back(main_window, qtbot):
    window = main_window(size=(1280, 800))
    _settled(qtbot, window)
    visible = {key for key, dock in window.docks.items() if dock.isVisible()}
    geometry = window.docks["graph_editor"].geometry()
    assert window.toggle_maximized("path_view") == "path_view"
    qtbot.wait(50)
    assert window.maximized_view == "path_view"
    assert [k for k, d in window.docks.items() if d.isVisible()] == ["path_view"]
    assert window.docks["path_view"].width() >= window.width() - 4
    assert window.toggle_maximized() is None
    qtbot.wait(50)
    assert window.maximized_view is None
    assert {key for key, dock in window.docks.items() if dock.isVisible()} == visible
    assert window.docks["graph_editor"].geometry() == geometry


def test_ctrl_space_maximizes_the_view_with_the_focus(main_window, qtbot, monkeypatch):
    window = main_window(size=(1280, 800))
    window.activateWindow()
    qtbot.waitActive(window)
    # The pointer is away from every view, so the focus decides.
    monkeypatch.setattr(QApplication, "widgetAt", staticmethod(lambda *_a: None))
    plot = window.views["path_view"].plot
    plot.setFocus(Qt.FocusReason.OtherFocusReason)
    qtbot.waitUntil(lambda: QApplication.focusWidget() is plot)
    action = window.findChild(QAction, "maximize_view")
    assert action is not None and action.shortcut().toString() == "Ctrl+Space"
    qtbot.keyClick(window.windowHandle(), Qt.Key.Key_Space, Qt.KeyboardModifier.ControlModifier)
    assert window.maximized_view == "path_view"
    qtbot.keyClick(window.windowHandle(), Qt.Key.Key_Space, Qt.KeyboardModifier.ControlModifier)
    assert window.maximized_view is None
    assert window.docks["graph_editor"].isVisible()


def test_maximize_with_no_view_at_the_pointer_or_focus_says_so(main_window, monkeypatch):
    window = main_window()
    monkeypatch.setattr(QApplication, "widgetAt", staticmethod(lambda *_a: None))
    monkeypatch.setattr(QApplication, "focusWidget", staticmethod(lambda: None))
    assert window.toggle_maximized() is None
    assert "point at a view" in window.statusBar().currentMessage()


def test_the_status_bar_shows_a_drags_modifiers_while_it_runs(main_window, qtbot):
    window = main_window(size=(1280, 800))
    _settled(qtbot, window)
    view = window.views["path_view"]
    window.document.set_selected_object("glider")
    qtbot.wait(50)
    point = window.document.scene.objects["glider"].position.path.points[3]
    start = view.pixel_of(np.asarray(point, dtype=float))
    viewport = view.plot.viewport()
    shift = Qt.KeyboardModifier.ShiftModifier
    qtbot.mousePress(viewport, Qt.MouseButton.LeftButton, shift, start)
    for i in range(1, 5):
        qtbot.wait(15)
        send_mouse(
            viewport,
            QEvent.Type.MouseMove,
            start + QPoint(10 * i, 1),
            Qt.MouseButton.NoButton,
            Qt.MouseButton.LeftButton,
            shift,
        )
    message = window.statusBar().currentMessage()
    assert message == "Dragging · [Shift: axis lock on x] · Ctrl: no snap · Esc: cancel"
    window.grab().save("/tmp/drag_status.png")
    qtbot.wait(15)
    qtbot.mouseRelease(viewport, Qt.MouseButton.LeftButton, shift, start + QPoint(40, 1))
    assert window.statusBar().currentMessage() == ""
    assert window.document.undo_stack.count() == 1


def _drawn_labels(axis) -> list[tuple[float, str]]:
    """(centre along the axis, text) of each tick label the axis draws now."""
    image = QImage(8, 8, QImage.Format.Format_ARGB32)
    painter = QPainter(image)
    try:
        _, _, texts = axis.generateDrawSpecs(painter)
    finally:
        painter.end()
    return [(rect.center().y(), text) for rect, _, text in texts]


@pytest.mark.parametrize("size", [(1024, 700), (1280, 800), (1920, 1080)])
def test_plots_and_dock_tabs_stay_readable_in_a_small_window(main_window, qtbot, size):
    window = main_window(size=size)
    _settled(qtbot, window)
    ease, path = window.views["ease_view"], window.views["path_view"]
    plots = {
        "distance": ease.distance_plot,
        "speed": ease.speed_plot,
        "path": path.plot.getPlotItem(),
    }
    for name, plot in plots.items():
        height = plot.getViewBox().height()
        assert height >= 50, f"the {name} plot is {height:.0f} px tall at {size}"
        axis = plot.getAxis("left")
        labels = _drawn_labels(axis)
        assert labels, f"the {name} plot's values have no label at {size}"
        apart = QFontMetrics(axis.font()).height()
        centres = sorted(y for y, _ in labels)
        gaps = np.diff(centres)
        assert np.all(gaps >= apart), f"{name}: labels {labels} crowd ({apart} px a text)"
    speed_axis = ease.speed_plot.getAxis("left")
    assert speed_axis.label.boundingRect().width() <= speed_axis.height()
    tree = window.views["outliner"].tree  # its details elide ("…") inside the view, not cut
    assert tree.header().length() <= tree.viewport().width()
    tabs = [bar for bar in window.findChildren(QTabBar) if bar.isVisible()]
    assert len(tabs) == 2  # the side column's and the path view's tabbed docks
    for bar in tabs:
        for i in range(bar.count()):
            wanted, shown = bar.tabSizeHint(i).width(), bar.tabRect(i).width()
            assert shown >= wanted, f"the {bar.tabText(i)!r} tab is cut short at {size}"
    areas = _areas(window)
    assert max(areas, key=areas.__getitem__) == "graph_editor"


def test_a_tall_speed_plot_names_its_unit_and_a_short_one_only_the_quantity(main_window, qtbot):
    window = main_window(size=(1920, 1080))
    _settled(qtbot, window)
    axis = window.views["ease_view"].speed_plot.getAxis("left")
    assert axis.labelText == "speed"  # "speed /frame" is longer than the plot is tall
    dock = window.docks["ease_view"]
    window.resizeDocks([dock], [420], Qt.Orientation.Vertical)
    qtbot.waitUntil(lambda: axis.labelText == "speed /frame", timeout=3000)
    assert axis.label.boundingRect().width() <= axis.height()
