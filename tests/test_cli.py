"""The ``inbetweener`` command line: version, editor start-up, validate, info and bake, exit
codes, no Qt."""

import csv
import io
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import core
from app import cli
from app.cli import (
    MAX_BAKE_FRAMES,
    InputError,
    bake_columns,
    bake_data,
    bake_frames,
    format_bake_csv,
    format_bake_json,
    main,
    parse_frame_range,
)
from app.describe import describe_scene
from core.orientation import KeyedOrientation, LookAtOrientation, PathOrientation
from core.paths import make_path
from core.quaternion import Quaternion
from core.scene import Camera, Marker, Scene, SceneObject
from core.splines import linear
from core.timing import EaseTiming, PathMotion
from core.track import Track

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "resources" / "examples"
ACCELERATE = EXAMPLES / "accelerate_then_stop.json"
QT_MODULES = ("PySide6", "shiboken6", "pyqtgraph")


def _run(argv, capsys):
    """main(argv) → (exit code, stdout, stderr); argparse's SystemExit gives its code."""
    try:
        code = main(argv)
    except SystemExit as stop:
        code = stop.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _scene() -> Scene:
    """A glider on a curve with a bank and an extra channel, a child, and a camera following it."""
    path = make_path("catmull-rom", [[0, 0, 0], [4, 1, -2], [8, 0, -3], [12, 2, 0]])
    glider = SceneObject(
        "glider",
        position=PathMotion(path, EaseTiming.from_speed_constraints(1, 8, 20)),
        orientation=PathOrientation("rotation-minimizing"),
        tracks={
            "bank": Track.from_keys([1, 10, 20], [0.0, 30.0, 0.0]),
            "flap": Track.from_keys([1, 5], [0.0, 1.0], extrapolation="oscillate"),
        },
    )
    spin = KeyedOrientation(
        [1, 20], [Quaternion.identity(), Quaternion.from_axis_angle([0, 0, 1], 3)]
    )
    prop = SceneObject(
        "prop", parent="glider", orientation=spin, tracks={"z": Track.from_keys([1], [-0.5])}
    )
    camera = Camera(
        "camera",
        orientation=LookAtOrientation("glider"),
        tracks={"x": Track.from_keys([1, 20], [-3.0, 3.0]), "z": Track.from_keys([1], [10.0])},
        fov=35.0,
    )
    return Scene(fps=24, frame_range=(1, 20), objects=[glider, prop], camera=camera)


def _save(scene: Scene, path: Path) -> Path:
    from core.scene_io import save_scene

    save_scene(scene, path)
    return path


# -- version and usage -----------------------------------------------------------------------


def test_version_flag_prints_the_package_version(capsys):
    code, out, _ = _run(["--version"], capsys)
    assert code == 0
    assert out.strip() == f"inbetweener {core.__version__}"


def test_help_names_the_program_and_its_commands(capsys):
    code, out, _ = _run(["--help"], capsys)
    assert code == 0
    assert "usage: inbetweener" in out
    for command in ("validate", "info", "bake"):
        assert command in out
    for editor in ("SCENE", "--screenshot", "--size"):
        assert editor in out


# -- starting the editor (recorded, never started here: the real start-up is tested in -------
# -- tests/app/test_main_window.py, in a subprocess) ------------------------------------------


@pytest.fixture
def editor_starts(monkeypatch):
    """Replace the editor's start with a recorder: a list of (scene, screenshot, size)."""
    calls = []

    def start(scene, screenshot, size):
        calls.append((scene, screenshot, size))
        return 0

    monkeypatch.setattr(cli, "_start_editor", start)
    return calls


def test_no_arguments_starts_the_editor_on_the_built_in_example(editor_starts, capsys):
    code, out, err = _run([], capsys)
    assert code == 0, err
    assert editor_starts == [(None, None, None)]
    assert out == ""


def test_a_scene_argument_starts_the_editor_on_it(editor_starts, capsys):
    code, _, err = _run([str(ACCELERATE)], capsys)
    assert code == 0, err
    assert editor_starts == [(str(ACCELERATE), None, None)]


