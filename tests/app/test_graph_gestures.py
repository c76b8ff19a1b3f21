"""The graph editor's gestures with plain events: (frame, value) points, pixel offsets and
modifiers on a real Document; no widget is made."""

from __future__ import annotations

import subprocess
import sys

import pytest

from app.document import Document
from app.selection import Selection
from app.views.graph_editor.gestures import Gestures, Hit, Modifiers, selection_mode
from app.views.graph_editor.normalize import IDENTITY, ValueMap
from core import keytools
from core.scene import Scene, SceneObject
from core.track import Track

NONE = Modifiers()
SHIFT = Modifiers(shift=True)
CTRL = Modifiers(ctrl=True)
X, Y, BANK = ("ball", "x"), ("ball", "y"), ("cube", "bank")


def _scene() -> Scene:
    ball = SceneObject(
        "ball",
        tracks={
            "x": Track.from_keys([1.0, 11.0, 21.0], [0.0, 5.0, 2.0]),
            "y": Track.from_keys([1.0, 21.0], [-1.0, -1.0], interpolation="linear"),
        },
    )
    cube = SceneObject("cube", tracks={"bank": Track.from_keys([3.0, 15.0], [-3.0, -2.0])})
    return Scene(frame_range=(1.0, 30.0), objects=[ball, cube])


class View:
    """The view side of the gestures: every track editable unless hidden or locked; box picking
    by (frame, value), edges included."""

    def __init__(self, document: Document) -> None:
        self.document = document
        self.hidden: set[tuple[str, str]] = set()
        self.maps: dict[tuple[str, str], ValueMap] = {}

    def editable(self, key: tuple[str, str]) -> bool:
        return key not in self.hidden and not self.document.is_locked(*key)

    def handles_in(self, first, second):
        (x0, x1), (y0, y1) = sorted((first[0], second[0])), sorted((first[1], second[1]))
        found = {}
        for name, obj in self.document.scene.objects.items():
            for channel, track in obj.tracks.items():
                key = (name, channel)
                if not self.editable(key):
                    continue
                picked = {
                    (i, side)
                    for side, points in (
                        ("left", track.left_handles),
                        ("right", track.right_handles),
                    )
                    for i, (f, v) in enumerate(points.tolist())
                    if x0 <= f <= x1 and y0 <= v <= y1
                }
                if picked:
                    found[key] = frozenset(picked)
        return found

    def key_frames(self, moving):
        frames = [
            f
            for name, obj in self.document.scene.objects.items()
            for channel, track in obj.tracks.items()
            if (name, channel) not in self.hidden
            for i, f in enumerate(track.frames.tolist())
            if i not in moving.get((name, channel), ())
        ]
        return sorted(frames)

    def value_step(self):
        return 0.5

    def value_map(self, key):
        return self.maps.get(key, IDENTITY)

    def keys_in(self, first, second) -> Selection:
        (x0, x1), (y0, y1) = sorted((first[0], second[0])), sorted((first[1], second[1]))
        found: Selection = {}
        for name, obj in self.document.scene.objects.items():
            for channel, track in obj.tracks.items():
                key = (name, channel)
                if not self.editable(key):
                    continue
                inside = (
                    (track.frames >= x0)
                    & (track.frames <= x1)
                    & (track.values >= y0)
                    & (track.values <= y1)
                )
                if inside.any():
                    found[key] = frozenset(int(i) for i in inside.nonzero()[0])
        return found


@pytest.fixture
def document() -> Document:
    return Document(_scene())


@pytest.fixture
def view(document) -> View:
    return View(document)


@pytest.fixture
def gestures(document, view) -> Gestures:
    return Gestures(document, view)


def _key(key: tuple[str, str], index: int) -> Hit:
    return Hit("key", key, index)


