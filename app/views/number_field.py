"""NumberField: the one number entry of the editor (the inspector's fields, the timeline's frames).

It takes what an animator types: a number (``-12.5``, ``1e6``), arithmetic on numbers
(``2*3``, ``(1+2)/4``, ``sqrt(2)``, ``pi/2``) and a change of the value shown (``+=5``, ``-=5``,
``*=2``, ``/=2``); no units. The text is parsed by the expression language's safe parser
(``core.expressions.parse``: a whitelist, never ``eval``) and must fold to one constant. Anything
else — a name such as ``frame``, a value out of range, not finite, an empty field — is refused
visibly: the field turns red, its tooltip gives the reason, and the text stays as typed (never
silently altered) until corrected or Esc puts the value back. A value is taken on Enter or when
the field loses focus, and reported by ``valueChanged`` (only for a typed value; ``setValue``
is silent: the document already knows it). Up and Down step by ``singleStep``.
"""

from __future__ import annotations

import math

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QLineEdit, QWidget

from app import theme
from core.expressions import ExpressionError, parse

__all__ = ["RELATIVE_OPERATORS", "NumberField", "evaluate_number"]

RELATIVE_OPERATORS = ("+=", "-=", "*=", "/=")
"""Prefixes that change the value shown instead of replacing it."""


def evaluate_number(text: str, current: float = 0.0) -> float:
    """The number ``text`` stands for (module doc); ``current`` is the value a relative entry
    (``+=5``) changes. Raises ValueError with the reason for anything else."""
    body = text.strip()
    operator = next((op for op in RELATIVE_OPERATORS if body.startswith(op)), None)
    if operator is not None:
        body = body[len(operator) :]
    elif body.startswith("+"):
        body = body[1:]  # +5 is 5 (the expression language has no unary plus)
    if not body.strip():
        raise ValueError("type a number (1e6, 2*3, -12.5 or +=5)")
    try:
        expression = parse(body)
    except ExpressionError as error:
        raise ValueError(f"not a number: {error}") from None
    value = expression.constant
    if value is None:
        raise ValueError("only numbers and arithmetic on them (no names such as frame)")
    value = float(value)
    if operator == "+=":
        value = current + value
    elif operator == "-=":
        value = current - value
    elif operator == "*=":
        value = current * value
    elif operator == "/=":
        if value == 0.0:
            raise ValueError("cannot divide by 0")
        value = current / value
    if not math.isfinite(value):
        raise ValueError(f"the result is not a finite number ({value})")
    return value


TYPING_TIP = "\nTakes arithmetic (2*3, 1e6) and changes (+=5, -=5, *=2)"
"""Appended to a number field's tooltip: what it takes besides a plain number."""
FIELD_MIN_WIDTH = 40
"""Pixels a number field may shrink to: side columns stay narrow and the graph editor wide."""


