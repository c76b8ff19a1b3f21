"""Scene files: every problem reported with its JSON path, atomic saves, exact round trips."""

from __future__ import annotations

import json
import math
import os
import re
import stat
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.bezier import Bezier
from core.cubic import PiecewiseCubic
from core.orientation import (
    ORIENTATION_MODES,
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    OrientationContext,
    PathOrientation,
)
from core.paths import PATH_KINDS, SplinePath, make_path
from core.scene import Camera, Marker, Scene, SceneObject
from core.scene_io import (
    FORMAT_VERSION,
    MAX_CONTAINERS,
    MAX_DEPTH,
    MAX_PROBLEMS,
    MAX_SCENE_BYTES,
    TIMING_KINDS,
    SceneFileError,
    files,
    json_text,
    load_scene,
    orientation_from_dict,
    orientation_to_dict,
    path_from_dict,
    path_to_dict,
    save_scene,
    scene_from_dict,
    scene_from_json,
    scene_to_dict,
    scene_to_json,
    timing_from_dict,
    timing_to_dict,
    track_from_dict,
    track_to_dict,
    tracks,
    validate_file,
)
from core.scene_io.checks import show
from core.scene_io.json_text import emit
from core.scene_io.orientations import ORIENTATIONS
from core.scene_io.paths import PATHS
from core.scene_io.scene import CAMERA_FIELDS, OBJECT_FIELDS, SCENE_FIELDS
from core.scene_io.timings import TIMINGS
from core.splines import bezier_chain, catmull_rom, hermite, linear, natural_cubic
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming
from core.track import KEY_COLUMNS, SMOOTHINGS, Track

DATA = Path(__file__).resolve().parent.parent / "data"
GOOD = sorted((DATA / "good").glob("*.json"))
BAD = DATA / "bad"
EXPECTED: dict[str, str | list[str]] = json.loads((BAD / "expected.json").read_text("utf-8"))
SCHEMA_PATH = (
    Path(__file__).resolve().parents[2] / "resources/schema/inbetweener-scene-1.schema.json"
)
SCHEMA: dict[str, Any] = json.loads(SCHEMA_PATH.read_text("utf-8"))


def _header(**fields: Any) -> dict[str, Any]:
    data: dict[str, Any] = {
        "format": "inbetweener-scene",
        "version": 1,
        "fps": 24,
        "frame_range": [1, 100],
        "objects": [],
    }
    data.update(fields)
    return data


def _bits(array: Any) -> bytes:
    return np.ascontiguousarray(array, dtype=np.float64).tobytes()


def _assert_same_bake(first: Scene, second: Scene) -> None:
    a, b = first.bake(), second.bake()
    assert a.keys() == b.keys()
    for name in a:
        for field in a[name]:
            assert np.array_equal(a[name][field], b[name][field]), (name, field)


def _rich_scene() -> Scene:
    """Every path kind, timing kind and orientation mode, a hierarchy, a camera and banks."""
    curve = make_path("catmull-rom", [[-5, 0, 0], [0, 2, 0], [5, 0, 1], [6, 1, 3]], alpha=0.5)
    wing = Track.from_keys(
        [1, 5, 9, 14],
        [0, 1, -0.5, 0],
        interpolation=["bezier", "sine-in-out", "back-out", "elastic-in"],
        tangent=["auto", "free", "aligned", "natural"],
        extrapolation=("linear", "cycle-offset"),
        back=[1.70158, 1.70158, 3.0, 1.70158],
        amplitude=0.3,
        period=[4.1, 4.1, 4.1, 2.5],
    )
    wing.set_handles(1, left=(4.0, 1.5), right=(6.5, 0.2))
    plane = SceneObject(
        "plane",
        position=PathMotion(curve, EaseTiming.from_speed_constraints(22, (30, 40), 67)),
        orientation=PathOrientation(
            "rotation-minimizing", up=(0, 1, 0), bank=Track.from_keys([1, 50], [0, 30])
        ),
        tracks={"wing flap": wing, "z": Track.from_keys([1, 20], [0, 0.5], "quad-in-out")},
    )
    hand_path = make_path("hermite", [[0, 0, 0], [1, 1, 1]], tangents=[[1, 0, 0], [0, 1, 0]])
    hand = SceneObject(
        "hand",
        parent="plane",
        position=PathMotion(hand_path, PairTiming(hand_path, [1, 30], smooth=True)),
        orientation=KeyedOrientation(
            [1, 10, 20], [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]], "squad"
        ),
        scale=2.0,
    )
    chain = make_path("bezier-chain", [[0, 0, 0], [1, 1, 0], [2, 1, 0], [3, 0, 0]])
    timing = TrackTiming(Track.from_keys([1, 40], [0, 1], tangent="flat"))
    walker = SceneObject("walker", position=PathMotion(chain, timing))
    polyline = make_path("linear", [[0, 0], [1, 0], [1, 1]])
    flat = SceneObject(
        "flat",
        position=PathMotion(polyline, EaseTiming("sine_cruise", 1, 30, k1=0.25, k2=0.75)),
        orientation=FixedOrientation((0.5, 0.5, 0.5, 0.5)),
    )
    curvy = SceneObject(
        "curvy",
        position=PathMotion(
            make_path("natural", [[0, 0, 0], [1, 2, 0], [3, 1, 1]]),
            EaseTiming("constant_acceleration", 1, 30, t1=0.2, t2=0.6),
        ),
        orientation=PathOrientation("frenet"),
    )
    raw = SceneObject(
        "raw",
        position=PathMotion(
            natural_cubic([[0, 0, 0], [1, 1, 0], [2, 0, 1]]), EaseTiming("sine", 1, 9)
        ),
    )
    high = SceneObject(
        "high",
        position=PathMotion(
            Bezier([[0, 0, 0], [1, 2, 0], [2, -1, 1], [3, 0, 0], [4, 1, 1]]),
            EaseTiming("linear", 1, 9),
        ),
        orientation=LookAtOrientation((0, 0, 10), up=(0, 0, 1)),
    )
    camera = Camera(
        "camera",
        orientation=LookAtOrientation("plane", bank=Track.from_keys([1, 2], [0, 10])),
        tracks={"x": Track.from_keys([1], [3.0]), "y": Track.from_keys([1, 9], [2.0, 4.0])},
        fov=35.0,
    )
    markers = [Marker("take off", 1.0), Marker("loop", 33.5), Marker("land", -4.0)]
    objects = [plane, hand, walker, flat, curvy, raw, high]
    return Scene(30, (1, 60), objects, camera, markers=markers, preview_range=(12.0, 48.5))


# --- good files and round trips ---------------------------------------------------------------


@pytest.mark.parametrize("path", GOOD, ids=[p.name for p in GOOD])
def test_every_good_scene_loads_validates_and_bakes(path):
    assert validate_file(path) == []
    scene = load_scene(path)
    baked = scene.bake()
    for result in baked.values():
        assert np.all(np.isfinite(result["position"]))
        assert np.allclose(np.linalg.norm(result["orientation"], axis=1), 1.0)


@pytest.mark.parametrize("path", GOOD, ids=[p.name for p in GOOD])
def test_good_scene_survives_save_and_load_with_equal_dicts_and_bakes(path, tmp_path):
    scene = load_scene(path)
    target = tmp_path / "again.json"
    save_scene(scene, target)
    again = load_scene(target)
    assert scene_to_dict(again) == scene_to_dict(scene)
    _assert_same_bake(scene, again)


