"""The 3D viewport, driven with real mouse and key events; asserts on the view and on pixels.

Oracles: core's Scene.evaluate for the drawn poses; a hand-built one-object scene whose model
must cover known pixels; the showcase camera looks at the glider, so through the camera the
glider projects to the image centre; orbit/pan/zoom leave the scene file and the undo stack as
they were.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QColor, QImage

from app import theme
from app.document import Document
from app.views.projection import OrbitCamera, View, nice_step
from app.views.viewport import Viewport
from core.orientation import LOCAL_FORWARD, FixedOrientation
from core.paths import make_path
from core.quaternion import Quaternion
from core.scene import Camera, Scene, SceneObject
from core.scene_io import scene_to_dict
from core.timing import EaseTiming, PathMotion
from core.track import Track
from tests.app._gui import send_wheel

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"
SIZE = (800, 500)


@pytest.fixture
def document():
    return Document(Scene.load(EXAMPLES / "showcase.json"))


def _show(qtbot, document) -> Viewport:
    viewport = Viewport(document)
    qtbot.addWidget(viewport)
    viewport.resize(*SIZE)
    viewport.show()
    qtbot.waitExposed(viewport)
    qtbot.waitUntil(lambda: viewport.drawn_frame is not None)
    return viewport


@pytest.fixture
def viewport(qtbot, document):
    return _show(qtbot, document)


def _drag(qtbot, widget, button, start, end, modifier=Qt.KeyboardModifier.NoModifier, steps=8):
    qtbot.mousePress(widget, button, modifier, QPoint(*start))
    for i in range(1, steps + 1):
        t = i / steps
        point = QPoint(
            round(start[0] + t * (end[0] - start[0])), round(start[1] + t * (end[1] - start[1]))
        )
        qtbot.mouseMove(widget, point)
    qtbot.mouseRelease(widget, button, modifier, QPoint(*end))


def _wheel(widget, steps: int) -> None:
    send_wheel(widget, QPointF(widget.width() / 2, widget.height() / 2), steps)


def _near(image, x: float, y: float, radius: int = 1) -> set[int]:
    ratio = image.devicePixelRatio()
    cx, cy = round(x * ratio), round(y * ratio)
    return {
        image.pixelColor(cx + dx, cy + dy).rgb()
        for dx in range(-radius, radius + 1)
        for dy in range(-radius, radius + 1)
    }


# -- drawn poses ---------------------------------------------------------------------------


def test_drawn_poses_are_cores_evaluation_at_the_current_frame(qtbot, viewport, document):
    document.set_current_frame(137.25)
    qtbot.waitUntil(lambda: viewport.drawn_frame == 137.25)
    expected = document.scene.evaluate(137.25)
    assert set(viewport.drawn_poses) == set(expected) == {*document.scene.objects, "camera"}
    for name, (position, q) in expected.items():
        drawn_position, drawn_q = viewport.drawn_poses[name]
        np.testing.assert_allclose(drawn_position, position, atol=1e-9, rtol=0)
        np.testing.assert_allclose(drawn_q.as_array(), q.as_array(), atol=1e-9, rtol=0)


def test_redraws_when_a_track_changes(qtbot, viewport, document):
    before = viewport.drawn_poses["beacon"][0].copy()
    frame = document.current_frame
    document.insert_key("beacon", "x", frame, 123.0)
    qtbot.waitUntil(lambda: viewport.drawn_poses["beacon"][0][0] == 123.0)
    assert viewport.drawn_poses["beacon"][0][1:].tolist() == before[1:].tolist()
    document.undo_stack.undo()
    qtbot.waitUntil(lambda: viewport.drawn_poses["beacon"][0][0] == before[0])


def _one_object_scene(q: Quaternion) -> Scene:
    obj = SceneObject(
        "dart",
        orientation=FixedOrientation(q),
        tracks={
            "y": Track.from_keys([1.0], [5.0]),
        },
    )
    return Scene(objects=[obj], frame_range=(1.0, 10.0))


def test_the_model_is_drawn_at_its_pose_pointing_along_its_forward_axis(qtbot):
    q = Quaternion.from_axis_angle((0.0, 1.0, 0.0), math.pi / 2)  # forward −z turns to −x
    np.testing.assert_allclose(q.rotate(LOCAL_FORWARD), (-1.0, 0.0, 0.0), atol=1e-12)
    document = Document(_one_object_scene(q))
    viewport = _show(qtbot, document)
    viewport.orbit.target = np.array([0.0, 5.0, 0.0])
    viewport.orbit.yaw, viewport.orbit.pitch, viewport.orbit.distance = 0.0, math.radians(80), 6.0
    viewport.repaint()
    image = viewport.grab().toImage()
    position = np.array([0.0, 5.0, 0.0])
    inside = position + q.rotate((0.2, 0.0, -0.4))  # on the right wing, ahead of the centre
    behind = position + q.rotate((0.4, 0.0, 1.3))  # past the tail (off the drawn axes)
    ahead = position + q.rotate((-0.3, 0.0, -1.4))  # past the nose
    (ix, iy), (bx, by), (ax, ay) = viewport.project(np.array([inside, behind, ahead]))
    ratio = image.devicePixelRatio()

    def lightness(x: float, y: float) -> int:
        return image.pixelColor(round(x * ratio), round(y * ratio)).lightness()

    model = QColor("#8b9bb4").lightness()  # the model's lit fill; grid lines are far darker
    assert lightness(ix, iy) >= model - 10
    assert lightness(bx, by) < model / 2
    assert lightness(ax, ay) < model / 2
    # The nose points to −x in the world: on screen, left of the object's origin (yaw 0).
    nose, origin = viewport.project(np.array([position + q.rotate(LOCAL_FORWARD), position]))
    assert nose[0] < origin[0] - 20


def test_paths_are_drawn(qtbot, viewport, document):
    image = viewport.grab().toImage()
    background = QColor(theme.BACKGROUND).rgb()
    path = document.scene.objects["comet"].position.path
    u0, u1 = path.domain
    x, y = viewport.project(path.evaluate(0.5 * (u0 + u1))[None])[0]
    assert 0 < x < SIZE[0] and 0 < y < SIZE[1]
    assert _near(image, x, y, 1) != {background}


def test_selected_object_is_drawn_in_the_selection_colour(qtbot, viewport, document):
    document.set_selected_object("glider")
    viewport.orbit.target = viewport.drawn_poses["glider"][0].copy()
    viewport.orbit.distance = 6.0
    viewport.orbit.pitch = math.radians(80)
    viewport.repaint()
    position, q = viewport.drawn_poses["glider"]
    wing = position + q.rotate((0.25, 0.0, -0.3))
    x, y = viewport.project(wing[None])[0]
    colour = viewport.grab().toImage().pixelColor(round(x), round(y))
    selection = QColor(theme.SELECTION)
    assert colour.hue() == pytest.approx(selection.hue(), abs=3)


def test_a_look_edit_redraws_the_model_in_its_new_colour_and_the_selection_moves(
    qtbot, viewport, document
):
    """The models' batch kept between paints follows the looks and the selection."""
    viewport.orbit.target = viewport.drawn_poses["glider"][0].copy()
    viewport.orbit.distance = 6.0
    viewport.orbit.pitch = math.radians(80)
    document.set_selected_object("beacon")
    viewport.repaint()
    position, q = viewport.drawn_poses["glider"]
    x, y = viewport.project((position + q.rotate((0.25, 0.0, -0.3)))[None])[0]

    def hue() -> int:
        viewport.repaint()
        return viewport.grab().toImage().pixelColor(round(x), round(y)).hue()

    document.set_look("glider", colour="#00ff00")
    assert hue() == pytest.approx(QColor("#00ff00").hue(), abs=3)
    document.set_selected_object("glider")
    assert hue() == pytest.approx(QColor(theme.SELECTION).hue(), abs=3)
    document.set_selected_object("beacon")
    document.undo()  # the colour back
    assert hue() == pytest.approx(QColor(document.scene.objects["glider"].colour).hue(), abs=3)


