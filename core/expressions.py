"""Expressions: the small, safe language of expression channels (an avar as a function of time
and of other avars), parsed once and evaluated over numpy arrays of frames.

An expression is Python's expression syntax cut down to a whitelist (``ast`` parses it; nothing is
ever compiled, ``eval``-ed or executed): numbers, ``+ - * / % **``, unary minus, parentheses,
comparisons (``< <= > >= == !=``, chains as in Python; true is 1, false 0), ``a if c else b``
(c true when non-zero), the functions of ``FUNCTIONS``, the constants ``pi`` and ``e``, the
variables ``frame``, ``time`` (seconds: frame / fps) and ``fps``, and channel paths
``OBJECT.CHANNEL`` (``ball.y``) and ``OBJECT.world.x|y|z`` (read-only world position). Precedence
is Python's (``-2**2`` is −4; ``**`` is right-associative). Everything is float64; ``%`` is the
floored modulo (Python's and numpy's), angles are radians.

Refused at parse (``parse``), with an ``ExpressionError`` giving the 1-based column (a character
of the text) and the reason: anything outside the whitelist (attribute access other than a
channel path, subscripts, strings, lambdas, comprehensions, keywords arguments, ``and``/``or``,
unknown names or functions, a wrong number of arguments), a text longer than ``MAX_LENGTH``
characters or nested deeper than ``MAX_DEPTH``, and a constant exponent whose magnitude exceeds
``MAX_EXPONENT`` (so ``9**9**9**9`` is refused, never computed). Constant sub-expressions are
folded at parse. Evaluation (``Expression.evaluate``) is one numpy operation per node over all
frames; it never raises for arithmetic (a division by zero gives inf, ``sqrt(-1)`` NaN): the
scene checks that a channel's values are finite.

``noise(x)`` is Perlin's improved gradient noise in one dimension: at each whole number i a slope
g(i) in [−1, 1] from a 32-bit integer hash of i (Wellons' "lowbias32"), and between i and i + 1
the blend of the two lines g(i)·(x − i) and g(i+1)·(x − i − 1) by the quintic fade
6t⁵ − 15t⁴ + 10t³; doubled so values lie in [−1, 1]. It is deterministic (the same everywhere,
no seed), 0 at whole numbers, twice continuously differentiable, and not periodic.
"""

from __future__ import annotations

import ast
import keyword
import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "CONSTANTS",
    "FUNCTIONS",
    "MAX_DEPTH",
    "MAX_EXPONENT",
    "MAX_LENGTH",
    "VARIABLES",
    "WORLD_AXES",
    "Expression",
    "ExpressionError",
    "Reference",
    "connection_text",
    "noise",
    "parse",
    "with_object_renamed",
]

FloatArray = NDArray[np.float64]
Value = FloatArray | float

MAX_LENGTH = 1000
"""The longest expression text, in characters."""
MAX_DEPTH = 64
"""The deepest nesting of operations an expression may have."""
MAX_EXPONENT = 64.0
"""The largest |exponent| of a constant exponent (``x ** 3`` yes, ``x ** 1e6`` no)."""
WORLD_AXES = ("x", "y", "z")
"""The read-only world values of an object: ``OBJECT.world.x`` …"""
CONSTANTS: Mapping[str, float] = {"pi": math.pi, "e": math.e}
"""The named constants."""
VARIABLES = ("frame", "time", "fps")
"""The variables: the frame, the time in seconds (frame / fps) and the frames per second."""


class ExpressionError(ValueError):
    """An expression that cannot be parsed or evaluated: the 1-based column in its text (None
    when the whole text is meant) and the reason; ``str`` is ``column C: reason``."""

    def __init__(self, reason: str, column: int | None = None) -> None:
        self.reason = reason
        self.column = column
        super().__init__(reason if column is None else f"column {column}: {reason}")


