"""The editor collects Python's cyclic garbage from its event loop (``app.editor``)."""

from __future__ import annotations

import gc
import weakref

import app.editor as editor


class _Node:
    pass


def test_the_editor_collects_cycles_from_its_event_loop_not_whenever_python_likes(
    qtbot, monkeypatch, garbage_collected_between_events
):
    tests_collector = garbage_collected_between_events  # the GUI tests' own: paused meanwhile
    tests_collector.timer.stop()
    gc.enable()
    monkeypatch.setattr(editor, "_collector", None)
    frozen = gc.get_freeze_count()
    collector = editor.collect_garbage_between_events(interval=0.05)
    try:
        assert gc.get_freeze_count() > frozen  # what was alive is set aside (next test)
        assert editor.collect_garbage_between_events() is collector  # one per process
        assert not gc.isenabled()
        node = _Node()
        node.me = node  # a cycle: only a collection frees it
        gone = weakref.ref(node)
        del node
        junk = [[] for _ in range(5_000)]  # past the youngest generation's threshold
        assert gone() is not None
        assert collector.timer.isActive() and collector.timer.interval() == 50
        tick = qtbot.waitSignal(collector.timer.timeout, timeout=5_000)
        tick.wait()  # the event loop's next tick: the collector's check ran before this returns
        assert gone() is None
        del junk
    finally:
        collector.timer.stop()
        tests_collector.timer.start()
        gc.unfreeze()  # (the tests' objects are not the editor's start-up)
        gc.disable()


_STARTED = """
import gc
from app.editor import _application
app = _application()
print(gc.get_freeze_count(), len(gc.get_objects()))
"""


def test_what_lives_from_start_up_is_set_aside_so_a_full_collection_walks_little():
    """A fresh editor process: the modules' objects, alive as long as the program, are frozen
    out of the generations, so a full collection walks a few objects per hundred of them."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(editor.__file__).resolve().parents[1]
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", PYTHONPATH=str(root))
    out = subprocess.run(
        [sys.executable, "-c", _STARTED], env=env, capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    frozen, walked = map(int, out.stdout.split())
    assert frozen > 20_000  # pyqtgraph, numpy, Qt's modules and the editor's
    assert walked < frozen / 10