def test_rich_scene_round_trips_to_equal_dicts_and_identical_bakes(tmp_path):
    scene = _rich_scene()
    target = tmp_path / "rich.json"
    scene.save(target)
    again = Scene.load(target)
    assert scene_to_dict(again) == scene_to_dict(scene)
    assert list(again.objects) == list(scene.objects)
    assert again.camera is not None and again.camera.fov == 35.0
    assert again.markers == scene.markers and again.preview_range == (12.0, 48.5)
    assert again.objects["plane"].tracks["wing flap"] == scene.objects["plane"].tracks["wing flap"]
    _assert_same_bake(scene, again)
    frames = np.linspace(-5.0, 70.0, 301)
    _assert_same_bake_at(scene, again, frames)


def _assert_same_bake_at(first: Scene, second: Scene, frames: np.ndarray) -> None:
    a, b = first.bake(frames), second.bake(frames)
    for name in a:
        for field in a[name]:
            assert np.array_equal(a[name][field], b[name][field]), (name, field)


def test_lecture_problem_file_rests_at_22_peaks_at_34_stops_at_67():
    scene = load_scene(DATA / "good" / "accelerate_then_stop.json")
    frames = np.arange(1.0, 81.0)
    baked = scene.bake(frames)["puck"]
    assert np.allclose(baked["position"][frames == 22][0], (-5, 0, 0), atol=1e-9)
    assert np.allclose(baked["position"][frames == 67][0], (5, 0, 0), atol=1e-9)
    speed = baked["speed"]
    assert speed[frames == 22][0] == pytest.approx(0.0, abs=1e-12)
    assert speed[frames == 67][0] == pytest.approx(0.0, abs=1e-12)
    assert frames[np.argmax(speed)] == 34.0


def finite_floats(low: float, high: float) -> st.SearchStrategy[float]:
    subnormal = low < 2.2250738585072014e-308
    return st.floats(low, high, allow_nan=False, allow_infinity=False, allow_subnormal=subnormal)


@st.composite
def numeric_scenes(draw: st.DrawFn) -> Scene:
    count = draw(st.integers(1, 6))
    start = draw(finite_floats(-1e4, 1e4))
    gaps = draw(st.lists(finite_floats(1e-3, 1e3), min_size=count - 1, max_size=count - 1))
    frames = np.cumsum([start, *gaps])
    values = draw(st.lists(finite_floats(-1e9, 1e9), min_size=count, max_size=count))
    backs = draw(st.lists(finite_floats(-10, 10), min_size=count, max_size=count))
    amplitudes = draw(st.lists(finite_floats(0, 10), min_size=count, max_size=count))
    periods = draw(st.lists(finite_floats(-10, 10), min_size=count, max_size=count))
    track = Track.from_keys(
        frames, values, "elastic-out", back=backs, amplitude=amplitudes, period=periods
    )
    points = draw(
        st.lists(st.lists(finite_floats(-1e6, 1e6), min_size=3, max_size=3), min_size=2, max_size=5)
    )
    first = draw(finite_floats(-1e5, 1e5))
    length = draw(finite_floats(0, 1e5))
    fps = draw(finite_floats(1e-3, 1e3))
    scale = draw(finite_floats(1e-3, 1e3))
    obj = SceneObject(
        "thing",
        position=PathMotion(make_path("linear", points), EaseTiming("linear", 0.0, 1.0)),
        tracks={"value": track},
        scale=scale,
    )
    return Scene(fps, (first, first + length), [obj])


@settings(deadline=None, max_examples=60)
@given(numeric_scenes())
def test_every_float_survives_a_round_trip_bit_for_bit(scene):
    again = scene_from_json(scene_to_json(scene))
    assert again.fps.hex() == scene.fps.hex()
    assert [x.hex() for x in again.frame_range] == [x.hex() for x in scene.frame_range]
    a, b = scene.objects["thing"], again.objects["thing"]
    assert a.scale.hex() == b.scale.hex()
    assert _bits(a.position.path.points) == _bits(b.position.path.points)
    ta, tb = a.tracks["value"], b.tracks["value"]
    for column in ("frames", "values", "backs", "amplitudes", "periods"):
        assert _bits(getattr(ta, column)) == _bits(getattr(tb, column)), column
    assert scene_to_dict(again) == scene_to_dict(scene)


@settings(deadline=None)
@given(st.floats(-1e12, 1e12, allow_nan=False))
def test_any_finite_float_is_written_and_read_back_exactly(x):
    track = Track.from_keys([0.0], [x])
    again = track_from_dict(json.loads(json.dumps(track_to_dict(track))))
    assert again.values[0].hex() == float(x).hex()


@settings(deadline=None)
@given(st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=1, max_size=40))
def test_lists_of_any_finite_floats_are_emitted_exactly(values):
    flat: list[bytes] = []
    emit(values, "", flat)
    rows: list[bytes] = []
    emit([values, values[::-1]], "", rows)
    assert [x.hex() for x in json.loads(b"".join(flat))] == [x.hex() for x in values]
    assert json.loads(b"".join(rows)) == [values, values[::-1]]
    as_array: list[bytes] = []
    emit(np.array(values), "", as_array)
    assert as_array == flat  # an array column is written exactly as the same list
    as_rows: list[bytes] = []
    emit(np.array([values, values[::-1]]), "", as_rows)
    assert as_rows == rows


def test_numbers_are_spelled_the_same_by_every_save():
    """The file's text is part of the format (diffs, caches): a new orjson that spelled numbers
    otherwise would show here, in the commit that upgrades its pin."""
    out: list[bytes] = []
    emit([0.1, -0.0, 1.0, 1e-7, 1e-05, 0.0001, 1e16, 123456.789, 5e-324, 2.5e300, 3, -7], "", out)
    assert b"".join(out) == (
        b"[0.1, -0.0, 1.0, 1e-7, 0.00001, 0.0001, 1e+16, 123456.789, 5e-324, 2.5e+300, 3, -7]"
    )
    out = []
    emit([[1.0, 2.0], [3.5, -4.25]], "  ", out)
    assert b"".join(out) == b"[\n    [1.0, 2.0],\n    [3.5, -4.25]\n  ]"


def test_what_orjson_would_write_otherwise_goes_to_the_standard_encoder():
    out: list[bytes] = []
    emit([2**70, 1.5], "", out)
    assert b"".join(out) == f"[{2**70}, 1.5]".encode()
    with pytest.raises(ValueError):
        emit([1.0, float("nan")], "", [])
    with pytest.raises(ValueError):
        emit(np.array([1.0, np.inf]), "", [])
    out = []
    emit([["a", 1.0], ["b", 2.0]], "", out)
    assert json.loads(b"".join(out)) == [["a", 1.0], ["b", 2.0]]


# --- the bad corpus -----------------------------------------------------------------------------


def test_bad_corpus_has_at_least_60_files_each_with_its_expected_message():
    files = sorted(p.name for p in BAD.glob("*.json") if p.name != "expected.json")
    assert len(files) >= 60
    assert sorted(EXPECTED) == files


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_file_is_refused_with_its_json_path_and_reason(name):
    """expected.json holds the exact first line of each refusal (or, as a list, exact lines that
    must all be among the problems)."""
    expected = EXPECTED[name]
    path = BAD / name
    before = path.read_bytes()
    with pytest.raises(SceneFileError) as caught:
        load_scene(path)
    message = str(caught.value)
    lines = message.splitlines()
    if isinstance(expected, str):
        assert lines[0] == expected, f"{name}: first line\n{lines[0]}\nis not\n{expected}"
    else:
        for text in expected:
            assert text in lines, f"{name}: {text!r} is not a line of\n{message}"
    assert caught.value.source == str(path)
    assert message.splitlines() == [
        f"{where}: {reason}" if where else reason for where, reason in caught.value.problems
    ]
    assert validate_file(path) == caught.value.problems
    assert path.read_bytes() == before  # a failed load changes nothing