@dataclass(frozen=True)
class Reference:
    """A channel path in an expression: ``OBJECT.CHANNEL``, or ``OBJECT.world.AXIS`` (world)."""

    object: str
    channel: str
    world: bool = False
    column: int = 1

    @property
    def path(self) -> str:
        """The path as written: ``ball.y`` or ``ball.world.x``."""
        middle = ".world." if self.world else "."
        return f"{self.object}{middle}{self.channel}"


# -- noise ------------------------------------------------------------------------------------


def _hash32(i: NDArray[np.int64]) -> NDArray[np.uint32]:
    """Wellons' lowbias32 integer hash of the low 32 bits of i."""
    x = np.atleast_1d(i).astype(np.uint32)  # wraps modulo 2**32, as the hash wants
    with np.errstate(over="ignore"):
        x ^= x >> np.uint32(16)
        x *= np.uint32(0x7FEB352D)
        x ^= x >> np.uint32(15)
        x *= np.uint32(0x846CA68B)
        x ^= x >> np.uint32(16)
    return x.reshape(np.shape(i))


def _slope(i: NDArray[np.int64]) -> FloatArray:
    """The gradient at lattice points i: the hash mapped onto [−1, 1]."""
    return _hash32(i).astype(np.float64) * (2.0 / 4294967295.0) - 1.0


def noise(x: ArrayLike) -> FloatArray:
    """Deterministic smooth 1-D gradient noise in [−1, 1] (module doc), elementwise."""
    t = np.asarray(x, dtype=np.float64)
    base = np.floor(t)
    f = t - base
    i = np.nan_to_num(base, nan=0.0, posinf=0.0, neginf=0.0).astype(np.int64)
    left = _slope(i) * f
    right = _slope(i + 1) * (f - 1.0)
    fade = f * f * f * (f * (f * 6.0 - 15.0) + 10.0)
    out: FloatArray = 2.0 * (left + fade * (right - left))
    return np.where(np.isfinite(t), out, np.nan)


# -- functions --------------------------------------------------------------------------------


def _min(*args: Value) -> Value:
    out = args[0]
    for a in args[1:]:
        out = np.minimum(out, a)
    return out


def _max(*args: Value) -> Value:
    out = args[0]
    for a in args[1:]:
        out = np.maximum(out, a)
    return out


def _clamp(x: Value, low: Value, high: Value) -> Value:
    return np.minimum(np.maximum(x, low), high)


def _lerp(a: Value, b: Value, t: Value) -> Value:
    return a + (b - a) * t


def _smoothstep(edge0: Value, edge1: Value, x: Value) -> Value:
    """GLSL's smoothstep; equal edges make a step at the edge (0 below, 1 from it on)."""
    width = np.subtract(edge1, edge0)
    safe = np.where(width == 0.0, 1.0, width)
    t = np.clip((np.subtract(x, edge0)) / safe, 0.0, 1.0)
    smooth = t * t * (3.0 - 2.0 * t)
    return np.where(width == 0.0, np.where(np.greater_equal(x, edge0), 1.0, 0.0), smooth)


@dataclass(frozen=True)
class _Function:
    call: Callable[..., Any]
    arity: tuple[int, int]  # (fewest, most) arguments
    signature: str