def test_a_scene_named_like_no_command_is_not_taken_for_one(editor_starts, tmp_path, capsys):
    scene = _save(Scene(), tmp_path / "information.json")
    code, _, err = _run([str(scene)], capsys)
    assert code == 0, err
    assert editor_starts == [(str(scene), None, None)]


@pytest.mark.parametrize(
    "argv",
    [
        ["--screenshot", "shot.png", "SCENE", "--size", "640x480"],
        ["SCENE", "--size=640x480", "--screenshot=shot.png"],
        ["--size", "640x480", "--screenshot", "shot.png", "--", "SCENE"],
    ],
    ids=["options-first", "equals", "double-dash"],
)
def test_screenshot_takes_a_path_a_scene_and_a_size(argv, editor_starts, capsys):
    argv = [str(ACCELERATE) if a == "SCENE" else a for a in argv]
    code, _, err = _run(argv, capsys)
    assert code == 0, err
    assert editor_starts == [(str(ACCELERATE), "shot.png", (640, 480))]


def test_screenshot_without_a_scene_shows_the_example(editor_starts, capsys):
    code, _, err = _run(["--screenshot", "shot.png"], capsys)
    assert code == 0, err
    assert editor_starts == [(None, "shot.png", None)]


def test_the_editor_exit_code_is_the_command_s(monkeypatch, capsys):
    monkeypatch.setattr(cli, "_start_editor", lambda *_: 7)
    assert _run([], capsys)[0] == 7


@pytest.mark.parametrize("size", ["640", "0x480", "640x", "axb", "99999x10", "-640x480"])
def test_a_bad_window_size_exits_2_without_starting_the_editor(size, editor_starts, capsys):
    code, _, err = _run(["--screenshot", "shot.png", f"--size={size}"], capsys)
    assert code == 2
    assert "--size" in err
    assert editor_starts == []


def test_a_missing_scene_exits_2_without_starting_the_editor(editor_starts, tmp_path, capsys):
    missing = tmp_path / "nowhere.json"
    code, out, err = _run([str(missing)], capsys)
    assert code == 2
    assert (out, err) == ("", f"{missing}: no such file\n")
    assert editor_starts == []


def test_a_folder_is_not_a_scene(editor_starts, tmp_path, capsys):
    code, _, err = _run([str(tmp_path)], capsys)
    assert code == 2
    assert err.startswith(f"{tmp_path}: ")
    assert editor_starts == []


def test_screenshot_options_do_not_go_with_a_command(editor_starts, capsys):
    code, _, err = _run(["--screenshot", "shot.png", "info", str(ACCELERATE)], capsys)
    assert code == 2
    assert "leave out the command" in err
    assert editor_starts == []


def test_a_crash_of_the_editor_asks_for_a_report(monkeypatch, capsys):
    monkeypatch.setattr(cli, "_start_editor", _explode)
    code, _, err = _run([], capsys)
    assert code == 1
    assert "internal error: RuntimeError: kaboom" in err
    assert "please report" in err


def test_an_editor_that_cannot_import_says_so_and_names_the_headless_commands(monkeypatch, capsys):
    def missing(*_):
        raise ImportError("libEGL.so.1: cannot open shared object file")

    monkeypatch.setattr(cli, "_start_editor", missing)
    code, _, err = _run([], capsys)
    assert code == 1
    assert "the editor cannot start: libEGL.so.1" in err
    assert "validate, info and bake" in err


def test_parse_window_size_reads_width_by_height():
    assert cli.parse_window_size("1280x800") == (1280, 800)
    assert cli.parse_window_size(" 64 X 48 ") == (64, 48)
    assert cli.parse_window_size("16384×1") == (16384, 1)


def test_unknown_option_fails_with_usage(capsys):
    code, _, err = _run(["--no-such-option"], capsys)
    assert code == 2
    assert "unrecognized arguments" in err


