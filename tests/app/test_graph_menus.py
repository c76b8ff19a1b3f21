"""Every graph operation is findable: the window's Key, Channel and View menus carry the graph
editor's commands (the same actions), and a right click on the plot opens what applies there."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QAction, QMouseEvent
from PySide6.QtWidgets import QApplication, QMenu

from app.document import Document
from app.views.graph_editor import GraphEditor
from app.views.graph_editor.sliders import SLIDER_TOOLS
from core.scene import Scene, SceneObject
from core.track import Track

KEY = ("glider", "bank")
RIGHT = Qt.MouseButton.RightButton
POPUP = pytest.mark.qt_log_ignore("This plugin does not support")  # a real popup, offscreen


def _titles(menu: QMenu) -> dict[str, QAction]:
    return {action.text(): action for action in menu.actions() if action.text()}


def _submenu(menu: QMenu, title: str) -> QMenu:
    sub = _titles(menu)[title].menu()
    assert isinstance(sub, QMenu), title
    return sub


def test_the_key_menu_has_insert_delete_interpolation_easing_tangent_and_every_tool(main_window):
    window = main_window(show=False)
    editor = window.views["graph_editor"]
    titles = _titles(window.key_menu)
    wanted = ("Insert key", "&Delete Keys", "Copy keys", "Paste keys", "Interpolation",
              "Easing", "Tangent mode", "Blend", "Flatten handles", "Equalize handle lengths",
              "Snapping", "Box select includes handles")  # fmt: skip
    for title in wanted:
        assert title in titles, title
    blend = _submenu(window.key_menu, "Blend")
    assert [action.data() for action in blend.actions()] == [tool.name for tool in SLIDER_TOOLS]
    assert _submenu(window.key_menu, "Interpolation") is editor.interpolation_menu
    channel = _titles(window.channel_menu)
    for title in ("Extrapolation", "Auto-handle smoothing", "Buffer curve snapshot",
                  "Swap buffer curves"):  # fmt: skip
        assert title in channel, title
    view = _titles(window.view_menu)
    assert view["Normalize"] is window.findChild(QAction, "normalize")
    assert "Stacked" in view and "Auto-normalize" in view


def test_the_window_menus_apply_to_the_selected_keys(main_window):
    window = main_window()
    document = window.document
    editor = window.views["graph_editor"]
    document.set_selected_objects(["glider"])
    document.set_selected_keys({KEY: {1, 2}})
    window.key_menu.aboutToShow.emit()
    editor.menu_action(_submenu(window.key_menu, "Interpolation"), "back-in").trigger()
    assert document.track(*KEY).interpolations[1:3] == ("back-in", "back-in")
    editor.menu_action(_submenu(window.key_menu, "Easing"), "out").trigger()
    assert document.track(*KEY).interpolations[1:3] == ("back-out", "back-out")
    assert document.undo_stack.text(document.undo_stack.index() - 1) == "Set easing to Ease Out"
    editor.menu_action(_submenu(window.key_menu, "Tangent mode"), "flat").trigger()
    assert document.undo_stack.text(document.undo_stack.index() - 1) == "Set tangent to Flat"
    editor.menu_action(_submenu(window.channel_menu, "Extrapolation"), "linear").trigger()
    assert document.track(*KEY).extrapolation == ("linear", "linear")
    before = document.track(*KEY).values.copy()
    editor.menu_action(_submenu(window.key_menu, "Blend"), "blend_to_default").trigger()
    assert editor.slider.active
    editor.slider.commit()  # the slider's start factor (0 %): nothing changed
    assert (document.track(*KEY).values == before).all()
    window.findChild(QAction, "normalize").trigger()
    assert editor.value_mode == "normalize"


@POPUP
def test_ctrl_e_opens_the_easing_menu_on_the_plot(qtbot):
    editor = _editor(qtbot)
    editor.document.set_selected_keys({("ball", "x"): {0}})
    editor.document.set_interpolation({("ball", "x"): {0}}, "quad-in")
    editor.plot.setFocus()
    qtbot.keyClick(editor.plot, Qt.Key.Key_E, Qt.KeyboardModifier.ControlModifier)
    assert editor.easing_menu.isVisible()
    editor.menu_action(editor.easing_menu, "in-out").trigger()
    editor.easing_menu.close()
    assert editor.document.track("ball", "x").interpolations[0] == "quad-in-out"


def _editor(qtbot) -> GraphEditor:
    x = Track.from_keys([1.0, 11.0, 21.0], [0.0, 5.0, 2.0])
    document = Document(
        Scene(frame_range=(1.0, 30.0), objects=[SceneObject("ball", tracks={"x": x})])
    )
    document.set_selected_object("ball")
    editor = GraphEditor(document)
    qtbot.addWidget(editor)
    editor.resize(900, 480)
    editor.show()
    qtbot.waitExposed(editor)
    editor.frame_all()
    QApplication.processEvents()
    return editor


def _right_click(editor: GraphEditor, pixel: QPoint) -> None:
    viewport = editor.plot.viewport()
    for kind, buttons in ((QEvent.Type.MouseButtonPress, RIGHT),
                          (QEvent.Type.MouseButtonRelease, Qt.MouseButton.NoButton)):  # fmt: skip
        event = QMouseEvent(
            kind, QPointF(pixel), QPointF(viewport.mapToGlobal(pixel)), RIGHT, buttons,
            Qt.KeyboardModifier.NoModifier,
        )  # fmt: skip
        QApplication.sendEvent(viewport, event)


@POPUP
def test_a_right_click_on_a_key_selects_it_and_opens_the_plot_menu(qtbot):
    editor = _editor(qtbot)
    document = editor.document
    _right_click(editor, editor.view_to_widget(11.0, 5.0))
    menu = editor.plot_context_menu
    qtbot.waitUntil(menu.isVisible)
    assert document.selected_keys == {("ball", "x"): frozenset({1})}
    titles = _titles(menu)
    for title in ("Insert key", "Delete keys", "Interpolation", "Easing", "Tangent mode",
                  "Blend", "Extrapolation", "Frame all", "Normalize"):  # fmt: skip
        assert title in titles, title
    editor.grab().save("/tmp/ge/context_menu_plot.png")
    menu.grab().save("/tmp/ge/context_menu.png")
    editor.menu_action(_submenu(menu, "Interpolation"), "constant").trigger()
    menu.close()
    assert document.track("ball", "x").interpolations[1] == "constant"
    titles["Delete keys"].trigger()
    assert list(document.track("ball", "x").frames) == [1.0, 21.0]


@POPUP
def test_a_right_click_on_empty_space_keeps_the_selection(qtbot):
    editor = _editor(qtbot)
    editor.document.set_selected_keys({("ball", "x"): {0}})
    _right_click(editor, editor.view_to_widget(15.0, 1.0))
    qtbot.waitUntil(editor.plot_context_menu.isVisible)
    editor.plot_context_menu.close()
    assert editor.document.selected_keys == {("ball", "x"): frozenset({0})}


@pytest.mark.parametrize("name", ["normalize", "stacked", "auto_normalize", "flatten_handles"])
def test_the_editor_names_its_commands_for_the_window(qtbot, name):
    editor = _editor(qtbot)
    assert isinstance(editor.actions_by_name[name], QAction)


def test_set_easing_changes_the_direction_of_easing_segments_only_keeping_their_family(qapp):
    track = Track.from_keys([1.0, 5.0, 9.0, 13.0, 17.0], [0.0, 2.0, 1.0, 3.0, 0.0])
    document = Document(Scene(objects=[SceneObject("b", tracks={"x": track})]))
    key = ("b", "x")
    for row, name in ((0, "sine-in"), (1, "back-out"), (2, "linear"), (3, "elastic-in-out")):
        document.set_interpolation({key: [row]}, name)
    before = document.track(*key).interpolations
    document.set_easing({key: [0, 1, 2, 3, 4]}, "out")
    assert document.track(*key).interpolations == (
        "sine-out", "back-out", "linear", "elastic-out", "bezier",
    )  # fmt: skip
    assert document.undo_stack.text(document.undo_stack.index() - 1) == "Set easing to Ease Out"
    document.undo_stack.undo()
    assert document.track(*key).interpolations == before
    with pytest.raises(ValueError, match="direction"):
        document.set_easing({key: [0]}, "sideways")
