"""The graph editor's track item: it follows edit records (resampling and repainting only where
they say the curve changed, re-judging continuity only next to the touched keys) and draws what
a fresh item draws; it hit-tests its keys and handles."""

from __future__ import annotations

from typing import Any

import numpy as np
import pyqtgraph as pg
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PySide6.QtCore import QPointF, QRectF
from PySide6.QtWidgets import QApplication

from app.views.graph_editor import items as items_module
from app.views.graph_editor.items import TrackItem, judge_continuity, key_continuity
from core.edits import TrackEdit
from core.handles import EXTRAPOLATIONS
from core.track import Track

INTERPOLATIONS = ["bezier", "bezier", "linear", "constant", "sine-in-out", "back-out"]
TANGENTS = ["auto-clamped", "auto", "natural", "flat", "linear", "free", "aligned"]
RED = "#e5484d"


def _random_track(rng: np.random.Generator, k: int | None = None) -> Track:
    k = int(rng.integers(3, 25)) if k is None else k
    return Track.from_keys(
        np.cumsum(rng.uniform(0.5, 3.0, k)),
        rng.normal(size=k) * 5.0,
        interpolation=rng.choice(INTERPOLATIONS, k).tolist(),
        tangent=rng.choice(TANGENTS[:5], k).tolist(),
        extrapolation=rng.choice(["constant", "linear"], 2).tolist(),
    )


def _random_edit(rng: np.random.Generator, track: Track) -> TrackEdit | None:
    """One edit of any kind (keys moved past their neighbours too); None if it was refused."""
    k = len(track)
    some = sorted({int(i) for i in rng.integers(0, k, int(rng.integers(1, 4)))})
    kind = rng.integers(0, 8)
    try:
        if kind <= 2:
            dframe = float(rng.normal() * (6.0 if kind == 0 else 0.7))
            return track.move_keys(some, dframe, float(rng.normal()))
        if kind == 3:
            return track.insert_key(float(rng.uniform(track.frames[0] - 3, track.frames[-1] + 3)))
        if kind == 4 and k > 3:
            return track.delete_keys(some)
        if kind == 5:
            return track.set_interpolation(some, str(rng.choice(INTERPOLATIONS)))
        if kind == 6:
            i, side = some[0], str(rng.choice(["left", "right"]))
            point = track.frames[i] + rng.normal() * 2.0, track.values[i] + rng.normal() * 3.0
            return track.set_handle(i, side, point)
        if rng.random() < 0.15:
            return track.set_extrapolation(*rng.choice(EXTRAPOLATIONS, 2).tolist())
        return track.set_tangent(some, str(rng.choice(TANGENTS)))
    except ValueError:
        return None


def _new_plot(qtbot, width: int = 800) -> pg.PlotWidget:
    """A shown plot, width × 400 pixels, that ranges only where a test says."""
    widget = pg.PlotWidget()
    qtbot.addWidget(widget)
    widget.resize(width, 400)
    widget.show()
    qtbot.waitExposed(widget)
    widget.getPlotItem().getViewBox().disableAutoRange()
    return widget


@pytest.fixture
def plot(qtbot):
    return _new_plot(qtbot)


def _shown(plot, track: Track, x_range=(-10.0, 60.0), y_range=(-20.0, 20.0)) -> TrackItem:
    box = plot.getPlotItem().getViewBox()
    box.setRange(xRange=x_range, yRange=y_range, padding=0.0)
    item = TrackItem(track, RED)
    box.addItem(item, ignoreBounds=True)
    item.resample()
    return item


def _fresh(plot, track: Track) -> TrackItem:
    """A new item of the same track in the same view, to compare with."""
    item = TrackItem(track, RED)
    box = plot.getPlotItem().getViewBox()
    box.addItem(item, ignoreBounds=True)
    item.resample()
    box.removeItem(item)
    return item


class Updates:
    """Records the rectangles an item asks to repaint (None: all of it)."""

    def __init__(self, item: TrackItem) -> None:
        self.rects: list[QRectF | None] = []
        original = item.update

        def update(*rect):
            self.rects.append(QRectF(*rect) if rect else None)
            original(*rect)

        item.update = update


# --- following records -----------------------------------------------------------------------


