"""The main window: every view in a dock, the menus, files and their errors.

Menus File, Edit, Object, Key, Channel, View, Playback and Help; every command has an action
with a stable objectName (``new_scene``, ``add_object``, ``insert_key``, ``play_pause``, …) that
scripts and tests find with ``findChild(QAction, name)``; Help → Keyboard Shortcuts lists every
shortcut, searchable. Key, View and Playback commands are the views' own actions (the graph
editor's and the timeline's), so a menu item does what the view's key does.

Docks can be moved, tabbed, floated, hidden and restored; the layout (and the window's geometry
and the recent files) is kept with QSettings (organisation and application "Inbetweener", INI
format in the user scope, so ``QSettings.setPath`` redirects it); View → Reset Layout puts the
docks back. The views are imported lazily: a view whose module is missing (or fails to import)
leaves an empty dock titled with its name, listed in ``MainWindow.missing_views``.

Files: New / Open / Open Recent / Save / Save As with the standard shortcuts, and a ``.json``
dropped on the window opens it. New, Open and closing ask before discarding changes. A file that
fails to load shows its problems (one line each, as ``SceneFileError`` lists them) and leaves the
document as it was; a failed save says why and leaves the document modified.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from functools import partial
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy.ma  # noqa: F401  (np.unique imports it, 30-100 ms, at its first call: pay at start)
from PySide6.QtCore import QEvent, QObject, QPointF, QSettings, Qt, QTimer
from PySide6.QtGui import QAction, QCursor, QGuiApplication, QKeySequence
from PySide6.QtWidgets import (
    QApplication,
    QDockWidget,
    QFileDialog,
    QInputDialog,
    QLabel,
    QLayout,
    QMainWindow,
    QMenu,
    QMessageBox,
    QProgressDialog,
    QUndoView,
    QWidget,
)

from app import theme
from app.autosave import Autosaver, offer_recovery
from app.dock_title import install_title
from app.gltf_dialog import add_gltf_actions
from app.preferences import Preferences, PreferencesDialog
from app.recovery import RecoveryInfo
from app.render_dialog import add_render_actions
from app.scene_loader import BACKGROUND_BYTES, SceneLoad
from app.shortcuts_help import ShortcutsWindow, shortcut_rows
from app.views.drag import Drag, Modifiers, drag_hint, watch_drags
from app.views.frame_axis import FrameAxis
from app.views.staged import next_turn
from core.scene import Camera

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable

    from PySide6.QtCore import QMimeData
    from PySide6.QtGui import QCloseEvent, QDragEnterEvent, QDragMoveEvent, QDropEvent

    from app.document import Document
    from app.views.ease_view import EaseView
    from app.views.timeline import FrameRuler
    from core.scene import Scene

__all__ = [
    "APPLICATION",
    "EXAMPLE_SCENE",
    "LAYOUTS",
    "LAYOUT_VERSION",
    "MAX_RECENT_FILES",
    "ORGANIZATION",
    "VIEWS",
    "MainWindow",
    "ViewSpec",
    "editor_settings",
    "problem_lines",
]

ORGANIZATION = "Inbetweener"
"""QSettings organisation name."""
APPLICATION = "Inbetweener"
"""QSettings application name (and the name in the window title)."""
LAYOUT_VERSION = 1
"""Version of the saved dock layout: bump it when the docks change, so old layouts are ignored."""
MAX_RECENT_FILES = 10
"""How many files File → Open Recent lists."""
EXAMPLE_SCENE = Path(__file__).resolve().parent.parent / "resources" / "examples" / "showcase.json"
"""The built-in example (every feature): what the editor opens when given no scene."""
LAYOUTS = ("animation", "path", "review")
"""The View → Layout presets (``MainWindow.apply_layout``)."""
SIDE_SHARE = 0.15
"""Share of the window's width the outliner and inspector column starts with."""
RIGHT_SHARE = 0.25
"""Share of the window's width the viewport and path view column starts with."""
EASE_SHARE = 0.26
"""Share of the window's height (below the menus) the ease profile starts with…"""
EASE_LEAST = 220
"""…but at least this many pixels (while the main view stays larger): its two plots stay tall
enough to read in a small window."""
UNDER_ROOM = 70
"""Pixels the view under the one beside the main view keeps over its controls' least height."""
_LAYOUT_TIPS = {
    "animation": "The graph editor first, the viewport and path view beside it",
    "path": "The path view first, the viewport and graph editor beside it",
    "review": "The viewport over the timeline, for watching the motion",
}
_SCENE_FILTER = "Scene files (*.json);;All files (*)"
_MAX_PROBLEM_LINES = 30
_GEOMETRY_EVENTS = (QEvent.Type.Move, QEvent.Type.Resize, QEvent.Type.Show, QEvent.Type.Hide)


@dataclass(frozen=True)
class ViewSpec:
    """A dockable view: its key (dock object name ``KEY_dock``), title, class and tooltip;
    ``shares_frames``: it is drawn over frames and takes the window's ``FrameAxis``."""

    key: str
    title: str
    module: str
    class_name: str
    tooltip: str
    shares_frames: bool = False


VIEWS: tuple[ViewSpec, ...] = (
    ViewSpec("outliner", "Outliner", "app.views.outliner", "Outliner", "Objects, paths, tracks"),
    ViewSpec(
        "graph_editor",
        "Graph Editor",
        "app.views.graph_editor",
        "GraphEditor",
        "Keys and tangents of the selected object's tracks",
        shares_frames=True,
    ),
    ViewSpec(
        "path_view",
        "Path View",
        "app.views.path_view",
        "PathView",
        "The motion path with a tick at every frame",
    ),
    ViewSpec(
        "ease_view",
        "Ease Profile",
        "app.views.ease_view",
        "EaseView",
        "Distance and speed over time along the path",
        shares_frames=True,
    ),
    ViewSpec("viewport", "Viewport", "app.views.viewport", "Viewport", "The scene in 3D, posed"),
    ViewSpec(
        "shape_view",
        "Shape View",
        "app.views.shape_view",
        "ShapeView",
        "Key shapes, their hints and the in-between at the current frame",
    ),
    ViewSpec(
        "inspector",
        "Inspector",
        "app.views.inspector",
        "Inspector",
        "The selected object and key, as numbers",
    ),
    ViewSpec(
        "timeline",
        "Timeline",
        "app.views.timeline",
        "Timeline",
        "Frame range, current frame and playback",
        shares_frames=True,
    ),
    ViewSpec(
        "script",
        "Script",
        "app.views.script_dock",
        "ScriptDock",
        "Run a Python script on the scene (one undo step)",
    ),
)
"""The views, in the order of the View menu."""


def editor_settings() -> QSettings:
    """The editor's settings store (INI, user scope): layout, geometry, recent files."""
    return QSettings(
        QSettings.Format.IniFormat, QSettings.Scope.UserScope, ORGANIZATION, APPLICATION
    )


