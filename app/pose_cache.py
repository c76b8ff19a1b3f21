"""World poses at the current frame, shared by every view that paints it, kept up to date cheaply.

After an edit only the edited objects and what depends on them are evaluated again
(``core.scene.Scene.world_state``); a new frame or a settings change evaluates everything.
Qt-free.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from core.scene import Scene, WorldState

__all__ = ["PoseCache"]


class PoseCache:
    """``scene.evaluate(frame)`` remembered for the last frame asked for (module doc)."""

    def __init__(self) -> None:
        self._state: WorldState | None = None
        self._poses: dict[str, tuple[Any, Any]] = {}
        self._stale: set[str] | None = None  # changed since _state; None: everything

    def poses(self, scene: Scene, frame: float) -> dict[str, tuple[Any, Any]]:
        """name → (world position, world orientation) at frame (a copy of the mapping)."""
        state, stale = self._state, self._stale
        if state is None or state.frame != frame or stale is None:
            state = scene.world_state(frame)
        elif stale:
            state = scene.world_state(frame, state, stale)
        if state is not self._state:
            self._state, self._stale = state, set()
            self._poses = state.poses()
        return dict(self._poses)

    def changed(self, names: Iterable[str] | None = None) -> None:
        """Note a change of the named objects, or (None) of anything."""
        if names is None or self._stale is None:
            self._stale = None
        else:
            self._stale.update(names)
