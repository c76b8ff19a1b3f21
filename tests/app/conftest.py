"""Fixtures of the GUI tests: settings in a temporary folder, and a main-window factory that fails
the test when top-level widgets leak (napari's ``make_napari_viewer`` pattern)."""

from __future__ import annotations

import gc
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import shiboken6
from pyqtgraph.util.garbage_collector import GarbageCollector
from PySide6.QtCore import QCoreApplication, QEvent, QSettings
from PySide6.QtWidgets import QApplication, QMessageBox, QWidget

from app.main_window import EXAMPLE_SCENE


@pytest.fixture(autouse=True)
def temporary_settings(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """Every GUI test keeps its QSettings (layout, recent files) in a folder of its own, never in
    the user's."""
    folder = tmp_path_factory.mktemp("settings")
    for scope in (QSettings.Scope.UserScope, QSettings.Scope.SystemScope):
        QSettings.setPath(QSettings.Format.IniFormat, scope, str(folder))
    yield folder


@pytest.fixture(autouse=True, scope="package")
def garbage_collected_between_events(qapp: QApplication) -> Iterator[GarbageCollector]:
    """As in the editor (``app.editor.collect_garbage_between_events``): the GUI tests' cyclic
    garbage is collected from a timer of the event loop, never inside a paint, where freeing a
    Qt item's wrapper crashes Qt; automatic collection is back on after them."""
    was_on = gc.isenabled()
    collector = GarbageCollector(interval=0.25)
    yield collector
    collector.timer.stop()
    if was_on:
        gc.enable()


@pytest.fixture(autouse=True)
def widgets_kept_until_closed(request, qtbot, monkeypatch) -> None:
    """Widgets given to ``qtbot.addWidget`` stay referenced until pytest-qt has closed them at
    teardown (``pytest_runtest_teardown`` below lets go). pytest-qt keeps only a weak
    reference: a parentless view whose test has returned is garbage, and a garbage collection
    while it paints (pytest-qt runs the event loop after the test) deletes it in the middle of
    its own paint event, which crashes."""
    kept: list[object] = []
    request.node.widgets_kept = kept
    add = qtbot.addWidget

    def add_and_keep(widget, *args, **kwargs):  # type: ignore[no-untyped-def]
        kept.append(widget)
        return add(widget, *args, **kwargs)

    monkeypatch.setattr(qtbot, "addWidget", add_and_keep)


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_teardown(item: pytest.Item) -> None:
    """Let go of the kept widgets once pytest-qt has closed them (its teardown wrapper runs
    first) and before the fixtures' teardown, whose leak check must not find them held."""
    kept = getattr(item, "widgets_kept", None)
    if kept:
        kept.clear()


def flush_deletions() -> None:
    """Run pending deleteLater()s and collect garbage, so only live widgets remain."""
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    QCoreApplication.processEvents()
    gc.collect()
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)


def top_level_widgets() -> set[QWidget]:
    """The application's top-level widgets now (after flushing deletions)."""
    flush_deletions()
    return set(QApplication.topLevelWidgets())


def describe_widgets(widgets: set[QWidget]) -> str:
    """One name per widget: its class and object name (a menu's first actions too), for a
    failure message."""
    names = []
    for widget in widgets:
        name = f"{type(widget).__name__}({widget.objectName()!r})"
        actions = [a.text() for a in widget.actions() if a.text()][:3]
        if actions:
            name += f" with {', '.join(actions)}"
        names.append(name)
    return "; ".join(sorted(names))


def assert_no_leaked_widgets(before: set[QWidget]) -> None:
    """Fail (pytest.fail) if top-level widgets exist now that were not in ``before``; the leaked
    ones are deleted first, so one leak does not fail the tests after it."""
    leaked = top_level_widgets() - before
    if leaked:
        names = describe_widgets(leaked)
        for widget in leaked:
            widget.deleteLater()
        flush_deletions()
        pytest.fail(f"top-level widgets leaked: {names}")


@pytest.fixture
def main_window(qtbot, monkeypatch) -> Iterator[Callable[..., object]]:
    """A factory ``main_window(scene=EXAMPLE, size=(1280, 800), show=True)`` → a themed
    MainWindow on a fresh Document; None for ``scene`` leaves the document empty, a path opens
    that file, the default the built-in example; None for ``size`` keeps the saved geometry.

    At the end every window is closed (discarding changes) and deleted, the application's look
    is put back, and the test fails if top-level widgets are left that were not there before."""
    import pyqtgraph as pg

    from app import theme
    from app.document import Document
    from app.main_window import MainWindow

    app = QApplication.instance()
    assert isinstance(app, QApplication)
    look = (app.style().name(), app.palette(), app.styleSheet())
    plot_colours = {name: pg.getConfigOption(name) for name in ("background", "foreground")}
    theme.apply_theme(app)
    before = top_level_widgets()
    windows: list[MainWindow] = []

    def discard_and_close(window: QWidget) -> None:
        monkeypatch.setattr(
            QMessageBox, "question", lambda *_a, **_k: QMessageBox.StandardButton.Discard
        )

    def make(
        scene: str | Path | None = EXAMPLE_SCENE,
        size: tuple[int, int] | None = (1280, 800),
        show: bool = True,
    ) -> MainWindow:
        document = Document()
        window = MainWindow(document)
        qtbot.addWidget(window, before_close_func=discard_and_close)
        windows.append(window)
        if size is not None:
            window.resize(*size)
        if scene is not None:
            if Path(scene) == EXAMPLE_SCENE:
                window.load_example()
            else:
                window.load(scene)
        if show:
            window.show()
            qtbot.waitExposed(window)
        return window

    yield make

    while windows:
        window = windows.pop()
        if shiboken6.isValid(window):
            discard_and_close(window)
            window.close()
            window.deleteLater()
        del window  # a live wrapper would keep its views' (parentless) pyqtgraph menus alive
    # Put the look back, so tests without this fixture see the same application in any order.
    app.setStyleSheet(look[2])
    app.setStyle(look[0])
    app.setPalette(look[1])
    pg.setConfigOptions(**plot_colours)
    assert_no_leaked_widgets(before)