def _shortcut_text(shortcut: QKeySequence) -> str:
    return shortcut.toString(QKeySequence.SequenceFormat.NativeText)


def problem_lines(error: BaseException) -> list[str]:
    """The lines to show for a failed load or save: one per SceneFileError problem, or the
    OS reason."""
    problems = getattr(error, "problems", None)
    if problems:
        return [f"{path}: {reason}" if path else reason for path, reason in problems]
    if isinstance(error, OSError):
        return [error.strerror or str(error)]
    return str(error).splitlines() or [type(error).__name__]


def _scene_files(mime: QMimeData) -> list[Path]:
    """The local ``.json`` files among dragged URLs."""
    if not mime.hasUrls():
        return []
    paths = [Path(url.toLocalFile()) for url in mime.urls() if url.isLocalFile()]
    return [p for p in paths if p.suffix.lower() == ".json"]


class MainWindow(QMainWindow):
    """The editor's window over one Document: docks for every view, menus, file handling.

    A document without a parent becomes the window's child (deleted with it).

    ``persist_layout=False`` (screenshot mode) neither reads nor writes QSettings.
    """

    def __init__(
        self, document: Document, parent: QWidget | None = None, *, persist_layout: bool = True
    ) -> None:
        super().__init__(parent)
        self._document = document
        if document.parent() is None:
            # The window owns its document: both go together, and with them every connection a
            # view made to the document (a lambda there would otherwise keep the view alive).
            document.setParent(self)
        self._settings = editor_settings() if persist_layout else None
        self._untitled_name = "Untitled"
        self._loading: SceneLoad | None = None
        self._recent: list[str] = self._read_recent()
        self.preferences = Preferences.read(self._settings)
        """The user's preferences (Edit → Preferences…)."""
        document.set_undo_limit(self.preferences.undo_limit)
        self.autosaver: Autosaver | None = None
        """Keeps the recovery folder of unsaved work (none in screenshot mode)."""
        if persist_layout:
            self.autosaver = Autosaver(
                document, lambda: self.display_name, self.preferences, parent=self
            )
        self._maximized: tuple[str, Any] | None = None  # (key, the dock state before)
        self._layout_name = "animation"
        self.docks: dict[str, QDockWidget] = {}
        """Dock of each view (and "history", the undo history), by key."""
        self.views: dict[str, QWidget | None] = {}
        """Each view's widget by key; None where the view is missing."""
        self.missing_views: dict[str, str] = {}
        """Key → why the view could not be made (an import error)."""

        self.setObjectName("mainWindow")
        self.setAcceptDrops(True)
        self.setDockNestingEnabled(True)
        self.setDockOptions(
            QMainWindow.DockOption.AnimatedDocks
            | QMainWindow.DockOption.AllowNestedDocks
            | QMainWindow.DockOption.AllowTabbedDocks
        )
        # Every view is a dock: the central widget is an empty placeholder, kept hidden.
        placeholder = QWidget(self)
        placeholder.setObjectName("centralPlaceholder")
        self.setCentralWidget(placeholder)
        placeholder.hide()
        if QGuiApplication.platformName() == "offscreen":
            # The offscreen platform warns on every minimum-size hint of a top-level window;
            # there is no user to resize it there, so no size constraint is needed.
            layout = self.layout()
            if layout is not None:
                layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)

        first, last = document.scene.frame_range
        self.frame_axis = FrameAxis(first, last if last > first else first + 1.0, self)
        """The frames the timeline, the graph editor and the ease profile share."""
        # The views that frame on a new selection or a new scene move the shared frames once
        # (first slot holds the axis, the last releases it: ``FrameAxis.hold``).
        for signal in (document.selectionChanged, document.sceneReplaced):
            signal.connect(self.frame_axis.hold)
        self._make_docks()
        for signal in (document.selectionChanged, document.sceneReplaced):
            signal.connect(self.frame_axis.release)
        self._watch_frame_axes()
        self._watch_playback()
        self._make_actions()
        self._make_menus()
        self.statusBar().setSizeGripEnabled(False)
        self.resize(1280, 800)
        self.reset_layout()
        self._restore_layout()

        unwatch = watch_drags(self._show_drag)
        self.destroyed.connect(lambda *_: unwatch())  # (a lambda that holds no self)
        self._drag_shown = False

        document.pathChanged.connect(self._update_title)
        document.modifiedChanged.connect(self._update_title)
        document.sceneReplaced.connect(self._update_title)
        self._update_title()

    # -- the document ----------------------------------------------------------------------------

    @property
    def document(self) -> Document:
        """The document this window shows and edits."""
        return self._document

    @property
    def display_name(self) -> str:
        """The document's name in the title: its file name, or "Untitled" / the example's."""
        path = self._document.file_path
        return Path(path).name if path is not None else self._untitled_name

    def _update_title(self, *_: Any) -> None:
        self.setWindowTitle(f"{self.display_name}[*] — {APPLICATION}")
        self.setWindowModified(bool(self._document.modified))

    def _show_drag(self, drag: Drag | None, modifiers: Modifiers) -> None:
        """While a drag runs, the status bar says what its modifiers do (``drag_hint``)."""
        if drag is not None:
            self.statusBar().showMessage(drag_hint(drag, modifiers))
            self._drag_shown = True
        elif self._drag_shown:
            self._drag_shown = False
            self.statusBar().clearMessage()

    # -- docks -----------------------------------------------------------------------------------

    def _make_view(self, spec: ViewSpec) -> QWidget | None:
        try:
            module = importlib.import_module(spec.module)
            cls = getattr(module, spec.class_name)
        except (ImportError, AttributeError) as error:
            self.missing_views[spec.key] = f"{type(error).__name__}: {error}"
            return None
        if spec.shares_frames:
            widget: QWidget = cls(self._document, None, frame_axis=self.frame_axis)
        else:
            widget = cls(self._document, None)
        return widget

    def _make_docks(self) -> None:
        for spec in VIEWS:
            view = self._make_view(spec)
            self.views[spec.key] = view
            if view is None:
                view = QLabel(f"{spec.title} is not available.")
                view.setAlignment(Qt.AlignmentFlag.AlignCenter)
                view.setStyleSheet(f"color: {theme.TEXT_DIM};")
                view.setToolTip(self.missing_views[spec.key])
            self._add_dock(spec.key, spec.title, view, spec.tooltip)
        history = QUndoView(self._document.undo_stack)
        history.setEmptyLabel("<original>")
        history.setObjectName("undoHistory")
        self._add_dock("history", "History", history, "Every edit, in order: click to go back")

    def _add_dock(self, key: str, title: str, widget: QWidget, tooltip: str) -> None:
        dock = QDockWidget(title, self)
        dock.setObjectName(f"{key}_dock")
        dock.setWidget(widget)
        install_title(dock)
        dock.toggleViewAction().setToolTip(f"Show or hide the {title.lower()}: {tooltip.lower()}")
        self.docks[key] = dock

    # -- the shared frame axis: where the ruler's frames sit ---------------------------------------

    def _frame_axis_views(self) -> tuple[EaseView, FrameRuler] | None:
        """(ease view, timeline ruler), or None when either view is missing."""
        from app.views.ease_view import EaseView  # the views load with their docks
        from app.views.timeline import Timeline

        ease, timeline = self.views.get("ease_view"), self.views.get("timeline")
        if isinstance(ease, EaseView) and isinstance(timeline, Timeline):
            return ease, timeline.ruler
        return None

    def _watch_playback(self) -> None:
        """While playback runs, the plots draw their still curves from pixmaps
        (``app.views.playback_pixmaps``): only the playheads move then."""
        playback = getattr(self.views.get("timeline"), "playback", None)
        if playback is None:
            return
        from app.views.playback_pixmaps import PlaybackPixmaps  # with the views: pyqtgraph

        self.playback_pixmaps = PlaybackPixmaps(self)
        playback.playingChanged.connect(self.playback_pixmaps.set_playing)

    def _watch_frame_axes(self) -> None:
        """Re-align the ruler's pixels with the ease profile's whenever either moves (the range
        itself is shared through ``frame_axis``)."""
        views = self._frame_axis_views()
        if views is None:
            return
        ease, ruler = views
        ease.plot_area_resized.connect(self._align_frame_axes)
        for widget in (ruler, ease, self.docks["ease_view"], self.docks["timeline"]):
            widget.installEventFilter(self)

    def _align_frame_axes(self, *_: Any) -> None:
        """Give the ruler the plot's data area as its axis span when the ease profile sits
        right over the ruler, edge to edge, in the same window (the default layout stacks their
        docks at one width); else the ruler keeps its own margins and only the range is shared."""
        views = self._frame_axis_views()
        if views is None:
            return
        ease, ruler = views
        span = None
        window = ruler.window()
        if ease.isVisible() and ruler.isVisible() and ease.window() is window:

            def in_ruler(x: float) -> float:
                return ruler.mapFrom(window, ease.mapTo(window, QPointF(x, 0.0))).x()

            stacked = (
                abs(in_ruler(0.0)) <= 2.0 and abs(in_ruler(ease.width()) - ruler.width()) <= 2.0
            )
            if stacked:
                left, right = ease.frame_axis_span()
                span = (in_ruler(left), in_ruler(right))
        ruler.set_axis_span(span)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Re-align the shared frame axis when the ease profile, the ruler or their docks move,
        resize, show or hide."""
        if event.type() in _GEOMETRY_EVENTS:
            self._align_frame_axes()
        return super().eventFilter(watched, event)

    def reset_layout(self) -> None:
        """Put every dock back where it starts (the Animation layout): the outliner over the
        inspector (the undo history tabbed with it) down the left; on the right the graph
        editor, the largest view, beside the viewport over the path view, and under them the
        ease profile over the timeline, which share their width and so their frame axis."""
        self.apply_layout("animation")

    def apply_layout(self, name: str) -> None:
        """Arrange the docks by a preset of ``LAYOUTS``: "animation" (the graph editor first),
        "path" (the path view first, the graph editor beside the viewport) or "review" (the
        viewport over the timeline, the rest hidden); ends a maximised view."""
        if name not in LAYOUTS:
            raise ValueError(f"layout: expected one of {', '.join(LAYOUTS)}, got {name!r}")
        self._maximized = None
        docks = self.docks
        for dock in docks.values():
            dock.setFloating(False)
            self.removeDockWidget(dock)
        across, down = Qt.Orientation.Horizontal, Qt.Orientation.Vertical
        self.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, docks["outliner"])
        main = {"animation": "graph_editor", "path": "path_view", "review": "viewport"}[name]
        self.splitDockWidget(docks["outliner"], docks[main], across)
        self.splitDockWidget(docks["outliner"], docks["inspector"], down)
        self.splitDockWidget(docks[main], docks["ease_view"], down)
        self.splitDockWidget(docks["ease_view"], docks["timeline"], down)
        if name == "animation":
            self.splitDockWidget(docks["graph_editor"], docks["viewport"], across)
            self.splitDockWidget(docks["viewport"], docks["path_view"], down)
        elif name == "path":
            self.splitDockWidget(docks["path_view"], docks["viewport"], across)
            self.splitDockWidget(docks["viewport"], docks["graph_editor"], down)
        else:
            self.splitDockWidget(docks["viewport"], docks["path_view"], across)
            self.splitDockWidget(docks["path_view"], docks["graph_editor"], down)
        self.tabifyDockWidget(docks["inspector"], docks["history"])
        self.tabifyDockWidget(docks["path_view"], docks["shape_view"])
        # The script's code wants width: beside the path view, not in the narrow side column.
        self.tabifyDockWidget(docks["shape_view"], docks["script"])
        hidden = {"graph_editor", "path_view", "ease_view", "inspector", "history"}
        for key, dock in docks.items():
            dock.setVisible(name != "review" or key not in hidden)
        docks["inspector"].raise_()
        docks["path_view"].raise_()
        self._layout_name = name
        self._size_docks()

    @property
    def layout_name(self) -> str:
        """The preset the docks were last arranged by ("animation", "path" or "review")."""
        return self._layout_name

    # -- maximise one view -----------------------------------------------------------------------

    @property
    def maximized_view(self) -> str | None:
        """The key of the view shown alone (View → Maximize View, Ctrl+Space), or None."""
        return None if self._maximized is None else self._maximized[0]

    def view_at_pointer(self) -> str | None:
        """The key of the dock under the mouse, else the one holding the keyboard focus."""
        for widget in (QApplication.widgetAt(QCursor.pos()), QApplication.focusWidget()):
            while widget is not None:
                for key, dock in self.docks.items():
                    if widget is dock:
                        return key
                widget = widget.parentWidget()
        return None

    def toggle_maximized(self, key: str | None = None) -> str | None:
        """Show one view alone in the window (``key``, or the view under the mouse or with the
        focus), or, when one is, put the docks back as they were. Returns the maximised key."""
        if self._maximized is not None:
            _, state = self._maximized
            self._maximized = None
            self.restoreState(state, LAYOUT_VERSION)
            return None
        key = key if key is not None else self.view_at_pointer()
        if key is None or key not in self.docks:
            self.statusBar().showMessage("Maximize: point at a view (or click in it) first", 5000)
            return None
        state = self.saveState(LAYOUT_VERSION)
        for other, dock in self.docks.items():
            dock.setFloating(False)
            dock.setVisible(other == key)
        self._maximized = (key, state)
        return key

    def _size_docks(self) -> None:
        """Give the main view of the layout the room: the side column and the column beside
        take what their controls need (``SIDE_SHARE``, ``RIGHT_SHARE`` of the width, within
        limits) and the main view the rest."""
        width, height = max(self.width(), 900), max(self.height(), 600)
        docks = self.docks
        down = Qt.Orientation.Vertical

        def least(*keys: str) -> int:
            return max(docks[k].minimumSizeHint().width() for k in keys)

        main, beside, under = {
            "animation": ("graph_editor", "viewport", "path_view"),
            "path": ("path_view", "viewport", "graph_editor"),
            "review": ("viewport", "path_view", "graph_editor"),
        }[self._layout_name]
        side = max(min(round(SIDE_SHARE * width), 280), 172, least("outliner", "inspector"))
        right = max(min(round(RIGHT_SHARE * width), 560), 300, least(beside, under))
        if self._layout_name == "path":
            right = max(right, least("graph_editor") + 200)
        self.resizeDocks(
            [docks["outliner"], docks[main]],
            [side, width - side],
            Qt.Orientation.Horizontal,
        )
        if docks[beside].isVisibleTo(self):
            self.resizeDocks(
                [docks[main], docks[beside]],
                [width - side - right, right],
                Qt.Orientation.Horizontal,
            )
        body = height - 50  # menu and status bars
        self.resizeDocks(
            [docks["outliner"], docks["inspector"]],
            [round(0.36 * body), round(0.64 * body)],
            down,
        )
        timeline = docks["timeline"]
        timeline_height = max(timeline.minimumSizeHint().height(), 60)
        # The main view stays the largest: the ease profile spans it and the column beside.
        main_width = width - side - (right if docks[beside].isVisibleTo(self) else 0)
        largest = (body - timeline_height) * main_width // (width - side + main_width) - 4
        ease_height = max(round(EASE_SHARE * body), min(EASE_LEAST, largest))
        top = body - ease_height - timeline_height
        if docks["ease_view"].isVisibleTo(self):
            self.resizeDocks(
                [docks[main], docks["ease_view"], timeline],
                [top, ease_height, timeline_height],
                down,
            )
        else:
            self.resizeDocks(
                [docks[main], timeline], [body - timeline_height, timeline_height], down
            )
        if docks[under].isVisibleTo(self):
            # Halves, but the lower view's plot keeps UNDER_ROOM pixels over its controls.
            lower = max(round(0.5 * top), docks[under].minimumSizeHint().height() + UNDER_ROOM)
            self.resizeDocks([docks[beside], docks[under]], [top - lower, lower], down)

    def _restore_layout(self) -> None:
        if self._settings is None:
            return
        geometry = self._settings.value("window/geometry")
        if geometry is not None:
            self.restoreGeometry(geometry)
        state = self._settings.value("window/state")
        if state is not None:
            self.restoreState(state, LAYOUT_VERSION)

    def _save_layout(self) -> None:
        if self._settings is None:
            return
        self._settings.setValue("window/geometry", self.saveGeometry())
        self._settings.setValue("window/state", self.saveState(LAYOUT_VERSION))
        self._settings.sync()

    def showEvent(self, event: Any) -> None:
        """On first show without a saved layout, size the docks for the window's real size."""
        super().showEvent(event)
        if not getattr(self, "_shown_once", False):
            self._shown_once = True
            if self._settings is None or self._settings.value("window/state") is None:
                # A child timer, so nothing outlives the window if it closes at once.
                timer = QTimer(self)
                timer.setSingleShot(True)
                timer.timeout.connect(self._size_docks)
                timer.timeout.connect(timer.deleteLater)
                timer.start(0)

    # -- actions and menus -----------------------------------------------------------------------

    def _action(
        self,
        text: str,
        slot: Callable[[], Any],
        tip: str,
        shortcut: QKeySequence.StandardKey | str | None = None,
    ) -> QAction:
        action = QAction(text, self)
        if shortcut is not None:
            action.setShortcut(QKeySequence(shortcut))
        self._set_tip(action, tip)
        action.triggered.connect(lambda _checked=False: slot())
        return action

    @staticmethod
    def _set_tip(action: QAction, tip: str) -> None:
        keys = action.shortcut()
        action.setToolTip(f"{tip} ({_shortcut_text(keys)})" if not keys.isEmpty() else tip)
        action.setStatusTip(tip)

    def _make_actions(self) -> None:
        keys = QKeySequence.StandardKey
        self.new_action = self._action("&New", self.new_document, "Start a new scene", keys.New)
        self.open_action = self._action("&Open…", self.open_dialog, "Open a scene file", keys.Open)
        self.save_action = self._action("&Save", self.save, "Save the scene", keys.Save)
        self.save_as_action = self._action(
            "Save &As…", self.save_as, "Save the scene to another file", keys.SaveAs
        )
        if self.save_as_action.shortcut().isEmpty():  # some platforms have no Save As key
            self.save_as_action.setShortcut(QKeySequence("Ctrl+Shift+S"))
            self._set_tip(self.save_as_action, "Save the scene to another file")
        self.example_action = self._action(
            "Open &Example", self.open_example, "Open the built-in example scene"
        )
        self.quit_action = self._action("&Quit", self.close, "Close the window", keys.Quit)
        if self.quit_action.shortcut().isEmpty():
            self.quit_action.setShortcut(QKeySequence("Ctrl+Q"))
            self._set_tip(self.quit_action, "Close the window")
        stack = self._document.undo_stack
        self.undo_action = stack.createUndoAction(self, "&Undo")
        self.undo_action.setShortcut(QKeySequence(keys.Undo))
        self._set_tip(self.undo_action, "Undo the last edit")
        self.redo_action = stack.createRedoAction(self, "&Redo")
        redo_keys = [QKeySequence(keys.Redo), QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")]
        self.redo_action.setShortcuts(
            [k for i, k in enumerate(redo_keys) if not k.isEmpty() and k not in redo_keys[:i]]
        )
        self._set_tip(self.redo_action, "Redo the edit just undone")
        self.reset_layout_action = self._action(
            "&Reset Layout", self.reset_layout, "Put every panel back where it starts"
        )
        self.layout_actions: dict[str, QAction] = {}
        """View → Layout: an action per preset of ``LAYOUTS`` (objectName ``layout_NAME``)."""
        for number, name in enumerate(LAYOUTS, start=1):
            preset = self._action(
                f"&{name.title()}",
                partial(self.apply_layout, name),
                _LAYOUT_TIPS[name],
                f"Ctrl+Alt+{number}",
            )
            preset.setObjectName(f"layout_{name}")
            preset.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
            self.addAction(preset)
            self.layout_actions[name] = preset
        self.maximize_action = self._action(
            "&Maximize View",
            self.toggle_maximized,
            "Show the view under the mouse (or with the focus) alone; again to go back",
            "Ctrl+Space",
        )
        self.maximize_action.setObjectName("maximize_view")
        self.maximize_action.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
        self.addAction(self.maximize_action)
        self.preferences_action = self._action(
            "&Preferences…", self.edit_preferences, "Autosave and undo settings"
        )
        self.preferences_action.setObjectName("preferences")
        self.preferences_action.setMenuRole(QAction.MenuRole.PreferencesRole)
        # The stack's actions keep their text ("Undo Move 3 keys") and enabled state, but go
        # through the Document, which cancels a drag in progress before undoing.
        for action, run in (
            (self.undo_action, self._document.undo),
            (self.redo_action, self._document.redo),
        ):
            action.triggered.disconnect()
            action.triggered.connect(lambda _checked=False, run=run: run())
            action.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
            self.addAction(action)
        self._make_scene_actions()
        for action, name in (
            (self.new_action, "new_scene"),
            (self.open_action, "open_scene"),
            (self.save_action, "save_scene"),
            (self.save_as_action, "save_scene_as"),
            (self.undo_action, "undo"),
            (self.redo_action, "redo"),
        ):
            action.setObjectName(name)

    def _make_scene_actions(self) -> None:
        """The Edit selection, Object, Key, Channel, View, Playback and Help actions; their
        objectNames are the stable names scripts and tests find them by. Key, View and Playback
        commands are the views' own actions (the graph editor's, the timeline's), named here, so
        a menu item and the view's key do the same thing."""
        window_keys = [
            ("select_all", "Select &All", self.select_all, "Select every object", "Ctrl+A"),
            ("select_none", "Select &None", self.select_none, "Select no object or key", "Alt+A"),
            ("add_object", "Add &Object", self.add_object, "Add an empty object", "Shift+A"),
            ("add_shape", "Add &Shape", self.add_shape, "Add an object drawn as a key shape (a "
             "circle keyed at the current frame, to reshape in the Shape view)", None),
            ("add_camera", "Add &Camera", self.add_camera, "Add the scene's camera", None),
            ("duplicate", "&Duplicate", self.duplicate, "Duplicate the selected objects",
             "Shift+D"),
            ("duplicate_still", "Duplicate &Without Animation", self.duplicate_still,
             "Copies of the selected objects standing where they are now", None),
            ("delete_selected", "De&lete", self.delete_selected, "Delete the selected objects",
             "X"),
            ("rename", "&Rename…", self.rename, "Rename the active object", "F2"),
            ("delete_keys", "&Delete Keys", self.delete_keys, "Delete the selected keys; a "
             "track that loses every key loses its channel", None),
            ("add_channel", "&Add Channel…", self.add_channel, "Add a channel (a track) to the "
             "active object, keyed at the current frame", None),
            ("shortcuts_help", "&Keyboard Shortcuts", self.show_shortcuts,
             "Every shortcut, searchable", "F1"),
        ]  # fmt: skip
        self.scene_actions: dict[str, QAction] = {}
        """The named actions by objectName (the views' named ones too)."""
        for name, text, slot, tip, shortcut in window_keys:
            action = self._action(text, slot, tip, shortcut)
            action.setObjectName(name)
            action.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
            self.addAction(action)
            self.scene_actions[name] = action
        editor = self.views.get("graph_editor")
        view_actions: dict[str, QAction] = getattr(editor, "actions_by_name", {})
        for name, key in (
            ("insert_key", "insert"),
            ("frame_all", "frame_all"),
            ("frame_selected", "frame_selection"),
            ("normalize", "normalize"),
        ):
            found = view_actions.get(key)
            if found is not None:
                found.setObjectName(name)
                self.scene_actions[name] = found
        play = getattr(self.views.get("timeline"), "play_action", None)
        if play is not None:
            play.setObjectName("play_pause")
            self.scene_actions["play_pause"] = play
        insert = self.scene_actions.get("insert_key")
        if insert is not None:  # after the graph editor's keys: an unkeyed rotation too
            insert.triggered.connect(self._key_unkeyed_orientation)
        record = getattr(self.views.get("timeline"), "auto_key_action", None)
        if record is not None:
            record.setObjectName("auto_key")
            self.scene_actions["auto_key"] = record

    def _make_menus(self) -> None:
        bar = self.menuBar()
        file_menu = bar.addMenu("&File")
        file_menu.setToolTipsVisible(True)
        file_menu.addAction(self.new_action)
        file_menu.addAction(self.open_action)
        self.recent_menu = file_menu.addMenu("Open &Recent")
        self.recent_menu.setToolTipsVisible(True)
        self.recent_menu.aboutToShow.connect(self._fill_recent_menu)
        self._fill_recent_menu()
        file_menu.addAction(self.example_action)
        file_menu.addSeparator()
        file_menu.addAction(self.save_action)
        file_menu.addAction(self.save_as_action)
        file_menu.addSeparator()
        self.render_action, self.playblast_action = add_render_actions(self, file_menu)
        self.export_gltf_action, self.import_gltf_action = add_gltf_actions(self, file_menu)
        file_menu.addSeparator()
        file_menu.addAction(self.quit_action)

        edit_menu = bar.addMenu("&Edit")
        edit_menu.setToolTipsVisible(True)
        edit_menu.addAction(self.undo_action)
        edit_menu.addAction(self.redo_action)
        edit_menu.addSeparator()
        named = self.scene_actions
        for name in ("select_all", "select_none"):
            edit_menu.addAction(named[name])
        edit_menu.addSeparator()
        edit_menu.addAction(self.preferences_action)

        def menu(title: str, names: list[str | None]) -> QMenu:
            made = bar.addMenu(title)
            made.setToolTipsVisible(True)
            for name in names:
                if name is None:
                    made.addSeparator()
                elif name in named:
                    made.addAction(named[name])
            return made

        self.object_menu = menu(
            "&Object",
            [
                "add_object",
                "add_shape",
                "add_camera",
                None,
                "duplicate",
                "duplicate_still",
                "rename",
                "delete_selected",
            ],
        )
        from app.views.motion_panel import add_motion_menu  # (here: beside the menu it fills)

        self.motion_menu = add_motion_menu(self, self.object_menu)  # path, timing, orientation
        self.key_menu = menu("&Key", ["insert_key", "delete_keys", None, "auto_key"])
        self.channel_menu = menu("&Channel", ["add_channel"])
        self._add_channel_commands()
        self._add_graph_menus()

        view_menu = bar.addMenu("&View")
        view_menu.setToolTipsVisible(True)
        for name in ("frame_all", "frame_selected", "normalize"):
            if name in named:
                view_menu.addAction(named[name])
        editor = self.views.get("graph_editor")
        for toggle_name in ("auto_normalize_action", "stacked_action"):
            toggle = getattr(editor, toggle_name, None)
            if toggle is not None:
                view_menu.addAction(toggle)
        view_menu.addSeparator()
        for key in [spec.key for spec in VIEWS] + ["history"]:
            view_menu.addAction(self.docks[key].toggleViewAction())
        view_menu.addSeparator()
        layouts = view_menu.addMenu("&Layout")
        layouts.setToolTipsVisible(True)
        for preset in self.layout_actions.values():
            layouts.addAction(preset)
        view_menu.addAction(self.maximize_action)
        view_menu.addAction(self.reset_layout_action)
        self.view_menu = view_menu
        timeline = self.views.get("timeline")
        self.playback_menu = menu("&Playback", ["play_pause"])
        for attribute in (
            "stop_action",
            "previous_frame_action",
            "next_frame_action",
            "previous_key_action",
            "next_key_action",
            "loop_action",
            None,
            "preview_start_action",
            "preview_end_action",
            "clear_preview_action",
            None,
            "add_marker_action",
            "delete_marker_action",
            "previous_marker_action",
            "next_marker_action",
        ):
            if attribute is None:
                self.playback_menu.addSeparator()
                continue
            action = getattr(timeline, attribute, None)
            if action is not None:
                self.playback_menu.addAction(action)
        self.help_menu = menu("&Help", ["shortcuts_help"])

    def _key_unkeyed_orientation(self) -> None:
        """I (Key → Insert Key) also keys the active object's unkeyed orientation (the channels
        are the graph editor's to choose)."""
        active = self._document.selected_object
        if active is not None and active in self._document.pending_orientations:
            self._document.key_pending(active, channels=False)

    def _add_graph_menus(self) -> None:
        """The graph editor's key and channel commands in the window's Key and Channel menus
        (the same actions and submenus as its own menus, so every operation is findable):
        interpolation, easing, tangent, the slider tools, handle tools, snapping; extrapolation,
        auto-handle smoothing and the buffer curves."""
        editor: Any = self.views.get("graph_editor")  # loaded by name (VIEWS)
        if editor is None:
            return
        keys, channels = self.key_menu, self.channel_menu
        by_name: dict[str, QAction] = editor.actions_by_name
        keys.addAction(by_name["copy"])
        keys.addAction(by_name["paste"])
        keys.addSeparator()
        for sub in (editor.interpolation_menu, editor.easing_menu, editor.tangent_menu):
            keys.addMenu(sub)
        keys.addSeparator()
        keys.addMenu(editor.blend_menu)
        keys.addAction(by_name["flatten_handles"])
        keys.addAction(by_name["equalize_handles"])
        keys.addSeparator()
        keys.addMenu(editor.snapping_menu)
        keys.addAction(editor.include_handles_action)
        channels.addSeparator()
        channels.addMenu(editor.extrapolation_menu)
        channels.addMenu(editor.smoothing_menu)
        channels.addSeparator()
        channels.addAction(editor.snapshot_buffer_action)
        channels.addAction(editor.swap_buffer_action)

    # -- selection and organising the scene (Edit and Object menus) ------------------------------

    def select_all(self) -> None:
        """Edit → Select All: every object and the camera."""
        self._document.set_selected_objects([node.name for node in self._document.scene.nodes()])

    def select_none(self) -> None:
        """Edit → Select None: no object and no key."""
        self._document.set_selected_keys({})
        self._document.set_selected_objects([])

    def _organise(self, doing: str, fn: Callable[[], Any]) -> bool:
        """Run an organising edit; a refusal is said in the status bar (and the outliner's
        message line)."""
        try:
            fn()
        except ValueError as error:
            reason = str(error).split(": ", 1)[-1]
            self.statusBar().showMessage(f"Cannot {doing}: {reason}", 8000)
            show = getattr(self.views.get("outliner"), "show_message", None)
            if show is not None:
                show(reason)
            return False
        return True

    def add_object(self) -> bool:
        """Object → Add Object: an empty object beside the active one (same parent), selected."""
        document = self._document
        active = document.selected_object
        parent = None if active is None else document.scene_object(active).parent
        return self._organise("add an object", lambda: document.add_object("object", parent))

    def add_shape(self) -> bool:
        """Object → Add Shape: a shape object beside the active one (same parent), keyed at the
        current frame, selected (the Shape view shows it)."""
        document = self._document
        active = document.selected_object
        parent = None if active is None else document.scene_object(active).parent
        return self._organise("add a shape", lambda: document.add_shape("shape", parent))

    def add_camera(self) -> bool:
        """Object → Add Camera (a scene has one camera: refused if it has it)."""
        return self._organise("add a camera", self._document.add_camera)

    def duplicate(self) -> bool:
        """Object → Duplicate: the selected objects with their animation; the copies selected."""
        names = list(self._document.selected_objects)
        return bool(names) and self._organise(
            "duplicate", lambda: self._document.duplicate_objects(names)
        )

    def duplicate_still(self) -> bool:
        """Object → Duplicate Without Animation: copies with no path, tracks or orientation
        mode, standing where their originals are at the current frame; the copies selected."""
        names = list(self._document.selected_objects)
        return bool(names) and self._organise(
            "duplicate", lambda: self._document.duplicate_objects(names, animation=False)
        )

    def delete_selected(self, children: str | None = None) -> bool:
        """Object → Delete: the selected objects; asks what to do with their children (delete
        them too or keep them where they are) unless children says ("delete" or "keep")."""
        from app.views.outliner import ask_children

        document = self._document
        names = list(document.selected_objects)
        if not names:
            return False
        if children is None:
            nodes = document.scene.nodes()
            parents = [n for n in names if any(o.parent == n for o in nodes)]
            children = ask_children(self, parents) if parents else "delete"
            if children is None:
                return False
        chosen = children
        return self._organise("delete", lambda: document.delete_objects(names, chosen))

    def rename(self, new: str | None = None) -> bool:
        """Object → Rename: the active object's name opens for editing in the outliner (or,
        given new, is changed to it)."""
        active = self._document.selected_object
        if active is None:
            return False
        start = getattr(self.views.get("outliner"), "rename_active", None)
        if new is None and start is not None:
            self.docks["outliner"].show()
            self.docks["outliner"].raise_()
            return bool(start())
        if new is None:
            text, ok = QInputDialog.getText(self, "Rename", f"New name of {active!r}:", text=active)
            if not ok:
                return False
            new = text
        name = new
        return self._organise("rename", lambda: self._document.rename_object(active, name))

    def delete_keys(self) -> bool:
        """Key → Delete Keys: the selected keys of unlocked tracks, as one undo step; a track
        that loses every key loses its channel (``Document.delete_keys``)."""
        document = self._document
        chosen = {
            key: keys
            for key, keys in document.selected_keys.items()
            if not document.is_locked(*key)
        }
        return bool(chosen) and self._organise("delete keys", lambda: document.delete_keys(chosen))

    def _add_channel_commands(self) -> None:
        """The graph editor's channel commands (Add Expression Channel, Convert to Keys,
        Rename, Delete) in the Channel menu, Add Channel in front of them in the channel
        list's right-click menu, and the editor's refusals in the status bar."""
        from app.views.graph_editor import GraphEditor

        editor = self.views.get("graph_editor")
        if not isinstance(editor, GraphEditor):
            return
        commands = editor.channel_actions
        self.channel_menu.addActions(commands)
        for action in commands:
            self.scene_actions[action.objectName()] = action
        context: QMenu = editor.channel_context_menu
        context.insertAction(context.actions()[0], self.scene_actions["add_channel"])
        editor.statusMessage.connect(lambda text: self.statusBar().showMessage(text, 8000))

    def add_channel(self, channel: str | None = None) -> bool:
        """Channel → Add Channel: a track for the active object (x, y, z, scale, bank, a
        camera's fov or a custom name), with one key at the current frame that leaves the pose
        as it is (0, 1 for scale, the camera's fov for fov: a keyed zoom)."""
        document = self._document
        active = document.selected_object
        if active is None:
            self.statusBar().showMessage("Cannot add a channel: select an object first", 8000)
            return False
        target = document.scene_object(active)
        have = target.channels
        camera = isinstance(target, Camera)
        if channel is None:
            built_in = ("x", "y", "z", "scale", "bank", *(("fov",) if camera else ()))
            offered = [c for c in built_in if c not in have]
            text, ok = QInputDialog.getItem(
                self, "Add channel", f"Channel of {active!r} (or type a name):", offered, 0, True
            )
            if not ok:
                return False
            channel = text.strip()
        if not channel or channel in have:
            reason = "a channel needs a name" if not channel else f"{active!r} has {channel!r}"
            self.statusBar().showMessage(f"Cannot add a channel: {reason}", 8000)
            return False
        chosen = channel
        value = target.fov if isinstance(target, Camera) and chosen == "fov" else None
        return self._organise(
            "add a channel",
            lambda: document.insert_key(active, chosen, document.current_frame, value),
        )

    def show_shortcuts(self) -> ShortcutsWindow:
        """Help → Keyboard Shortcuts: the searchable list of every shortcut."""
        titles = {spec.key: spec.title for spec in VIEWS}
        views: dict[QObject, str] = {
            view: titles[key] for key, view in self.views.items() if view is not None
        }
        window = getattr(self, "_shortcuts_window", None)
        if window is None:
            window = ShortcutsWindow(shortcut_rows(self, views), self)
            self._shortcuts_window = window
        window.show()
        window.activateWindow()
        return window

    # -- recent files ----------------------------------------------------------------------------

    def edit_preferences(self) -> bool:
        """Edit → Preferences…: True when the user changed and kept them."""
        dialog = PreferencesDialog(self.preferences, self)
        try:
            if dialog.exec() != PreferencesDialog.DialogCode.Accepted:
                return False
            self.apply_preferences(dialog.preferences())
            return True
        finally:
            dialog.deleteLater()

    def apply_preferences(self, preferences: Preferences) -> None:
        """Use and store these preferences (the undo limit from the next new or opened scene)."""
        self.preferences = preferences
        preferences.write(self._settings)
        self._document.set_undo_limit(preferences.undo_limit)
        if self.autosaver is not None:
            self.autosaver.set_preferences(preferences)

    def _read_recent(self) -> list[str]:
        if self._settings is None:
            return []
        value: Any = self._settings.value("recentFiles", [])
        if isinstance(value, str):
            value = [value]
        return [str(v) for v in (value or [])][:MAX_RECENT_FILES]

    @property
    def recent_files(self) -> list[str]:
        """Recently opened or saved files, newest first."""
        return list(self._recent)

    def _remember(self, path: str | Path) -> None:
        text = str(Path(path).resolve())
        self._recent = [text, *(p for p in self._recent if p != text)][:MAX_RECENT_FILES]
        if self._settings is not None:
            self._settings.setValue("recentFiles", self._recent)

    def _forget(self, path: str) -> None:
        self._recent = [p for p in self._recent if p != path]
        if self._settings is not None:
            self._settings.setValue("recentFiles", self._recent)

    def _fill_recent_menu(self) -> None:
        menu = self.recent_menu
        menu.clear()
        for number, path in enumerate(self._recent, start=1):
            label = f"&{number} {Path(path).name}" if number < 10 else Path(path).name
            action = menu.addAction(label)
            action.setToolTip(path)
            action.triggered.connect(lambda _checked=False, p=path: self._open_recent(p))
        if not self._recent:
            menu.addAction("(no recent files)").setEnabled(False)
        menu.addSeparator()
        clear = menu.addAction("&Clear Menu")
        clear.setEnabled(bool(self._recent))
        clear.triggered.connect(self._clear_recent)

    def _clear_recent(self) -> None:
        self._recent = []
        if self._settings is not None:
            self._settings.setValue("recentFiles", [])

    def _open_recent(self, path: str) -> None:
        if not self.open_path(path) and not Path(path).exists():
            self._forget(path)

    # -- files -----------------------------------------------------------------------------------

    def confirm_discard(self, doing: str) -> bool:
        """True when the document may be replaced or closed: unmodified, or the user saved it or
        chose to discard the changes (``doing`` ends the question: "closing", …)."""
        if not self._document.modified:
            return True
        buttons = QMessageBox.StandardButton
        answer = QMessageBox.question(
            self,
            "Unsaved changes",
            f"“{self.display_name}” has changes that are not saved.\nSave them before {doing}?",
            buttons.Save | buttons.Discard | buttons.Cancel,
            buttons.Save,
        )
        if answer == buttons.Save:
            return self.save()
        return answer == buttons.Discard

    def _error(self, title: str, lead: str, lines: Iterable[str]) -> None:
        lines = list(lines)
        if len(lines) > _MAX_PROBLEM_LINES:
            more = len(lines) - _MAX_PROBLEM_LINES
            lines = [*lines[:_MAX_PROBLEM_LINES], f"… and {more} more"]
        QMessageBox.critical(self, title, lead + "\n\n" + "\n".join(lines))

    def _select_first_object(self) -> None:
        document = self._document
        if document.selected_object is None:
            names = list(document.scene.objects)
            if names:
                document.set_selected_object(names[0])

    def show_open_error(self, path: str | Path, error: BaseException) -> None:
        """The dialog for a scene that could not be opened: one line per problem."""
        self._error(
            "Cannot open scene",
            f"“{Path(path).name}” could not be opened:",
            problem_lines(error),
        )

    def load(self, path: str | PathLike[str]) -> None:
        """Open the scene file at ``path`` without asking; a failure raises (OSError,
        ValueError — SceneFileError lists every problem) and leaves the document as it was."""
        self._document.open_file(Path(path))
        self._untitled_name = "Untitled"
        self._remember(Path(path))
        self._select_first_object()
        self._update_title()
        self.statusBar().showMessage(f"Opened {path}", 5000)

    def open_path(self, path: str | PathLike[str], *, ask: bool = True) -> bool:
        """Open the scene file at ``path`` (asking first about unsaved changes when ``ask``);
        on failure show why and leave the document as it was. True when opened — or, for a file
        of ``BACKGROUND_BYTES`` or more, when its background load started (``loading``)."""
        if ask and not self.confirm_discard("opening another file"):
            return False
        target = Path(path)
        try:
            big = target.is_file() and target.stat().st_size >= BACKGROUND_BYTES
        except OSError:
            big = False
        if big:
            return self._open_in_background(target)
        try:
            self.load(path)
        except (OSError, ValueError) as error:
            self.show_open_error(target, error)
            return False
        return True

    @property
    def loading(self) -> SceneLoad | None:
        """The background load in progress, or None."""
        return self._loading

    def _open_in_background(self, path: Path) -> bool:
        """Load a big file in another process with a progress dialog and Cancel; the document
        changes only when it has arrived."""
        if self._loading is not None:
            return False
        load = SceneLoad(path, self)
        dialog = QProgressDialog(f"Opening “{path.name}”…", "Cancel", 0, 0, self)
        dialog.setWindowTitle("Opening scene")
        dialog.setWindowModality(Qt.WindowModality.WindowModal)
        dialog.setMinimumDuration(300)
        load.progress.connect(lambda stage, _: dialog.setLabelText(f"{stage}: “{path.name}”"))
        dialog.canceled.connect(load.cancel)

        def done() -> None:
            self._loading = None
            dialog.reset()
            dialog.deleteLater()
            load.deleteLater()

        def arrived(scene: Scene) -> None:
            # The views take a big scene in two event-loop turns (the scene, then the first
            # object's curves), so the loop never stalls for both; the load ends after the second.
            dialog.reset()
            self._document.open_scene(scene, path)
            self._untitled_name = "Untitled"
            self._remember(path)
            self._update_title()
            next_turn(self, shown)

        def shown() -> None:
            done()
            self._select_first_object()
            self.statusBar().showMessage(f"Opened {path}", 5000)

        def refused(error: BaseException) -> None:
            done()
            self.show_open_error(path, error)

        def stopped() -> None:
            done()
            self.statusBar().showMessage(f"Opening {path.name} cancelled", 5000)

        load.finished.connect(arrived)
        load.failed.connect(refused)
        load.cancelled.connect(stopped)
        self._loading = load
        load.start()
        return True

    def open_dialog(self) -> bool:
        """File → Open: pick a scene file and open it."""
        if not self.confirm_discard("opening another file"):
            return False
        path, _ = QFileDialog.getOpenFileName(
            self, "Open scene", self._start_folder(), _SCENE_FILTER
        )
        return bool(path) and self.open_path(path, ask=False)

    def new_document(self) -> bool:
        """File → New: an empty scene (after asking about unsaved changes)."""
        if not self.confirm_discard("starting a new scene"):
            return False
        self._untitled_name = "Untitled"
        self._document.new_scene()
        self._update_title()
        return True

    def load_example(self) -> None:
        """The built-in example as a new, untitled scene (saving it asks for a file); a failure
        raises like ``load``."""
        from core.scene_io import load_scene

        scene: Scene = load_scene(EXAMPLE_SCENE)
        self._untitled_name = f"{EXAMPLE_SCENE.stem} (example)"
        self._document.new_scene(scene)
        self._select_first_object()
        self._update_title()

    def show_imported(self, scene: Scene, name: str) -> None:
        """An imported scene as a new, untitled document named after its file (saving asks
        where)."""
        self._untitled_name = f"{name} (imported)"
        self._document.new_scene(scene)
        self._select_first_object()
        self._update_title()

    def open_example(self, *, ask: bool = True) -> bool:
        """File → Open Example: ``load_example`` after asking about unsaved changes."""
        if ask and not self.confirm_discard("opening the example"):
            return False
        try:
            self.load_example()
        except (OSError, ValueError) as error:
            self.show_open_error(EXAMPLE_SCENE, error)
            return False
        return True

    def _start_folder(self) -> str:
        path = self._document.file_path
        if path is not None:
            return str(Path(path).parent)
        if self._recent:
            return str(Path(self._recent[0]).parent)
        return str(Path.home())

    def save(self) -> bool:
        """File → Save: to the document's file, or ask for one. True when saved."""
        path = self._document.file_path
        if path is None:
            return self.save_as()
        return self.save_to(path)

    def save_as(self) -> bool:
        """File → Save As: ask for a file (``.json`` added when missing) and save to it."""
        stem = EXAMPLE_SCENE.stem if self._untitled_name.endswith("(example)") else "untitled"
        suggested = str(Path(self._start_folder()) / f"{stem}.json")
        if self._document.file_path is not None:
            suggested = str(self._document.file_path)
        path, _ = QFileDialog.getSaveFileName(self, "Save scene as", suggested, _SCENE_FILTER)
        if not path:
            return False
        target = Path(path)
        if not target.suffix:
            target = target.with_suffix(".json")
        return self.save_to(target)

    def save_to(self, path: str | Path) -> bool:
        """Save to ``path``; a failure shows why and leaves the document modified."""
        try:
            self._document.save_file(Path(path))
        except (OSError, ValueError) as error:
            self._error(
                "Cannot save scene",
                f"The scene could not be saved to “{path}”:",
                problem_lines(error),
            )
            return False
        self._remember(path)
        self._update_title()
        self.statusBar().showMessage(f"Saved {path}", 5000)
        return True

    # -- window events ---------------------------------------------------------------------------

    def closeEvent(self, event: QCloseEvent) -> None:
        """Ask about unsaved changes; keep the layout for next time. A running script is
        stopped first, and the window closes once it has ended (``ScriptDock.stop_then``)."""
        stop_then = getattr(self.views.get("script"), "stop_then", None)
        if stop_then is not None and stop_then(self.close):
            event.ignore()
            self.statusBar().showMessage("Stopping the script: the editor closes once it ends")
            return
        if not self.confirm_discard("closing"):
            event.ignore()
            return
        if self.autosaver is not None:
            self.autosaver.discard()  # saved or discarded on purpose: nothing to recover
        self._save_layout()
        event.accept()

    # -- recovery --------------------------------------------------------------------------------

    def offer_recovery(self) -> bool:
        """At start-up: offer the work a crash left (``app.autosave``); True when recovered."""
        if self.autosaver is None:
            return False
        return offer_recovery(self, exclude=[self.autosaver.writer.path])

    def recovered(self, info: RecoveryInfo) -> None:
        """The document now holds recovered work: name the window after it."""
        self._untitled_name = info.title
        self._select_first_object()
        self._update_title()
        self.statusBar().showMessage(f"Recovered “{info.title}” with its undo history", 8000)

    def show_recovery_error(self, info: RecoveryInfo, error: BaseException) -> None:
        """Recovered work that cannot be read: say why (its folder stays, for a later try)."""
        self._error("Cannot recover", f"“{info.title}” could not be recovered:", [str(error)])

    def dragEnterEvent(self, event: QDragEnterEvent) -> None:
        """Accept a dragged scene file (.json)."""
        if _scene_files(event.mimeData()):
            event.acceptProposedAction()
        else:
            event.ignore()

    def dragMoveEvent(self, event: QDragMoveEvent) -> None:
        """Keep accepting a dragged scene file while it moves over the window."""
        if _scene_files(event.mimeData()):
            event.acceptProposedAction()
        else:
            event.ignore()

    def dropEvent(self, event: QDropEvent) -> None:
        """Open a dropped scene file (the first .json of the drop)."""
        files = _scene_files(event.mimeData())
        if not files:
            event.ignore()
            return
        event.acceptProposedAction()
        self.open_path(files[0])
