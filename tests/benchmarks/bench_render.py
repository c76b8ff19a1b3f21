"""Render speed against the issue's target (issue 12 §5): 240 frames of the showcase at 1280×720
through the scene camera to PNG files at 30 frames/s or more.

The frames go through the command line's own path (``app.render.RenderJob`` into a
``FramesOutput``): drawing on the main thread, PNG encoding on worker threads. Reported
separately: drawing (frames / time spent drawing), encoding (frames / time the workers spent
encoding and writing, summed over them) and overall (frames / wall time, what an animator
waits). The ratio is the target rate over the overall rate (below 1 meets it). Run as
``python -m tests.benchmarks.bench_render`` or ``python tests/benchmarks/bench_render.py``.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")  # no display needed

if __package__ in (None, ""):  # run as a script: the repository on the path
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from app.render import FrameRenderer, FramesOutput, RenderJob, frame_lattice, render_frames
from core.render import RenderSettings
from core.scene_io import load_scene

SHOWCASE = Path(__file__).resolve().parents[2] / "resources" / "examples" / "showcase.json"
FRAMES = 240
SIZE = (1280, 720)
TARGET_FPS = 30.0


def main(scale: float = 1.0) -> dict[str, dict[str, float]]:
    """Render round(240 · scale) frames (at least 2) and print the rates."""
    scene = load_scene(SHOWCASE)
    count = max(2, round(FRAMES * scale))
    first = scene.frame_range[0]
    frames = render_frames(first, first + count - 1, 1.0)
    settings = RenderSettings(width=SIZE[0], height=SIZE[1])
    renderer = FrameRenderer(
        scene, settings, scene.camera.name if scene.camera else None, frame_lattice(first, 1.0)
    )
    renderer.render(frames[0])  # warm up: fonts, caches (not counted)
    with tempfile.TemporaryDirectory() as folder:
        job = RenderJob(renderer, frames, FramesOutput(folder))
        start = time.perf_counter()
        while not job.finished:
            job.step()
        job.close()
        wall = time.perf_counter() - start
        size = sum(p.stat().st_size for p in Path(folder).iterdir())
    overall = count / wall
    draw = count / job.draw_seconds
    encode = count / job.output.encode_seconds
    figures = {
        "render_png": {
            "frames": float(count),
            "overall_fps": overall,
            "draw_fps": draw,
            "encode_fps": encode,
            "bytes_per_frame": size / count,
            "ratio_to_target": TARGET_FPS / overall,
        }
    }
    print(
        f"render of {count} frames at {SIZE[0]}×{SIZE[1]} to PNG: {overall:.1f} frames/s overall "
        f"(target ≥ {TARGET_FPS:g}, ratio {TARGET_FPS / overall:.2f}); drawing {draw:.1f} "
        f"frames/s, encoding {encode:.1f} frames/s per worker, {size / count / 1000:.0f} kB a frame"
    )
    return figures


if __name__ == "__main__":
    main()