FUNCTIONS: Mapping[str, _Function] = {
    "sin": _Function(np.sin, (1, 1), "sin(x)"),
    "cos": _Function(np.cos, (1, 1), "cos(x)"),
    "tan": _Function(np.tan, (1, 1), "tan(x)"),
    "asin": _Function(np.arcsin, (1, 1), "asin(x)"),
    "acos": _Function(np.arccos, (1, 1), "acos(x)"),
    "atan": _Function(np.arctan, (1, 1), "atan(x)"),
    "atan2": _Function(np.arctan2, (2, 2), "atan2(y, x)"),
    "sqrt": _Function(np.sqrt, (1, 1), "sqrt(x)"),
    "exp": _Function(np.exp, (1, 1), "exp(x)"),
    "log": _Function(np.log, (1, 1), "log(x)"),
    "abs": _Function(np.abs, (1, 1), "abs(x)"),
    "min": _Function(_min, (2, 64), "min(a, b, …)"),
    "max": _Function(_max, (2, 64), "max(a, b, …)"),
    "clamp": _Function(_clamp, (3, 3), "clamp(x, low, high)"),
    "floor": _Function(np.floor, (1, 1), "floor(x)"),
    "ceil": _Function(np.ceil, (1, 1), "ceil(x)"),
    "round": _Function(np.round, (1, 1), "round(x)"),
    "lerp": _Function(_lerp, (3, 3), "lerp(a, b, t)"),
    "smoothstep": _Function(_smoothstep, (3, 3), "smoothstep(edge0, edge1, x)"),
    "noise": _Function(noise, (1, 1), "noise(x)"),
}
"""Name → function (radians; ``round`` halves to even as Python's; ``min``/``max`` of two or
more values; ``clamp(x, low, high)``; ``lerp(a, b, t) = a + (b − a)·t``; ``smoothstep`` as
GLSL's; ``noise`` as ``noise`` here)."""

_BINARY: Mapping[type, Callable[[Any, Any], Any]] = {
    ast.Add: np.add,
    ast.Sub: np.subtract,
    ast.Mult: np.multiply,
    ast.Div: np.true_divide,
    ast.Mod: np.mod,
    ast.Pow: np.power,
}
_COMPARE: Mapping[type, Callable[[Any, Any], Any]] = {
    ast.Lt: np.less,
    ast.LtE: np.less_equal,
    ast.Gt: np.greater,
    ast.GtE: np.greater_equal,
    ast.Eq: np.equal,
    ast.NotEq: np.not_equal,
}
_SPELLED = {
    ast.Add: "+",
    ast.Sub: "-",
    ast.Mult: "*",
    ast.Div: "/",
    ast.Mod: "%",
    ast.Pow: "**",
    ast.FloorDiv: "//",
    ast.MatMult: "@",
    ast.BitAnd: "&",
    ast.BitOr: "|",
    ast.BitXor: "^",
    ast.LShift: "<<",
    ast.RShift: ">>",
    ast.Invert: "~",
    ast.Not: "not",
    ast.UAdd: "unary +",
    ast.And: "and",
    ast.Or: "or",
    ast.Is: "is",
    ast.IsNot: "is not",
    ast.In: "in",
    ast.NotIn: "not in",
}
_NODE_NAMES = {
    ast.Lambda: "a lambda",
    ast.ListComp: "a comprehension",
    ast.SetComp: "a comprehension",
    ast.DictComp: "a comprehension",
    ast.GeneratorExp: "a comprehension",
    ast.Subscript: "indexing",
    ast.Starred: "unpacking",
    ast.Tuple: "a tuple",
    ast.List: "a list",
    ast.Dict: "a dict",
    ast.Set: "a set",
    ast.NamedExpr: "an assignment (:=)",
    ast.JoinedStr: "a string",
    ast.Await: "await",
    ast.Yield: "yield",
    ast.YieldFrom: "yield",
    ast.Slice: "a slice",
}


# -- the evaluator's nodes --------------------------------------------------------------------


class _Context:
    """What one evaluation reads: the frames (N,), fps, and channel values by reference."""

    __slots__ = ("fps", "frames", "lookup")

    def __init__(
        self, frames: FloatArray, fps: float, lookup: Callable[[Reference], ArrayLike]
    ) -> None:
        self.frames = frames
        self.fps = fps
        self.lookup = lookup


class _Node(ABC):
    """A node of the evaluator; ``constant`` is its value when it reads no variable."""

    constant: float | None = None

    @abstractmethod
    def run(self, context: _Context) -> Value:
        """The node's values at the context's frames."""


class _Constant(_Node):
    def __init__(self, value: float) -> None:
        self.constant = value

    def run(self, context: _Context) -> Value:
        return self.constant  # type: ignore[return-value]


