"""Accepted means it works: any scene the model accepts bakes to finite numbers at every frame.

Hypothesis draws scenes of every kind the model has (tracks of every interpolation, tangent mode
and extrapolation; paths of every kind; every timing and orientation mode; parents, look-at
targets and a camera) within the documented ranges, then bakes each at random frames inside and
outside its range. Every position, orientation, speed and scale must be finite, and every
orientation a unit quaternion; the scene file round trip gives the same bake.
"""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from core.handles import EXTRAPOLATIONS, TANGENT_MODES
from core.orientation import FixedOrientation, KeyedOrientation, LookAtOrientation, PathOrientation
from core.paths import make_path
from core.quaternion import Quaternion
from core.scene import Camera, Scene, SceneObject
from core.scene_io import scene_from_dict, scene_to_dict
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming
from core.track import INTERPOLATIONS, Track

coordinates = st.floats(-50.0, 50.0)


@st.composite
def tracks(draw, low: float = -10.0, high: float = 10.0, keys: int = 6) -> Track:
    count = draw(st.integers(1, keys))
    gaps = draw(st.lists(st.floats(0.01, 30.0), min_size=count - 1, max_size=count - 1))
    start = draw(st.floats(-20.0, 60.0))
    frames = start + np.concatenate([[0.0], np.cumsum(gaps)])
    values = draw(st.lists(st.floats(low, high), min_size=count, max_size=count))
    return Track.from_keys(
        frames,
        values,
        interpolation=draw(
            st.lists(st.sampled_from(INTERPOLATIONS), min_size=count, max_size=count)
        ),
        tangent=draw(st.lists(st.sampled_from(TANGENT_MODES), min_size=count, max_size=count)),
        extrapolation=(
            draw(st.sampled_from(EXTRAPOLATIONS)),
            draw(st.sampled_from(EXTRAPOLATIONS)),
        ),
        back=draw(st.floats(0.0, 4.0)),
        amplitude=draw(st.floats(0.0, 3.0)),
        period=draw(st.floats(0.0, 10.0)),
    )


