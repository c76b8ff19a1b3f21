"""The drag helper and the shared frame axis: rules checked with plain numbers."""

from __future__ import annotations

import pytest

from app.views.drag import SNAP_MODES, Drag, Modifiers, key_snap, snap_to_whole
from app.views.frame_axis import FrameAxis


class FakeEdit:
    """A LiveEdit stand-in that records what the drag asks of it."""

    def __init__(self) -> None:
        self.active = True
        self.applied: list[tuple[float, float]] = []
        self.committed = self.cancelled = False

    def commit(self) -> bool:
        self.active, self.committed = False, True
        return True

    def cancel(self) -> bool:
        self.active, self.cancelled = False, True
        return True


def _drag(edit, snap=None):
    def apply(target, dx, dy, _mods):
        target.applied.append((dx, dy))
        return True

    return Drag(edit, (10.0, 2.0), apply, snap=snap)


def test_a_drag_applies_the_total_offset_and_commits_once():
    edit = FakeEdit()
    drag = _drag(edit)
    assert drag.move((11.0, 2.5)) and drag.move((13.0, 1.0))
    assert edit.applied == [(1.0, 0.5), (3.0, -1.0)]
    assert drag.finish() and edit.committed and not drag.active
    assert not drag.move((20.0, 0.0)) and edit.applied[-1] == (3.0, -1.0)


def test_shift_locks_the_axis_moved_along_most_once_past_the_threshold():
    edit = FakeEdit()
    drag = _drag(edit)
    shift = Modifiers(shift=True)
    drag.move((10.5, 2.5), pixels=(2.0, 3.0), modifiers=shift)  # not far enough: free
    assert drag.axis is None and edit.applied[-1] == (0.5, 0.5)
    drag.move((15.0, 2.4), pixels=(20.0, 3.0), modifiers=shift)
    assert drag.axis == "x" and edit.applied[-1] == (5.0, 0.0)
    drag.move((15.0, 9.0), pixels=(20.0, 40.0), modifiers=shift)  # the lock holds
    assert edit.applied[-1] == (5.0, 0.0)
    drag.move((15.0, 9.0), pixels=(20.0, 40.0))  # Shift released: free again
    assert drag.axis is None and edit.applied[-1] == (5.0, 7.0)


def test_snapping_keeps_the_anchor_whole_unless_ctrl_is_held():
    edit = FakeEdit()
    drag = _drag(edit, snap=snap_to_whole(10.0))
    drag.move((12.4, 3.3))
    assert edit.applied[-1] == pytest.approx((2.0, 1.3))
    drag.move((12.4, 3.3), modifiers=Modifiers(ctrl=True))
    assert edit.applied[-1] == pytest.approx((2.4, 1.3))


def test_cancel_and_a_release_without_a_move_leave_nothing():
    edit = FakeEdit()
    drag = _drag(edit)
    assert not drag.finish() and edit.cancelled and not edit.committed
    other = FakeEdit()
    drag = _drag(other)
    drag.move((11.0, 2.0))
    assert drag.cancel() and other.cancelled and not drag.cancel()


def test_an_edit_ended_by_the_document_ends_the_drag():
    edit = FakeEdit()
    drag = _drag(edit)
    drag.move((11.0, 2.0))
    edit.active = False  # an undo cancelled it
    assert not drag.move((12.0, 2.0)) and not drag.active
    assert edit.applied == [(1.0, 0.0)]


def test_the_frame_axis_is_shared_without_loops(qtbot):
    axis = FrameAxis(0.0, 100.0)
    heard = []
    axis.rangeChanged.connect(lambda a, b: heard.append((a, b)))

    def refuse_below_five(first, last):  # a view whose limits refuse frames before 5
        if first < 5.0:
            axis.set_range(5.0, last)

    axis.rangeChanged.connect(refuse_below_five)
    axis.set_range(10.0, 50.0)
    axis.set_range(10.0, 50.0)  # the same range: nothing to say
    axis.set_range(-20.0, 60.0)
    assert heard == [(10.0, 50.0), (-20.0, 60.0), (5.0, 60.0)]
    assert axis.range == (5.0, 60.0)
    with pytest.raises(ValueError, match="expected finite first < last"):
        axis.set_range(3.0, 3.0)