class _Variable(_Node):
    def __init__(self, name: str) -> None:
        self.name = name

    def run(self, context: _Context) -> Value:
        if self.name == "frame":
            return context.frames
        if self.name == "time":
            return context.frames / context.fps
        return context.fps


class _Channel(_Node):
    def __init__(self, reference: Reference) -> None:
        self.reference = reference

    def run(self, context: _Context) -> Value:
        values = np.asarray(context.lookup(self.reference), dtype=np.float64)
        if values.shape != context.frames.shape:
            raise ExpressionError(
                f"{self.reference.path} gave {values.shape} values for "
                f"{context.frames.shape[0]} frames",
                self.reference.column,
            )
        return values


class _Apply(_Node):
    """A function, operator or comparison applied to its operands."""

    def __init__(self, call: Callable[..., Any], operands: list[_Node]) -> None:
        self.call = call
        self.operands = operands

    def run(self, context: _Context) -> Value:
        return self.call(*(node.run(context) for node in self.operands))  # type: ignore[no-any-return]


class _Chain(_Node):
    """A chain of comparisons ``a < b <= c``: 1 where every link holds, else 0."""

    def __init__(self, first: _Node, links: list[tuple[Callable[[Any, Any], Any], _Node]]) -> None:
        self.first = first
        self.links = links

    def run(self, context: _Context) -> Value:
        left = self.first.run(context)
        holds: Any = True
        for compare, node in self.links:
            right = node.run(context)
            holds = np.logical_and(holds, compare(left, right))
            left = right
        return np.where(holds, 1.0, 0.0)


class _Choose(_Node):
    """``a if c else b`` elementwise (both sides are evaluated; c true when non-zero)."""

    def __init__(self, test: _Node, body: _Node, orelse: _Node) -> None:
        self.test, self.body, self.orelse = test, body, orelse

    def run(self, context: _Context) -> Value:
        test = self.test.run(context)
        return np.where(np.not_equal(test, 0.0), self.body.run(context), self.orelse.run(context))


# -- parsing ----------------------------------------------------------------------------------