def test_after_any_edit_the_item_draws_what_a_fresh_item_draws(plot):
    rng = np.random.default_rng(7)
    for _ in range(12):
        track = _random_track(rng)
        item = _shown(plot, track)
        item.set_selected(frozenset(range(0, len(track), 2)))
        assert item.labels == key_continuity(track)
        for _ in range(15):
            record = _random_edit(rng, track)
            if record is None:
                continue
            item.follow(record)
            fresh = _fresh(plot, track)
            np.testing.assert_array_equal(item.samples[0], fresh.samples[0])
            np.testing.assert_allclose(item.samples[1], fresh.samples[1], rtol=0, atol=1e-9)
            for mine, theirs in zip(item.shaping, track.shaping_handles(), strict=True):
                np.testing.assert_array_equal(mine, theirs)
            if rng.random() < 0.5:  # labels are judged when asked: sometimes after several edits
                assert item.labels == key_continuity(track)
        assert item.labels == key_continuity(track)


def test_slider_steps_then_a_retime_sample_what_a_fresh_item_samples(plot):
    """Value edits of the same keys again and again (a slider's steps: which samples are keys
    is remembered from the last step), then edits of other spans and of key frames: the
    samples are always a fresh item's (a remembered answer of other frames is never used)."""
    frames = np.arange(0.0, 50.0, 2.0)
    track = Track.from_keys(frames, np.cos(frames))
    item = _shown(plot, track)
    rows = np.arange(3, 20)
    edits = [lambda f=f: track.set_keys(rows, values=np.cos(frames[rows] * f)) for f in (1, 2, 3)]
    edits.append(lambda: track.move_keys([10], 0.5, 0.0))  # key frames change, not their count
    # The same span as the steps before the move: the same range of (other) sample frames.
    edits.extend(lambda f=f: track.set_keys(rows, values=np.cos(frames[rows] * f)) for f in (4, 5))
    edits.append(lambda: track.set_keys([7], values=[4.0]))  # a narrower span
    for edit in edits:
        item.follow(edit())
        fresh = _fresh(plot, track)
        np.testing.assert_array_equal(item.samples[0], fresh.samples[0])
        np.testing.assert_allclose(item.samples[1], fresh.samples[1], rtol=0, atol=1e-9)
        at = np.searchsorted(item.samples[0], track.frames)
        np.testing.assert_array_equal(item.samples[1][at], track.values)  # keys: their values


@settings(deadline=None, max_examples=80)
@given(st.integers(0, 40), st.integers(0, 2**32 - 1))
def test_labels_still_judged_after_an_edit_in_place_are_those_the_general_rule_keeps(k, seed):
    """An edit that kept every key in place (no index map stored) keeps the labels the rule
    for any edit keeps when given that map spelled out as the identity."""
    import dataclasses

    from core.edits import TrackEdit

    rng = np.random.default_rng(seed)
    judged = rng.random(k) < 0.7
    touched = np.flatnonzero(rng.random(k) < 0.2)
    record = TrackEdit.make(None, k, changed=touched, span=(0.0, 1.0))
    spelled = dataclasses.replace(record, mapping=np.arange(k, dtype=np.intp))
    np.testing.assert_array_equal(
        items_module._still_judged(record, judged), items_module._still_judged(spelled, judged)
    )


def test_a_partial_repaint_paints_what_a_full_repaint_paints(qtbot, plot):
    rng = np.random.default_rng(3)
    track = _random_track(rng, 40)
    item = _shown(plot, track, x_range=(-5.0, track.frames[-1] + 5.0))
    item.set_selected(frozenset({3, 10, 20, 31}))
    viewport = plot.viewport()
    for _ in range(2):  # paint once and let the axes size themselves to their labels
        viewport.grab()
        QApplication.processEvents()
    for _ in range(25):
        record = _random_edit(rng, track)
        if record is None:
            continue
        item.follow(record)
        item.set_selected(record.remap(item.selected))  # as the Document's selection follows
        QApplication.processEvents()
        partial = viewport.grab().toImage()
        item.update()
        QApplication.processEvents()
        full = viewport.grab().toImage()
        a = np.array(partial.constBits(), dtype=np.int16)
        b = np.array(full.constBits(), dtype=np.int16)
        assert np.abs(a - b).max() <= 4  # the edge column of a repaint may blend a shade apart


