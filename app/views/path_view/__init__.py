"""The path view (``PathView``): the selected object's motion path with a tick at every frame.

``view`` wires it; ``geometry`` (Qt-free) computes what is drawn, ``items`` draws it, ``gestures``
(Qt-free) holds the rules of its drags, insertion and deletion, ``actions`` its keys and menu.
``PathView`` is imported on first use, so the Qt-free modules load without Qt.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from app.views.path_view.view import PathView

__all__ = ["PathView"]


def __getattr__(name: str) -> Any:
    if name == "PathView":
        from app.views.path_view.view import PathView

        return PathView
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