def _drag(gestures, press, hit, moves, modifiers=NONE, release=True, pixels_per_unit=10.0):
    """Press at press on hit, move through the points (pixel offsets: pixels_per_unit per
    frame or value, y up as on screen), then release at the last."""
    gestures.press(press, hit, modifiers)
    for point in moves:
        pixels = ((point[0] - press[0]) * pixels_per_unit, (press[1] - point[1]) * pixels_per_unit)
        gestures.move(point, pixels, modifiers)
    if release:
        last = moves[-1]
        pixels = ((last[0] - press[0]) * pixels_per_unit, (press[1] - last[1]) * pixels_per_unit)
        gestures.release(last, pixels, modifiers)


# --- selection modes and clicks --------------------------------------------------------------


def test_ctrl_toggles_shift_adds_and_no_modifier_replaces():
    assert selection_mode(NONE) == "replace"
    assert selection_mode(SHIFT) == "add"
    assert selection_mode(CTRL) == "toggle"
    assert selection_mode(Modifiers(shift=True, ctrl=True)) == "toggle"


def test_clicks_select_add_toggle_and_clear(document, gestures):
    gestures.click(_key(X, 0), NONE)
    assert document.selected_keys == {X: frozenset({0})}
    gestures.click(_key(BANK, 1), SHIFT)
    assert document.selected_keys == {X: frozenset({0}), BANK: frozenset({1})}
    gestures.click(_key(X, 0), CTRL)
    assert document.selected_keys == {BANK: frozenset({1})}
    gestures.click(None, SHIFT)  # Shift-click on empty space keeps the selection
    assert document.selected_keys == {BANK: frozenset({1})}
    gestures.click(Hit("handle", BANK, 1, "left"), SHIFT)  # a handle joins the selection
    assert document.selected_keys == {BANK: frozenset({1})}
    assert document.selected_handles == {BANK: frozenset({(1, "left")})}
    gestures.click(Hit("handle", X, 0, "right"), NONE)  # alone: the handle, no keys
    assert document.selected_keys == {}
    assert document.selected_handles == {X: frozenset({(0, "right")})}
    gestures.click(_key(X, 1), SHIFT)
    assert document.selected_handles == {X: frozenset({(0, "right")})}
    gestures.click(None, NONE)
    assert document.selected_keys == {} and document.selected_handles == {}


def test_a_double_click_inserts_on_the_curve_at_a_whole_frame_unless_ctrl(document, gestures):
    gestures.double_click((6.4, 99.0), X, NONE)
    track = document.track(*X)
    assert track.frames.tolist() == [1.0, 6.0, 11.0, 21.0]
    assert document.selected_keys == {X: frozenset({1})}
    assert document.undo_stack.text(0) == "Insert 1 key"
    gestures.double_click((16.25, 0.0), X, CTRL)
    assert 16.25 in document.track(*X).frames
    gestures.double_click((8.0, 0.0), None, NONE)  # no curve near: nothing
    assert document.undo_stack.count() == 2


# --- key drags -------------------------------------------------------------------------------


def test_a_key_drag_snaps_the_grabbed_key_to_whole_frames_as_one_undo_step(document, gestures):
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(12.2, 5.5), (14.3, 6.0)])
    track = document.track(*X)
    assert track.frames[1] == 14.0 and track.values[1] == pytest.approx(6.0)
    stack = document.undo_stack
    assert stack.count() == 1 and stack.text(0) == "Move 1 key"
    assert document.selected_keys == {X: frozenset({1})}
    document.undo()
    assert document.track(*X) == _scene().objects["ball"].tracks["x"]


def test_snapping_puts_an_off_grid_key_on_the_nearest_whole_frame(document, gestures):
    document.move_keys({X: {1}}, 0.25, 0.0)  # the key now sits at 11.25
    _drag(gestures, (11.25, 5.0), _key(X, 1), [(13.4, 5.0)])
    assert document.track(*X).frames[1] == 13.0


def test_ctrl_frees_the_drag_from_whole_frames(document, gestures):
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(14.3, 5.0)], modifiers=CTRL)
    assert document.track(*X).frames[1] == pytest.approx(14.3)


