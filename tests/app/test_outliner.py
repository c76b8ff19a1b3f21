"""The outliner as a user works with it: the scene's tree, clicking selects, edits show up."""

from __future__ import annotations

import numpy as np
import pytest
import shiboken6
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication

from app import theme
from app.document import Document
from app.main_window import EXAMPLE_SCENE
from app.views.graph_editor.channel_list import track_colours
from app.views.outliner import ROLE, Outliner
from core.scene import Scene, SceneObject
from core.scene_io import load_scene
from core.timing import EaseTiming
from core.track import Track


@pytest.fixture
def outliner(qtbot):
    document = Document(load_scene(EXAMPLE_SCENE))
    view = Outliner(document)
    qtbot.addWidget(view)
    view.resize(360, 700)
    view.show()
    qtbot.waitExposed(view)
    return view, document


def _rows(item):
    return [(item.child(i).text(0), item.child(i).text(1)) for i in range(item.childCount())]


def _click(qtbot, view, item):
    tree = view.tree
    tree.scrollToItem(item)
    rect = tree.visualItemRect(item)
    assert rect.isValid()
    qtbot.mouseClick(tree.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())


def test_every_object_is_listed_children_under_their_parent_camera_last(outliner):
    view, document = outliner
    tree = view.tree
    top = [tree.topLevelItem(i).text(0) for i in range(tree.topLevelItemCount())]
    roots = [o.name for o in document.scene.objects.values() if o.parent is None]
    assert top == [*roots, document.scene.camera.name]
    propeller = view.object_item("propeller")
    assert propeller.parent() is view.object_item("glider")
    assert view.object_item("camera").text(1).startswith("camera · fov ")


def test_an_object_shows_its_path_timing_orientation_and_tracks_with_key_counts(outliner):
    view, document = outliner
    glider = document.scene.objects["glider"]
    rows = dict(_rows(view.object_item("glider")))
    assert rows["path"].startswith("catmull-rom, 9 points · ")
    assert f"{float(glider.position.length):.4g}" in rows["path"]
    assert rows["timing"] == "sine cruise 1:240"
    assert rows["orientation"] == "rotation-minimizing"
    assert rows["bank"] == f"{len(glider.tracks['bank'])} keys · 1–240"
    assert rows["wing_flap"] == "3 keys · 1–13"
    assert "propeller" in rows  # the child object comes after the object's own rows
    assert list(rows)[-1] == "propeller"


def test_tracks_are_coloured_by_channel(outliner):
    view, _ = outliner
    z = view.track_item("propeller", "z")
    assert z.foreground(0).color().name() == theme.Z_COLOR


def test_an_expression_channel_is_listed_with_its_text_in_the_graph_editors_colour(outliner):
    """After the tracks, each expression channel: its text, coloured as the graph editor's
    channel list colours it; it follows a new text and goes with the expression."""
    view, document = outliner
    document.apply_edit("Clear x", "beacon", lambda o: o.remove_track("x"))
    assert document.set_expression("beacon", "x", "bird.y * 2")
    beacon = view.object_item("beacon")
    rows = _rows(beacon)
    assert rows[-1] == ("x", "= bird.y * 2")
    last = beacon.child(beacon.childCount() - 1)
    channels = [("beacon", c) for c in document.scene.objects["beacon"].channels]
    assert last.foreground(0).color().name() == track_colours(channels)["beacon", "x"]
    assert document.set_expression("beacon", "x", "bird.y * 3 + 1")
    assert _rows(view.object_item("beacon"))[-1] == ("x", "= bird.y * 3 + 1")
    document.undo()
    assert _rows(view.object_item("beacon"))[-1] == ("x", "= bird.y * 2")
    document.undo()
    assert "= " not in "".join(text for _, text in _rows(view.object_item("beacon")))


def test_clicking_an_object_selects_it(outliner, qtbot):
    view, document = outliner
    with qtbot.waitSignal(document.selectionChanged):
        _click(qtbot, view, view.object_item("balloon"))
    assert document.selected_object == "balloon"


def test_clicking_a_track_or_a_path_selects_its_object(outliner, qtbot):
    view, document = outliner
    _click(qtbot, view, view.track_item("propeller", "bank"))
    assert document.selected_object == "propeller"
    path_row = view.object_item("drone").child(0)
    assert path_row.data(0, ROLE) == ("path", "drone", None)
    _click(qtbot, view, path_row)
    assert document.selected_object == "drone"


