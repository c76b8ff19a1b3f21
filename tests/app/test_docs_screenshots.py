"""docs/screenshots.py runs as documented and writes a real picture of every dock; docs/views.md
shows each view at each of the three sizes, from files that exist."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from PySide6.QtGui import QImage

from app.main_window import VIEWS

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "docs" / "screenshots.py"
DOCK_KEYS = {spec.key for spec in VIEWS} | {"history"}
SIZES = ("1024x700", "1280x800", "1920x1080")


def _distinct_colours(image: QImage) -> int:
    colours = set()
    for y in range(0, image.height(), 7):
        for x in range(0, image.width(), 7):
            colours.add(image.pixel(x, y))
    return len(colours)


def test_the_script_writes_a_picture_of_every_dock_at_one_size(tmp_path):
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--sizes", "1024x700", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=240, cwd=tmp_path,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    folder = tmp_path / "1024x700"
    assert {p.stem for p in folder.glob("*.png")} == DOCK_KEYS
    for key in sorted(DOCK_KEYS):
        image = QImage(str(folder / f"{key}.png"))
        assert not image.isNull(), key
        assert 100 <= image.width() <= 1024 and 50 <= image.height() <= 700, (key, image.size())
        assert _distinct_colours(image) >= 3, f"{key}: a blank picture"
    graph = QImage(str(folder / "graph_editor.png"))
    assert graph.width() > QImage(str(folder / "inspector.png")).width()  # the largest view


def test_a_bad_size_is_refused_naming_it(tmp_path):
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--sizes", "big", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert done.returncode == 2
    assert "expected WIDTHxHEIGHT (e.g. 1280x800), got 'big'" in done.stderr
    assert not any(tmp_path.iterdir())


def test_the_views_page_shows_every_view_at_every_size_from_files_that_exist():
    page = (ROOT / "docs" / "views.md").read_text("utf-8")
    images = set(re.findall(r"\]\((images/views/[^)]+\.png)\)", page))
    wanted = {f"images/views/{size}/{key}.png" for size in SIZES for key in DOCK_KEYS}
    assert images == wanted
    for image in images:
        assert (ROOT / "docs" / image).stat().st_size > 0, image
    assert "docs/views.md" in (ROOT / "README.md").read_text("utf-8")