def test_unknown_command_fails_with_usage(capsys):
    code, _, err = _run(["paint", "x.json"], capsys)
    assert code == 2
    assert "invalid choice" in err


def test_console_script_is_installed_and_runs():
    script = shutil.which("inbetweener") or shutil.which(
        "inbetweener", path=str(Path(sys.executable).parent)
    )
    assert script is not None, "the inbetweener console script is not installed"
    result = subprocess.run([script, "--version"], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == f"inbetweener {core.__version__}"


# -- --frames and --step ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1:100", (1.0, 100.0)),
        ("-10:2.5", (-10.0, 2.5)),
        ("5:5", (5.0, 5.0)),
        ("12:", (12.0, None)),
        (":40", (None, 40.0)),
        (" 3 : 7 ", (3.0, 7.0)),
    ],
)
def test_frame_range_reads_inclusive_bounds_and_open_sides(text, expected):
    assert parse_frame_range(text) == expected


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("1-100", "FIRST:LAST"),
        ("1:2:3", "FIRST:LAST"),
        ("a:10", "not a number"),
        ("1:nan", "finite"),
        ("1:inf", "finite"),
        ("10:1", "FIRST ≤ LAST"),
    ],
)
def test_bad_frames_syntax_exits_2_with_a_clear_message(text, reason, capsys):
    code, out, err = _run(["bake", "scene.json", f"--frames={text}"], capsys)
    assert code == 2
    assert out == ""
    assert "--frames" in err
    assert reason in err


@pytest.mark.parametrize("step", ["0", "-1", "nan", "inf", "fast"])
def test_step_must_be_a_positive_number(step, capsys):
    code, _, err = _run(["bake", "scene.json", f"--step={step}"], capsys)
    assert code == 2
    assert "--step" in err


def test_frames_step_through_the_range_and_include_the_last_on_the_grid():
    assert bake_frames(1, 5).tolist() == [1.0, 2.0, 3.0, 4.0, 5.0]
    tenths = bake_frames(0.0, 1.0, 0.1)
    assert tenths.shape == (11,)
    assert tenths[-1] == 1.0  # exactly B although 10 × 0.1 rounds above it
    np.testing.assert_allclose(tenths, np.linspace(0.0, 1.0, 11), rtol=0, atol=1e-15)
    assert bake_frames(0.0, 0.3, 0.1)[-1] == 0.3


def test_frames_stop_before_a_last_frame_off_the_grid():
    np.testing.assert_allclose(bake_frames(0.0, 1.0, 0.3), [0.0, 0.3, 0.6, 0.9])
    assert bake_frames(2.0, 2.0, 0.5).tolist() == [2.0]
    assert bake_frames(1.0, 2.5, 2.0).tolist() == [1.0]


def test_frames_are_the_start_plus_whole_steps_not_a_running_sum():
    frames = bake_frames(10.0, 20.0, 0.01)
    assert frames.shape == (1001,)
    k = np.arange(1000)
    assert np.array_equal(frames[:-1], 10.0 + 0.01 * k)


def test_too_many_frames_are_refused():
    with pytest.raises(InputError, match="at most"):
        bake_frames(0.0, 100.0, 100.0 / MAX_BAKE_FRAMES / 2)


# -- bake output -----------------------------------------------------------------------------


def test_bake_data_holds_world_transforms_speed_and_every_track():
    scene = _scene()
    frames = bake_frames(1, 20, 0.5)
    data = bake_data(scene, frames)
    assert data["fps"] == 24.0
    assert list(data["objects"]) == ["glider", "prop", "camera"]
    assert list(data["tracks"]) == [
        "glider.bank", "glider.flap", "prop.z", "camera.x", "camera.z", "camera.fov",
    ]  # fmt: skip
    baked = scene.bake(frames)
    for name, values in data["objects"].items():
        assert set(values) == {"position", "orientation", "speed"}
        for key in values:
            assert np.array_equal(values[key], baked[name][key])
    flap = scene.objects["glider"].tracks["flap"]
    assert np.array_equal(data["tracks"]["glider.flap"], flap.evaluate(frames))