def test_a_selection_made_elsewhere_highlights_the_object(outliner):
    view, document = outliner
    document.set_selected_object("cart")
    assert view.tree.selectedItems() == [view.object_item("cart")]
    document.set_selected_object(None)
    assert view.tree.selectedItems() == []


def test_a_new_key_updates_the_track_row_and_undo_puts_it_back(outliner):
    view, document = outliner
    row = view.track_item("glider", "wing_flap")
    document.insert_key("glider", "wing_flap", 20.0, 0.5, cycle_aware=False)
    assert row.text(1) == "4 keys · 1–20"
    document.undo()
    assert row.text(1) == "3 keys · 1–13"


def test_moving_a_path_point_updates_the_path_length(outliner):
    view, document = outliner
    glider = view.object_item("glider")
    before = dict(_rows(glider))["path"]
    rows = [glider.child(i) for i in range(glider.childCount())]
    document.move_path_point("glider", 0, [-40.0, 6.0, 30.0])
    after = dict(_rows(glider))["path"]
    assert after != before
    length = float(document.scene.objects["glider"].position.length)
    assert after.endswith(f"{length:.4g}")
    # The same rows with a new text (a drag step repaints one cell, not a rebuilt tree).
    assert [glider.child(i) for i in range(glider.childCount())] == rows
    assert view.track_item("glider", "bank") is rows[3]


def test_a_path_or_timing_edit_sets_those_rows_texts_alone_as_a_fresh_tree_shows_them(
    outliner, monkeypatch
):
    """A path drag's step and a retiming touch only the object's path and timing rows (no
    row of its tracks is looked at again); what they show is what a new outliner shows."""
    view, document = outliner
    filled: list[str] = []
    fill = Outliner._fill_object
    monkeypatch.setattr(
        Outliner,
        "_fill_object",
        lambda self, item, obj: (filled.append(obj.name), fill(self, item, obj)),
    )
    points = np.array(document.scene.objects["glider"].position.path.points)
    document.move_path_point("glider", 2, points[2] + 3.0)
    document.set_timing("glider", EaseTiming("sine", 5.0, 200.0))
    assert filled == []
    fresh = Outliner(document)
    for name in ("glider", "propeller"):
        assert _rows(view.object_item(name)) == _rows(fresh.object_item(name))
    assert dict(_rows(view.object_item("glider")))["timing"] == "sine 5:200"
    document.undo()
    document.undo()
    fresh.deleteLater()
    fresh = Outliner(document)
    assert _rows(view.object_item("glider")) == _rows(fresh.object_item("glider"))
    fresh.deleteLater()


def test_an_edit_that_changes_the_rows_rebuilds_them_in_order(outliner):
    view, document = outliner
    glider = view.object_item("glider")
    document.insert_key("glider", "x", 10.0, 1.0)  # a new channel: a new row at the end
    labels = [glider.child(i).text(0) for i in range(glider.childCount())]
    assert labels == ["path", "timing", "orientation", "bank", "wing_flap", "x", "propeller"]
    assert view.track_item("glider", "x").text(1) == "1 key · 10"
    document.undo()
    labels = [glider.child(i).text(0) for i in range(glider.childCount())]
    assert labels == ["path", "timing", "orientation", "bank", "wing_flap", "propeller"]


def test_opening_another_scene_rebuilds_the_tree(outliner):
    view, document = outliner
    ball = SceneObject("ball", tracks={"y": Track.from_keys([1, 12], [0.0, 3.0])})
    document.new_scene(Scene(objects=[ball]))
    assert view.tree.topLevelItemCount() == 1
    assert _rows(view.object_item("ball")) == [("orientation", "fixed"), ("y", "2 keys · 1–12")]
    assert view.object_item("glider") is None


CTRL = Qt.KeyboardModifier.ControlModifier
SHIFT = Qt.KeyboardModifier.ShiftModifier


def _click_with(qtbot, view, item, modifier):
    tree = view.tree
    tree.scrollToItem(item)
    rect = tree.visualItemRect(item)
    assert rect.isValid()
    qtbot.mouseClick(tree.viewport(), Qt.MouseButton.LeftButton, modifier, rect.center())


