"""A mutation fuzzer of the scene loader: loading any bytes raises ``SceneFileError`` or gives a
scene that saves and reloads equal; never another exception (or a warning), never more than a
second per input, never more memory than a bound.

Run as ``python -m tests.fuzz [--long] [--cases N] [--seed S] [--save DIR] [--small]
[--memory-every K]``: ``--long`` tries 100,000 inputs (the default is 5,000); ``--save`` writes
every input that failed a check there; ``--small`` keeps lists to 2,000 items (as
``tests/test_fuzz.py`` does, which runs a few thousand in the suite); every K-th input (8) is
loaded a second time under tracemalloc for its peak memory (timing is measured without it).

Inputs start from the example scenes (``resources/examples``, ``tests/data/good``) and from
scenes generated through the model (every path kind, timing kind and orientation mode, random
tracks), then take one to three mutations: of the JSON tree (a field deleted, duplicated or
swapped, a value replaced by a special number, a huge or wrong-typed one, a kind name swapped
for another, a column grown to thousands of keys, nesting deepened) or of the bytes (truncated,
flipped, inserted, re-encoded, a byte order mark, trailing junk).
"""

from __future__ import annotations

import argparse
import json
import random
import re
import sys
import time
import traceback
import tracemalloc
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from core.orientation import (
    KEY_METHODS,
    ORIENTATION_MODES,
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    PathOrientation,
)
from core.paths import PATH_KINDS, SPLINE_KINDS, make_path
from core.scene import Camera, Scene, SceneObject
from core.scene_io import (
    FORMAT_NAME,
    TIMING_KINDS,
    SceneFileError,
    scene_from_json,
    scene_to_dict,
    scene_to_json,
)
from core.splines import natural_cubic
from core.timing import EASE_KINDS, EaseTiming, PairTiming, PathMotion, TrackTiming
from core.track import EXTRAPOLATIONS, INTERPOLATIONS, TANGENT_MODES, Track

ROOT = Path(__file__).resolve().parent.parent
SEED_FILES = sorted((ROOT / "resources" / "examples").glob("*.json")) + sorted(
    (ROOT / "tests" / "data" / "good").glob("*.json")
)
SIZES = (2_000, 20_000, 100_000)
"""Lengths of the long lists the mutations make (a run that is not ``big`` stops at 2,000)."""
GENERATED = 40
"""Scenes generated through the model per run (each run's seed makes its own)."""
SLOW_S = 1.0
"""The most one input may take to load or be refused."""
MEMORY_BASE = 64 * 2**20
MEMORY_PER_BYTE = 100
"""The memory bound: tracemalloc's peak stays under MEMORY_BASE + MEMORY_PER_BYTE × input size,
linear in the input. The parser's objects take up to ~30 bytes per byte of text ("[]," the
worst); a path that loads takes more: its arc-length table holds ~1.5 KB per segment, so the
long run's 100,000 points of "[0.0, 1.0, 2.0]," (17 bytes each) peaked at 89 bytes per byte."""

_NAMES = sorted(
    {
        *INTERPOLATIONS[:6],
        *TANGENT_MODES,
        *EXTRAPOLATIONS,
        *PATH_KINDS,
        *TIMING_KINDS,
        *ORIENTATION_MODES,
        *KEY_METHODS,
        "camera",
        FORMAT_NAME,
    }
)
"""Names a string may be swapped for: every kind, mode and column name the file knows."""
_SPECIAL_NUMBERS = (
    "NaN",
    "Infinity",
    "-Infinity",
    "-0.0",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e999",
    "5e-324",
    "2.2250738585072014e-308",
    "9007199254740993",
    "18446744073709551616",
    "1" + "0" * 400,
    "1" + "0" * 5000,
    "-" + "9" * 4400,
    "0." + "3" * 2000,
    "1e-400",
    "1e" + "9" * 40,
    "01",
    "+1",
    ".5",
    "1.",
    "0x10",
)


class Rng(random.Random):
    """The fuzzer's random source; ``big``: whether mutations may make lists of 100,000 items."""

    def __init__(self, seed: int, big: bool) -> None:
        super().__init__(seed)
        self.big = big