def test_a_key_edit_resamples_and_repaints_only_a_strip_around_its_span(plot):
    frames = np.arange(1.0, 201.0)
    track = Track.from_keys(frames, np.sin(frames / 9.0))
    item = _shown(plot, track, x_range=(0.0, 201.0), y_range=(-2.0, 2.0))
    item.set_selected(frozenset({99}))
    before = item.samples[1].copy()
    updates = Updates(item)
    record = track.move_keys([99], 0.0, 0.4)
    lo, hi = record.span
    assert lo >= 98.0 and hi <= 102.0  # the key's segments and its neighbours' (auto handles)
    item.follow(record)
    frames_now, values_now = item.samples
    changed = frames_now[values_now != before]
    assert changed.min() >= lo and changed.max() <= hi
    np.testing.assert_allclose(values_now, track.evaluate(frames_now), atol=1e-12)
    [rect] = updates.rects
    per_pixel = 201.0 / plot.getPlotItem().getViewBox().width()
    # the span, widened by the keys' and handles' reach (within it here) and a few pixels
    assert lo - 10 * per_pixel <= rect.left() <= lo and hi <= rect.right() <= hi + 10 * per_pixel


def test_a_handle_is_repainted_where_it_was_and_where_it_is(plot):
    frames = [0.0, 20.0, 40.0, 60.0, 80.0, 100.0]
    track = Track.from_keys(frames, np.zeros(6), tangent="free")
    item = _shown(plot, track, x_range=(0.0, 1000.0), y_range=(-5.0, 5.0))  # no badges
    item.set_selected(frozenset({2}))
    item.follow(track.set_handle(2, "right", (59.0, 1.0)))
    item.follow(track.move_keys([3], -17.0, 0.0))  # the neighbour comes closer than the handle
    assert track.right_handles[2].tolist() == [59.0, 1.0] and track.frames[3] == 43.0
    updates = Updates(item)
    record = track.set_handle(2, "right", (42.0, 1.0))
    assert record.span == (20.0, 43.0)  # the curve changed up to the neighbour only
    item.follow(record)
    [rect] = updates.rects
    per_pixel = 1000.0 / plot.getPlotItem().getViewBox().width()
    assert 59.0 + 10 * per_pixel < 80.0  # the old dot lies well outside the span's strip
    assert rect.right() >= 59.0  # and is repainted too
    assert rect.left() >= 20.0 - 10 * per_pixel and rect.right() <= 59.0 + 10 * per_pixel


def test_an_edit_that_changes_no_value_repaints_nothing(plot):
    track = Track.from_keys([0.0, 10.0, 20.0], [0.0, 4.0, 0.0], interpolation="linear")
    item = _shown(plot, track)
    samples = item.samples
    updates = Updates(item)
    record = track.set_tangent([1], "flat")  # a linear segment's handles shape nothing
    if record.span is not None:
        pytest.fail(f"expected a record changing no value, got {record}")
    item.follow(record)
    assert updates.rects == []
    assert item.samples[0] is samples[0] and item.samples[1] is samples[1]


def test_badges_showing_repaint_the_whole_item(plot):
    track = Track.from_keys([0.0, 10.0, 20.0, 30.0], [0.0, 4.0, 0.0, 4.0])
    item = _shown(plot, track, x_range=(-5.0, 35.0))
    updates = Updates(item)
    item.follow(track.move_keys([1], 0.0, 1.0))
    assert updates.rects == [None]


def test_a_record_of_another_key_count_is_refused(plot):
    track = Track.from_keys([0.0, 10.0, 20.0], [0.0, 4.0, 0.0])
    item = _shown(plot, track)
    with pytest.raises(ValueError, match="record: describes 4 keys, the track has 3"):
        item.follow(TrackEdit.replaced(3, 4))


def test_a_new_track_object_is_drawn_from_the_record(plot):
    track = Track.from_keys([0.0, 10.0, 20.0], [0.0, 4.0, 0.0])
    item = _shown(plot, track)
    other = Track.from_keys([0.0, 5.0, 10.0, 20.0], [1.0, 2.0, 3.0, -1.0])
    item.follow(TrackEdit.replaced(3, 4), other)
    assert item.track is other
    fresh = _fresh(plot, other)
    np.testing.assert_allclose(item.samples[1], fresh.samples[1], rtol=0, atol=1e-12)
    assert item.labels == key_continuity(other)


