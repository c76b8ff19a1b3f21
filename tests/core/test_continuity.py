from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from core.bezier import Bezier
from core.continuity import LABELS, classify_joint, classify_joints, joint_continuity
from core.cubic import PiecewiseCubic
from core.splines import bezier_chain, catmull_rom, hermite, linear, natural_cubic

RNG = np.random.default_rng(7)


def random_points(count, dim=3):
    return RNG.uniform(-5, 5, size=(count, dim))


def chain_with_handles(before_scale, after_vector):
    """Two cubic segments meeting at (3, 0): the incoming handle is (−1, 0)·before_scale."""
    joint = np.array([3.0, 0.0])
    return bezier_chain(
        [
            [0.0, 0.0],
            [1.0, 1.0],
            joint + before_scale * np.array([-1.0, 0.0]),
            joint,
            joint + np.asarray(after_vector, dtype=float),
            [5.0, -2.0],
            [6.0, 0.0],
        ]
    )


def test_natural_cubic_is_c2_at_every_joint():
    curve = natural_cubic(random_points(9))
    assert joint_continuity(curve) == ["C2"] * 7


def test_natural_cubic_far_from_the_origin_is_still_c2():
    curve = natural_cubic(random_points(9) + 1e5)
    assert joint_continuity(curve) == ["C2"] * 7


def test_uniform_catmull_rom_is_c1_but_not_c2():
    curve = catmull_rom(random_points(8, dim=2))
    assert joint_continuity(curve) == ["C1"] * 6


def test_centripetal_catmull_rom_is_g1_in_the_uniform_parameter():
    points = np.array([[0, 0], [1, 0], [5, 2], [6, 6], [6.5, 6.2]], dtype=float)
    assert joint_continuity(catmull_rom(points, alpha=0.5)) == ["G1"] * 3


def test_hermite_is_c1_whatever_the_tangents():
    curve = hermite(random_points(6), random_points(6))
    assert joint_continuity(curve) == ["C1"] * 4


def test_bezier_chain_with_mirrored_handles_is_c1():
    assert joint_continuity(chain_with_handles(1.0, [1.0, 0.0])) == ["C1"]


def test_bezier_chain_with_collinear_unequal_handles_is_g1():
    assert joint_continuity(chain_with_handles(1.0, [2.5, 0.0])) == ["G1"]
    assert joint_continuity(chain_with_handles(0.1, [1.0, 0.0])) == ["G1"]


def test_bezier_chain_with_handles_doubling_back_is_c0():
    assert joint_continuity(chain_with_handles(1.0, [-1.0, 0.0])) == ["C0"]


def test_bezier_chain_with_kinked_handles_is_c0():
    assert joint_continuity(chain_with_handles(1.0, [1.0, 0.5])) == ["C0"]


def test_pieces_that_do_not_meet_are_labelled_none():
    first = bezier_chain(random_points(7))
    second = bezier_chain(random_points(4))
    curve = PiecewiseCubic(np.concatenate([first.coefficients, second.coefficients]))
    assert joint_continuity(curve) == ["C0", "none"]


def test_a_cubic_split_in_half_is_c2_as_a_chain_and_g1_split_elsewhere():
    # The halves are reparametrised to unit length: speeds scale by u and 1 − u.
    curve = Bezier(random_points(4))
    for u, label in ((0.5, "C2"), (0.4, "G1")):
        left, right = curve.split(u)
        chain = bezier_chain(np.vstack([left.control_points, right.control_points[1:]]))
        assert joint_continuity(chain) == [label]


def test_polyline_labels_follow_its_corners_and_spacing():
    points = [[0, 0], [1, 0], [2, 0], [4, 0], [4, 1]]
    assert joint_continuity(linear(points)) == ["C2", "G1", "C0"]


def test_one_segment_has_no_joints():
    assert joint_continuity(bezier_chain(random_points(4))) == []


