"""Qt-free: the drag of a rotation key on one of its Euler curves, on the one drag helper.

A rotation key is one quaternion key of a ``KeyedOrientation``, drawn on the three curves
"rotation.x/y/z". Dragging it on the curve of axis a moves it by (dframe, ddegrees): its frame
moves (all three curves: it is one key) and the angle about a changes while the other two stay
as they read at the press; the key's quaternion is rebuilt from the three angles
(``core.euler.with_key_angles``). The whole drag is one live object edit, so one undo step; a
frame past a neighbouring key is refused and the key stays where it last could be
(``app.views.drag.EditSteps``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from app.document import Document
from app.views.drag import Drag, EditFn, EditSteps, Modifiers, Snap
from core.euler import with_key_angles

__all__ = ["start_rotation_drag"]


def start_rotation_drag(
    document: Document,
    obj: str,
    index: int,
    axis: int,
    press: tuple[float, float],
    snap: Callable[[tuple[float, float]], Snap | None] | None = None,
    report: Callable[[str], None] | None = None,
) -> Drag:
    """Begin dragging key ``index`` of obj's keyed rotation on the curve of ``axis`` (0, 1, 2)
    from ``press`` (frame, degrees); snap(anchor) gives the snap rule for the key's (frame,
    degrees) (None: none); report is told why a step was refused."""
    mode = document.keyed_orientation(obj)
    if mode is None:
        raise ValueError(f"obj: {obj!r} has no keyed orientation")
    if axis not in (0, 1, 2):
        raise ValueError(f"axis: expected 0, 1 or 2 (x, y, z), got {axis!r}")
    start = np.array(document.rotation_key_angles(obj, index), dtype=np.float64)
    frame = float(mode.frames[index])
    order = document.euler_order(obj)
    document.set_selected_rotation_key(obj, index)
    edit = document.begin_edit("Move rotation key", obj)

    def make(dx: float, dy: float, _modifiers: Modifiers) -> EditFn:
        angles = start.copy()
        angles[axis] += dy
        edited = with_key_angles(mode, index, angles, order, frame + dx)

        def apply(target: Any) -> Any:
            return target.set_orientation(edited)

        return apply

    rule = None if snap is None else snap((frame, float(start[axis])))
    return Drag(edit, press, EditSteps(make, report), snap=rule)