# --- continuity ------------------------------------------------------------------------------


def test_continuity_is_judged_again_only_next_to_the_touched_keys(plot, monkeypatch):
    frames = np.arange(1.0, 201.0)
    track = Track.from_keys(frames, np.sin(frames / 9.0))
    item = _shown(plot, track, x_range=(0.0, 201.0), y_range=(-2.0, 2.0))
    assert item.labels == key_continuity(track)
    judged: list[int] = []
    classify = items_module.classify_joints

    def counting(left, right, **options):
        judged.append(len(left))
        return classify(left, right, **options)

    monkeypatch.setattr(items_module, "classify_joints", counting)
    record = track.move_keys([84], 0.0, 0.1)  # sin(85 / 9) ≈ 0: the curve's size is kept
    item.follow(record)
    assert item.labels == key_continuity(track)
    assert record.touched.tolist() == [83, 84, 85]
    assert judged[0] <= 5  # joints 82…86 of 198, then key_continuity's own full pass


def test_continuity_follows_inserted_deleted_and_reordered_keys(plot):
    track = Track.from_keys(
        [0.0, 5.0, 10.0, 15.0, 20.0, 25.0],
        [0.0, 3.0, -1.0, 2.0, 0.0, 1.0],
        tangent="free",
        interpolation=["bezier", "linear", "bezier", "constant", "bezier", "bezier"],
    )
    item = _shown(plot, track)
    assert item.labels == key_continuity(track)
    for edit in (
        lambda: track.move_keys([1], 11.0, 0.0),  # past two neighbours, free handles kept
        lambda: track.delete_keys([2]),
        lambda: track.insert_key(24.0),
        lambda: track.delete_keys([len(track) - 1]),
    ):
        item.follow(edit())
        assert item.labels == key_continuity(track)


def test_continuity_of_straight_lines_and_a_kink_and_a_step():
    straight = Track.from_keys([0.0, 1.0, 3.0], [0.0, 1.0, 3.0], interpolation="linear")
    assert key_continuity(straight) == ["", "C2", ""]
    kink = Track.from_keys([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], interpolation="linear")
    assert key_continuity(kink) == ["", "C0", ""]
    step = Track.from_keys([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], interpolation="constant")
    assert key_continuity(step) == ["", "none", ""]


def test_judging_some_joints_again_equals_judging_all():
    rng = np.random.default_rng(11)
    for _ in range(100):
        track = _random_track(rng)
        labels, scale = judge_continuity(track)
        k = len(track)
        i = int(rng.integers(0, k))
        track.move_keys([i], 0.0, float(rng.normal()) * 0.1)
        near = np.arange(i - 2, i + 3)
        assert judge_continuity(track, labels, near, scale)[0] == key_continuity(track)


# --- hit-testing -----------------------------------------------------------------------------


def test_hits_pick_the_nearest_key_or_selected_handle_within_the_radius(plot):
    track = Track.from_keys([0.0, 10.0, 20.0], [0.0, 4.0, 0.0])
    item = _shown(plot, track)
    box = plot.getPlotItem().getViewBox()

    def at(frame: float, value: float, dx: float = 0.0) -> QPointF:
        return box.mapViewToScene(QPointF(frame, value)) + QPointF(dx, 0.0)

    hit = item.hit(at(10.0, 4.0, 3.0))
    assert (hit.kind, hit.index, hit.side) == ("key", 1, None) and hit.distance == pytest.approx(3)
    assert item.hit(at(10.0, 4.0, 9.0)) is None
    handle = track.right_handles[1]
    assert item.hit(at(*handle)) is None  # an unselected key shows no handles
    item.set_selected(frozenset({1}))
    hit = item.hit(at(*handle))
    assert (hit.kind, hit.index, hit.side) == ("handle", 1, "right")
    assert item.curve_distance(at(5.0, float(track.evaluate(5.0)))) == pytest.approx(0, abs=1e-6)