def test_small_perturbations_are_within_tolerance_and_larger_ones_are_not():
    base = natural_cubic(random_points(5)).coefficients  # four segments, joints 0, 1, 2
    tiny = base.copy()
    tiny[3, 1:] *= 1 + 1e-12  # b, c, d of the last segment: its start values
    assert joint_continuity(PiecewiseCubic(tiny)) == ["C2"] * 3
    faster = base.copy()
    faster[3, 2] *= 1 + 1e-6
    assert joint_continuity(PiecewiseCubic(faster)) == ["C2", "C2", "G1"]
    assert joint_continuity(PiecewiseCubic(faster), rtol=1e-3) == ["C2"] * 3
    bent = base.copy()
    bent[3, 1] *= 1 + 1e-6
    assert joint_continuity(PiecewiseCubic(bent)) == ["C2", "C2", "C1"]


def test_a_larger_tolerance_accepts_a_slightly_kinked_joint():
    curve = chain_with_handles(1.0, [1.0, 1e-5])
    assert joint_continuity(curve) == ["C0"]
    assert joint_continuity(curve, rtol=1e-3) == ["C1"]
    assert joint_continuity(curve, atol=1e-3) == ["C1"]


@settings(deadline=None)
@given(
    scale=st.floats(0.2, 5.0).filter(lambda s: abs(s - 1.0) > 1e-3),
    angle=st.floats(1e-3, 3.1) | st.floats(-3.1, -1e-3),
)
def test_scaled_handles_are_g1_and_turned_handles_are_c0(scale, angle):
    assert joint_continuity(chain_with_handles(1.0, [scale, 0.0])) == ["G1"]
    turned = scale * np.array([np.cos(angle), np.sin(angle)])
    assert joint_continuity(chain_with_handles(1.0, turned)) == ["C0"]


@settings(deadline=None)
@given(
    points=hnp.arrays(np.float64, (5, 3), elements=st.floats(-10, 10)),
    tangents=hnp.arrays(np.float64, (5, 3), elements=st.floats(-10, 10)),
)
def test_a_c1_curve_is_never_labelled_g1(points, tangents):
    assert set(joint_continuity(hermite(points, tangents))) <= {"C1", "C2"}


def test_bezier_sequences_of_different_degrees_joined_c1():
    quadratic = Bezier(random_points(3))
    quartic = quadratic.join_c1(random_points(5))
    cubic = quartic.join_c1(random_points(4))
    assert joint_continuity([quadratic, quartic, cubic]) == ["C1", "C1"]


def test_bezier_sequence_of_a_split_curve_is_c2_even_after_elevation():
    left, right = Bezier(random_points(5)).split(0.5)
    assert joint_continuity([left, right]) == ["C2"]
    assert joint_continuity([left.elevate(), right]) == ["C2"]
    assert joint_continuity([left, right.elevate().elevate()]) == ["C2"]


def test_bezier_sequence_labels_g1_c0_and_none():
    first = Bezier([[0.0, 0.0], [1.0, 1.0], [2.0, 1.0]])
    assert joint_continuity([first, Bezier([[2.0, 1.0], [5.0, 1.0], [6.0, 3.0]])]) == ["G1"]
    assert joint_continuity([first, Bezier([[2.0, 1.0], [3.0, 2.0], [6.0, 3.0]])]) == ["C0"]
    assert joint_continuity([first, Bezier([[2.0, 1.1], [3.0, 1.1], [6.0, 3.0]])]) == ["none"]


def test_lines_in_sequence_are_c2_when_their_speeds_match():
    lines = [Bezier([[0.0, 0.0], [1.0, 1.0]]), Bezier([[1.0, 1.0], [2.0, 2.0]])]
    assert joint_continuity(lines) == ["C2"]


