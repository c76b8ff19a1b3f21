"""The expression language: values against numpy and Python written by hand, and refusals."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from core.expressions import (
    MAX_LENGTH,
    ExpressionError,
    Reference,
    connection_text,
    noise,
    parse,
)

FRAMES = np.array([-30.5, -7.0, -1.0, 0.0, 0.25, 1.0, 2.0, 7.5, 24.0, 99.0, 1234.5])
FPS = 24.0
CHANNELS = {"ball.y": np.cos(FRAMES / 5.0) * 3.0, "cam.world.x": FRAMES * 0.5 - 2.0}


def _lookup(reference: Reference) -> np.ndarray:
    return CHANNELS[reference.path]


Oracle = Callable[[np.ndarray], Any]

_leaves = st.one_of(
    st.floats(-10, 10, allow_nan=False).map(lambda x: (repr(x), lambda f, x=x: x)),
    st.integers(0, 12).map(lambda n: (str(n), lambda f, n=n: float(n))),
    st.just(("frame", lambda f: f)),
    st.just(("time", lambda f: f / FPS)),
    st.just(("fps", lambda f: FPS)),
    st.just(("pi", lambda f: math.pi)),
    st.just(("e", lambda f: math.e)),
    st.just(("ball.y", lambda f: CHANNELS["ball.y"])),
    st.just(("cam.world.x", lambda f: CHANNELS["cam.world.x"])),
)

_BINARY = {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.true_divide, "%": np.mod}
_COMPARE = {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal}
_FUNCS1 = {
    "sin": np.sin,
    "cos": np.cos,
    "tan": np.tan,
    "asin": np.arcsin,
    "acos": np.arccos,
    "atan": np.arctan,
    "sqrt": np.sqrt,
    "exp": np.exp,
    "log": np.log,
    "abs": np.abs,
    "floor": np.floor,
    "ceil": np.ceil,
    "round": np.round,
}


def _smoothstep(a: Any, b: Any, x: Any) -> Any:
    w = np.subtract(b, a)
    t = np.clip(np.subtract(x, a) / np.where(w == 0, 1.0, w), 0.0, 1.0)
    return np.where(w == 0, np.where(np.greater_equal(x, a), 1.0, 0.0), t * t * (3 - 2 * t))


def _extend(children: st.SearchStrategy[tuple[str, Oracle]]) -> st.SearchStrategy[Any]:
    binary = st.tuples(st.sampled_from(sorted(_BINARY)), children, children).map(
        lambda t: (
            f"({t[1][0]} {t[0]} {t[2][0]})",
            lambda f, t=t: _BINARY[t[0]](t[1][1](f), t[2][1](f)),
        )
    )
    power = st.tuples(children, st.integers(-3, 4)).map(
        lambda t: (f"({t[0][0]}) ** {t[1]}", lambda f, t=t: np.power(t[0][1](f), float(t[1])))
    )
    negate = children.map(lambda c: (f"-({c[0]})", lambda f, c=c: np.negative(c[1](f))))
    func1 = st.tuples(st.sampled_from(sorted(_FUNCS1)), children).map(
        lambda t: (f"{t[0]}({t[1][0]})", lambda f, t=t: _FUNCS1[t[0]](t[1][1](f)))
    )
    compare = st.tuples(st.sampled_from(sorted(_COMPARE)), children, children).map(
        lambda t: (
            f"({t[1][0]} {t[0]} {t[2][0]})",
            lambda f, t=t: np.where(_COMPARE[t[0]](t[1][1](f), t[2][1](f)), 1.0, 0.0),
        )
    )
    choose = st.tuples(children, children, children).map(
        lambda t: (
            f"({t[0][0]} if {t[1][0]} else {t[2][0]})",
            lambda f, t=t: np.where(np.not_equal(t[1][1](f), 0), t[0][1](f), t[2][1](f)),
        )
    )
    three = st.tuples(
        st.sampled_from(["clamp", "lerp", "smoothstep"]), children, children, children
    )
    func3 = three.map(
        lambda t: (
            f"{t[0]}({t[1][0]}, {t[2][0]}, {t[3][0]})",
            lambda f, t=t: {
                "clamp": lambda x, lo, hi: np.minimum(np.maximum(x, lo), hi),
                "lerp": lambda a, b, u: a + (b - a) * u,
                "smoothstep": _smoothstep,
            }[t[0]](t[1][1](f), t[2][1](f), t[3][1](f)),
        )
    )
    two = st.tuples(st.sampled_from(["atan2", "min", "max"]), children, children)
    func2 = two.map(
        lambda t: (
            f"{t[0]}({t[1][0]}, {t[2][0]})",
            lambda f, t=t: {"atan2": np.arctan2, "min": np.minimum, "max": np.maximum}[t[0]](
                t[1][1](f), t[2][1](f)
            ),
        )
    )
    noisy = children.map(lambda c: (f"noise({c[0]})", lambda f, c=c: noise(c[1](f))))
    return st.one_of(binary, power, negate, func1, compare, choose, func3, func2, noisy)


expressions = st.recursive(_leaves, _extend, max_leaves=10)


@settings(max_examples=300, deadline=None)
@given(expressions)
def test_evaluation_matches_numpy_written_by_hand(case: tuple[str, Oracle]) -> None:
    text, oracle = case
    assume(len(text) <= MAX_LENGTH)
    with np.errstate(all="ignore"):
        expected = np.broadcast_to(np.asarray(oracle(FRAMES), dtype=np.float64), FRAMES.shape)
    got = parse(text).evaluate(FRAMES, FPS, _lookup)
    np.testing.assert_array_equal(got, expected)


# Arithmetic without parentheses, against Python's own evaluation of the same text: precedence,
# associativity and unary minus as Python has them.
_numbers = st.floats(0.5, 9.5, allow_nan=False).map(lambda x: f"{x:.2f}")
_operators = st.sampled_from(["+", "-", "*", "/", "%", "**"])


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.tuples(st.booleans(), _numbers), min_size=1, max_size=6),
    st.lists(_operators, min_size=5, max_size=5),
)
def test_precedence_is_pythons(terms: list[tuple[bool, str]], ops: list[str]) -> None:
    text = ""
    for i, (negative, number) in enumerate(terms):
        if i:
            text += f" {ops[i - 1]} "
        text += ("-" if negative else "") + number
    try:
        expected = float(eval(text, {"__builtins__": {}}))  # the oracle: Python itself
    except (ZeroDivisionError, OverflowError, TypeError):
        assume(False)
    assume(math.isfinite(expected))
    got = float(parse(text).evaluate([0.0])[0])
    assert got == pytest.approx(expected, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("-2**2", -4.0),
        ("2**3**2", 512.0),
        ("7 % 3", 1.0),
        ("-7 % 3", 2.0),
        ("1 < 2 < 3", 1.0),
        ("3 > 2 > 2", 0.0),
        ("1 == 1.0", 1.0),
        ("5 if 0 else 6", 6.0),
        ("5 if -0.1 else 6", 5.0),
        ("round(2.5) + round(3.5)", 6.0),
        ("clamp(7, 0, 5)", 5.0),
        ("lerp(10, 20, 0.25)", 12.5),
        ("smoothstep(0, 1, 0.5)", 0.5),
        ("smoothstep(2, 2, 1)", 0.0),
        ("smoothstep(2, 2, 2)", 1.0),
        ("min(3, 1, 2) + max(3, 1, 2)", 4.0),
        ("atan2(1, 0)", math.pi / 2),
        ("e ** 1 - e", 0.0),
        ("floor(-0.5) + ceil(-0.5)", -1.0),
        ("noise(3)", 0.0),
    ],
)
def test_hand_computed_values(text: str, expected: float) -> None:
    assert float(parse(text).evaluate([0.0])[0]) == pytest.approx(expected, abs=1e-15)


def test_time_is_frame_over_fps_and_variables_broadcast() -> None:
    got = parse("time * fps - frame").evaluate(FRAMES, 30.0)
    np.testing.assert_allclose(got, 0.0, atol=1e-12)
    assert parse("pi").evaluate(FRAMES).shape == FRAMES.shape


def test_channels_from_a_mapping_and_missing_ones_named() -> None:
    e = parse("ball.y + 1")
    np.testing.assert_array_equal(e.evaluate([1.0, 2.0], channels={"ball.y": [5.0, 6.0]}), [6, 7])
    with pytest.raises(ExpressionError, match=r"column 1: no values for ball\.y"):
        e.evaluate([1.0])


def test_references_carry_their_columns() -> None:
    e = parse("0.5*sin(frame/8) + ball.y - cam.world.z")
    assert [(r.path, r.column) for r in e.references] == [("ball.y", 20), ("cam.world.z", 29)]
    assert e.references[1].world and e.references[1].channel == "z"


# -- noise ----------------------------------------------------------------------------------


def _noise_by_hand(x: float) -> float:
    """The documented noise, one sample at a time in plain Python integers and floats."""

    def slope(i: int) -> float:
        h = i & 0xFFFFFFFF
        h ^= h >> 16
        h = (h * 0x7FEB352D) & 0xFFFFFFFF
        h ^= h >> 15
        h = (h * 0x846CA68B) & 0xFFFFFFFF
        h ^= h >> 16
        return h / 4294967295.0 * 2.0 - 1.0

    i = math.floor(x)
    t = x - i
    a, b = slope(i) * t, slope(i + 1) * (t - 1.0)
    fade = t * t * t * (t * (t * 6 - 15) + 10)
    return 2.0 * (a + fade * (b - a))


@settings(max_examples=200, deadline=None)
@given(st.floats(-1e6, 1e6, allow_nan=False))
def test_noise_matches_the_documented_formula_and_is_bounded(x: float) -> None:
    got = float(noise(x))
    assert got == pytest.approx(_noise_by_hand(x), abs=1e-12)
    assert -1.0 <= got <= 1.0


def test_noise_is_smooth_deterministic_and_zero_at_whole_numbers() -> None:
    whole = np.arange(-50.0, 50.0)
    np.testing.assert_array_equal(noise(whole), 0.0)
    x = np.linspace(-20, 20, 40001)
    np.testing.assert_array_equal(noise(x), noise(x.copy()))
    h = 1e-6  # the slope is continuous across whole numbers: one-sided differences agree
    left = (noise(whole) - noise(whole - h)) / h
    right = (noise(whole + h) - noise(whole)) / h
    np.testing.assert_allclose(left, right, atol=1e-4)
    assert np.std(noise(x)) > 0.1  # not flat


# -- connections ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "k", "c"),
    [("emit.tx", 1.0, 0.0), ("emit.tx * 2", 2.0, 0.0), ("3 * emit.tx - 1", 3.0, -1.0)],
)
def test_a_connection_is_one_channel_path_times_k_plus_c(text: str, k: float, c: float) -> None:
    found = parse(text).connection()
    assert found is not None
    assert (found[0].path, found[1], found[2]) == ("emit.tx", k, c)


def test_connection_text_round_trips() -> None:
    found = parse(connection_text("emit.tx", 2.5, -0.75)).connection()
    assert found is not None and (found[0].path, found[1], found[2]) == ("emit.tx", 2.5, -0.75)
    assert parse("emit.tx + frame").connection() is None
    assert parse("sin(emit.tx)").connection() is None


# -- refusals -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("__import__('os').system('true')", "column 1: only the listed functions can be called"),
        ("__import__('os')", "column 1: unknown function '__import__'"),
        ("ball.__class__", "column 1: ball.__class__: attribute access is not allowed"),
        ("sin(1).real", "column 1: attribute access is not allowed"),
        ("(1).__class__.__bases__", "column 1: attribute access is not allowed"),
        ("lambda: 1", "column 1: a lambda is not part of the expression language"),
        ("[x for x in frame]", "column 1: a comprehension is not part of"),
        ("(x for x in frame)", "column 1: a comprehension is not part of"),
        ("frame[0]", "column 1: indexing is not part of"),
        ("'abc'", "column 1: a string is not a number"),
        ("1 + f'{frame}'", "column 5: a string is not part of"),
        ("x + 1", "column 1: unknown name 'x'"),
        ("1 + open", "column 5: unknown name 'open'"),
        ("True", "column 1: True is not a number"),
        ("9**9**9**9", "column 7: the exponent 387420489 is too large"),
        ("frame ** 1e6", "column 10: the exponent 1000000 is too large"),
        ("frame ** -(2 ** 7)", "column 10: the exponent -128 is too large"),
        ("1 // 2", "column 1: // is not an operator here"),
        ("1 and frame", "column 1: and is not part of the expression language"),
        ("not frame", "column 1: not is not an operator here"),
        ("sin(frame, 2)", "column 1: sin takes 1 argument, got 2"),
        ("sin", "column 1: sin is a function: call it, sin(x)"),
        ("min(frame)", "column 1: min takes 2 or more arguments, got 1"),
        ("clamp(x=1, low=0, high=2)", "column 7: clamp: keyword arguments are not allowed"),
        ("ball.world.q", "column 1: ball.world.q: the world values are"),
        ("ball.world", "column 1: ball.world: the world values are"),
        ("a.b.c", "column 1: a.b.c: a channel path is OBJECT.CHANNEL"),
        ("frame +", "column 8: the expression ends too early"),
        ("  1 2", "column 5: invalid syntax"),
        ("(x := 1)", "column 2: an assignment (:=) is not part of"),
        ("frame if frame", "column 1: expected 'else' after 'if' expression"),
        ("", "column 1: the expression is empty"),
        ("1 + \\\n2", "column 5: '\\\\' is not allowed"),
        ("-" * 100 + "1", "nested too deeply"),
        ("1" * 400, "column 1: the number is too large"),
        ("1 + " * 250 + "1", "the expression is 1001 characters long (at most 1000)"),
    ],
)
def test_refused_at_parse_with_the_column(text: str, message: str) -> None:
    with pytest.raises(ExpressionError) as caught:
        parse(text)
    assert message in str(caught.value)


def test_hostile_expressions_run_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    import ast
    import builtins

    calls: list[str] = []
    real = {name: getattr(builtins, name) for name in ("eval", "exec", "compile", "__import__")}

    def spy(name: str) -> Callable[..., Any]:
        def call(*args: Any, **kwargs: Any) -> Any:
            flags = args[3] if len(args) > 3 else kwargs.get("flags", 0)
            if name != "compile" or not flags & ast.PyCF_ONLY_AST:
                calls.append(name)
            return real[name](*args, **kwargs)

        return call

    for name in real:
        monkeypatch.setattr(builtins, name, spy(name))
    refused = 0
    for text in ("__import__('os')", "eval('1')", "exec('x=1')", "compile('1','','eval')"):
        try:
            parse(text)
        except ExpressionError:
            refused += 1
    monkeypatch.undo()
    assert calls == [] and refused == 4


def test_not_text_is_refused() -> None:
    with pytest.raises(ExpressionError, match="expected the expression as text, got int"):
        parse(5)  # type: ignore[arg-type]
