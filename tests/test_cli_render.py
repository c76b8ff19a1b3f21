"""The ``render`` command: PNG files (names, bytes, pieces), movies, and its errors."""

from __future__ import annotations

import gc
import os
import subprocess
import sys
import warnings
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pytest
from PySide6.QtGui import QImage

from app import cli
from app.render import fraction_digits, frame_file_name, image_array, render_frames
from core.render import RenderSettings
from core.scene_io import load_scene, save_scene

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "resources" / "examples"
SHOWCASE = EXAMPLES / "showcase.json"
SMALL = ["--size", "160x90"]


@pytest.fixture(autouse=True)
def _qt(qapp):
    """The render draws with Qt: the tests' QApplication must exist before the command runs."""
    return qapp


def _run(argv, capsys):
    code = cli.main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _render(capsys, out: Path, frames: str, *extra) -> dict[str, bytes]:
    code, text, err = _run(
        ["render", SHOWCASE, "--frames", frames, *SMALL, *extra, "--out", out], capsys
    )
    assert code == cli.EXIT_OK, err
    assert text.startswith("rendered ")
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())}


def test_png_frames_are_named_by_frame_and_are_the_asked_size(tmp_path, capsys):
    files = _render(capsys, tmp_path / "out", "1:3")
    assert list(files) == ["frame_0001.png", "frame_0002.png", "frame_0003.png"]
    image = QImage()
    assert image.loadFromData(files["frame_0002.png"])
    assert (image.width(), image.height()) == (160, 90)


def test_the_same_command_twice_gives_the_same_bytes(tmp_path, capsys):
    first = _render(capsys, tmp_path / "a", "10:12", "--step", "0.5")
    second = _render(capsys, tmp_path / "b", "10:12", "--step", "0.5")
    assert first == second
    assert len(set(first.values())) == len(first)  # the frames differ: the scene moves


@pytest.mark.parametrize(
    ("whole", "halves", "step"),
    [
        ("1:8", ("1:4", "5:8"), "1"),
        ("3:6", ("3:4.5", "5:6"), "0.5"),
        ("2:3.2", ("2:2.6", "2.8:3.2"), "0.2"),
    ],
)
def test_a_range_rendered_in_two_halves_gives_the_same_files(whole, halves, step, tmp_path, capsys):
    one = _render(capsys, tmp_path / "one", whole, "--step", step, "--view", "perspective")
    two = tmp_path / "two"
    for half in halves:
        _render(capsys, two, half, "--step", step, "--view", "perspective")
    assert {p.name: p.read_bytes() for p in sorted(two.iterdir())} == one


def test_fractional_frames_add_the_fraction_to_the_name(tmp_path, capsys):
    files = _render(capsys, tmp_path / "out", "12:13", "--step", "0.5")
    assert list(files) == ["frame_0012.000.png", "frame_0012.500.png", "frame_0013.000.png"]


def test_frame_names_pad_to_four_digits_and_keep_the_sign():
    assert frame_file_name(1.0) == "frame_0001.png"
    assert frame_file_name(12345.0) == "frame_12345.png"
    assert frame_file_name(-3.0) == "frame_-0003.png"
    assert frame_file_name(12.5, 3) == "frame_0012.500.png"
    assert frame_file_name(0.25, 3) == "frame_0000.250.png"
    assert fraction_digits(1.0, 1.0) == 0
    assert fraction_digits(1.0, 0.5) == 3
    assert fraction_digits(1.5, 1.0) == 3
    assert fraction_digits(0.0, 0.0005) == 4
    names = [frame_file_name(f, fraction_digits(0.0, 1 / 3)) for f in render_frames(0, 3, 1 / 3)]
    assert len(set(names)) == len(names) == 10


def test_the_frames_of_a_range_are_the_same_numbers_in_every_piece():
    whole = render_frames(1.0, 3.0, 0.1)
    assert whole[0] == 1.0 and whole[-1] == 3.0 and len(whole) == 21
    assert render_frames(2.0, 3.0, 0.1) == whole[10:]