def test_ctrl_click_adds_an_object_and_makes_it_active(outliner, qtbot):
    view, document = outliner
    _click(qtbot, view, view.object_item("balloon"))
    changes = []
    document.selectionChanged.connect(lambda: changes.append(document.selected_objects))
    _click_with(qtbot, view, view.object_item("glider"), CTRL)
    assert document.selected_objects == ("glider", "balloon")  # in the tree's order
    assert document.selected_object == "glider"  # the one clicked last
    assert changes == [("glider", "balloon")]  # one signal for the click


def test_ctrl_click_on_a_selected_object_removes_it(outliner, qtbot):
    view, document = outliner
    _click(qtbot, view, view.object_item("glider"))
    _click_with(qtbot, view, view.object_item("cart"), CTRL)
    _click_with(qtbot, view, view.object_item("drone"), CTRL)
    assert document.selected_objects == ("glider", "drone", "cart")
    assert document.selected_object == "drone"
    _click_with(qtbot, view, view.object_item("drone"), CTRL)
    assert document.selected_objects == ("glider", "cart")
    assert document.selected_object == "cart"  # the active one went: the last one takes over
    _click_with(qtbot, view, view.object_item("glider"), CTRL)
    assert document.selected_objects == ("cart",) and document.selected_object == "cart"


def test_ctrl_click_on_a_track_row_adds_its_object(outliner, qtbot):
    view, document = outliner
    _click(qtbot, view, view.object_item("balloon"))
    _click_with(qtbot, view, view.track_item("propeller", "z"), CTRL)
    assert set(document.selected_objects) == {"balloon", "propeller"}
    assert document.selected_object == "propeller"


def test_shift_click_selects_every_object_in_the_range(outliner, qtbot):
    view, document = outliner
    _click(qtbot, view, view.object_item("glider"))
    _click_with(qtbot, view, view.object_item("balloon"), SHIFT)
    # the range runs through the glider's rows and its child, the propeller
    assert document.selected_objects == ("glider", "propeller", "balloon")
    assert document.selected_object == "balloon"


def test_a_multi_selection_made_elsewhere_highlights_every_object(outliner):
    view, document = outliner
    document.set_selected_objects(["cart", "glider"], active="cart")
    selected = {item.data(0, ROLE)[1] for item in view.tree.selectedItems()}
    assert selected == {"cart", "glider"}
    assert view.tree.currentItem() is view.object_item("cart")
    document.set_selected_object("glider")
    assert view.tree.selectedItems() == [view.object_item("glider")]
    assert document.selected_objects == ("glider",)  # syncing the tree wrote nothing back


# --- organising: rename, drag to re-parent, the right-click menu ------------------------------


def _rename_by_keys(qtbot, view, text: str, start=None) -> None:
    """Type a name into the open editor of the current row and press Enter."""
    if start is not None:
        start()
    from PySide6.QtWidgets import QLineEdit

    editors = view.tree.viewport().findChildren(QLineEdit)
    assert len(editors) == 1, "no name editor opened"
    editor = editors[0]
    editor.selectAll()
    qtbot.keyClicks(editor, text)
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    # Qt commits the name from its event loop (and may delete the editor then)
    qtbot.waitUntil(lambda: not shiboken6.isValid(editor) or not editor.isVisible())


def test_f2_renames_the_active_object_and_every_view_name_follows(outliner, qtbot):
    view, document = outliner
    _click(qtbot, view, view.object_item("glider"))
    view.tree.setFocus()
    qtbot.keyClick(view.tree, Qt.Key.Key_F2)
    _rename_by_keys(qtbot, view, "sailplane")
    assert "sailplane" in document.scene.objects and "glider" not in document.scene.objects
    assert document.selected_objects == ("sailplane",)
    assert view.object_item("propeller").parent() is view.object_item("sailplane")
    assert document.scene.camera.look_at_target == "sailplane"
    assert document.undo_stack.count() == 1
    assert not view.message.isVisible()
    view.grab().save("/tmp/organise/outliner_renamed.png")