class Raw:
    """Literal JSON text in a tree (a number no float can hold, or broken JSON)."""

    def __init__(self, text: str) -> None:
        self.text = text


class Obj:
    """A JSON object as a list of [key, value] pairs, so a key may repeat."""

    def __init__(self, pairs: list[tuple[str, Any]]) -> None:
        self.pairs = [[key, value] for key, value in pairs]


_PLAIN = {int, float, str, bool, type(None)}


def _tree(text: str) -> Any:
    return json.loads(text, object_pairs_hook=Obj)


def _dump(node: Any, out: list[str], indent: str | None, pad: str = "") -> None:
    inner = pad + (indent or "")
    newline = "\n" if indent is not None else ""
    if isinstance(node, Raw):
        out.append(node.text)
    elif isinstance(node, Obj):
        out.append("{")
        for i, (key, value) in enumerate(node.pairs):
            out.append(("," if i else "") + newline + inner + json.dumps(key) + ": ")
            _dump(value, out, indent, inner)
        out.append((newline + pad if node.pairs else "") + "}")
    elif isinstance(node, list):
        if set(map(type, node)) <= _PLAIN:  # a column: at the C encoder's speed
            out.append(json.dumps(node, ensure_ascii=False))
            return
        out.append("[")
        for i, value in enumerate(node):
            out.append(", " if i else "")
            _dump(value, out, None)
        out.append("]")
    else:
        out.append(json.dumps(node, ensure_ascii=False))


def dump(node: Any, rng: Rng) -> str:
    """The tree as JSON text, indented or compact at random."""
    out: list[str] = []
    _dump(node, out, rng.choice(("  ", None, "\t")))
    return "".join(out)


def _slots(node: Any) -> Iterator[tuple[Any, Any]]:
    """Every (container, index) of the tree: an Obj's value slot is (pair, 1)."""
    stack = [node]
    while stack:
        current = stack.pop()
        if isinstance(current, Obj):
            for pair in current.pairs:
                yield pair, 1
                stack.append(pair[1])
        elif isinstance(current, list) and len(current) <= 64:  # long columns: as a whole
            for i, item in enumerate(current):
                yield current, i
                stack.append(item)


def _objects(node: Any) -> list[Obj]:
    found = [node] if isinstance(node, Obj) else []
    found += [c[i] for c, i in _slots(node) if isinstance(c[i], Obj)]
    return found


# --- generated scenes --------------------------------------------------------------------------


def _track(rng: np.random.Generator, keys: int | None = None) -> Track:
    k = int(keys if keys is not None else rng.integers(1, 8))
    frames = np.cumsum(rng.uniform(0.5, 10.0, k)) + rng.uniform(-50, 50)
    values = rng.normal(scale=rng.choice([1.0, 100.0, 1e-3]), size=k)
    interpolation = [str(rng.choice(INTERPOLATIONS)) for _ in range(k)]
    tangent = [str(rng.choice(TANGENT_MODES)) for _ in range(k)]
    extrapolation = [str(rng.choice(EXTRAPOLATIONS)) for _ in range(2)]
    options: dict[str, Any] = {}
    if rng.random() < 0.5:
        options["back"] = rng.uniform(0, 4, k)
    if rng.random() < 0.5:
        options["amplitude"] = float(rng.uniform(0, 2))
    if rng.random() < 0.3:
        options["period"] = rng.uniform(-1, 5, k)
    if any(t in ("aligned", "free") for t in tangent):
        base = np.column_stack([frames, values])
        options["left"] = base - rng.uniform(0.1, 0.4, (k, 2))
        options["right"] = base + rng.uniform(0.1, 0.4, (k, 2))
    return Track.from_keys(frames, values, interpolation, tangent, extrapolation, **options)


