"""The main window as a user works with it: docks, layout, files, errors, title, undo, start-up."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shiboken6
from PySide6.QtCore import QMimeData, QPoint, QPointF, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDropEvent, QImage, QKeySequence
from PySide6.QtWidgets import QApplication, QDockWidget, QFileDialog, QMessageBox, QWidget

from app import theme
from app.main_window import EXAMPLE_SCENE, VIEWS, MainWindow
from core.scene_io import load_scene, scene_to_dict
from tests.app._gui import PaintLog, send_wheel
from tests.app.conftest import assert_no_leaked_widgets, top_level_widgets

ROOT = Path(__file__).resolve().parents[2]
BAD = ROOT / "tests" / "data" / "bad"
DOCKS = [spec.key for spec in VIEWS] + ["history"]
Answer = QMessageBox.StandardButton


@pytest.fixture
def dialogs(monkeypatch):
    """Record QMessageBox.critical / question calls instead of showing them; ``answer`` is what
    question returns (Discard unless a test sets it)."""

    class Recorder:
        answer = Answer.Discard

        def __init__(self) -> None:
            self.critical: list[tuple[str, str]] = []
            self.questions: list[str] = []

    recorder = Recorder()

    def critical(_parent, title, text, *_args, **_kwargs):
        recorder.critical.append((title, text))
        return Answer.Ok

    def question(_parent, _title, text, *_args, **_kwargs):
        recorder.questions.append(text)
        return recorder.answer

    monkeypatch.setattr(QMessageBox, "critical", critical)
    monkeypatch.setattr(QMessageBox, "question", question)
    return recorder


def _copy_example(tmp_path: Path, name: str = "showcase.json") -> Path:
    target = tmp_path / name
    shutil.copyfile(EXAMPLE_SCENE, target)
    return target


def _edit(window: MainWindow) -> None:
    """One undoable edit: a new key on the first object's first track."""
    document = window.document
    name = next(iter(document.scene.objects))
    channel = next(iter(document.scene.objects[name].tracks))
    frames = document.scene.objects[name].tracks[channel].frames
    document.insert_key(name, channel, float(frames[0]) + 0.1 * len(frames), 2.0)


# -- building, docks, layout ---------------------------------------------------------------------


def test_window_builds_on_the_example_with_every_dock(main_window):
    window = main_window()
    assert set(window.docks) == set(DOCKS)
    for key, dock in window.docks.items():
        assert isinstance(dock, QDockWidget)
        assert dock.isVisible(), key
        assert dock.widget() is not None
        assert dock.objectName() == f"{key}_dock"
    assert window.document.scene.objects, "the example has objects"
    assert window.document.selected_object == next(iter(window.document.scene.objects))
    assert window.windowTitle() == "showcase (example)[*] — Inbetweener"
    assert not window.isWindowModified()
    assert window.document.file_path is None, "saving the example must not overwrite it"


def test_every_view_is_a_real_view_not_a_placeholder(main_window):
    window = main_window()
    assert window.missing_views == {}
    for spec in VIEWS:
        assert type(window.views[spec.key]).__name__ == spec.class_name


def test_timeline_runs_along_the_bottom_under_the_ease_profile(main_window):
    window = main_window()
    docks = window.docks
    timeline, ease = docks["timeline"].geometry(), docks["ease_view"].geometry()
    assert all(d.geometry().bottom() <= timeline.bottom() for d in docks.values() if d.isVisible())
    assert timeline.top() > ease.bottom()
    assert (timeline.left(), timeline.width()) == (ease.left(), ease.width()), (
        "the ease profile and the timeline share their frame axis"
    )
    assert timeline.right() >= window.width() - 4


def _unclipped(window: MainWindow) -> bool:
    return all(
        dock.widget().width() >= dock.widget().minimumSizeHint().width() - 1
        for dock in window.docks.values()
        if dock.isVisible()
    )


