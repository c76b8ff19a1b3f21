"""What the one drawing (viewport and render) makes of an object's colour, model, size and
visible channel, and of a camera's fov channel and near and far clip."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.render import FrameRenderer, image_array
from app.views.scene_painter import MODEL_MESHES
from core.render import RenderSettings
from core.scene import MODELS, Camera, Scene, SceneObject
from core.track import Track

BACKGROUND = (0x1E, 0x1F, 0x22)
SIZE = (240, 240)
BARE = RenderSettings(
    width=SIZE[0], height=SIZE[1], grid=False, paths=False, ticks=False, labels=False, axes=False
)


def _still(value: float) -> Track:
    return Track.from_keys([1.0], [value])


def _scene(distance: float = 10.0, **look) -> Scene:
    """One object at the origin, a camera on +z looking at it along −z (its local forward)."""
    lens = {k: look.pop(k) for k in ("near", "far") if k in look}
    obj = SceneObject("thing", **look)
    camera = Camera("cam", tracks={"z": _still(distance)}, fov=40.0, **lens)
    return Scene(frame_range=(1.0, 48.0), objects=[obj], camera=camera)


def _picture(scene: Scene, frame: float = 1.0, settings: RenderSettings = BARE) -> np.ndarray:
    return image_array(FrameRenderer(scene, settings, "cam").render(frame))


def _drawn(picture: np.ndarray) -> np.ndarray:
    return np.any(picture != BACKGROUND, axis=2)


def test_every_model_of_core_has_a_mesh_and_closed_ones_are_wound_outwards():
    assert set(MODELS) <= set(MODEL_MESHES)
    for name in ("box", "sphere"):
        triangles, shading = MODEL_MESHES[name]
        assert (shading == 2).all()
        normal = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
        assert (np.einsum("tj,tj->t", normal, triangles.mean(axis=1)) > 0.0).all()


def test_a_model_is_drawn_in_the_objects_colour():
    picture = _picture(_scene(colour="#ff0000", model="box"))
    pixels = picture[_drawn(picture)]
    assert pixels.shape[0] > 100
    red = (pixels[:, 0] > 100) & (pixels[:, 1] == 0) & (pixels[:, 2] == 0)
    assert red.mean() > 0.8  # the rest: antialiased edges over the background


def test_a_sphere_covers_the_disc_its_silhouette_projects_to():
    distance, radius = 10.0, 0.7 * 3.0
    picture = _picture(_scene(distance, model="sphere", size=3.0))
    focal = 0.5 * SIZE[1] / math.tan(math.radians(40.0) / 2.0)
    disc = focal * radius / math.sqrt(distance**2 - radius**2)  # a sphere's silhouette, by hand
    polygon = 12 / (2 * math.pi) * math.sin(2 * math.pi / 12)  # the 12-sided ring's share
    area = _drawn(picture).sum()
    assert polygon * math.pi * disc**2 * 0.9 < area < math.pi * disc**2 * 1.02
    ys, xs = np.nonzero(_drawn(picture))
    assert abs(xs.mean() - SIZE[0] / 2) < 1.0 and abs(ys.mean() - SIZE[1] / 2) < 1.0


def test_size_scales_the_drawn_model_as_perspective_says():
    focal = 0.5 * SIZE[1] / math.tan(math.radians(40.0) / 2.0)
    for size in (1.0, 2.0, 3.0):
        ys, xs = np.nonzero(_drawn(_picture(_scene(model="box", size=size))))
        side = focal * 1.2 * size / (10.0 - 0.6 * size)  # the front face, seen straight on
        for extent in (xs.max() - xs.min() + 1, ys.max() - ys.min() + 1):
            assert side <= extent <= side + 3.0, size  # + the 1-px outline, antialiased


def test_model_none_draws_nothing_and_axes_draws_the_axes_even_when_they_are_off():
    assert not _drawn(_picture(_scene(model="none"))).any()
    picture = _picture(_scene(model="axes"))
    assert _drawn(picture).sum() > 20
    assert _drawn(_picture(_scene(model="dart"))).sum() > 20


def test_a_hidden_object_is_not_drawn_from_its_key_to_the_next():
    visible = Track.from_keys([1.0, 10.0, 20.0], [1.0, 0.0, 1.0])
    scene = _scene(model="box", tracks={"visible": visible})
    assert _drawn(_picture(scene, 9.0)).sum() > 100
    assert not _drawn(_picture(scene, 10.0)).any()
    assert not _drawn(_picture(scene, 19.5)).any()
    assert _drawn(_picture(scene, 20.0)).sum() > 100


def test_a_hidden_camera_frustum_is_not_drawn_in_the_free_view():
    scene = _scene(model="none")
    free = RenderSettings(width=240, height=240, grid=False, ticks=False, labels=False, axes=False)
    shown = _drawn(image_array(FrameRenderer(scene, free).render(1.0))).sum()
    scene.camera.set_track("visible", Track.from_keys([1.0], [0.0]))
    hidden = _drawn(image_array(FrameRenderer(scene, free).render(1.0))).sum()
    assert shown > 50 and hidden == 0


def test_the_fov_channel_zooms_the_camera_view():
    zoom = Track.from_keys([1.0, 21.0], [40.0, 20.0], interpolation="linear")
    scene = _scene(model="box")
    scene.camera.set_track("fov", zoom)
    renderer = FrameRenderer(scene, BARE, "cam")
    assert renderer.view(1.0).fov == 40.0 and renderer.view(11.0).fov == pytest.approx(30.0)
    wide = _drawn(image_array(renderer.render(1.0))).sum()
    narrow = _drawn(image_array(renderer.render(21.0))).sum()
    ratio = (math.tan(math.radians(20.0)) / math.tan(math.radians(10.0))) ** 2
    assert narrow / wide == pytest.approx(ratio, rel=0.08)


def test_near_and_far_clip_what_the_camera_sees():
    assert _drawn(_picture(_scene(10.0, model="box", near=1.0, far=100.0))).any()
    assert not _drawn(_picture(_scene(10.0, model="box", far=8.0))).any()
    assert not _drawn(_picture(_scene(10.0, model="box", near=12.0))).any()
    view = FrameRenderer(_scene(far=50.0), BARE, "cam").view(1.0)
    assert (view.near, view.far) == (0.05, 50.0)


def test_an_objects_key_shape_is_drawn_in_its_own_space_at_the_in_between():
    """A 2×2 square key shape turning into a 4×4 one (linear): at the middle frame the drawn
    outline is the 3×3 square, projected as a pinhole camera 10 units away sees it (by hand:
    f = (H/2)/tan(fov/2), x' = W/2 + f·x/10, y' = H/2 − f·y/10), in the object's colour."""
    from core.shape import Shape, ShapeKeys

    def square(half: float) -> Shape:
        return Shape([[-half, -half], [half, -half], [half, half], [-half, half]], closed=True)

    scene = _scene(colour="#00ff00", model="shape")  # the outline alone
    scene.objects["thing"].set_shape(
        ShapeKeys([1.0, 47.0], [square(1.0), square(2.0)], interpolation="linear")
    )
    renderer = FrameRenderer(scene, BARE, "cam")
    picture = image_array(renderer.render(24.0))
    drawn = renderer.painter.drawn_shapes["thing"]
    focal = (SIZE[1] / 2) / math.tan(math.radians(40.0) / 2)
    corner = 1.5 * focal / 10.0
    low, high = drawn.min(axis=0), drawn.max(axis=0)
    np.testing.assert_allclose(low, [SIZE[0] / 2 - corner, SIZE[1] / 2 - corner], atol=1e-6)
    np.testing.assert_allclose(high, [SIZE[0] / 2 + corner, SIZE[1] / 2 + corner], atol=1e-6)
    on_edge = np.minimum(np.abs(drawn - low), np.abs(drawn - high)).min(axis=1)
    assert on_edge.max() < 1e-6  # every outline point on the square's boundary
    pixels = picture[_drawn(picture)]
    assert ((pixels[:, 1] > 150) & (pixels[:, 0] < 60)).sum() > 4 * corner  # the green outline
