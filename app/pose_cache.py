"""World poses at the current frame, shared by every view that paints it, kept up to date cheaply.

After an edit only the edited objects and what depends on them are evaluated again
(``core.scene.Scene.world_state``); a new frame or a settings change evaluates everything.
Playback says which frames come next (``plan``): they are evaluated ahead, many at once in one
vectorised pass (``Scene.world_states_in_steps``), a step at a time in the editor's idle moments
(``work``), as a cached playback does; the frames are then looked up, not computed. Paused,
the timeline plans the frames around the one moved to (a scrub's next ones), and the frame a view
leaves is kept with them until an edit, so a scrub back looks it up too. Qt-free.
"""

from __future__ import annotations

import time
from collections.abc import Generator, Iterable, Sequence
from typing import Any

from core.scene import Scene, WorldState

__all__ = ["PoseCache"]

CHUNKS = (256,)
"""Sizes of the blocks a plan is cut into, the last repeated. An evaluation of a block costs
less than two of a single frame (the 240 frames of 100 animated objects: 83 ms against 49 ms
for one here, best of 5; its cost is mostly per object and per track, and a block does its
tracks, path parameters and upright orientations for all objects together), so a playback's
look-ahead is one block: evaluated in one pass, not in several that each pay it."""
MIN_BLOCK = 128
"""With frames already planned, new ones are queued once there are this many (a top-up block
is big for the same reason)."""
MOST_AHEAD = 512
"""Frames kept evaluated ahead at most."""


class _Block:
    """Frames being evaluated together, a step at a time."""

    def __init__(self, scene: Scene, frames: Sequence[float]) -> None:
        self.frames = frozenset(frames)
        self._steps: Generator[None, None, tuple[WorldState, ...]] = scene.world_states_in_steps(
            list(frames)
        )
        self.states: tuple[WorldState, ...] | None = None

    def step(self) -> bool:
        """One step; whether the block is done."""
        try:
            next(self._steps)
        except StopIteration as done:
            self.states = done.value
            return True
        return False

    def finish(self) -> tuple[WorldState, ...]:
        while self.states is None:
            self.step()
        return self.states


class PoseCache:
    """``scene.evaluate(frame)`` remembered for the last frame asked for, and for the frames a
    plan named, evaluated ahead (module doc)."""

    def __init__(self) -> None:
        self._state: WorldState | None = None
        self._poses: dict[str, tuple[Any, Any]] = {}
        self._stale: set[str] | None = None  # changed since _state; None: everything
        self._scene: Scene | None = None
        self._ahead: dict[float, WorldState] = {}
        self._blocks: list[_Block] = []  # planned, not yet evaluated; the first may be started
        self._order: tuple[float, ...] = ()  # the frames of the last plan, while it holds

    def poses(self, scene: Scene, frame: float) -> dict[str, tuple[Any, Any]]:
        """name → (world position, world orientation) at frame (a copy of the mapping)."""
        self._check_scene(scene)
        state, stale = self._state, self._stale
        if state is None or state.frame != frame or stale is None:
            state = self._ahead.get(frame) or self._planned(frame) or scene.world_state(frame)
        elif stale:
            state = scene.world_state(frame, state, stale)
        if state is not self._state:
            left = self._state
            kept = stale is not None and not stale and len(self._ahead) < MOST_AHEAD
            if left is not None and kept:
                self._ahead.setdefault(left.frame, left)  # still true: a scrub back finds it
            self._state, self._stale = state, set()
            self._poses = state.poses()
        return dict(self._poses)

    def changed(self, names: Iterable[str] | None = None) -> None:
        """Note a change of the named objects, or (None) of anything: what was evaluated
        ahead is dropped."""
        self._ahead.clear()
        self._blocks.clear()
        self._order = ()
        if names is None or self._stale is None:
            self._stale = None
        else:
            self._stale.update(names)

    def plan(self, scene: Scene, frames: Sequence[float]) -> None:
        """The frames that will be asked for next, in order: those neither evaluated nor
        planned yet are queued for ``work``."""
        self._check_scene(scene)
        order = list(dict.fromkeys(map(float, frames)))
        if not order or tuple(order) == self._order:
            return  # planned as asked already (playback's timer waking on the same frame)
        self._order = tuple(order)
        jump = order[0] not in self._ahead and not any(order[0] in b.frames for b in self._blocks)
        if jump:
            self._blocks.clear()  # what was queued comes later than what is needed now
        planned = set(self._ahead)
        for block in self._blocks:
            planned |= block.frames
        new = [f for f in order if f not in planned]
        if len(planned) + len(new) > MOST_AHEAD:
            wanted = set(order)
            for frame in [f for f in self._ahead if f not in wanted]:
                del self._ahead[frame]  # shown already, or out of the range played now
                planned.discard(frame)
        new = new[: max(MOST_AHEAD - len(planned), 0)]
        if planned and len(new) < MIN_BLOCK and not jump:
            return  # a block of a few frames costs nearly as much as a big one: wait
        sizes = iter(CHUNKS[len(self._blocks) :])  # past the first blocks: the last size
        while new:
            size = next(sizes, CHUNKS[-1])
            self._blocks.append(_Block(scene, new[:size]))
            new = new[size:]

    def work(self, budget: float) -> bool:
        """Evaluate planned frames for about ``budget`` seconds; whether work remains."""
        deadline = time.perf_counter() + budget
        while self._blocks:
            block = self._blocks[0]
            while not block.step():
                if time.perf_counter() >= deadline:
                    return True
            self._done(self._blocks.pop(0))
            if time.perf_counter() >= deadline:
                break
        return bool(self._blocks)

    @property
    def ahead(self) -> int:
        """How many frames are evaluated ahead."""
        return len(self._ahead)

    def _planned(self, frame: float) -> WorldState | None:
        """The state of a planned frame, its block (and those before it) finished now."""
        for i, block in enumerate(self._blocks):
            if frame in block.frames:
                for done in self._blocks[: i + 1]:
                    done.finish()
                    self._done(done)
                del self._blocks[: i + 1]
                return self._ahead[frame]
        return None

    def _done(self, block: _Block) -> None:
        for state in block.finish():
            self._ahead[state.frame] = state

    def _check_scene(self, scene: Scene) -> None:
        if scene is not self._scene:
            self._scene = scene
            self.changed()
