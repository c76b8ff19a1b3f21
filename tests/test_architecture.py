"""The layering rules of design.md, checked on the sources and on real imports.

``core`` never imports Qt, pyqtgraph, scipy or ``app``; no module of ``core`` or ``app`` is part
of an import cycle (imports that run: at module level or inside functions, not those under
``if TYPE_CHECKING``), the one lazy delegate from ``Scene.load``/``Scene.save`` to the scene file
package aside; and the views never import the command line, the main window or the editor's
start-up, so a view is a piece any window can hold.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CORE = ROOT / "core"
FORBIDDEN = ("PySide6", "shiboken6", "pyqtgraph", "app", "scipy")
ALLOWED_CYCLE_EDGES = {("core.scene", "core.scene_io")}
"""Scene.load and Scene.save import the file package when called: the one lazy delegate."""


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _sources(package: str) -> dict[str, Path]:
    return {_module_name(p): p for p in sorted((ROOT / package).rglob("*.py"))}


CORE_MODULES = sorted(name for name in _sources("core") if name != "core")
PROJECT = {**_sources("core"), **_sources("app")}


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(path: Path) -> set[str]:
    """The project modules a source file imports when it runs (TYPE_CHECKING blocks left out)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for alias in node.names:
                submodule = f"{node.module}.{alias.name}"
                found.add(submodule if submodule in PROJECT else node.module)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    return {name for name in found if name in PROJECT}


def _graph() -> dict[str, set[str]]:
    return {name: _imports(path) - {name} for name, path in PROJECT.items()}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def connect(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for other in sorted(graph[node]):
            if other not in index:
                connect(other)
                low[node] = min(low[node], low[other])
            elif other in on_stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            connect(node)
    return found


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


def test_no_module_of_core_or_app_is_in_an_import_cycle():
    graph = _graph()
    for source, target in ALLOWED_CYCLE_EDGES:
        graph[source].discard(target)
    assert _cycles(graph) == []


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_the_allowed_lazy_delegate_is_still_the_only_exception():
    graph = _graph()
    for source, target in ALLOWED_CYCLE_EDGES:
        assert target in graph[source], f"{source} no longer imports {target}: drop the exception"


def test_views_never_import_the_command_line_the_main_window_or_the_start_up():
    graph = _graph()
    banned = {"app.cli", "app.main_window", "app.editor"}
    for name, imported in graph.items():
        if name.startswith("app.views"):
            assert not imported & banned, f"{name} imports {sorted(imported & banned)}"


def test_the_import_reader_sees_function_level_imports_and_skips_type_checking(tmp_path):
    source = tmp_path / "probe.py"
    source.write_text(
        "from typing import TYPE_CHECKING\n"
        "import core.track\n"
        "if TYPE_CHECKING:\n"
        "    from app.document import Document\n"
        "def f():\n"
        "    from core.scene import Scene\n"
    )
    assert _imports(source) == {"core.track", "core.scene"}
