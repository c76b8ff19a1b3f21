"""The layering rules of design.md: ``core`` never imports Qt, pyqtgraph or ``app``."""

import subprocess
import sys
from pathlib import Path

import pytest

CORE = Path(__file__).resolve().parent.parent / "core"
CORE_MODULES = sorted(
    ".".join(("core", *p.relative_to(CORE).with_suffix("").parts)).removesuffix(".__init__")
    for p in CORE.rglob("*.py")
    if p.relative_to(CORE) != Path("__init__.py")
)
FORBIDDEN = ("PySide6", "shiboken6", "pyqtgraph", "app", "scipy")


def test_core_has_every_module_of_the_foundation():
    names = ("quaternion", "cubic", "bezier", "splines", "continuity")
    names += ("arclength", "ease", "frames")
    assert {f"core.{name}" for name in names} <= set(CORE_MODULES)


@pytest.mark.parametrize("module", ["core", *CORE_MODULES])
def test_importing_core_imports_no_qt_no_app_no_scipy(module):
    probe = (
        "import importlib, sys\n"
        f"importlib.import_module({module!r})\n"
        f"bad = sorted(m for m in sys.modules if m.split('.')[0] in {FORBIDDEN!r})\n"
        "print(','.join(bad))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "", f"{module} pulled in {result.stdout.strip()}"


def test_core_sources_do_not_mention_qt():
    for path in CORE.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        for name in ("PySide6", "pyqtgraph", "from app", "import app"):
            assert name not in text, f"{path.name} mentions {name}"