def _world_scale(scene, name: str, frame: float) -> float:
    """An object's world scale from core alone: its local scale times its parents'."""
    obj = scene.objects[name]
    own = float(obj.local_scale(frame)) * obj.parent_offset.scale
    return own if obj.parent is None else own * _world_scale(scene, obj.parent, frame)


def test_world_scales_follow_the_frame_where_a_scale_track_varies_them(viewport, document):
    """Local scales are kept across frames where no track varies them: what is drawn at each
    frame is still every object's world scale then, a track added later included."""
    scene = document.scene
    names = list(scene.objects)
    for step, frame in enumerate((1.0, 20.0, 40.0, 90.0, 20.0)):
        if step == 3:  # a child (of the glider) gets a scale track of its own
            child = next(n for n in names if scene.objects[n].parent is not None)
            document.insert_key(child, "scale", 1.0, 0.5)
            document.insert_key(child, "scale", 100.0, 3.0)
        document.set_current_frame(frame)
        viewport.repaint()
        drawn = viewport.painter.world_scales(frame, viewport.painter.nodes())
        for name in names:
            assert drawn[name] == pytest.approx(_world_scale(scene, name, frame)), (name, frame)
    varied = [n for n in names if "scale" in scene.objects[n].tracks]
    assert len(varied) >= 2  # the balloon's, and the child's


# -- view navigation -----------------------------------------------------------------------


def test_left_drag_orbits_the_view_not_the_model(qtbot, viewport, document):
    before_scene = scene_to_dict(document.scene)
    yaw, pitch = viewport.orbit.yaw, viewport.orbit.pitch
    probe = viewport.drawn_poses["glider"][0]
    before = viewport.project(probe[None])[0]
    _drag(qtbot, viewport, Qt.MouseButton.LeftButton, (400, 250), (480, 280))
    assert viewport.orbit.yaw != yaw and viewport.orbit.pitch > pitch
    assert not np.allclose(viewport.project(probe[None])[0], before)
    assert scene_to_dict(document.scene) == before_scene
    assert document.undo_stack.count() == 0
    assert document.selected_object is None  # a drag is not a click