def test_json_bake_has_the_documented_layout_and_exact_floats():
    scene = _scene()
    frames = bake_frames(1, 20, 0.25)
    data = bake_data(scene, frames)
    text = format_bake_json(data)
    parsed = json.loads(text)
    assert list(parsed) == ["fps", "frames", "objects", "tracks"]
    assert parsed["frames"] == frames.tolist()
    for name, values in data["objects"].items():
        assert list(parsed["objects"][name]) == ["position", "orientation", "speed"]
        for key, array in values.items():
            assert np.array_equal(np.array(parsed["objects"][name][key]), array)  # bit-exact
    for name, array in data["tracks"].items():
        assert np.array_equal(np.array(parsed["tracks"][name]), array)
    assert len(text.splitlines()) < 40  # one line per array: readable at any frame count


def test_json_bake_of_a_scene_without_objects_is_valid_json():
    data = bake_data(Scene(fps=30, frame_range=(1, 3)), bake_frames(1, 3))
    assert json.loads(format_bake_json(data)) == {
        "fps": 30.0,
        "frames": [1.0, 2.0, 3.0],
        "objects": {},
        "tracks": {},
    }


def test_json_bake_refuses_non_finite_numbers():
    data = bake_data(_scene(), bake_frames(1, 3))
    data["tracks"]["glider.flap"] = np.array([0.0, math.nan, 1.0])
    with pytest.raises(ValueError):
        format_bake_json(data)


def test_csv_bake_has_a_header_and_one_row_per_frame_with_exact_floats():
    scene = _scene()
    frames = bake_frames(1, 20, 0.5)
    data = bake_data(scene, frames)
    rows = list(csv.reader(io.StringIO(format_bake_csv(data))))
    header, body = rows[0], rows[1:]
    per_object = ["x", "y", "z", "qw", "qx", "qy", "qz", "speed"]
    expected = ["frame"]
    for name in ("glider", "prop", "camera"):
        expected += [f"{name}.{suffix}" for suffix in per_object]
    expected += [
        "glider.bank",
        "glider.flap",
        "prop.tracks.z",
        "camera.tracks.x",
        "camera.tracks.z",
        "camera.fov",
    ]
    assert header == expected
    assert len(body) == frames.size
    table = np.array([[float(cell) for cell in row] for row in body])
    assert np.array_equal(table[:, 0], frames)
    glider = data["objects"]["glider"]
    assert np.array_equal(table[:, 1:4], glider["position"])
    assert np.array_equal(table[:, 4:8], glider["orientation"])
    assert np.array_equal(table[:, 8], glider["speed"])
    assert np.array_equal(table[:, header.index("camera.tracks.x")], data["tracks"]["camera.x"])


def test_csv_track_columns_never_repeat_a_name():
    odd = SceneObject("a.tracks", tracks={"x": Track.from_keys([1], [1.0])})
    other = SceneObject("a", tracks={"tracks.x": Track.from_keys([1], [2.0])})
    scene = Scene(frame_range=(1, 2), objects=[odd, other])
    names, table = bake_columns(bake_data(scene, bake_frames(1, 2)))
    assert len(names) == len(set(names)) == table.shape[1]


def test_bake_keeps_tracks_whose_names_would_collide():
    dotted = SceneObject("a.b", tracks={"c": Track.from_keys([1], [1.0])})
    plain = SceneObject("a", tracks={"b.c": Track.from_keys([1], [2.0])})
    data = bake_data(Scene(frame_range=(1, 2), objects=[dotted, plain]), bake_frames(1, 2))
    assert {k: v.tolist() for k, v in data["tracks"].items()} == {
        "a.b.c": [1.0, 1.0],
        "a.b.c#2": [2.0, 2.0],
    }


def test_csv_quotes_object_names_that_need_it():
    obj = SceneObject('arm, "left"', tracks={"x": Track.from_keys([1], [1.0])})
    text = format_bake_csv(bake_data(Scene(frame_range=(1, 2), objects=[obj]), bake_frames(1, 2)))
    header = next(csv.reader(io.StringIO(text)))
    assert header[1] == 'arm, "left".x'