class _Parser:
    """Turns the ``ast`` of the text into evaluator nodes, refusing everything not whitelisted."""

    def __init__(self, text: str, shift: int = 0) -> None:
        self.text = text
        self.shift = shift
        self.lines = text.split("\n")
        self.references: list[Reference] = []

    def column(self, node: ast.AST) -> int:
        """The 1-based character position of node in the whole text (ast counts UTF-8 bytes)."""
        line = getattr(node, "lineno", 1)
        offset = getattr(node, "col_offset", 0)
        before = sum(len(text) + 1 for text in self.lines[: line - 1])
        within = self.lines[line - 1].encode("utf-8")[:offset].decode("utf-8", "replace")
        return self.shift + before + len(within) + 1

    def fail(self, node: ast.AST, reason: str) -> ExpressionError:
        return ExpressionError(reason, self.column(node))

    def build(self, node: ast.AST, depth: int = 0) -> _Node:
        if depth > MAX_DEPTH:
            raise self.fail(node, f"nested too deeply (at most {MAX_DEPTH} levels)")
        method = getattr(self, f"_{type(node).__name__}", None)
        if method is None:
            what = _NODE_NAMES.get(type(node), f"{type(node).__name__}")
            raise self.fail(node, f"{what} is not part of the expression language")
        result: _Node = method(node, depth + 1)
        return result

    def _Constant(self, node: ast.Constant, depth: int) -> _Node:
        value = node.value
        if isinstance(value, bool) or not isinstance(value, int | float):
            shown = "a string" if isinstance(value, str | bytes) else repr(value)
            raise self.fail(node, f"{shown} is not a number")
        try:
            number = float(value)
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):
            raise self.fail(node, "the number is too large")
        return _Constant(number)

    def _Name(self, node: ast.Name, depth: int) -> _Node:
        name = node.id
        if name in CONSTANTS:
            return _Constant(CONSTANTS[name])
        if name in VARIABLES:
            return _Variable(name)
        if name in FUNCTIONS:
            raise self.fail(node, f"{name} is a function: call it, {FUNCTIONS[name].signature}")
        raise self.fail(
            node,
            f"unknown name {name!r} (the variables are frame, time, fps; the constants pi, e; "
            "a channel is OBJECT.CHANNEL)",
        )

    def _Attribute(self, node: ast.Attribute, depth: int) -> _Node:
        parts = [node.attr]
        base: ast.AST = node.value
        while isinstance(base, ast.Attribute):
            parts.append(base.attr)
            base = base.value
        if not isinstance(base, ast.Name):
            raise self.fail(node, "attribute access is not allowed (only OBJECT.CHANNEL paths)")
        parts.append(base.id)
        parts.reverse()
        column = self.column(base)
        shown = ".".join(parts)
        if any(part.startswith("_") for part in parts[1:]):
            raise self.fail(node, f"{shown}: attribute access is not allowed")
        if len(parts) == 2 and parts[1] != "world":
            reference = Reference(parts[0], parts[1], False, column)
        elif len(parts) == 3 and parts[1] == "world" and parts[2] in WORLD_AXES:
            reference = Reference(parts[0], parts[2], True, column)
        elif parts[1] == "world":
            raise self.fail(node, f"{shown}: the world values are {parts[0]}.world.x, .y and .z")
        else:
            raise self.fail(
                node, f"{shown}: a channel path is OBJECT.CHANNEL or OBJECT.world.x|y|z"
            )
        self.references.append(reference)
        return _Channel(reference)

    def _UnaryOp(self, node: ast.UnaryOp, depth: int) -> _Node:
        if not isinstance(node.op, ast.USub):
            raise self.fail(node, f"{_SPELLED.get(type(node.op), '?')} is not an operator here")
        return self.fold(_Apply(np.negative, [self.build(node.operand, depth)]))

    def _BinOp(self, node: ast.BinOp, depth: int) -> _Node:
        call = _BINARY.get(type(node.op))
        if call is None:
            spelled = _SPELLED.get(type(node.op), "?")
            raise self.fail(node, f"{spelled} is not an operator here (use + - * / % **)")
        left = self.build(node.left, depth)
        right = self.build(node.right, depth)
        exponent = right.constant if isinstance(node.op, ast.Pow) else None
        if exponent is not None and not abs(exponent) <= MAX_EXPONENT:
            raise self.fail(
                node.right,
                f"the exponent {_shown(exponent)} is too large "
                f"(a constant exponent is at most {MAX_EXPONENT:g} in size)",
            )
        return self.fold(_Apply(call, [left, right]))

    def _Compare(self, node: ast.Compare, depth: int) -> _Node:
        links: list[tuple[Callable[[Any, Any], Any], _Node]] = []
        for op, operand in zip(node.ops, node.comparators, strict=True):
            compare = _COMPARE.get(type(op))
            if compare is None:
                raise self.fail(node, f"{_SPELLED.get(type(op), '?')} is not a comparison here")
            links.append((compare, self.build(operand, depth)))
        return self.fold(_Chain(self.build(node.left, depth), links))

    def _IfExp(self, node: ast.IfExp, depth: int) -> _Node:
        test = self.build(node.test, depth)
        body = self.build(node.body, depth)
        orelse = self.build(node.orelse, depth)
        return self.fold(_Choose(test, body, orelse))

    def _BoolOp(self, node: ast.BoolOp, depth: int) -> _Node:
        spelled = _SPELLED.get(type(node.op), "?")
        raise self.fail(
            node, f"{spelled} is not part of the expression language (use a if c else b)"
        )

    def _Call(self, node: ast.Call, depth: int) -> _Node:
        if not isinstance(node.func, ast.Name):
            raise self.fail(node, "only the listed functions can be called, by name")
        name = node.func.id
        function = FUNCTIONS.get(name)
        if function is None:
            listed = ", ".join(FUNCTIONS)
            raise self.fail(node, f"unknown function {name!r} (the functions are {listed})")
        if node.keywords:
            raise self.fail(node.keywords[0], f"{name}: keyword arguments are not allowed")
        fewest, most = function.arity
        count = len(node.args)
        if not fewest <= count <= most:
            wanted = str(fewest) if fewest == most else f"{fewest} or more"
            raise self.fail(
                node,
                f"{name} takes {wanted} argument{'s' * (wanted != '1')}, got {count} "
                f"({function.signature})",
            )
        return self.fold(_Apply(function.call, [self.build(arg, depth) for arg in node.args]))

    def fold(self, node: _Node) -> _Node:
        """node as a constant when every operand is one (computed now, with numpy's rules)."""
        operands: list[_Node]
        if isinstance(node, _Apply):
            operands = node.operands
        elif isinstance(node, _Chain):
            operands = [node.first, *(n for _, n in node.links)]
        elif isinstance(node, _Choose):
            operands = [node.test, node.body, node.orelse]
        else:
            return node
        if any(operand.constant is None for operand in operands):
            return node
        with np.errstate(all="ignore"):
            value = float(node.run(_Context(np.zeros(1), 1.0, _no_lookup)))
        return _Constant(value)


