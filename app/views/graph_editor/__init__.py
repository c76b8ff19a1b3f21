"""The graph editor: the selected objects' tracks as curves of value over frame, edited by mouse.

How the pieces fit (each module says its own job):

- ``editor.GraphEditor`` — the widget; a thin layer that wires the others to the Document and
  turns Qt's mouse events into plain gesture input;
- ``channel_list.ChannelList`` — the rows of the listed tracks, their colours, Show toggles (view
  state) and Lock toggles (the Document's locks);
- ``items.TrackItem`` — one per shown track: draws it, hit-tests its keys and handles, and
  repaints from edit records (``follow``), never by diffing a copy;
- ``expression_item.ExpressionItem`` — one per shown expression channel: its dashed curve over
  the visible frames, evaluated lazily, never picked (the key tools skip expression rows and
  say so; Channel ▸ Convert to Keys bakes one to a track);
- ``rotation_item.RotationItem`` — one per shown "rotation.x/y/z" row of an object with a keyed
  orientation: that Euler curve (degrees, ``core.euler``) and its key diamonds;
  ``rotation_drag`` (Qt-free) drags a rotation key, rebuilding its quaternion, one undo step;
- ``gestures.Gestures`` — Qt-free: what a click (keys and handles), a key, handle or curve
  (pin) drag, a box select and a double-click mean, as Document calls over (frame, value), on
  the one drag helper (``app.views.drag``);
- ``actions`` — the keymap and the menus (interpolation, tangent mode, Blend, extrapolation,
  auto-handle smoothing);
- ``sliders`` — Qt-free: the slider tools and one slider interaction over the Document (one
  live edit, re-run from the start state at every step); ``slider_overlay`` — its Qt side:
  the overlay showing the factor and the mouse and keys that drive it;
- ``curve_copies`` — ghost curves (view state) and buffer curves (swapped as an undo step);
  ``velocity`` — the velocity overlay on a second axis and the spacing ticks;

Data flows one way: a gesture or a key calls the Document; the Document announces a
``DocumentChange``; the editor hands each key edit's ``TrackEdit`` to its item, which repaints
the strip the record names. Importing this package does not import Qt: ``GraphEditor`` is loaded
on first use, so ``gestures`` stays testable without it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from app.views.graph_editor.editor import GraphEditor

__all__ = ["GraphEditor"]


def __getattr__(name: str) -> Any:
    """``GraphEditor`` on first use (the editor module imports Qt; ``gestures`` does not)."""
    if name == "GraphEditor":
        from app.views.graph_editor.editor import GraphEditor

        return GraphEditor
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