def test_default_layout_has_its_columns_with_nothing_squeezed(main_window, qtbot):
    window = main_window()
    qtbot.waitUntil(lambda: _unclipped(window), timeout=2000)  # once the views are polished
    at = {key: dock.geometry() for key, dock in window.docks.items()}
    assert at["outliner"].left() == at["inspector"].left() == 0
    assert at["outliner"].bottom() < at["inspector"].top()
    assert at["outliner"].right() < at["graph_editor"].left()
    assert at["graph_editor"].right() < at["viewport"].left()
    assert at["viewport"].left() == at["path_view"].left()
    assert at["viewport"].bottom() < at["path_view"].top() < at["ease_view"].top()
    assert at["graph_editor"].left() == at["ease_view"].left()
    assert at["outliner"].width() >= 180
    assert at["graph_editor"].width() >= 700
    assert at["graph_editor"].height() >= 300
    assert at["ease_view"].height() >= 150


def test_a_path_edit_repaints_the_views_not_the_docks_around_them(main_window, qtbot):
    window = main_window()
    qtbot.waitUntil(lambda: _unclipped(window), timeout=2000)
    document = window.document
    document.set_selected_object("glider")
    for _ in range(3):
        QApplication.processEvents()
    label = window.views["path_view"].length_label
    paints = PaintLog(window, *window.docks.values(), label)
    point = np.array(document.scene.objects["glider"].position.path.points[2], dtype=float)
    for step in range(1, 4):  # like a drag: the length and max speed change every step
        document.move_path_point("glider", 2, tuple(point + np.array([0.5 * step, 0.0, 0.0])))
        QApplication.processEvents()
    paints.stop()
    assert paints.count(label) >= 3
    docks = [name for name, dock in window.docks.items() if paints.count(dock)]
    assert docks == [] and paints.count(window) == 0  # (their title bars cost)


def test_each_dock_can_be_hidden_and_brought_back_from_the_view_menu(main_window, qtbot):
    window = main_window()
    for key in DOCKS:
        dock = window.docks[key]
        action = dock.toggleViewAction()
        assert action in window.view_menu.actions()
        if key in ("history", "script"):
            dock.raise_()
        action.trigger()
        qtbot.waitUntil(lambda dock=dock: not dock.isVisible())
        assert not action.isChecked(), key
        action.trigger()
        qtbot.waitUntil(dock.isVisible)
        assert action.isChecked(), key


def test_reset_layout_brings_back_hidden_and_moved_docks(main_window, qtbot):
    window = main_window()
    docks = window.docks
    docks["outliner"].toggleViewAction().trigger()
    window.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, docks["graph_editor"])
    window.tabifyDockWidget(docks["viewport"], docks["timeline"])
    assert not docks["outliner"].isVisible()
    assert window.dockWidgetArea(docks["graph_editor"]) == Qt.DockWidgetArea.RightDockWidgetArea

    window.reset_layout_action.trigger()
    qtbot.waitUntil(docks["outliner"].isVisible)
    for key, dock in docks.items():
        assert not dock.isFloating(), key
        if key not in ("history", "shape_view", "script"):  # tabbed behind another
            assert dock.isVisible(), key
    assert window.dockWidgetArea(docks["graph_editor"]) == Qt.DockWidgetArea.LeftDockWidgetArea
    assert window.dockWidgetArea(docks["timeline"]) == Qt.DockWidgetArea.LeftDockWidgetArea
    assert window.tabifiedDockWidgets(docks["timeline"]) == []
    assert window.tabifiedDockWidgets(docks["inspector"]) == [docks["history"]]
    assert window.tabifiedDockWidgets(docks["path_view"]) == [docks["shape_view"], docks["script"]]


def test_layout_is_kept_between_sessions_in_the_settings(main_window, temporary_settings):
    first = main_window()
    first.docks["path_view"].toggleViewAction().trigger()
    first.resize(760, 560)  # the offscreen screen is 800×600: restoreGeometry keeps it inside
    assert first.close()
    files = list(temporary_settings.rglob("*.ini"))
    assert [f.name for f in files] == ["Inbetweener.ini"]
    assert "window" in files[0].read_text()

    second = main_window(size=None)
    assert not second.docks["path_view"].isVisible()
    assert second.docks["graph_editor"].isVisible()
    assert (second.width(), second.height()) == (760, 560)


# -- menus, shortcuts, tooltips ------------------------------------------------------------------