def _no_lookup(reference: Reference) -> ArrayLike:
    raise AssertionError("a constant reads no channel")


def _shown(value: float) -> str:
    return f"{value:.10g}"


def _syntax_column(text: str, error: SyntaxError) -> int:
    if not error.offset:
        return len(text.rstrip()) + 1  # the parser ran off the end
    lines = text.split("\n")
    line = max(1, min(error.lineno or 1, len(lines)))
    before = sum(len(t) + 1 for t in lines[: line - 1])
    return before + max(1, error.offset or 1)


def parse(text: str) -> Expression:
    """The expression in text, or an ``ExpressionError`` with the column and reason."""
    if not isinstance(text, str):
        raise ExpressionError(f"expected the expression as text, got {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(
            f"the expression is {len(text)} characters long (at most {MAX_LENGTH})"
        )
    if not text.strip():
        raise ExpressionError("the expression is empty", 1)
    bad = next((i for i, ch in enumerate(text) if ch in "\0\r" or ch == "\\"), None)
    if bad is not None:
        raise ExpressionError(f"{text[bad]!r} is not allowed in an expression", bad + 1)
    body = text.lstrip()
    shift = len(text) - len(body)  # ast refuses leading spaces ("unexpected indent")
    try:
        tree = ast.parse(body, mode="eval")
    except SyntaxError as error:
        reason = (error.msg or "invalid syntax").removesuffix("?")
        if not error.offset and reason == "invalid syntax":
            reason = "the expression ends too early"
        raise ExpressionError(reason, shift + _syntax_column(body, error)) from None
    except (RecursionError, MemoryError, ValueError):
        raise ExpressionError(f"nested too deeply (at most {MAX_DEPTH} levels)") from None
    parser = _Parser(body, shift)
    root = parser.build(tree.body)
    return Expression(text, root, tuple(parser.references))


def with_object_renamed(expression: Expression, old: str, new: str) -> Expression:
    """The expression reading object ``new`` wherever it read object ``old`` (a rename's
    follow-up, as a look-at target follows); the same expression if it does not read ``old``.
    A ValueError if ``new`` cannot be written in an expression (not an identifier, or a
    keyword, variable, constant or function name)."""
    places = [r.column - 1 for r in expression.references if r.object == old]
    if not places:
        return expression
    reserved = keyword.iskeyword(new) or new in CONSTANTS or new in VARIABLES or new in FUNCTIONS
    if not new.isidentifier() or reserved:
        raise ValueError(
            f"new: an expression names an object as an identifier, {new!r} cannot be written "
            f"there (the expression {expression.text!r} reads {old!r})"
        )
    text = expression.text
    for start in sorted(places, reverse=True):
        assert text[start : start + len(old)] == old, (text, start, old)
        text = text[:start] + new + text[start + len(old) :]
    return parse(text)