def _movie_frames(path: Path):
    """The movie's metadata and RGB frames, read by imageio-ffmpeg (whose reader leaves its pipes
    to the garbage collector: collected here, where their warnings are expected)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)
        reader = imageio_ffmpeg.read_frames(str(path))
        meta = next(reader)
        width, height = meta["size"]
        frames = [np.frombuffer(f, np.uint8).reshape(height, width, 3) for f in reader]
        reader.close()
        del reader
        gc.collect()
    return meta, frames


def test_mp4_is_written_at_the_scene_fps_with_an_even_size(tmp_path, capsys):
    target = tmp_path / "clip.mp4"
    argv = ["render", SHOWCASE, "--frames", "1:12", "--size", "161x91", "--mp4", target]
    code, _, err = _run(argv, capsys)
    assert code == 0, err
    assert "rounded down to 160×90" in err
    meta, frames = _movie_frames(target)
    assert meta["size"] == (160, 90) and meta["fps"] == pytest.approx(24.0)
    assert "yuv420p" in meta["pix_fmt"] and meta["codec"] == "h264"
    assert len(frames) == 12
    assert not np.array_equal(frames[0], frames[-1])


def test_gif_is_written_at_the_given_fps_and_shows_the_frames(tmp_path, capsys):
    target = tmp_path / "clip.gif"
    pngs = _render(capsys, tmp_path / "png", "1:6")
    argv = ["render", SHOWCASE, "--frames", "1:6", *SMALL, "--gif", target, "--fps", "10"]
    code, _, err = _run(argv, capsys)
    assert code == 0, err
    assert target.read_bytes()[:6] == b"GIF89a"
    meta, frames = _movie_frames(target)
    assert meta["size"] == (160, 90) and meta["fps"] == pytest.approx(10.0)
    assert len(frames) == 6
    image = QImage()
    image.loadFromData(pngs["frame_0006.png"])
    difference = np.abs(frames[-1].astype(int) - image_array(image).astype(int))
    assert difference.mean() < 6.0  # a 256-colour palette of the same picture


def _dominant(image: QImage) -> tuple[int, int, int]:
    """The colour of most pixels (the background's)."""
    colours, counts = np.unique(image_array(image).reshape(-1, 3), axis=0, return_counts=True)
    return tuple(int(c) for c in colours[np.argmax(counts)])


def test_the_scene_render_settings_apply_and_flags_override(tmp_path, capsys):
    scene = load_scene(SHOWCASE)
    scene.render = RenderSettings(width=96, height=64, background="#336699")
    path = tmp_path / "scene.json"
    save_scene(scene, path)
    out = tmp_path / "out"
    code, _, err = _run(["render", path, "--frames", "1:1", "--out", out], capsys)
    assert code == 0, err
    image = QImage(str(out / "frame_0001.png"))
    assert (image.width(), image.height()) == (96, 64)
    assert _dominant(image) == (0x33, 0x66, 0x99)
    argv = ["render", path, "--frames", "1:1", "--size", "50x40", "--background", "#000000"]
    code, _, err = _run([*argv, "--out", out], capsys)
    assert code == 0, err
    image = QImage(str(out / "frame_0001.png"))
    assert (image.width(), image.height()) == (50, 40)
    assert _dominant(image) == (0, 0, 0)


def test_a_scene_without_a_camera_renders_the_perspective_view(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["render", EXAMPLES / "robot_arm.json", "--frames", "1:1", *SMALL, "--out", out]
    code, _, err = _run(argv, capsys)
    assert code == 0 and "no camera: rendering the perspective view" in err
    assert (out / "frame_0001.png").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--out", "{tmp}/o"], "the following arguments are required: --frames"),
        (["--frames", "1:2"], "one of the arguments --out --gif --mp4 is required"),
        (["--frames", "1:2", "--out", "{tmp}/o", "--gif", "{tmp}/a.gif"], "not allowed with"),
        (["--frames", "2:1", "--out", "{tmp}/o"], "expected FIRST ≤ LAST"),
        (
            ["--frames", "1:2", "--step", "0", "--out", "{tmp}/o"],
            "expected a finite number above 0",
        ),
        (["--frames", "1:2", "--size", "9000x10", "--out", "{tmp}/o"], "from 1 to 8192 pixels"),
        (
            ["--frames", "1:2", "--background", "red", "--out", "{tmp}/o"],
            "expected a colour #rrggbb",
        ),
        (["--frames", "1:2", "--camera", "nobody", "--out", "{tmp}/o"], "no camera named 'nobody'"),
        (
            ["--frames", "1:2", "--camera", "camera", "--view", "perspective", "--out", "{tmp}/o"],
            "not allowed with",
        ),
        (["--frames", "1:2", "--fps", "12", "--out", "{tmp}/o"], "--fps: only a movie"),
        (["--frames", "1:2", "--out", "{tmp}/file"], "is a file, not a folder"),
        (["--frames", "1:2", "--mp4", "{tmp}/missing/a.mp4"], "no such folder"),
        (["--frames", "1:2", "--size", "1x1", "--mp4", "{tmp}/a.mp4"], "at least 2×2 pixels"),
    ],
)
def test_bad_arguments_exit_2_with_a_clear_message(argv, message, tmp_path, capsys):
    (tmp_path / "file").write_text("x")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    try:
        code, _, err = _run(["render", SHOWCASE, *argv], capsys)
    except SystemExit as stop:  # argparse's own usage errors
        code, err = stop.code, capsys.readouterr().err
    assert code == cli.EXIT_BAD_INPUT
    assert message in err, err