# -- info ------------------------------------------------------------------------------------


def test_info_describes_objects_tracks_frames_fps_and_path_lengths():
    scene = _scene()
    text = describe_scene(scene, "demo.json")
    assert "scene: demo.json" in text
    assert "fps: 24" in text
    assert "frame range: 1:20 (20 frames)" in text
    assert "objects: 3" in text
    lines = {line.split()[0]: line for line in text.splitlines() if line.startswith("  ")}
    glider = lines["glider"]
    assert "path (catmull-rom, 4 points)" in glider
    assert "speed constraints 1:20 (fastest 8)" in glider
    assert "rotation-minimizing" in glider
    length = scene.objects["glider"].position.length
    assert f"{length:.6g}" in glider
    assert "glider" in lines["prop"].split()[1:]  # the parent column
    assert "keys (2, slerp)" in lines["prop"]
    assert "look-at glider" in lines["camera"]
    assert "fov 35" in lines["camera"]
    assert "tracks: 5" in text
    assert lines["glider.bank"].split()[1:3] == ["3", "1:20"]
    assert "oscillate" in lines["glider.flap"]


def test_info_names_a_script_built_path_by_its_segments():
    motion = PathMotion(linear([[0, 0, 0], [3, 4, 0]]), EaseTiming("linear", 1, 10))
    scene = Scene(frame_range=(1, 10), objects=[SceneObject("dot", position=motion)])
    line = next(line for line in describe_scene(scene).splitlines() if "dot" in line)
    assert "path (cubic, 1 segment), linear 1:10" in line
    assert line.split()[-1] == "5"


def test_info_of_an_empty_scene_says_so():
    text = describe_scene(Scene(fps=25, frame_range=(0, 0)))
    assert "objects: 0" in text and "tracks: 0" in text
    assert "frame range: 0:0 (1 frame)" in text


def test_info_prints_the_preview_range_and_the_markers_in_frame_order(tmp_path, capsys):
    scene = Scene(frame_range=(1, 48), markers=[Marker("land", 40), Marker("take off", 4.5)])
    scene.preview_range = (10.0, 30.0)
    path = _save(scene, tmp_path / "marked.json")
    code, out, err = _run(["info", str(path)], capsys)
    assert code == 0, err
    lines = out.splitlines()
    at = lines.index("markers: 2")
    assert lines[at - 1] == "preview range: 10:30"
    assert lines[at + 1].split() == ["name", "frame"]
    assert lines[at + 2].split() == ["take", "off", "4.5"]
    assert lines[at + 3].split() == ["land", "40"]


def test_info_says_nothing_of_markers_a_scene_has_none_of():
    text = describe_scene(Scene())
    assert "markers" not in text and "preview range" not in text


# -- the commands on files -------------------------------------------------------------------


def test_validate_prints_ok_per_good_file(tmp_path, capsys):
    first = _save(_scene(), tmp_path / "a.json")
    second = _save(Scene(), tmp_path / "b.json")
    code, out, err = _run(["validate", str(first), str(second)], capsys)
    assert code == 0
    assert out.splitlines() == [f"ok: {first}", f"ok: {second}"]
    assert err == ""


def test_validate_reports_every_problem_with_its_json_path_and_exits_2(tmp_path, capsys):
    from core.scene_io import validate_file

    good = _save(_scene(), tmp_path / "good.json")
    data = json.loads(good.read_text())
    bad = tmp_path / "bad.json"
    data["fps"] = "fast"
    data["frame_range"] = "all"
    bad.write_text(json.dumps(data))
    problems = validate_file(bad)
    assert len(problems) >= 1
    code, out, err = _run(["validate", str(good), str(bad)], capsys)
    assert code == 2
    assert out.splitlines() == [f"ok: {good}"]
    assert err.splitlines() == [f"{bad}: {path}: {reason}" for path, reason in problems]


