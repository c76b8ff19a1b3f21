"""Motion paths as edited: the kinds keep their points, edits return a new path and a record."""

import numpy as np
import pytest

from core.bezier import Bezier
from core.cubic import PiecewiseCubic
from core.paths import (
    HANDLE,
    POINT,
    SplinePath,
    control_points,
    insert_point,
    insertion_index,
    joint_count,
    make_path,
    move_point,
    remove_point,
    set_tangent,
)

LINE = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 1.0, 0.0]]
CHAIN = [[0, 0, 0], [1, 1, 0], [2, 1, 0], [3, 0, 0], [4, -1, 0], [5, -1, 0], [6, 0, 0]]


def test_an_edit_returns_a_new_path_of_the_same_kind_and_leaves_the_old_one():
    path = make_path("catmull-rom", LINE, alpha=0.5)
    moved, edit = move_point(path, 1, [1.0, 2.0, 0.0])
    assert isinstance(moved, SplinePath) and moved.kind == "catmull-rom" and moved.alpha == 0.5
    np.testing.assert_array_equal(path.points[1], [1.0, 0.0, 0.0])
    np.testing.assert_array_equal(moved.points[1], [1.0, 2.0, 0.0])
    assert edit.changed.tolist() == [1] and edit.joints_kept
    np.testing.assert_allclose(moved.evaluate(1.0), [1.0, 2.0, 0.0])


def test_a_bezier_chain_anchor_carries_its_handles():
    path = make_path("bezier-chain", CHAIN)
    moved, edit = move_point(path, 3, [3.0, 2.0, 0.0])
    np.testing.assert_allclose(moved.points[2:5], np.add(CHAIN[2:5], [0.0, 2.0, 0.0]))
    assert edit.changed.tolist() == [2, 3, 4]
    handle, edit = move_point(path, 2, [2.0, 5.0, 0.0])
    np.testing.assert_allclose(handle.points[3], CHAIN[3])
    assert edit.changed.tolist() == [2]


def test_inserting_and_removing_points_map_points_and_joints():
    path = make_path("hermite", LINE, tangents=[[1, 0, 0], [1, 0, 0], [1, 1, 0]])
    inserted, edit = insert_point(path, 1, [0.5, 0.5, 0.0])
    assert edit.point_map.tolist() == [0, 2, 3] and edit.joint_map.tolist() == [0, 2, 3]
    assert edit.changed.tolist() == [1]
    np.testing.assert_allclose(inserted.tangents[1], (np.array(LINE[1]) - LINE[0]) / 2.0)
    removed, edit = remove_point(path, 1)
    assert edit.point_map.tolist() == [0, -1, 1] and edit.joint_map.tolist() == [0, -1, 1]
    assert removed.points.shape == (2, 3) and removed.tangents.shape == (2, 3)
    chain = make_path("bezier-chain", CHAIN)
    grown, edit = insert_point(chain, 3, [2.5, 1.0, 0.0])
    assert grown.points.shape[0] == 10 and edit.joint_map.tolist() == [0, 2, 3]
    assert edit.point_map.tolist() == [0, 1, 5, 6, 7, 8, 9]
    shrunk, edit = remove_point(chain, 6)
    assert shrunk.points.shape[0] == 4 and edit.joint_map.tolist() == [0, 1, -1]


def test_a_single_bezier_keeps_its_two_joints():
    curve = make_path("bezier", [[0, 0], [1, 2], [3, 2], [4, 0]])
    assert isinstance(curve, Bezier) and joint_count(curve) == 2
    raised, edit = insert_point(curve, 2, [2.0, 3.0])
    assert raised.degree == 4 and edit.joint_map.tolist() == [0, 1]


def test_a_hermite_tangent_is_set_and_other_kinds_have_none():
    path = make_path("hermite", LINE, tangents=[[1, 0, 0], [1, 0, 0], [1, 1, 0]])
    turned, edit = set_tangent(path, 2, [0.0, 3.0, 0.0])
    np.testing.assert_array_equal(turned.tangents[2], [0.0, 3.0, 0.0])
    assert edit.changed.tolist() == [2]
    with pytest.raises(ValueError, match="path: a natural path has no tangents to set"):
        set_tangent(make_path("natural", LINE), 0, [1.0, 0.0, 0.0])


def test_what_can_be_grabbed_and_where_a_new_point_goes():
    chain = control_points(make_path("bezier-chain", CHAIN))
    assert chain.roles == (POINT, HANDLE, HANDLE, POINT, HANDLE, HANDLE, POINT)
    assert chain.polygon and chain.editable
    raw = control_points(PiecewiseCubic(make_path("natural", LINE).coefficients))
    assert raw.kind == "cubic" and not raw.editable and raw.points.shape == (3, 3)
    path = make_path("natural", LINE)
    assert [insertion_index(path, 0.4, 0), insertion_index(path, 1.5, 0)] == [1, 2]
    assert [insertion_index(path, 0.0, -1), insertion_index(path, 2.0, 1)] == [0, 3]
    assert insertion_index(make_path("bezier-chain", CHAIN), 1.2, 0) == 6


def test_bad_edits_are_refused_with_the_argument_named():
    path = make_path("linear", LINE)
    with pytest.raises(ValueError, match="point: expected 3 finite numbers"):
        move_point(path, 0, ["1", "2", "3"])
    with pytest.raises(ValueError, match=r"index: expected an integer index, got 1\.5"):
        move_point(path, 1.5, [0, 0, 0])
    with pytest.raises(ValueError, match="index: a path keeps at least 2 points"):
        remove_point(make_path("linear", LINE[:2]), 0)
    with pytest.raises(ValueError, match="index: a bezier-chain anchor goes at a multiple of 3"):
        insert_point(make_path("bezier-chain", CHAIN), 2, [0, 0, 0])
    with pytest.raises(ValueError, match="no editable points"):
        move_point(PiecewiseCubic(path.coefficients), 0, [0, 0, 0])