def test_middle_drag_pans_so_the_target_follows_the_mouse(qtbot, viewport, document):
    target = viewport.orbit.target.copy()
    start = viewport.project(target[None])[0]
    _drag(qtbot, viewport, Qt.MouseButton.MiddleButton, (300, 200), (360, 170))
    moved = viewport.project(target[None])[0]
    moved_by = moved - start
    np.testing.assert_allclose(moved_by, (60.0, -30.0), atol=0.5)
    assert document.undo_stack.count() == 0


def test_shift_left_drag_pans_too(qtbot, viewport):
    target = viewport.orbit.target.copy()
    yaw = viewport.orbit.yaw
    _drag(
        qtbot,
        viewport,
        Qt.MouseButton.LeftButton,
        (300, 200),
        (340, 200),
        Qt.KeyboardModifier.ShiftModifier,
    )
    assert viewport.orbit.yaw == yaw
    assert not np.allclose(viewport.orbit.target, target)


def test_wheel_zooms_towards_the_target(qtbot, viewport, document):
    before_scene = scene_to_dict(document.scene)
    distance = viewport.orbit.distance
    a, b = viewport.drawn_poses["glider"][0], viewport.drawn_poses["cart"][0]
    spread = np.linalg.norm(np.subtract(*viewport.project(np.array([a, b]))))
    _wheel(viewport, 2)
    assert viewport.orbit.distance == pytest.approx(distance * 0.85**2)
    assert np.linalg.norm(np.subtract(*viewport.project(np.array([a, b])))) > spread
    _wheel(viewport, -2)
    assert viewport.orbit.distance == pytest.approx(distance)
    assert scene_to_dict(document.scene) == before_scene


def test_click_on_an_object_selects_it(qtbot, viewport, document):
    x, y = viewport.project(viewport.drawn_poses["balloon"][0][None])[0]
    qtbot.mouseClick(viewport, Qt.MouseButton.LeftButton, pos=QPoint(round(x), round(y)))
    assert document.selected_object == "balloon"


def test_click_on_empty_space_deselects(qtbot, viewport, document):
    document.set_selected_objects(["balloon", "glider"])
    points = [viewport.project(p[None])[0] for p, _ in viewport.drawn_poses.values()]
    corner = QPoint(3, viewport.height() - 3)
    assert all(math.hypot(x - corner.x(), y - corner.y()) > 40 for x, y in points)
    qtbot.mouseClick(viewport, Qt.MouseButton.LeftButton, pos=corner)
    assert document.selected_objects == () and document.selected_object is None


# -- the scene camera ----------------------------------------------------------------------


def test_c_looks_through_the_scene_camera(qtbot, viewport, document):
    viewport.setFocus()
    qtbot.keyClick(viewport, Qt.Key.Key_C)
    assert viewport.camera_view and viewport.camera_action.isChecked()
    view = viewport.current_view()
    camera = document.scene.camera
    position, q = document.scene.evaluate(document.current_frame)["camera"]
    np.testing.assert_allclose(view.eye, position, atol=1e-12)
    np.testing.assert_allclose(view.forward, q.rotate(LOCAL_FORWARD), atol=1e-12)
    assert view.fov == camera.fov
    # The showcase camera looks at the glider: it sits at the centre of the camera's image.
    glider = viewport.drawn_poses["glider"][0]
    qtbot.waitUntil(lambda: viewport.drawn_frame is not None)
    np.testing.assert_allclose(
        viewport.project(glider[None])[0], (SIZE[0] / 2, SIZE[1] / 2), atol=1e-6
    )
    document.set_current_frame(200.0)
    glider = document.scene.evaluate(200.0)["glider"][0]
    np.testing.assert_allclose(
        viewport.project(glider[None])[0], (SIZE[0] / 2, SIZE[1] / 2), atol=1e-6
    )
    qtbot.keyClick(viewport, Qt.Key.Key_C)
    assert not viewport.camera_view


def test_the_camera_button_toggles_the_camera_view_and_names_its_key(qtbot, viewport):
    button = viewport._camera_button
    assert "(C)" in button.toolTip()
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert viewport.camera_view
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert not viewport.camera_view


def test_orbiting_from_the_camera_view_continues_from_the_camera(qtbot, viewport, document):
    viewport.set_camera_view(True)
    eye = viewport.current_view().eye
    _drag(qtbot, viewport, Qt.MouseButton.LeftButton, (400, 250), (401 + 3, 250), steps=1)
    assert not viewport.camera_view
    assert not viewport.camera_action.isChecked()
    # One small step of orbit from where the camera stood: the eye barely moved.
    assert np.linalg.norm(viewport.orbit.eye - eye) < 0.05 * viewport.orbit.distance