def test_zero_derivatives_on_both_sides_count_as_c1():
    first = Bezier([[0.0, 0.0], [1.0, 2.0], [3.0, 0.0], [3.0, 0.0]])
    second = Bezier([[3.0, 0.0], [3.0, 0.0], [4.0, -1.0], [6.0, 0.0]])
    assert joint_continuity([first, second]) == ["C1"]


def test_a_zero_derivative_on_one_side_only_is_c0():
    first = Bezier([[0.0, 0.0], [1.0, 2.0], [3.0, 0.0], [3.0, 0.0]])
    second = Bezier([[3.0, 0.0], [4.0, 0.0], [4.0, -1.0], [6.0, 0.0]])
    assert joint_continuity([first, second]) == ["C0"]
    assert joint_continuity([second.split(0.5)[1], first]) == ["none"]


def test_a_curve_collapsed_to_a_point_is_c2():
    point = np.full((5, 3), 1.01e-57)
    assert joint_continuity(hermite(point, np.zeros((5, 3)))) == ["C2"] * 3
    assert joint_continuity(PiecewiseCubic(np.zeros((3, 4, 2)))) == ["C2"] * 2


def test_short_sequences_have_no_joints():
    curve = Bezier(random_points(3))
    assert joint_continuity([]) == []
    assert joint_continuity([curve]) == []
    assert joint_continuity(curve) == []


def test_piecewise_cubic_and_bezier_sequence_agree():
    control = random_points(10)
    control[4] = control[3] + 0.5 * (control[3] - control[2])
    control[6] = control[5]
    chain = bezier_chain(control)
    pieces = [Bezier(control[i : i + 4]) for i in (0, 3, 6)]
    assert joint_continuity(chain) == joint_continuity(pieces) == ["G1", "C0"]


def test_vectorised_labels_match_one_joint_at_a_time():
    left = RNG.integers(-1, 2, size=(200, 3, 2)).astype(float)
    right = left.copy()
    change = RNG.integers(0, 4, size=200)
    right[change == 1, 2] += 1.0
    right[change == 2, 1] *= 2.0
    right[change == 3, 0] += 1.0
    labels = classify_joints(left, right, scale=1.0)
    assert labels == [classify_joint(a, b, scale=1.0) for a, b in zip(left, right, strict=True)]
    assert set(labels) <= set(LABELS)
    assert len(set(labels)) >= 4


def test_classify_joint_labels_hand_made_rows():
    p, d, s = [1.0, 2.0], [1.0, 0.0], [0.0, 1.0]
    assert classify_joint([p, d, s], [p, d, s]) == "C2"
    assert classify_joint([p, d, s], [p, d, [0.0, 2.0]]) == "C1"
    assert classify_joint([p, d, s], [p, [3.0, 0.0], s]) == "G1"
    assert classify_joint([p, d, s], [p, [-1.0, 0.0], s]) == "C0"
    assert classify_joint([p, d, s], [[1.0, 2.5], d, s]) == "none"


@pytest.mark.parametrize(
    ("curve", "message"),
    [
        (np.zeros((3, 4, 2)), "curve"),
        ([Bezier([[0.0, 0.0], [1.0, 1.0]]), "x"], "curve"),
        ([Bezier([[0.0, 0.0], [1.0, 1.0]]), Bezier([[1.0, 1.0, 0.0], [2.0, 0.0, 0.0]])], "curve"),
    ],
)
def test_bad_curves_are_rejected(curve, message):
    with pytest.raises(ValueError, match=message):
        joint_continuity(curve)


def test_bad_tolerances_and_rows_are_rejected():
    curve = natural_cubic(random_points(4))
    with pytest.raises(ValueError, match="rtol"):
        joint_continuity(curve, rtol=-1.0)
    with pytest.raises(ValueError, match="atol"):
        joint_continuity(curve, atol=float("nan"))
    with pytest.raises(ValueError, match="left"):
        classify_joint(np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="right"):
        classify_joints(np.zeros((4, 3, 2)), np.zeros((3, 3, 2)))
