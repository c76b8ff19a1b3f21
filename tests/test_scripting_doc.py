"""docs/scripting.md: its Python examples, run in order as one script, do what the text says."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from app.cli import main
from core.scene_io import load_scene

DOC = Path(__file__).resolve().parent.parent / "docs" / "scripting.md"


def test_the_examples_run_as_one_script_and_build_what_they_say(
    tmp_path, capsys, monkeypatch
) -> None:
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text("utf-8"), flags=re.DOTALL)
    assert len(blocks) >= 10
    script = tmp_path / "doc.py"
    script.write_text("\n".join(blocks), "utf-8")
    out = tmp_path / "out.json"
    monkeypatch.chdir(tmp_path)  # the rendering example writes its frames/ here
    code = main(["run", str(script), "-o", str(out)])
    printed = capsys.readouterr()
    assert code == 0, printed.err
    assert "rendered 3 frames" in printed.out
    pictures = sorted(p.name for p in (tmp_path / "frames").iterdir())
    assert pictures == ["frame_0001.png", "frame_0024.png", "frame_0048.png"]
    assert (tmp_path / "frames" / "frame_0024.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert printed.out.startswith("glider fastest at frame ")
    scene = load_scene(out)
    assert list(scene.objects) == ["body", "arm", "follower", "glider", "flag"]
    assert scene.objects["arm"].parent == "body" and scene.camera is not None
    frames = scene.default_frames()
    channels = scene.channels(frames)
    np.testing.assert_allclose(channels["follower"]["y"], channels["body"]["y"] * 0.5 + 1.0)
    arm_z = scene.objects["arm"].tracks["z"]
    np.testing.assert_allclose(arm_z.values, np.sin(np.arange(1.0, 46.0, 4.0) / 8))
    assert "scale" in scene.objects["arm"].tracks  # baked to keys by to_keys
    assert scene.objects["glider"].expressions["bank"].text == "-20 * sin(glider.x / 3)"
    baked = scene.bake(frames)
    np.testing.assert_allclose(
        baked["camera"]["position"][:, 1], 3 + baked["glider"]["position"][:, 1], atol=1e-12
    )
    flag = scene.shapes(np.array([1.0, 12.5, 24.0, 48.0]))["flag"]
    area = 0.5 * np.sum(
        flag[..., 0] * np.roll(flag[..., 1], -1, 1) - np.roll(flag[..., 0], -1, 1) * flag[..., 1], 1
    )
    np.testing.assert_allclose(area, 4.0, atol=1e-9)  # intrinsic: the square keeps its size
    turn = np.degrees(np.arctan2(flag[:, 0, 1], flag[:, 0, 0])) - 45.0
    np.testing.assert_allclose(turn, [0.0, 45.0, 90.0, 0.0], atol=1e-9)
    body, arm, camera = scene.objects["body"], scene.objects["arm"], scene.camera
    assert (body.colour, body.model, body.size, arm.model) == ("#e05a47", "box", 1.5, "sphere")
    assert arm.visible([29.0, 30.0]).tolist() == [True, False]
    assert (camera.fov_at(1.0), camera.fov_at(48.0), camera.near, camera.far) == (
        35.0, 20.0, 0.1, 200.0,
    )  # fmt: skip
