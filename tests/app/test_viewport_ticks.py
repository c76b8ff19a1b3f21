"""The selected timed path's frame ticks in the 3-D viewport, drawn and dragged with real mouse
and key events (issue 13 §3).

Oracles: the scene's own evaluation (each drawn tick is the projection of the object's world
position at its frame; after a drag the object is under the pointer at the dragged frame), the
path's arc length (the object moved further along), the undo stack, and the timing before the
drag (undo and Esc give it back exactly).
"""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, Qt

from app.document import Document
from app.pose_edit import moved_rest
from app.views import gizmo
from app.views.drag import watch_drags
from app.views.viewport import TICK_RADIUS, Viewport
from core.paths import make_path
from core.scene import Scene, SceneObject
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming
from core.track import Track
from tests.app._gui import send_mouse
from tests.app.test_viewport import _show as show_viewport
from tests.app.test_viewport import _wheel

LEFT = Qt.MouseButton.LeftButton
RIGHT = Qt.MouseButton.RightButton
NONE = Qt.MouseButton.NoButton
NO_KEYS = Qt.KeyboardModifier.NoModifier
GROUND = [[-9.0, 0.0, 3.0], [-4.0, 0.0, -2.0], [0.0, 0.0, -2.5], [4.0, 0.0, -2.0], [9.0, 0.0, 3.0]]
HIGH = [[-8.0, 0.0, 6.0], [-2.0, 1.0, 8.0], [3.0, 0.0, 7.0], [8.0, 1.0, 9.0]]


@pytest.fixture
def document():
    ground = make_path("catmull-rom", GROUND)
    high = make_path("catmull-rom", HIGH)
    cart = make_path("linear", [[-6.0, 0.0, -7.0], [0.0, 0.0, -8.0], [6.0, 0.0, -7.0]])
    track = Track.from_keys([1.0, 20.0, 48.0], [0.0, 0.3, 1.0], tangent="auto-clamped")
    scene = Scene(
        frame_range=(1.0, 48.0),
        objects=[
            SceneObject(
                "glider",
                position=PathMotion(ground, EaseTiming("sine_cruise", 1, 48, k1=0.3, k2=0.7)),
            ),
            SceneObject("stand"),
            SceneObject("balloon", parent="stand", position=PathMotion(high, TrackTiming(track))),
            SceneObject("cart", position=PathMotion(cart, PairTiming(cart, [1, 20, 48]))),
        ],
    )
    doc = Document(scene)
    doc.apply_edit("Move 'stand'", "stand", lambda o: moved_rest(o, np.array([0.0, 2.0, 0.0])))
    doc.undo_stack.clear()
    doc.set_selected_object("glider")
    return doc


def _show(qtbot, document) -> Viewport:
    viewport = show_viewport(qtbot, document)
    qtbot.waitUntil(lambda: viewport.drawn_ticks is not None)
    return viewport


def _repaint(viewport: Viewport) -> None:
    viewport.repaint()


def _point(xy) -> QPoint:
    return QPoint(round(float(xy[0])), round(float(xy[1])))


def _press(viewport, at, button=LEFT) -> None:
    send_mouse(viewport, QEvent.Type.MouseButtonPress, _point(at), button, button, NO_KEYS)


def _moves(viewport, start, end, steps=6) -> None:
    for t in np.linspace(0.0, 1.0, steps + 1)[1:]:
        at = np.asarray(start, dtype=float) + t * (np.asarray(end) - np.asarray(start))
        send_mouse(viewport, QEvent.Type.MouseMove, _point(at), NONE, LEFT, NO_KEYS)
        _repaint(viewport)


def _release(viewport, at) -> None:
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, _point(at), LEFT, NONE, NO_KEYS)


def _world(document, name: str, frame: float) -> np.ndarray:
    return np.asarray(document.scene.evaluate(frame)[name][0])


def _path_pixel(viewport, document, name: str, fraction: float) -> np.ndarray:
    """The pixel of the point ``fraction`` of the way along the object's path (its parent's
    pose at frame 1)."""
    obj = document.scene.objects[name]
    motion = obj.position
    local = np.asarray(motion.path.evaluate(motion.table.u_at_length(fraction * motion.length)))
    if obj.parent is not None:
        local = local + _world(document, obj.parent, 1.0)
    return viewport.project(local)[0]


