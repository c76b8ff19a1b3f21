"""Every view follows the organising edits (add, duplicate, delete, rename, re-parent, reorder)
through undo and redo: the outliner, inspector, graph editor and viewport show the live scene."""

from __future__ import annotations

import numpy as np

from app.main_window import MainWindow


def _outliner_names(window: MainWindow) -> list[str]:
    outliner = window.views["outliner"]
    return outliner._tree_order()


def test_views_follow_organising_edits_through_undo_and_redo(main_window, qtbot):
    window = main_window()
    assert isinstance(window, MainWindow)
    doc = window.document
    doc.set_selected_objects(["glider"])
    doc.set_current_frame(30.0)
    editor = window.views["graph_editor"]
    doc.rename_object("glider", "sailplane")
    assert doc.selected_objects == ("sailplane",)
    assert window.views["outliner"].object_item("sailplane") is not None
    assert window.views["outliner"].object_item("glider") is None
    assert all(obj == "sailplane" for obj, _ in editor._items)
    assert editor._items, "the graph editor shows the renamed object's channels"
    assert window.views["inspector"].name_label.text() == "sailplane"
    doc.duplicate_objects(["sailplane"])
    doc.add_object()
    doc.add_object("child", parent="object")
    doc.reparent_object("propeller", "drone")
    doc.reorder_object("beacon", 0)
    doc.delete_objects(["drone"], children="keep")
    window.views["viewport"].grab()
    expected = _outliner_names(window)
    assert expected[0] == "beacon" and "drone" not in expected
    stack = doc.undo_stack
    while stack.canUndo():
        doc.undo()
        window.views["viewport"].grab()
    assert _outliner_names(window)[0] == "glider"
    while stack.canRedo():
        doc.redo()
    assert _outliner_names(window) == expected
    window.views["viewport"].grab()
    poses = window.views["viewport"].drawn_poses
    assert set(poses) >= {"beacon", "propeller", "sailplane.001"}
    assert np.isfinite(np.array([p for p, _ in poses.values()])).all()


def test_the_viewport_draws_a_reparented_path_where_its_object_moves(main_window, qtbot):
    window = main_window()
    doc = window.document
    viewport = window.views["viewport"]
    painter = viewport.painter  # the drawing the viewport and every render share
    doc.set_current_frame(30.0)
    doc.reparent_object("cart", "drone")  # a parent offset keeps the cart where it was
    for frame in (30.0, 41.0):
        doc.set_current_frame(frame)
        viewport.grab()
        nodes = painter.nodes()
        poses = doc.world_poses()
        scales = painter.world_scales(frame, nodes)
        path = painter._moving_paths(nodes, poses, scales, frozenset())["cart"]
        gaps = np.linalg.norm(path - poses["cart"][0], axis=1)
        step = np.linalg.norm(np.diff(path, axis=0), axis=1).max()
        assert gaps.min() <= step, frame  # on the drawn path, to its sampling
    doc.delete_objects(["drone"], children="keep")  # now a root object with an offset
    doc.set_current_frame(35.0)
    viewport.grab()
    root = painter._root_paths()["cart"]
    gaps = np.linalg.norm(root - doc.world_poses()["cart"][0], axis=1)
    assert gaps.min() <= np.linalg.norm(np.diff(root, axis=0), axis=1).max()