class NumberField(QLineEdit):
    """A number entry that takes arithmetic and relative changes (module doc)."""

    valueChanged = Signal(float)
    """A typed value was taken (Enter, focus out or a step)."""

    def __init__(self, tooltip: str = "", parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._value = 0.0
        self._minimum = -1e9
        self._maximum = 1e9
        self._decimals = 3
        self._step = 1.0
        self._trim = False
        self._special = ""
        self._styled = False  # whether the refusal's red sheet is on
        self._tip = tooltip
        self._error = ""
        self.setToolTip(tooltip)
        self.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        self.editingFinished.connect(self._commit)
        self.textEdited.connect(self._edited)
        self._show()

    # -- the spin-box-like interface the views use ----------------------------------------------

    def value(self) -> float:
        """The value taken last (typed or set)."""
        return self._value

    def setValue(self, value: float) -> None:
        """Show ``value`` (clamped to the range) without emitting ``valueChanged``."""
        self._value = min(max(float(value), self._minimum), self._maximum)
        self._set_error("")
        self._show()

    def setRange(self, minimum: float, maximum: float) -> None:
        """The values the field takes; a typed value outside them is refused."""
        if not minimum <= maximum:
            raise ValueError(f"range: expected minimum <= maximum, got {minimum}, {maximum}")
        self._minimum, self._maximum = float(minimum), float(maximum)

    def decimals(self) -> int:
        """Decimals shown (values are kept whole)."""
        return self._decimals

    def setDecimals(self, decimals: int) -> None:
        """Show ``decimals`` digits after the point."""
        self._decimals = int(decimals)
        self._show()

    def setSingleStep(self, step: float) -> None:
        """What Up and Down add or take away."""
        self._step = float(step)

    def set_trim_zeros(self, on: bool) -> None:
        """Show 12 instead of 12.000 (a frame)."""
        self._trim = bool(on)
        self._show()

    def setSpecialValueText(self, text: str) -> None:
        """Show ``text`` for the minimum value (e.g. "none" for a far clip of 0), and take it
        typed back as the minimum, as a spin box does."""
        self._special = str(text)
        self._show()

    def lineEdit(self) -> NumberField:
        """The field itself (it is the line edit; spin boxes have one inside)."""
        return self

    def clear_value(self) -> None:
        """Show nothing (no value to edit: the field is disabled); the next ``setValue`` shows
        its value whatever it is."""
        self._value = math.nan
        self._set_error("")
        self.setText("")

    def set_quietly(self, value: float) -> None:
        """Show value without emitting valueChanged (the timeline's name for ``setValue``)."""
        self.setValue(value)

    @property
    def error(self) -> str:
        """Why the text typed is refused ("" when it is not)."""
        return self._error

    def text_for(self, value: float) -> str:
        """How a value is shown."""
        if self._special and value == self._minimum:
            return self._special
        text = f"{value:.{self._decimals}f}"
        if self._trim and "." in text:
            text = text.rstrip("0").rstrip(".")
        return "0" if text in ("-0", "") else text

    # -- typing -----------------------------------------------------------------------------------

    def _show(self) -> None:
        self.setText(self.text_for(self._value))

    def _edited(self, _text: str) -> None:
        if self._error:
            self._set_error("")  # typing again: judged on Enter

    def _set_error(self, reason: str) -> None:
        if reason == self._error == "" and not self._styled:
            return  # nothing to undo: setting the sheet again would restyle the field
        self._error = reason
        self._styled = bool(reason)
        if reason:
            self.setStyleSheet(
                f"QLineEdit {{ border: 1px solid {theme.X_COLOR}; background: #3a2020; }}"
            )
            self.setToolTip(f"Refused: {reason}" + (f"\n{self._tip}" if self._tip else ""))
        else:
            self.setStyleSheet("")
            self.setToolTip(self._tip)

    def take_text(self) -> bool:
        """Judge the text typed: take its value (True, ``valueChanged`` if it changed the value)
        or refuse it, showing why (False)."""
        text = self.text()
        if text == self.text_for(self._value):
            self._set_error("")
            return True
        try:
            special = self._special and text.strip().lower() == self._special.lower()
            value = self._minimum if special else evaluate_number(text, self._value)
        except ValueError as error:
            self._set_error(str(error))
            return False
        if not self._minimum <= value <= self._maximum:
            self._set_error(f"{value:g} is out of range ({self._minimum:g} to {self._maximum:g})")
            return False
        self._set_error("")
        changed = value != self._value
        self._value = value
        self._show()
        if changed:
            self.valueChanged.emit(value)
        return True

    def _commit(self) -> None:
        self.take_text()

    def _step_by(self, steps: int) -> None:
        value = min(max(self._value + steps * self._step, self._minimum), self._maximum)
        if value != self._value:
            self._value = value
            self._set_error("")
            self._show()
            self.valueChanged.emit(value)

    def keyPressEvent(self, event: QKeyEvent) -> None:
        """Esc puts the value back; Up and Down step it."""
        key = event.key()
        if key == Qt.Key.Key_Escape:
            self._set_error("")
            self._show()
            event.accept()
        elif key in (Qt.Key.Key_Up, Qt.Key.Key_Down):
            self._step_by(1 if key == Qt.Key.Key_Up else -1)
            event.accept()
        else:
            super().keyPressEvent(event)


def inspector_field(
    tooltip: str,
    decimals: int = 3,
    limits: tuple[float, float] = (-1e9, 1e9),
    trim: bool = False,
    typing_tip: str = TYPING_TIP,
) -> NumberField:
    """A side-panel number field: the range, the decimals, trailing zeros trimmed or not, the
    typing hint after the tooltip, and shrinkable to ``FIELD_MIN_WIDTH`` (one recipe for the
    inspector's sections)."""
    field = NumberField(tooltip + typing_tip)
    field.setRange(*limits)
    field.setDecimals(decimals)
    if trim:
        field.set_trim_zeros(True)
    field.setMinimumWidth(FIELD_MIN_WIDTH)
    return field