def test_validate_reports_a_missing_file_and_keeps_going(tmp_path, capsys):
    good = _save(Scene(), tmp_path / "good.json")
    missing = tmp_path / "missing.json"
    code, out, err = _run(["validate", str(missing), str(good)], capsys)
    assert code == 2
    assert out.splitlines() == [f"ok: {good}"]
    assert err.startswith(f"{missing}: ")
    assert len(err.splitlines()) == 1


def test_validate_of_truncated_json_exits_2(tmp_path, capsys):
    good = _save(_scene(), tmp_path / "good.json")
    cut = tmp_path / "cut.json"
    cut.write_text(good.read_text()[:200])
    code, _, err = _run(["validate", str(cut)], capsys)
    assert code == 2
    assert err.startswith(f"{cut}: ")


def test_info_reads_a_scene_file(tmp_path, capsys):
    path = _save(_scene(), tmp_path / "scene.json")
    code, out, err = _run(["info", str(path)], capsys)
    assert code == 0, err
    assert out == describe_scene(cli._load(str(path)), str(path))
    assert "glider" in out and "tracks: 5" in out


@pytest.mark.parametrize("command", ["info", "bake"])
def test_a_bad_scene_file_exits_2_with_its_problems(command, tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "inbetweener-scene", "version": 1, "fps": -1}')
    code, out, err = _run([command, str(bad)], capsys)
    assert code == 2
    assert out == ""
    assert err.splitlines() and all(line.startswith(f"{bad}: ") for line in err.splitlines())
    assert "Traceback" not in err


@pytest.mark.parametrize("command", ["info", "bake"])
def test_a_missing_scene_file_exits_2(command, tmp_path, capsys):
    missing = tmp_path / "nowhere.json"
    code, out, err = _run([command, str(missing)], capsys)
    assert code == 2
    assert out == ""
    assert err.startswith(f"{missing}: ")


def test_bake_writes_json_to_stdout_over_the_scene_range(tmp_path, capsys):
    path = _save(_scene(), tmp_path / "scene.json")
    code, out, err = _run(["bake", str(path)], capsys)
    assert code == 0, err
    parsed = json.loads(out)
    assert parsed["frames"] == [float(f) for f in range(1, 21)]
    scene = cli._load(str(path))
    baked = scene.bake(np.arange(1.0, 21.0))
    assert np.array_equal(
        np.array(parsed["objects"]["glider"]["position"]), baked["glider"]["position"]
    )


def test_bake_honours_frames_step_format_and_output(tmp_path, capsys):
    path = _save(_scene(), tmp_path / "scene.json")
    target = tmp_path / "out.csv"
    argv = ["bake", str(path), "--frames", "2:4", "--step", "0.5", "--format", "csv", "-o"]
    code, out, err = _run([*argv, str(target)], capsys)
    assert code == 0, err
    assert out == ""
    rows = list(csv.reader(io.StringIO(target.read_text())))
    assert [float(row[0]) for row in rows[1:]] == [2.0, 2.5, 3.0, 3.5, 4.0]
    leftovers = [p.name for p in tmp_path.iterdir() if p.name not in ("scene.json", "out.csv")]
    assert leftovers == []


def test_bake_takes_a_negative_first_frame_with_or_without_equals(tmp_path, capsys):
    path = _save(_scene(), tmp_path / "scene.json")
    for argv in (["--frames", "-2:0"], ["--frames=-2:0"], ["--step", "0.5", "--frames", "-.5:0"]):
        code, out, err = _run(["bake", str(path), *argv], capsys)
        assert code == 0, err
        assert json.loads(out)["frames"][-1] == 0.0
    code, _, err = _run(["bake", str(path), "--frames", "-x"], capsys)
    assert code == 2


def test_bake_with_an_open_frame_range_uses_the_scene_bound(tmp_path, capsys):
    path = _save(_scene(), tmp_path / "scene.json")
    code, out, _ = _run(["bake", str(path), "--frames=18:"], capsys)
    assert code == 0
    assert json.loads(out)["frames"] == [18.0, 19.0, 20.0]


