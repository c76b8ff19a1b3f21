"""The offscreen renderer: the viewport's own drawing, what each setting draws, where things are."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app import theme
from app.document import Document
from app.render import FrameRenderer, encode_png, frame_lattice, image_array
from app.views.viewport import Viewport
from core.render import DEFAULT_BACKGROUND, RenderSettings
from core.scene_io import load_scene

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"
BACKGROUND = (0x1E, 0x1F, 0x22)


@pytest.fixture
def showcase():
    return load_scene(EXAMPLES / "showcase.json")


def _drawn(image) -> np.ndarray:
    """Mask of the pixels that are not the default background."""
    return np.any(image_array(image) != BACKGROUND, axis=2)


def test_the_default_background_is_the_editor_theme():
    assert DEFAULT_BACKGROUND == theme.BACKGROUND


def test_the_viewport_widget_and_a_render_draw_the_same_picture(qtbot, showcase):
    document = Document(showcase)
    viewport = Viewport(document)
    qtbot.addWidget(viewport)
    viewport.resize(320, 200)
    viewport.show()
    qtbot.waitExposed(viewport)
    document.set_current_frame(40.0)
    viewport.set_camera_view(True)
    widget = viewport.grab().toImage()
    settings = viewport.painter.settings.with_changes(width=320, height=200)
    renderer = FrameRenderer(showcase, settings, "camera")
    renderer.painter.font = viewport.font()
    image = renderer.render(40.0, viewport.current_view())
    a, b = image_array(widget), image_array(image)
    assert a.shape == b.shape == (200, 320, 3)
    outside = np.ones(a.shape[:2], dtype=bool)
    for child in (viewport._camera_button, viewport._local_button):  # widgets over the drawing
        button = child.geometry()
        outside[button.top() : button.bottom() + 1, button.left() : button.right() + 1] = False
    assert outside.mean() > 0.85
    assert np.array_equal(a[outside], b[outside])
    assert _drawn(image).mean() > 0.05  # and it is not an empty picture


def test_each_object_is_drawn_where_the_camera_sees_it(showcase):
    renderer = FrameRenderer(
        showcase, RenderSettings(width=640, height=360, labels=False), "camera"
    )
    frame = 60.0
    image = renderer.render(frame)
    view = renderer.view(frame)
    poses = showcase.evaluate(frame)
    drawn = _drawn(image)
    seen = 0
    for name in showcase.objects:
        (x, y), depth = view.project(poses[name][0][None])[0][0], view.to_camera(poses[name][0])[2]
        if depth > 0 and 3 <= x < 637 and 3 <= y < 357:
            seen += 1
            window = drawn[int(y) - 3 : int(y) + 4, int(x) - 3 : int(x) + 4]
            assert window.any(), f"{name} is not drawn at its projected origin ({x:.0f}, {y:.0f})"
    assert seen >= 5


def test_each_part_can_be_switched_off(showcase):
    def pixels(**changes) -> int:
        settings = RenderSettings(width=480, height=270).with_changes(**changes)
        return int(_drawn(FrameRenderer(showcase, settings).render(30.0)).sum())

    everything = pixels()
    nothing = pixels(grid=False, paths=False, ticks=False, labels=False, axes=False)
    assert 0 < nothing < everything
    for part in ("grid", "paths", "ticks", "labels", "axes"):
        assert pixels(**{part: False}) < everything, part
    assert pixels(paths=False, ticks=False) < pixels(ticks=False) < everything


def test_the_background_is_the_settings_colour(showcase):
    image = FrameRenderer(showcase, RenderSettings(width=200, height=100, background="#204060"))
    colours = image_array(image.render(1.0)).reshape(-1, 3)
    values, counts = np.unique(colours, axis=0, return_counts=True)
    assert tuple(values[np.argmax(counts)]) == (0x20, 0x40, 0x60)


def test_the_camera_view_follows_the_camera_and_the_perspective_stays(showcase):
    through = FrameRenderer(showcase, RenderSettings(width=160, height=90), "camera")
    free = FrameRenderer(showcase, RenderSettings(width=160, height=90))
    assert not np.array_equal(through.view(1.0).eye, through.view(200.0).eye)
    assert np.array_equal(free.view(1.0).eye, free.view(200.0).eye)
    assert encode_png(through.render(5.0)) != encode_png(free.render(5.0))


def test_a_frame_off_the_lattice_is_evaluated_alone_and_looks_the_same(showcase):
    settings = RenderSettings(width=160, height=90)
    on = image_array(FrameRenderer(showcase, settings, "camera").render(12.0))
    shifted = FrameRenderer(showcase, settings, "camera", frame_lattice(0.5, 1.0))
    off = image_array(shifted.render(12.0))  # 12 is not on 0.5 + m: scene.evaluate(12)
    assert np.any(on != off, axis=2).mean() < 0.001


def test_an_unknown_camera_is_refused(showcase):
    with pytest.raises(ValueError, match="no camera named 'eye'"):
        FrameRenderer(showcase, camera="eye")


def test_render_to_folder_writes_the_pictures_the_renderer_draws_named_as_the_cli_names_them(
    tmp_path,
):
    from app.render import render_to_folder

    scene = load_scene(Path(__file__).resolve().parents[2] / "resources/examples/robot_arm.json")
    settings = RenderSettings(width=160, height=90)
    files = render_to_folder(scene, [2.5, 1.0], tmp_path / "out", settings=settings)
    assert [f.name for f in files] == ["frame_0002.500.png", "frame_0001.000.png"]
    camera = scene.camera.name if scene.camera is not None else None
    for frame, file in zip((2.5, 1.0), files, strict=True):
        expected = encode_png(FrameRenderer(scene, settings, camera).render(frame))
        assert file.read_bytes() == expected
    with pytest.raises(ValueError, match="at least one frame"):
        render_to_folder(scene, [], tmp_path / "none")
