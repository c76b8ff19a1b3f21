"""The outliner as a user works with it: the scene's tree, clicking selects, edits show up."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt

from app import theme
from app.document import Document
from app.main_window import EXAMPLE_SCENE
from app.views.outliner import ROLE, Outliner
from core.scene import Scene, SceneObject
from core.scene_io import load_scene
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
    document.insert_key("glider", "wing_flap", 20.0, 0.5)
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
