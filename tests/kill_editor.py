"""Kill the editor mid-session: what it autosaved comes back, undo history included.

Each round starts an editor (``MainWindow``, offscreen) in a child process on the showcase scene
with its own recovery folder; the child edits without pause (key drags, undos, path-point moves)
and autosaves whenever its Autosaver has something new, announcing each write as it starts and as
it ends; after a random number of writes, at a random moment (between writes or during one), it
is killed with SIGKILL. The folder must then read back, in a fresh Document, to the scene of the
last finished write or of the one in flight, undo step by step to the file the child opened
(unmodified, the same path), and hold no temporary file but a manifest's.

Run as ``python -m tests.kill_editor [--kills N] [--seed S]`` (default 50 kills);
``tests/app/test_recovery.py`` kills 4.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHOWCASE = ROOT / "resources" / "examples" / "showcase.json"

_CHILD = textwrap.dedent(
    """
    import json, os, sys, time
    os.environ["QT_QPA_PLATFORM"] = "offscreen"
    from PySide6.QtWidgets import QApplication
    from app.document import Document
    from app.main_window import MainWindow
    from core.scene_io import scene_to_dict
    app = QApplication(sys.argv[:1])
    window = MainWindow(Document())
    window.load({scene!r})
    doc = window.document
    saver = window.autosaver
    step = 0
    while True:
        step += 1
        doc.move_keys({{("glider", "bank"): [1]}}, 0.0, 0.5)
        if step % 3 == 0:
            doc.undo()
        if step % 4 == 0:
            doc.move_path_point("glider", 2, [float(step % 7), 1.0, 2.0])
        scene = scene_to_dict(doc.scene)
        if saver.tick():
            print(json.dumps({{"writing": step, "scene": scene}}), flush=True)
            saver.writer.wait()
            print(json.dumps({{"written": step}}), flush=True)
        if step >= 10_000:
            time.sleep(60)
    """
)


@dataclass
class Report:
    """What the rounds found: kills, how many came back right, and what went wrong."""

    kills: int = 0
    recovered: int = 0
    mid_write: int = 0
    steps: list[int] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)

    def summary(self) -> str:
        """One line for a terminal."""
        return (
            f"{self.kills} kills, {self.recovered} recovered with their history "
            f"({self.mid_write} from a write in flight), undo steps {min(self.steps, default=0)}"
            f"–{max(self.steps, default=0)}, {len(self.failures)} failures"
        )


def _one_round(folder: Path, rng: random.Random, report: Report) -> None:
    from app.document import Document
    from app.recovery import find_recoveries, read_recovery, step_command
    from core.scene_io import load_scene, scene_to_dict

    env = dict(os.environ, INBETWEENER_RECOVERY=str(folder), QT_QPA_PLATFORM="offscreen")
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    child = subprocess.Popen(
        [sys.executable, "-c", _CHILD.format(scene=str(SHOWCASE))],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env, cwd=ROOT, text=True,
    )  # fmt: skip
    assert child.stdout is not None
    announced = []
    deadline = time.monotonic() + 60.0
    wanted = 2 * rng.randint(2, 6)
    while len(announced) < wanted and time.monotonic() < deadline:
        line = child.stdout.readline()
        if not line:
            break
        announced.append(json.loads(line))
    time.sleep(rng.uniform(0.0, 0.05))  # maybe in the middle of the next write
    child.send_signal(signal.SIGKILL)
    child.wait(timeout=10)
    announced += [json.loads(line) for line in child.stdout.read().splitlines()]
    child.stdout.close()
    report.kills += 1
    written = [entry["written"] for entry in announced if "written" in entry]
    writes = [entry for entry in announced if "writing" in entry]
    if not written:
        report.failures.append(f"{folder.name}: the child never autosaved")
        return
    found = find_recoveries(folder)
    if len(found) != 1:
        report.failures.append(f"{folder.name}: {len(found)} recovery folders, expected 1")
        return
    recovered = read_recovery(found[0])
    doc = Document()
    steps = [step_command(doc, step) for step in recovered.steps]
    doc.recover(recovered.base, steps, recovered.index, recovered.clean, recovered.file)
    last_done = next(entry for entry in reversed(writes) if entry["writing"] == written[-1])
    state = scene_to_dict(doc.scene)
    if state == last_done["scene"]:
        pass
    elif state == writes[-1]["scene"]:
        report.mid_write += 1
    else:
        report.failures.append(f"{folder.name}: the recovered scene is not one the child wrote")
        return
    report.steps.append(doc.undo_stack.index())
    while doc.undo_stack.canUndo():
        doc.undo()
    if scene_to_dict(doc.scene) != scene_to_dict(load_scene(SHOWCASE)):
        report.failures.append(f"{folder.name}: undoing everything is not the opened file")
        return
    if doc.modified or doc.file_path != SHOWCASE:
        report.failures.append(f"{folder.name}: after undo-all the document is not its file")
        return
    leftovers = [p.name for p in found[0].folder.iterdir() if p.suffix == ".tmp"]
    if any(not name.startswith(".manifest") for name in leftovers):
        report.failures.append(f"{folder.name}: temporary files left: {leftovers}")
        return
    report.recovered += 1


def run(kills: int, seed: int = 0, folder: Path | None = None) -> Report:
    """Kill an editor that many times (module doc); the report of all rounds."""
    rng = random.Random(seed)
    report = Report()
    with tempfile.TemporaryDirectory() as scratch:
        root = Path(scratch) if folder is None else folder
        for kill in range(kills):
            _one_round(root / f"recovery-{kill}", rng, report)
    return report


def main(argv: list[str] | None = None) -> int:
    """The command line: kill, then print the summary; exit 1 on any failure."""
    parser = argparse.ArgumentParser(prog="python -m tests.kill_editor", description=__doc__)
    parser.add_argument("--kills", type=int, default=50)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    report = run(args.kills, args.seed)
    print(report.summary())
    for failure in report.failures:
        print("  " + failure)
    return 1 if report.failures else 0


if __name__ == "__main__":
    sys.exit(main())