def test_keys_in_a_box_of_frames_and_values(plot):
    track = Track.from_keys([0.0, 10.0, 20.0], [0.0, 4.0, 0.0])
    item = _shown(plot, track)
    assert item.keys_in(QRectF(QPointF(9.0, 5.0), QPointF(21.0, -1.0))) == {1, 2}
    assert item.keys_in(QRectF(QPointF(10.0, 4.0), QPointF(0.0, 0.0))) == {0, 1}  # edges in
    assert item.keys_in(QRectF(QPointF(1.0, 1.0), QPointF(9.0, 3.0))) == frozenset()


@settings(deadline=None, max_examples=60)
@given(
    st.integers(8, 3000),
    st.floats(0.01, 3.0),
    st.booleans(),
    st.integers(0, 2**32 - 1),
)
def test_the_column_envelope_keeps_each_pixel_columns_first_lowest_highest_and_last(
    count, spacing, backwards, seed
):
    """M4: at most four points per device pixel column, in the polyline's order, with the
    column's first, last, lowest and highest points (so the same pixels are lit)."""
    rng = np.random.default_rng(seed)
    x = 3.7 + np.cumsum(rng.uniform(0.0, 2.0 * spacing, count))
    if backwards:
        x = x[::-1].copy()
    y = rng.normal(size=count) * 100.0
    ex, ey = items_module.column_envelope(x, y)
    columns = np.floor(x)
    if count <= 4 * (np.ptp(columns) + 1):
        assert ex is x and ey is y  # sparse enough: drawn as it is
        return
    kept = np.flatnonzero(np.isin(x, ex) & np.isin(y, ey))
    assert kept.size == ex.size and np.all(np.diff(kept) > 0)  # a subsequence, in order
    for column in np.unique(columns):
        mine = np.flatnonzero(columns == column)
        theirs = np.floor(ex) == column
        assert theirs.sum() <= 4
        assert {mine[0], mine[-1]} <= set(kept)
        assert ey[theirs].min() == y[mine].min() and ey[theirs].max() == y[mine].max()


@settings(deadline=None, max_examples=60)
@given(st.integers(8, 3000), st.floats(0.01, 3.0), st.integers(0, 4), st.integers(0, 2**32 - 1))
def test_the_column_envelope_keeps_the_points_a_sort_by_column_and_value_picks(
    count, spacing, levels, seed
):
    """The envelope keeps, per column, exactly the points a stable sort by (column, value)
    puts first and last (the first of tied lowest points, the last of tied highest), with or
    without NaN values: the same polyline whichever way it is computed."""
    rng = np.random.default_rng(seed)
    x = 3.7 + np.cumsum(rng.uniform(0.0, 2.0 * spacing, count))
    y = rng.normal(size=count) * 100.0
    if levels:
        y = np.round(y / 100.0 * levels)  # many ties
    if seed % 5 == 0:
        y[rng.integers(0, count, 3)] = np.nan
    ex, ey = items_module.column_envelope(x, y)
    columns = np.floor(x)
    starts = np.flatnonzero(np.diff(columns, prepend=-np.inf))
    if count <= 4 * (np.ptp(columns) + 1):
        return
    counts = np.diff(np.append(starts, count))
    order = np.lexsort((y, np.repeat(np.arange(starts.size), counts)))
    ends = starts + counts - 1
    keep = np.unique(np.concatenate([starts, order[starts], order[ends], ends]))
    np.testing.assert_array_equal(ex, x[keep])
    np.testing.assert_array_equal(ey, y[keep])


@settings(deadline=None, max_examples=60)
@given(st.integers(0, 5000), st.floats(0.0, 60.0), st.integers(0, 2**32 - 1))
def test_handle_dots_merge_to_the_whole_pixels_they_round_to_in_row_order(count, spread, seed):
    """Dots inside the device and its margin are kept as they are when few, and when many
    are the distinct whole pixels they round to, row by row (the order they are stamped)."""
    rng = np.random.default_rng(seed)
    width, height = 300.0, 200.0
    x = rng.uniform(-spread, width + spread, count)
    y = rng.uniform(-spread, height + spread, count)
    cx, cy = items_module._one_per_pixel(x, y, width, height)
    margin = 2.0 * items_module.HANDLE_RADIUS + 2.0
    inside = (x > -margin) & (x < width + margin) & (y > -margin) & (y < height + margin)
    if inside.sum() < 256:
        np.testing.assert_array_equal(cx, x[inside])
        np.testing.assert_array_equal(cy, y[inside])
        return
    cells = np.unique(np.column_stack([np.round(y[inside]), np.round(x[inside])]), axis=0)
    np.testing.assert_array_equal(cy, cells[:, 0])
    np.testing.assert_array_equal(cx, cells[:, 1])