def test_shift_locks_the_axis_the_drag_starts_along(document, gestures):
    # 2 frames right, 0.1 up: along x once past 4 pixels; then the value stays
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(13.0, 5.1), (16.0, 9.0)], modifiers=SHIFT)
    track = document.track(*X)
    assert track.frames[1] == 16.0 and track.values[1] == 5.0
    gestures2 = Gestures(document, View(document))
    _drag(gestures2, (16.0, 5.0), _key(X, 1), [(16.1, 7.0), (19.0, 8.0)], modifiers=SHIFT)
    track = document.track(*X)
    assert track.frames[1] == 16.0 and track.values[1] == pytest.approx(8.0)


def test_pressing_an_unselected_key_replaces_the_selection_and_shift_adds_it(document, gestures):
    document.set_selected_keys({X: {0}})
    _drag(gestures, (21.0, 2.0), _key(X, 2), [(22.0, 2.0)])
    assert document.selected_keys == {X: frozenset({2})}
    assert document.track(*X).frames.tolist() == [1.0, 11.0, 22.0]
    document.set_selected_keys({BANK: {0}})
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(12.0, 5.0)], modifiers=SHIFT)
    assert document.selected_keys == {BANK: frozenset({0}), X: frozenset({1})}
    assert document.track(*BANK).frames.tolist() == [4.0, 15.0]
    assert document.undo_stack.text(1) == "Move 2 keys"


def test_a_drag_on_a_selected_key_moves_every_selected_key_of_every_object(document, gestures):
    document.set_selected_keys({X: {0, 1}, Y: {1}, BANK: {1}})
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(12.0, 5.0), (14.0, 6.0)])
    assert document.track(*X).frames.tolist() == [4.0, 14.0, 21.0]
    assert document.track(*Y).frames.tolist() == [1.0, 24.0]
    assert document.track(*BANK).frames.tolist() == [3.0, 18.0]
    assert document.track(*BANK).values[1] == pytest.approx(-1.0)
    stack = document.undo_stack
    assert stack.count() == 1 and stack.text(0) == "Move 4 keys"
    assert document.selected_keys == {X: frozenset({0, 1}), Y: frozenset({1}), BANK: {1}}
    document.undo()
    for obj, channel in (X, Y, BANK):
        assert document.track(obj, channel) == _scene().objects[obj].tracks[channel]


def test_keys_of_locked_or_hidden_tracks_stay_put_though_selected(document, view, gestures):
    document.set_selected_keys({X: {1}, Y: {1}, BANK: {1}})
    document.set_locked(*Y, True)
    view.hidden.add(BANK)
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(13.0, 5.0)])
    assert document.track(*X).frames[1] == 13.0
    assert document.track(*Y).frames.tolist() == [1.0, 21.0]
    assert document.track(*BANK).frames.tolist() == [3.0, 15.0]
    assert document.undo_stack.text(0) == "Move 1 key"


def test_a_key_dragged_past_its_neighbour_stays_selected_at_its_new_index(document, gestures):
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(18.0, 5.0), (25.0, 4.0)])
    track = document.track(*X)
    assert track.frames.tolist() == [1.0, 21.0, 25.0]
    assert document.selected_keys == {X: frozenset({2})}


def test_a_press_and_release_without_a_move_leaves_no_undo_step(document, gestures):
    gestures.press((11.0, 5.0), _key(X, 1), NONE)
    gestures.release((11.0, 5.0), (0.0, 0.0), NONE)
    assert document.undo_stack.count() == 0
    assert document.selected_keys == {X: frozenset({1})}  # the press selected it