def test_a_scene_without_camera_has_no_camera_view(qtbot):
    document = Document(_one_object_scene(Quaternion.identity()))
    viewport = _show(qtbot, document)
    assert not viewport.camera_action.isEnabled()
    viewport.set_camera_view(True)
    assert not viewport.camera_view
    assert viewport.drawn_frame == document.current_frame  # and it draws


def test_a_new_scene_is_framed(qtbot, viewport, document):
    document.new_scene(_one_object_scene(Quaternion.identity()))
    viewport.repaint()
    assert set(viewport.drawn_poses) == {"dart"}
    x, y = viewport.project(np.array([[0.0, 5.0, 0.0]]))[0]
    assert 0 < x < SIZE[0] and 0 < y < SIZE[1]


# -- projection maths ----------------------------------------------------------------------


def test_view_projects_by_hand():
    view = View(np.zeros(3), (1, 0, 0), (0, 1, 0), (0, 0, -1), 90.0, 200, 100)
    # f = 50 / tan(45°) = 50: the point (10, 5, −10) lands at (100 + 50, 50 − 25).
    xy, depth = view.project(np.array([[10.0, 5.0, -10.0], [0.0, 0.0, 1.0]]))
    np.testing.assert_allclose(xy[0], (150.0, 25.0))
    assert depth[0] == 10.0
    assert np.all(np.isnan(xy[1]))  # behind the eye


def test_clipping_keeps_the_visible_part_of_a_segment_crossing_the_eye_plane():
    view = View(np.zeros(3), (1, 0, 0), (0, 1, 0), (0, 0, -1), 90.0, 200, 100)
    a, b = view.clip_segments(np.array([[0.0, 0.0, 5.0]]), np.array([[0.0, 0.0, -5.0]]))
    assert a.shape == (1, 2)
    np.testing.assert_allclose([a[0], b[0]], [[100.0, 50.0], [100.0, 50.0]])
    a, b = view.clip_segments(np.array([[-1e6, 0.0, -1.0]]), np.array([[1e6, 0.0, -1.0]]))
    assert np.all(np.abs(a) < 1e3) and np.all(np.abs(b) < 1e3)  # cut at the guard band
    a, _ = view.clip_segments(np.array([[0.0, 0.0, 1.0]]), np.array([[0.0, 1.0, 2.0]]))
    assert a.shape == (0, 2)  # wholly behind


def test_orbit_camera_axes_are_right_handed_and_look_at_the_target():
    cam = OrbitCamera(target=np.array([1.0, 2.0, 3.0]), yaw=0.7, pitch=0.3, distance=10.0)
    right, up, forward = cam.axes()
    np.testing.assert_allclose(np.cross(right, up), -forward, atol=1e-12)  # forward is −z
    np.testing.assert_allclose(cam.eye + 10.0 * forward, cam.target, atol=1e-12)
    assert abs(right[1]) < 1e-12  # no roll
    eye, look = np.array([5.0, 6.0, 7.0]), np.array([-1.0, -0.5, 0.2])
    cam.look_from(eye, look)
    np.testing.assert_allclose(cam.eye, eye, atol=1e-9)
    np.testing.assert_allclose(cam.axes()[2], look / np.linalg.norm(look), atol=1e-12)


def test_framing_fits_every_point():
    cam = OrbitCamera()
    points = np.random.default_rng(3).uniform(-20, 20, size=(200, 3))
    cam.frame(points, aspect=1.6)
    xy, depth = cam.view(320, 200).project(points)
    assert np.all(depth > 0)
    assert np.all((xy[:, 0] >= 0) & (xy[:, 0] <= 320) & (xy[:, 1] >= 0) & (xy[:, 1] <= 200))


def test_nice_step_is_one_two_or_five_times_a_power_of_ten():
    assert nice_step(100.0, 10.0) == 10.0
    assert nice_step(100.0, 6.0) == 20.0
    assert nice_step(3.0, 10.0) == pytest.approx(0.5)
    assert nice_step(240.0, 5.0) == 50.0


def test_viewport_screenshot(qtbot, viewport, document, tmp_path):
    document.set_current_frame(120.0)
    document.set_selected_object("glider")
    viewport.resize(1000, 620)
    viewport.frame_all()
    qtbot.waitUntil(lambda: viewport.drawn_frame == 120.0)
    assert viewport.grab().save(str(tmp_path / "viewport.png"))
    viewport.set_camera_view(True)
    assert viewport.grab().save(str(tmp_path / "viewport_camera.png"))


def test_the_viewport_and_inspector_share_one_evaluation_per_frame(qtbot, monkeypatch, document):
    from app.views.inspector import Inspector

    viewport = _show(qtbot, document)
    inspector = Inspector(document)
    qtbot.addWidget(inspector)
    inspector.show()
    qtbot.waitExposed(inspector)
    document.set_selected_object("beacon")
    calls = []
    for method in ("evaluate", "world_state"):  # the document evaluates through world_state
        original = getattr(document.scene, method)

        def counted(f, *rest, original=original):
            calls.append(f)
            return original(f, *rest)

        monkeypatch.setattr(document.scene, method, counted)
    document.set_current_frame(42.0)
    qtbot.waitUntil(lambda: viewport.drawn_frame == 42.0)
    viewport.repaint()
    assert calls == [42.0]
    assert inspector.world_label.text().endswith("at frame 42")