def test_validation_collects_every_problem_not_just_the_first():
    problems = validate_file(BAD / "many_problems.json")
    assert len(problems) >= 7
    assert len({where for where, _ in problems}) == len(problems)


def test_problem_list_is_capped_and_counts_the_rest():
    data = _header(
        objects=[{"name": "a", "tracks": {"x": {"frames": [1, 2, 3], "values": ["v"] * 3}}}]
        + [{"name": f"o{i}", "scale": -1} for i in range(2 * MAX_PROBLEMS)]
    )
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(data)
    problems = caught.value.problems
    assert len(problems) == MAX_PROBLEMS + 1
    assert problems[-1] == ("", f"… and {2 * MAX_PROBLEMS + 3 - MAX_PROBLEMS} more problems")


def test_a_future_version_is_refused_before_its_content_is_read():
    data = _header(version=FORMAT_VERSION + 1, fps="whatever", objects="not a list")
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(data)
    assert caught.value.problems == [
        (
            "version",
            f"version {FORMAT_VERSION + 1} is newer than this Inbetweener understands "
            f"({FORMAT_VERSION}); upgrade Inbetweener to open this file",
        )
    ]


@pytest.mark.parametrize("version", [0, -1, 1.0, "1", True, None])
def test_a_version_that_is_not_a_known_integer_is_refused(version):
    with pytest.raises(SceneFileError, match=r"^version: "):
        scene_from_dict(_header(version=version))


def test_loading_does_not_change_the_dict_it_reads():
    data = json.loads((DATA / "good" / "bouncing_ball.json").read_text("utf-8"))
    snapshot = json.dumps(data, sort_keys=True)
    scene_from_dict(data)
    assert json.dumps(data, sort_keys=True) == snapshot
    bad = json.loads((BAD / "many_problems.json").read_text("utf-8"))
    snapshot = json.dumps(bad, sort_keys=True)
    with pytest.raises(SceneFileError):
        scene_from_dict(bad)
    assert json.dumps(bad, sort_keys=True) == snapshot


def test_scene_file_error_is_a_value_error_carrying_its_problems():
    error = SceneFileError([("fps", "required field missing"), ("", "whole document")])
    assert isinstance(error, ValueError)
    assert str(error) == "fps: required field missing\nwhole document"
    assert error.problems == [("fps", "required field missing"), ("", "whole document")]


def test_syntax_errors_give_the_line_and_column():
    with pytest.raises(SceneFileError) as caught:
        scene_from_json('{\n  "format": "inbetweener-scene",\n  "version": 1,\n  "fps": ,\n}')
    assert caught.value.problems[0][1].startswith("line 4, column 10: not valid JSON")


def test_text_that_is_not_utf8_is_refused_with_its_position():
    with pytest.raises(SceneFileError, match=r"line 2, column 3: not UTF-8 text"):
        scene_from_json(b'{\n  \xff"format": 1}')


def test_a_byte_order_mark_is_accepted(tmp_path):
    target = tmp_path / "bom.json"
    target.write_bytes(b"\xef\xbb\xbf" + (DATA / "good" / "minimal.json").read_bytes())
    assert load_scene(target).fps == 24.0


def test_non_finite_literals_are_reported_where_they_stand():
    text = json.dumps(_header(frame_range=[1, 2])).replace("[1, 2]", "[-Infinity, NaN]")
    with pytest.raises(SceneFileError) as caught:
        scene_from_json(text)
    assert caught.value.problems == [
        ("frame_range", "expected [first, last] frames, got [-Infinity, NaN]")
    ]
    text = json.dumps(_header(fps=1)).replace('"fps": 1', '"fps": 1e999')
    with pytest.raises(SceneFileError, match=r"^fps: expected a finite number > 0, got Infinity$"):
        scene_from_json(text)


def test_channel_names_that_are_not_identifiers_are_quoted_in_paths():
    data = _header(
        objects=[{"name": "a", "tracks": {"wing flap": {"frames": [1], "values": [None]}}}]
    )
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(data)
    assert str(caught.value) == (
        'objects[0].tracks["wing flap"].values[0]: expected a finite number, got null'
    )


def test_missing_file_raises_os_error_but_validate_file_reports_it(tmp_path):
    with pytest.raises(FileNotFoundError):
        load_scene(tmp_path / "nope.json")
    [(where, reason)] = validate_file(tmp_path / "nope.json")
    assert where == "" and reason.startswith("cannot read ")


def test_camera_name_may_not_repeat_an_object_name():
    data = _header(objects=[{"name": "camera"}], camera={"fov": 40})
    with pytest.raises(SceneFileError, match=r'camera\.name: duplicate name "camera"'):
        scene_from_dict(data)


def test_an_object_cannot_look_at_or_parent_itself():
    data = _header(
        objects=[
            {"name": "a", "orientation": {"mode": "look-at", "target": "a"}},
            {"name": "b", "parent": "b"},
        ]
    )
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(data)
    assert caught.value.problems == [
        ("objects[0].orientation.target", "an object cannot look at itself"),
        ("objects[1].parent", '"b" cannot be its own parent'),
    ]


# --- what the loader refuses before reading (issue 8 §3) --------------------------------------


def _load_within(path: Path, seconds: float = 5.0) -> BaseException | None:
    """load_scene(path) in a thread: the exception it raised (None if it loaded); fails the test
    if it is still running after ``seconds`` (a load must never block)."""
    outcome: list[BaseException | None] = []

    def load() -> None:
        try:
            load_scene(path)
            outcome.append(None)
        except BaseException as error:  # the test looks at what it was
            outcome.append(error)

    worker = threading.Thread(target=load, daemon=True)
    worker.start()
    worker.join(seconds)
    assert not worker.is_alive(), f"loading {path} blocked"
    return outcome[0]


def test_a_fifo_without_a_writer_is_refused_at_once(tmp_path):
    fifo = tmp_path / "scene.json"
    os.mkfifo(fifo)
    error = _load_within(fifo)
    assert isinstance(error, SceneFileError)
    assert error.problems == [
        ("", "a named pipe (FIFO), not a scene file (only a regular file is read)")
    ]
    assert error.source == str(fifo)


def test_a_device_is_refused_without_reading_it():
    error = _load_within(Path("/dev/zero"))
    assert isinstance(error, SceneFileError)
    assert str(error) == "a character device, not a scene file (only a regular file is read)"
    assert validate_file("/dev/zero") == error.problems


def test_a_folder_is_an_os_error_that_validate_file_reports(tmp_path):
    with pytest.raises(IsADirectoryError):
        load_scene(tmp_path)
    assert validate_file(tmp_path) == [("", f"cannot read {tmp_path}: Is a directory")]


def test_a_file_over_the_size_limit_is_refused_before_it_is_read(tmp_path, monkeypatch):
    monkeypatch.setattr(json_text, "MAX_SCENE_BYTES", 1000)
    target = tmp_path / "big.json"
    target.write_bytes(b" " * 2000)
    with pytest.raises(SceneFileError) as caught:
        load_scene(target)
    assert caught.value.problems == [
        ("", "the file is 2,000 bytes, more than a scene file may have (1,000 bytes)")
    ]
    with pytest.raises(SceneFileError, match=r"^the text is 2,000 bytes, more than"):
        scene_from_json(" " * 2000)