def test_bake_output_replaces_an_existing_file_whole(tmp_path, capsys):
    path = _save(_scene(), tmp_path / "scene.json")
    target = tmp_path / "bake.json"
    target.write_text("old")
    code, _, _ = _run(["bake", str(path), "-o", str(target)], capsys)
    assert code == 0
    assert json.loads(target.read_text())["fps"] == 24.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bake.json", "scene.json"]  # no .bak


def test_bake_to_an_unwritable_place_exits_2(tmp_path, capsys):
    path = _save(_scene(), tmp_path / "scene.json")
    target = tmp_path / "no" / "such" / "folder" / "bake.json"
    code, _, err = _run(["bake", str(path), "-o", str(target)], capsys)
    assert code == 2
    assert err == (
        f"{target}: cannot write: No such file or directory "
        f"(creating a temporary file in {target.parent})\n"
    )


# -- internal errors -------------------------------------------------------------------------


def _explode(*_args):
    raise RuntimeError("kaboom\nsecond line")


def test_an_internal_error_exits_1_and_asks_for_a_report_without_a_traceback(
    tmp_path, capsys, monkeypatch
):
    monkeypatch.setattr(cli, "_load", _explode)
    code, out, err = _run(["info", str(tmp_path / "x.json")], capsys)
    assert code == 1
    assert out == ""
    assert "internal error: RuntimeError: kaboom" in err
    assert "please report" in err
    assert "Traceback" not in err
    assert "--debug" in err


@pytest.mark.parametrize("where", ["before", "after"])
def test_debug_prints_the_traceback_of_an_internal_error(where, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cli, "_load", _explode)
    scene = str(tmp_path / "x.json")
    argv = ["--debug", "bake", scene] if where == "before" else ["bake", scene, "--debug"]
    code, _, err = _run(argv, capsys)
    assert code == 1
    assert "Traceback" in err and "_explode" in err
    assert "please report" in err


# -- headless: no Qt, in a fresh interpreter -------------------------------------------------


def _probe(argv: list[str]) -> subprocess.CompletedProcess:
    probe = (
        "import sys\n"
        "from app.cli import main\n"
        f"code = main({argv!r})\n"
        f"qt = sorted(m for m in sys.modules if m.split('.')[0] in {QT_MODULES!r})\n"
        "print('QT:' + ','.join(qt), file=sys.stderr)\n"
        "raise SystemExit(code)\n"
    )
    return subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, cwd=ROOT, check=False
    )


@pytest.mark.parametrize(
    "argv",
    [
        ["info", str(ACCELERATE)],
        ["validate", str(ACCELERATE)],
        ["bake", str(ACCELERATE), "--format", "csv"],
        ["bake", str(ACCELERATE)],
    ],
    ids=["info", "validate", "bake-csv", "bake-json"],
)
def test_headless_commands_import_no_qt(argv):
    result = _probe(argv)
    assert result.returncode == 0, result.stderr
    assert result.stdout
    assert result.stderr.strip().splitlines()[-1] == "QT:"


def test_a_missing_scene_for_the_editor_is_reported_without_importing_qt(tmp_path):
    result = _probe([str(tmp_path / "nowhere.json")])
    assert result.returncode == 2
    assert result.stderr.strip().splitlines()[-1] == "QT:"