def test_file_and_edit_actions_use_the_standard_shortcuts_and_name_them(main_window):
    window = main_window(show=False)
    standard = QKeySequence.StandardKey
    for name, key in [
        ("new_action", standard.New),
        ("open_action", standard.Open),
        ("save_action", standard.Save),
        ("undo_action", standard.Undo),
        ("redo_action", standard.Redo),
    ]:
        action = getattr(window, name)
        assert action.shortcut() == QKeySequence(key), name
        text = action.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
        assert text and f"({text})" in action.toolTip(), name


def test_save_as_has_a_shortcut_too(main_window):
    window = main_window(show=False)
    assert not window.save_as_action.shortcut().isEmpty()
    assert "Shift+S" in window.save_as_action.toolTip()


def test_menus_hold_the_file_edit_and_view_actions(main_window):
    window = main_window(show=False)
    menus = {a.text().replace("&", ""): a.menu() for a in window.menuBar().actions()}
    assert list(menus) == ["File", "Edit", "Object", "Key", "Channel", "View", "Playback", "Help"]
    file_texts = [a.text() for a in menus["File"].actions()]
    for text in ("&New", "&Open…", "Open &Recent", "&Save", "Save &As…"):
        assert text in file_texts
    assert window.undo_action in menus["Edit"].actions()
    assert window.redo_action in menus["Edit"].actions()
    assert window.reset_layout_action in menus["View"].actions()


def test_undo_action_names_the_edit_and_ctrl_z_undoes_it(main_window, qtbot):
    window = main_window()
    track = window.document.scene.objects["glider"].tracks["bank"]
    before = track.copy()
    _edit(window)
    assert window.undo_action.isEnabled()
    assert window.undo_action.text().startswith("&Undo ")
    window.activateWindow()
    qtbot.waitActive(window)
    qtbot.keyClick(window.windowHandle(), Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert window.document.scene.objects["glider"].tracks["bank"] == before
    assert window.redo_action.isEnabled()
    window.redo_action.trigger()
    assert window.document.scene.objects["glider"].tracks["bank"] != before


def test_undo_history_lists_each_edit(main_window):
    window = main_window()
    history = window.docks["history"].widget()
    assert history.model().rowCount() == 1  # "<original>"
    _edit(window)
    _edit(window)
    assert history.model().rowCount() == 3


# -- title and modified flag ---------------------------------------------------------------------


def test_title_shows_the_file_name_and_a_star_after_an_edit_until_undone(
    main_window, tmp_path, qtbot
):
    path = _copy_example(tmp_path, "flight.json")
    window = main_window(scene=path)
    assert window.windowTitle() == "flight.json[*] — Inbetweener"
    assert not window.isWindowModified()
    _edit(window)
    assert window.isWindowModified()
    window.undo_action.trigger()
    assert not window.isWindowModified()
    window.redo_action.trigger()
    assert window.isWindowModified()


# -- opening and errors --------------------------------------------------------------------------


def test_a_bad_file_shows_every_problem_and_leaves_the_document_as_it_was(
    main_window, dialogs, monkeypatch
):
    bad = BAD / "many_problems.json"
    window = main_window()
    document = window.document
    scene, before, title = document.scene, scene_to_dict(document.scene), window.windowTitle()
    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *_a, **_k: (str(bad), ""))
    window.open_action.trigger()

    assert len(dialogs.critical) == 1
    heading, text = dialogs.critical[0]
    assert heading == "Cannot open scene"
    with pytest.raises(ValueError) as raised:
        load_scene(bad)
    for path, reason in raised.value.problems:
        assert f"{path}: {reason}" in text.splitlines()
    assert document.scene is scene
    assert scene_to_dict(document.scene) == before
    assert window.windowTitle() == title
    assert bad.as_posix() not in window.recent_files


def test_every_bad_corpus_file_opens_to_an_error_dialog_and_changes_nothing(main_window, dialogs):
    window = main_window()
    document = window.document
    scene, before = document.scene, scene_to_dict(document.scene)
    names = sorted(p.name for p in BAD.glob("*.json") if p.name != "expected.json")
    for count, name in enumerate(names, start=1):
        assert not window.open_path(BAD / name, ask=False), name
        assert len(dialogs.critical) == count and dialogs.critical[-1][0] == "Cannot open scene"
        assert name in dialogs.critical[-1][1]
        assert document.scene is scene and scene_to_dict(document.scene) == before, name
        assert not document.modified and document.undo_stack.count() == 0