def test_the_size_limit_is_512_mib_and_the_nesting_limit_64():
    assert MAX_SCENE_BYTES == 512 * 2**20
    assert MAX_DEPTH == 64
    assert MAX_CONTAINERS == 2**24


def _nested(levels: int) -> str:
    """A scene whose fps is nested ``levels`` deep in all (the top-level object is level 1)."""
    return json.dumps(_header(fps=0)).replace(
        '"fps": 0', '"fps": ' + "[" * (levels - 1) + "]" * (levels - 1)
    )


def test_nesting_up_to_the_limit_is_parsed_and_one_level_more_is_refused_with_its_place():
    with pytest.raises(SceneFileError) as caught:
        scene_from_json(_nested(MAX_DEPTH))
    assert caught.value.problems == [("fps", "expected a finite number > 0, got a list of 1 items")]
    with pytest.raises(SceneFileError) as caught:
        scene_from_json(_nested(MAX_DEPTH + 1))
    column = _nested(MAX_DEPTH + 1).index("[" * MAX_DEPTH) + MAX_DEPTH
    assert caught.value.problems == [
        (
            "",
            f"line 1, column {column}: nested more than {MAX_DEPTH} levels deep (lists and "
            "objects in one another; a scene file needs 6)",
        )
    ]


def test_brackets_and_escaped_quotes_inside_strings_do_not_count_as_nesting():
    name = '[{\\"' * 100
    scene = scene_from_json(json.dumps(_header(objects=[{"name": name}])))
    assert list(scene.objects) == [name]


def test_too_many_lists_and_objects_are_refused(tmp_path, monkeypatch):
    monkeypatch.setattr(json_text, "MAX_CONTAINERS", 10)
    with pytest.raises(SceneFileError) as caught:
        scene_from_json(json.dumps(_header(fps=[[]] * 10)))  # and {}, frame_range, objects
    assert caught.value.problems == [
        ("", "14 lists and objects, more than a scene file may have (10)")
    ]


def test_a_script_s_integer_too_long_to_print_is_still_reported():
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(_header(fps=10**5000))
    assert caught.value.problems == [
        ("fps", "expected a finite number > 0, got an integer of more than 4300 digits")
    ]


def test_a_long_parent_chain_is_checked_in_one_walk_per_object():
    """The old check walked the whole chain from every object through a list, cubic in its
    length: 1,000 objects took 2.6 s, 2,000 took 23 s (so 5,000 about six minutes)."""
    chain = [{"name": f"o{i}", "parent": f"o{i + 1}"} for i in range(5000)]
    chain.append({"name": "o5000", "parent": "o0"})
    start = time.perf_counter()
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(_header(objects=chain))
    assert time.perf_counter() - start < 5.0
    [(where, reason)] = caught.value.problems
    assert where == "objects[0].parent"
    assert reason.startswith('parent cycle: "o0" → "o1" → ') and reason.endswith('"o5000" → "o0"')


def test_a_name_that_no_file_can_hold_cannot_be_saved():
    scene = Scene(objects=[SceneObject("a\ud800", tracks={"x\udfff": Track.from_keys([1], [0])})])
    with pytest.raises(SceneFileError) as caught:
        scene_to_dict(scene)
    assert caught.value.problems == [
        (
            "objects[0].name",
            'cannot store "a\\ud800": it holds a lone surrogate \\ud800, which UTF-8 cannot store',
        ),
        (
            'objects[0].tracks["x\\udfff"]',
            'cannot store "x\\udfff": it holds a lone surrogate \\udfff, which UTF-8 cannot store',
        ),
    ]


def _old_show(value: Any) -> str:
    """The rendering of values in messages before it was bounded (a reference for show)."""
    if value is None or value is True or value is False or isinstance(value, float | int):
        return show(value)
    if isinstance(value, str):
        text = json.dumps(value, ensure_ascii=False)
        return text if len(text) <= 42 else text[:40] + '…"'
    if isinstance(value, list):
        if len(value) <= 8 and not any(isinstance(x, list | dict) for x in value):
            text = "[" + ", ".join(map(_old_show, value)) + "]"
        else:
            try:
                text = json.dumps(value, ensure_ascii=False)
            except (TypeError, ValueError):
                text = ""
        return text if text and len(text) <= 42 else f"a list of {len(value)} items"
    return "an object"


_JSON = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**30), 10**30)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=50),
    lambda inner: st.lists(inner, max_size=12) | st.dictionaries(st.text(max_size=5), inner),
    max_leaves=30,
)


@settings(deadline=None, max_examples=300)
@given(_JSON)
def test_showing_a_value_is_the_same_as_before_it_was_bounded(value):
    assert show(value) == _old_show(value)


def test_showing_a_huge_list_does_not_write_it_out():
    rows = [[0.5, 1.5, 2.5]] * 1_000_000
    start = time.perf_counter()
    assert show(rows) == "a list of 1000000 items"
    assert time.perf_counter() - start < 0.05


# --- tracks ---------------------------------------------------------------------------------


def test_uniform_columns_are_stored_once_and_defaults_left_out():
    track = Track.from_keys([1, 2, 3], [0, 1, 0], "sine-in", "auto", ("linear", "cycle"))
    assert track_to_dict(track) == {
        "frames": [1.0, 2.0, 3.0],
        "values": [0.0, 1.0, 0.0],
        "interpolation": "sine-in",
        "tangent": "auto",
        "extrapolation": ["linear", "cycle"],
    }
    mixed = Track.from_keys([1, 2], [0, 1], ["bezier", "linear"], back=[1.0, 1.0], period=[1, 2])
    d = track_to_dict(mixed)
    assert d["interpolation"] == ["bezier", "linear"]
    assert d["back"] == 1.0
    assert d["period"] == [1.0, 2.0]
    assert "amplitude" not in d and "left" not in d


def test_handles_are_stored_when_a_key_keeps_its_own_and_read_back_identically():
    track = Track.from_keys([0, 10, 20], [0, 5, 0], tangent=["auto", "aligned", "free"])
    track.set_handles(2, left=(15.0, 3.0), right=(25.0, -1.0))
    d = track_to_dict(track)
    assert len(d["left"]) == len(d["right"]) == 6  # flat: frame, value per key
    again = track_from_dict(d)
    assert again == track
    assert np.array_equal(again.left_handles, track.left_handles)
    assert np.array_equal(
        again.evaluate(np.linspace(-5, 25, 61)), track.evaluate(np.linspace(-5, 25, 61))
    )


def test_handles_may_be_written_flat_or_as_pairs():
    pairs = {"frames": [0, 10], "values": [0, 1], "tangent": "free"}
    a = track_from_dict({**pairs, "left": [[-1, 0], [8, 1]], "right": [[2, 0], [11, 1]]})
    b = track_from_dict({**pairs, "left": [-1, 0, 8, 1], "right": [2, 0, 11, 1]})
    assert a == b
    assert a.right_handles.tolist() == [[2.0, 0.0], [11.0, 1.0]]


def test_a_track_with_every_column_per_key_round_trips():
    track = Track.from_keys(
        [0, 1, 3, 7],
        [0, 2, -1, 4],
        interpolation=["constant", "bounce-out", "expo-in-out", "bezier"],
        tangent=["flat", "linear", "natural", "auto-clamped"],
        extrapolation="oscillate",
        back=[1, 2, 3, 4],
        amplitude=[0, 1, 2, 3],
        period=[0, 1, 2, 3],
    )
    d = json.loads(json.dumps(track_to_dict(track)))
    assert track_from_dict(d) == track


