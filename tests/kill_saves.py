"""Kill saves at random moments: the scene file is always the whole old or the whole new one.

A process saves two multi-MB scenes over one file in a loop (``save_scene``, as the editor
does) and is killed with SIGKILL at a random moment; then the file must parse and equal one of
the two scenes, its ``.bak`` too (or be absent), and after the next save no temporary file may be
left. Run as ``python -m tests.kill_saves [--kills N] [--seed S]`` (default 50 kills);
``tests/core/test_atomic.py`` kills 20.
"""

from __future__ import annotations

import argparse
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from core.scene import Scene, SceneObject
from core.scene_io import save_scene, scene_from_json, scene_to_dict, scene_to_json
from core.track import Track

ROOT = Path(__file__).resolve().parent.parent
KEYS = 20_000
"""Keys per track; 4 tracks make a scene file of about 2.3 MB."""

_HELPER = """
import os, sys
from core.scene_io import save_scene
from tests.kill_saves import scenes
both = scenes()
print("ready", flush=True)
for line in sys.stdin:
    pid = os.fork()
    if pid == 0:  # the saver: saves the two scenes in turn until it is killed
        i = 0
        while True:
            save_scene(both[i % 2], line.strip())
            i += 1
    print(pid, flush=True)
    os.waitpid(pid, 0)
    print("dead", flush=True)
"""
"""A helper that forks one saver per round (the scenes built once, so a round takes no start-up
time); the saver is killed by the test itself, with SIGKILL."""


def scenes() -> tuple[Scene, Scene]:
    """The two scenes the child saves in turn (the same in every process)."""
    out = []
    for seed in (0, 1):
        rng = np.random.default_rng(seed)
        frames = np.arange(KEYS, dtype=np.float64)
        tracks = {f"c{i}": Track.from_keys(frames, rng.normal(size=KEYS)) for i in range(4)}
        out.append(Scene(24.0, (0.0, KEYS - 1.0), [SceneObject("thing", tracks=tracks)]))
    return out[0], out[1]


def _temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


@dataclass
class Report:
    """What the kills left: per kill, whether the file was old or new, and temporaries."""

    kills: int = 0
    in_write: int = 0
    old: int = 0
    new: int = 0
    left_temporaries: int = 0
    largest_temporary: int = 0
    problems: list[str] = field(default_factory=list)
    seconds: float = 0.0

    def summary(self) -> str:
        """The figures, one line."""
        return (
            f"{self.kills} kills ({self.in_write} while a temporary file existed): "
            f"file whole every time ({self.old} old, {self.new} new); "
            f"{self.left_temporaries} left a temporary (largest {self.largest_temporary:,} "
            f"bytes), none left after the next save; {len(self.problems)} problems; "
            f"{self.seconds:.1f} s"
        )


def _wait_for_temporary(folder: Path, limit_s: float) -> bool:
    """Poll until a temporary file appears in folder (a save is writing): whether one did."""
    end = time.perf_counter() + limit_s
    while time.perf_counter() < end:
        if any(name.endswith(".tmp") for name in os.listdir(folder)):
            return True
    return False


def run(kills: int, seed: int = 0, folder: Path | None = None) -> Report:
    """Kill ``kills`` savers and check what each left. Half the moments are uniform over a few
    saves; the other half fall just after a temporary file appears (while the new contents are
    written, synced and renamed), the moments that can leave one behind."""
    start = time.perf_counter()
    rng = random.Random(seed)
    both = scenes()
    texts = [scene_to_json(scene).encode("utf-8") for scene in both]
    dicts = [scene_to_dict(scene) for scene in both]
    report = Report()
    helper = subprocess.Popen(
        [sys.executable, "-c", _HELPER],
        cwd=ROOT,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT), "OPENBLAS_NUM_THREADS": "1"},
    )
    assert helper.stdin is not None and helper.stdout is not None
    try:
        with tempfile.TemporaryDirectory(dir=folder) as scratch:
            base = Path(scratch)
            began = time.perf_counter()
            save_scene(both[0], base / "probe.json")
            save_s = time.perf_counter() - began
            if helper.stdout.readline().strip() != "ready":
                report.problems.append("the helper did not start")
                return report
            for round_ in range(kills):
                target = base / str(round_) / "scene.json"
                target.parent.mkdir()
                target.write_bytes(texts[0])  # the old file the saver starts from
                helper.stdin.write(f"{target}\n")
                helper.stdin.flush()
                pid = int(helper.stdout.readline())
                if round_ % 2 and _wait_for_temporary(target.parent, 10.0):
                    time.sleep(rng.uniform(0.0, 0.01))
                    report.in_write += 1
                else:
                    time.sleep(rng.uniform(0.0, 6.0 * save_s))
                os.kill(pid, signal.SIGKILL)
                if helper.stdout.readline().strip() != "dead":
                    report.problems.append(f"round {round_}: the saver did not end")
                report.kills += 1
                _check(report, round_, target, texts, dicts, both[0])
    finally:
        helper.stdin.close()
        helper.wait()
        helper.stdout.close()
    report.seconds = time.perf_counter() - start
    return report


def _check(
    report: Report, round_: int, target: Path, texts: list[bytes], dicts: list, scene: Scene
) -> None:
    """The file whole (old or new), its .bak whole or absent; then a save leaves no temporary."""
    data = target.read_bytes()
    if data not in texts:
        report.problems.append(f"round {round_}: {target.name} is neither the old nor the new one")
    elif scene_to_dict(scene_from_json(data)) != dicts[texts.index(data)]:
        report.problems.append(f"round {round_}: {target.name} parses to another scene")
    else:
        report.old += data == texts[0]
        report.new += data == texts[1]
    backup = target.with_name(target.name + ".bak")
    if backup.exists() and backup.read_bytes() not in texts:
        report.problems.append(f"round {round_}: the .bak is neither scene")
    left = _temporaries(target.parent)
    if left:
        report.left_temporaries += 1
        sizes = [(target.parent / name).stat().st_size for name in left]
        report.largest_temporary = max(report.largest_temporary, *sizes)
    save_scene(scene, target)
    after = _temporaries(target.parent)
    if after:
        report.problems.append(f"round {round_}: the kill left {left}, the next save {after}")


def main(argv: list[str] | None = None) -> int:
    """The command line; exit 1 if any kill left a problem."""
    parser = argparse.ArgumentParser(prog="python -m tests.kill_saves", description=__doc__)
    parser.add_argument("--kills", type=int, default=50, help="how many saves to kill")
    parser.add_argument("--seed", type=int, default=0, help="the random seed of the moments")
    args = parser.parse_args(argv)
    report = run(args.kills, args.seed)
    print(report.summary())
    for problem in report.problems:
        print(problem)
    return 1 if report.problems else 0


if __name__ == "__main__":
    sys.exit(main())