@settings(deadline=None, max_examples=40)
@given(st.integers(0, 3000), st.floats(0.05, 4.0), st.integers(0, 2**32 - 1))
def test_dense_handle_lines_are_split_into_slanted_and_upright_ones_in_order(count, slant, seed):
    """Handle lines: kept as they are unless many nearly upright ones share pixel columns;
    then those are drawn through their column's pixel centre (ends held near the device)
    and the slanted ones as they are, each kind in the order given."""
    rng = np.random.default_rng(seed)
    x0 = np.sort(rng.uniform(0.0, 100.0, count))
    x1 = x0 + rng.normal(size=count) * slant
    y0, y1 = rng.uniform(-50.0, 250.0, (2, count))
    slanted, upright = (
        np.column_stack(k) for k in items_module._dense_lines(x0, y0, x1, y1, 200.0)
    )
    lines = np.column_stack([x0, y0, x1, y1])
    near = np.abs(x1 - x0) < 1.0
    columns = np.floor(0.5 * (x0[near] + x1[near])) + 0.5
    if columns.size < 256 or columns.size <= 2.0 * (np.ptp(columns) + 1.0):
        np.testing.assert_array_equal(slanted, lines)
        assert upright.shape == (0, 4)
        return
    np.testing.assert_array_equal(slanted, lines[~near])
    margin = 2.0 * items_module.HANDLE_RADIUS + 2.0
    ends = np.clip(lines[near][:, [1, 3]], -margin, 200.0 + margin)
    np.testing.assert_array_equal(
        upright, np.column_stack([columns, ends[:, 0], columns, ends[:, 1]])
    )


def test_keys_denser_than_a_pixel_cover_their_whole_band_not_its_edges_alone(qtbot):
    """20,000 keys of noise seen whole: every pixel column's bar spans its lowest to highest key
    (the bars' outlines once painted the background over their neighbours, leaving the middle
    of the band empty)."""
    from PySide6.QtGui import QColor

    from app.theme import BACKGROUND
    from core.scene import Scene, SceneObject
    from tests.app._gui import shown_graph_editor

    frames = np.arange(20_000, dtype=float)
    values = np.random.default_rng(4).normal(size=frames.size)
    scene = Scene(24.0, (0.0, 19_999.0), [SceneObject("dancer", tracks={
        "x": Track.from_keys(frames, values)})])  # fmt: skip
    editor = shown_graph_editor(qtbot, scene, "dancer")
    image = editor.plot.grab().toImage()
    background = QColor(BACKGROUND)
    box = editor.view_box
    for frame in (5_000.0, 10_000.0, 15_000.0):
        point = editor.plot.mapFromScene(box.mapViewToScene(pg.Point(frame, 0.0)))
        pixel = image.pixelColor(point.x(), point.y())
        assert pixel.lightness() > background.lightness() + 40, (frame, pixel.name())


# --- dense handles -----------------------------------------------------------------------------


@settings(deadline=None, max_examples=40)
@given(st.lists(st.tuples(st.integers(2, 40), st.floats(3.0, 44.0), st.floats(3.0, 44.0),
                          st.integers(0, 47)), min_size=1, max_size=30))  # fmt: skip
