"""Tables of kinds: how a codec declares the kinds of a tagged value (a timing's "kind", an
orientation's "mode", a path's "kind") once, for reading and writing alike.

A ``Kind`` says what one kind is in the file (its tag, required and optional fields) and in the
model (the class it reads into, which objects it writes), with one read and one write function.
A ``KindTable`` does the rest the same way for every family: the object check, the tag, the
field check, building the model object (its ValueError as a problem at the value's path), and
choosing the kind that writes an object.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from core.scene_io.checks import Problems, Reader, Where, choices, show

__all__ = ["Build", "Kind", "KindTable"]


@dataclass(frozen=True)
class Build:
    """What a kind's read function found: ``factory(*args, **kwargs)`` builds the model object
    (only if no problem was found since the table started on the value)."""

    factory: Callable[..., Any]
    args: tuple[Any, ...] = ()
    kwargs: Mapping[str, Any] = field(default_factory=dict)
    at: Where | None = None
    """Where a ValueError of the factory is reported (default: the value's own path)."""


ReadFunction = Callable[[Reader, Mapping[str, Any], Where, Any], "Build | None"]
"""read(reader, data, where, context): check the kind's fields, return what builds it."""
WriteFunction = Callable[[Any, Problems, Where, Any], "dict[str, Any] | None"]
"""write(value, problems, where, context): the kind's fields (tag left out), None if it failed."""


@dataclass(frozen=True)
class Kind:
    """One kind of a family: its tag value, model class, fields and read/write functions.

    ``writes`` picks the objects this kind writes when several kinds share a model class (the
    ease presets of ``EaseTiming``); by default every instance of ``model``.
    """

    name: str
    model: type
    required: tuple[str, ...]
    read: ReadFunction
    write: WriteFunction
    optional: tuple[str, ...] = ()
    writes: Callable[[Any], bool] | None = None

    def claims(self, value: Any) -> bool:
        """Whether this kind writes value."""
        return self.writes(value) if self.writes is not None else isinstance(value, self.model)


def _article(word: str) -> str:
    return "an" if word[:1] in "AEIOU" else "a"


class KindTable:
    """The kinds of one family, in file order, read and written through their ``Kind``.

    tag: the field naming the kind ("kind", "mode"); what: how messages name it ("timing
    kind"); noun: what a message expects ("a timing object"); shared: optional fields every kind
    may have (an orientation's "bank"), read and written by the codec itself.
    """

    def __init__(
        self, tag: str, what: str, noun: str, kinds: Sequence[Kind], shared: tuple[str, ...] = ()
    ) -> None:
        self.tag = tag
        self.what = what
        self.noun = noun
        self.kinds = {kind.name: kind for kind in kinds}
        self.names = tuple(self.kinds)
        self.shared = shared
        models = list(dict.fromkeys(kind.model.__name__ for kind in kinds))
        listed = ", ".join(models[:-1]) + f" or {models[-1]}" if len(models) > 1 else models[0]
        self.storable = f"{_article(listed)} {listed}"

    def read(self, reader: Reader, data: Any, where: Where, context: Any = None) -> Any:
        """The model object for data, or None with every problem recorded."""
        if not isinstance(data, Mapping):
            reader.problem(where, f"expected {self.noun}, got {show(data)}")
            return None
        if self.tag not in data:
            reader.problem(
                (*where, self.tag), f"required field missing (one of {choices(self.names)})"
            )
            return None
        name = reader.choice(data[self.tag], (*where, self.tag), self.names, self.what)
        if name is None:
            return None
        kind = self.kinds[name]
        before = reader.count
        reader.fields(data, where, (self.tag, *kind.required), (*kind.optional, *self.shared))
        found = kind.read(reader, data, where, context)
        if found is None or reader.count != before:
            return None
        at = where if found.at is None else found.at
        return reader.build(at, found.factory, *found.args, **found.kwargs)

    def kind_of(self, value: Any) -> Kind | None:
        """The kind that writes value, or None."""
        return next((kind for kind in self.kinds.values() if kind.claims(value)), None)

    def write(
        self, value: Any, problems: Problems, where: Where, context: Any = None
    ) -> dict[str, Any] | None:
        """The file form of value, ``{tag: kind, fields…}``, or None with the problem recorded."""
        kind = self.kind_of(value)
        if kind is None:
            noun = self.what.split()[0]
            problems.problem(
                where,
                f"cannot store a {type(value).__name__} {noun} (expected {self.storable})",
            )
            return None
        fields = kind.write(value, problems, where, context)
        return None if fields is None else {self.tag: kind.name, **fields}