def test_smoothing_is_written_only_when_not_none_and_round_trips():
    frames, values = [0, 4, 5, 12, 20], [0, 3, -1, 2, 0]
    classic = Track.from_keys(frames, values, tangent="auto")
    assert "smoothing" not in track_to_dict(classic)
    smooth = Track.from_keys(frames, values, tangent="auto", smoothing="continuous-acceleration")
    d = json.loads(json.dumps(track_to_dict(smooth)))
    assert d["smoothing"] == "continuous-acceleration"
    again = track_from_dict(d)
    assert again == smooth and again.smoothing == "continuous-acceleration"
    samples = np.linspace(-2, 22, 97)
    assert np.array_equal(again.evaluate(samples), smooth.evaluate(samples))
    assert not np.array_equal(again.evaluate(samples), classic.evaluate(samples))


def test_an_unknown_smoothing_is_refused_naming_the_track():
    data = {"frames": [0, 1], "values": [0, 1], "smoothing": "cubic"}
    with pytest.raises(SceneFileError) as caught:
        track_from_dict(data)
    message = str(caught.value)
    assert "smoothing" in message and "continuous-acceleration" in message


def test_track_problems_are_all_reported_with_their_paths():
    with pytest.raises(SceneFileError) as caught:
        track_from_dict(
            {
                "frames": [3, 2, 2],
                "values": [0, 1, 2],
                "interpolation": ["linear", "wobble", "bezier"],
                "tangent": 5,
                "amplitude": [1, -1, 0],
                "left": [[0, 0]],
                "extra": 1,
            }
        )
    assert caught.value.problems == [
        ("extra", "unknown field (expected " + ", ".join(tracks.TRACK_FIELDS) + ")"),
        ("frames[1]", "key frames out of order: 2 after 3 (sort keys by frame)"),
        ("frames[2]", "duplicate key frame 2 (frames[1] is the same frame)"),
        (
            "interpolation[1]",
            'unknown interpolation "wobble" (expected ' + tracks.interpolation_choices() + ")",
        ),
        ("tangent", "expected a tangent mode name or a list of them, got 5"),
        ("amplitude[1]", "expected a finite number ≥ 0, got -1"),
        ("left", "expected 3 [frame, value] handles (one per key), got 1"),
    ]


# --- timings and orientations through their codecs ------------------------------------------

LECTURE_PATH = linear([[-5.0, 0.0, 0.0], [5.0, 0.0, 0.0]])
CURVY_PATH = catmull_rom([[0, 0, 0], [2, 1, 0], [3, 3, 1], [1, 4, 2], [-1, 3, 2], [-2, 0, 1]])
EASES = [
    EaseTiming("linear", 10, 50),
    EaseTiming("sine", 10, 50),
    EaseTiming("sine_cruise", 10, 50, k1=0.25, k2=0.625),
    EaseTiming("constant_acceleration", 10, 50, t1=0.25, t2=0.625),
    EaseTiming.from_speed_constraints(22, 34, 67),
]


class _Columns:
    """A track-like stand-in with columns but no Track class: stored from its columns."""

    frame_range = (0.0, 30.0)

    def evaluate(self, frames, n=0):
        return np.interp(frames, [0.0, 10.0, 30.0], [0.0, 0.5, 1.0])

    def to_columns(self):
        return {"frames": np.array([0.0, 10.0, 30.0]), "values": [0.0, 0.5, 1.0]}


class _NoColumns:
    frame_range = (0.0, 1.0)

    def evaluate(self, frames, n=0):
        return frames


def _json_round_trip(data: Any) -> Any:
    return json.loads(json.dumps(data))


def test_track_timing_round_trips_through_the_timing_codec():
    timing = TrackTiming(Track.from_keys([0, 10, 30], [0.0, 0.5, 1.0], "linear"))
    data = _json_round_trip(timing_to_dict(timing))
    assert data["kind"] == "track" and data["track"]["frames"] == [0.0, 10.0, 30.0]
    back = timing_from_dict(data)
    assert isinstance(back, TrackTiming)
    grid = np.linspace(-5, 35, 41)
    np.testing.assert_array_equal(back.evaluate(grid), timing.evaluate(grid))


def test_a_track_like_timing_is_stored_from_its_columns_and_one_without_them_is_refused():
    data = timing_to_dict(TrackTiming(_Columns()))
    assert data["track"]["frames"] == [0.0, 10.0, 30.0]
    assert data["track"]["values"] == [0.0, 0.5, 1.0]
    with pytest.raises(SceneFileError) as caught:
        timing_to_dict(TrackTiming(_NoColumns()))
    assert caught.value.problems == [("track", "cannot store a _NoColumns (no to_columns())")]


def test_pairs_round_trip_through_the_timing_codec_on_their_path():
    timing = PairTiming(CURVY_PATH, [0, None, 20.5, 26, None, 48], smooth=True)
    data = _json_round_trip(timing_to_dict(timing))
    assert data == {"kind": "pairs", "frames": [0.0, None, 20.5, 26.0, None, 48.0], "smooth": True}
    back = timing_from_dict(data, path=CURVY_PATH)
    grid = np.linspace(-1, 49, 101)
    np.testing.assert_array_equal(back.evaluate(grid), timing.evaluate(grid))
    with pytest.raises(SceneFileError, match="a pairs timing needs the path"):
        timing_from_dict(data)


def test_a_pairs_timing_of_another_path_is_not_stored_with_an_object():
    timing = PairTiming(CURVY_PATH, [0, None, 20.5, 26, None, 48])
    assert timing_to_dict(timing, CURVY_PATH)["kind"] == "pairs"
    with pytest.raises(SceneFileError) as caught:
        timing_to_dict(timing, LECTURE_PATH)
    assert caught.value.problems == [("", "a pairs timing must belong to the object's own path")]


@pytest.mark.parametrize("timing", EASES, ids=lambda t: repr(t)[:40])
def test_ease_timings_round_trip_through_the_timing_codec(timing):
    data = _json_round_trip(timing_to_dict(timing))
    back = timing_from_dict(data)
    assert back == timing and timing_to_dict(back) == timing_to_dict(timing)
    assert set(data) <= {"kind", "start", "end", "k1", "k2", "t1", "t2", "rest", "fastest", "stop"}


def test_the_lecture_problem_is_one_line_in_the_file_form():
    data = {"kind": "speed_constraints", "rest": 22, "fastest": 34, "stop": 67}
    timing = timing_from_dict(data)
    assert timing == EaseTiming.from_speed_constraints(22, 34, 67)
    assert timing_to_dict(timing) == {
        "kind": "speed_constraints",
        "rest": 22.0,
        "fastest": 34.0,
        "stop": 67.0,
    }
    interval = timing_from_dict(
        {"kind": "speed_constraints", "rest": 0, "fastest": [5, 6], "stop": 9}
    )
    assert timing_to_dict(interval)["fastest"] == [5.0, 6.0]


@pytest.mark.parametrize(
    ("data", "problem"),
    [
        ([1, 2], ("", "expected a timing object, got [1, 2]")),
        (
            {"start": 0, "end": 1},
            ("kind", f"required field missing (one of {', '.join(TIMING_KINDS)})"),
        ),
        (
            {"kind": "bounce", "start": 0, "end": 1},
            ("kind", f'unknown timing kind "bounce" (expected {", ".join(TIMING_KINDS)})'),
        ),
        ({"kind": "sine", "start": 0}, ("end", "required field missing")),
        (
            {"kind": "sine", "start": 0, "end": 1, "speed": 2},
            ("speed", "unknown field (expected kind, start, end)"),
        ),
        (
            {"kind": "sine_cruise", "start": 0, "end": 1, "k1": 0.1},
            ("k2", "required field missing"),
        ),
        (
            {"kind": "speed_constraints", "rest": 0, "stop": 9},
            ("fastest", "required field missing"),
        ),
        ({"kind": "track"}, ("track", "required field missing")),
        (
            {"kind": "pairs", "frames": [0, 1], "speed": 1},
            ("speed", "unknown field (expected kind, frames, smooth)"),
        ),
    ],
)
def test_reading_a_timing_names_the_bad_field(data, problem):
    with pytest.raises(SceneFileError) as caught:
        timing_from_dict(data, path=LECTURE_PATH)
    assert caught.value.problems[0] == problem


