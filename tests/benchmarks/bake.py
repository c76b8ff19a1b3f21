"""Bake of 100 path-animated objects × 1,000 frames: ``Scene.bake`` against a 1 s target.

Run as ``python -m tests.benchmarks.bake``. Each object moves along its own random 3-D
Catmull-Rom path (12 points), timed by arc length (a sine ease over the frames, so the arc-length
table is inverted at every frame), and turns with rotation-minimising frames. Building the scene
(the arc-length tables) is timed separately; the figure against the target is ``Scene.bake`` at
every frame. The JSON formatting of ``inbetweener bake`` on the same result is reported too.
"""

from __future__ import annotations

import time

import numpy as np

from app.cli import bake_data, format_bake_json
from core.orientation import PathOrientation
from core.scene import Scene, SceneObject
from core.splines import catmull_rom
from core.timing import EaseTiming, PathMotion
from tests.benchmarks._timing import best_time

OBJECTS = 100
FRAMES = 1_000
POINTS = 12
TARGET_S = 1.0
REPEATS = 5


def build_scene(objects: int, frames: int, seed: int = 3) -> Scene:
    """``objects`` objects on random Catmull-Rom paths over frames 1…``frames``."""
    rng = np.random.default_rng(seed)
    last = float(max(frames, 2))
    items = []
    for i in range(objects):
        steps = rng.normal(size=(POINTS, 3))
        points = np.cumsum(steps, axis=0) * 3.0
        motion = PathMotion(catmull_rom(points), EaseTiming("sine", 1.0, last))
        items.append(
            SceneObject(
                f"object_{i:03d}",
                position=motion,
                orientation=PathOrientation("rotation-minimizing"),
            )
        )
    return Scene(fps=24.0, frame_range=(1.0, last), objects=items)


def main(scale: float = 1.0) -> dict:
    """Bake int(100 · scale) objects (≥ 1) × int(1,000 · scale) frames (≥ 2); print and return
    the figures."""
    objects = max(1, int(OBJECTS * scale))
    frames = max(2, int(FRAMES * scale))
    start = time.perf_counter()
    scene = build_scene(objects, frames)
    build_s = time.perf_counter() - start
    grid = scene.default_frames()

    bake_s = best_time(lambda: scene.bake(grid), REPEATS)
    data = bake_data(scene, grid)
    json_s = best_time(lambda: format_bake_json(data), max(1, REPEATS // 2))

    baked = scene.bake(grid)
    first = next(iter(baked.values()))
    norms = np.linalg.norm(first["orientation"], axis=1)
    result = {
        "objects": objects,
        "frames": int(grid.size),
        "build_s": build_s,
        "bake_s": bake_s,
        "us_per_object_frame": 1e6 * bake_s / (objects * grid.size),
        "format_json_s": json_s,
        "ratio": bake_s / TARGET_S,
        "max_quaternion_norm_error": float(np.max(np.abs(norms - 1.0))),
    }
    print(
        f"bake, {objects} objects on Catmull-Rom paths (sine ease by arc length, "
        f"rotation-minimising frames) × {grid.size} frames (best of {REPEATS})"
    )
    print(f"  build scene (arc-length tables) {build_s * 1e3:9.2f} ms")
    print(
        f"  Scene.bake                      {bake_s * 1e3:9.2f} ms  "
        f"{result['us_per_object_frame']:.2f} µs per object-frame"
    )
    print(f"  format as JSON (inbetweener bake) {json_s * 1e3:7.2f} ms")
    print(f"  ratio bake time / {TARGET_S:g} s target: {result['ratio']:.3f} (target ≤ 1)")
    return result


if __name__ == "__main__":
    main()