# -- the cached layer (grid and still paths) -------------------------------------------------
# Oracle: a viewport made afresh on the same document, view and size draws everything anew, so a
# cached layer that missed a change shows as a difference from it.


def _pixels(widget) -> bytes:
    image = widget.grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
    return bytes(image.constBits())


def _fresh(qtbot, viewport: Viewport, document) -> bytes:
    """What a new viewport with the same view and size draws now."""
    twin = _show(qtbot, document)
    twin.resize(viewport.size())
    orbit = viewport.orbit
    twin.orbit = OrbitCamera(orbit.target.copy(), orbit.yaw, orbit.pitch, orbit.distance, orbit.fov)
    twin.set_camera_view(viewport.camera_view)
    return _pixels(twin)


def _at(x: float, y: float, z: float) -> dict[str, Track]:
    return {c: Track.from_keys([1.0], [v]) for c, v in zip("xyz", (x, y, z), strict=True)}


def _still(name: str, x: float, y: float, z: float, **tracks: Track) -> SceneObject:
    return SceneObject(name, tracks={**_at(x, y, z), **tracks})


def _paths_scene() -> Scene:
    """ "arc" on a path, "kid" moving along its parent "arc", "rail" on x/y/z tracks far behind,
    "spinner" standing still with a "bank" track, a camera bobbing up and down; two posts hold the
    scene's bounds, so they stay the same at every frame."""
    points = [[-6.0, 3.0, 0.0], [-2.0, 5.0, -4.0], [3.0, 4.0, -3.0], [6.0, 3.0, 2.0]]
    arc = SceneObject(
        "arc",
        position=PathMotion(make_path("catmull-rom", points), EaseTiming("linear", 1.0, 48.0)),
    )
    kid = SceneObject("kid", parent="arc", tracks={"x": Track.from_keys([1.0, 48.0], [0.0, 3.0])})
    rail = _still("rail", 0.0, 8.0, -25.0)
    rail.tracks["x"] = Track.from_keys([1.0, 48.0], [-10.0, 10.0])
    spinner = _still("spinner", 4.0, 0.0, 0.0, bank=Track.from_keys([1.0], [0.0]))
    posts = [_still("low post", -20.0, 0.0, -35.0), _still("high post", 20.0, 14.0, 35.0)]
    camera = Camera("cam", tracks={**_at(0.0, 0.0, 30.0), "y": Track.from_keys([1, 48], [6, 9])})
    objects = [arc, kid, rail, spinner, *posts]
    return Scene(objects=objects, camera=camera, frame_range=(1.0, 48.0))


@pytest.fixture
def paths_document():
    return Document(_paths_scene())


def _wheel_zoom(qtbot, viewport):
    _wheel(viewport, 2)


def _orbit(qtbot, viewport):
    _drag(qtbot, viewport, Qt.MouseButton.LeftButton, (400, 250), (470, 290))


def _pan(qtbot, viewport):
    _drag(qtbot, viewport, Qt.MouseButton.MiddleButton, (300, 200), (350, 170))


def _resize(qtbot, viewport):
    viewport.resize(640, 420)
    qtbot.waitUntil(lambda: viewport.width() == 640)


def _camera_key(qtbot, viewport):
    viewport.setFocus()
    qtbot.keyClick(viewport, Qt.Key.Key_C)
    assert viewport.camera_view


def _select_by_click(qtbot, viewport):
    x, y = viewport.project(viewport.drawn_poses["balloon"][0][None])[0]
    qtbot.mouseClick(viewport, Qt.MouseButton.LeftButton, pos=QPoint(round(x), round(y)))
    assert viewport._document.selected_object == "balloon"


def _frame_range(qtbot, viewport):
    viewport._document.set_frame_range(1.0, 60.0)  # the beacon's x/y/z path is sampled over it


def _new_scene(qtbot, viewport):
    viewport._document.new_scene(_paths_scene())


@pytest.mark.parametrize(
    "change",
    [
        _orbit,
        _pan,
        _wheel_zoom,
        _resize,
        _camera_key,
        _frame_range,
        _new_scene,
    ],
)
def test_the_cached_layer_is_redrawn_after_a_change_it_shows(qtbot, viewport, document, change):
    _assert_layer_redrawn(qtbot, viewport, document, lambda: change(qtbot, viewport))


def _assert_layer_redrawn(qtbot, viewport, document, change) -> None:
    """After change() the layer was drawn again, the picture changed and equals a fresh one's."""
    before, renders = _pixels(viewport), viewport.layer_renders
    change()
    after = _pixels(viewport)
    assert viewport.layer_renders > renders
    assert after != before
    assert after == _fresh(qtbot, viewport, document)