def test_cancel_puts_back_the_model_and_the_selection_from_before_the_press(document, gestures):
    document.set_selected_keys({BANK: {0}})
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(17.0, 3.0)], release=False)
    assert document.track(*X).frames[1] == 17.0
    assert gestures.kind == "keys"
    assert gestures.cancel()
    assert document.track(*X) == _scene().objects["ball"].tracks["x"]
    assert document.selected_keys == {BANK: frozenset({0})}
    assert not gestures.move((20.0, 3.0), (90.0, 20.0), NONE)
    gestures.release((20.0, 3.0), (90.0, 20.0), NONE)
    assert document.undo_stack.count() == 0 and gestures.kind is None
    assert not gestures.cancel()


def test_an_undo_mid_drag_ends_the_drag(document, gestures):
    document.move_keys({BANK: {0}}, 1.0, 0.0)
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(13.0, 5.0)], release=False)
    document.undo()  # cancels the drag's edit, then undoes the bank move
    assert document.track(*X) == _scene().objects["ball"].tracks["x"]
    assert not gestures.move((15.0, 5.0), (40.0, 0.0), NONE)
    assert gestures.kind is None
    assert document.track(*X).frames[1] == 11.0
    assert document.undo_stack.index() == 0


# --- handle drags ----------------------------------------------------------------------------


def test_a_handle_drag_moves_the_handle_by_the_pointer_offset_unsnapped(document, gestures):
    document.set_selected_keys({X: {1}})
    start = document.track(*X).right_handles[1].copy()
    press = (float(start[0]), float(start[1]))
    _drag(gestures, press, Hit("handle", X, 1, "right"), [(press[0] + 0.7, press[1] + 1.3)])
    expected = _scene().objects["ball"].tracks["x"]
    expected.set_handle(1, "right", (start[0] + 0.7, start[1] + 1.3))
    assert document.track(*X) == expected
    assert document.track(*X).tangents[1] == "aligned"
    assert document.undo_stack.text(0) == "Move handle"
    assert document.selected_keys == {X: frozenset({1})}


def test_shift_and_ctrl_do_not_change_a_handle_drag(document, gestures):
    document.set_selected_keys({X: {1}})
    start = document.track(*X).left_handles[1].copy()
    press = (float(start[0]), float(start[1]))
    point = (press[0] - 0.6, press[1] + 2.0)
    _drag(gestures, press, Hit("handle", X, 1, "left"), [point], modifiers=SHIFT)
    expected = _scene().objects["ball"].tracks["x"]
    expected.set_handle(1, "left", point)
    assert document.track(*X) == expected


# --- box select ------------------------------------------------------------------------------


def test_a_box_replaces_the_selection_shift_adds_and_ctrl_toggles(document, gestures):
    document.set_selected_keys({X: {0}})
    _drag(gestures, (8.0, 6.0), None, [(12.0, 0.0), (23.0, -4.0)])
    assert document.selected_keys == {
        X: frozenset({1, 2}),
        Y: frozenset({1}),
        BANK: frozenset({1}),
    }
    assert gestures.box is None and document.undo_stack.count() == 0
    _drag(gestures, (0.0, 1.0), None, [(2.0, -1.5)], modifiers=SHIFT)  # x's and y's first keys
    assert document.selected_keys == {
        X: frozenset({0, 1, 2}),
        Y: frozenset({0, 1}),
        BANK: frozenset({1}),
    }
    _drag(gestures, (9.0, 6.0), None, [(22.0, 1.0)], modifiers=CTRL)  # x's keys 1 and 2
    assert document.selected_keys == {X: frozenset({0}), Y: frozenset({0, 1}), BANK: {1}}


def test_the_box_follows_the_pointer_freely_and_skips_locked_tracks(document, gestures):
    document.set_locked(*BANK, True)
    gestures.press((8.0, 6.0), None, SHIFT)
    gestures.move((23.0, -4.0), (150.0, 100.0), SHIFT)  # Shift adds: it locks no axis
    assert gestures.kind == "box" and gestures.box == ((8.0, 6.0), (23.0, -4.0))
    gestures.release((23.0, -4.0), (150.0, 100.0), SHIFT)
    assert document.selected_keys == {X: frozenset({1, 2}), Y: frozenset({1})}


