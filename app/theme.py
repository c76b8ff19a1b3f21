"""The editor's one dark theme: colours, a QPalette, a small stylesheet, pyqtgraph's colours.

Every view takes its colours from here (``theme.BACKGROUND``, ``theme.AXIS_COLORS["x"]``, …) so
Qt widgets and plots match. ``apply_theme(app)`` sets the Fusion style, the palette, the
stylesheet and pyqtgraph's background/foreground; call it once, before the first plot is made
(pyqtgraph reads its configuration when a plot widget is created).
"""

from __future__ import annotations

import zlib
from collections.abc import Iterable

from PySide6.QtGui import QColor, QPalette
from PySide6.QtWidgets import QApplication

__all__ = [
    "ACCENT",
    "AXIS_COLORS",
    "BACKGROUND",
    "BORDER",
    "CHANNEL_COLORS",
    "GRID",
    "PANEL",
    "PANEL_LIGHT",
    "SELECTION",
    "STYLESHEET",
    "TEXT",
    "TEXT_DIM",
    "TEXT_DISABLED",
    "X_COLOR",
    "Y_COLOR",
    "Z_COLOR",
    "apply_theme",
    "channel_color",
    "configure_pyqtgraph",
    "make_palette",
    "qcolor",
]

BACKGROUND = "#1e1f22"
"""Plot and editor backgrounds (the darkest surface)."""
PANEL = "#2b2d31"
"""Window, dock and button surfaces."""
PANEL_LIGHT = "#33363c"
"""Dock title bars, hovered buttons: one step lighter than PANEL."""
GRID = "#3a3d44"
"""Grid lines, frames around inputs and separators."""
BORDER = "#3a3d44"
"""Frames around inputs (the grid colour)."""
TEXT = "#d7dae0"
"""Ordinary text and plot axes."""
TEXT_DIM = "#9a9fa8"
"""Secondary text: details, units, placeholders."""
TEXT_DISABLED = "#6b6f78"
"""Disabled text."""
ACCENT = "#4c9aff"
"""Focus, highlighted rows, the current frame."""
SELECTION = "#ffb224"
"""Selected keys, handles and points."""
X_COLOR = "#e5484d"
"""The x channel / axis (red)."""
Y_COLOR = "#46a758"
"""The y channel / axis (green)."""
Z_COLOR = "#3e8ef7"
"""The z channel / axis (blue)."""

AXIS_COLORS = {"x": X_COLOR, "y": Y_COLOR, "z": Z_COLOR}
"""Channel or axis name → colour: x red, y green, z blue (Blender's and Maya's convention)."""
CHANNEL_COLORS = ("#c084fc", "#f76b15", "#2ec8b8", "#e879a6", "#a3c93a", "#f5d90a")
"""Colours for channels other than x/y/z (bank, scale, extras), in turn."""

STYLESHEET = f"""
QMainWindow::separator {{ background: {BACKGROUND}; width: 4px; height: 4px; }}
QMainWindow::separator:hover {{ background: {ACCENT}; }}
QDockWidget {{ color: {TEXT}; }}
DockTitle QToolButton {{ padding: 0px; border: none; }}
QToolTip {{
    color: {TEXT}; background-color: {PANEL_LIGHT}; border: 1px solid {GRID}; padding: 3px;
}}
QTreeView, QListView, QTableView {{ border: none; }}
QGroupBox {{ border: 1px solid {GRID}; border-radius: 3px; margin-top: 1.2em; padding-top: 4px; }}
QGroupBox::title {{ subcontrol-origin: margin; left: 8px; padding: 0 3px; color: {TEXT_DIM}; }}
QStatusBar {{ color: {TEXT_DIM}; }}
"""
"""A small stylesheet on top of the palette: dock title buttons (the bars themselves are
``app.dock_title.DockTitle``), splitters, tooltips, group boxes."""


def qcolor(value: str) -> QColor:
    """A QColor from one of the hex constants (a value, so callers may change its alpha)."""
    return QColor(value)


def channel_color(channel: str, index: int = 0) -> str:
    """The colour of a track channel: x/y/z red/green/blue, others CHANNEL_COLORS[index] in turn."""
    return AXIS_COLORS.get(channel, CHANNEL_COLORS[index % len(CHANNEL_COLORS)])


def track_colours(obj: str, channels: Iterable[str]) -> dict[str, str]:
    """The colour of each of an object's tracks, the one rule of every view (outliner, graph
    editor): x/y/z red/green/blue, the others ``CHANNEL_COLORS`` in turn from a start fixed by
    the object's name, so two objects' "bank" curves usually differ wherever they are listed."""
    start = zlib.crc32(obj.encode("utf-8")) % len(CHANNEL_COLORS)
    colours: dict[str, str] = {}
    others = 0
    for channel in channels:
        if channel in colours:
            continue
        colours[channel] = channel_color(channel, start + others)
        others += channel not in AXIS_COLORS
    return colours


def make_palette() -> QPalette:
    """The dark QPalette (for the Fusion style): panels, dark bases, light text, blue highlight."""
    palette = QPalette()
    roles = QPalette.ColorRole
    colours = {
        roles.Window: PANEL,
        roles.WindowText: TEXT,
        roles.Base: BACKGROUND,
        roles.AlternateBase: "#25272b",
        roles.ToolTipBase: PANEL_LIGHT,
        roles.ToolTipText: TEXT,
        roles.PlaceholderText: TEXT_DIM,
        roles.Text: TEXT,
        roles.Button: PANEL,
        roles.ButtonText: TEXT,
        roles.BrightText: X_COLOR,
        roles.Light: "#44474e",
        roles.Midlight: GRID,
        roles.Mid: "#25272b",
        roles.Dark: "#17181a",
        roles.Shadow: "#0e0f10",
        roles.Highlight: ACCENT,
        roles.HighlightedText: "#ffffff",
        roles.Link: ACCENT,
        roles.LinkVisited: "#8fb8ff",
    }
    for role, value in colours.items():
        palette.setColor(role, QColor(value))
    disabled = QPalette.ColorGroup.Disabled
    for role in (roles.WindowText, roles.Text, roles.ButtonText):
        palette.setColor(disabled, role, QColor(TEXT_DISABLED))
    palette.setColor(disabled, roles.Highlight, QColor(GRID))
    palette.setColor(disabled, roles.HighlightedText, QColor(TEXT_DISABLED))
    return palette


def configure_pyqtgraph() -> None:
    """pyqtgraph's default background and foreground (axes, labels) from the theme."""
    import pyqtgraph as pg

    pg.setConfigOptions(background=BACKGROUND, foreground=TEXT)


def apply_theme(app: QApplication) -> None:
    """Fusion style, the dark palette, the stylesheet and pyqtgraph's colours, on ``app``."""
    app.setStyle("Fusion")
    app.setPalette(make_palette())
    app.setStyleSheet(STYLESHEET)
    configure_pyqtgraph()
