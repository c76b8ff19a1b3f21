"""Timeline markers and the preview range are part of the scene and its file (as Blender keeps
them): they round-trip exactly, files without them load, and bad values are refused by place."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.scene import Marker, Scene
from core.scene_io import (
    SceneFileError,
    markers_from_list,
    markers_to_list,
    scene_from_dict,
    scene_from_json,
    scene_to_dict,
    scene_to_json,
)
from tests.core.test_scene_io import SCHEMA, _doc_blocks, _schema_errors

frames = st.floats(-1e9, 1e9, allow_nan=False, allow_infinity=False)
names = st.text(st.characters(exclude_categories=("Cs",)), min_size=1, max_size=20)


@st.composite
def marker_lists(draw) -> list[Marker]:
    chosen = draw(st.lists(names, max_size=8, unique=True))
    return [Marker(name, draw(frames)) for name in chosen]


@st.composite
def preview_ranges(draw) -> tuple[float, float] | None:
    if draw(st.booleans()):
        return None
    first, last = sorted(draw(st.lists(frames, min_size=2, max_size=2, unique=True)))
    return (first, last)


@given(marker_lists(), preview_ranges())
def test_markers_and_preview_range_round_trip_bit_for_bit_through_the_file(markers, preview):
    scene = Scene(24, (1, 100), markers=markers, preview_range=preview)
    text = scene_to_json(scene)
    again = scene_from_json(text)
    assert again.markers == tuple(markers)
    assert [m.name for m in again.markers] == [m.name for m in markers]  # order kept
    assert again.preview_range == preview
    data = json.loads(text)
    assert ("markers" in data) == bool(markers)
    assert ("preview_range" in data) == (preview is not None)
    assert _schema_errors(SCHEMA, data) == []


@given(marker_lists())
def test_the_markers_list_codec_is_its_own_inverse(markers):
    assert markers_from_list(markers_to_list(markers)) == tuple(markers)


def test_a_file_without_them_loads_with_no_markers_and_no_preview_range():
    data = {"format": "inbetweener-scene", "version": 1, "fps": 24, "frame_range": [1, 9]}
    scene = scene_from_dict({**data, "objects": []})
    assert scene.markers == () and scene.preview_range is None
    assert "markers" not in scene_to_dict(scene) and "preview_range" not in scene_to_dict(scene)


def test_an_empty_markers_list_loads_and_is_not_written_back():
    data = {"format": "inbetweener-scene", "version": 1, "fps": 24, "frame_range": [1, 9]}
    scene = scene_from_dict({**data, "objects": [], "markers": []})
    assert scene.markers == ()
    assert "markers" not in scene_to_dict(scene)


def test_markers_are_written_name_then_frame_as_floats():
    scene = Scene(markers=[Marker("hit", 12)], preview_range=(3, 40))
    data = scene_to_dict(scene)
    assert data["markers"] == [{"name": "hit", "frame": 12.0}]
    assert list(data["markers"][0]) == ["name", "frame"]
    assert data["preview_range"] == [3.0, 40.0]


@pytest.mark.parametrize(
    ("markers", "message"),
    [
        ([Marker("a", 1), Marker("a", 2)], "markers[1]: duplicate marker name 'a'"),
        (["a"], "markers[0]: expected a Marker, got 'a'"),
    ],
)
def test_the_scene_refuses_bad_markers(markers, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        Scene(markers=markers)


@pytest.mark.parametrize(
    ("name", "frame", "message"),
    [
        ("", 1.0, "marker name: expected a non-empty string"),
        (5, 1.0, "marker name: expected a non-empty string"),
        ("a", math.nan, "marker 'a' frame: expected a finite number"),
        ("a", "3", "marker 'a' frame: expected a finite number"),
        ("a", 2e9, "marker 'a' frame: 2e\\+09 is outside"),
    ],
)
def test_a_marker_refuses_a_bad_name_or_frame(name, frame, message):
    with pytest.raises(ValueError, match=message):
        Marker(name, frame)


@pytest.mark.parametrize(
    ("preview", "message"),
    [
        ((5.0, 5.0), "preview_range: expected first < last"),
        ((9.0, 2.0), "preview_range: expected first < last"),
        ((1.0, math.inf), "preview_range: expected 2 finite numbers"),
        ((1.0,), "preview_range: expected 2 finite numbers"),
        ((0.0, 5e9), r"preview_range\[1\]: 5e\+09 is outside"),
    ],
)
def test_the_scene_refuses_a_bad_preview_range(preview, message):
    scene = Scene()
    with pytest.raises(ValueError, match=message):
        scene.preview_range = preview
    assert scene.preview_range is None


def test_a_marker_name_utf8_cannot_hold_is_refused_on_save_naming_its_place():
    scene = Scene(markers=[Marker("ok", 1), Marker("bad\ud800", 2)])
    with pytest.raises(SceneFileError, match=r"markers\[1\]\.name: cannot store"):
        scene_to_dict(scene)


def test_every_problem_in_the_markers_is_reported_at_once():
    data = {"format": "inbetweener-scene", "version": 1, "fps": 24, "frame_range": [1, 9]}
    bad = [{"name": "a", "frame": None}, {"frame": 2}, {"name": "a", "frame": 3}, 7]
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict({**data, "objects": [], "markers": bad, "preview_range": [3, "x"]})
    places = [where for where, _ in caught.value.problems]
    assert places == [
        "markers[0].frame",
        "markers[1].name",
        "markers[2].name",
        "markers[3]",
        "preview_range",
    ]


def test_the_markers_fragment_in_the_format_document_loads():
    block = next(b for b in _doc_blocks() if "markers" in b)
    data = {"format": "inbetweener-scene", "version": 1, "fps": 24, "frame_range": [1, 120]}
    scene = scene_from_dict({**data, "objects": [], **block})
    assert scene.markers == (Marker("take off", 12.0), Marker("land", 96.5))
    assert scene.preview_range == (10.0, 120.0)