def _path(rng: np.random.Generator) -> Any:
    kind = str(rng.choice([*SPLINE_KINDS, "bezier", "cubic"]))
    dim = int(rng.choice([2, 3]))
    count = int(rng.integers(2, 9))
    if kind == "bezier-chain":
        count = 3 * int(rng.integers(1, 4)) + 1
    points = rng.normal(scale=10.0, size=(count, dim))
    if kind == "cubic":
        return natural_cubic(points)
    tangents = rng.normal(size=(count, dim)) if kind == "hermite" else None
    alpha = float(rng.choice([0.0, 0.5, 1.0])) if kind == "catmull-rom" else 0.0
    return make_path(kind, points, tangents, alpha)


def _timing(rng: np.random.Generator, path: Any) -> Any:
    start = float(rng.integers(-10, 30))
    end = start + float(rng.integers(1, 100))
    kind = str(rng.choice(TIMING_KINDS))
    if kind in ("sine_cruise", "constant_acceleration"):
        a, b = sorted(rng.uniform(0, 1, 2).tolist())
        names = ("k1", "k2") if kind == "sine_cruise" else ("t1", "t2")
        return EaseTiming(kind, start, end, **dict(zip(names, (a, b), strict=True)))
    if kind in EASE_KINDS:
        return EaseTiming(kind, start, end)
    if kind == "speed_constraints":
        fastest = float(rng.uniform(start, end))
        return EaseTiming.from_speed_constraints(start, fastest, end)
    if kind == "track":
        return TrackTiming(Track.from_keys([start, end], [0.0, 1.0], tangent="flat"))
    joints = getattr(path, "segment_count", 1) + 1
    frames: list[float | None] = list(np.linspace(start, end, joints).tolist())
    for j in range(1, joints - 1):
        if rng.random() < 0.3:
            frames[j] = None
    return PairTiming(path, frames, smooth=bool(rng.random() < 0.5))


def _orientation(rng: np.random.Generator, has_path: bool, targets: list[str]) -> Any:
    modes = ["fixed", "keys", "look-at"] + (["frenet", "rotation-minimizing"] if has_path else [])
    mode = str(rng.choice(modes))
    bank = _track(rng) if rng.random() < 0.3 else None
    if mode == "fixed":
        return FixedOrientation(rng.normal(size=4), bank=bank)
    if mode == "keys":
        k = int(rng.integers(1, 5))
        frames = np.cumsum(rng.uniform(1, 10, k))
        method = str(rng.choice(["slerp", "squad"]))
        return KeyedOrientation(frames, rng.normal(size=(k, 4)), method, bank=bank)
    if mode == "look-at":
        target: Any = str(rng.choice(targets)) if targets and rng.random() < 0.6 else None
        if target is None:
            target = rng.normal(scale=20.0, size=3)
        return LookAtOrientation(target, up=rng.normal(size=3), bank=bank)
    up = rng.normal(size=3) if rng.random() < 0.5 else None
    return PathOrientation(mode, up=up, bank=bank)


def generated_scene(seed: int) -> Scene:
    """A random valid scene: a few objects (parents and look-at targets among the earlier ones),
    every kind of path, timing and orientation, random tracks, maybe a camera."""
    rng = np.random.default_rng(seed)
    objects: list[SceneObject] = []
    for i in range(int(rng.integers(1, 6))):
        earlier = [o.name for o in objects]
        position = None
        if rng.random() < 0.7:
            path = _path(rng)
            position = PathMotion(path, _timing(rng, path))
        tracks = {f"c{j}": _track(rng) for j in range(int(rng.integers(0, 3)))}
        if rng.random() < 0.3:
            tracks["wing flap"] = _track(rng)
        parent = str(rng.choice(earlier)) if earlier and rng.random() < 0.4 else None
        objects.append(
            SceneObject(
                f"o{i}",
                parent,
                position,
                _orientation(rng, position is not None, earlier),
                tracks,
                float(rng.choice([1.0, 2.5])),
            )
        )
    camera = None
    if rng.random() < 0.6:
        camera = Camera(
            orientation=_orientation(rng, False, [o.name for o in objects]),
            fov=float(rng.uniform(10, 120)),
        )
    first = float(rng.integers(-10, 10))
    return Scene(float(rng.choice([24.0, 30.0, 12.5])), (first, first + 100.0), objects, camera)


# --- mutations ---------------------------------------------------------------------------------


