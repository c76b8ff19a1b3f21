"""Number fields take what animators type (1e6, 2*3, -12.5, +=5) and refuse anything else
visibly: in isolation, in the inspector and on the timeline."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st
from PySide6.QtCore import Qt

from app import theme
from app.document import Document
from app.main_window import EXAMPLE_SCENE
from app.views.inspector import Inspector
from app.views.number_field import NumberField, evaluate_number
from app.views.timeline import Timeline
from core.scene import Scene
from core.scene_io import load_scene

finite = st.floats(min_value=-1e12, max_value=1e12, allow_nan=False, allow_infinity=False)


@pytest.mark.parametrize(
    ("text", "current", "expected"),
    [
        ("1e6", 0.0, 1_000_000.0),
        ("2*3", 0.0, 6.0),
        ("-12.5", 0.0, -12.5),
        ("+=5", 10.0, 15.0),
        ("-=5", 10.0, 5.0),
        ("*=2", 10.0, 20.0),
        ("/=4", 10.0, 2.5),
        ("+5", 10.0, 5.0),
        (" (1 + 2) / 4 ", 0.0, 0.75),
        ("2**10", 0.0, 1024.0),
        ("pi/2", 0.0, math.pi / 2),
    ],
)
def test_numbers_and_arithmetic_are_taken(text, current, expected):
    assert evaluate_number(text, current) == expected


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("frame", "no names"),
        ("abc", "unknown name 'abc'"),
        ("5m", "not a number"),
        ("1,5", "not a number"),
        ("1/0", "not a finite number"),
        ("/=0", "cannot divide by 0"),
        ("", "type a number"),
        ("+=", "type a number"),
        ("__import__('os')", "not a number"),
    ],
)
def test_anything_else_is_refused_with_the_reason(text, reason):
    with pytest.raises(ValueError, match=reason):
        evaluate_number(text, 1.0)


@given(finite)
def test_a_number_typed_is_the_number(value):
    assert evaluate_number(repr(value)) == value


@given(finite, finite)
def test_products_and_relative_changes_match_python(a, b):
    assert evaluate_number(f"{a!r} * {b!r}") == a * b
    assert evaluate_number(f"+={b!r}", a) == a + b
    assert evaluate_number(f"-={b!r}", a) == a - b


def _type(qtbot, field: NumberField, text: str) -> None:
    field.setFocus()
    field.selectAll()
    qtbot.keyClicks(field, text)
    qtbot.keyClick(field, Qt.Key.Key_Return)


@pytest.fixture
def field(qtbot):
    widget = NumberField("The value")
    qtbot.addWidget(widget)
    widget.setValue(10.0)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def test_typed_arithmetic_is_taken_on_enter_and_reported_once(field, qtbot):
    taken: list[float] = []
    field.valueChanged.connect(taken.append)
    _type(qtbot, field, "2*3")
    assert field.value() == 6.0 and taken == [6.0]
    _type(qtbot, field, "+=5")
    assert field.value() == 11.0 and taken == [6.0, 11.0]
    assert field.text() == "11.000" and field.error == ""


def test_a_refused_text_turns_red_says_why_and_stays_as_typed(field, qtbot):
    taken: list[float] = []
    field.valueChanged.connect(taken.append)
    _type(qtbot, field, "12 apples")
    assert taken == [] and field.value() == 10.0
    assert field.text() == "12 apples"  # never silently altered
    assert field.error.startswith("not a number")
    assert field.toolTip().startswith("Refused: not a number") and "The value" in field.toolTip()
    assert theme.X_COLOR in field.styleSheet()
    shot = field.grab()
    shot.save("/tmp/number_field_refused.png")
    edge = shot.toImage().pixelColor(0, shot.height() // 2)
    assert edge.red() > 150 and edge.green() < 120  # the red border
    qtbot.keyClick(field, Qt.Key.Key_Escape)
    assert field.text() == "10.000" and field.error == "" and field.styleSheet() == ""
    assert field.toolTip() == "The value"


def test_a_value_out_of_range_is_refused(field, qtbot):
    field.setRange(0.0, 100.0)
    _type(qtbot, field, "1e6")
    assert field.value() == 10.0 and "out of range (0 to 100)" in field.error


def test_up_and_down_step_the_value(field, qtbot):
    field.setSingleStep(0.5)
    field.setFocus()
    qtbot.keyClick(field, Qt.Key.Key_Up)
    assert field.value() == 10.5
    qtbot.keyClick(field, Qt.Key.Key_Down)
    qtbot.keyClick(field, Qt.Key.Key_Down)
    assert field.value() == 9.5


def test_the_inspector_takes_a_relative_value_as_one_undo_step(qtbot):
    document = Document(load_scene(EXAMPLE_SCENE))
    view = Inspector(document)
    qtbot.addWidget(view)
    view.resize(320, 760)
    view.show()
    qtbot.waitExposed(view)
    document.set_selected_keys({("glider", "bank"): {1}})
    track = document.scene.objects["glider"].tracks["bank"]
    before = float(track.values[1])
    _type(qtbot, view.value_spin, "+=5")
    assert document.scene.objects["glider"].tracks["bank"].values[1] == before + 5.0
    assert document.undo_stack.count() == 1
    _type(qtbot, view.frame_spin, "frame + 1")
    assert "no names" in view.frame_spin.error
    assert document.scene.objects["glider"].tracks["bank"].frames[1] == 60.0
    assert document.undo_stack.count() == 1


def test_the_timeline_frame_fields_take_arithmetic_and_refuse_words(qtbot):
    examples = Path(EXAMPLE_SCENE).parent
    document = Document(Scene.load(examples / "showcase.json"))
    timeline = Timeline(document)
    qtbot.addWidget(timeline)
    timeline.resize(1100, 70)
    timeline.show()
    qtbot.waitExposed(timeline)
    qtbot.mouseClick(timeline.end_spin, Qt.MouseButton.LeftButton)
    timeline.end_spin.selectAll()
    qtbot.keyClicks(timeline.end_spin, "10*12")
    qtbot.keyClick(timeline.end_spin, Qt.Key.Key_Return)
    assert document.scene.frame_range[1] == 120.0
    assert timeline.end_spin.text() == "120"
    qtbot.mouseClick(timeline.start_spin, Qt.MouseButton.LeftButton)
    timeline.start_spin.selectAll()
    qtbot.keyClicks(timeline.start_spin, "start")
    qtbot.keyClick(timeline.start_spin, Qt.Key.Key_Return)
    assert document.scene.frame_range[0] == 1.0
    assert timeline.start_spin.text() == "start" and timeline.start_spin.error


def test_a_special_text_shows_the_minimum_and_typed_back_is_the_minimum(field, qtbot):
    field.setRange(0.0, 1e6)
    field.setSpecialValueText("none")
    field.setValue(0.0)
    assert field.text() == "none"
    taken: list[float] = []
    field.valueChanged.connect(taken.append)
    _type(qtbot, field, "300")
    assert field.value() == 300.0 and field.text() == "300.000"
    _type(qtbot, field, "None")
    assert field.value() == 0.0 and taken == [300.0, 0.0] and field.text() == "none"
    assert field.lineEdit() is field  # what spin-box code types into