def test_selecting_keeps_the_layer_and_highlights_the_path_over_it(qtbot, viewport, document):
    before, renders = _pixels(viewport), viewport.layer_renders
    _select_by_click(qtbot, viewport)
    after = _pixels(viewport)
    assert viewport.layer_renders == renders  # the still paths are the same, plain, in the layer
    assert after != before  # the balloon's path in the accent colour now
    assert after == _fresh(qtbot, viewport, document)


def test_the_layer_follows_the_scene_camera_in_the_camera_view(qtbot, paths_document):
    document = paths_document
    viewport = _show(qtbot, document)
    viewport.set_camera_view(True)
    # The camera rises by frame 30: the grid and paths it sees move.
    _assert_layer_redrawn(qtbot, viewport, document, lambda: document.set_current_frame(30.0))


def test_a_new_frame_or_a_bank_key_keeps_the_layer(qtbot, paths_document):
    document = paths_document
    viewport = _show(qtbot, document)
    renders = viewport.layer_renders
    document.set_current_frame(20.0)
    qtbot.waitUntil(lambda: viewport.drawn_frame == 20.0)
    document.insert_key("spinner", "bank", 20.0, 60.0)  # not a position channel: no path moves
    qtbot.waitUntil(
        lambda: not np.allclose(viewport.drawn_poses["spinner"][1].as_array(), (1, 0, 0, 0))
    )
    assert viewport.layer_renders == renders
    assert set(viewport.layer_paths) == {"arc", "rail", "cam"}  # "kid" rides on "arc"


def test_a_childs_path_is_carried_by_its_parent_every_frame(qtbot, paths_document):
    document = paths_document
    viewport = _show(qtbot, document)
    viewport.repaint()
    before, renders = _pixels(viewport), viewport.layer_renders
    document.set_current_frame(30.0)  # "arc" moved along its path, and "kid"'s path with it
    after = _pixels(viewport)
    assert viewport.layer_renders == renders
    assert after != before
    assert after == _fresh(qtbot, viewport, document)


def test_a_path_edit_redraws_that_path_over_the_layer_and_undo_restores_it(qtbot, paths_document):
    document = paths_document
    viewport = _show(qtbot, document)
    original = _pixels(viewport)
    document.move_path_point("arc", 1, (-2.0, 7.0, -6.0))  # inside the bounds
    first = _pixels(viewport)
    assert first != original
    assert "arc" not in viewport.layer_paths  # redrawn once without it, then drawn each paint
    assert first == _fresh(qtbot, viewport, document)
    renders = viewport.layer_renders
    document.move_path_point("arc", 1, (-1.0, 6.5, -8.0))
    second = _pixels(viewport)
    assert viewport.layer_renders == renders
    assert second not in (first, original)
    assert second == _fresh(qtbot, viewport, document)
    document.undo()
    document.undo()
    assert _pixels(viewport) == original


def test_a_position_key_and_its_undo_redraw_the_track_path(qtbot, paths_document):
    document = paths_document
    viewport = _show(qtbot, document)
    original = _pixels(viewport)
    document.insert_key("rail", "y", 24.0, 14.0)
    edited = _pixels(viewport)
    assert edited != original
    assert edited == _fresh(qtbot, viewport, document)
    document.undo()
    assert _pixels(viewport) == original


def test_a_path_edit_moving_the_bounds_within_a_grid_step_keeps_the_grid(qtbot, paths_document):
    document = paths_document
    viewport = _show(qtbot, document)
    document.move_path_point("arc", 1, (-2.0, 6.0, -5.0))  # "arc" is now drawn over the layer
    _pixels(viewport)
    grid, renders = viewport._grid_spec(), viewport.layer_renders
    low = viewport._bounds()[0].copy()
    point = np.array(document.scene.objects["arc"].position.path.points[0], dtype=float)
    nudged = point.copy()
    nudged[0] = low[0] - 0.05 * grid[0]  # past the bounds by a twentieth of a grid step
    document.move_path_point("arc", 0, tuple(nudged))
    after = _pixels(viewport)
    assert viewport._bounds()[0][0] < low[0]  # the bounds moved…
    assert viewport._grid_spec() == grid and viewport.layer_renders == renders  # …the grid not
    assert after == _fresh(qtbot, viewport, document)


def test_a_path_reaching_past_the_bounds_redraws_the_grid(qtbot, paths_document):
    document = paths_document
    viewport = _show(qtbot, document)
    document.move_path_point("arc", 1, (-2.0, 6.0, -5.0))  # "arc" is now drawn over the layer
    _pixels(viewport)
    low, high = (b.copy() for b in viewport._bounds())
    renders = viewport.layer_renders
    document.move_path_point("arc", 0, (-45.0, 3.0, 0.0))
    after = _pixels(viewport)
    assert viewport._bounds()[0][0] < low[0] and np.array_equal(viewport._bounds()[1], high)
    assert viewport.layer_renders > renders  # the grid spans the new bounds
    assert after == _fresh(qtbot, viewport, document)