def test_a_taken_name_is_refused_visibly_and_the_row_keeps_its_name(outliner, qtbot):
    view, document = outliner
    item = view.object_item("balloon")
    _click(qtbot, view, item)  # a double-click's first press (QTest's double-click has none)
    qtbot.wait(QApplication.doubleClickInterval() + 50)
    qtbot.mouseDClick(
        view.tree.viewport(), Qt.MouseButton.LeftButton, pos=view.tree.visualItemRect(item).center()
    )
    _rename_by_keys(qtbot, view, "drone")
    assert view.message.isVisible() and "'drone' is already taken" in view.message.text()
    assert view.object_item("balloon").text(0) == "balloon"
    assert document.undo_stack.count() == 0
    view.grab().save("/tmp/organise/outliner_refused.png")


def _drop(view, names, target, where="on"):
    """Drop the object rows ``names`` (selected first, as a drag starts) onto target (None:
    empty space below the rows): the QDropEvent a drag ends with."""
    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QDropEvent

    tree = view.tree
    view._document.set_selected_objects(names)
    items = [view.object_item(n) for n in names]
    mime = tree.mimeData(items)
    if target is None:
        for name in view._tree_order():  # rows of objects only: room below them
            view.object_item(name).setExpanded(False)
        last = tree.visualItemRect(view.object_item(view._tree_order()[-1]))
        point = QPointF(10, min(tree.viewport().height() - 2, last.bottom() + 40))
    else:
        tree.scrollToItem(view.object_item(target))
        rect = tree.visualItemRect(view.object_item(target))
        assert rect.isValid()
        y = {"on": rect.center().y(), "above": rect.top() + 1, "below": rect.bottom() - 1}[where]
        point = QPointF(rect.center().x(), y)
    event = QDropEvent(
        point, Qt.DropAction.MoveAction, mime, Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
    )  # fmt: skip
    # What the viewport hands its view (QApplication drops a drop no drag manager started).
    assert tree.viewportEvent(event)


def test_dragging_an_object_onto_another_parents_it_keeping_its_world_pose(outliner, qtbot):
    view, document = outliner
    document.set_current_frame(60.0)
    before = document.world_poses()["balloon"]
    _drop(view, ["balloon"], "drone")
    assert document.scene.objects["balloon"].parent == "drone"
    assert view.object_item("balloon").parent() is view.object_item("drone")
    after = document.world_poses()["balloon"]
    assert abs(after[0] - before[0]).max() < 1e-9
    assert document.undo_stack.text(0) == "Move 1 object"
    _drop(view, ["balloon"], None)  # onto empty space: back to the top, last
    assert document.scene.objects["balloon"].parent is None
    assert list(document.scene.objects)[-1] == "balloon"
    _drop(view, ["balloon"], "glider", "above")  # between rows: placed there
    assert next(iter(document.scene.objects)) == "balloon"
    view.grab().save("/tmp/organise/outliner_dragged.png")


def test_dropping_a_parent_onto_its_child_is_refused_visibly(outliner, qtbot):
    view, document = outliner
    _drop(view, ["glider"], "propeller")
    assert document.scene.objects["glider"].parent is None
    assert view.message.isVisible() and "below it" in view.message.text()


def test_the_right_click_menu_adds_duplicates_renames_and_deletes(outliner, qtbot, monkeypatch):
    view, document = outliner
    _click(qtbot, view, view.object_item("drone"))
    menu = view.context_menu()
    texts = [a.text() for a in menu.actions() if a.text()]
    assert texts == ["Add object", "Add shape", "Add camera", "Duplicate", "Delete", "Rename…"]
    actions = {a.text(): a for a in menu.actions()}
    assert not actions["Add camera"].isEnabled()  # the showcase has its camera
    actions["Duplicate"].trigger()
    assert document.selected_objects == ("drone.001",)
    actions["Add object"].trigger()
    assert document.selected_objects == ("object",) and "object" in document.scene.objects
    actions["Rename…"].trigger()
    _rename_by_keys(qtbot, view, "prop")
    assert "prop" in document.scene.objects
    document.add_object("kid", parent="drone")
    document.set_selected_objects(["drone"])
    asked = []
    monkeypatch.setattr(
        "app.views.outliner.ask_children", lambda _w, names: asked.append(names) or "keep"
    )
    menu = view.context_menu()
    {a.text(): a for a in menu.actions()}["Delete"].trigger()
    assert asked == [["drone"]]
    assert "drone" not in document.scene.objects and document.scene.objects["kid"].parent is None
    menu.deleteLater()