def _clear_frame(viewport, candidates) -> float:
    """The first candidate frame with a drawn tick (dense ticks are thinned) whose pixel (where
    ``_press`` presses) is off the gizmo and which is over 3 px from the ticks of frames 5 or
    more away (a press there takes this tick)."""
    ticks = viewport.drawn_ticks
    for frame in candidates:
        drawn = np.flatnonzero(ticks.frames == frame)
        if drawn.size == 0:
            continue
        index = int(drawn[0])
        centre = ticks.centres[index]
        far = np.abs(ticks.frames - frame) >= 5
        gap = np.hypot(*(ticks.centres[far] - centre).T).min()
        pixel = _point(centre)
        off_gizmo = gizmo.hit_handle(viewport.drawn_gizmo, (pixel.x(), pixel.y())) is None
        if off_gizmo and gap > 3.0:
            return float(frame)
    raise AssertionError("no frame clear of the gizmo")


def _tick(viewport, frame: float) -> np.ndarray:
    ticks = viewport.drawn_ticks
    return ticks.centres[int(np.flatnonzero(ticks.frames == frame)[0])]


def test_the_selected_timed_paths_ticks_are_where_the_object_is_at_each_frame(qtbot, document):
    viewport = _show(qtbot, document)
    ticks = viewport.drawn_ticks
    assert ticks.name == "glider"
    np.testing.assert_array_equal(ticks.frames, np.arange(1.0, 49.0))
    expected = np.array([viewport.project(_world(document, "glider", f))[0] for f in ticks.frames])
    np.testing.assert_allclose(ticks.centres, expected, atol=1e-6)
    # the ease's ends are slow, its cruise fast: the colours say so
    assert ticks.bins[0] < ticks.bins[24] and ticks.bins[-1] < ticks.bins[24]
    # playback with a still view draws the ticks placed once; a new timing places them again
    document.set_current_frame(20.0)
    _repaint(viewport)
    assert viewport.drawn_ticks is ticks
    document.apply_edit(
        "Retime", "glider", lambda o: o.set_timing(EaseTiming("sine_cruise", 1, 48, k1=0.1, k2=0.9))
    )
    _repaint(viewport)
    assert viewport.drawn_ticks is not ticks
    expected = np.array([viewport.project(_world(document, "glider", f))[0] for f in ticks.frames])
    np.testing.assert_allclose(viewport.drawn_ticks.centres, expected, atol=1e-6)
    # a child's ticks are carried by its parent; only the selected object's are drawn
    document.set_selected_object("balloon")
    _repaint(viewport)
    ticks = viewport.drawn_ticks
    assert ticks.name == "balloon"
    expected = np.array([viewport.project(_world(document, "balloon", f))[0] for f in ticks.frames])
    np.testing.assert_allclose(ticks.centres, expected, atol=1e-6)
    document.set_selected_object("stand")  # placed, not timed along a path
    _repaint(viewport)
    assert viewport.drawn_ticks is None


def test_dragging_a_tick_retimes_that_frame_keeping_the_ease_in_one_undo_step(qtbot, document):
    viewport = _show(qtbot, document)
    motion = document.scene.objects["glider"].position
    frame = _clear_frame(viewport, range(30, 44, 3))
    here = float(motion.distance(frame)) / motion.length
    start = _tick(viewport, frame)
    end = _path_pixel(viewport, document, "glider", here + 0.06)
    before = viewport.drawn_ticks.centres.copy()
    told = []
    unwatch = watch_drags(lambda drag, _modifiers: told.append(drag))
    try:
        _press(viewport, start)
        _moves(viewport, start, end)
        live = document.scene.objects["glider"].position
        assert live.timing != motion.timing  # live: the timing follows the pointer
        assert viewport.retimed_frame == frame
        assert not np.allclose(viewport.drawn_ticks.centres, before)  # the ticks follow
        viewport.grab().save("/tmp/shots/viewport_retime_live.png")
        _release(viewport, end)
    finally:
        unwatch()
    assert told and told[0] is not None and told[-1] is None  # the status bar's drag hint
    after = document.scene.objects["glider"].position
    assert document.undo_stack.count() == 1
    assert document.undo_stack.undoText() == f"Retime frame {frame:g}"
    assert isinstance(after.timing, EaseTiming) and after.timing.kind == "sine_cruise"
    assert after.timing.frame_range == (1.0, 48.0)
    dropped = viewport.project(_world(document, "glider", frame))[0] - end
    assert np.hypot(*dropped) <= 2.0  # the object is where the tick was dropped, at that frame
    assert float(after.distance(frame)) / after.length > here + 0.05
    _repaint(viewport)
    np.testing.assert_allclose(_tick(viewport, frame), end, atol=2.0)
    assert viewport.retimed_frame is None
    document.undo()
    assert document.scene.objects["glider"].position.timing == motion.timing


