"""The ease profile (``EaseView``): the selected object's distance-time curve above its speed.

``view`` wires it; ``model`` (Qt-free) holds the presets, sampling and the speed axis's rule,
``items`` draws it, ``gestures`` (Qt-free) holds the rules of its drags, ``actions`` its keys and
menu. ``EaseView`` is imported on first use, so the Qt-free modules load without Qt.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from app.views.ease_view.view import EaseView

__all__ = ["EaseView"]


def __getattr__(name: str) -> Any:
    if name == "EaseView":
        from app.views.ease_view.view import EaseView

        return EaseView
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
