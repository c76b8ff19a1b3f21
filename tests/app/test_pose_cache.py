"""The pose cache: frames planned by playback are evaluated ahead, in blocks and in steps, and
are what a single frame's evaluation gives; an edit drops them.

Oracle: ``Scene.evaluate`` of each frame on its own (core's single-frame path).
"""

from __future__ import annotations

import numpy as np
import pytest

from app import pose_cache
from app.pose_cache import PoseCache
from core.scene import Scene
from tests.core.test_scene import line, rich_scene


def _same(got, expected):
    assert got.keys() == expected.keys()
    for name, (position, orientation) in expected.items():
        np.testing.assert_array_equal(got[name][0], position, err_msg=name)
        assert got[name][1] == orientation, name


def _no_single_frames(monkeypatch):
    def refuse(*_args, **_kwargs):
        raise AssertionError("a planned frame was evaluated on its own")

    monkeypatch.setattr(Scene, "world_state", refuse)


def test_planned_frames_are_evaluated_ahead_in_steps_and_then_looked_up(monkeypatch):
    scene = rich_scene()
    cache = PoseCache()
    frames = [float(f) for f in range(2, 2 + 150)]
    cache.plan(scene, frames)
    assert cache.work(0.0)  # one step at least, work remains
    while cache.work(0.05):
        pass
    assert cache.ahead == len(frames)
    expected = {frame: scene.evaluate(frame) for frame in (2.0, 3.0, 77.0, 151.0)}
    _no_single_frames(monkeypatch)
    for frame, poses in expected.items():
        _same(cache.poses(scene, frame), poses)


def test_a_planned_frame_asked_for_before_its_block_is_done_is_finished_at_once(monkeypatch):
    scene = rich_scene()
    cache = PoseCache()
    cache.plan(scene, [5.0, 6.0, 7.0])
    expected = {frame: scene.evaluate(frame) for frame in (6.0, 7.0)}
    _no_single_frames(monkeypatch)
    for frame, poses in expected.items():
        _same(cache.poses(scene, frame), poses)


def test_an_edit_drops_the_frames_evaluated_ahead():
    scene = rich_scene()
    cache = PoseCache()
    cache.plan(scene, [1.0, 2.0, 3.0])
    cache.work(10.0)
    scene.objects["plane"].tracks = {**scene.objects["plane"].tracks, "y": line(3.0, -0.25)}
    cache.changed(["plane"])
    assert cache.ahead == 0
    _same(cache.poses(scene, 2.0), scene.evaluate(2.0))


def test_the_same_plan_again_is_kept_until_an_edit_drops_it():
    scene = rich_scene()
    cache = PoseCache()
    frames = [float(f) for f in range(1, 41)]
    cache.plan(scene, frames)
    blocks = list(cache._blocks)
    cache.plan(scene, frames)  # playback's timer waking on the same frame
    assert cache._blocks == blocks
    cache.work(10.0)
    assert cache.ahead == 40
    cache.changed(["plane"])
    cache.plan(scene, frames)  # planned again after the edit, evaluated again
    assert cache.ahead == 0 and cache.work(10.0) is False
    assert cache.ahead == 40
    _same(cache.poses(scene, 20.0), scene.evaluate(20.0))


def test_a_few_new_frames_wait_for_a_block_but_a_jump_plans_at_once(monkeypatch):
    scene = rich_scene()
    cache = PoseCache()
    cache.plan(scene, [float(f) for f in range(1, 101)])
    cache.work(10.0)
    blocks = []
    original = pose_cache._Block.__init__

    def counted(self, scene, frames):
        blocks.append(list(frames))
        original(self, scene, frames)

    monkeypatch.setattr(pose_cache._Block, "__init__", counted)
    cache.poses(scene, 1.0)
    cache.plan(scene, [float(f) for f in range(2, 103)])  # two frames more: not worth a block
    assert blocks == []
    cache.plan(scene, [500.0, 501.0])  # the next frame is not planned: planned now
    assert blocks == [[500.0, 501.0]]


def test_frames_ahead_that_are_no_longer_wanted_make_room_for_new_ones():
    scene = rich_scene()
    cache = PoseCache()
    cache.plan(scene, [float(f) for f in range(1, pose_cache.MOST_AHEAD + 1)])
    while cache.work(1.0):
        pass
    assert cache.ahead == pose_cache.MOST_AHEAD
    cache.plan(scene, [1000.0 + f for f in range(100)])
    while cache.work(1.0):
        pass
    assert cache.ahead == 100  # the old ones, not wanted now, made room
    assert all(1000.0 + f in cache._ahead for f in range(100))


@pytest.mark.parametrize("frames", [[], [3.0]])
def test_a_plan_of_nothing_new_queues_nothing(frames):
    scene = rich_scene()
    cache = PoseCache()
    cache.plan(scene, frames)
    cache.plan(scene, frames)
    assert cache.work(1.0) is False


def test_the_frame_left_is_kept_until_an_edit(monkeypatch):
    """A scrub back to a frame evaluated on its own looks it up; an edit drops it (the edit may
    have moved it), and the frame evaluated after the edit is kept again."""
    scene = rich_scene()
    cache = PoseCache()
    before = scene.evaluate(3.0)
    cache.poses(scene, 3.0)
    cache.poses(scene, 4.0)
    assert cache.ahead == 1
    single = Scene.world_state
    _no_single_frames(monkeypatch)
    _same(cache.poses(scene, 3.0), before)
    monkeypatch.setattr(Scene, "world_state", single)
    scene.objects["plane"].tracks = {**scene.objects["plane"].tracks, "y": line(3.0, -0.25)}
    cache.changed(["plane"])
    assert cache.ahead == 0
    edited = scene.evaluate(3.0)
    assert not np.array_equal(edited["plane"][0], before["plane"][0])
    _same(cache.poses(scene, 3.0), edited)  # the edited objects evaluated again
    cache.poses(scene, 4.0)
    _no_single_frames(monkeypatch)
    _same(cache.poses(scene, 3.0), edited)
