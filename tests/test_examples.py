"""The example scenes of resources/examples: each loads, bakes and shows the facts it was built for.

The scenes are built here with the Python API (one builder per file, ``BUILDERS``) and saved with
``core.scene_io.save_scene``; ``python -m tests.test_examples`` writes them again after a change.
A test keeps each file equal to its builder, and the fact tests read the files themselves, as a
user of the command line would.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest

from app.cli import bake_data, format_bake_csv, main
from core.orientation import (
    LOCAL_FORWARD,
    LOCAL_RIGHT,
    LOCAL_UP,
    ORIENTATION_MODES,
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    PathOrientation,
)
from core.paths import PATH_KINDS, make_path
from core.quaternion import Quaternion, rotate_vectors
from core.scene import MORPH_CHANNEL, Camera, Scene, SceneObject
from core.scene_io import TIMING_KINDS, load_scene, save_scene, scene_to_dict
from core.shape import Shape, ShapeKeys
from core.timing import EaseTiming, PairTiming, PathMotion, TrackTiming
from core.track import EXTRAPOLATIONS, TANGENT_MODES, Track

EXAMPLES = Path(__file__).resolve().parent.parent / "resources" / "examples"


# -- the builders -----------------------------------------------------------------------------


def _turn(axis: tuple[float, float, float], degrees: float) -> list[float]:
    """(w, x, y, z) turning +degrees about axis (seed convention); rounding dust such as
    cos 90° = 6e-17 and "-0.0" entries are cleaned so the file reads well."""
    q = Quaternion.from_axis_angle(axis, math.radians(degrees)).as_array()
    return (np.where(np.abs(q) < 1e-15, 0.0, q) + 0.0).tolist()


def _still(value: float) -> Track:
    """A one-key track: a constant channel (a fixed offset from the parent, say)."""
    return Track.from_keys([1.0], [value])


def accelerate_then_stop() -> Scene:
    """The lecture's problem: from (−5, 0, 0) to (5, 0, 0), at rest at 22, fastest at 34,
    stopped at 67 (a constant-acceleration ease from speed constraints)."""
    path = make_path("linear", [[-5.0, 0.0, 0.0], [5.0, 0.0, 0.0]])
    timing = EaseTiming.from_speed_constraints(22, 34, 67)
    puck = SceneObject("puck", position=PathMotion(path, timing))
    return Scene(fps=24, frame_range=(1, 90), objects=[puck])


FLIGHT_POINTS = [
    [-20.0, 4.0, 10.0],
    [-10.0, 8.0, -2.0],
    [0.0, 12.0, -10.0],
    [12.0, 9.0, -4.0],
    [16.0, 6.0, 8.0],
    [6.0, 10.0, 16.0],
    [-6.0, 14.0, 10.0],
    [-14.0, 9.0, 0.0],
]
FLIGHT_BANK = ([1.0, 40.0, 80.0, 120.0, 160.0, 192.0], [0.0, 25.0, 35.0, -20.0, 15.0, 0.0])


def flight_path() -> Scene:
    """A plane on a curvy 3-D path (centripetal Catmull-Rom), eased in and out with a cruise,
    turned by rotation-minimising frames with a banking track (degrees)."""
    path = make_path("catmull-rom", FLIGHT_POINTS, alpha=0.5)
    timing = EaseTiming("sine_cruise", 1, 192, k1=0.2, k2=0.8)
    plane = SceneObject(
        "plane",
        position=PathMotion(path, timing),
        orientation=PathOrientation("rotation-minimizing", up=(0.0, 1.0, 0.0)),
        tracks={"bank": Track.from_keys(*FLIGHT_BANK)},
    )
    return Scene(fps=24, frame_range=(1, 192), objects=[plane])


CAR_POINTS = [
    [-12.0, 0.0, 6.0],
    [-6.0, 0.0, -2.0],
    [2.0, 0.0, -4.0],
    [8.0, 0.0, 2.0],
    [12.0, 0.0, 10.0],
]


def camera_follow() -> Scene:
    """A car on a ground path (natural spline, sine ease) and a dollying camera looking at it."""
    path = make_path("natural", CAR_POINTS)
    car = SceneObject(
        "car",
        position=PathMotion(path, EaseTiming("sine", 1, 120)),
        orientation=PathOrientation("frenet", up=(0.0, 1.0, 0.0)),
    )
    camera = Camera(
        "camera",
        orientation=LookAtOrientation("car", up=(0.0, 1.0, 0.0)),
        tracks={"x": Track.from_keys([1, 120], [-14.0, 10.0]), "y": _still(5.0), "z": _still(16.0)},
        fov=35.0,
    )
    return Scene(fps=24, frame_range=(1, 120), objects=[car], camera=camera)


BALL_APEXES = ([1.0, 23.0, 41.0, 55.0, 65.0], [4.0, 2.8, 1.8, 1.0, 0.45])
BALL_CONTACTS = [13.0, 33.0, 49.0, 61.0, 69.0]
BALL_SQUASH = [0.7, 0.78, 0.85, 0.9, 0.95]


def bouncing_ball() -> Scene:
    """A ball from x/y tracks: y eases quad-in down from each apex and quad-out up from each
    contact, x moves linearly, and a "scale" track squashes it at each contact."""
    apex_frames, heights = BALL_APEXES
    frames = sorted([*apex_frames, *BALL_CONTACTS])
    values = [heights[apex_frames.index(f)] if f in apex_frames else 0.0 for f in frames]
    easing = ["quad-in" if f in apex_frames else "quad-out" for f in frames]
    squash_frames, squash = [], []
    for contact, amount in zip(BALL_CONTACTS, BALL_SQUASH, strict=True):
        squash_frames += [contact - 2.0, contact, contact + 2.0]
        squash += [1.0, amount, 1.0]
    ball = SceneObject(
        "ball",
        tracks={
            "x": Track.from_keys([1, 69], [-6.0, 6.0], interpolation="linear"),
            "y": Track.from_keys(frames, values, interpolation=easing),
            "scale": Track.from_keys(squash_frames, squash),
        },
        scale=0.5,
    )
    return Scene(fps=24, frame_range=(1, 72), objects=[ball])


SHOULDER = (0.0, 1.5, 0.0)
UPPER_ARM = 2.0
FOREARM = 1.5
ARM_KEYS = {
    "upper_arm": ([1.0, 24.0, 48.0], [(1, 0, 0), (1, 0, 0), (0, 1, 0)], [0.0, 50.0, -30.0]),
    "forearm": ([1.0, 16.0, 32.0, 48.0], [(1, 0, 0)] * 4, [0.0, 70.0, 40.0, 0.0]),
    "hand": ([1.0, 24.0, 48.0], [(0, 0, 1)] * 3, [0.0, 90.0, 0.0]),
}


def robot_arm() -> Scene:
    """Upper arm → forearm → hand, each keyed in its parent's space; the arm points along the
    local forward axis (−z), the elbow and wrist sit at the end of the link before."""
    frames, axes, angles = ARM_KEYS["upper_arm"]
    upper = SceneObject(
        "upper_arm",
        orientation=KeyedOrientation(
            frames, [_turn(a, d) for a, d in zip(axes, angles, strict=True)], method="squad"
        ),
        tracks={"x": _still(SHOULDER[0]), "y": _still(SHOULDER[1]), "z": _still(SHOULDER[2])},
    )
    frames, axes, angles = ARM_KEYS["forearm"]
    forearm = SceneObject(
        "forearm",
        parent="upper_arm",
        orientation=KeyedOrientation(
            frames, [_turn(a, d) for a, d in zip(axes, angles, strict=True)], method="squad"
        ),
        tracks={"z": _still(-UPPER_ARM)},
    )
    frames, axes, angles = ARM_KEYS["hand"]
    hand = SceneObject(
        "hand",
        parent="forearm",
        orientation=KeyedOrientation(
            frames, [_turn(a, d) for a, d in zip(axes, angles, strict=True)]
        ),
        tracks={
            "z": _still(-FOREARM),
            "grip": Track.from_keys([1, 20, 28, 48], [0.0, 1.0, 1.0, 0.0]),
        },
    )
    return Scene(fps=24, frame_range=(1, 48), objects=[upper, forearm, hand])


GLIDER_POINTS = [
    [-30.0, 6.0, 20.0],
    [-18.0, 10.0, 4.0],
    [-4.0, 14.0, -8.0],
    [12.0, 12.0, -12.0],
    [24.0, 9.0, 0.0],
    [20.0, 8.0, 16.0],
    [6.0, 12.0, 22.0],
    [-8.0, 15.0, 14.0],
    [-16.0, 11.0, 2.0],
]
PROPELLER_OFFSET = -1.2
DRONE_POINTS = [[-20.0, 3.0, -20.0], [-8.0, 6.0, -24.0], [4.0, 5.0, -18.0], [10.0, 4.0, -8.0]]
DRONE_FRAMES = [1.0, None, 150.0, 240.0]
CART_POINTS = [[-10.0, 0.0, -10.0], [10.0, 0.0, -10.0], [10.0, 0.0, 10.0], [-10.0, 0.0, 10.0]]
CART_FRAMES = [1.0, 70.0, 160.0, 240.0]
CART_HEADINGS = ([1, 64, 76, 154, 166, 240], [-90.0, -90.0, 180.0, 180.0, 90.0, 90.0])
SHUTTLE_POINTS = [[-24, 2, 24], [-16, 2, 30], [-6, 4, 30], [0, 6, 24], [6, 8, 18], [14, 10, 16]]
SHUTTLE_POINTS.append([22, 12, 20])
SHUTTLE_CONSTRAINTS = (20.0, (90.0, 150.0), 220.0)
BIRD_POINTS = [[-25.0, 18.0, -5.0], [-10.0, 20.0, 5.0], [5.0, 17.0, -5.0], [20.0, 19.0, 5.0]]
BIRD_BOB = 0.8
BALLOON_DISTANCE = ([1.0, 100.0, 240.0], [0.0, 0.25, 1.0])


def showcase() -> Scene:
    """Every kind of thing a scene holds (the editor's default scene): a glider flying a 3-D path
    with its spinning propeller, a balloon, a drone, a cart, a shuttle, a comet, a bouncing beacon
    and a camera following the glider. Every path kind but raw coefficients, every timing kind,
    every orientation mode, hierarchy, extra channels, easing presets and extrapolations."""
    glider = SceneObject(
        "glider",
        position=PathMotion(
            make_path("catmull-rom", GLIDER_POINTS, alpha=0.5),
            EaseTiming("sine_cruise", 1, 240, k1=0.15, k2=0.85),
        ),
        orientation=PathOrientation("rotation-minimizing", up=(0.0, 1.0, 0.0)),
        tracks={
            "bank": Track.from_keys(
                [1, 60, 110, 160, 200, 240], [0.0, -30.0, -10.0, 35.0, 20.0, 0.0]
            ),
            "wing_flap": Track.from_keys(
                [1, 7, 13], [0.0, 1.0, 0.0], interpolation="sine-in-out", extrapolation="cycle"
            ),
        },
    )
    propeller = SceneObject(
        "propeller",
        parent="glider",
        tracks={
            "z": _still(PROPELLER_OFFSET),
            "bank": Track.from_keys(
                [1, 5], [0.0, 360.0], interpolation="linear", extrapolation="cycle-offset"
            ),
        },
        scale=0.4,
    )
    balloon_track = Track.from_keys(
        *BALLOON_DISTANCE,
        tangent=["flat", "aligned", "flat"],
        left=[[1.0, 0.0], [70.0, 0.16], [200.0, 1.0]],
        right=[[30.0, 0.0], [150.0, 0.38], [240.0, 1.0]],
    )
    balloon = SceneObject(
        "balloon",
        position=PathMotion(
            make_path(
                "bezier",
                [[10, 0, -20], [14, 8, -24], [6, 16, -16], [12, 24, -22], [8, 30, -18]],
            ),
            TrackTiming(balloon_track),
        ),
        orientation=PathOrientation("frenet", up=(0.0, 1.0, 0.0)),
        tracks={"scale": Track.from_keys([1, 40], [0.6, 1.0], interpolation="quad-out")},
        scale=2.0,
    )
    drone_path = make_path(
        "hermite",
        DRONE_POINTS,
        tangents=[[12.0, 4.0, 0.0], [12.0, 0.0, 4.0], [8.0, -2.0, 8.0], [0.0, -2.0, 10.0]],
    )
    drone = SceneObject(
        "drone",
        position=PathMotion(drone_path, PairTiming(drone_path, DRONE_FRAMES, smooth=True)),
        orientation=LookAtOrientation((0.0, 0.0, 0.0), up=(0.0, 1.0, 0.0)),
    )
    cart_path = make_path("linear", CART_POINTS)
    frames, headings = CART_HEADINGS
    cart = SceneObject(
        "cart",
        position=PathMotion(cart_path, PairTiming(cart_path, CART_FRAMES)),
        orientation=KeyedOrientation(frames, [_turn((0, 1, 0), h) for h in headings]),
    )
    rest, fastest, stop = SHUTTLE_CONSTRAINTS
    shuttle = SceneObject(
        "shuttle",
        position=PathMotion(
            make_path(
                "bezier-chain",
                SHUTTLE_POINTS,
            ),
            EaseTiming.from_speed_constraints(rest, fastest, stop),
        ),
        orientation=PathOrientation("frenet"),
    )
    comet = SceneObject(
        "comet",
        position=PathMotion(
            make_path(
                "natural",
                [[30, 30, -30], [15, 25, -15], [0, 28, 0], [-15, 24, 15], [-30, 30, 30]],
            ),
            EaseTiming("linear", 1, 240),
        ),
        orientation=PathOrientation(
            "rotation-minimizing",
            bank=Track.from_keys(
                [1, 240], [0.0, 720.0], interpolation="linear", extrapolation="linear"
            ),
        ),
        tracks={
            "glow": Track.from_keys(
                [1, 60, 120, 180, 240],
                [0.0, 0.3, 0.7, 0.4, 1.0],
                tangent="natural",
                extrapolation="oscillate",
            ),
        },
    )
    beacon = SceneObject(
        "beacon",
        orientation=FixedOrientation(_turn((1.0, 0.0, 1.0), 20.0)),
        tracks={
            "x": _still(0.0),
            "y": Track.from_keys(
                [1, 25], [3.0, 0.0], interpolation="bounce-out", extrapolation="cycle"
            ),
            "z": _still(0.0),
            "scale": Track.from_keys(
                [1, 30], [0.5, 1.0], interpolation="elastic-out", amplitude=0.3, period=6.0
            ),
            "light": Track.from_keys(
                [1, 7, 13], [0.0, 1.0, 0.0], interpolation="constant", extrapolation="cycle"
            ),
            "hue": Track.from_keys(
                [1, 80, 160, 240],
                [0.0, 0.5, 0.2, 1.0],
                interpolation=["back-in-out", "linear", "bezier", "bezier"],
                tangent=["auto", "linear", "free", "auto-clamped"],
                right=[[1.0, 0.0], [80.0, 0.5], [200.0, 0.9], [240.0, 1.0]],
                left=[[1.0, 0.0], [80.0, 0.5], [120.0, 0.1], [240.0, 1.0]],
                back=2.5,
            ),
        },
        scale=1.5,
    )
    camera = Camera(
        "camera",
        position=PathMotion(
            make_path("natural", [[-40, 12, 40], [-20, 14, 46], [0, 16, 44], [20, 14, 38]]),
            EaseTiming("constant_acceleration", 1, 240, t1=0.25, t2=0.75),
        ),
        orientation=LookAtOrientation("glider", up=(0.0, 1.0, 0.0)),
        fov=40.0,
    )
    bird = SceneObject(
        "bird",
        position=PathMotion(make_path("catmull-rom", BIRD_POINTS), EaseTiming("sine", 1, 240)),
        orientation=LookAtOrientation("balloon"),
        tracks={
            "y": Track.from_keys([1, 13], [0.0, BIRD_BOB], extrapolation="oscillate"),
        },
    )
    objects = [glider, propeller, balloon, drone, cart, shuttle, comet, bird, beacon]
    return Scene(fps=24, frame_range=(1, 240), objects=objects, camera=camera)


LETTER_L = [[0.0, 0.0], [3.0, 0.0], [3.0, 1.0], [1.0, 1.0], [1.0, 5.0], [0.0, 5.0]]
LETTER_T = [[1.0, 0.0], [2.0, 0.0], [2.0, 4.0], [3.5, 4.0]]
LETTER_T += [[3.5, 5.0], [-0.5, 5.0], [-0.5, 4.0], [1.0, 4.0]]
LETTER_HINTS = [[0, 0], [1, 1], [3, 2], [4, 4], [5, 5]]
"""Shape hints L → T: the stem's foot, the inner corner to the T's right armpit, the top."""
LETTER_MORPH = (12.0, 60.0)
LETTER_POINTS = 160


def shape_morph() -> Scene:
    """A letter L morphing into a T (intrinsic, with five shape hints), eased by a "morph"
    track from frame 12 to frame 60; drawn as its outline alone (model shape)."""
    start, end = LETTER_MORPH
    keys = ShapeKeys(
        [start, end],
        [Shape(LETTER_L, closed=True), Shape(LETTER_T, closed=True)],
        [LETTER_HINTS],
        "intrinsic",
        count=LETTER_POINTS,
    )
    morph = Track.from_keys([start, end], [0.0, 1.0], interpolation="sine-in-out")
    letter = SceneObject("letter", tracks={MORPH_CHANNEL: morph}, shape=keys, model="shape")
    return Scene(fps=24, frame_range=(1, 72), objects=[letter])


BUILDERS: dict[str, Callable[[], Scene]] = {
    "accelerate_then_stop.json": accelerate_then_stop,
    "flight_path.json": flight_path,
    "camera_follow.json": camera_follow,
    "bouncing_ball.json": bouncing_ball,
    "robot_arm.json": robot_arm,
    "showcase.json": showcase,
    "shape_morph.json": shape_morph,
}


def write_examples(folder: Path = EXAMPLES) -> list[Path]:
    """Build every example and save it into folder (atomically); returns the paths written."""
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, build in BUILDERS.items():
        save_scene(build(), folder / name)
        written.append(folder / name)
    return written


# -- helpers ----------------------------------------------------------------------------------


def _load(name: str) -> Scene:
    return load_scene(EXAMPLES / name)


def _cli_bake(name: str, capsys, *options: str) -> dict:
    code = main(["bake", str(EXAMPLES / name), *options])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    return json.loads(captured.out)


def _axes(q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World (right, up, forward) of orientations (N, 4)."""
    right, up, forward = (rotate_vectors(q, a) for a in (LOCAL_RIGHT, LOCAL_UP, LOCAL_FORWARD))
    return right, up, forward


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angles (radians) between rows of a and b, accurate near 0."""
    a, b = _unit(a), _unit(b)
    return 2.0 * np.arctan2(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))


# -- every example ----------------------------------------------------------------------------


def test_the_folder_holds_every_example():
    assert sorted(p.name for p in EXAMPLES.glob("*.json")) == sorted(BUILDERS)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.json")), ids=lambda p: p.stem)
def test_example_loads_and_bakes(path):
    scene = load_scene(path)
    frames = scene.default_frames()
    data = bake_data(scene, frames)
    assert data["objects"], f"{path.name} has no objects"
    for name, baked in data["objects"].items():
        assert baked["position"].shape == (frames.size, 3), name
        for values in baked.values():
            assert np.all(np.isfinite(values)), name
        np.testing.assert_allclose(np.linalg.norm(baked["orientation"], axis=1), 1.0, atol=1e-12)
    for values in data["tracks"].values():
        assert np.all(np.isfinite(values))
    assert format_bake_csv(data).count("\n") == frames.size + 1


@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_example_file_is_what_its_builder_makes(name):
    assert scene_to_dict(_load(name)) == scene_to_dict(BUILDERS[name]())


@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_example_validates_on_the_command_line(name, capsys):
    assert main(["validate", str(EXAMPLES / name)]) == 0
    assert capsys.readouterr().out.strip() == f"ok: {EXAMPLES / name}"


# -- accelerate_then_stop ---------------------------------------------------------------------


def test_accelerate_then_stop_solves_the_lecture_problem(capsys):
    baked = _cli_bake("accelerate_then_stop.json", capsys)
    frames = np.array(baked["frames"])
    position = np.array(baked["objects"]["puck"]["position"])
    speed = np.array(baked["objects"]["puck"]["speed"])
    at = {f: i for i, f in enumerate(frames.tolist())}
    np.testing.assert_allclose(position[at[22.0]], [-5.0, 0.0, 0.0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(position[at[67.0]], [5.0, 0.0, 0.0], rtol=0, atol=1e-12)
    assert speed[at[22.0]] == pytest.approx(0.0, abs=1e-12)
    assert speed[at[67.0]] == pytest.approx(0.0, abs=1e-12)
    assert frames[np.argmax(speed)] == 34.0
    # At rest before and after, on the straight line all the time.
    assert np.all(position[frames <= 22] == position[at[22.0]])
    assert np.all(position[frames >= 67] == position[at[67.0]])
    assert np.all(position[:, 1:] == 0.0)
    # Constant acceleration: speed is linear in the frame on each side of 34.
    np.testing.assert_allclose(np.diff(speed[at[22.0] : at[34.0] + 1], 2), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.diff(speed[at[34.0] : at[67.0] + 1], 2), 0.0, atol=1e-12)


def test_accelerate_then_stop_peaks_at_34_between_the_frames_too(capsys):
    baked = _cli_bake("accelerate_then_stop.json", capsys, "--frames", "22:67", "--step", "0.25")
    frames = np.array(baked["frames"])
    speed = np.array(baked["objects"]["puck"]["speed"])
    assert frames[np.argmax(speed)] == 34.0
    # Distance 10 covered in 45 frames with a triangle of speed: the peak is 2 · 10 / 45.
    assert speed.max() == pytest.approx(20.0 / 45.0, rel=1e-12)


# -- flight_path ------------------------------------------------------------------------------


def _flight(without_bank: bool = False) -> tuple[Scene, np.ndarray]:
    scene = _load("flight_path.json")
    if without_bank:
        del scene.objects["plane"].tracks["bank"]
    return scene, np.arange(1.0, 192.0 + 0.25, 0.25)


def test_flight_path_starts_and_ends_at_rest_on_its_end_points():
    scene, frames = _flight()
    baked = scene.bake(frames)["plane"]
    np.testing.assert_allclose(baked["position"][0], FLIGHT_POINTS[0], atol=1e-9)
    np.testing.assert_allclose(baked["position"][-1], FLIGHT_POINTS[-1], atol=1e-9)
    assert baked["speed"][0] == pytest.approx(0.0, abs=1e-12)
    assert baked["speed"][-1] == pytest.approx(0.0, abs=1e-12)


def test_flight_path_cruises_at_constant_speed_in_the_middle():
    scene, frames = _flight()
    speed = scene.bake(frames)["plane"]["speed"]
    cruise = (frames >= 1 + 0.2 * 191) & (frames <= 1 + 0.8 * 191)
    np.testing.assert_allclose(speed[cruise], speed[cruise].mean(), rtol=1e-9)
    assert np.all(speed[~cruise] < speed[cruise].mean() * (1 + 1e-9))


def test_flight_path_points_the_plane_along_its_velocity():
    scene, frames = _flight()
    baked = scene.bake(frames)["plane"]
    velocity = scene.objects["plane"].position.velocity(frames)
    moving = baked["speed"] > 1e-6
    _, _, forward = _axes(baked["orientation"])
    assert np.max(_angle(forward[moving], velocity[moving])) < 1e-9


def test_flight_path_banks_by_its_track_about_the_forward_axis():
    scene, frames = _flight()
    flat, _ = _flight(without_bank=True)
    banked = scene.bake(frames)["plane"]["orientation"]
    level = flat.bake(frames)["plane"]["orientation"]
    right, up, forward = _axes(level)
    _, banked_up, banked_forward = _axes(banked)
    np.testing.assert_allclose(banked_forward, forward, atol=1e-12)
    across = np.einsum("ij,ij->i", banked_up, right)
    measured = np.degrees(np.arctan2(across, np.einsum("ij,ij->i", banked_up, up)))
    expected = scene.objects["plane"].tracks["bank"].evaluate(frames)
    np.testing.assert_allclose(measured, expected, atol=1e-9)
    assert np.max(np.abs(measured)) > 30.0


def test_flight_path_frames_do_not_twist_about_the_tangent():
    flat, _ = _flight(without_bank=True)
    frames = np.arange(1.0, 192.0, 0.05)
    right, up, forward = _axes(flat.bake(frames)["plane"]["orientation"])
    # Rotation-minimising: up changes only by tilting along the tangent, never towards right.
    twist = np.einsum("ij,ij->i", up[1:] - up[:-1], 0.5 * (right[1:] + right[:-1]))
    turn = np.linalg.norm(forward[1:] - forward[:-1], axis=1)
    assert np.sum(np.abs(twist)) < 1e-3 * np.sum(turn)
    assert np.sum(turn) > 1.0  # the path does turn


# -- camera_follow ----------------------------------------------------------------------------


def test_camera_follow_keeps_the_car_in_the_centre_of_view_and_stays_upright():
    scene = _load("camera_follow.json")
    frames = np.arange(1.0, 120.25, 0.25)
    baked = scene.bake(frames)
    right, up, forward = _axes(baked["camera"]["orientation"])
    to_car = baked["car"]["position"] - baked["camera"]["position"]
    assert np.max(_angle(forward, to_car)) < 1e-9
    np.testing.assert_allclose(right[:, 1], 0.0, atol=1e-12)  # no roll: right stays level
    assert np.all(up[:, 1] > 0.5)
    assert baked["camera"]["position"][0, 0] == pytest.approx(-14.0)
    assert baked["camera"]["position"][-1, 0] == pytest.approx(10.0)
    assert scene.camera.fov == 35.0


def test_camera_follow_car_drives_on_the_ground_facing_its_way():
    scene = _load("camera_follow.json")
    frames = np.arange(1.0, 120.25, 0.25)
    car = scene.bake(frames)["car"]
    np.testing.assert_allclose(car["position"][:, 1], 0.0, atol=1e-12)
    _, up, forward = _axes(car["orientation"])
    np.testing.assert_allclose(up, np.broadcast_to([0.0, 1.0, 0.0], up.shape), atol=1e-12)
    velocity = scene.objects["car"].position.velocity(frames)
    moving = car["speed"] > 1e-6
    assert np.max(_angle(forward[moving], velocity[moving])) < 1e-9
    np.testing.assert_allclose(car["position"][[0, -1]], [CAR_POINTS[0], CAR_POINTS[-1]], atol=1e-9)


# -- bouncing_ball ----------------------------------------------------------------------------


def test_bouncing_ball_touches_the_ground_and_reaches_each_apex(capsys):
    baked = _cli_bake("bouncing_ball.json", capsys)
    frames = baked["frames"]
    y = np.array(baked["objects"]["ball"]["position"])[:, 1]
    assert np.array_equal(y, np.array(baked["tracks"]["ball.y"]))
    for contact in BALL_CONTACTS:
        assert y[frames.index(contact)] == 0.0
    for apex, height in zip(*BALL_APEXES, strict=True):
        assert y[frames.index(apex)] == height


def test_bouncing_ball_eases_out_up_and_in_down():
    track = _load("bouncing_ball.json").objects["ball"].tracks["y"]
    fine = np.arange(1.0, 72.0, 0.01)
    assert np.all(track.evaluate(fine) >= 0.0)  # quad easing never dips below the ground
    apexes, heights = BALL_APEXES
    for apex in apexes:
        assert track.evaluate(apex, 1) == pytest.approx(0.0, abs=1e-12)  # hangs at the top
        if apex > 1.0:
            assert track.evaluate(apex - 1e-6, 1) == pytest.approx(0.0, abs=1e-5)
    for start, contact, height in zip(apexes, BALL_CONTACTS, heights, strict=True):
        half = 0.5 * (start + contact)
        assert track.evaluate(half) == pytest.approx(0.75 * height, rel=1e-12)  # quad-in
        if contact < BALL_CONTACTS[-1]:
            assert track.evaluate(contact, 1) > 0.0  # leaves the ground fast (quad-out)
    for contact, apex, height in zip(BALL_CONTACTS, apexes[1:], heights[1:], strict=False):
        half = 0.5 * (contact + apex)
        assert track.evaluate(half) == pytest.approx(0.75 * height, rel=1e-12)  # quad-out


def test_bouncing_ball_squashes_at_each_contact_and_moves_on_steadily():
    scene = _load("bouncing_ball.json")
    baked = scene.bake(np.array(BALL_CONTACTS))["ball"]
    np.testing.assert_allclose(baked["scale"], 0.5 * np.array(BALL_SQUASH), rtol=1e-12)
    x = scene.objects["ball"].tracks["x"]
    np.testing.assert_allclose(x.evaluate(np.linspace(1, 69, 50), 1), 12.0 / 68.0, rtol=1e-12)
    full = scene.bake(np.arange(1.0, 70.0))["ball"]
    assert np.all(full["scale"] <= 0.5 * (1 + 1e-12))


# -- robot_arm --------------------------------------------------------------------------------


def _keyed(name: str, frame: float) -> Quaternion:
    frames, axes, angles = ARM_KEYS[name]
    i = frames.index(frame)
    return Quaternion(*_turn(axes[i], angles[i]))


def test_robot_arm_links_stay_rigid():
    scene = _load("robot_arm.json")
    frames = np.arange(1.0, 48.25, 0.25)
    baked = scene.bake(frames)
    shoulder = baked["upper_arm"]["position"]
    elbow = baked["forearm"]["position"]
    wrist = baked["hand"]["position"]
    np.testing.assert_allclose(shoulder, np.broadcast_to(SHOULDER, shoulder.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(elbow - shoulder, axis=1), UPPER_ARM, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(wrist - elbow, axis=1), FOREARM, rtol=1e-12)
    assert np.ptp(wrist, axis=0).max() > 1.0  # the hand does move


@pytest.mark.parametrize("frame", [1.0, 24.0, 48.0])
def test_robot_arm_composes_parent_then_child_in_the_seed_order(frame):
    scene = _load("robot_arm.json")
    world = scene.evaluate(frame)
    upper = _keyed("upper_arm", frame)
    fore = _keyed("forearm", frame) if frame in ARM_KEYS["forearm"][0] else None
    if fore is None:
        fore = Quaternion(*scene.objects["forearm"].orientation.orientations(frame))
    hand = _keyed("hand", frame)
    fore_world = fore * upper  # rotate by the child's own turn first, then by the parent's
    hand_world = hand * fore_world
    elbow = np.array(SHOULDER) + upper.rotate([0.0, 0.0, -UPPER_ARM])
    wrist = elbow + fore_world.rotate([0.0, 0.0, -FOREARM])
    np.testing.assert_allclose(world["forearm"][0], elbow, atol=1e-12)
    np.testing.assert_allclose(world["hand"][0], wrist, atol=1e-12)
    for name, expected in (("upper_arm", upper), ("forearm", fore_world), ("hand", hand_world)):
        got = world[name][1]
        for axis in (LOCAL_RIGHT, LOCAL_UP, LOCAL_FORWARD):
            np.testing.assert_allclose(got.rotate(axis), expected.rotate(axis), atol=1e-12)
    if frame == 1.0:
        np.testing.assert_allclose(world["hand"][0], [0.0, 1.5, -3.5], atol=1e-12)


def test_robot_arm_hand_grips_in_the_middle():
    grip = _load("robot_arm.json").objects["hand"].tracks["grip"]
    assert grip.evaluate(1.0) == 0.0 and grip.evaluate(24.0) == 1.0 and grip.evaluate(48.0) == 0.0


# -- showcase ---------------------------------------------------------------------------------


def _tracks_in(value):
    """Every track (a mapping with frames, values and extrapolation) anywhere in a file."""
    if isinstance(value, dict):
        if {"frames", "values", "extrapolation"} <= set(value):
            yield value
        for item in value.values():
            yield from _tracks_in(item)
    elif isinstance(value, list):
        for item in value:
            yield from _tracks_in(item)


def _names(column) -> set[str]:
    return {column} if isinstance(column, str) else set(column)


def test_showcase_uses_every_kind_of_path_timing_orientation_and_key():
    data = scene_to_dict(_load("showcase.json"))
    nodes = [*data["objects"], data["camera"]]
    paths = {node["path"]["kind"] for node in nodes if "path" in node}
    timings = {node["timing"]["kind"] for node in nodes if "timing" in node}
    modes = {node["orientation"]["mode"] for node in nodes if "orientation" in node}
    assert paths == set(PATH_KINDS) - {"cubic"}  # raw coefficients are for scripts
    assert timings == set(TIMING_KINDS)
    assert {
        node["timing"].get("smooth", False)
        for node in nodes
        if node.get("timing", {}).get("kind") == "pairs"
    } == {
        True,
        False,
    }
    assert modes == set(ORIENTATION_MODES)
    assert any(node.get("parent") for node in nodes)
    tracks = list(_tracks_in(data))
    assert set().union(*(_names(t["extrapolation"]) for t in tracks)) == set(EXTRAPOLATIONS)
    assert set().union(*(_names(t.get("tangent", "auto-clamped")) for t in tracks)) == set(
        TANGENT_MODES
    )
    interpolations = set().union(*(_names(t.get("interpolation", "bezier")) for t in tracks))
    assert {"constant", "linear", "bezier"} < interpolations
    assert len(interpolations) >= 8


def test_showcase_propeller_rides_on_the_glider_nose_and_spins():
    scene = _load("showcase.json")
    frames = np.arange(1.0, 241.0)
    baked = scene.bake(frames)
    glider, propeller = baked["glider"], baked["propeller"]
    nose = glider["position"] + rotate_vectors(glider["orientation"], [0.0, 0.0, PROPELLER_OFFSET])
    np.testing.assert_allclose(propeller["position"], nose, atol=1e-9)
    g_right, g_up, g_forward = _axes(glider["orientation"])
    _, p_up, p_forward = _axes(propeller["orientation"])
    np.testing.assert_allclose(p_forward, g_forward, atol=1e-9)
    spin = np.radians(90.0 * (frames - 1.0))  # 360° every 4 frames, repeated with offset
    np.testing.assert_allclose(np.einsum("ij,ij->i", p_up, g_right), np.sin(spin), atol=1e-9)
    np.testing.assert_allclose(np.einsum("ij,ij->i", p_up, g_up), np.cos(spin), atol=1e-9)


def test_showcase_cart_faces_along_each_leg_and_turns_at_the_corners():
    scene = _load("showcase.json")
    legs = np.diff(np.array(CART_POINTS), axis=0)
    middles = [0.5 * (a + b) for a, b in pairwise(CART_FRAMES)]
    _, up, forward = _axes(scene.bake(np.array(middles))["cart"]["orientation"])
    np.testing.assert_allclose(forward, _unit(legs), atol=1e-12)
    np.testing.assert_allclose(up, np.broadcast_to([0.0, 1.0, 0.0], up.shape), atol=1e-12)


def test_showcase_camera_keeps_the_glider_in_view():
    scene = _load("showcase.json")
    baked = scene.bake(np.arange(1.0, 241.0))
    _, _, forward = _axes(baked["camera"]["orientation"])
    to_glider = baked["glider"]["position"] - baked["camera"]["position"]
    assert np.max(_angle(forward, to_glider)) < 1e-9


def test_showcase_timings_do_what_they_say():
    scene = _load("showcase.json")
    objects = scene.objects
    rest, (b1, b2), stop = SHUTTLE_CONSTRAINTS
    shuttle = objects["shuttle"].position
    assert shuttle.speed(rest) == 0.0 and shuttle.speed(stop) == 0.0
    top = shuttle.speed(np.linspace(b1, b2, 20))
    np.testing.assert_allclose(top, top[0], rtol=1e-12)
    cart = objects["cart"].position
    legs = np.linalg.norm(np.diff(CART_POINTS, axis=0), axis=1)
    for (start, end), leg in zip(pairwise(CART_FRAMES), legs, strict=True):
        assert cart.speed(0.5 * (start + end)) == pytest.approx(leg / (end - start), rel=1e-9)
    drone = objects["drone"].position
    np.testing.assert_allclose(drone.position(150.0), DRONE_POINTS[2], atol=1e-9)
    balloon = objects["balloon"].position
    frame, fraction = BALLOON_DISTANCE[0][1], BALLOON_DISTANCE[1][1]
    assert balloon.distance(frame) == pytest.approx(fraction * balloon.length, rel=1e-12)
    assert np.all(np.diff(balloon.distance(np.arange(1.0, 241.0))) >= 0.0)  # never backwards


def test_showcase_bird_bobs_along_its_path_watching_the_balloon():
    scene = _load("showcase.json")
    frames = np.arange(1.0, 241.0)
    baked = scene.bake(frames)
    bird = scene.objects["bird"]
    bob = bird.position.position(frames) + np.outer(bird.tracks["y"].evaluate(frames), [0, 1, 0])
    np.testing.assert_allclose(baked["bird"]["position"], bob, atol=1e-12)
    assert bird.tracks["y"].evaluate([1.0, 13.0, 25.0, 37.0]).tolist() == [
        0.0,
        BIRD_BOB,
        0.0,
        BIRD_BOB,
    ]
    _, _, forward = _axes(baked["bird"]["orientation"])
    to_balloon = baked["balloon"]["position"] - baked["bird"]["position"]
    assert np.max(_angle(forward, to_balloon)) < 1e-9


def test_showcase_beacon_bounces_in_a_cycle_and_blinks():
    beacon = _load("showcase.json").objects["beacon"]
    y, light = beacon.tracks["y"], beacon.tracks["light"]
    assert y.evaluate(1.0) == 3.0
    np.testing.assert_allclose(y.evaluate(np.arange(2.0, 24.0)), y.evaluate(np.arange(26.0, 48.0)))
    assert light.evaluate([2.0, 8.0, 14.0, 20.0]).tolist() == [0.0, 1.0, 0.0, 1.0]


if __name__ == "__main__":
    for written in write_examples():
        print(f"wrote {written}")


# -- shape_morph ------------------------------------------------------------------------------


def _area(points: np.ndarray) -> np.ndarray:
    x, y = points[..., 0], points[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)


def test_shape_morph_is_the_l_until_the_morph_starts_and_the_t_after_it_ends(capsys):
    baked = _cli_bake("shape_morph.json", capsys)
    outline = np.array(baked["objects"]["letter"]["shape"])
    frames = np.array(baked["frames"])
    assert outline.shape == (frames.size, LETTER_POINTS, 2)
    before, after = frames <= LETTER_MORPH[0], frames >= LETTER_MORPH[1]
    assert np.all(outline[before] == outline[0]) and np.all(outline[after] == outline[-1])
    # every point of the first and last outlines lies on the letters, and the hints meet
    for points, letter in ((outline[0], LETTER_L), (outline[-1], LETTER_T)):
        ring = np.vstack([letter, letter[:1]])
        gaps = [min(_segment_distance(p, a, b) for a, b in pairwise(ring)) for p in points]
        assert max(gaps) < 1e-9
    for i, j in LETTER_HINTS:
        k = int(np.argmin(np.linalg.norm(outline[0] - LETTER_L[i], axis=1)))
        assert np.allclose(outline[0, k], LETTER_L[i]) and np.allclose(outline[-1, k], LETTER_T[j])


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * (b - a))))


def test_shape_morph_intrinsic_grows_less_out_of_shape_than_linear():
    scene = _load("shape_morph.json")
    keys = scene.node("letter").shape
    u = np.linspace(0.0, 1.0, 41)
    intrinsic = _area(keys.at_parameter(u))
    linear = ShapeKeys(keys.frames, keys.shapes, keys.correspondences, "linear", LETTER_POINTS)
    straight = _area(linear.at_parameter(u))
    ends = (intrinsic[0], intrinsic[-1])
    assert intrinsic.max() - max(ends) < straight.max() - max(ends)
    assert np.all(intrinsic > 0.95 * min(ends))