def test_a_bad_scene_file_exits_2_naming_the_file(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    code, _, err = _run(["render", bad, "--frames", "1:2", "--out", tmp_path / "o"], capsys)
    assert code == cli.EXIT_BAD_INPUT and str(bad) in err


def test_an_interrupted_render_keeps_the_finished_frames(tmp_path, capsys, monkeypatch):
    from app import render

    steps = 0
    original = render.RenderJob.step

    def step(self):
        nonlocal steps
        steps += 1
        if steps == 4:
            raise KeyboardInterrupt
        return original(self)

    monkeypatch.setattr(render.RenderJob, "step", step)
    out = tmp_path / "out"
    code, _, err = _run(["render", SHOWCASE, "--frames", "1:10", *SMALL, "--out", out], capsys)
    assert code == 130
    assert "interrupted: 3 of 10 frames kept" in err
    names = sorted(p.name for p in out.iterdir())
    assert names == ["frame_0001.png", "frame_0002.png", "frame_0003.png"]  # no temporaries
    assert all(QImage(str(out / n)).width() == 160 for n in names)


def test_an_interrupted_movie_is_finished_from_the_frames_rendered(tmp_path, capsys, monkeypatch):
    from app import render

    original = render.RenderJob.step

    def step(self):
        if self.done == 5:
            raise KeyboardInterrupt
        return original(self)

    monkeypatch.setattr(render.RenderJob, "step", step)
    target = tmp_path / "clip.mp4"
    code, _, err = _run(["render", SHOWCASE, "--frames", "1:10", *SMALL, "--mp4", target], capsys)
    assert code == 130 and "5 of 10 frames kept" in err
    _, frames = _movie_frames(target)
    assert len(frames) == 5
    assert [p.name for p in tmp_path.iterdir()] == ["clip.mp4"]


def test_the_command_needs_no_display_and_shows_progress_on_a_terminal(tmp_path):
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")
    }
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "app", "render", str(SHOWCASE), "--frames", "1:3", *SMALL]
    done = subprocess.run(
        [*argv, "--out", str(out)], env=env, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert len(list(out.iterdir())) == 3
    progress = cli._Progress(240, open(os.devnull, "w"))  # noqa: SIM115
    line = progress.line(120)
    assert line.startswith("[############............] 120/240 frames")
    assert "frames/s" in line and line.endswith(" left")
    progress.stream.close()
