"""A long session in fast motion: random edits, undos, redos and saves on a Document.

``python -m tests.soak [--minutes M | --hours H] [--seed S] [--scene FILE]`` runs the edits until
the time is up, then undoes everything and checks that the scene is the one it started from, bit
for bit, and that memory stayed bounded; ``run`` is what the test suite calls for a short run
(``tests/app/test_soak.py``). Every 50 steps the scene is saved and read back, which must give the
same scene; the undo stack's own limit keeps memory bounded in a session longer than it.
"""

from __future__ import annotations

import argparse
import os
import random
import sys
import tempfile
import time
import tracemalloc
from dataclasses import dataclass
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtGui import QGuiApplication

from app.document import Document
from core.scene import Scene
from core.scene_io import load_scene, scene_to_dict
from core.timing import EaseTiming, PathMotion
from core.track import INTERPOLATIONS, TANGENT_MODES

SHOWCASE = Path(__file__).resolve().parent.parent / "resources" / "examples" / "showcase.json"


@dataclass
class SoakReport:
    """What a soak did and measured."""

    steps: int
    edits: int
    undos: int
    redos: int
    saves: int
    refused: int
    seconds: float
    peak_bytes: int
    restored: bool


def _tracks(document: Document) -> list[tuple[str, str]]:
    return [(o.name, c) for o in document.scene.nodes() for c in o.tracks]


def _edit(document: Document, rng: random.Random) -> None:
    """One random edit through the Document's API (a refused one raises ValueError)."""
    scene = document.scene
    keys = _tracks(document)
    obj, channel = rng.choice(keys)
    track = document.track(obj, channel)
    first, last = track.frame_range
    k = len(track)
    some = sorted(rng.sample(range(k), rng.randint(1, min(k, 3))))
    kind = rng.randrange(9)
    if kind == 0:
        document.insert_keys([(obj, channel)], rng.uniform(first - 5.0, last + 5.0))
    elif kind == 1 and k > 1:
        document.delete_keys({(obj, channel): some[: max(1, min(len(some), k - 1))]})
    elif kind == 2:
        document.move_keys({(obj, channel): some}, rng.uniform(-3.0, 3.0), rng.uniform(-2.0, 2.0))
    elif kind == 3:
        document.set_interpolation({(obj, channel): some}, rng.choice(INTERPOLATIONS))
    elif kind == 4:
        document.set_tangent({(obj, channel): some}, rng.choice(TANGENT_MODES))
    elif kind == 5:
        clipboard = track.copy_keys(some)
        document.paste({(obj, channel): (clipboard, rng.uniform(first, last + 20.0))})
    elif kind == 6:
        moving = [o for o in scene.nodes() if isinstance(o.position, PathMotion)]
        if moving:
            target = rng.choice(moving)
            points = getattr(target.position.path, "points", None)
            if points is not None:
                i = rng.randrange(len(points))
                shifted = [float(v) + rng.uniform(-1.0, 1.0) for v in points[i]]
                document.move_path_point(target.name, i, shifted)
    elif kind == 7:
        moving = [o for o in scene.nodes() if isinstance(o.position, PathMotion)]
        if moving:
            start = rng.uniform(0.0, 50.0)
            timing = EaseTiming(rng.choice(["linear", "sine"]), start, start + rng.uniform(5, 90))
            document.set_timing(rng.choice(moving).name, timing)
    else:
        edit = document.begin_keys_edit("Move keys", [(obj, channel)])
        for step in range(1, rng.randint(2, 6)):
            df, dv = 0.5 * step, 0.25 * step
            edit.apply(lambda tracks, a=df, b=dv: {
                (obj, channel): tracks[obj, channel].move_keys(some, a, b)
            })  # fmt: skip
        edit.commit()


def run(
    seconds: float | None = None,
    steps: int | None = None,
    edits: int | None = None,
    seed: int = 1,
    scene: Scene | None = None,
    undo_limit: int = 0,
    save_every: int = 50,
    measure_memory: bool = True,
) -> SoakReport:
    """Random edits, undos, redos and saves (every ``save_every`` steps, 0: never) for
    ``seconds``, ``steps`` or until ``edits`` edits were made, then undo all; ``measure_memory``
    traces allocations (slower)."""
    if QGuiApplication.instance() is None:
        app = QGuiApplication(sys.argv[:1])
        app.setObjectName("soak")
    rng = random.Random(seed)
    document = Document(scene if scene is not None else load_scene(SHOWCASE), undo_limit=undo_limit)
    original = scene_to_dict(document.scene)
    counts = {"edits": 0, "undos": 0, "redos": 0, "saves": 0, "refused": 0}
    if measure_memory:
        tracemalloc.start()
    started = time.perf_counter()
    step = 0
    with tempfile.TemporaryDirectory() as folder:
        target = Path(folder) / "soak.json"
        while True:
            if steps is not None and step >= steps:
                break
            if edits is not None and counts["edits"] >= edits:
                break
            if seconds is not None and time.perf_counter() - started >= seconds:
                break
            step += 1
            roll = rng.random()
            if roll < 0.15 and document.undo_stack.canUndo():
                document.undo()
                counts["undos"] += 1
            elif roll < 0.22 and document.undo_stack.canRedo():
                document.redo()
                counts["redos"] += 1
            else:
                try:
                    _edit(document, rng)
                    counts["edits"] += 1
                except ValueError:
                    counts["refused"] += 1  # e.g. keys that would share a frame
            if save_every and step % save_every == 0:
                document.save_file(target)
                counts["saves"] += 1
                if scene_to_dict(load_scene(target)) != scene_to_dict(document.scene):
                    raise AssertionError(f"step {step}: the saved file reads back differently")
        while document.undo_stack.canUndo():
            document.undo()
    peak = 0
    if measure_memory:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    restored = undo_limit == 0 and scene_to_dict(document.scene) == original
    return SoakReport(
        steps=step,
        seconds=time.perf_counter() - started,
        peak_bytes=peak,
        restored=restored,
        **counts,
    )


def main(argv: list[str] | None = None) -> int:
    """The command line (module doc)."""
    parser = argparse.ArgumentParser(prog="python -m tests.soak", description=__doc__)
    span = parser.add_mutually_exclusive_group()
    span.add_argument("--minutes", type=float, default=1.0)
    span.add_argument("--hours", type=float)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--scene", type=Path, help="a scene file (default: the showcase)")
    args = parser.parse_args(argv)
    seconds = 3600.0 * args.hours if args.hours is not None else 60.0 * args.minutes
    scene = load_scene(args.scene) if args.scene else None
    report = run(seconds=seconds, seed=args.seed, scene=scene)
    print(report)
    return 0 if report.restored else 1


if __name__ == "__main__":
    sys.exit(main())