def test_a_tick_drag_on_a_distance_time_track_adds_its_key_at_that_frame(qtbot, document):
    document.set_selected_object("balloon")
    viewport = _show(qtbot, document)
    qtbot.waitUntil(lambda: viewport.drawn_ticks.name == "balloon")
    track = document.scene.objects["balloon"].position.timing.track
    frames_before = np.array(track.frames)
    frame = _clear_frame(viewport, range(30, 44, 3))
    motion = document.scene.objects["balloon"].position
    here = float(motion.distance(frame)) / motion.length
    start = _tick(viewport, frame)
    end = _path_pixel(viewport, document, "balloon", here - 0.08)
    _press(viewport, start)
    _moves(viewport, start, end)
    _release(viewport, end)
    after = document.scene.objects["balloon"].position
    assert document.undo_stack.count() == 1
    np.testing.assert_array_equal(after.timing.track.frames, np.sort([*frames_before, frame]))
    dropped = viewport.project(_world(document, "balloon", frame))[0] - end
    assert np.hypot(*dropped) <= 2.0
    np.testing.assert_array_equal(track.frames, frames_before)  # the old timing's track kept
    # a second drag of the same tick moves the key just added (no new one)
    start, end = _tick(viewport, frame), _path_pixel(viewport, document, "balloon", here)
    _press(viewport, start)
    _moves(viewport, start, end)
    _release(viewport, end)
    assert document.undo_stack.count() == 2
    assert len(document.scene.objects["balloon"].position.timing.track.frames) == 4
    document.undo()
    document.undo()
    assert document.scene.objects["balloon"].position.timing.track == track


def test_esc_or_a_right_click_during_a_tick_drag_restores_the_timing(qtbot, document):
    viewport = _show(qtbot, document)
    before = document.scene.objects["glider"].position.timing
    frame = _clear_frame(viewport, range(12, 30, 3))
    start = _tick(viewport, frame)
    _press(viewport, start)
    _moves(viewport, start, _path_pixel(viewport, document, "glider", 0.7))
    assert document.scene.objects["glider"].position.timing != before
    qtbot.keyClick(viewport, Qt.Key.Key_Escape)
    assert document.scene.objects["glider"].position.timing == before
    assert viewport.retimed_frame is None
    _release(viewport, start)
    assert document.undo_stack.count() == 0
    _repaint(viewport)
    np.testing.assert_allclose(_tick(viewport, frame), start)  # the tick is back
    # a right click cancels too, and opens no menu
    _press(viewport, start)
    _moves(viewport, start, _path_pixel(viewport, document, "glider", 0.7))
    assert document.scene.objects["glider"].position.timing != before
    _press(viewport, start, RIGHT)
    assert document.scene.objects["glider"].position.timing == before
    assert document.undo_stack.count() == 0
    assert document.selected_object == "glider"


