"""The inspector's "Channels" section: the selected object's scale, bank, a camera's fov and
every other keyed float channel (custom ones, morph, visible) at the current frame, to type.

A typed value goes through ``Document.set_channel_value``: with auto-key on it is keyed at the
current frame; off, on a channel with keys, it is an unkeyed value (the field orange, the
viewport drawing the unkeyed scale, bank or zoom) until Insert Key keys it or the frame changes
or it is reverted; a channel without keys gets a one-key track. x, y and z are the Object
section's place fields; expression channels are the Expression section's.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from PySide6.QtCore import QSignalBlocker
from PySide6.QtWidgets import QFormLayout, QGroupBox, QWidget

from app.views import gizmo
from app.views.elided import message_label
from app.views.number_field import NumberField, inspector_field
from core.scene import BANK_CHANNEL, FOV_CHANNEL, POSITION_CHANNELS, SCALE_CHANNEL, Camera

if TYPE_CHECKING:
    from app.document import Document

__all__ = ["ChannelSection"]

_LIMIT = 1e9
_TIPS = {
    SCALE_CHANNEL: "scale: the uniform scale's multiplier at the current frame",
    BANK_CHANNEL: "bank: degrees about the forward axis at the current frame",
    FOV_CHANNEL: "fov: the camera's field of view (degrees) at the current frame, a keyed zoom",
}
_HOW = (
    " (Enter applies): keyed there with auto-key on; off, a keyed channel shows the value "
    "unkeyed (orange) until I keys it or the frame changes; a channel without keys gets one"
    "\nTakes arithmetic (2*3, 1e6) and changes (+=5, -=5, *=2)"
)


def shown_channels(obj: Any) -> tuple[str, ...]:
    """The channels the section shows for obj: scale, bank (and fov for a camera), then its
    other keyed channels in their order; never x/y/z or an expression channel."""
    builtin = (SCALE_CHANNEL, BANK_CHANNEL, *((FOV_CHANNEL,) if isinstance(obj, Camera) else ()))
    keyed = [c for c in obj.tracks if c not in POSITION_CHANNELS and c not in builtin]
    return tuple(c for c in (*builtin, *keyed) if c not in obj.expressions)


class ChannelSection(QGroupBox):
    """A number field per float channel of the selected object (module doc)."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__("Channels", parent)
        self._document = document
        self._form = QFormLayout(self)
        self._form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        self.fields: dict[str, NumberField] = {}
        """The field of each shown channel, by channel name."""
        self._shown: tuple[str, ...] | None = None  # the channels the fields are for
        self._shown_object: str | None = None
        self._dirty = True
        self.message_label = message_label()
        self._form.addRow(self.message_label)
        for signal in (
            document.sceneReplaced,
            document.selectionChanged,
            document.changed,
            document.currentFrameChanged,
            document.pendingChanged,
            document.autoKeyChanged,
        ):
            signal.connect(self.refresh)
        self.refresh()

    def refresh(self, *_: Any) -> None:
        """Show the selected object's channel values now (later, if hidden)."""
        if not self.isVisible():
            self._dirty = True
            return
        self._dirty = False
        obj = self._document.active_node()
        channels = () if obj is None else shown_channels(obj)
        rebuilt = channels != self._shown  # another object's scale and bank keep their fields
        if rebuilt:
            self._rebuild(channels)
            self._shown = channels
        name = None if obj is None else obj.name
        if rebuilt or name != self._shown_object:
            self._shown_object = name
            self.message_label.hide()
        self.setEnabled(obj is not None)
        if obj is None:
            return
        pending = self._document.pending
        for channel, field in self.fields.items():
            value = self._document.channel_value(obj.name, channel)
            if field.value() != round(value, field.decimals()):
                with QSignalBlocker(field):
                    field.setValue(value)
            unkeyed = (obj.name, channel) in pending
            sheet = f"background: {gizmo.UNKEYED_COLOR}; color: black;" if unkeyed else ""
            if field.styleSheet() != sheet:  # (a new sheet restyles and lays the column out)
                field.setStyleSheet(sheet)
            field.setProperty("unkeyed", unkeyed)

    def showEvent(self, event: Any) -> None:
        """Catch up with what changed while hidden."""
        super().showEvent(event)
        if self._dirty:
            self.refresh()

    def _rebuild(self, channels: tuple[str, ...]) -> None:
        for field in self.fields.values():
            self._form.removeRow(field)
        self.fields = {}
        for row, channel in enumerate(channels):
            tip = _TIPS.get(channel, f"{channel} at the current frame")
            field = inspector_field(tip, 4, (-_LIMIT, _LIMIT), typing_tip=_HOW)
            field.valueChanged.connect(lambda value, c=channel: self._on_value(c, value))
            self._form.insertRow(row, channel, field)
            self.fields[channel] = field

    def _on_value(self, channel: str, value: float) -> None:
        """A typed value: through the Document (keyed, unkeyed or a new one-key track)."""
        obj = self._document.active_node()
        if obj is None or channel not in self.fields:
            return
        field = self.fields[channel]
        if abs(value - self._document.channel_value(obj.name, channel)) < 0.5 * 10.0 ** (
            -field.decimals()
        ):
            return
        try:
            self._document.set_channel_value(obj.name, channel, value)
        except ValueError as error:
            self.message_label.setText(str(error))
            self.message_label.show()
        else:
            self.message_label.hide()
        self.refresh()
