"""The shape view (a dock): draw key shapes, move and insert points, set shape hints, and see
the in-between at the current frame over onion skins of the keys."""

from app.views.shape_view.view import ShapeView

__all__ = ["ShapeView"]