MODES = [
    FixedOrientation((0.3, 0.1, -0.7, 0.2)),
    KeyedOrientation([1.0, 10.0, 14.0], [[1, 0, 0, 0], [0.8, 0.1, 0.5, 0], [0, 1, 0, 0]], "squad"),
    PathOrientation("frenet"),
    PathOrientation("frenet", up=(0.0, 0.0, 1.0)),
    PathOrientation("rotation-minimizing", up=(0.1, 1.0, 0.0)),
    LookAtOrientation((1.0, 2.0, 3.0), up=(0.0, 0.0, 1.0)),
    LookAtOrientation("ball"),
    FixedOrientation(bank=Track.from_keys([1.0, 10.0], [0.0, 30.0])),
]


@pytest.mark.parametrize("mode", MODES, ids=lambda m: m.mode)
def test_orientation_modes_round_trip_through_the_orientation_codec(mode):
    data = _json_round_trip(orientation_to_dict(mode))
    assert data["mode"] in ORIENTATION_MODES
    again = orientation_from_dict(data)
    assert again == mode
    assert orientation_to_dict(again) == orientation_to_dict(mode)


def test_an_orientation_round_trip_keeps_quaternions_exact():
    mode = KeyedOrientation([0.0, 1.0], [[0.1, 0.2, 0.3, 0.4], [0.9, -0.2, 0.3, 1e-17]])
    again = orientation_from_dict(_json_round_trip(orientation_to_dict(mode)))
    assert np.array_equal(again.quaternions, mode.quaternions)


@pytest.mark.parametrize(
    ("data", "problem"),
    [
        (
            {"mode": "spin"},
            ("mode", f'unknown orientation mode "spin" (expected {", ".join(ORIENTATION_MODES)})'),
        ),
        ([1, 2], ("", "expected an orientation object, got [1, 2]")),
        (
            {"mode": "fixed", "quaternion": [1, 0, 0]},
            ("quaternion", "expected 4 finite numbers (w, x, y, z), got [1, 0, 0]"),
        ),
    ],
)
def test_reading_an_orientation_names_the_bad_field(data, problem):
    with pytest.raises(SceneFileError) as caught:
        orientation_from_dict(data)
    assert caught.value.problems == [problem]


def test_a_bank_without_columns_cannot_be_written():
    with pytest.raises(SceneFileError) as caught:
        orientation_to_dict(FixedOrientation(bank=_NoColumns()))
    assert caught.value.problems == [("bank", "cannot store a _NoColumns (no to_columns())")]


def test_a_bank_track_round_trips_and_turns_the_same():
    bank = Track.from_keys([1.0, 10.0, 20.0], [0.0, 30.0, -10.0])
    mode = PathOrientation("rotation-minimizing", bank=bank)
    again = orientation_from_dict(_json_round_trip(orientation_to_dict(mode)))
    assert again == mode
    frames = np.linspace(0.0, 25.0, 11)
    context = OrientationContext(motion=PathMotion(CURVY_PATH, EaseTiming("linear", 1.0, 60.0)))
    assert np.array_equal(again.orientations(frames, context), mode.orientations(frames, context))


# --- paths ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kind", "points", "extra", "reference"),
    [
        ("natural", [[0, 0, 0], [1, 2, 0], [3, 1, 1]], {}, natural_cubic),
        ("linear", [[0, 0], [1, 0], [1, 1]], {}, linear),
        ("catmull-rom", [[0, 0, 0], [1, 1, 0], [2, 0, 0]], {"alpha": 0.5}, None),
        ("bezier-chain", [[0, 0, 0], [1, 1, 0], [2, 1, 0], [3, 0, 0]], {}, bezier_chain),
        ("hermite", [[0, 0, 0], [1, 1, 1]], {"tangents": [[1, 0, 0], [0, 1, 0]]}, None),
    ],
)
def test_spline_paths_equal_the_core_constructors_and_round_trip(kind, points, extra, reference):
    curve = make_path(kind, points, **extra)
    assert isinstance(curve, SplinePath) and curve.kind == kind
    if kind == "catmull-rom":
        expected = catmull_rom(points, 0.5)
    elif kind == "hermite":
        expected = hermite(points, extra["tangents"])
    else:
        expected = reference(points)
    assert np.array_equal(curve.coefficients, expected.coefficients)
    data = json.loads(json.dumps(path_to_dict(curve)))
    assert data["kind"] == kind
    again = path_from_dict(data)
    assert np.array_equal(again.coefficients, curve.coefficients)  # type: ignore[attr-defined]
    assert path_to_dict(again) == path_to_dict(curve)


def test_a_bezier_of_any_degree_and_a_plain_cubic_are_stored_exactly():
    bezier = Bezier([[0, 0, 0], [1, 3, 0], [2, -1, 0.1], [3, 0, 0], [4, 1, 0]])
    again = path_from_dict(path_to_dict(bezier))
    assert isinstance(again, Bezier)
    assert np.array_equal(again.control_points, bezier.control_points)
    plain = catmull_rom([[0, 0, 0], [1, 1 / 3, 0], [2, 0, 0.7]], 0.5)
    assert type(plain) is PiecewiseCubic
    data = json.loads(json.dumps(path_to_dict(plain)))
    assert data["kind"] == "cubic"
    assert _bits(path_from_dict(data).coefficients) == _bits(plain.coefficients)  # type: ignore[attr-defined]


def test_a_path_that_is_not_a_known_curve_cannot_be_saved_and_the_old_file_stays(tmp_path):
    class Circle:
        domain = (0.0, 1.0)

        def evaluate(self, u, n=0):
            u = np.atleast_1d(np.asarray(u, dtype=float))
            return np.stack([np.cos(u), np.sin(u), 0 * u], axis=1)

    target = tmp_path / "scene.json"
    target.write_text("old")
    obj = SceneObject("o", position=PathMotion(Circle(), EaseTiming("linear", 0, 1)))
    with pytest.raises(SceneFileError, match=r"^objects\[0\]\.path: cannot store a Circle path"):
        save_scene(Scene(objects=[obj]), target)
    assert target.read_text() == "old"
    assert os.listdir(tmp_path) == ["scene.json"]


def test_bad_path_arguments_raise_value_errors_naming_them():
    with pytest.raises(ValueError, match="tangents"):
        make_path("hermite", [[0, 0, 0], [1, 0, 0]])
    with pytest.raises(ValueError, match="alpha"):
        make_path("natural", [[0, 0, 0], [1, 0, 0]], alpha=0.5)
    with pytest.raises(ValueError, match="kind"):
        SplinePath("bspline", [[0, 0, 0], [1, 0, 0]])


# --- saving ---------------------------------------------------------------------------------


def _old_file(tmp_path: Path) -> tuple[Path, bytes]:
    target = tmp_path / "scene.json"
    save_scene(load_scene(DATA / "good" / "bouncing_ball.json"), target)
    return target, target.read_bytes()