def _pick(rng: Rng, tree: Any) -> tuple[Any, Any] | None:
    slots = list(_slots(tree))
    return rng.choice(slots) if slots else None


def _value(rng: Rng, depth: int = 0) -> Any:
    """A random JSON value, of any type."""
    kind = rng.randrange(9 if depth < 3 else 6)
    if kind == 0:
        return None
    if kind == 1:
        return rng.random() < 0.5
    if kind == 2:
        return rng.choice([0, 1, -3, 2.5, 1e-9, 360, 1e6])
    if kind == 3:
        return rng.choice([*_NAMES, "", "a", "ghost", "wing flap", "\u00e9", "\ud800", "x" * 300])
    if kind == 4:
        return Raw(rng.choice(_SPECIAL_NUMBERS))
    if kind == 5:
        return []
    if kind == 6:
        return [_value(rng, depth + 1) for _ in range(rng.randrange(1, 5))]
    if kind == 7:
        return Obj([(rng.choice(_NAMES), _value(rng, depth + 1)) for _ in range(rng.randrange(3))])
    return [rng.uniform(-10, 10) for _ in range(rng.randrange(1, 5))]


def _delete_field(rng: Rng, tree: Any) -> Any:
    objects = [o for o in _objects(tree) if o.pairs]
    if objects:
        target = rng.choice(objects)
        del target.pairs[rng.randrange(len(target.pairs))]
    return tree


def _duplicate_field(rng: Rng, tree: Any) -> Any:
    objects = [o for o in _objects(tree) if o.pairs]
    if objects:
        target = rng.choice(objects)
        key, value = rng.choice(target.pairs)
        target.pairs.insert(rng.randrange(len(target.pairs) + 1), [key, value])
    return tree


def _swap_values(rng: Rng, tree: Any) -> Any:
    first, second = _pick(rng, tree), _pick(rng, tree)
    if first and second:
        (a, i), (b, j) = first, second
        if not (_contains(a[i], b) or _contains(b[j], a)):
            a[i], b[j] = b[j], a[i]
    return tree


def _contains(node: Any, container: Any) -> bool:
    if node is container:
        return True
    return any(c is container for c, _ in _slots(node))


def _rename_field(rng: Rng, tree: Any) -> Any:
    objects = [o for o in _objects(tree) if o.pairs]
    if objects:
        pair = rng.choice(rng.choice(objects).pairs)
        pair[0] = rng.choice([*_NAMES, "scael", "kind", "mode", "frames", "values", "bank", "up"])
    return tree


def _special_number(rng: Rng, tree: Any) -> Any:
    numbers = [(c, i) for c, i in _slots(tree) if type(c[i]) in (int, float)]
    slot = rng.choice(numbers) if numbers and rng.random() < 0.8 else _pick(rng, tree)
    if slot:
        container, i = slot
        container[i] = Raw(rng.choice(_SPECIAL_NUMBERS))
    return tree


def _wrong_type(rng: Rng, tree: Any) -> Any:
    slot = _pick(rng, tree)
    if slot:
        container, i = slot
        container[i] = _value(rng)
    return tree


def _other_name(rng: Rng, tree: Any) -> Any:
    strings = [(c, i) for c, i in _slots(tree) if isinstance(c[i], str)]
    if strings:
        container, i = rng.choice(strings)
        container[i] = rng.choice(_NAMES)
    return tree


def _perturb_number(rng: Rng, tree: Any) -> Any:
    numbers = [(c, i) for c, i in _slots(tree) if type(c[i]) in (int, float)]
    if numbers:
        container, i = rng.choice(numbers)
        x = container[i]
        container[i] = rng.choice([-x, x * 1e6, x / 3, x + 1, 0, x * 1e300, x * 1e-300, 2 - x])
    return tree


def _huge_array(rng: Rng, tree: Any) -> Any:
    """A value replaced by a long list of one item (written as text at once)."""
    slot = _pick(rng, tree)
    if slot:
        container, i = slot
        size = rng.choice(SIZES if rng.big else SIZES[:1])
        item = rng.choice(["0.5", "1", '"linear"', "[0.0, 1.0, 2.0]", "null", "{}", "[]", '"a"'])
        container[i] = Raw("[" + ", ".join([item] * size) + "]")
    return tree


