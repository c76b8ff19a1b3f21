"""The inspector in the editor's window: its wrapped rows get the lines their texts need after a
new scene and a new selection (Qt's form layout once left them a line high until a later text)."""

from __future__ import annotations

import pytest

from app.views.value_label import ValueLabel
from tests.benchmarks.editor import build_crowd

pytestmark = pytest.mark.qt_log_ignore("This plugin does not support")  # shown windows, offscreen


def _clipped(window) -> list[tuple[str, int, int]]:
    """The inspector's shown value labels with less height than their text needs: (text,
    height, needed)."""
    labels = window.views["inspector"].findChildren(ValueLabel)
    return [
        (label.text(), label.height(), label.heightForWidth(label.width()))
        for label in labels
        if label.isVisible() and label.height() < label.heightForWidth(label.width())
    ]


def _wrapped(window) -> list[str]:
    """The texts of the Object box that take more than one line at their width."""
    inspector = window.views["inspector"]
    return [
        label.text()
        for label in inspector.findChildren(ValueLabel)
        if label.isVisible()
        and label.heightForWidth(label.width()) > label.fontMetrics().height() + 1
    ]


def _start(main_window, qtbot):
    """The editor as it starts: the window shown at 1280×800 in its layout, then the example
    (a helper, not a fixture: the window is dropped before the leak check)."""
    window = main_window(scene=None)
    window.reset_layout()
    qtbot.wait(50)
    window.load_example()
    qtbot.wait(300)
    return window


def test_at_start_up_every_wrapped_row_of_the_object_box_shows_its_lines(main_window, qtbot):
    window = _start(main_window, qtbot)
    assert window.document.selected_object == "glider"
    assert len(_wrapped(window)) >= 3  # position, timing, orientation, world
    assert _clipped(window) == []


def test_after_selecting_the_glider_again_its_rows_show_their_lines(main_window, qtbot):
    window = _start(main_window, qtbot)
    window.document.set_selected_object("beacon")
    qtbot.wait(200)
    assert _clipped(window) == []
    window.document.set_selected_object("glider")
    qtbot.wait(300)
    assert len(_wrapped(window)) >= 3
    assert _clipped(window) == []


def test_at_the_crowds_first_selection_its_rows_show_their_lines(main_window, qtbot):
    window = _start(main_window, qtbot)
    document = window.document
    document.new_scene(build_crowd())
    document.set_selected_object("flyer_00")
    qtbot.wait(300)
    assert len(_wrapped(window)) >= 3
    assert _clipped(window) == []
    box = window.views["inspector"].object_box
    geometry = {label: label.geometry() for label in box.findChildren(ValueLabel)}
    box.layout().invalidate()  # laid out from scratch: the same
    qtbot.wait(100)
    assert {label: label.geometry() for label in box.findChildren(ValueLabel)} == geometry