def test_in_the_window_the_status_bar_gives_the_drag_hint_and_a_refusals_reason(
    qtbot, document, main_window, tmp_path
):
    document.scene.save(tmp_path / "ticks.json")
    window = main_window(scene=tmp_path / "ticks.json", size=(1280, 800))
    viewport = window.findChild(Viewport)
    document = window.document
    document.set_selected_object("cart")
    qtbot.waitUntil(
        lambda: viewport.drawn_ticks is not None and viewport.drawn_ticks.name == "cart"
    )
    before = document.scene.objects["cart"].position.timing
    frame = _clear_frame(viewport, range(25, 44, 3))
    start = _tick(viewport, frame)
    _press(viewport, start)
    _moves(viewport, start, _path_pixel(viewport, document, "cart", 0.2))
    _release(viewport, _path_pixel(viewport, document, "cart", 0.2))
    assert document.scene.objects["cart"].position.timing is before
    assert document.undo_stack.count() == 0
    status = window.statusBar().currentMessage()
    assert f"Cannot retime frame {frame:g}" in status and "position-time pairs" in status
    # an ease's last frame: the object rests there
    document.set_selected_object("glider")
    _repaint(viewport)
    end = _tick(viewport, 48.0)
    _press(viewport, end)
    _moves(viewport, end, end + np.array([-30.0, 0.0]))
    _release(viewport, end + np.array([-30.0, 0.0]))
    assert document.undo_stack.count() == 0
    assert "the object rests there" in window.statusBar().currentMessage()
    # a drag that retimes: the drags' hint while it runs, nothing once released
    frame = _clear_frame(viewport, range(25, 44, 3))
    start = _tick(viewport, frame)
    _press(viewport, start)
    _moves(viewport, start, start + np.array([12.0, 4.0]))
    assert "Esc: cancel" in window.statusBar().currentMessage()
    _release(viewport, start + np.array([12.0, 4.0]))
    assert document.undo_stack.count() == 1
    assert window.statusBar().currentMessage() == ""


def test_a_click_on_a_tick_picks_as_before_and_the_gizmo_wins_where_they_overlap(qtbot, document):
    viewport = _show(qtbot, document)
    frame = _clear_frame(viewport, range(20, 30, 2))
    _press(viewport, _tick(viewport, frame))
    _release(viewport, _tick(viewport, frame))
    assert document.selected_object is None  # a click on empty ground deselects
    assert document.undo_stack.count() == 0
    document.set_selected_object("glider")
    document.set_current_frame(24.0)
    _repaint(viewport)
    ticks, shape = viewport.drawn_ticks, viewport.drawn_gizmo
    under = [
        c
        for c in ticks.centres
        if gizmo.hit_handle(shape, c) in gizmo.ARROWS
        and np.hypot(*(c - viewport.project(_world(document, "glider", 24.0))[0])) > 15.0
    ]
    assert under, "no tick lies on a gizmo arrow"
    grip = under[0]
    assert viewport.tick_at(_point(grip).toPointF()) is not None
    before = document.scene.objects["glider"].position.timing
    _press(viewport, grip)
    assert viewport.gizmo_handle is not None
    _moves(viewport, grip, grip + np.array([25.0, 10.0]))
    _release(viewport, grip + np.array([25.0, 10.0]))
    assert document.scene.objects["glider"].position.timing == before
    assert document.undo_stack.count() == 1
    assert document.undo_stack.undoText().startswith("Move")
    assert TICK_RADIUS < 12.0  # a tick is grabbed closer than an object is picked


def test_the_ticks_are_drawn_from_their_line_rows_with_the_pixels_of_one_path_per_colour(
    qtbot, document
):
    from PySide6.QtGui import QImage, QPainter

    from app.views.scene_painter import _speed_pens

    viewport = _show(qtbot, document)
    ticks = viewport.drawn_ticks
    finite = np.isfinite(ticks.ends.reshape(-1, 4)).all(axis=1)
    # every drawn tick once, in its speed colour, frames in order within a colour
    drawn = [(index, row) for index, first, end in ticks.batches for row in range(first, end)]
    assert len(drawn) == int(finite.sum()) == len(ticks.lines)
    expected_rows = []
    for index in np.unique(ticks.bins[finite]):
        chosen = np.flatnonzero(finite & (ticks.bins == index))
        expected_rows.append(ticks.ends.reshape(-1, 4)[chosen])
    np.testing.assert_array_equal(ticks.lines, np.concatenate(expected_rows))
    assert [b[0] for b in ticks.batches] == sorted(set(ticks.bins[finite].tolist()))

    def image(draw) -> QImage:
        out = QImage(viewport.width(), viewport.height(), QImage.Format.Format_ARGB32_Premultiplied)
        out.fill(0)
        painter = QPainter(out)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        draw(painter)
        painter.end()
        return out

    def as_paths(painter: QPainter) -> None:
        pens = _speed_pens()
        for index in np.unique(ticks.bins[finite]):
            mask = finite & (ticks.bins == index)
            painter.setPen(pens[int(index)])
            painter.drawPath(_path_of_segments(ticks.ends[0::2][mask], ticks.ends[1::2][mask]))

    assert image(lambda p: viewport.painter.draw_timing_ticks(p, ticks)) == image(as_paths)