def _grow_track(rng: Rng, tree: Any) -> Any:
    """A track made long and valid: every column of the same length as its frames."""
    tracks = [o for o in _objects(tree) if any(k == "frames" for k, _ in o.pairs)]
    if not tracks:
        return tree
    track = rng.choice(tracks)
    size = rng.choice((50, *(SIZES[:2] if rng.big else SIZES[:1])))
    for pair in track.pairs:
        if pair[0] == "frames":
            pair[1] = [float(f) for f in range(size)]
        elif isinstance(pair[1], list) and pair[1] and type(pair[1][0]) in (int, float, str):
            pair[1] = [pair[1][k % len(pair[1])] for k in range(size)]
        elif pair[0] in ("left", "right", "quaternions") and isinstance(pair[1], list):
            pair[1] = [pair[1][k % len(pair[1])] for k in range(size)] if pair[1] else []
    return tree


def _deep(rng: Rng, tree: Any) -> Any:
    """A value wrapped in many lists and objects (written as text: no recursion here)."""
    slot = _pick(rng, tree)
    if slot:
        container, i = slot
        inner: list[str] = []
        _dump(container[i], inner, None)
        opening, closing = [], []
        for _ in range(rng.choice([5, 40, 58, 59, 60, 64, 200, 5000, 100_000])):
            if rng.random() < 0.5:
                opening.append("[")
                closing.append("]")
            else:
                opening.append('{"a": ')
                closing.append("}")
        container[i] = Raw("".join(opening) + "".join(inner) + "".join(reversed(closing)))
    return tree


def _copy_subtree(rng: Rng, tree: Any) -> Any:
    source, target = _pick(rng, tree), _pick(rng, tree)
    if source and target:
        (a, i), (b, j) = source, target
        b[j] = json.loads(json.dumps(_plain(a[i])), object_pairs_hook=Obj)
    return tree


def _plain(node: Any) -> Any:
    if isinstance(node, Raw):
        return 0
    if isinstance(node, Obj):
        return {k: _plain(v) for k, v in node.pairs}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return node


TREE_MUTATIONS: dict[str, Callable[[Rng, Any], Any]] = {
    "delete_field": _delete_field,
    "duplicate_field": _duplicate_field,
    "swap_values": _swap_values,
    "rename_field": _rename_field,
    "special_number": _special_number,
    "wrong_type": _wrong_type,
    "other_name": _other_name,
    "perturb_number": _perturb_number,
    "huge_array": _huge_array,
    "grow_track": _grow_track,
    "deep": _deep,
    "copy_subtree": _copy_subtree,
}


def _truncate(rng: Rng, data: bytes) -> bytes:
    return data[: rng.randrange(len(data) + 1)]


def _flip(rng: Rng, data: bytes) -> bytes:
    out = bytearray(data)
    for _ in range(rng.randrange(1, 9)):
        if out:
            out[rng.randrange(len(out))] = rng.randrange(256)
    return bytes(out)


def _insert(rng: Rng, data: bytes) -> bytes:
    at = rng.randrange(len(data) + 1)
    junk = rng.choice([b",", b"]", b"{", b'"', b"\\", b"\x00", b"\xff", b"\xc3", b"[" * 70, b"1"])
    return data[:at] + junk + data[at:]


def _delete(rng: Rng, data: bytes) -> bytes:
    at = rng.randrange(len(data) + 1)
    return data[:at] + data[at + rng.randrange(1, 16) :]


def _encoding(rng: Rng, data: bytes) -> bytes:
    text = data.decode("utf-8", "replace")
    codec = rng.choice(["utf-16", "utf-16-le", "utf-16-be", "utf-32", "latin-1", "cp1252"])
    try:
        return (text + "é").encode(codec, "replace")
    except LookupError:
        return data


def _bom(rng: Rng, data: bytes) -> bytes:
    return (
        rng.choice([b"\xef\xbb\xbf", b"\xef\xbb\xbf\xef\xbb\xbf", b"\xff\xfe", b"\xfe\xff"]) + data
    )