def test_cancel_drops_the_box_and_keeps_the_selection(document, gestures):
    document.set_selected_keys({BANK: {0}})
    _drag(gestures, (8.0, 6.0), None, [(23.0, -4.0)], release=False)
    assert gestures.cancel() and gestures.box is None
    assert document.selected_keys == {BANK: frozenset({0})}


def test_the_gestures_module_imports_no_qt():
    probe = (
        "import sys\n"
        "import app.views.graph_editor.gestures\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('PySide6', 'pyqtgraph')))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"


# --- pinning the curve -------------------------------------------------------------------------


def test_a_press_on_a_curve_pins_it_at_the_pressed_frame_to_the_pointers_value(gestures, document):
    before = document.track(*X).copy()
    press = (6.0, float(before.evaluate(6.0)))
    gestures.press(press, None, NONE, curve=X)
    assert gestures.kind == "pin"
    gestures.move((9.0, press[1] + 1.0), (30.0, -10.0), NONE)
    gestures.move((7.0, press[1] + 2.5), (10.0, -25.0), NONE)
    gestures.release((7.0, press[1] + 2.5), (10.0, -25.0), NONE)
    expected = before.copy()
    keytools.pin_curve(expected, 6.0, press[1] + 2.5)
    assert document.track(*X) == expected
    assert document.undo_stack.count() == 1


def test_a_curve_press_that_cannot_pin_is_a_box(gestures, document):
    for press in ((1.0, 0.0), (11.0, 5.0), (25.0, 2.0)):  # on a key, on a key, past the last
        gestures.press(press, None, NONE, curve=X)
        assert gestures.kind == "box"
        gestures.cancel()
    gestures.press((5.0, -1.0), None, NONE, curve=Y)  # a linear segment
    assert gestures.kind == "box"


def test_key_drags_snap_by_the_gestures_snapping_mode(gestures, document):
    gestures.snapping = "nearest-key"  # the other keys: frames 1, 3, 15, 21 (and x's 1, 21)
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(13.2, 5.3)])
    assert document.track(*X).frames[1] == 15.0
    document.undo()
    gestures.snapping = "value-grid"
    _drag(gestures, (11.0, 5.0), _key(X, 1), [(12.3, 5.3)])
    assert (document.track(*X).frames[1], document.track(*X).values[1]) == (12.0, 5.5)
    with pytest.raises(ValueError, match="snapping"):
        gestures.snapping = "magnet"


def test_drags_of_normalized_tracks_change_values_by_the_drawn_offset_over_the_scale(
    document, view, gestures
):
    view.maps = {X: ValueMap(0.4, -1.0), BANK: ValueMap(2.0, 5.0)}
    document.set_selected_keys({X: {1}, BANK: {0}})
    x_before, bank_before = document.track(*X).values.copy(), document.track(*BANK).values.copy()
    drawn = view.maps[X].drawn(5.0)
    gestures.press((11.0, drawn), Hit("key", X, 1), CTRL)
    gestures.release((11.0, drawn + 1.0), (0.0, -30.0), CTRL)
    assert document.track(*X).values[1] == pytest.approx(x_before[1] + 1.0 / 0.4, abs=1e-12)
    assert document.track(*BANK).values[0] == pytest.approx(bank_before[0] + 0.5, abs=1e-12)
    # A handle: its value moves by the drawn offset over its track's scale.
    document.set_selected_keys({X: {1}})
    start = document.track(*X).right_handles[1].copy()
    gestures.press((0.0, 0.0), Hit("handle", X, 1, "right"), NONE)
    gestures.release((2.0, 0.8), (20.0, -20.0), NONE)
    moved = document.track(*X).right_handles[1]
    assert moved[0] == pytest.approx(start[0] + 2.0)
    assert moved[1] == pytest.approx(start[1] + 0.8 / 0.4)
