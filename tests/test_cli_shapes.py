"""The bake of shaped objects: each frame's outline in JSON (a list of point lists) and in CSV
(one column per coordinate), equal to the scene's own in-betweens."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np

from app.cli import bake_columns, bake_data, bake_frames, main
from core.scene_io import load_scene

SHAPES = Path(__file__).resolve().parent / "data" / "good" / "shape_keys.json"


def _run(argv, capsys):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_json_bake_writes_each_shaped_objects_outline_per_frame(capsys):
    code, out, err = _run(["bake", str(SHAPES), "--frames", "1:48", "--step", "2"], capsys)
    assert (code, err) == (0, "")
    parsed = json.loads(out)
    scene = load_scene(SHAPES)
    frames = np.array(parsed["frames"])
    expected = scene.shapes(frames)
    assert set(expected) == {"blob", "stroke"}
    for name, outline in expected.items():
        baked = parsed["objects"][name]
        assert list(baked) == ["position", "orientation", "speed", "shape"]
        assert np.array_equal(np.array(baked["shape"]), outline)  # bit-exact
    assert np.array(parsed["objects"]["blob"]["shape"]).shape == (24, 5, 2)
    assert np.array(parsed["objects"]["stroke"]["shape"]).shape == (24, 9, 3)


def test_csv_bake_has_one_column_per_shape_coordinate(capsys):
    code, out, err = _run(["bake", str(SHAPES), "--format", "csv"], capsys)
    assert (code, err) == (0, "")
    rows = list(csv.reader(io.StringIO(out)))
    header, table = rows[0], np.array(rows[1:], dtype=np.float64)
    scene = load_scene(SHAPES)
    outline = scene.shapes(table[:, 0])["blob"]
    for i in range(outline.shape[1]):
        for axis, a in enumerate("xy"):
            column = header.index(f"blob.shape[{i}].{a}")
            assert np.array_equal(table[:, column], outline[:, i, axis])
    assert "blob.shape[0].z" not in header and "stroke.shape[8].z" in header
    assert "blob.shape[5].x" not in header  # five points, no more


def test_objects_without_shapes_bake_as_before():
    scene = load_scene(SHAPES)
    scene.node("blob").shape = None
    data = bake_data(scene, bake_frames(1, 3))
    assert "shape" not in data["objects"]["blob"]
    names, _ = bake_columns(data)
    assert not any(name.startswith("blob.shape") for name in names)


def test_info_lists_the_shaped_objects(capsys):
    code, out, err = _run(["info", str(SHAPES)], capsys)
    assert (code, err) == (0, "")
    table = out[out.index("shapes: 2") :].splitlines()
    assert table[1].split() == ["name", "keys", "frames", "points", "interpolation"]
    assert table[2].split() == ["blob", "3", "1:48", "5", "closed", "2-D", "intrinsic"]
    assert table[3].split() == ["stroke", "2", "1:12", "9", "open", "3-D", "spline"]