def test_a_file_that_is_not_json_says_where(main_window, dialogs):
    window = main_window()
    assert not window.open_path(BAD / "not_json.json")
    assert "not_json.json" in dialogs.critical[0][1]
    assert len(dialogs.critical[0][1].splitlines()) >= 3


def test_a_missing_file_says_so(main_window, dialogs, tmp_path):
    window = main_window()
    assert not window.open_path(tmp_path / "gone.json")
    assert "No such file" in dialogs.critical[0][1]


def test_open_asks_before_discarding_changes_and_cancel_keeps_them(main_window, dialogs, tmp_path):
    other = _copy_example(tmp_path)
    window = main_window()
    _edit(window)
    edited = scene_to_dict(window.document.scene)
    dialogs.answer = Answer.Cancel
    assert not window.open_path(other)
    assert len(dialogs.questions) == 1
    assert scene_to_dict(window.document.scene) == edited
    dialogs.answer = Answer.Discard
    assert window.open_path(other)
    assert window.document.file_path == other
    assert not window.document.modified


def test_new_asks_first_then_starts_an_empty_untitled_scene(main_window, dialogs):
    window = main_window()
    _edit(window)
    dialogs.answer = Answer.Cancel
    window.new_action.trigger()
    assert window.document.scene.objects
    dialogs.answer = Answer.Discard
    window.new_action.trigger()
    assert len(dialogs.questions) == 2
    assert not window.document.scene.objects
    assert window.windowTitle() == "Untitled[*] — Inbetweener"


def test_new_on_an_unmodified_document_does_not_ask(main_window, dialogs):
    window = main_window()
    window.new_action.trigger()
    assert dialogs.questions == []
    assert not window.document.scene.objects


def _drop(window: QWidget, paths: list[Path]) -> tuple[bool, bool]:
    """Drag files onto the window and drop them: (enter accepted, drop accepted)."""
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(p)) for p in paths])
    centre = window.rect().center()
    enter = QDragEnterEvent(
        QPointF(centre),
        Qt.DropAction.CopyAction,
        mime,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier(0),
    )
    QApplication.sendEvent(window, enter)
    if not enter.isAccepted():
        return False, False
    drop = QDropEvent(
        QPointF(centre),
        Qt.DropAction.CopyAction,
        mime,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier(0),
    )
    QApplication.sendEvent(window, drop)
    return True, drop.isAccepted()


def test_dropping_a_scene_file_on_the_window_opens_it(main_window, tmp_path):
    path = _copy_example(tmp_path, "dropped.json")
    window = main_window()
    assert _drop(window, [path]) == (True, True)
    assert window.document.file_path == path
    assert window.windowTitle().startswith("dropped.json")


def test_dropping_something_else_is_refused(main_window, tmp_path):
    other = tmp_path / "notes.txt"
    other.write_text("hello")
    window = main_window()
    assert _drop(window, [other]) == (False, False)
    assert window.document.file_path is None


def test_open_recent_lists_opened_files_newest_first_and_opens_them(main_window, tmp_path):
    first, second = _copy_example(tmp_path, "a.json"), _copy_example(tmp_path, "b.json")
    window = main_window()
    window.load(first)
    window.load(second)
    window.recent_menu.aboutToShow.emit()
    texts = [a.text() for a in window.recent_menu.actions() if a.text()]
    assert texts[:2] == ["&1 b.json", "&2 a.json"]
    next(a for a in window.recent_menu.actions() if a.text() == "&2 a.json").trigger()
    assert window.document.file_path == first
    assert window.recent_files[0] == str(first.resolve())


def test_recent_files_are_kept_for_the_next_session(main_window, tmp_path):
    path = _copy_example(tmp_path)
    main_window().load(path)
    assert main_window(scene=None).recent_files == [str(path.resolve())]


# -- saving --------------------------------------------------------------------------------------