def test_an_upright_unsmoothed_line_lights_only_the_rows_its_ends_floor_to(qapp, lines):
    """The raster rule ``_under_own_dots`` relies on: a cosmetic line drawn without
    antialiasing through a pixel column's centre, its ends three pixels or more from the
    image's edges (and from a clip's, which an upright clip edge cannot cut), lights that
    column only, between the rows its ends round down to, either way up."""
    from PySide6.QtCore import QLineF, QRect
    from PySide6.QtGui import QColor, QImage, QPainter, QPen

    for column, y0, y1, cut in lines:
        image = QImage(48, 48, QImage.Format.Format_ARGB32_Premultiplied)
        image.fill(0)
        painter = QPainter(image)
        if cut % 2:
            painter.setClipRect(QRect(cut, 0, 48 - cut, 48))  # an upright clip edge
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, False)
        pen = QPen(QColor("white"), 1.0)
        pen.setCosmetic(True)
        painter.setPen(pen)
        painter.drawLines([QLineF(column + 0.5, y0, column + 0.5, y1)])
        painter.end()
        alpha = np.frombuffer(image.constBits(), dtype=np.uint8).reshape(48, 48, 4)[..., 3]
        rows, columns = np.nonzero(alpha)
        assert np.all(columns == column)
        if cut % 2 and column < cut:
            assert rows.size == 0
        assert np.all(rows >= np.floor(min(y0, y1))) and np.all(rows <= np.floor(max(y0, y1)))


def test_a_dot_picture_is_found_opaque_at_its_core_only_if_it_is(qapp):
    from PySide6.QtGui import QColor, QPainter, QPixmap

    from app.theme import SELECTION, TEXT

    item = TrackItem(Track.from_keys([0.0, 1.0], [0.0, 1.0]), RED)
    probe = QPixmap(4, 4)
    painter = QPainter(probe)
    for colour in (TEXT, SELECTION):
        assert items_module._opaque_core(items_module._dot(colour, painter), item._stamp)
    painter.end()
    faint = QPixmap(9, 9)
    faint.fill(QColor(255, 255, 255, 200))
    assert not items_module._opaque_core(faint, item._stamp)


def test_stamps_after_other_pictures_and_counts_draw_what_a_fresh_item_draws(qapp):
    """The stamps' buffer keeps each picture's columns between calls: stamping after another
    picture (another size or pixel ratio) or more points than before draws, bit for bit, what
    a fresh item stamping them alone draws."""
    from PySide6.QtGui import QColor, QImage, QPainter, QPixmap

    def picture(side: int, ratio: float, colour: str) -> QPixmap:
        found = QPixmap(side, side)
        found.setDevicePixelRatio(ratio)
        found.fill(QColor(colour))
        return found

    def stamped(item: TrackItem, dots: QPixmap, count: int) -> np.ndarray:
        image = QImage(120, 90, QImage.Format.Format_ARGB32_Premultiplied)
        image.fill(0)
        painter = QPainter(image)
        rng = np.random.default_rng(count)
        item._stamp(painter, dots, rng.uniform(5, 115, count), rng.uniform(5, 85, count))
        painter.end()
        return np.frombuffer(image.constBits(), dtype=np.uint8).copy()

    def track_item() -> TrackItem:
        return TrackItem(Track.from_keys([0.0, 1.0], [0.0, 1.0]), RED)

    kept = track_item()
    small, large, fine = picture(5, 1.0, RED), picture(9, 1.0, "#30a46c"), picture(9, 2.0, RED)
    for dots, count in [
        (large, 40),
        (small, 10),
        (small, 60),
        (large, 30),
        (fine, 20),
        (large, 50),
    ]:
        assert np.array_equal(stamped(kept, dots, count), stamped(track_item(), dots, count))


def _dense_selection_shown(qtbot, track: Track) -> tuple[pg.PlotWidget, TrackItem]:
    """A plot showing the whole of ``track`` with every key selected, laid out and painted."""
    widget = _new_plot(qtbot, 700)
    item = _shown(widget, track, x_range=(-50.0, 10_050.0), y_range=(-2.0, 2.0))
    item.set_selected(frozenset(range(len(track))))
    for _ in range(2):  # laid out, the axes sized to their labels
        widget.grab()
        QApplication.processEvents()
    return widget, item


