"""Screenshots of every view of the editor at the window sizes the docs show (issue 10 §5).

``python docs/screenshots.py`` opens the built-in example (``resources/examples/showcase.json``)
in the main window, offscreen, at 1024×700, 1280×800 and 1920×1080, in the Animation layout, and
saves one PNG per dock (each view as it sits in the window, a tabbed dock brought to the front
first) as ``docs/images/views/<W>x<H>/<view>.png``; ``docs/views.md`` shows them. ``--sizes``
and ``--out`` pick other sizes and another folder (the test writes one size to a temporary one).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SIZES = ((1024, 700), (1280, 800), (1920, 1080))
"""The window sizes of the docs' screenshots."""
OUT = ROOT / "docs" / "images" / "views"
"""Where the screenshots go: one folder per size, one PNG per view."""
_SETTLE_MS = 150  # event-loop time after a resize or a dock raised (deferred updates, timers)


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        message = f"expected WIDTHxHEIGHT (e.g. 1280x800), got {text!r}"
        raise argparse.ArgumentTypeError(message) from None
    if not (320 <= width <= 8192 and 240 <= height <= 8192):
        raise argparse.ArgumentTypeError(f"expected a size from 320x240 to 8192x8192, got {text}")
    return width, height


def _settle(app: object, milliseconds: int = _SETTLE_MS) -> None:
    from PySide6.QtCore import QEventLoop, QTimer

    loop = QEventLoop()
    QTimer.singleShot(milliseconds, loop.quit)
    loop.exec()


def shoot(size: tuple[int, int], out: Path) -> dict[str, Path]:
    """Open the example at ``size`` and save each dock's picture in ``out/<W>x<H>/``; returns
    the files by view key (``MainWindow.docks``' keys)."""
    from PySide6.QtWidgets import QApplication

    from app import theme
    from app.document import Document
    from app.main_window import APPLICATION, ORGANIZATION, MainWindow

    app = QApplication.instance() or QApplication(sys.argv[:1])
    assert isinstance(app, QApplication)
    app.setOrganizationName(ORGANIZATION)
    app.setApplicationName(APPLICATION)
    theme.apply_theme(app)
    folder = out / f"{size[0]}x{size[1]}"
    folder.mkdir(parents=True, exist_ok=True)
    window = MainWindow(Document(), persist_layout=False)
    try:
        window.resize(*size)
        window.reset_layout()
        window.load_example()
        window.show()
        _settle(app, 400)  # the first paint of every view, and their deferred updates
        saved: dict[str, Path] = {}
        for key, dock in window.docks.items():
            if not dock.isVisible() or dock.visibleRegion().isEmpty():
                dock.show()
                dock.raise_()  # a dock tabbed behind another
                _settle(app)
            path = folder / f"{key}.png"
            if not dock.grab().save(str(path), "PNG"):
                raise OSError(f"{path}: cannot write the screenshot")
            saved[key] = path
        return saved
    finally:
        window.document.undo_stack.setClean()
        window.close()
        window.deleteLater()
        _settle(app, 10)


def main(argv: list[str] | None = None) -> int:
    """The command line: every size given (all of ``SIZES`` by default) into ``--out``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--sizes", nargs="+", type=_size, default=list(SIZES), metavar="WxH",
        help="window sizes (default: 1024x700 1280x800 1920x1080)",
    )  # fmt: skip
    parser.add_argument("--out", type=Path, default=OUT, help=f"folder (default: {OUT})")
    args = parser.parse_args(argv)
    os.environ["QT_QPA_PLATFORM"] = "offscreen"
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    for size in args.sizes:
        saved = shoot(size, args.out)
        print(f"{size[0]}x{size[1]}: {', '.join(saved)} → {args.out / f'{size[0]}x{size[1]}'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
