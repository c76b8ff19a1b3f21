"""The ``export`` and ``import`` commands: the files, the printed tables, the exit codes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app import cli
from core.gltf import read_gltf
from core.scene_io import load_scene

EXAMPLES = Path(__file__).resolve().parent.parent / "resources" / "examples"


def _run(argv, capsys):
    code = cli.main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_export_writes_the_file_and_prints_the_fidelity_table(suffix, tmp_path, capsys):
    out = tmp_path / f"ball{suffix}"
    code, text, err = _run(["export", EXAMPLES / "bouncing_ball.json", "-o", out], capsys)
    assert code == cli.EXIT_OK, err
    lines = text.splitlines()
    assert lines[0] == f"exported: {out} (frames 1:72)"
    assert lines[1].split() == [
        "node",
        "channel",
        "sampler",
        "keys",
        "max",
        "deviation",
        "tolerance",
    ]
    assert lines[2].split()[:4] == ["ball", "translation", "CUBICSPLINE", "(exact)"]
    assert lines[3].split()[:3] == ["ball", "scale", "LINEAR"]
    assert "world transforms read back against the bake" in lines[-1]
    asset = read_gltf(out)
    assert [n.name for n in asset.nodes][:1] == ["ball"]


def test_export_linear_sampling_and_a_frame_range(tmp_path, capsys):
    out = tmp_path / "ball.glb"
    argv = ["export", EXAMPLES / "bouncing_ball.json", "-o", out, "--frames", "10:30"]
    code, text, _ = _run([*argv, "--sampling", "linear", "--tolerance", "1e-3"], capsys)
    assert code == 0 and "(frames 10:30)" in text and "CUBICSPLINE" not in text
    times = read_gltf(out).channels[0].sampler.times
    assert times[0] * 24 == pytest.approx(10.0) and times[-1] * 24 == pytest.approx(30.0)


def test_export_refuses_other_suffixes_and_bad_scenes(tmp_path, capsys):
    code, _, err = _run(["export", EXAMPLES / "robot_arm.json", "-o", tmp_path / "x.fbx"], capsys)
    assert code == cli.EXIT_BAD_INPUT and "expected a .glb or .gltf file name" in err
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    code, _, err = _run(["export", bad, "-o", tmp_path / "x.glb"], capsys)
    assert code == cli.EXIT_BAD_INPUT and err.startswith(f"{bad}: ")


def test_import_writes_a_scene_that_bakes_like_the_exported_one(tmp_path, capsys):
    glb, scene_file = tmp_path / "arm.glb", tmp_path / "arm.json"
    assert _run(["export", EXAMPLES / "robot_arm.json", "-o", glb], capsys)[0] == 0
    code, text, err = _run(["import", glb, "-o", scene_file, "--fps", "24"], capsys)
    assert code == 0, err
    assert text.splitlines()[0] == f"imported: {glb}: 3 object(s), no camera"
    original, imported = load_scene(EXAMPLES / "robot_arm.json"), load_scene(scene_file)
    frames = np.arange(1.0, 49.0)
    a, b = original.bake(frames), imported.bake(frames)
    for name in a:
        assert np.abs(a[name]["position"] - b[name]["position"]).max() < 2e-3


def test_import_of_a_bad_file_exits_2_naming_the_json_path(tmp_path, capsys):
    glb = tmp_path / "ball.glb"
    _run(["export", EXAMPLES / "bouncing_ball.json", "-o", glb], capsys)
    data = bytearray(glb.read_bytes())
    code, _, err = _run(
        ["import", _write(tmp_path / "cut.glb", bytes(data[:100])), "-o", tmp_path / "o.json"],
        capsys,
    )
    assert code == cli.EXIT_BAD_INPUT and "truncated" in err
    gltf = tmp_path / "ball.gltf"
    _run(["export", EXAMPLES / "bouncing_ball.json", "-o", gltf], capsys)
    text = gltf.read_text().replace('"interpolation":"LINEAR"', '"interpolation":"SPLINE"', 1)
    code, _, err = _run(
        ["import", _write(tmp_path / "b.gltf", text.encode()), "-o", tmp_path / "o.json"], capsys
    )
    assert code == cli.EXIT_BAD_INPUT
    assert "b.gltf: animations[0].samplers[1].interpolation: expected one of" in err
    code, _, err = _run(["import", tmp_path / "missing.glb", "-o", tmp_path / "o.json"], capsys)
    assert code == cli.EXIT_BAD_INPUT and "missing.glb" in err


def _write(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path
