"""Every script of resources/examples/scripts runs with `inbetweener run` and does its job."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from app.cli import main
from core.expressions import noise
from core.orientation import LOCAL_FORWARD
from core.quaternion import rotate_vectors
from core.scene import Scene
from core.scene_io import load_scene

SCRIPTS = Path(__file__).resolve().parent.parent / "resources" / "examples" / "scripts"


def _forward(scene: Scene, name: str, frames: np.ndarray) -> np.ndarray:
    return rotate_vectors(scene.bake(frames)[name]["orientation"], np.asarray(LOCAL_FORWARD))


def _looks_at(scene: Scene, viewer: str, target: str, frames: np.ndarray) -> None:
    baked = scene.bake(frames)
    towards = baked[target]["position"] - baked[viewer]["position"]
    towards /= np.linalg.norm(towards, axis=1, keepdims=True)
    np.testing.assert_allclose(_forward(scene, viewer, frames), towards, atol=1e-9)


def hierarchy(scene: Scene) -> None:
    frames = scene.default_frames()
    upper = scene.objects["upper"].tracks["bank"]
    np.testing.assert_array_equal(upper.frames, np.arange(1.0, 46.0, 4.0))
    np.testing.assert_allclose(upper.values, 40 * np.sin(upper.frames / 6), atol=1e-12)
    channels = scene.channels(frames)
    np.testing.assert_allclose(channels["forearm"]["bank"], 0.5 * channels["upper"]["bank"])
    baked = scene.bake(frames)
    arm = np.linalg.norm(baked["forearm"]["position"] - baked["upper"]["position"], axis=1)
    np.testing.assert_allclose(arm, 1.5, atol=1e-12)  # a rigid hierarchy
    np.testing.assert_allclose(baked["upper"]["position"], [[0, 2, 0]] * len(frames), atol=1e-12)
    assert scene.camera is not None and scene.camera.fov == 30.0
    _looks_at(scene, "camera", "forearm", frames)


def function_of_time(scene: Scene) -> None:
    frames = scene.default_frames()
    channels = scene.channels(frames)
    height = 4 * np.abs(np.sin(frames / 24 * np.pi))
    np.testing.assert_allclose(channels["ball"]["y"], height, atol=1e-12)
    across = scene.objects["ball"].tracks["x"]
    np.testing.assert_array_equal(across.frames, np.arange(1.0, 68.0, 6.0))
    np.testing.assert_allclose(across.values, across.frames / 12, atol=1e-15)
    baked = scene.bake(frames)
    np.testing.assert_array_equal(baked["shadow"]["position"][:, 0], channels["ball"]["x"])
    np.testing.assert_allclose(baked["shadow"]["scale"], 1 - 0.15 * height, atol=1e-12)
    wobble = scene.objects["shadow"].tracks["wobble"]  # baked to keys
    assert "wobble" not in scene.objects["shadow"].expressions
    np.testing.assert_array_equal(wobble.frames, np.arange(1.0, 72.0, 2.0))
    np.testing.assert_allclose(wobble.values, 0.2 * noise(wobble.frames / 10), atol=1e-15)


def path_and_timing(scene: Scene) -> None:
    glider = scene.objects["glider"]
    joints = np.array([[0, 0, 0], [6, 2, -4], [12, 3, 0], [18, 1, 6], [24, 0, 0]], float)
    at = np.array([1.0, 20.0, 50.0, 70.0, 96.0])
    baked = scene.bake(at)
    np.testing.assert_allclose(baked["glider"]["position"], joints, atol=1e-7)
    tangent = glider.position.path.evaluate(glider.position.u_at(at), 1)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    np.testing.assert_allclose(_forward(scene, "glider", at), tangent, atol=1e-7)
    np.testing.assert_allclose(
        scene.channels(at)["glider"]["bank"], -25 * np.sin(joints[:, 0] / 4), atol=1e-7
    )
    _looks_at(scene, "camera", "glider", scene.default_frames())


def _on_outline(points: np.ndarray, outline: np.ndarray, closed: bool) -> None:
    """Every point lies on the outline's polyline (to 1e-9)."""
    ring = np.vstack([outline, outline[:1]]) if closed else outline
    a, b = ring[:-1], ring[1:]
    for p in points:
        t = np.clip(np.einsum("ed,ed->e", p - a, b - a) / np.einsum("ed,ed->e", b - a, b - a), 0, 1)
        assert np.min(np.linalg.norm(p - (a + t[:, None] * (b - a)), axis=1)) < 1e-9, p


def shapes(scene: Scene) -> None:
    bloom, ribbon = scene.objects["bloom"].shape, scene.objects["ribbon"].shape
    assert bloom is not None and ribbon is not None
    star, flower, turned = (shape.points for shape in bloom.shapes)
    assert (bloom.point_count, bloom.interpolation, ribbon.point_count) == (40, "intrinsic", 12)
    frames = np.arange(1.0, 97.0)
    outline = scene.shapes(frames)["bloom"]
    assert outline.shape == (96, 40, 2)
    assert np.all(outline[:12] == outline[0]) and np.all(outline[35:60] == outline[35])
    _on_outline(outline[0], star, True)
    _on_outline(outline[47], flower, True)
    _on_outline(outline[-1], turned, True)
    tips = [int(np.argmin(np.linalg.norm(outline[47] - flower[8 * k], axis=1))) for k in range(5)]
    np.testing.assert_allclose(outline[47, tips], flower[::8], atol=1e-12)
    np.testing.assert_allclose(outline[-1, tips], turned[::2], atol=1e-9)  # the hints hold
    # In between, the intrinsic star keeps its tips near radius 2 while it turns.
    closing = outline[60:]
    radius = np.linalg.norm(closing[:, tips], axis=2)
    assert np.all(radius > 1.85) and np.all(radius < 2.05)
    stroke = scene.shapes(np.array([1.0, 40.0, 96.0]))["ribbon"]
    np.testing.assert_allclose(stroke[0], ribbon.shapes[0].points, atol=1e-12)
    for got, key in zip(stroke, ribbon.shapes, strict=True):
        _on_outline(got, key.points, False)
    np.testing.assert_allclose(scene.bake(40.0)["ribbon"]["position"], [5, 0, 0])


FACTS: dict[str, Callable[[Scene], None]] = {
    "hierarchy.py": hierarchy,
    "function_of_time.py": function_of_time,
    "path_and_timing.py": path_and_timing,
    "shapes.py": shapes,
}


def test_every_script_has_its_facts_checked() -> None:
    assert sorted(p.name for p in SCRIPTS.glob("*.py")) == sorted(FACTS)


@pytest.mark.parametrize("name", sorted(FACTS))
def test_example_script_runs_and_does_what_it_says(name, tmp_path, capsys) -> None:
    out = tmp_path / "out.json"
    code = main(["run", str(SCRIPTS / name), "-o", str(out)])
    printed = capsys.readouterr()
    assert code == 0, printed.err
    assert printed.err == "" and printed.out
    FACTS[name](load_scene(out))
