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
    collector = editor.collect_garbage_between_events(interval=0.05)
    try:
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
        gc.disable()