def _path_of_segments(a: np.ndarray, b: np.ndarray):
    """The oracle: one QPainterPath of the segments a[i]–b[i] (pyqtgraph builds it)."""
    import pyqtgraph as pg

    xy = np.empty((2 * a.shape[0], 2))
    xy[0::2], xy[1::2] = a, b
    return pg.arrayToQPath(xy[:, 0], xy[:, 1], connect="pairs", finiteCheck=False)


@pytest.mark.parametrize("width, alpha", [(1.0, 1.0), (1.0, 0.45), (1.6, 1.0)])
def test_segments_are_drawn_with_the_pixels_of_one_path_of_them(qtbot, width, alpha):
    """The viewport draws grid, axes, paths, ticks and the camera with ``draw_segments``:
    antialiased, crossing, touching end to end and sub-pixel short, each pixel as a stroked
    path of the same segments lights it."""
    from app.views.scene_painter import _make_pen, draw_segments

    rng = np.random.default_rng(7)
    pen = _make_pen("#e06060", alpha)
    pen.setWidthF(width)
    for trial in range(30):
        if trial % 2:
            points = np.cumsum(rng.normal(0.0, 9.0, (60, 2)), axis=0) + 120.0
            a, b = points[:-1], points[1:]
        else:
            a = rng.uniform(-40.0, 280.0, (40, 2))
            b = a + rng.normal(0.0, 30.0 if trial % 4 else 0.8, (40, 2))
        as_path = _segments_image(pen, lambda p, a=a, b=b: p.drawPath(_path_of_segments(a, b)))
        as_lines = _segments_image(pen, lambda p, a=a, b=b: draw_segments(p, a, b))
        assert as_path == as_lines, trial


def _segments_image(pen, draw):
    from PySide6.QtGui import QColor, QImage, QPainter

    image = QImage(240, 240, QImage.Format.Format_RGB32)
    image.fill(QColor("#202225"))
    painter = QPainter(image)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    painter.setPen(pen)
    draw(painter)
    painter.end()
    return image


def _speed_bins_of(motion, frames) -> np.ndarray:
    """The ticks' speed colours from the motion's own speed (``PathMotion.speed``)."""
    from app.views.path_view.geometry import SPEED_BINS

    speed = np.abs(np.asarray(motion.speed(frames), dtype=np.float64))
    scaled = speed / speed.max()
    return np.clip((scaled * SPEED_BINS).astype(np.intp), 0, SPEED_BINS - 1)


def test_the_ticks_speed_colours_follow_path_edits_a_new_ease_and_a_new_frame_range(
    qtbot, document
):
    viewport = show_viewport(qtbot, document)
    shown = []

    def drawn_bins() -> np.ndarray:
        viewport.repaint()
        ticks = viewport.drawn_ticks
        assert ticks is not None
        motion = document.scene.objects["glider"].position
        assert np.array_equal(ticks.bins, _speed_bins_of(motion, ticks.frames))
        shown.append(ticks.bins.copy())
        return ticks.bins

    drawn_bins()
    for k, point in enumerate(([-4.0, 0.0, -6.0], [-3.0, 2.0, -9.0], [-5.0, 0.0, 1.0])):
        document.move_path_point("glider", 1 + k, point)  # the same ease, another length
        drawn_bins()
    document.set_timing("glider", EaseTiming("constant_acceleration", 1, 48, t1=0.1, t2=0.2))
    drawn_bins()
    document.set_frame_range(1.0, 30.0)
    assert drawn_bins().size == 30
    assert not np.array_equal(shown[-3], shown[-2])  # the new ease has other speeds