def _trailing(rng: Rng, data: bytes) -> bytes:
    return data + rng.choice([b"\n", b"  \n\n", b"x", b"{}", b"\x00", b"\n//comment"])


BYTE_MUTATIONS: dict[str, Callable[[Rng, bytes], bytes]] = {
    "truncate": _truncate,
    "flip": _flip,
    "insert": _insert,
    "delete": _delete,
    "encoding": _encoding,
    "bom": _bom,
    "trailing": _trailing,
}


# --- running -----------------------------------------------------------------------------------


@dataclass
class Case:
    """One input: its bytes and the mutations that made it."""

    data: bytes
    mutations: list[str]


def cases(seed: int, count: int, big: bool = True) -> Iterator[Case]:
    """count inputs, the same for the same seed; ``big`` allows lists of 100,000 items."""
    rng = Rng(seed, big)
    texts = [path.read_text("utf-8") for path in SEED_FILES]
    generated = [scene_to_json(generated_scene(seed * 1_000 + i)) for i in range(GENERATED)]
    for _ in range(count):
        text = rng.choice(generated if rng.random() < 0.4 else texts)
        names: list[str] = []
        tree = _tree(text)
        for _ in range(rng.choice((0, 1, 1, 1, 2, 3))):
            name = rng.choice(list(TREE_MUTATIONS))
            names.append(name)
            tree = TREE_MUTATIONS[name](rng, tree)
        data = dump(tree, rng).encode("utf-8", "surrogatepass")
        if rng.random() < 0.35 or not names:
            name = rng.choice(list(BYTE_MUTATIONS))
            names.append(name)
            data = BYTE_MUTATIONS[name](rng, data)
        yield Case(data, names)


@dataclass
class Report:
    """What the fuzzer found: counts, extremes and the failures (an escape, slow or heavy)."""

    tried: int = 0
    refused: int = 0
    loaded: int = 0
    slowest_s: float = 0.0
    slowest: list[str] = field(default_factory=list)
    measured: int = 0
    peak_bytes: int = 0
    peak_ratio: float = 0.0
    failures: list[tuple[str, Case]] = field(default_factory=list)

    def summary(self) -> str:
        """The figures, one per line."""
        escapes = sum(1 for what, _ in self.failures if what.startswith("escape"))
        slow = sum(1 for what, _ in self.failures if what.startswith("slow"))
        heavy = sum(1 for what, _ in self.failures if what.startswith("memory"))
        return "\n".join(
            [
                f"inputs tried      {self.tried}",
                f"refused           {self.refused} (SceneFileError)",
                f"loaded            {self.loaded} (then saved and reloaded equal)",
                f"escapes           {escapes}",
                f"slower than {SLOW_S:g} s  {slow}",
                f"over memory bound {heavy}",
                f"slowest load      {self.slowest_s:.3f} s ({' + '.join(self.slowest)})",
                f"peak memory       {self.peak_bytes / 2**20:.1f} MiB traced in a load "
                f"({self.measured} inputs measured; inputs of 64 KiB or more took at most "
                f"{self.peak_ratio:.1f} bytes per input byte; bound {MEMORY_BASE // 2**20} MiB + "
                f"{MEMORY_PER_BYTE} per byte)",
            ]
        )


_SUSPECT = re.compile(
    r"object is not|has no attribute|unsupported operand|not subscriptable|not iterable|"
    r"index \d+ is out of bounds|NoneType|takes \d+ positional|unexpected keyword|"
    r"could not (?:convert|broadcast)|Traceback"
)
"""Words of Python's own errors: a refusal saying them is a bug that the reader turned into a
problem (it catches the model's TypeError), so the fuzzer counts it as an escape."""


