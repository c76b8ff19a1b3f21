"""Orientation frames along a curve (Frenet, rotation-minimising) and towards a centre of interest.

A frame is a (3, 3) array whose ROWS are tangent, normal and binormal (right-handed: binormal =
tangent × normal, det = +1); many frames are (N, 3, 3). Frames are 3-D: a 2-D curve is embedded
in the plane z = 0 (its Frenet binormal is then ±z). ``look_at`` returns the lecture's camera
rows (u, v, w) instead, whose handedness is explained there.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.curve import Curve, FloatArray, as_parameter

__all__ = [
    "frenet_frames",
    "frenet_tangents",
    "look_at",
    "rotation_minimizing_frames",
    "rotation_minimizing_frames_from",
    "rotation_minimizing_state",
]

TOLERANCE = 1e-9
"""Default relative threshold below which speed or curvature count as zero (see frenet_frames)."""

MAX_GRID_STEPS = 10_000_000
"""Largest integration grid rotation_minimizing_frames builds before refusing the query."""

_MAX_LEVELS = 24
"""Refinement levels of the rotation-minimising integration grid at most."""

_CARRY_STEPS_PER_UNIT = 8
"""Grid density (per unit of u) searched for the normal that straight samples carry."""

_CARRY_MAX_SAMPLES = 200_000
"""Largest grid searched for that normal (long paths get a coarser grid)."""

_DEGENERATE = 1e-8
"""A unit-vector difference or projection shorter than this has no reliable direction."""


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.einsum("...i,...i->...", a, b)


def _length(a: FloatArray) -> FloatArray:
    return np.sqrt(_dot(a, a))


def _evaluate3(curve: Curve, u: FloatArray, n: int) -> FloatArray:
    """The n-th derivative at u as (N, 3) points: a 2-D curve gets z = 0."""
    values = np.asarray(curve.evaluate(u, n), dtype=np.float64).reshape(u.shape[0], -1)
    if values.shape[1] == 3:
        return values
    if values.shape[1] == 2:
        return np.concatenate([values, np.zeros((values.shape[0], 1))], axis=1)
    raise ValueError(f"curve: expected 2-D or 3-D points, got dimension {values.shape[1]}")


def _perpendicular(direction: FloatArray) -> FloatArray:
    """Unit vectors ⟂ each unit row of direction: the world axis least aligned, made orthogonal."""
    axis = np.argmin(np.abs(direction), axis=-1)  # first axis on ties: x, then y, then z
    e = np.zeros_like(direction)
    e[np.arange(direction.shape[0]), axis] = 1.0
    e -= _dot(e, direction)[:, None] * direction
    return e / _length(e)[:, None]


def _carry_index(good: NDArray[np.bool_]) -> NDArray[np.intp] | None:
    """For each sample, the last good index at or before it, else the first good one after.

    None when no sample is good.
    """
    count = good.shape[0]
    if not good.any():
        return None
    index = np.arange(count)
    before = np.maximum.accumulate(np.where(good, index, -1))
    after = np.minimum.accumulate(np.where(good, index, count)[::-1])[::-1]
    return np.where(before >= 0, before, after)


def _tangent_data(
    curve: Curve, u: FloatArray, tolerance: float, bend_too: bool = True
) -> tuple[FloatArray, NDArray[np.bool_], FloatArray, FloatArray]:
    """Return (unit tangents, which are defined, bend vectors, bend scales) at u (without
    ``bend_too``, the bend vectors are zero rows: the tangents alone are wanted).

    Where P' vanishes (|P'| ≤ tolerance·|P''|) the tangent is the one-sided limit from the higher
    derivatives: +P'' (the limit from above), −P'' at or past the domain end (the limit from
    below), or P''' if P'' vanishes too; the bend vector is then P'' × P''' (the limit direction
    of P' × P''), zero if P'' vanishes too. Stationary samples (all derivatives zero) are left
    undefined (zero rows).
    """
    d1 = _evaluate3(curve, u, 1)
    d2 = _evaluate3(curve, u, 2)
    speed = _length(d1)
    accel = _length(d2)
    tangent = d1.copy()
    bend = np.cross(d1, d2) if bend_too else np.zeros_like(d1)
    scale = speed * (speed + accel)
    slow = speed <= tolerance * accel
    if slow.any():
        d2s = d2[slow]
        d3 = _evaluate3(curve, u[slow], 3)
        a2, a3 = accel[slow], _length(d3)
        sign = np.where(u[slow] >= float(curve.domain[1]), -1.0, 1.0)
        use_second = (a2 > tolerance * a3) & (a2 > 0.0)
        tangent[slow] = np.where(use_second[:, None], sign[:, None] * d2s, d3)
        if bend_too:
            bend[slow] = np.where(use_second[:, None], np.cross(d2s, d3), 0.0)
        scale[slow] = a2 * (a2 + a3)
    size = _length(tangent)
    defined = size > 0.0
    tangent[defined] /= size[defined, None]
    return tangent, defined, bend, scale


def _fill_tangents(tangent: FloatArray, defined: NDArray[np.bool_]) -> FloatArray:
    """Give undefined tangents the nearest defined one in array order (previous, else next)."""
    if defined.all():
        return tangent
    source = _carry_index(defined)
    if source is None:
        out = np.zeros_like(tangent)
        out[:, 0] = 1.0
        return out
    return tangent[source]


def _frames_from(tangent: FloatArray, normal: FloatArray) -> FloatArray:
    """Stack rows T, N, B = T × N after making the normal unit and orthogonal to the tangent."""
    normal = normal - _dot(normal, tangent)[:, None] * tangent
    size = _length(normal)
    weak = ~(size > _DEGENERATE)
    if weak.any():
        normal[weak] = _perpendicular(tangent[weak])
        size[weak] = 1.0
    normal /= size[:, None]
    return np.stack([tangent, normal, np.cross(tangent, normal)], axis=1)


def _check_tolerance(tolerance: float) -> float:
    value = float(tolerance)
    if not (math.isfinite(value) and 0.0 < value < 1.0):
        raise ValueError(f"tolerance: expected a number in (0, 1), got {tolerance!r}")
    return value


def _carried_normals(curve: Curve, u: FloatArray, tolerance: float) -> FloatArray:
    """Normals for straight samples at sorted u, taken from a fixed grid over the domain.

    The Frenet normal of the last curved grid point at or before u (else the first after), so a
    frame depends on u alone, never on the other queries: a single-frame evaluation equals a bake.
    A curve straight at every grid point gets the perpendicular of its start tangent.
    """
    start, end = float(curve.domain[0]), float(curve.domain[1])
    count = min(_CARRY_MAX_SAMPLES, math.ceil(max(end - start, 0.0) * _CARRY_STEPS_PER_UNIT) + 1)
    grid = np.linspace(start, end, max(count, 2))
    tangent, defined, bend, scale = _tangent_data(curve, grid, tolerance)
    tangent = _fill_tangents(tangent, defined)
    bend_size = _length(bend)
    curved = np.flatnonzero(defined & (bend_size > tolerance * scale))
    if curved.shape[0] == 0:
        return np.broadcast_to(_perpendicular(tangent[:1]), (u.shape[0], 3)).copy()
    position = np.searchsorted(grid[curved], u, side="right") - 1
    pick = curved[np.maximum(position, 0)]
    return np.cross(bend[pick] / bend_size[pick, None], tangent[pick])


def frenet_frames(curve: Curve, u: ArrayLike, *, tolerance: float = TOLERANCE) -> FloatArray:
    """Frenet frames (rows T, N, B) at u: scalar → (3, 3), (N,) → (N, 3, 3); never NaN.

    T = P'/|P'|, B = (P' × P'')/|P' × P''|, N = B × T. Where the curvature vanishes
    (|P' × P''| ≤ tolerance·|P'|·(|P'| + |P''|): straight parts, inflections, natural ends) the
    normal of the last curved point before it along the curve is carried (projected onto the
    plane ⟂ T), or of the first one after it if the curve starts straight, found on a fixed grid
    over the domain so the frame at u never depends on the other queries; a curve straight
    everywhere gets the perpendicular of its start tangent from the least aligned world axis.
    Where P' = 0 the tangent comes from P'' or P''' (see ``_tangent_data``) or, on a stationary
    stretch, from the neighbouring sample. Unsorted u are processed in sorted order and returned
    in the given order. The frame flips at an inflection: that is the Frenet frame's nature.
    """
    tolerance = _check_tolerance(tolerance)
    values, scalar = as_parameter(u)
    order = np.argsort(values, kind="stable")
    sorted_u = values[order]
    tangent, defined, bend, scale = _tangent_data(curve, sorted_u, tolerance)
    tangent = _fill_tangents(tangent, defined)
    bend_size = _length(bend)
    curved = defined & (bend_size > tolerance * scale)
    normal = np.empty_like(tangent)
    normal[curved] = np.cross(bend[curved] / bend_size[curved, None], tangent[curved])
    straight = ~curved
    if straight.any():
        normal[straight] = _carried_normals(curve, sorted_u[straight], tolerance)
    sorted_frames = _frames_from(tangent, normal)
    frames = np.empty_like(sorted_frames)
    frames[order] = sorted_frames
    return frames[0] if scalar else frames


def frenet_tangents(curve: Curve, u: ArrayLike, *, tolerance: float = TOLERANCE) -> FloatArray:
    """The unit tangents T of ``frenet_frames`` (its rows [..., 0], bit for bit) without the
    normals: a frame whose up comes from elsewhere needs only the direction of travel."""
    tolerance = _check_tolerance(tolerance)
    values, scalar = as_parameter(u)
    order = np.argsort(values, kind="stable")
    tangent, defined, _, _ = _tangent_data(curve, values[order], tolerance, bend_too=False)
    tangent = _fill_tangents(tangent, defined)
    out = np.empty_like(tangent)
    out[order] = tangent
    return out[0] if scalar else out


def _unit(
    vectors: FloatArray, threshold: FloatArray | float, fallback: Callable[[], FloatArray]
) -> FloatArray:
    """Rows of vectors made unit; rows not longer than threshold take fallback()'s rows."""
    size = _length(vectors)
    ok = size > threshold
    if ok.all():
        return vectors / size[:, None]
    out = fallback()
    out[ok] = vectors[ok] / size[ok, None]
    return out


# Rotations inside the double-reflection integrator are unit quaternions kept as four contiguous
# columns (w, x, y, z), Hamilton product, acting as v ↦ q·v·q̄ (internal to this module).
Columns = tuple[FloatArray, FloatArray, FloatArray, FloatArray]


def _reflection_pairs(x0: FloatArray, t0: FloatArray, x1: FloatArray, t1: FloatArray) -> Columns:
    """Rotations of the double reflection step (x0, t0) → (x1, t1), as quaternion columns.

    Reflect in the plane bisecting x0 and x1, then in the plane that maps the reflected t0 to t1
    (Wang, Jüttler, Zheng, Liu 2008). Where the points coincide the first plane bisects t0 and t1
    instead (the minimal rotation t0 → t1), so the step is always a proper rotation. Reflections
    in planes ⟂ e1 then ⟂ e2 compose to the quaternion e2·e1 = (−e2·e1, e2 × e1).
    """
    v1 = x1 - x0
    chord_floor = _DEGENERATE * (_length(x0) + _length(x1))

    def bisector() -> FloatArray:
        return _unit(t0 + t1, _DEGENERATE, lambda: _perpendicular(t0))

    e1 = _unit(v1, chord_floor, bisector)
    t_reflected = t0 - 2.0 * _dot(e1, t0)[:, None] * e1
    e2 = _unit(t1 - t_reflected, _DEGENERATE, lambda: _perpendicular(t1))
    axis = np.cross(e2, e1)
    return (-_dot(e2, e1), axis[:, 0].copy(), axis[:, 1].copy(), axis[:, 2].copy())


def _multiply(p: Columns, q: Columns) -> Columns:
    """Hamilton products p·q of quaternion columns (rotate by q first, then by p)."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return (
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    )


def _rotate(q: Columns, v: FloatArray) -> FloatArray:
    """Rotate rows of v (M, 3) or one (3,) vector by the unit quaternions q: q·v·q̄."""
    w = q[0][:, None]
    axis = np.stack(q[1:], axis=1)
    twice = 2.0 * np.cross(axis, np.broadcast_to(v, axis.shape))
    return v + w * twice + np.cross(axis, twice)


def _prefix_products(steps: Columns) -> Columns:
    """P[i] = steps[i] · steps[i−1] · … · steps[0], by a parallel (Hillis–Steele) scan.

    The double-reflection recurrence r[i+1] = Q[i](r[i]) is sequential, but the Q[i] depend on
    the curve only, so their running product takes log2(M) vectorised rounds instead of M steps.
    Each P[i] comes out the same however many steps follow it.
    """
    w, x, y, z = (column.copy() for column in steps)
    offset = 1
    while offset < w.shape[0]:
        later = (w[offset:], x[offset:], y[offset:], z[offset:])
        earlier = (w[:-offset], x[:-offset], y[:-offset], z[:-offset])
        w[offset:], x[offset:], y[offset:], z[offset:] = _multiply(later, earlier)
        offset *= 2
    return w, x, y, z


def _turning(tangent: FloatArray) -> FloatArray:
    """Angles between consecutive unit tangents (zero where either is undefined, i.e. zero)."""
    chord = _length(np.diff(tangent, axis=0))
    defined = (_length(tangent[:-1]) > 0.5) & (_length(tangent[1:]) > 0.5)
    return np.where(defined, 2.0 * np.arcsin(np.minimum(chord / 2.0, 1.0)), 0.0)


def _integration_grid(
    curve: Curve, base: FloatArray, max_turn: float, tolerance: float
) -> tuple[FloatArray, FloatArray]:
    """Refine the sorted base grid until the tangent turns ≤ max_turn per step; (grid, tangents).

    Each level splits the steps that turn too much into ceil(turn/max_turn) equal parts (at most
    64), down to steps of 2⁻²⁴ of a base step (a true cusp keeps its flip in one step). A step's
    refinement depends only on its own end points, so the grid between two base points is the
    same whatever the extent of the base grid.
    """
    grid = base
    tangent, _, _, _ = _tangent_data(curve, grid, tolerance)
    if grid.shape[0] < 2:
        return grid, tangent
    smallest = float(np.min(np.diff(base))) * 2.0**-24
    for _ in range(_MAX_LEVELS):
        pieces = np.ceil(_turning(tangent) / max_turn)
        split = (pieces > 1.0) & (np.diff(grid) > smallest)
        if not split.any():
            break
        count = np.minimum(pieces[split], 64.0).astype(np.intp)
        left, width = grid[:-1][split], np.diff(grid)[split]
        owner = np.repeat(np.arange(count.shape[0]), count - 1)
        first = np.cumsum(count - 1) - (count - 1)
        j = (np.arange(owner.shape[0]) - first[owner] + 1).astype(np.float64)
        new = left[owner] + width[owner] * (j / count[owner])
        new_tangent, _, _, _ = _tangent_data(curve, new, tolerance)
        order = np.argsort(np.concatenate([grid, new]), kind="stable")
        grid = np.concatenate([grid, new])[order]
        tangent = np.concatenate([tangent, new_tangent])[order]
    return grid, tangent


def rotation_minimizing_frames(
    curve: Curve,
    u: ArrayLike,
    initial_normal: ArrayLike | None = None,
    *,
    steps_per_unit: float = 64,
    max_turn: float = 0.05,
    tolerance: float = TOLERANCE,
) -> FloatArray:
    """Rotation-minimising frames (rows T, N, B) at u by double reflection; no twist about T.

    Integrated from the domain start (backwards for u before it) on a grid of its own: uniform,
    1/steps_per_unit apart, plus the domain end, refined where the tangent turns more than
    ``max_turn`` radians per step (double reflection is 4th-order accurate; sharp turns need the
    refinement). Each query then takes one more double-reflection step from the grid point at or
    below it, so the frame at u depends on u alone, not on the other queries or their spacing.
    The curve is evaluated outside its domain only where u asks for it. ``initial_normal``
    (3-vector, or 2-vector with z = 0) is projected onto the plane ⟂ the start tangent (parallel
    to it, it has no such projection: the world axis least aligned with the tangent is taken
    instead, as ``look_at`` does with an up along the view); by
    default it is the Frenet normal at the start or, where the curve starts straight, the first
    one along the domain (sampled 1/steps_per_unit apart; a straight curve gets the deterministic
    perpendicular of ``frenet_frames``). Tangents as in ``frenet_frames``.
    Scalar u → (3, 3), (N,) → (N, 3, 3).
    """
    tolerance = _check_tolerance(tolerance)
    density = float(steps_per_unit)
    if not (math.isfinite(density) and density > 0.0):
        raise ValueError(f"steps_per_unit: expected a positive number, got {steps_per_unit!r}")
    turn = float(max_turn)
    if not (math.isfinite(turn) and 0.0 < turn <= math.pi):
        raise ValueError(f"max_turn: expected an angle in (0, π] radians, got {max_turn!r}")
    values, scalar = as_parameter(u)
    state = _rmf_state(curve, values, initial_normal, density, turn, tolerance)
    frames = _rmf_query(curve, state, values, tolerance)
    return frames[0] if scalar else frames


RmfState = tuple[FloatArray, FloatArray, FloatArray, FloatArray]
"""Integrated rotation-minimising grid: (grid u, unit tangents, points, normals)."""


def _rmf_state(
    curve: Curve,
    values: FloatArray,
    initial_normal: ArrayLike | None,
    density: float,
    turn: float,
    tolerance: float,
) -> RmfState:
    """The double-reflection integration over the grid that the queries ``values`` need."""
    start = float(curve.domain[0])
    step = 1.0 / density

    offsets = np.floor((values - start) / step)
    low, high = min(0.0, float(offsets.min())), max(0.0, float(offsets.max()) + 1.0)
    if high - low + 1 > MAX_GRID_STEPS:
        raise ValueError(
            f"u: spans {high - low:.0f} grid steps from the domain start {start}, more than "
            f"{MAX_GRID_STEPS}; lower steps_per_unit"
        )
    base = start + np.arange(int(low), int(high) + 1, dtype=np.float64) * step
    end = max(float(curve.domain[1]), start)
    if base[0] <= end <= base[-1]:  # the domain end is always a grid point; never step past it
        base = np.union1d(base, [end])  # unless asked to
        if float(values.max()) <= end:
            base = base[base <= end]
    grid, tangent = _integration_grid(curve, base, turn, tolerance)
    tangent = _fill_tangents(tangent, _length(tangent) > 0.5)
    points = _evaluate3(curve, grid, 0)
    origin = int(np.searchsorted(grid, start))  # the domain start is a base point

    t_start = tangent[origin]
    if initial_normal is None:
        probe = np.minimum(start + np.arange(math.ceil((end - start) * density) + 1) * step, end)
        seed = frenet_frames(curve, probe, tolerance=tolerance)[0, 1]
    else:
        seed = np.asarray(initial_normal, dtype=np.float64)
        if seed.shape == (2,):
            seed = np.append(seed, 0.0)
        if seed.shape != (3,) or not np.all(np.isfinite(seed)):
            raise ValueError(f"initial_normal: expected 3 finite numbers, got {initial_normal!r}")
        if not float(np.linalg.norm(seed)) > 0.0:
            raise ValueError(f"initial_normal: {seed.tolist()} is the zero vector (no direction)")
        projected = seed - float(seed @ t_start) * t_start
        if not float(np.linalg.norm(projected)) > _DEGENERATE * float(np.linalg.norm(seed)):
            seed = _perpendicular(t_start[None])[0]
    normal_start = _frames_from(t_start[None], seed[None])[0, 1]

    normals = np.empty_like(points)
    normals[origin] = normal_start
    index = np.arange(grid.shape[0])
    for chain in (index[origin:], index[origin::-1]):  # forwards, then backwards from the start
        if chain.shape[0] < 2:
            continue
        a, b = chain[:-1], chain[1:]
        products = _prefix_products(_reflection_pairs(points[a], tangent[a], points[b], tangent[b]))
        normals[b] = _rotate(products, normal_start)

    return grid, tangent, points, normals


def _rmf_query(curve: Curve, state: RmfState, values: FloatArray, tolerance: float) -> FloatArray:
    """Frames (N, 3, 3) at values by one more double-reflection step from the grid below each."""
    grid, tangent, points, normals = state
    below = np.clip(np.searchsorted(grid, values, side="right") - 1, 0, grid.shape[0] - 1)
    q_tangent, q_defined, _, _ = _tangent_data(curve, values, tolerance)
    q_tangent[~q_defined] = tangent[below[~q_defined]]
    q_points = _evaluate3(curve, values, 0)
    last = _reflection_pairs(points[below], tangent[below], q_points, q_tangent)
    q_normals = _rotate(last, normals[below])
    return _frames_from(q_tangent, q_normals)


def rotation_minimizing_state(
    curve: Curve,
    initial_normal: ArrayLike | None = None,
    *,
    steps_per_unit: float = 64,
    max_turn: float = 0.05,
    tolerance: float = TOLERANCE,
) -> RmfState:
    """The integration ``rotation_minimizing_frames`` does for a query at the domain end, to be
    reused (``rotation_minimizing_frames_from``) for queries inside the domain."""
    tolerance = _check_tolerance(tolerance)
    density = float(steps_per_unit)
    if not (math.isfinite(density) and density > 0.0):
        raise ValueError(f"steps_per_unit: expected a positive number, got {steps_per_unit!r}")
    turn = float(max_turn)
    if not (math.isfinite(turn) and 0.0 < turn <= math.pi):
        raise ValueError(f"max_turn: expected an angle in (0, π] radians, got {max_turn!r}")
    start = float(curve.domain[0])
    end = max(float(curve.domain[1]), start)
    return _rmf_state(curve, np.array([start, end]), initial_normal, density, turn, tolerance)


def rotation_minimizing_frames_from(
    curve: Curve, state: RmfState, u: ArrayLike, *, tolerance: float = TOLERANCE
) -> FloatArray:
    """``rotation_minimizing_frames`` at u in the domain from a ``rotation_minimizing_state``
    of the same curve and settings (u outside the domain raises ValueError)."""
    tolerance = _check_tolerance(tolerance)
    values, scalar = as_parameter(u)
    start = float(curve.domain[0])
    end = max(float(curve.domain[1]), start)
    if not bool(np.all((values >= start) & (values <= end))):
        raise ValueError(f"u: expected values in the domain [{start}, {end}]")
    frames = _rmf_query(curve, state, values, tolerance)
    return frames[0] if scalar else frames


def look_at(position: ArrayLike, target: ArrayLike, up: ArrayLike = (0.0, 1.0, 0.0)) -> FloatArray:
    """The lecture's centre-of-interest frame: rows u, v, w with w = normalise(target − position),
    u = normalise(w × up), v = u × w.

    u is "right", v the screen "up", w the view direction. u × v = −w, so the rows form a
    LEFT-handed set (det = −1), the lecture's camera convention. As an object's orientation: its
    forward axis is w, its up v, its right u; the proper rotation whose columns are (u, v, −w)
    maps a right-handed camera looking down its −z axis (OpenGL) onto the view. When w is
    parallel to up (looking straight along it) u falls back to the world axis least aligned with
    up, made ⟂ w (the x axis for the default y up: right stays +x as the camera tilts to the pole).
    Positions, targets and ups broadcast: (3,) inputs → (3, 3); any (N, 3) → (N, 3, 3).
    """
    arrays = {}
    for name, value in (("position", position), ("target", target), ("up", up)):
        array = np.asarray(value, dtype=np.float64)
        if array.ndim not in (1, 2) or array.shape[-1] != 3:
            raise ValueError(f"{name}: expected shape (3,) or (N, 3), got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{name}: expected finite numbers")
        arrays[name] = array
    single = all(a.ndim == 1 for a in arrays.values())
    try:
        pos, tgt, upv = (np.atleast_2d(a) for a in np.broadcast_arrays(*arrays.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {v.shape}" for k, v in arrays.items())
        raise ValueError(f"position, target, up: shapes do not broadcast: {shapes}") from None
    view = tgt - pos
    distance = _length(view)
    coincident = ~(distance > 0.0)
    if coincident.any():
        i = int(np.argmax(coincident))
        raise ValueError(
            f"position, target: coincide at index {i} ({pos[i].tolist()}), no view direction"
        )
    up_size = _length(upv)
    if not np.all(up_size > 0.0):
        raise ValueError("up: expected a non-zero vector")
    w = view / distance[:, None]
    up_unit = upv / up_size[:, None]
    right = np.cross(w, up_unit)
    size = _length(right)
    pole = ~(size > 1e-10)
    if pole.any():
        fallback = np.zeros((int(pole.sum()), 3))
        axis = np.argmin(np.abs(up_unit[pole]), axis=-1)
        fallback[np.arange(fallback.shape[0]), axis] = 1.0
        wp = w[pole]
        fallback -= _dot(fallback, wp)[:, None] * wp
        right[pole] = fallback
        size[pole] = _length(fallback)
    right /= size[:, None]
    frames = np.stack([right, np.cross(right, w), w], axis=1)
    return frames[0] if single else frames
