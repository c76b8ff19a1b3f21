"""Helpers of the tests that run without Qt: a stand-in for ``app.live_edit.LiveEdit`` of one
object, and a check that a module loads without Qt."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable
from typing import Any

from core.edits import ObjectEdit
from core.scene import SceneObject


class ObjectEditStub:
    """LiveEdit's contract for an object target: ``apply(fn)`` puts the before-state back and
    calls fn(object), which returns its ObjectEdit (fn raising: the before-state is back and the
    error propagates); ``commit``/``cancel`` end it (cancel restores)."""

    def __init__(self, obj: SceneObject) -> None:
        self.target = obj
        self._before = obj.copy()
        self.active = True
        self.records: list[ObjectEdit] = []
        self.committed = self.cancelled = False

    def apply(self, fn: Callable[[Any], Any]) -> bool:
        if not self.active:
            return False
        self.target.restore(self._before)
        try:
            record = fn(self.target)
        except BaseException:
            self.target.restore(self._before)
            raise
        assert isinstance(record, ObjectEdit), f"fn returned {type(record).__name__}"
        self.records.append(record)
        return True

    def commit(self) -> bool:
        self.active, self.committed = False, True
        return bool(self.records)

    def cancel(self) -> bool:
        self.target.restore(self._before)
        self.active, self.cancelled = False, True
        return True


def qt_modules_after_import(module: str) -> list[str]:
    """The Qt modules (PySide6, shiboken6, pyqtgraph) a fresh interpreter holds after importing
    ``module``."""
    probe = (
        "import importlib, sys\n"
        f"importlib.import_module({module!r})\n"
        "print(','.join(sorted(m for m in sys.modules"
        " if m.split('.')[0] in ('PySide6', 'shiboken6', 'pyqtgraph'))))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    )
    return [name for name in result.stdout.strip().split(",") if name]