def test_saved_text_is_readable_and_parses_to_the_scene_dict(tmp_path):
    scene = _rich_scene()
    target = tmp_path / "rich.json"
    save_scene(scene, target)
    text = target.read_text("utf-8")
    assert text.endswith("}\n")
    assert '\n  "format": "inbetweener-scene",\n  "version": 1,\n' in text
    assert '"frames": [1.0, 5.0, 9.0, 14.0],' in text  # a column on one line
    assert "\n          [-5.0, 0.0, 0.0],\n" in text  # points one per line
    assert json.loads(text) == scene_to_dict(scene)


def test_save_is_atomic_when_the_serialiser_fails_midway(tmp_path, monkeypatch):
    target, before = _old_file(tmp_path)
    written: list[bytes] = []

    def failing_chunks(pieces: list[bytes]):
        written.append(b"".join(pieces)[:100])
        yield written[-1]
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(files, "_joined_chunks", failing_chunks)
    with pytest.raises(RuntimeError, match="disk on fire"):
        save_scene(_rich_scene(), target)
    assert written, "the failure did not happen mid-way"
    assert target.read_bytes() == before
    assert os.listdir(tmp_path) == ["scene.json"]


@pytest.mark.parametrize("failing", ["fsync", "replace", "write"])
def test_save_keeps_the_old_file_and_no_temporary_when_the_system_fails(
    tmp_path, monkeypatch, failing
):
    target, before = _old_file(tmp_path)

    def boom(*args: Any, **kwargs: Any) -> Any:
        raise OSError(28, "No space left on device")

    if failing == "write":
        monkeypatch.setattr(files, "_joined_chunks", lambda pieces: map(boom, [pieces]))
    else:
        monkeypatch.setattr(os, failing, boom)
    with pytest.raises(OSError, match="No space left"):
        save_scene(_rich_scene(), target)
    monkeypatch.undo()
    assert target.read_bytes() == before
    assert os.listdir(tmp_path) == ["scene.json"]


def test_save_refused_to_create_its_temporary_file_keeps_the_old_file(tmp_path, monkeypatch):
    target, before = _old_file(tmp_path)
    real_open = os.open

    def refuse(path: Any, flags: int, *args: Any) -> int:
        if str(path).endswith(".tmp"):
            raise PermissionError(13, "Permission denied", str(path))
        return real_open(path, flags, *args)

    monkeypatch.setattr(os, "open", refuse)
    with pytest.raises(PermissionError):
        save_scene(_rich_scene(), target)
    monkeypatch.undo()
    assert target.read_bytes() == before
    assert os.listdir(tmp_path) == ["scene.json"]


def test_save_fsyncs_the_file_and_its_folder(tmp_path, monkeypatch):
    synced: list[bool] = []
    real_fsync = os.fsync

    def record(fd: int) -> None:
        synced.append(stat.S_ISDIR(os.fstat(fd).st_mode))
        real_fsync(fd)

    monkeypatch.setattr(os, "fsync", record)
    save_scene(_rich_scene(), tmp_path / "scene.json")
    assert synced == [False, True]


def test_save_keeps_the_permissions_of_the_file_it_replaces(tmp_path):
    target, _ = _old_file(tmp_path)
    target.chmod(0o640)
    save_scene(_rich_scene(), target)
    assert stat.S_IMODE(target.stat().st_mode) == 0o640


def test_save_through_a_symbolic_link_replaces_the_file_it_points_to(tmp_path):
    real = tmp_path / "real.json"
    link = tmp_path / "link.json"
    real.write_text("old")
    link.symlink_to(real)
    save_scene(_rich_scene(), link)
    assert link.is_symlink()
    assert scene_to_dict(load_scene(real)) == scene_to_dict(_rich_scene())


def test_save_rejects_what_is_not_a_scene(tmp_path):
    with pytest.raises(ValueError, match="scene: expected a Scene"):
        save_scene("scene", tmp_path / "x.json")  # type: ignore[arg-type]
    assert os.listdir(tmp_path) == []


# --- the schema -----------------------------------------------------------------------------

_KEYWORDS = {
    "$schema", "$id", "$defs", "$ref", "title", "description", "type", "required", "properties",
    "additionalProperties", "propertyNames", "dependentRequired", "items", "minItems",
    "maxItems", "enum", "const", "oneOf", "minimum", "maximum", "exclusiveMinimum",
    "exclusiveMaximum", "minLength", "maxLength", "pattern",
}  # fmt: skip


def _schema_errors(schema: dict[str, Any], value: Any, where: str = "") -> list[str]:
    """A small validator for exactly the keywords the scene schema uses (a stand-in for the
    ``jsonschema`` package, which is not a test dependency)."""
    if "$ref" in schema:
        name = schema["$ref"].removeprefix("#/$defs/")
        return _schema_errors(SCHEMA["$defs"][name], value, where)
    errors: list[str] = []
    kinds = {
        "object": lambda v: isinstance(v, dict),
        "array": lambda v: isinstance(v, list),
        "string": lambda v: isinstance(v, str),
        "number": lambda v: type(v) in (int, float),
        "integer": lambda v: type(v) is int,
        "boolean": lambda v: isinstance(v, bool),
        "null": lambda v: v is None,
    }
    if "type" in schema:
        wanted = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(kinds[t](value) for t in wanted):
            return [f"{where}: not {wanted}"]
    if "const" in schema and value != schema["const"]:
        errors.append(f"{where}: not {schema['const']!r}")
    if "enum" in schema and value not in schema["enum"]:
        errors.append(f"{where}: not in enum")
    if "oneOf" in schema:
        matches = sum(not _schema_errors(option, value, where) for option in schema["oneOf"])
        if matches != 1:
            errors.append(f"{where}: matches {matches} of oneOf")
    if type(value) in (int, float):
        for key, test in (
            ("minimum", lambda v, b: v >= b),
            ("maximum", lambda v, b: v <= b),
            ("exclusiveMinimum", lambda v, b: v > b),
            ("exclusiveMaximum", lambda v, b: v < b),
        ):
            if key in schema and not test(value, schema[key]):
                errors.append(f"{where}: fails {key}")
    if isinstance(value, str) and len(value) < schema.get("minLength", 0):
        errors.append(f"{where}: too short")
    if isinstance(value, str) and "pattern" in schema and not re.search(schema["pattern"], value):
        errors.append(f"{where}: does not match {schema['pattern']}")
    if isinstance(value, str) and len(value) > schema.get("maxLength", math.inf):
        errors.append(f"{where}: too long")
    if isinstance(value, list):
        if len(value) < schema.get("minItems", 0) or len(value) > schema.get("maxItems", 1e18):
            errors.append(f"{where}: wrong length")
        if "items" in schema:
            for i, item in enumerate(value):
                errors += _schema_errors(schema["items"], item, f"{where}[{i}]")
    if isinstance(value, dict):
        properties = schema.get("properties", {})
        errors += [f"{where}.{k}: missing" for k in schema.get("required", []) if k not in value]
        for key, needs in schema.get("dependentRequired", {}).items():
            if key in value:
                errors += [f"{where}.{k}: missing" for k in needs if k not in value]
        for key, item in value.items():
            if "propertyNames" in schema:
                errors += _schema_errors(schema["propertyNames"], key, f"{where}.{key} (name)")
            if key in properties:
                errors += _schema_errors(properties[key], item, f"{where}.{key}")
            elif schema.get("additionalProperties") is False:
                errors.append(f"{where}.{key}: not allowed")
            elif isinstance(schema.get("additionalProperties"), dict):
                errors += _schema_errors(schema["additionalProperties"], item, f"{where}.{key}")
    return errors


