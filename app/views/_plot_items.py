"""The old name of ``app.views.plot_items``, kept only while the graph editor imports from it."""

from app.views.plot_items import skip_hover_while_dragging

__all__ = ["skip_hover_while_dragging"]
