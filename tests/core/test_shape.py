"""Key-frame shape interpolation: arc-length resampling between anchors, the minimal-travel shift,
linear / spline / intrinsic in-betweens, checked against hand cases, loops written out here,
core.splines.catmull_rom and hypothesis properties."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from core.shape import INTERPOLATIONS, Shape, ShapeKeys
from core.splines import catmull_rom

SQUARE = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
QUARTER_TURN = np.array([[0.0, 1.0], [-1.0, 0.0]])  # rotates +90° as rows @ QUARTER_TURN
EVERY_POINT = [[[0, 0], [1, 1], [2, 2], [3, 3]]]


def area(points: np.ndarray) -> np.ndarray:
    """The shoelace area of closed outlines (..., n, 2)."""
    x, y = points[..., 0], points[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)


def arc_position(point: np.ndarray, outline: np.ndarray, closed: bool) -> float:
    """Where a point on the outline is, as arc length from its first point (a plain loop)."""
    ring = list(outline) + ([outline[0]] if closed else [])
    travelled = 0.0
    best = (math.inf, 0.0)
    for start, end in itertools.pairwise(ring):
        edge = end - start
        length = math.hypot(*edge)
        if length > 1e-100:
            along = min(max(float(np.dot(point - start, edge)) / length**2, 0.0), 1.0)
            gap = math.dist(point, start + along * edge)
            if gap < best[0] - 1e-12:
                best = (gap, travelled + along * length)
        travelled += length
    assert best[0] < 1e-9, f"{point} is not on the outline"
    return best[1]


def test_a_square_turning_a_quarter_keeps_its_area_with_intrinsic_and_halves_it_with_linear():
    turned = SQUARE @ QUARTER_TURN
    frames = np.linspace(0.0, 10.0, 101)
    keys = [Shape(SQUARE, closed=True), Shape(turned, closed=True)]
    intrinsic = ShapeKeys([0, 10], keys, EVERY_POINT, "intrinsic").at(frames)
    linear = ShapeKeys([0, 10], keys, EVERY_POINT, "linear").at(frames)
    assert np.max(np.abs(area(intrinsic) - 4.0)) < 1e-9
    assert area(linear[50]) == pytest.approx(2.0, abs=1e-12)
    # In the middle the intrinsic square has turned by 45° about the centre.
    corner = math.sqrt(2.0)
    assert np.allclose(intrinsic[50, 0], [0.0, corner], atol=1e-12)
    assert np.allclose(intrinsic[-1], turned, atol=1e-12)


def test_intrinsic_turns_the_short_way_and_keeps_edge_lengths_of_a_rigid_turn():
    turned = SQUARE @ np.array([[math.cos(3.0), math.sin(3.0)], [-math.sin(3.0), math.cos(3.0)]])
    keys = ShapeKeys([0, 1], [Shape(SQUARE, True), Shape(turned, True)], EVERY_POINT, "intrinsic")
    middle = keys.at(0.5)
    edges = np.linalg.norm(np.diff(np.vstack([middle, middle[:1]]), axis=0), axis=1)
    assert np.allclose(edges, 2.0, atol=1e-12)
    direction = math.atan2(*(middle[0] - middle[1])[::-1])
    assert direction == pytest.approx(1.5, abs=1e-12)  # half of 3 rad, not of 3 − 2π


def test_intrinsic_edge_lengths_interpolate_linearly_on_a_closed_shape_that_stays_closed():
    rectangle = np.array([[2.0, 0.5], [-2.0, 0.5], [-2.0, -0.5], [2.0, -0.5]])
    keys = ShapeKeys(
        [0, 4], [Shape(SQUARE, True), Shape(rectangle, True)], EVERY_POINT, "intrinsic"
    )
    for t in np.linspace(0, 1, 9):
        shape = keys.at(4 * t)
        edges = np.diff(np.vstack([shape, shape[:1]]), axis=0)
        lengths = np.linalg.norm(edges, axis=1)
        assert np.allclose(lengths, [2 + 2 * t, 2 - t, 2 + 2 * t, 2 - t], atol=1e-12)


def _lengths_and_turns(points: np.ndarray) -> tuple[list[float], list[float]]:
    edges = [points[i + 1] - points[i] for i in range(len(points) - 1)]
    lengths = [math.hypot(*e) for e in edges]
    turns = []
    for e, f in itertools.pairwise(edges):
        turns.append(math.atan2(e[0] * f[1] - e[1] * f[0], e[0] * f[0] + e[1] * f[1]))
    return lengths, turns


open_outline = st.lists(
    st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=3, max_size=8
).map(np.array)


@settings(max_examples=60)
@given(open_outline, st.floats(0.0, 1.0))
def test_intrinsic_edge_lengths_and_turning_angles_interpolate_linearly(points, t):
    lengths_a, turns_a = _lengths_and_turns(points)
    other = points[::-1] * 0.5 + 1.0  # same count, anchors at every point: samples = vertices
    lengths_b, turns_b = _lengths_and_turns(other)
    assume(min(lengths_a) > 0.2 and min(lengths_b) > 0.2)
    assume(max(abs(a) for a in turns_a + turns_b) < 3.0)
    n = len(points)
    keys = ShapeKeys(
        [0, 1],
        [Shape(points), Shape(other)],
        [[[i, i] for i in range(n)]],
        "intrinsic",
    )
    lengths, turns = _lengths_and_turns(keys.at(t))
    expected_lengths = [(1 - t) * a + t * b for a, b in zip(lengths_a, lengths_b, strict=True)]
    expected_turns = [(1 - t) * a + t * b for a, b in zip(turns_a, turns_b, strict=True)]
    assert np.allclose(lengths, expected_lengths, atol=1e-9)
    assert np.allclose(turns, expected_turns, atol=1e-9)


def test_between_anchors_both_outlines_are_resampled_at_equal_arc_length():
    first = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [1.0, 3.0], [0.0, 2.0]])
    second = np.array([[0.0, 0.0], [2.0, -1.0], [5.0, 0.0], [3.0, 4.0], [1.0, 4.0], [-1.0, 1.0]])
    anchors = [[0, 0], [2, 2], [3, 4]]
    keys = ShapeKeys([0, 1], [Shape(first, True), Shape(second, True)], [anchors], count=23)
    assert keys.point_count == 23
    for outline, frame, column in ((first, 0.0, 0), (second, 1.0, 1)):
        samples = keys.at(frame)
        places = np.array([arc_position(p, outline, True) for p in samples])
        ring = np.vstack([outline, outline[:1]])
        total = float(np.sum(np.linalg.norm(np.diff(ring, axis=0), axis=1)))
        # each anchor's point is a sample
        vertex_places = [arc_position(outline[a[column]], outline, True) for a in anchors]
        indices = [int(np.argmin(np.abs(places - v))) for v in vertex_places]
        assert np.allclose(samples[indices], outline[[a[column] for a in anchors]], atol=1e-12)
        unwrapped = np.unwrap(places, period=total)
        bounds = [*indices, len(samples)]
        ends = [*vertex_places[1:], vertex_places[0] + total]
        for start, stop, end in zip(bounds[:-1], bounds[1:], ends, strict=True):
            steps = np.diff(np.append(unwrapped[start:stop], end))
            steps = np.mod(steps, total)
            assert np.allclose(steps, steps[0], atol=1e-9), (column, start, steps)


def test_open_shapes_keep_their_ends_and_space_points_evenly_between_anchors():
    first = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 3.0]])
    second = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 5.0]])
    keys = ShapeKeys([0, 1], [Shape(first), Shape(second)], [[[1, 2]]], count=7)
    start, end = keys.at(0.0), keys.at(1.0)
    assert np.allclose(start[[0, -1]], first[[0, -1]]) and np.allclose(
        end[[0, -1]], second[[0, -1]]
    )
    # the anchor splits both outlines; 6 steps go to two segments of weights 3/6+2/6 and 3/6+4/6
    anchor = int(np.flatnonzero(np.all(np.isclose(start, first[1]), axis=1))[0])
    assert np.allclose(end[anchor], second[2])
    for samples, outline in ((start, first), (end, second)):
        places = np.array([arc_position(p, outline, False) for p in samples])
        for part in (places[: anchor + 1], places[anchor:]):
            assert np.allclose(np.diff(part), np.diff(part)[0], atol=1e-9)


def _resampled(outline: np.ndarray, count: int) -> np.ndarray:
    """count points at equal arc length round a closed outline from its first point (a loop)."""
    ring = np.vstack([outline, outline[:1]])
    edges = [math.dist(ring[i], ring[i + 1]) for i in range(len(outline))]
    total = sum(edges)
    out = []
    for n in range(count):
        s = total * n / count
        i = 0
        while i < len(edges) - 1 and s > edges[i]:
            s -= edges[i]
            i += 1
        out.append(ring[i] + (ring[i + 1] - ring[i]) * (s / edges[i] if edges[i] else 0.0))
    return np.array(out)


closed_outline = st.integers(3, 9).flatmap(
    lambda n: st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), min_size=n, max_size=n).map(
        np.array
    )
)


@settings(max_examples=60)
@given(closed_outline, closed_outline)
def test_without_anchors_the_cyclic_shift_of_least_travel_is_chosen(first, second):
    assume(_perimeter(first) > 0.5 and _perimeter(second) > 0.5)
    keys = ShapeKeys([0, 1], [Shape(first, True), Shape(second, True)])
    count = keys.point_count
    a, b = _resampled(first, count), _resampled(second, count)
    travels = [sum(math.dist(a[i], b[(i + s) % count]) for i in range(count)) for s in range(count)]
    start, end = keys.at(0.0), keys.at(1.0)
    assert np.allclose(start, a, atol=1e-9)
    travel = float(np.sum(np.linalg.norm(end - start, axis=1)))
    assert travel == pytest.approx(min(travels), abs=1e-9)


def _no_u_turn(outline: np.ndarray) -> bool:
    """Whether every corner of the resampled closed outline turns less than π − 1e-3."""
    points = _resampled(outline, max(len(outline), 3))
    edges = np.diff(np.vstack([points, points[:1]]), axis=0)
    following = np.roll(edges, -1, axis=0)
    cross = edges[:, 0] * following[:, 1] - edges[:, 1] * following[:, 0]
    dot = np.einsum("ed,ed->e", edges, following)
    lengths = np.linalg.norm(edges, axis=1)
    turns = np.abs(np.arctan2(cross, dot))
    return bool(np.all(turns[(lengths > 1e-9) & (np.roll(lengths, -1) > 1e-9)] < np.pi - 1e-3))


def _perimeter(outline: np.ndarray) -> float:
    ring = np.vstack([outline, outline[:1]])
    return float(np.sum(np.linalg.norm(np.diff(ring, axis=0), axis=1)))


def test_a_relabelled_polygon_is_matched_to_itself_without_travel():
    angles = np.linspace(0, 2 * np.pi, 7, endpoint=False)
    heptagon = np.c_[np.cos(angles), np.sin(angles)]
    keys = ShapeKeys([0, 1], [Shape(heptagon, True), Shape(np.roll(heptagon, 3, axis=0), True)])
    assert np.allclose(keys.at(0.5), heptagon, atol=1e-12)


def test_spline_moves_each_point_on_a_catmull_rom_through_its_keys():
    rng = np.random.default_rng(4)
    outlines = [rng.uniform(-3, 3, (5, 3)) for _ in range(4)]
    identity = [[[i, i] for i in range(5)]] * 3
    keys = ShapeKeys([0, 2, 5, 6], [Shape(p) for p in outlines], identity, "spline")
    u = np.linspace(0, 3, 31)
    got = keys.at_parameter(u)
    for i in range(5):
        expected = catmull_rom([p[i] for p in outlines]).evaluate(u)
        assert np.allclose(got[:, i], expected, atol=1e-12)


def test_the_default_timing_is_linear_between_key_frames_and_holds_outside():
    keys = ShapeKeys([10, 20, 60], [Shape(SQUARE, True)] * 3)
    assert np.allclose(keys.parameter([0, 10, 15, 20, 40, 60, 99]), [0, 0, 0.5, 1, 1.5, 2, 2])
    assert np.allclose(keys.at(99.0), keys.at_parameter(2.0))
    assert np.allclose(keys.at_parameter(-3.0), keys.at_parameter(0.0))


def test_one_key_is_a_still_shape():
    keys = ShapeKeys([5], [Shape(SQUARE, True)], [], "intrinsic")
    assert keys.point_count == 4
    assert np.array_equal(keys.at([0, 5, 9]), np.broadcast_to(SQUARE, (3, 4, 2)))


def test_point_count_is_the_largest_key_or_what_the_anchors_need():
    small, big = Shape(SQUARE, True), Shape(np.c_[np.cos(np.arange(9)), np.sin(np.arange(9))], True)
    assert ShapeKeys([0, 1, 2], [small, big, small]).point_count == 9
    assert ShapeKeys([0, 1], [small, small], count=40).at([0.0, 0.3, 1.0]).shape == (3, 40, 2)


translation = st.tuples(st.floats(-50, 50), st.floats(-50, 50)).map(np.array)


@settings(max_examples=40)
@given(closed_outline, closed_outline, translation, st.sampled_from(INTERPOLATIONS))
def test_moving_every_key_moves_every_in_between(first, second, offset, interpolation):
    assume(_perimeter(first) > 0.5 and _perimeter(second) > 0.5)
    if interpolation == "intrinsic":  # a U-turn's sign (±π) is rounding noise: none near one
        assume(_no_u_turn(first) and _no_u_turn(second))
    frames = np.linspace(-1, 4, 11)
    plain = ShapeKeys([0, 3], [Shape(first, True), Shape(second, True)], None, interpolation)
    moved = ShapeKeys(
        [0, 3], [Shape(first + offset, True), Shape(second + offset, True)], None, interpolation
    )
    assert np.allclose(moved.at(frames), plain.at(frames) + offset, atol=1e-7)


@settings(max_examples=40)
@given(closed_outline, closed_outline, st.sampled_from(INTERPOLATIONS))
def test_every_in_between_has_the_common_count_and_the_keys_are_on_their_outlines(
    first, second, interpolation
):
    assume(_perimeter(first) > 0.5 and _perimeter(second) > 0.5)
    keys = ShapeKeys([0, 3], [Shape(first, True), Shape(second, True)], None, interpolation)
    out = keys.at(np.linspace(0, 3, 7))
    assert out.shape == (7, keys.point_count, 2)
    assert np.all(np.isfinite(out))
    for p in out[0]:
        arc_position(p, first, True)
    for p in out[-1]:
        arc_position(p, second, True)


def test_linear_middle_is_the_average_of_the_keys():
    keys = ShapeKeys([0, 2], [Shape(SQUARE, True), Shape(SQUARE * 3, True)])
    assert np.allclose(keys.at(1.0), 2 * SQUARE)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: Shape([[0, 0]]), "points: expected at least 2 points"),
        (lambda: Shape([[0, 0], [1, 1]], closed=True), "points: expected at least 3 points"),
        (lambda: Shape([[0, 0], [0, 0]]), "points: a shape needs a positive length"),
        (lambda: Shape([[0, 0], [1, "a"]]), "points"),
        (lambda: Shape([[0, 0], [1, 1]], closed="yes"), "closed: expected true or false"),
        (lambda: Shape([[0, 0, 0, 0], [1, 1, 1, 1]]), "points: expected shape (k, 2) or (k, 3)"),
        (lambda: ShapeKeys([], []), "shapes: expected at least one key shape"),
        (lambda: ShapeKeys([0], [SQUARE]), "shapes[0]: expected a Shape"),
        (lambda: ShapeKeys([0, 1], [Shape(SQUARE)]), "frames: expected 1 numbers"),
        (
            lambda: ShapeKeys([3, 1], [Shape(SQUARE), Shape(SQUARE)]),
            "frames[1]: expected frames in increasing order, got 1 after 3",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE), Shape(SQUARE, True)]),
            "shapes[1]: is closed but shapes[0] is open",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE), Shape([[0, 0, 0], [1, 0, 0]])]),
            "shapes[1]: expected 2-D points like shapes[0], got 3-D",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE), Shape(SQUARE)], interpolation="cubic"),
            "interpolation: expected one of linear, spline, intrinsic, got 'cubic'",
        ),
        (
            lambda: ShapeKeys([0], [Shape([[0, 0, 0], [1, 0, 0]])], interpolation="intrinsic"),
            "interpolation: intrinsic interpolation needs 2-D shapes",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE), Shape(SQUARE)], [[], []]),
            "correspondences: expected 1 lists of anchor pairs",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE, True)] * 2, [[[0, 9]]]),
            "correspondences[0][0][1]: expected 0 ≤ index < 4, got 9",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE, True)] * 2, [[[0, 1, 2]]]),
            "correspondences[0][0]: expected an anchor pair [i, j], got 3 entries",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE, True)] * 2, [[[0, 1], [0, 2]]]),
            "correspondences[0]: point 0 of the first key is anchored twice",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE, True)] * 2, [[[0, 0], [1, 2], [2, 1]]]),
            "correspondences[0]: the anchors cross",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE)] * 2, [[[0, 2]]]),
            "correspondences[0]: anchor [0, 2] pairs an end with a middle point",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE)] * 2, [[[1, 2], [2, 1]]]),
            "correspondences[0]: the anchors cross",
        ),
        (
            lambda: ShapeKeys([0, 1], [Shape(SQUARE, True)] * 2, [[[0, 0], [1, 1]]], count=1),
            "count: expected at least 3 points",
        ),
        (
            lambda: ShapeKeys([0], [Shape(SQUARE)]).at([math.nan]),
            "frames: expected finite numbers",
        ),
    ],
)
def test_bad_input_is_refused_naming_the_place(call, message):
    with pytest.raises(ValueError) as error:
        call()
    assert message in str(error.value)


def test_the_fast_cosine_and_sine_agree_with_numpy():
    from core.shape import _cos_sin

    angles = np.concatenate(
        [np.linspace(-60, 60, 200_001), [0.0, math.pi, -math.pi, math.pi / 2, 1e-300, 1e3]]
    )
    cos, sin = _cos_sin(angles)
    scale = 1.0 + np.abs(angles)
    assert np.max(np.abs(cos - np.cos(angles)) / scale) < 2e-15
    assert np.max(np.abs(sin - np.sin(angles)) / scale) < 2e-15


def test_a_long_intrinsic_evaluation_is_done_in_blocks_like_a_short_one():
    angles = np.linspace(0, 2 * np.pi, 300, endpoint=False)
    wavy = [
        Shape(np.c_[(1 + 0.2 * np.sin(k * angles)) * np.cos(angles), np.sin(angles)], True)
        for k in (3, 5)
    ]
    keys = ShapeKeys([0, 1], wavy, None, "intrinsic")
    u = np.linspace(0, 1, 301)
    every = keys.at_parameter(u)
    one_by_one = np.array([keys.at_parameter(x) for x in u[::25]])
    assert np.allclose(every[::25], one_by_one, atol=1e-12)
    shuffled = np.random.default_rng(1).permutation(len(u))
    assert np.allclose(keys.at_parameter(u[shuffled]), every[shuffled], atol=1e-12)


def test_intrinsic_ignores_the_direction_of_an_edge_of_no_length():
    # A repeated point (an edge of length 0 or 1e-21) has no direction: it must not turn the
    # rebuilt outline, so moving the keys (which rounds 1e-21 to 0) moves the in-betweens.
    first = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 1.0]])
    second = np.array([[0.0, 0.0], [0.0, 1e-21], [1.0, 0.0]])
    offset = np.array([0.0, 1.0])
    frames = np.linspace(0, 3, 7)
    plain = ShapeKeys([0, 3], [Shape(first, True), Shape(second, True)], None, "intrinsic")
    moved = ShapeKeys(
        [0, 3], [Shape(first + offset, True), Shape(second + offset, True)], None, "intrinsic"
    )
    assert np.allclose(moved.at(frames), plain.at(frames) + offset, atol=1e-9)
    doubled = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    square = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [2.0, 2.0], [0.0, 2.0]])
    keys = ShapeKeys(
        [0, 1],
        [Shape(doubled, True), Shape(square, True)],
        [[[i, i] for i in range(5)]],
        "intrinsic",
    )
    # two anchors on one spot (points 1 and 2 of the first key) still meet their partners
    assert np.allclose(keys.at(0.0), doubled, atol=1e-12)
    assert np.allclose(keys.at(1.0), square, atol=1e-12)
    for kind in ("linear", "spline"):
        other = ShapeKeys(keys.frames, keys.shapes, keys.correspondences, kind)
        assert np.allclose(other.at([0.0, 1.0]), [doubled, square], atol=1e-12)


@given(st.integers(3, 64), st.floats(1e-3, 1e3))
def test_a_circle_shape_is_a_closed_regular_polygon_on_its_circle(count, radius):
    shape = Shape.circle(count, radius)
    assert shape.closed and shape.count == count and shape.dim == 2
    np.testing.assert_allclose(np.hypot(*shape.points.T), radius, rtol=1e-12)
    edges = np.diff(np.vstack([shape.points, shape.points[:1]]), axis=0)
    chord = 2.0 * radius * math.sin(math.pi / count)  # every edge is one chord of the circle
    np.testing.assert_allclose(np.hypot(*edges.T), chord, rtol=1e-9)
    np.testing.assert_allclose(shape.points[0], [radius, 0.0])
    after = np.roll(edges, -1, axis=0)
    turn = edges[:, 0] * after[:, 1] - edges[:, 1] * after[:, 0]
    assert np.all(turn > 0.0)  # counter-clockwise, convex
    np.testing.assert_allclose(shape.points.mean(axis=0), [0.0, 0.0], atol=1e-12 * radius)


def test_the_default_circle_has_twelve_points_of_radius_one():
    shape = Shape.circle()
    np.testing.assert_allclose(shape.points[3], [0.0, 1.0], atol=1e-15)
    assert shape.count == 12 and shape.length == pytest.approx(24.0 * math.sin(math.pi / 12))


@pytest.mark.parametrize(
    ("count", "radius", "message"),
    [
        (2, 1.0, r"count: expected a whole number of points ≥ 3, got 2"),
        (True, 1.0, r"count: expected a whole number"),
        (12.0, 1.0, r"count: expected a whole number"),
        (12, 0.0, r"radius: expected a radius above 0, got 0.0"),
        (12, -1.0, r"radius: expected a radius above 0"),
        (12, float("nan"), r"radius"),
    ],
)
def test_a_circle_shape_refuses_a_bad_count_or_radius(count, radius, message):
    with pytest.raises(ValueError, match=message):
        Shape.circle(count, radius)