@st.composite
def paths(draw):
    kind = draw(
        st.sampled_from(["natural", "catmull-rom", "hermite", "bezier-chain", "linear", "bezier"])
    )
    count = draw(st.integers(2, 6))
    if kind == "bezier-chain":
        count = 3 * max(1, count // 3) + 1
    points = np.array(
        draw(
            st.lists(
                st.tuples(coordinates, coordinates, coordinates), min_size=count, max_size=count
            )
        )
    )
    # Two points apart at least: a path of zero length cannot be timed (refused by the model).
    points[-1] = (
        points[0] + np.array([1.0, 0.5, 0.25]) + points[-1] * 0.0 + np.abs(points[-1]) * 0.1
    )
    extra = {}
    if kind == "hermite":
        extra["tangents"] = np.array(
            draw(
                st.lists(
                    st.tuples(coordinates, coordinates, coordinates), min_size=count, max_size=count
                )
            )
        )
    if kind == "catmull-rom":
        extra["alpha"] = draw(st.sampled_from([0.0, 0.5, 1.0]))
    return make_path(kind, points, **extra)


@st.composite
def timings(draw, path):
    kind = draw(
        st.sampled_from(
            ["linear", "sine", "sine_cruise", "constant_acceleration", "speed", "track", "pairs"]
        )
    )
    start = draw(st.floats(-10.0, 50.0))
    end = start + draw(st.floats(0.5, 100.0))
    if kind in ("linear", "sine"):
        return EaseTiming(kind, start, end)
    if kind in ("sine_cruise", "constant_acceleration"):
        a = draw(st.floats(0.0, 1.0))
        b = draw(st.floats(a, 1.0))
        names = ("k1", "k2") if kind == "sine_cruise" else ("t1", "t2")
        return EaseTiming(kind, start, end, **dict(zip(names, (a, b), strict=True)))
    if kind == "speed":
        fastest = draw(st.floats(start, end))
        if not start < fastest < end:
            fastest = 0.5 * (start + end)
        return EaseTiming.from_speed_constraints(start, fastest, end)
    if kind == "track":
        return TrackTiming(draw(tracks(0.0, 1.0)))
    joints = int(getattr(path, "segment_count", 1)) + 1
    frames = list(start + np.linspace(0.0, end - start, joints))
    for j in range(1, joints - 1):
        if draw(st.booleans()):
            frames[j] = None
    return PairTiming(path, frames, smooth=draw(st.booleans()))


def _unit_quaternion(draw) -> Quaternion:
    q = np.array(draw(st.tuples(*[st.floats(-1.0, 1.0)] * 4)))
    if np.linalg.norm(q) < 1e-3:
        q = np.array([1.0, 0.0, 0.0, 0.0])
    return Quaternion(*q)


@st.composite
def orientations(draw, has_path: bool, others: list[str]):
    modes = ["fixed", "keys", "look-at-point"] + (
        ["frenet", "rotation-minimizing"] if has_path else []
    )
    if others:
        modes.append("look-at-object")
    mode = draw(st.sampled_from(modes))
    bank = draw(st.none() | tracks(-90.0, 90.0))
    if mode == "fixed":
        return FixedOrientation(_unit_quaternion(draw), bank)
    if mode == "keys":
        count = draw(st.integers(1, 4))
        frames = np.cumsum(draw(st.lists(st.floats(0.5, 20.0), min_size=count, max_size=count)))
        quaternions = [_unit_quaternion(draw) for _ in range(count)]
        return KeyedOrientation(
            frames, quaternions, draw(st.sampled_from(["slerp", "squad"])), bank
        )
    up = draw(
        st.none()
        | st.tuples(coordinates, coordinates, coordinates).filter(
            lambda v: np.linalg.norm(v) > 1e-3
        )
    )
    if mode in ("frenet", "rotation-minimizing"):
        return PathOrientation(mode, up, bank)
    target = (
        draw(st.sampled_from(others))
        if mode == "look-at-object"
        else np.array(draw(st.tuples(coordinates, coordinates, coordinates)))
    )
    return LookAtOrientation(target, up if up is not None else (0.0, 1.0, 0.0), bank)


@st.composite
def scenes(draw) -> Scene:
    count = draw(st.integers(1, 4))
    objects: list[SceneObject] = []
    for i in range(count):
        name = f"o{i}"
        earlier = [o.name for o in objects]
        position = None
        if draw(st.booleans()):
            path = draw(paths())
            position = PathMotion(path, draw(timings(path)))
        channels = draw(
            st.lists(
                st.sampled_from(["x", "y", "z", "scale", "bank", "wobble"]), unique=True, max_size=3
            )
        )
        tracks_of = {}
        for channel in channels:
            low, high = (0.1, 3.0) if channel == "scale" else (-10.0, 10.0)
            tracks_of[channel] = draw(tracks(low, high))
        parent = draw(st.none() | st.sampled_from(earlier)) if earlier else None
        orientation = draw(orientations(position is not None, earlier))
        objects.append(
            SceneObject(name, parent, position, orientation, tracks_of, draw(st.floats(0.1, 3.0)))
        )
    camera = None
    if draw(st.booleans()):
        names = [o.name for o in objects]
        camera = Camera(
            "cam",
            orientation=LookAtOrientation(draw(st.sampled_from(names))),
            fov=draw(st.floats(5.0, 120.0)),
        )
    return Scene(fps=24.0, frame_range=(0.0, 100.0), objects=objects, camera=camera)


@settings(
    deadline=None,
    max_examples=150,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(scenes(), st.lists(st.floats(-200.0, 300.0), min_size=1, max_size=12))
def test_every_accepted_scene_bakes_finite_everywhere(scene, extra_frames):
    frames = np.unique(np.concatenate([np.arange(0.0, 101.0), extra_frames]))
    baked = scene.bake(frames)
    for name, data in baked.items():
        for field, values in data.items():
            assert np.all(np.isfinite(values)), f"{name}.{field} is not finite"
        norms = np.linalg.norm(data["orientation"], axis=1)
        np.testing.assert_allclose(norms, 1.0, atol=1e-9, err_msg=name)
    again = scene_from_dict(scene_to_dict(scene)).bake(frames)
    for name, data in baked.items():
        for field, values in data.items():
            np.testing.assert_allclose(
                again[name][field], values, atol=1e-9, err_msg=f"{name}.{field}"
            )