def test_a_held_frame_axis_announces_the_last_range_once_on_release(qtbot):
    axis = FrameAxis(0.0, 100.0)
    heard = []
    axis.rangeChanged.connect(lambda a, b: heard.append((a, b)))
    axis.release()  # not held: nothing
    assert not axis.held
    axis.hold()
    assert axis.held
    axis.set_range(10.0, 50.0)
    axis.hold()  # nested: only the outermost release announces
    axis.set_range(20.0, 30.0)
    axis.release()
    assert heard == [] and axis.range == (20.0, 30.0)
    axis.release()
    assert heard == [(20.0, 30.0)]
    axis.hold()
    axis.release()  # nothing asked for while held: nothing to say
    axis.hold()
    axis.set_range(-5.0, 5.0)
    axis.set_range(20.0, 30.0)  # back to where it was held from: still announced, since a
    axis.release()  # view may have moved on its own meanwhile and must be put back
    assert heard == [(20.0, 30.0), (20.0, 30.0)]
    axis.set_range(1.0, 2.0)  # released: announced at once again
    assert heard[-1] == (1.0, 2.0)


# --- key snapping modes --------------------------------------------------------------------------


def test_key_snap_modes_by_hand():
    anchor = (10.0, 2.0)
    assert key_snap("none", anchor) is None
    assert key_snap("frame", anchor)(2.4, 0.37) == (2.0, 0.37)
    second = key_snap("second", anchor, fps=24.0)
    assert second(5.0, 0.5) == (14.0, 0.5)  # 15 → 24, the nearest second
    assert second(-4.0, 0.0) == (-10.0, 0.0)  # 6 → 0
    current = key_snap("current-frame", anchor, current_frame=33.0)
    assert current(-50.0, 1.0) == (23.0, 1.0)
    nearest = key_snap("nearest-key", anchor, key_frames=[40.0, 1.0, 17.0])
    assert nearest(4.0, 0.2) == (7.0, 0.2)  # 14 → 17
    assert nearest(-20.0, 0.0) == (-9.0, 0.0)  # −10 → 1
    assert nearest(90.0, 0.0) == (30.0, 0.0)  # 100 → 40
    assert key_snap("nearest-key", anchor, key_frames=[]) is None
    grid = key_snap("value-grid", anchor, value_step=0.25)
    dx, dy = grid(0.6, 0.4)  # value 2.4 → 2.5, frame 10.6 → 11
    assert dx == 1.0 and dy == pytest.approx(0.5)


def test_key_snap_refuses_bad_settings():
    with pytest.raises(ValueError, match="mode: expected one of frame"):
        key_snap("grid", (0.0, 0.0))
    with pytest.raises(ValueError, match="fps"):
        key_snap("second", (0.0, 0.0), fps=0.0)
    with pytest.raises(ValueError, match="value_step"):
        key_snap("value-grid", (0.0, 0.0), value_step=float("nan"))
    assert SNAP_MODES == ("frame", "second", "current-frame", "nearest-key", "value-grid", "none")


class _Live:
    """A stand-in live edit: active until committed or cancelled."""

    def __init__(self) -> None:
        self.active = True

    def commit(self) -> bool:
        self.active = False
        return True

    def cancel(self) -> bool:
        self.active = False
        return True


def test_watchers_hear_each_move_of_an_editing_drag_and_its_end():
    from app.views.drag import watch_drags

    heard: list[tuple[object, Modifiers]] = []
    unwatch = watch_drags(lambda drag, mods: heard.append((drag, mods)))
    try:
        drag = Drag(_Live(), (0.0, 0.0), lambda *_: True)
        shift = Modifiers(shift=True)
        drag.move((5.0, 1.0), (10.0, 1.0), shift)
        drag.move((6.0, 1.0), (12.0, 1.0), Modifiers(ctrl=True))
        assert heard == [(drag, shift), (drag, Modifiers(ctrl=True))]
        drag.finish()
        assert heard[-1] == (None, Modifiers())
        cancelled = Drag(_Live(), (0.0, 0.0), lambda *_: True)
        cancelled.move((1.0, 0.0))
        cancelled.cancel()
        assert heard[-1] == (None, Modifiers()) and len(heard) == 5
        box = Drag(None, (0.0, 0.0), lambda *_: True)  # a box select edits nothing: not told
        box.move((1.0, 1.0))
        box.finish()
        assert len(heard) == 5
    finally:
        unwatch()
    Drag(_Live(), (0.0, 0.0), lambda *_: True).move((1.0, 0.0))
    assert len(heard) == 5  # unwatched


def test_the_drag_hint_marks_the_held_modifiers():
    from app.views.drag import drag_hint

    drag = Drag(_Live(), (0.0, 0.0), lambda *_: True)
    assert drag_hint(drag, Modifiers()) == (
        "Dragging · Shift: axis lock · Ctrl: no snap · Esc: cancel"
    )
    drag.move((5.0, 0.0), (10.0, 0.0), Modifiers(shift=True))
    assert drag_hint(drag, Modifiers(shift=True, ctrl=True)) == (
        "Dragging · [Shift: axis lock on x] · [Ctrl: no snap] · Esc: cancel"
    )
