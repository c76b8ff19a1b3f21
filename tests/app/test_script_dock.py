"""The Script dock as a user works with it: open a script (nothing runs), click Run (one undo
step), read the output; a failing script shows its traceback and changes nothing."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QProgressDialog, QPushButton

from app.document import Document
from app.views.script_dock import QUIET_SECONDS, ScriptDock
from core.scene import Scene, SceneObject
from core.scene_io import scene_to_dict
from core.track import Track

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"

ADD_BALL = """\
from core.scene import SceneObject
from core.track import Track

print("objects before:", len(scene.objects))
ball = SceneObject("ball", model="sphere", colour="#e05a47")
ball.tracks["y"] = Track.from_keys([1, 12, 24], [0.0, 4.0, 0.0])
scene.add_object(ball)
scene.fps = 30
print("added", ball.name)
"""


def _script(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), "utf-8")
    return path


def _scene() -> Scene:
    box = SceneObject("box", model="box", tracks={"x": Track.from_keys([1, 10], [0.0, 5.0])})
    return Scene(fps=24, frame_range=(1, 24), objects=[box])


@pytest.fixture
def dock(qtbot):
    document = Document(_scene())
    widget = ScriptDock(document)
    qtbot.addWidget(widget)
    widget.resize(420, 520)
    widget.show()
    qtbot.waitExposed(widget)
    return widget, document


def _click(qtbot, button) -> None:
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)


def test_opening_a_script_shows_it_and_runs_nothing(dock, tmp_path):
    widget, document = dock
    before = scene_to_dict(document.scene)
    assert not widget.run_button.isEnabled()
    assert widget.open_script(_script(tmp_path, "add_ball.py", ADD_BALL))
    assert widget.source.toPlainText() == ADD_BALL
    assert widget.run_button.isEnabled() and widget.path_label.text() == "add_ball.py"
    assert scene_to_dict(document.scene) == before
    assert document.undo_stack.count() == 0


def test_run_is_one_undo_step_with_the_scene_before_and_after(dock, qtbot, tmp_path):
    widget, document = dock
    before = scene_to_dict(document.scene)
    widget.open_script(_script(tmp_path, "add_ball.py", ADD_BALL))
    _click(qtbot, widget.run_button)
    assert list(document.scene.objects) == ["box", "ball"]
    assert document.scene.fps == 30.0
    assert document.scene.objects["ball"].model == "sphere"
    assert document.undo_stack.count() == 1
    assert document.undo_stack.text(0) == "Run script add_ball.py"
    assert widget.output.toPlainText() == "objects before: 1\nadded ball\n"
    assert "one undo step" in widget.status.text()
    after = scene_to_dict(document.scene)
    document.undo()
    assert scene_to_dict(document.scene) == before
    document.redo()
    assert scene_to_dict(document.scene) == after
    assert document.scene.objects["ball"].tracks["y"].evaluate(12.0) == 4.0


def test_a_script_may_edit_what_is_there_and_undo_puts_it_back(dock, qtbot, tmp_path):
    widget, document = dock
    before = scene_to_dict(document.scene)
    edit = """\
        box = scene.objects["box"]
        box.tracks["x"].move_keys([1], 0.0, 2.5)
        box.set_look(colour="#00ff00", size=2.0)
        scene.frame_range = (1, 48)
    """
    widget.open_script(_script(tmp_path, "edit.py", edit))
    _click(qtbot, widget.run_button)
    box = document.scene.objects["box"]
    assert box.tracks["x"].values.tolist() == [0.0, 7.5]
    assert (box.colour, box.size, document.scene.frame_range) == ("#00ff00", 2.0, (1.0, 48.0))
    document.undo()
    assert scene_to_dict(document.scene) == before


def test_a_failing_script_shows_its_traceback_and_changes_nothing(dock, qtbot, tmp_path):
    widget, document = dock
    before = scene_to_dict(document.scene)
    failing = """\
        print("about to fail")
        scene.remove_object("box")
        value = 1 / 0
    """
    path = _script(tmp_path, "broken.py", failing)
    widget.open_script(path)
    _click(qtbot, widget.run_button)
    shown = widget.output.toPlainText()
    assert shown.startswith("about to fail\nTraceback (most recent call last):\n")
    assert f'File "{path}", line 3, in <module>' in shown
    assert shown.rstrip().endswith("ZeroDivisionError: division by zero")
    assert "app/scripting.py" not in shown and "app/document.py" not in shown  # its own frames
    assert "failed: the scene is unchanged" in widget.status.text()
    assert scene_to_dict(document.scene) == before
    assert document.undo_stack.count() == 0


@pytest.mark.parametrize(
    ("text", "shown"),
    [
        ("scene = 5\n", "'scene' is a int, not a Scene"),
        ("import sys\nsys.exit(3)\n", "the script exited with 3"),
        (
            "scene.objects['box'].tracks['visible'] = scene.objects['box'].tracks['x']\n",
            "objects[0].tracks.visible.values[1]: expected 0 (hidden) or 1 (shown), got 5.0",
        ),
    ],
)
def test_a_script_that_leaves_no_valid_scene_changes_nothing(dock, qtbot, tmp_path, text, shown):
    widget, document = dock
    before = scene_to_dict(document.scene)
    widget.open_script(_script(tmp_path, "bad.py", text))
    _click(qtbot, widget.run_button)
    assert shown in widget.output.toPlainText()
    assert scene_to_dict(document.scene) == before
    assert document.undo_stack.count() == 0


def test_a_script_that_changes_nothing_pushes_no_step(dock, qtbot, tmp_path):
    widget, document = dock
    widget.open_script(_script(tmp_path, "look.py", "print(sorted(scene.objects))\n"))
    _click(qtbot, widget.run_button)
    assert widget.output.toPlainText() == "['box']\n"
    assert document.undo_stack.count() == 0
    assert "did not change" in widget.status.text()


def test_each_run_reads_the_file_again(dock, qtbot, tmp_path):
    widget, document = dock
    path = _script(tmp_path, "fps.py", "scene.fps = 12\n")
    widget.open_script(path)
    path.write_text("scene.fps = 50\n", "utf-8")
    _click(qtbot, widget.run_button)
    assert document.scene.fps == 50.0
    assert widget.source.toPlainText() == "scene.fps = 50\n"


def test_an_unreadable_script_is_refused_and_the_last_one_kept(dock, tmp_path):
    widget, _ = dock
    widget.open_script(_script(tmp_path, "ok.py", "pass\n"))
    assert not widget.open_script(tmp_path / "missing.py")
    assert widget.script_path == tmp_path / "ok.py"
    assert "Cannot open missing.py" in widget.status.text()


def test_an_example_script_runs_from_the_dock(dock, qtbot):
    widget, document = dock
    widget.open_script(EXAMPLES / "scripts" / "hierarchy.py")
    _click(qtbot, widget.run_button)
    assert document.undo_stack.count() == 1, widget.output.toPlainText()
    document.scene.validate()


def test_the_dock_after_a_run_looks_right(dock, qtbot, tmp_path):
    widget, _ = dock
    widget.open_script(_script(tmp_path, "add_ball.py", ADD_BALL))
    _click(qtbot, widget.run_button)
    image = widget.grab()
    assert image.save(str(tmp_path / "script_dock.png"))
    assert image.width() == widget.width() and image.height() == widget.height()


def test_the_main_window_has_the_script_dock(main_window):
    window = main_window()
    assert isinstance(window.views["script"], ScriptDock)
    assert window.docks["script"].objectName() == "script_dock"


RUNAWAY = """\
scene.objects["box"].scale = 3.0
print("looping")
while True:
    pass