def _painted(widget: pg.PlotWidget, item: TrackItem, fill: int, clip: Any = None) -> np.ndarray:
    """The item alone painted onto an image of the plot's size filled with ``fill`` (ARGB),
    through ``clip`` if given: (height, width, 4) bytes."""
    from PySide6.QtGui import QImage, QPainter
    from PySide6.QtWidgets import QStyleOptionGraphicsItem

    image = QImage(widget.viewport().size(), QImage.Format.Format_ARGB32_Premultiplied)
    image.fill(fill)
    painter = QPainter(image)
    if clip is not None:
        painter.setClipRect(clip)
    painter.setTransform(item.deviceTransform(widget.viewportTransform()))
    option = QStyleOptionGraphicsItem()
    option.exposedRect = item.boundingRect()
    item.paint(painter, option)
    painter.end()
    bits = np.frombuffer(image.constBits(), dtype=np.uint8)
    return bits.reshape(image.height(), image.width(), 4).copy()


def test_handle_lines_left_out_under_their_dots_change_no_pixel(qtbot, monkeypatch):
    """10,000 selected keys seen whole: most upright handle lines lie under their own
    handle's dot and are not drawn; the picture is bit for bit the one with every line, also
    when a clip's edges cross the band of handles (a part of the plot painted)."""
    from PySide6.QtCore import QRect

    frames = np.arange(10_000.0)
    track = Track.from_keys(frames, np.sin(frames / 30.0) + 0.3 * np.sin(frames / 7.0))
    widget, item = _dense_selection_shown(qtbot, track)

    def picture(clip: QRect | None) -> np.ndarray:
        return _painted(widget, item, 0xFF202020, clip)

    drawn = []
    visible = TrackItem._visible_upright

    def counted(self, painter, upright, *rest):
        out = visible(self, painter, upright, *rest)
        drawn.append((upright[0].size, out[0].size))
        return out

    height = widget.viewport().height()
    for clip in (None, QRect(40, height // 3, 500, height // 3)):
        monkeypatch.setattr(TrackItem, "_visible_upright", counted)
        fewer = picture(clip)
        every, left = drawn[-1]
        assert left < 0.8 * every  # most are left out
        monkeypatch.setattr(TrackItem, "_visible_upright", lambda self, p, upright, *a: upright)
        np.testing.assert_array_equal(fewer, picture(clip))


def test_dense_selected_handles_light_the_pixels_drawing_each_one_lights(qtbot, monkeypatch):
    """10,000 selected keys of a wavy curve seen whole: their handle lines drawn upright through
    pixel centres and their dots one per pixel hit draw (to a pixel) the picture of every line
    and dot drawn as it is."""

    frames = np.arange(10_000.0)
    track = Track.from_keys(frames, np.sin(frames / 30.0) + 0.5 * np.sin(frames / 2.3))
    widget, item = _dense_selection_shown(qtbot, track)

    def picture() -> np.ndarray:
        return _painted(widget, item, 0)[..., 3] > 0

    merged = []
    original = items_module._dense_lines
    monkeypatch.setattr(
        items_module, "_dense_lines", lambda *a: merged.append(original(*a)) or merged[-1]
    )
    # The key squares cover most of the handles: left out, so that lines and dots are seen.
    monkeypatch.setattr(TrackItem, "_draw_squares", lambda *a: None)
    stamp = TrackItem._stamp
    shown = {}
    for exact in (False, True):
        if exact:
            monkeypatch.setattr(items_module, "_DENSE_LEAST", 10**9)
            monkeypatch.setattr(items_module, "_one_per_pixel", lambda x, y, w, h: (x, y))
        monkeypatch.setattr(TrackItem, "_stamp", lambda *a: None)
        lines = picture()
        monkeypatch.setattr(TrackItem, "_stamp", stamp)
        shown[exact] = (lines, picture())
        if not exact:
            assert merged and merged[-1][1][0].size > len(track)  # drawn upright

    def widened(mask: np.ndarray) -> np.ndarray:  # a pixel's row neighbours count as it
        out = mask.copy()
        out[:, 1:] |= mask[:, :-1]
        out[:, :-1] |= mask[:, 1:]
        return out

    for dense, exact in zip(shown[False], shown[True], strict=True):
        assert exact.sum() > 10_000
        # Every pixel either lights has one the other lights within a pixel across (a line's
        # antialiased fringe at a fraction of a pixel, a dot's centre rounded to a pixel).
        assert np.count_nonzero(dense & ~widened(exact)) < 0.002 * dense.sum()
        assert np.count_nonzero(exact & ~widened(dense)) < 0.002 * exact.sum()