def test_a_path_dragged_past_the_bounds_stays_over_the_layer_the_grid_redraws(
    qtbot, paths_document
):
    document = paths_document
    viewport = _show(qtbot, document)
    document.move_path_point("arc", 1, (-2.0, 6.0, -5.0))  # "arc" is now drawn over the layer
    _pixels(viewport)
    inside = tuple(document.scene.objects["arc"].position.path.points[0])
    grids, renders = [viewport._grid_spec()], viewport.layer_renders
    for point in ((-45.0, 3.0, 0.0), inside, (-45.0, 3.0, 0.0)):  # out, back, out: as a drag
        document.move_path_point("arc", 0, point)
        after = _pixels(viewport)
        grids.append(viewport._grid_spec())
        assert "arc" not in viewport.layer_paths  # still being edited: drawn over the layer
        assert after == _fresh(qtbot, viewport, document)
    assert all(a != b for a, b in itertools.pairwise(grids))  # the grid moved each time
    assert viewport.layer_renders == renders + 3  # once a grid, not again for the path


def test_a_new_view_takes_a_path_no_longer_edited_back_into_the_layer(qtbot, paths_document):
    document = paths_document
    viewport = _show(qtbot, document)
    document.move_path_point("arc", 1, (-2.0, 6.0, -5.0))
    _pixels(viewport)
    assert "arc" not in viewport.layer_paths
    _orbit(qtbot, viewport)
    after = _pixels(viewport)
    assert "arc" in viewport.layer_paths
    assert after == _fresh(qtbot, viewport, document)


def test_crowded_labels_are_left_out_but_never_the_selected_ones_and_none_overlap(qtbot):
    from app.views.scene_painter import LABEL_NUDGES

    crowd = [SceneObject(f"walker_{i:02d}", tracks=_at(0.01 * i, 0.0, 0.0)) for i in range(30)]
    document = Document(Scene(frame_range=(1.0, 10.0), objects=crowd))
    document.set_selected_object("walker_17")
    viewport = _show(qtbot, document)
    viewport.repaint()
    drawn = viewport.painter.drawn_labels
    assert "walker_17" in drawn
    assert len(drawn) <= 1 + LABEL_NUDGES  # one in place, the others a line lower each
    boxes = list(drawn.values())
    for i, (left, top, right, bottom) in enumerate(boxes):
        for a, b, c, d in boxes[i + 1 :]:
            assert not (a < right and left < c and b < bottom and top < d)
    assert len(viewport.painter.screen_origins) == 30  # every one still clickable


def test_adding_an_object_keeps_the_layer_and_deleting_one_draws_it_without_its_path(
    qtbot, paths_document
):
    document = paths_document
    viewport = _show(qtbot, document)
    viewport.repaint()
    renders = viewport.layer_renders
    document.add_object("newcomer")  # no path: nothing in the layer changes
    after = _pixels(viewport)
    assert viewport.layer_renders == renders
    assert "newcomer" in viewport.drawn_poses
    assert after == _fresh(qtbot, viewport, document)
    document.delete_objects(["rail"])  # its path leaves the layer
    gone = _pixels(viewport)
    assert "rail" not in viewport.layer_paths
    assert gone == _fresh(qtbot, viewport, document)
    document.undo()
    assert _pixels(viewport) == after


def test_a_bank_key_edit_that_leaves_the_current_pose_repaints_nothing(qtbot):
    from tests.app._gui import PaintLog

    bank = Track.from_keys([1.0, 10.0, 20.0, 30.0], [0.0, 40.0, -20.0, 10.0])
    spinner = SceneObject("spinner", tracks={**_at(0.0, 1.0, 0.0), "bank": bank})
    document = Document(Scene(frame_range=(1.0, 30.0), objects=[spinner]))
    viewport = _show(qtbot, document)
    viewport.repaint()
    paints = PaintLog(viewport)
    document.insert_key("spinner", "bank", 25.0, 90.0)  # frame 1 is on its own key: unmoved
    qtbot.wait(30)
    assert paints.count(viewport) == 0
    document.insert_key("spinner", "bank", 1.0, 45.0)  # the pose shown turns
    qtbot.waitUntil(lambda: paints.count(viewport) > 0)
    paints.stop()
    _, turned = viewport.drawn_poses["spinner"]
    assert turned == document.scene.evaluate(1.0)["spinner"][1]


