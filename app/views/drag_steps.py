"""The steps of a drag over one object edit: each total offset becomes an edit of the object.

An offset the model refuses (a ``ValueError``: two path points on one spot, …) keeps the last
offset it took, so the object stays where it last could be instead of jumping back to the press,
and the reason is reported once. Qt-free: the ``apply`` of the path view's and the ease profile's
``app.views.drag.Drag`` (whose ``offset`` is then the one asked, not the one kept).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from app.views.drag import Modifiers
from core.edits import ObjectEdit

__all__ = ["EditFn", "EditSteps"]

EditFn = Callable[[Any], ObjectEdit]
"""What a ``LiveEdit.apply`` of an object calls: edit the live object, return the record."""


class EditSteps:
    """A ``Drag`` apply: ``make(dx, dy, modifiers)`` gives the edit of the object for an offset."""

    def __init__(
        self,
        make: Callable[[float, float, Modifiers], EditFn],
        report: Callable[[str], None] | None = None,
    ) -> None:
        """report(message): told when a step is refused (the model's reason) and, with "", when
        the steps are taken again."""
        self._make = make
        self._report = report
        self._last: tuple[float, float, Modifiers] | None = None
        self._refused = ""

    @property
    def refused(self) -> str:
        """Why the last step was refused ("" if it was taken)."""
        return self._refused

    def __call__(self, edit: Any, dx: float, dy: float, modifiers: Modifiers) -> bool:
        """Apply the offset (or keep the last one taken); False when the edit has ended."""
        try:
            applied = edit.apply(self._make(dx, dy, modifiers))
        except ValueError as error:
            self._say(str(error))
            if self._last is None:  # nothing taken yet: the before-state is back
                return bool(edit.active)
            return bool(edit.apply(self._make(*self._last)))
        self._last = (dx, dy, modifiers)
        self._say("")
        return bool(applied)

    def _say(self, message: str) -> None:
        if message != self._refused:
            self._refused = message
            if self._report is not None:
                self._report(message)