"""


def test_a_runaway_script_shows_the_running_box_and_stop_ends_it_changing_nothing(
    dock, qtbot, tmp_path
):
    """A script still running after QUIET_SECONDS shows a window-modal Running box; the editor
    keeps painting (a timer of this thread ticks meanwhile); clicking Stop ends the script at
    its next step, and the scene is as before, no undo step, the dock ready to run again."""
    widget, document = dock
    before = scene_to_dict(document.scene)
    widget.open_script(_script(tmp_path, "runaway.py", RUNAWAY))
    ticks: list[int] = []
    timer = QTimer()
    timer.timeout.connect(lambda: ticks.append(1))
    timer.start(20)
    clicked: list[bool] = []

    def press_stop() -> None:
        box = widget.running_box
        if box is None:
            QTimer.singleShot(50, press_stop)
            return
        assert box.isVisible() and box.windowModality() == Qt.WindowModality.WindowModal
        stop = box.findChild(QPushButton)
        qtbot.mouseClick(stop, Qt.MouseButton.LeftButton)
        clicked.append(True)

    QTimer.singleShot(int(1000 * QUIET_SECONDS) + 300, press_stop)
    assert widget.run() is False
    timer.stop()
    assert clicked and len(ticks) >= 5  # the GUI thread ran its events while the script ran
    assert widget.worker is None and widget.running_box is None
    assert "stopped" in widget.status.text() and "looping" in widget.output.toPlainText()
    assert scene_to_dict(document.scene) == before and document.undo_stack.count() == 0
    widget.open_script(_script(tmp_path, "add_ball.py", ADD_BALL))
    assert widget.run() is True  # ready again


def test_a_quick_script_shows_no_running_box(dock, tmp_path):
    widget, _ = dock
    widget.open_script(_script(tmp_path, "add_ball.py", ADD_BALL))
    assert widget.run() is True
    assert widget.findChildren(QProgressDialog) == []


def test_closing_the_editor_while_a_script_runs_stops_it_then_closes(main_window, qtbot, tmp_path):
    """The window's close while the Running box shows: the script is stopped (the scene as it
    was) and the window closes once it has ended, not while its thread and wait go on."""
    from core.scene_io import save_scene

    scene_path = tmp_path / "box.json"
    save_scene(_scene(), scene_path)
    window = main_window(scene=scene_path)
    widget = window.views["script"]
    before = scene_to_dict(window.document.scene)
    widget.open_script(_script(tmp_path, "runaway.py", RUNAWAY))
    asked: list[bool] = []

    def close_window() -> None:
        if widget.running_box is None:
            QTimer.singleShot(50, close_window)
            return
        asked.append(window.close())
        QTimer.singleShot(2000, widget.stop)  # (without the wait the script would run on)

    QTimer.singleShot(int(1000 * QUIET_SECONDS) + 300, close_window)
    assert widget.run() is False
    assert asked == [False]  # refused while the script ran: the window stayed
    assert "stopped" in widget.status.text()
    qtbot.waitUntil(lambda: not window.isVisible(), timeout=3000)
    assert widget.worker is None
    assert scene_to_dict(window.document.scene) == before
    assert window.document.undo_stack.count() == 0


@pytest.mark.parametrize("code", ["sys.exit()", "sys.exit(0)"])
def test_document_run_script_takes_a_clean_exit_as_the_end(tmp_path, code):
    document = Document(_scene())
    path = _script(tmp_path, "leave.py", f"import sys\nscene.fps = 30\n{code}\n")
    assert document.run_script(path) is True and document.scene.fps == 30


def test_document_run_script_reports_a_non_zero_exit_and_changes_nothing(tmp_path):
    from app.scripting import ScriptError

    document = Document(_scene())
    before = scene_to_dict(document.scene)
    path = _script(tmp_path, "give_up.py", "import sys\nscene.fps = 30\nsys.exit(3)\n")
    with pytest.raises(ScriptError) as raised:
        document.run_script(path)
    assert raised.value.lines == ["the script exited with 3\n"]
    assert scene_to_dict(document.scene) == before and document.undo_stack.count() == 0