class Expression:
    """A parsed expression (``parse``): its text, the channel paths it reads, and its evaluation
    over many frames at once. Immutable; equal when the texts are."""

    __slots__ = ("_references", "_root", "_text")

    def __init__(self, text: str, root: Any, references: tuple[Reference, ...]) -> None:
        """Made by ``parse``; use ``parse(text)``."""
        if not isinstance(root, _Node):
            raise ValueError("root: expected a parsed expression (use core.expressions.parse)")
        self._text = text
        self._root = root
        self._references = references

    @property
    def text(self) -> str:
        """The expression as written."""
        return self._text

    @property
    def references(self) -> tuple[Reference, ...]:
        """Every channel path it reads, in the order written (with their columns)."""
        return self._references

    @property
    def constant(self) -> float | None:
        """Its value when it reads no variable or channel (folded at parse), else None."""
        return self._root.constant

    def connection(self) -> tuple[Reference, float, float] | None:
        """(source, k, c) when the expression is one channel path, optionally ``* k + c`` (the
        lecture's connectAttr), else None."""
        root = self._root
        offset = 0.0
        if isinstance(root, _Apply) and root.call in (np.add, np.subtract):
            left, right = root.operands
            if right.constant is None:
                return None
            offset = right.constant if root.call is np.add else -right.constant
            root = left
        factor = 1.0
        if isinstance(root, _Apply) and root.call is np.multiply:
            left, right = root.operands
            if isinstance(left, _Channel) and right.constant is not None:
                factor, root = right.constant, left
            elif isinstance(right, _Channel) and left.constant is not None:
                factor, root = left.constant, right
            else:
                return None
        if isinstance(root, _Channel):
            return root.reference, factor, offset
        return None

    def evaluate(
        self,
        frames: ArrayLike,
        fps: float = 24.0,
        channels: Callable[[Reference], ArrayLike] | Mapping[str, ArrayLike] | None = None,
    ) -> FloatArray:
        """Values (N,) at frames (N,); channels gives each reference's values at those frames,
        as a function of the ``Reference`` or a mapping path → values."""
        f = np.asarray(frames, dtype=np.float64).reshape(-1)
        if not (isinstance(fps, int | float) and math.isfinite(fps) and fps > 0):
            raise ValueError(f"fps: expected a finite number above 0, got {fps!r}")
        lookup: Callable[[Reference], ArrayLike]
        if channels is None or isinstance(channels, Mapping):
            given: Mapping[str, ArrayLike] = {} if channels is None else channels

            def lookup(reference: Reference) -> ArrayLike:
                if reference.path not in given:
                    raise ExpressionError(f"no values for {reference.path}", reference.column)
                return given[reference.path]
        else:
            lookup = channels
        with np.errstate(all="ignore"):
            out = self._root.run(_Context(f, float(fps), lookup))
        return np.broadcast_to(np.asarray(out, dtype=np.float64), f.shape).copy()

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Expression) and other._text == self._text

    def __hash__(self) -> int:
        return hash(self._text)

    def __repr__(self) -> str:
        return f"parse({self._text!r})"

    def __deepcopy__(self, memo: dict[int, Any]) -> Expression:
        return self  # immutable


def connection_text(source: str, k: float = 1.0, c: float = 0.0) -> str:
    """The expression of a connection (connectAttr): ``source``, ``source * k``, ``+ c``…"""
    text = source
    if k != 1.0:
        text = f"{text} * {float(k)!r}"
    if c > 0.0:
        text = f"{text} + {float(c)!r}"
    elif c < 0.0:
        text = f"{text} - {float(-c)!r}"
    return text
