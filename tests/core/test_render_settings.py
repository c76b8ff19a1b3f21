"""Render settings: the model's checks, the codec's round trip and errors, the schema and docs."""

from __future__ import annotations

import json
import re
from pathlib import Path

import jsonschema
import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.render import DEFAULT_BACKGROUND, DRAWN_PARTS, MAX_RENDER_SIZE, RenderSettings
from core.scene import Scene
from core.scene_io import (
    SceneFileError,
    render_from_dict,
    render_to_dict,
    scene_from_dict,
    scene_from_json,
    scene_to_dict,
    scene_to_json,
)

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = json.loads((ROOT / "resources/schema/inbetweener-scene-1.schema.json").read_text())
EXAMPLE = ROOT / "resources/examples/bouncing_ball.json"

settings_strategy = st.builds(
    RenderSettings,
    width=st.integers(1, MAX_RENDER_SIZE),
    height=st.integers(1, MAX_RENDER_SIZE),
    background=st.from_regex(re.compile(r"#[0-9a-f]{6}"), fullmatch=True),
    grid=st.booleans(),
    paths=st.booleans(),
    ticks=st.booleans(),
    labels=st.booleans(),
    axes=st.booleans(),
)


def _problems(data) -> list[tuple[str, str]]:
    with pytest.raises(SceneFileError) as caught:
        render_from_dict(data)
    return caught.value.problems


def test_the_defaults_are_a_720p_picture_with_every_part_drawn():
    settings = RenderSettings()
    assert settings.size == (1280, 720)
    assert settings.background == DEFAULT_BACKGROUND
    assert all(getattr(settings, part) for part in DRAWN_PARTS)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"width": 0}, "width: expected 1 to 8192 pixels, got 0"),
        ({"height": 9000}, "height: expected 1 to 8192 pixels, got 9000"),
        ({"width": 12.0}, "width: expected a whole number of pixels, got 12.0"),
        ({"width": True}, "width: expected a whole number of pixels, got True"),
        ({"background": "red"}, "background: expected a colour #rrggbb"),
        ({"grid": 1}, "grid: expected true or false, got 1"),
        ({"colour": "#000000"}, "colour: not a render setting"),
    ],
)
def test_bad_settings_are_refused_naming_the_field(changes, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        RenderSettings().with_changes(**changes)


def test_a_colour_is_kept_in_lower_case():
    assert RenderSettings(background="#A0B1C2").background == "#a0b1c2"


@given(settings_strategy)
def test_settings_round_trip_through_the_codec_and_match_the_schema(settings):
    data = render_to_dict(settings)
    assert render_from_dict(json.loads(json.dumps(data))) == settings
    jsonschema.validate(data, SCHEMA["$defs"]["render"])


def test_every_field_is_optional_and_takes_its_default():
    assert render_from_dict({}) == RenderSettings()
    assert render_from_dict({"ticks": False}) == RenderSettings(ticks=False)
    assert render_from_dict({"size": [640, 360]}).size == (640, 360)


@pytest.mark.parametrize(
    ("data", "path", "reason"),
    [
        ({"size": [640]}, "render.size", "expected [width, height]"),
        ({"size": [640, 0]}, "render.size", "whole numbers of pixels from 1 to 8192"),
        ({"size": [640.5, 360]}, "render.size", "got [640.5, 360]"),
        ({"background": "#12345"}, "render.background", "expected a colour #rrggbb"),
        ({"labels": "yes"}, "render.labels", 'expected true or false, got "yes"'),
        ({"hud": True}, "render.hud", "unknown field"),
        ([], "render", "expected a render settings object"),
    ],
)
def test_bad_render_objects_name_the_json_path(data, path, reason):
    scene = scene_to_dict(Scene())
    scene["render"] = data
    with pytest.raises(SceneFileError) as caught:
        scene_from_dict(scene)
    ((where, why),) = caught.value.problems
    assert where == path and reason in why
    schema_errors = list(jsonschema.Draft202012Validator(SCHEMA).iter_errors(scene))
    assert schema_errors, "the schema should refuse it too"


def test_every_problem_of_a_render_object_is_reported():
    problems = _problems({"size": "big", "background": 3, "grid": None})
    assert [p for p, _ in problems] == ["size", "background", "grid"]


def test_a_scene_keeps_its_render_settings_through_a_save_and_load():
    scene = scene_from_json(EXAMPLE.read_text())
    scene.render = RenderSettings(width=640, height=480, background="#000000", grid=False)
    text = scene_to_json(scene)
    again = scene_from_json(text)
    assert again.render == scene.render
    assert json.loads(text)["render"] == {
        "size": [640, 480],
        "background": "#000000",
        "grid": False,
        "paths": True,
        "ticks": True,
        "labels": True,
        "axes": True,
    }
    jsonschema.validate(json.loads(text), SCHEMA)


def test_default_settings_are_not_written_so_old_files_stay_as_they_were():
    text = EXAMPLE.read_text()
    scene = scene_from_json(text)
    assert scene.render == RenderSettings()
    assert "render" not in scene_to_dict(scene)


def test_a_scene_refuses_anything_but_render_settings():
    with pytest.raises(ValueError, match="render: expected RenderSettings"):
        Scene().render = {"size": [1, 1]}  # type: ignore[assignment]


def test_the_render_fragment_in_the_format_document_is_the_defaults():
    text = (ROOT / "docs/scene-format.md").read_text()
    section = text.split("## Render settings", 1)[1]
    block = section.split("```json", 1)[1].split("```", 1)[0]
    assert render_from_dict(json.loads(block)) == RenderSettings()
    for field in ("size", "background", *DRAWN_PARTS):
        assert f"| `{field}` |" in section