def _load(data: bytes) -> tuple[Scene | None, str]:
    """(the scene, "") or (None, why it is not one) for one input; warnings are errors."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            scene = scene_from_json(data)
        except SceneFileError as error:
            suspect = next((r for _, r in error.problems if _SUSPECT.search(r)), None)
            return (
                None,
                "" if suspect is None else f"escape: a refusal in Python's words: {suspect}",
            )
        except Exception as error:
            return None, _escape(error)
    return scene, ""


def _escape(error: BaseException) -> str:
    where = traceback.extract_tb(error.__traceback__)[-1]
    return (
        f"escape: {type(error).__name__}: {str(error)[:200]} "
        f"({Path(where.filename).name}:{where.lineno})"
    )


def _round_trip(scene: Scene) -> str:
    """ "" if the scene saves and reloads equal (text and dict), else what went wrong."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            text = scene_to_json(scene)
            again = scene_from_json(text)
            if scene_to_dict(again) != scene_to_dict(scene) or scene_to_json(again) != text:
                return "escape: the reloaded scene differs from the loaded one"
        except Exception as error:
            return _escape(error)
    return ""


def _peak(data: bytes) -> int:
    """tracemalloc's peak while loading data (the load again, traced: about 3× slower)."""
    tracemalloc.start()
    try:
        _load(data)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def check(case: Case, report: Report, memory: bool = True) -> None:
    """Load one input (timed), save and reload what loads, and with ``memory`` load it again
    under tracemalloc; record what happened."""
    report.tried += 1
    start = time.perf_counter()
    scene, outcome = _load(case.data)
    elapsed = time.perf_counter() - start
    if scene is not None:
        outcome = _round_trip(scene)
        report.loaded += not outcome
    elif not outcome or outcome.startswith("escape: a refusal"):
        report.refused += 1
    if elapsed > report.slowest_s:
        report.slowest_s, report.slowest = elapsed, case.mutations
    if outcome:
        report.failures.append((outcome, case))
    if elapsed > SLOW_S:
        report.failures.append((f"slow: {elapsed:.2f} s", case))
    if memory:
        peak = _peak(case.data)
        report.measured += 1
        report.peak_bytes = max(report.peak_bytes, peak)
        if len(case.data) >= 2**16:  # the bytes per input byte of inputs large enough to tell
            report.peak_ratio = max(report.peak_ratio, peak / len(case.data))
        if peak > MEMORY_BASE + MEMORY_PER_BYTE * len(case.data):
            report.failures.append((f"memory: {peak / 2**20:.0f} MiB", case))


def run(seed: int, count: int, big: bool = True, memory_every: int = 8) -> Report:
    """Try count inputs of the seed; every ``memory_every``-th one (0: none) is also loaded
    under tracemalloc for its peak."""
    report = Report()
    for number, case in enumerate(cases(seed, count, big)):
        check(case, report, memory=memory_every > 0 and number % memory_every == 0)
    return report


def main(argv: list[str] | None = None) -> int:
    """The command line; exit 1 if any input failed a check."""
    parser = argparse.ArgumentParser(
        prog="python -m tests.fuzz", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--long", action="store_true", help="try 100,000 inputs")
    parser.add_argument("--cases", type=int, default=None, help="how many inputs (default 5,000)")
    parser.add_argument("--seed", type=int, default=1, help="the random seed (default 1)")
    parser.add_argument("--save", type=Path, default=None, help="write failing inputs here")
    parser.add_argument(
        "--memory-every",
        type=int,
        default=8,
        metavar="K",
        help="trace the memory of every K-th input (default 8; 1: all; 0: none)",
    )
    parser.add_argument(
        "--small", action="store_true", help="lists of at most 2,000 items (as the suite runs)"
    )
    args = parser.parse_args(argv)
    count = args.cases if args.cases is not None else (100_000 if args.long else 5_000)
    start = time.perf_counter()
    report = run(args.seed, count, big=not args.small, memory_every=args.memory_every)
    print(f"seed {args.seed}, {'small' if args.small else 'big'} lists")
    print(report.summary())
    print(f"wall time         {time.perf_counter() - start:.0f} s")
    for number, (what, case) in enumerate(report.failures):
        print(f"{what}  [{' + '.join(case.mutations)}] {len(case.data)} bytes")
        if args.save is not None:
            args.save.mkdir(parents=True, exist_ok=True)
            (args.save / f"failure_{number}.json").write_bytes(case.data)
    return 1 if report.failures else 0


if __name__ == "__main__":
    sys.exit(main())