def _walk(node: Any):
    if isinstance(node, dict):
        yield node
        for key, item in node.items():
            if key not in ("properties", "$defs", "dependentRequired"):
                yield from _walk(item)
            elif key != "dependentRequired":
                for sub in item.values():
                    yield from _walk(sub)
    elif isinstance(node, list):
        for item in node:
            yield from _walk(item)


def test_schema_is_well_formed_draft_2020_12_and_names_every_top_level_field():
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert set(SCHEMA["properties"]) == set(SCENE_FIELDS)
    assert set(SCHEMA["required"]) == {"format", "version", "fps", "frame_range", "objects"}
    assert SCHEMA["properties"]["version"] == {"const": FORMAT_VERSION}
    object_fields = set(SCHEMA["$defs"]["object"]["properties"])
    assert object_fields == set(OBJECT_FIELDS)
    assert set(SCHEMA["$defs"]["camera"]["properties"]) == object_fields | set(CAMERA_FIELDS)
    assert set(SCHEMA["$defs"]["track"]["properties"]) == set(tracks.TRACK_FIELDS)
    kinds = {option["properties"]["kind"]["const"] for option in SCHEMA["$defs"]["path"]["oneOf"]}
    assert kinds == set(PATH_KINDS)
    for node in _walk(SCHEMA):
        assert set(node) <= _KEYWORDS, set(node) - _KEYWORDS
        if "$ref" in node:
            assert node["$ref"].removeprefix("#/$defs/") in SCHEMA["$defs"], node["$ref"]


def _tags(definition: str, tag: str) -> list[str]:
    return [option["properties"][tag]["const"] for option in SCHEMA["$defs"][definition]["oneOf"]]


def test_the_schema_and_the_codec_tables_name_the_same_kinds():
    assert PATHS.names == PATH_KINDS and set(_tags("path", "kind")) == set(PATH_KINDS)
    assert TIMINGS.names == TIMING_KINDS and set(_tags("timing", "kind")) == set(TIMING_KINDS)
    assert ORIENTATIONS.names == ORIENTATION_MODES
    assert set(_tags("orientation", "mode")) == set(ORIENTATION_MODES)
    columns = {column.name for column in KEY_COLUMNS}
    assert set(tracks.TRACK_FIELDS) == columns | {"extrapolation", "smoothing"}
    assert set(SCHEMA["$defs"]["track"]["properties"]) == set(tracks.TRACK_FIELDS)
    assert SCHEMA["$defs"]["track"]["properties"]["smoothing"]["enum"] == list(SMOOTHINGS)
    assert tracks.TRACK_FIELDS[:2] == ("frames", "values")


@pytest.mark.parametrize("path", GOOD, ids=[p.name for p in GOOD])
def test_schema_accepts_every_good_scene_and_what_we_save(path):
    assert _schema_errors(SCHEMA, json.loads(path.read_text("utf-8"))) == []
    assert _schema_errors(SCHEMA, json.loads(scene_to_json(load_scene(path)))) == []


def test_schema_accepts_a_saved_scene_with_every_feature():
    assert _schema_errors(SCHEMA, json.loads(scene_to_json(_rich_scene()))) == []


@pytest.mark.parametrize(
    "name",
    [
        "wrong_type_objects.json",
        "unknown_field.json",
        "future_version.json",
        "point_not_numbers.json",
        "unknown_interpolation.json",
        "missing_fps.json",
        "path_without_timing.json",
    ],
)
def test_schema_rejects_structurally_bad_scenes(name):
    assert _schema_errors(SCHEMA, json.loads((BAD / name).read_text("utf-8")))


def test_schema_agrees_with_the_jsonschema_package_when_it_is_installed():
    jsonschema = pytest.importorskip("jsonschema")
    validator = jsonschema.Draft202012Validator(SCHEMA)
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    for path in GOOD:
        assert list(validator.iter_errors(json.loads(path.read_text("utf-8")))) == []
    assert list(validator.iter_errors(json.loads((BAD / "unknown_field.json").read_text())))


# --- the format document ----------------------------------------------------------------------

DOC = Path(__file__).resolve().parents[2] / "docs" / "scene-format.md"


def _doc_blocks() -> list[Any]:
    text = DOC.read_text("utf-8")
    return [json.loads(block.split("```")[0]) for block in text.split("```json\n")[1:]]


def test_the_complete_example_in_the_format_document_loads_and_bakes():
    example = _doc_blocks()[0]
    scene = scene_from_dict(example)
    baked = scene.bake(np.array([22.0, 34.0, 67.0]))
    assert np.allclose(baked["ball"]["position"][[0, 2]], [[-5, 0, 0], [5, 0, 0]])
    assert np.allclose(baked["camera"]["position"], [0, 2, 15])
    assert _schema_errors(SCHEMA, example) == []


def test_the_path_and_track_fragments_in_the_format_document_are_valid():
    blocks = _doc_blocks()
    path = next(b for b in blocks if "kind" in b)
    assert isinstance(path_from_dict(path), SplinePath)
    track = next(b for b in blocks if "frames" in b and "values" in b)
    assert len(track_from_dict(track)) == 3
    orientation = next(b for b in blocks if "mode" in b)
    assert scene_from_dict(
        _header(
            objects=[
                {
                    "name": "o",
                    "path": path,
                    "timing": {"kind": "linear", "start": 1, "end": 50},
                    "orientation": orientation,
                }
            ]
        )
    )


def test_a_name_that_is_not_a_string_is_reported_once():
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(_header(objects=[{"name": 5}]))
    assert caught.value.problems == [("objects[0].name", "expected a non-empty string, got 5")]


def test_what_cannot_be_saved_is_reported_at_its_json_path():
    class Odd:
        def evaluate(self, frames, n=0):
            return np.zeros_like(np.atleast_1d(np.asarray(frames, dtype=float)))

    scene = Scene(objects=[SceneObject("a", tracks={"wing flap": Odd(), "x": Odd()})])
    with pytest.raises(SceneFileError) as caught:
        scene_to_dict(scene)
    assert caught.value.problems == [
        ('objects[0].tracks["wing flap"]', "cannot store a Odd (no to_columns())"),
        ("objects[0].tracks.x", "cannot store a Odd (no to_columns())"),
    ]


@settings(max_examples=500, deadline=None)
@given(st.text(alphabet='"[]{}a\\\n', max_size=80))
def test_nesting_ignores_brackets_in_strings_as_a_regular_expression_would(text):
    import re

    from core.scene_io import json_text

    raw = text.encode()
    plain = raw.replace(b"\\\\", b"").replace(b'\\"', b"")
    structure = re.sub(rb'"[^"]*(?:"|\Z)', b"", plain)  # the oracle: strings removed by a regex
    depth = deepest = count = 0
    for byte in structure:
        if byte in b"[{":
            depth += 1
            count += 1
        elif byte in b"]}":
            depth -= 1
        deepest = max(deepest, depth)
    assert json_text._nesting(raw) == (deepest, count)


@pytest.mark.parametrize(
    "path",
    [*GOOD, *sorted((DATA.parents[1] / "resources/examples").glob("*.json"))],
    ids=lambda p: p.name,
)
def test_a_saved_file_is_the_text_of_its_plain_dictionary(path):
    """The file writer encodes track columns from their arrays: the text is the same as the
    plain lists' (``scene_to_dict``) would give."""
    scene = load_scene(path)
    pieces: list[bytes] = []
    emit(scene_to_dict(scene), "", pieces)
    assert scene_to_json(scene) == b"".join(pieces).decode() + "\n"