def test_kept_clipped_paths_and_camera_lines_are_never_stale(qtbot, viewport, document):
    """A still path's clipped segments and the camera's frustum are kept while neither they
    nor the view move: after frame changes, a selection, an orbit and edits of a path and of
    the camera, what the viewport drew them from is what a new viewport of the same view
    computes. (Whole images are not compared: the timed path's ticks of a viewport that has
    played frames may differ from a new one's in the last bits of a few tick ends.)"""
    import dataclasses

    from core.scene import FOV_CHANNEL

    def same_as_a_new_viewport() -> None:
        fresh = _show(qtbot, document)
        fresh.orbit = dataclasses.replace(viewport.orbit)
        for view in (viewport, fresh):
            view.repaint()
        kept, new = viewport.painter, fresh.painter
        assert kept._camera_drawn is not None
        np.testing.assert_array_equal(kept._camera_drawn[1], new._camera_drawn[1])
        np.testing.assert_array_equal(kept._camera_drawn[2], new._camera_drawn[2])
        assert kept._camera_drawn[3:] == new._camera_drawn[3:]
        assert kept._clipped["cart"][0] == new._clipped["cart"][0]
        for ours, theirs in zip(kept._clipped["cart"][2], new._clipped["cart"][2], strict=True):
            np.testing.assert_array_equal(ours, theirs)
        fresh.close()

    document.set_selected_object("cart")  # a still root path, drawn highlighted
    for frame in (10.0, 11.0):
        document.set_current_frame(frame)
        same_as_a_new_viewport()
    viewport.orbit.orbit(40.0, 10.0)
    same_as_a_new_viewport()
    first = np.asarray(document.scene.objects["cart"].position.path.points[0], dtype=float)
    document.move_path_point("cart", 0, first + np.array([3.0, 0.0, 1.0]))
    same_as_a_new_viewport()
    camera = document.scene.camera.name
    document.set_channel_value(camera, FOV_CHANNEL, 25.0)
    same_as_a_new_viewport()


def _labels_by_hand(labels, width, height, advance, line, rise):
    """The labels' placement by its rules, every box against every one placed before: beside
    the origin (left of it if it would leave the view), moved down a line at a time past boxes
    it meets with _LABEL_GAP on either side, left out after LABEL_NUDGES tries."""
    from app.views.scene_painter import _LABEL_GAP, LABEL_NUDGES

    placed: dict[str, tuple[float, float, float, float]] = {}
    for name, x, y in labels:
        if not (-50 < x < width + 50 and -50 < y < height + 50):
            continue
        left = x + 9.0
        if left + advance[name] > width - 2:
            left = x - 9.0 - advance[name]
        top, right = max(y - rise, 2.0), left + advance[name]
        for _ in range(LABEL_NUDGES):
            bottom = top + line
            meets = [
                box
                for box in placed.values()
                if box[0] < right + _LABEL_GAP
                and left - _LABEL_GAP < box[2]
                and box[1] < bottom
                and top < box[3]
            ]
            if not meets:
                placed[name] = (left, top, right, bottom)
                break
            top += line
    return placed


_SPREAD = st.tuples(
    st.floats(-80.0, 480.0) | st.just(math.nan),
    st.floats(-80.0, 330.0) | st.just(math.inf),
    st.integers(1, 12),
)
_PILED = st.tuples(st.floats(150.0, 190.0), st.floats(60.0, 140.0), st.integers(1, 6))


def _placed_labels(labels):
    """(drawn boxes, kept origins, placement by hand) of labels drawn by a 400×250 painter."""
    from PySide6.QtGui import QFontMetrics, QPainter

    from app.views.scene_painter import ScenePainter

    painter = ScenePainter(Document(Scene()))
    font = painter._small_font()
    metrics = QFontMetrics(font)
    painter._size = (400.0, 250.0)
    painter._label_style = (font.key(), metrics)
    painter.screen_origins, painter._label_cells, painter.drawn_labels = {}, {}, {}
    image = QImage(400, 250, QImage.Format.Format_RGB32)
    drawing = QPainter(image)
    drawing.setFont(font)
    painter._draw_labels(drawing, labels, None)
    drawing.end()
    advance = {name: metrics.horizontalAdvance(name) for name, _, _ in labels}
    expected = _labels_by_hand(
        labels, 400.0, 250.0, advance, float(metrics.height()), 7.0 + metrics.ascent()
    )
    return painter.drawn_labels, painter.screen_origins, expected


@settings(max_examples=150, deadline=None)
@given(st.lists(_SPREAD | _PILED, max_size=80))
def test_labels_are_placed_as_their_rules_say(qapp, points):
    """The viewport's label placement (cells of boxes, nudges) against the rules checked
    box by box: the same labels drawn, in the same boxes; every origin in view kept."""
    labels = [(f"n{i}_" + "w" * length, x, y) for i, (x, y, length) in enumerate(points)]
    drawn, origins, expected = _placed_labels(labels)
    assert drawn == expected
    assert set(origins) == {name for name, x, y in labels if -50 < x < 450 and -50 < y < 300}


@pytest.mark.parametrize("apart", [-0.25, 0.0, 0.25])
def test_a_label_a_fraction_of_a_pixel_into_another_moves_down(qapp, apart):
    """Two labels one line apart but for ``apart`` pixels: overlapping by a quarter pixel the
    lower one moves down a line; touching or a quarter pixel clear, it stays."""
    from PySide6.QtGui import QFontMetrics

    from app.views.scene_painter import ScenePainter

    line = float(QFontMetrics(ScenePainter(Document(Scene()))._small_font()).height())
    labels = [("upper", 150.0, 120.0), ("lower", 150.0, 120.0 + line + apart)]
    drawn, _, expected = _placed_labels(labels)
    assert drawn == expected
    moved = drawn["lower"][1] - drawn["upper"][1]
    assert moved == pytest.approx(line + apart + (line if apart < 0 else 0.0))