def test_save_as_then_reopen_gives_the_identical_scene(main_window, tmp_path, monkeypatch):
    window = main_window()
    _edit(window)
    target = tmp_path / "saved"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *_a, **_k: (str(target), ""))
    window.save_action.trigger()  # untitled: Save asks for a file (".json" is added)
    saved = tmp_path / "saved.json"
    assert window.document.file_path == saved
    assert not window.isWindowModified()
    assert window.windowTitle() == "saved.json[*] — Inbetweener"

    reopened = main_window(scene=saved)
    assert scene_to_dict(reopened.document.scene) == scene_to_dict(window.document.scene)
    assert json.loads(saved.read_text())["format"] == "inbetweener-scene"


def test_save_writes_to_the_open_file(main_window, tmp_path, qtbot):
    path = _copy_example(tmp_path)
    window = main_window(scene=path)
    _edit(window)
    window.activateWindow()
    qtbot.waitActive(window)
    qtbot.keyClick(window.windowHandle(), Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    assert not window.document.modified
    assert scene_to_dict(load_scene(path)) == scene_to_dict(window.document.scene)


def test_a_failed_save_says_why_and_keeps_the_document_modified(main_window, dialogs, tmp_path):
    window = main_window()
    _edit(window)
    target = tmp_path / "no" / "such" / "folder" / "scene.json"
    assert not window.save_to(target)
    heading, text = dialogs.critical[0]
    assert heading == "Cannot save scene"
    assert str(target) in text and "No such file or directory" in text
    assert window.document.modified and window.isWindowModified()
    assert window.document.file_path is None


# -- closing -------------------------------------------------------------------------------------


def test_closing_a_modified_document_asks_and_cancel_keeps_the_window(main_window, dialogs):
    window = main_window()
    _edit(window)
    dialogs.answer = Answer.Cancel
    assert not window.close()
    assert window.isVisible()
    assert len(dialogs.questions) == 1 and "closing" in dialogs.questions[0]
    dialogs.answer = Answer.Discard
    assert window.close()


def test_closing_with_save_saves_first(main_window, dialogs, tmp_path):
    path = _copy_example(tmp_path)
    window = main_window(scene=path)
    _edit(window)
    dialogs.answer = Answer.Save
    assert window.close()
    assert scene_to_dict(load_scene(path)) == scene_to_dict(window.document.scene)


def test_closing_an_unmodified_document_does_not_ask(main_window, dialogs):
    window = main_window()
    assert window.close()
    assert dialogs.questions == []


# -- the leak check itself -----------------------------------------------------------------------


def test_the_leak_check_catches_a_parentless_widget(qtbot):
    before = top_level_widgets()
    stray = QWidget()
    stray.setObjectName("stray")
    with pytest.raises(pytest.fail.Exception, match=r"QWidget\('stray'\)"):
        assert_no_leaked_widgets(before)
    assert not shiboken6.isValid(stray), "the check deletes what leaked"


def test_the_leak_check_passes_a_window_that_is_closed_and_deleted(qtbot):
    from app.document import Document

    before = top_level_widgets()
    window = MainWindow(Document(), persist_layout=False)
    window.load_example()
    window.show()
    qtbot.waitExposed(window)
    window.close()
    window.deleteLater()
    del window
    assert_no_leaked_widgets(before)


# -- the theme -----------------------------------------------------------------------------------


def test_the_theme_gives_widgets_and_plots_the_same_dark_colours(main_window):
    import pyqtgraph as pg

    main_window(show=False)
    palette = QApplication.palette()
    assert palette.color(palette.ColorRole.Base).name() == theme.BACKGROUND
    assert palette.color(palette.ColorRole.Window).name() == theme.PANEL
    assert palette.color(palette.ColorRole.Text).name() == theme.TEXT
    assert palette.color(palette.ColorRole.Highlight).name() == theme.ACCENT
    assert pg.getConfigOption("background") == theme.BACKGROUND
    assert pg.getConfigOption("foreground") == theme.TEXT
    assert theme.channel_color("x") == theme.X_COLOR
    assert theme.channel_color("bank", 1) != theme.channel_color("bank", 0)


# -- start-up: inbetweener [SCENE], --screenshot (in a subprocess: no event loop here) ----------


def _inbetweener(args: list[str], tmp_path: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", XDG_CONFIG_HOME=str(tmp_path / "config"))
    return subprocess.run(
        [sys.executable, "-m", "app.cli", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=120,
        check=False,
    )


def test_screenshot_mode_writes_a_png_of_the_requested_size_and_exits_0(tmp_path):
    png = tmp_path / "window.png"
    result = _inbetweener(["--screenshot", str(png), "--size", "800x500"], tmp_path)
    assert result.returncode == 0, result.stderr
    image = QImage(str(png))
    assert (image.width(), image.height()) == (800, 500)
    counts: dict[str, int] = {}
    for y in range(0, 500, 5):
        for x in range(0, 800, 5):
            name = image.pixelColor(x, y).name()
            counts[name] = counts.get(name, 0) + 1
    assert len(counts) > 20, "the window drew more than flat panels"
    common = max(counts, key=counts.__getitem__)
    assert common in (theme.BACKGROUND, theme.PANEL), "the dark theme fills the window"
    assert not (tmp_path / "config").exists(), "screenshot mode leaves the settings alone"


def test_screenshot_of_a_scene_file_opens_that_scene(tmp_path):
    png = tmp_path / "ball.png"
    scene = ROOT / "resources" / "examples" / "bouncing_ball.json"
    result = _inbetweener(["--screenshot", str(png), str(scene)], tmp_path)
    assert result.returncode == 0, result.stderr
    image = QImage(str(png))
    assert (image.width(), image.height()) == (1280, 800)


def test_screenshot_of_a_bad_scene_prints_its_problems_and_exits_2(tmp_path):
    png = tmp_path / "bad.png"
    bad = BAD / "many_problems.json"
    result = _inbetweener(["--screenshot", str(png), str(bad)], tmp_path)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 7
    assert all(line.startswith(f"{bad}: ") for line in lines)
    assert not png.exists()


# -- the ease profile and the timeline share the frame axis -------------------------------------


def _frame_axes(window: MainWindow):
    ease, ruler = window.views["ease_view"], window.views["timeline"].ruler
    return ease, ruler, ease.distance_plot.getViewBox()


def _window_x_in_ease(window: MainWindow, frame: float) -> float:
    ease = window.views["ease_view"]
    at = ease.pixel_of(frame, 0.0, plot=1)  # through the plot's own transform
    return ease.plots.viewport().mapTo(window, QPointF(at)).x()


def _window_x_in_ruler(window: MainWindow, frame: float) -> float:
    ruler = window.views["timeline"].ruler
    return ruler.mapTo(window, QPointF(ruler.frame_to_x(frame), 0.0)).x()


def _aligned(window: MainWindow, frames=(1.0, 120.0, 240.0)) -> bool:
    return all(
        abs(_window_x_in_ease(window, f) - _window_x_in_ruler(window, f)) <= 2.0 for f in frames
    )


def _blue_columns(image: QImage, y: float, x0: float, x1: float) -> list[float]:
    """Window x along row y where the current-frame line (accent blue, maybe antialiased) is."""
    ratio = image.devicePixelRatio()
    found = []
    for px in range(round(x0 * ratio), round(x1 * ratio)):
        c = image.pixelColor(px, round(y * ratio))
        if c.blue() > 150 and c.blue() - c.red() > 90 and c.green() > 100:
            found.append(px / ratio)
    return found


def test_a_frame_sits_at_the_same_x_in_the_ease_profile_and_the_ruler(main_window, qtbot):
    window = main_window()
    ease, ruler, box = _frame_axes(window)
    qtbot.waitUntil(lambda: _aligned(window), timeout=2000)  # after the first layout pass
    assert ruler.visible_range() == pytest.approx(tuple(box.viewRange()[0]))
    for frame in (1.0, 60.0, 120.0, 200.0, 240.0):
        assert _window_x_in_ruler(window, frame) == pytest.approx(
            _window_x_in_ease(window, frame), abs=2.0
        )
    # What is drawn: the current-frame line in the speed plot and in the ruler, same column.
    window.document.set_current_frame(150.0)
    qtbot.wait(20)
    image = window.grab().toImage()
    speed_y = ease.plots.viewport().mapTo(window, ease.pixel_of(150.0, 0.0, plot=1)).y() - 10
    ruler_y = ruler.mapTo(window, QPoint(0, ruler.height() - 2)).y()
    left = ruler.mapTo(window, QPoint(0, 0)).x()
    columns = [_blue_columns(image, y, left, left + ruler.width()) for y in (speed_y, ruler_y)]
    assert all(columns), "the current-frame line is drawn in both"
    in_ease, in_ruler = (float(np.mean(c)) for c in columns)
    assert in_ruler == pytest.approx(in_ease, abs=2.0)
    assert in_ease == pytest.approx(_window_x_in_ease(window, 150.0), abs=1.5)


def test_wheel_zooming_the_ease_profile_scrolls_the_ruler_and_they_stay_aligned(main_window, qtbot):
    window = main_window()
    ease, ruler, box = _frame_axes(window)
    qtbot.waitUntil(lambda: _aligned(window), timeout=2000)
    before = ruler.visible_range()
    reported = []
    ruler.visibleRangeChanged.connect(lambda a, b: reported.append((a, b)))
    viewport = ease.plots.viewport()
    send_wheel(viewport, QPointF(ease.pixel_of(180.0, 0.0, plot=1)), 3)
    low, high = box.viewRange()[0]
    assert high - low < 0.7 * (before[1] - before[0])  # zoomed in
    assert ruler.visible_range() == pytest.approx((low, high))
    assert len(reported) == 1  # one zoom, one report: no echo back and forth
    assert _aligned(window, (low + 1.0, 180.0, high - 1.0))
    # Panning the ease profile with the mouse scrolls the ruler too.
    start = ease.pixel_of(170.0, 0.0, plot=1)
    end = start + QPoint(150, 0)
    qtbot.mousePress(viewport, Qt.MouseButton.LeftButton, pos=start)
    for i in range(1, 6):
        qtbot.wait(15)
        qtbot.mouseMove(viewport, start + (end - start) * (i / 5))
    qtbot.wait(15)
    qtbot.mouseRelease(viewport, Qt.MouseButton.LeftButton, pos=end)
    panned = box.viewRange()[0]
    assert panned[0] < low - 5.0
    assert ruler.visible_range() == pytest.approx(tuple(panned))
    assert _aligned(window, (panned[0] + 1.0, 170.0, panned[1] - 1.0))


def test_zooming_or_panning_the_ruler_scrolls_the_ease_profile(main_window, qtbot):
    window = main_window()
    _ease, ruler, box = _frame_axes(window)
    qtbot.waitUntil(lambda: _aligned(window), timeout=2000)
    width = box.viewRange()[0][1] - box.viewRange()[0][0]
    send_wheel(ruler, QPointF(ruler.frame_to_x(60.0), ruler.height() / 2), 2)
    low, high = box.viewRange()[0]
    assert high - low < 0.8 * width
    assert (low, high) == pytest.approx(ruler.visible_range())
    assert _aligned(window, (low + 1.0, 60.0, high - 1.0))
    y = ruler.height() // 2
    x = round(ruler.frame_to_x(60.0))
    qtbot.mousePress(ruler, Qt.MouseButton.MiddleButton, pos=QPoint(x, y))
    qtbot.mouseMove(ruler, QPoint(x - 200, y))
    qtbot.mouseRelease(ruler, Qt.MouseButton.MiddleButton, pos=QPoint(x - 200, y))
    assert box.viewRange()[0][0] > low + 5.0
    assert tuple(box.viewRange()[0]) == pytest.approx(ruler.visible_range())
    assert _aligned(window, (70.0, 100.0))
    # A new scene fits both to its range again.
    window.load_example()
    first, last = window.document.scene.frame_range
    low, high = ruler.visible_range()
    assert low < first < last < high and high - low < 1.1 * (last - first)


def test_an_ease_profile_moved_elsewhere_shares_the_range_not_the_pixels(main_window, qtbot):
    window = main_window()
    ease, ruler, box = _frame_axes(window)
    qtbot.waitUntil(lambda: _aligned(window), timeout=2000)
    window.tabifyDockWidget(window.docks["viewport"], window.docks["ease_view"])
    window.docks["ease_view"].raise_()
    qtbot.waitUntil(lambda: ruler.axis_span()[0] < 40.0)  # the ruler's own margins again
    assert ease.isVisible() and not _aligned(window)
    send_wheel(ease.plots.viewport(), QPointF(ease.pixel_of(100.0, 0.0, plot=1)), 2)
    assert ruler.visible_range() == pytest.approx(tuple(box.viewRange()[0]))
    window.reset_layout_action.trigger()
    qtbot.waitUntil(lambda: _aligned(window), timeout=2000)


def test_the_graph_editor_shares_the_frame_axis_with_the_ruler_and_the_ease_profile(
    main_window, qtbot
):
    window = main_window()
    _ease, ruler, box = _frame_axes(window)
    graph = window.views["graph_editor"]
    graph_box = graph.view_box
    send_wheel(ruler, QPointF(ruler.frame_to_x(60.0), ruler.height() / 2), 2)
    shown = ruler.visible_range()
    assert tuple(graph_box.viewRange()[0]) == pytest.approx(shown)
    assert tuple(box.viewRange()[0]) == pytest.approx(shown)
    assert window.frame_axis.range == pytest.approx(shown)
    # Home in the graph editor frames its keys: the ruler and the ease profile follow.
    graph.frame_all()
    framed = tuple(graph_box.viewRange()[0])
    assert ruler.visible_range() == pytest.approx(framed)
    assert tuple(box.viewRange()[0]) == pytest.approx(framed)


def test_a_new_selection_moves_the_shared_frames_once_to_where_the_last_view_framed(
    main_window, qtbot
):
    """The graph editor frames its keys and then the ease profile its timing, in turn, on a
    new active object: the frames shown are the ease profile's fit (the last), reached without
    the views over frames passing through the graph editor's (``FrameAxis.hold``); a new
    selection with the same active object leaves the graph editor's framing."""
    window = main_window()
    doc = window.document
    _ease, ruler, box = _frame_axes(window)
    graph = window.views["graph_editor"]
    moves: list[tuple[float, float]] = []
    box.sigXRangeChanged.connect(lambda _box, r: moves.append(tuple(r)))
    doc.set_selected_objects(["cart"])
    motion = doc.path_motion("cart")
    assert motion is not None
    first, last = doc.scene.frame_range
    first, last = min(first, motion.frame_range[0]), max(last, motion.frame_range[1])
    pad = 0.03 * (last - first)
    fitted = (first - pad, last + pad)
    for shown in (ruler.visible_range(), box.viewRange()[0], graph.view_box.viewRange()[0]):
        assert tuple(shown) == pytest.approx(fitted)
    assert len(moves) <= 1, moves  # straight to the fit, never through the graph editor's
    doc.set_selected_objects(["cart", "glider"], "cart")  # the same active object
    x_range = graph.view_box.viewRange()[0]
    bounds = graph._bounds(None)
    assert bounds is not None
    span = bounds[1][0] - bounds[0][0]
    x_pad = max(span * 0.05, 1.0)
    assert tuple(x_range) == pytest.approx((bounds[0][0] - x_pad, bounds[1][0] + x_pad))
    assert ruler.visible_range() == pytest.approx(tuple(x_range))


@pytest.mark.parametrize("opened", ["new", "example"])
def test_a_new_scene_moves_the_shared_frames_once_to_where_the_last_view_framed(
    main_window, qtbot, opened
):
    """File → New (and the example opened anew) makes the graph editor frame its keys and the
    ease profile fit its timing, in turn: the frames shown are the ease profile's fit (the
    last), reached in one move of the views over frames (``FrameAxis.hold``)."""
    window = main_window()
    doc = window.document
    _ease, ruler, box = _frame_axes(window)
    graph = window.views["graph_editor"]
    doc.set_selected_objects(["cart"])
    moves: list[tuple[float, float]] = []
    box.sigXRangeChanged.connect(lambda _box, r: moves.append(tuple(r)))
    window.new_document() if opened == "new" else window.load_example()
    first, last = doc.scene.frame_range
    motion = doc.path_motion(doc.selected_object)
    if motion is not None:
        first, last = min(first, motion.frame_range[0]), max(last, motion.frame_range[1])
    pad = 0.03 * (last - first)
    fitted = (first - pad, last + pad)
    for shown in (ruler.visible_range(), box.viewRange()[0], graph.view_box.viewRange()[0]):
        assert tuple(shown) == pytest.approx(fitted)
    assert len(moves) <= 1, moves