def _mean_gap(viewport, document, name: str, frames) -> float:
    """The mean pixel distance between the object's places at consecutive frames of ``frames``
    (its scene evaluation projected: the oracle of what the ticks' spacing is)."""
    places = np.array([viewport.project(_world(document, name, f))[0] for f in frames])
    return float(np.mean(np.hypot(*np.diff(places, axis=0).T)))


def _long_range(qtbot, last: float) -> tuple[Viewport, Document]:
    """The viewport on "glider" eased along the ground path over frames 1…last (and the scene's
    frame range the same), selected."""
    frames = (1.0, last)
    motion = PathMotion(make_path("catmull-rom", GROUND), EaseTiming("sine", *frames))
    document = Document(Scene(frame_range=frames, objects=[SceneObject("glider", position=motion)]))
    document.set_selected_object("glider")
    return _show(qtbot, document), document


def test_ticks_too_dense_to_read_are_thinned_to_round_frames_until_zoomed_in(qtbot):
    """Ticks under 3 px apart on average (a long range seen small) are drawn every 2nd, 5th,
    10th, 20th… frame, the first step at which they stand 3 px apart (the spacing shows the
    speed again), on the multiples of the step, every 10th tick long; zoomed in, every frame."""
    viewport, document = _long_range(qtbot, 600.0)
    ticks = viewport.drawn_ticks
    step = ticks.frames[1] - ticks.frames[0]
    assert step in (2.0, 5.0, 10.0, 20.0, 50.0)
    np.testing.assert_array_equal(ticks.frames, np.arange(step, 601.0, step))
    mean_gap = (np.hypot(*np.diff(ticks.centres, axis=0).T)).mean()
    assert mean_gap >= 3.0
    finer = {2.0: 1.0, 5.0: 2.0, 10.0: 5.0, 20.0: 10.0, 50.0: 20.0}[step]
    assert _mean_gap(viewport, document, "glider", np.arange(finer, 601.0, finer)) < 3.0
    np.testing.assert_allclose(
        ticks.centres,
        [viewport.project(_world(document, "glider", f))[0] for f in ticks.frames],
        atol=1e-6,
    )
    # every 10th tick (the multiples of 10 steps) twice as long as the others
    lengths = np.hypot(*(ticks.ends[1::2] - ticks.ends[0::2]).T)
    long = ticks.frames % (10 * step) == 0
    assert long.any() and not long.all()
    np.testing.assert_allclose(lengths[long], 2.0 * lengths[~long].max(), rtol=1e-6)
    # the wheel brings the path closer: fewer frames between ticks, at last every one
    steps = [step]
    for _ in range(40):
        _wheel(viewport, 1)
        _repaint(viewport)
        ticks = viewport.drawn_ticks
        steps.append(ticks.frames[1] - ticks.frames[0])
        if steps[-1] == 1.0:
            break
    assert steps[-1] == 1.0 and steps == sorted(steps, reverse=True)
    np.testing.assert_array_equal(viewport.drawn_ticks.frames, np.arange(1.0, 601.0))


def test_past_max_ticks_the_thinned_ticks_are_round_frames_too_and_zoomed_in_every_kth(qtbot):
    """A range of more frames than ``MAX_TICKS`` ticks every k-th frame from its first (k = 3
    for 3,000 frames); too dense for that, its ticks are the multiples of a step of 5, 10, 20…
    frames past k, as a short range's are."""
    viewport, _ = _long_range(qtbot, 3000.0)
    ticks = viewport.drawn_ticks
    step = ticks.frames[1] - ticks.frames[0]
    assert step in (5.0, 10.0, 20.0, 50.0, 100.0)
    np.testing.assert_array_equal(ticks.frames, np.arange(step, 3001.0, step))
    assert (np.hypot(*np.diff(ticks.centres, axis=0).T)).mean() >= 3.0
    for _ in range(60):
        _wheel(viewport, 1)
        _repaint(viewport)
        if viewport.drawn_ticks.frames[0] == 1.0:
            break
    np.testing.assert_array_equal(viewport.drawn_ticks.frames, np.arange(1.0, 3001.0, 3.0))