def test_python_dash_m_runs_the_command_line():
    result = subprocess.run(
        [sys.executable, "-m", "app.cli", "info", str(ACCELERATE)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert "accelerate_then_stop.json" in result.stdout


def test_a_closed_stdout_pipe_ends_the_bake_quietly():
    probe = (
        "import io, sys\n"
        "class Closed(io.TextIOWrapper):\n"
        "    def write(self, text):\n"
        "        raise BrokenPipeError(32, 'Broken pipe')\n"
        "sys.stdout = Closed(io.BytesIO())\n"
        "from app.cli import main\n"
        f"code = main(['bake', {str(ACCELERATE)!r}])\n"
        "print('code', code, file=sys.stderr)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, cwd=ROOT, check=False
    )
    assert result.stderr == "code 1\n"


# -- what the loader refuses (issue 8 §3) ----------------------------------------------------

BAD = ROOT / "tests" / "data" / "bad"


@pytest.mark.parametrize("command", ["validate", "info", "bake"])
def test_an_integer_of_5000_digits_is_bad_input_not_an_internal_error(command, capsys):
    scene = BAD / "huge_integer_frame.json"
    code, out, err = _run([command, str(scene)], capsys)
    assert (code, out) == (2, "")
    assert err == (
        f"{scene}: objects[0].tracks.x.frames[1]: expected a finite number, "
        "got 1000000000…(5001 digits)\n"
    )


@pytest.mark.parametrize("command", ["validate", "info"])
def test_a_device_is_refused_without_reading_it(command, capsys):
    code, out, err = _run([command, "/dev/zero"], capsys)
    assert (code, out) == (2, "")
    assert err == "/dev/zero: a character device, not a scene file (only a regular file is read)\n"


def test_validate_of_a_fifo_without_a_writer_does_not_wait(tmp_path):
    fifo = tmp_path / "scene.json"
    os.mkfifo(fifo)
    result = subprocess.run(
        [sys.executable, "-m", "app.cli", "validate", str(fifo)],
        capture_output=True,
        text=True,
        timeout=30,
        cwd=ROOT,
    )
    assert result.returncode == 2
    assert result.stderr == (
        f"{fifo}: a named pipe (FIFO), not a scene file (only a regular file is read)\n"
    )


@pytest.mark.parametrize("command", ["validate", "info"])
@pytest.mark.parametrize("locale", ["C.UTF-8", "C"])
def test_a_file_name_that_is_not_utf8_is_printed_escaped_as_utf8(command, locale, tmp_path):
    name = os.fsencode(tmp_path) + b"/sc\xffene.json"
    shutil.copy(ROOT / "resources" / "examples" / "bouncing_ball.json", name)
    result = subprocess.run(
        [os.fsencode(sys.executable), b"-m", b"app.cli", command.encode(), name],
        capture_output=True,
        timeout=60,
        cwd=ROOT,
        env={**os.environ, "LC_ALL": locale},
    )
    assert result.returncode == 0, result.stderr
    text = result.stdout.decode("utf-8")  # raises if any byte is not UTF-8
    assert "sc\\udcffene.json" in text


def _vertical_ease_scene(tmp_path: Path) -> Path:
    """An object whose track timing eases in with circ to frame 1: its distance-time curve is
    vertical there, so its speed at frame 1 is infinite."""
    from core.scene_io import save_scene
    from core.timing import PathMotion, TrackTiming
    from core.track import Track

    path = make_path("natural", [[0.0, 0.0, 0.0], [1.0, 0.5, 0.25]])
    timing = TrackTiming(Track.from_keys([0.0, 1.0], [0.0, 1.0], ["circ-in", "constant"]))
    scene = Scene(
        frame_range=(0.0, 10.0), objects=[SceneObject("o0", position=PathMotion(path, timing))]
    )
    target = tmp_path / "vertical.json"
    save_scene(scene, target)
    return target


@pytest.mark.parametrize("form", ["json", "csv"])
def test_a_bake_with_an_infinite_speed_is_refused_naming_the_place_and_frame(
    tmp_path, capsys, form
):
    """Neither format can hold inf: the bake is bad input naming the value, its place and its
    frame (it was an internal error); frames that avoid it bake."""
    scene = _vertical_ease_scene(tmp_path)
    code, out, err = _run(["bake", str(scene), "--format", form], capsys)
    assert code == 2 and out == ""
    assert f"{scene}: objects.o0.speed: inf at frame 1: a bake holds finite numbers only" in err
    assert "internal error" not in err
    code, out, _ = _run(["bake", str(scene), "--frames", "2:10", "--format", form], capsys)
    assert code == 0 and out