def test_deleting_what_the_camera_looks_at_is_refused_in_the_message_line(outliner, qtbot):
    view, document = outliner
    document.set_selected_objects(["balloon"])
    assert not view.delete_selected()
    assert "'bird' looks at 'balloon'" in view.message.text() and view.message.isVisible()
    assert "balloon" in document.scene.objects


def _tree_state(view: Outliner) -> list:
    """Every row of the tree, nested, with what it shows and holds (for comparing two trees)."""

    def row(item) -> tuple:
        return (
            item.text(0),
            item.text(1),
            item.toolTip(0),
            item.toolTip(1),
            item.data(0, ROLE),
            item.foreground(0).color().name(),
            item.foreground(1).color().name(),
            item.font(0).bold(),
            int(item.flags().value),
            item.isExpanded(),
            item.isSelected(),
            [row(item.child(i)) for i in range(item.childCount())],
        )

    tree = view.tree
    rows = [row(tree.topLevelItem(i)) for i in range(tree.topLevelItemCount())]
    current = tree.currentItem()
    objects = {name: item.data(0, ROLE) for name, item in view._objects.items()}
    tracks = {key: item.data(0, ROLE) for key, item in view._tracks.items()}
    for name, item in view._objects.items():
        assert item.treeWidget() is tree, name  # every row held is in the tree
    scrolled = tree.verticalScrollBar().value()
    return [rows, None if current is None else current.data(0, ROLE), objects, tracks, scrolled]


def test_an_organising_edit_leaves_the_tree_as_a_fresh_outliner_shows_it(outliner, qtbot):
    """The outliner follows add, duplicate, delete (with and without children), rename,
    re-parent and reorder row by row; after each, and through undo and redo, its tree (rows,
    selection, expansion, scrolling) is the one an outliner that builds its whole tree afresh
    on every such edit shows beside it (the oracle)."""
    view, document = outliner
    rebuilt = Outliner(document)
    qtbot.addWidget(rebuilt)
    rebuilt._restructure = lambda _change: rebuilt._rebuild()  # type: ignore[method-assign]
    for shown in (view, rebuilt):
        shown.resize(360, 300)  # rows to scroll through
        shown.show()
    qtbot.waitExposed(rebuilt)
    QApplication.processEvents()
    assert rebuilt.tree.viewport().size() == view.tree.viewport().size()

    def check(step: str) -> None:
        QApplication.processEvents()
        assert _tree_state(view) == _tree_state(rebuilt), step

    def scroll_to_the_end() -> None:  # as the user may
        for shown in (view, rebuilt):
            bar = shown.tree.verticalScrollBar()
            bar.setValue(bar.maximum())

    last = list(document.scene.objects)[-1]
    document.set_selected_objects([last])  # the tree scrolled to its end
    steps = [
        ("add at the end", lambda: document.add_object()),
        ("scroll to the end", scroll_to_the_end),
        ("undo: the selection goes", document.undo),  # the rows shrink under the offset
        ("select", lambda: document.set_selected_objects(["drone"])),
        ("add", lambda: document.add_object()),
        ("add child", lambda: document.add_object("kid", parent="drone")),
        ("duplicate parent", lambda: document.duplicate_objects(["drone", "glider"])),
        ("rename", lambda: document.rename_object("drone", "quad")),
        ("reparent", lambda: document.reparent_object("kid", "glider")),
        ("move", lambda: document.move_objects(["object", "beacon"], "quad", 0)),
        ("reorder", lambda: document.reorder_object("cart", 0)),
        ("delete keep", lambda: document.delete_objects(["quad"], children="keep")),
        ("add grandchild", lambda: document.add_object("kid", parent="glider.001")),
        ("delete all", lambda: document.delete_objects(["glider.001"], children="delete")),
        ("key", lambda: document.insert_key("kid", "y", 5.0, 1.0)),
    ]
    for name, step in steps:
        step()
        check(name)
    while document.undo_stack.canUndo():
        document.undo()
        check(f"undo {document.undo_stack.index()}")
    while document.undo_stack.canRedo():
        document.redo()
        check(f"redo {document.undo_stack.index()}")
