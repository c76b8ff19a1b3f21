"""Bézier handles of animation keys, computed the way Blender's graph editor computes them.

A track is a chain of cubic Bézier segments in (frame, value); each key's tangent mode says how its
two handles (left, right) are found. ``compute_handles`` does that for a whole track at once:

- ``auto``: Blender's classic auto handles (calchandleNurb_intern, no smoothing). The direction is
  (next − key)/Δb + (key − prev)/Δa with Δ the frame gaps, i.e. the mean of the two secant slopes;
  each handle's frame length is its own gap / 2.5614, a gap first capped at 5× the other.
- ``auto-clamped``: as ``auto``, then an interior key that is a local extremum (or equals a
  neighbour's value) gets flat handles; otherwise a handle that would pass its neighbour's value is
  clamped to it and the opposite one re-aligned collinear. End keys are not clamped.
- ``natural``: C2 (a cubic spline in the frame) through each run of consecutive natural keys joined
  by ``bezier`` segments of positive length; the run's first and last keys are natural ends (zero
  second derivative). Handles sit a third of the gap away. A run of one key takes the slope of the
  natural spline through it and its neighbours, (Δb·sa + Δa·sb)/(Δa + Δb) with sa, sb the secant
  slopes, or the one secant next to it, or 0.
- ``flat``: horizontal, frame lengths as ``auto`` would give. ``linear``: Blender's vector handles,
  a third of the way to the neighbour. ``aligned`` and ``free``: the stored handles, with a handle
  on the wrong side of its key moved onto the key's frame (its value kept), as Blender does.

End keys see a phantom neighbour mirrored through them, so their auto handles point at the real
neighbour with a frame length 0.3904·gap (and vector handles continue the line). Extrapolation:
``auto``/``auto-clamped`` end keys are flattened under constant extrapolation, as Blender does.
Blender has one extrapolation per curve and a cycle (``cycle``, ``cycle-offset``, ``oscillate``)
is a Cycles modifier over it: with a cycle on one side only, the other side's mode decides for both
end keys; with cycles on both sides and no wrap (below) both are flattened (Blender's default
extrapolation, constant, under the modifier); without cycles each side decides for its end key,
flattening it unless it extrapolates ``linear``. When both sides cycle (``cycle`` or
``cycle-offset``) and both end keys are auto/auto-clamped, the ends are computed through the wrap:
the first key's previous neighbour is key k−2 shifted by (first − last) in frame *and value*, the
last key's next is key 1 shifted by (last − first), for both cycle kinds, exactly as Blender's
BKE_fcurve_handles_recalc_ex does; then if either end key is clamped flat as an extremum (or the
keys next to the wrap share a frame) both end keys are flattened.

``smoothing="continuous-acceleration"`` (Blender's FCURVE_SMOOTH_CONT_ACCEL, the default for new
F-curves in 3.x; BKE_nurb_handle_smooth_fcurve): auto and auto-clamped handles first sit at a
third of their gap along the same direction (no 5× cap), flat, flattened and clamped-flat keys as
above. Then each run of free auto keys (auto/auto-clamped, not flattened, not sharing a frame) is
solved together with the keys bounding it: one tridiagonal system in the handles' values, x kept
at thirds, so the acceleration is continuous at every inner key. A run's end key is solved with
zero acceleration when it is a vector (``linear``) key or a free end key of the track (its outer
handle then mirrors the inner one); any other end key keeps its handle, which the system uses as
it is (a frame reach other than a third of the gap corrects the next equation). Auto-clamped keys
keep each handle between their value and the neighbour's (the solve locks a handle that would
pass it, Blender's tridiagonal_solve_with_limits). With a wrap and free end keys the runs go
through the wrap, and a track of free auto keys only is one cyclic system. Runs of auto keys give
the natural cubic spline (linear extrapolation), the clamped one (constant: flat ends) and the
periodic one (cycles), each through the keys. ``flat`` keys take the thirds reach too.

A single key gets flat handles one frame each side. A key whose two neighbours (real or phantom)
share its frame gets zero-length handles (Blender would keep the previous ones); other equal frames
count as a gap of 1 in auto handles, as in Blender, and end natural runs.

Handles that reach past the neighbouring key are not changed here, nor when stored: Blender keeps
each handle only on its own side of its key (``clamp_handle_frame``), and ``correct_segment``
shortens a copy at evaluation (BKE_fcurve_correct_bezpart).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core import validate
from core.curve import FloatArray

__all__ = [
    "EXTRAPOLATIONS",
    "SMOOTHINGS",
    "TANGENT_MODES",
    "HandleCache",
    "align_opposite",
    "clamp_handle_frame",
    "compute_handles",
    "correct_segment",
]

TANGENT_MODES: tuple[str, ...] = (
    "auto-clamped",
    "auto",
    "natural",
    "flat",
    "linear",
    "aligned",
    "free",
)

EXTRAPOLATIONS = ("constant", "linear", "cycle", "cycle-offset", "oscillate")
"""Extrapolation modes before the first and after the last key (one per side)."""
SMOOTHINGS = ("none", "continuous-acceleration")
"""Auto-handle smoothing of a whole track (Blender's F-curve auto_smoothing): none or continuous
acceleration."""
_CYCLIC = ("cycle", "cycle-offset")
_MODIFIER_CYCLES = ("cycle", "cycle-offset", "oscillate")  # Blender's Cycles modifier modes
_AUTO_FACTOR = 2.5614  # Blender's handle-length divisor: 1/2.5614 ≈ 0.3904 of a gap
_GAP_CAP = 5.0  # a gap counts at most 5× the other one
_SINGLE_KEY_REACH = 1.0  # frames, the handles of a lone key (Blender's insert_vert_fcurve)

BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int8]
IndexArray = NDArray[np.intp]


def compute_handles(
    frames: ArrayLike,
    values: ArrayLike,
    tangents: Sequence[str] | NDArray[np.integer],
    interpolations: Sequence[str] | NDArray[np.bool_],
    left: ArrayLike,
    right: ArrayLike,
    extrapolation: tuple[str, str] | str = ("constant", "constant"),
    smoothing: str = "none",
    cache: HandleCache | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Return the (left, right) handles, each (k, 2) as (frame, value), of every key of a track.

    ``tangents``: a mode name per key, or an integer array of indices into ``TANGENT_MODES``;
    ``interpolations``: a name per key, or a boolean array, True where the segment is Bézier
    (the arrays are what a track stores: no names made and read back on every edit).

    Keys are computed per their tangent mode (module docstring); aligned/free keys keep ``left`` and
    ``right`` (only their rows are read). Frames must be non-decreasing (equal frames count as a gap
    of 1 in auto handles, as in Blender). ``smoothing`` is one of ``SMOOTHINGS``: "none" (the
    classic auto handles) or "continuous-acceleration" (module docstring). ``cache``: what an
    earlier call on the same key frames found from the frames alone, reused (``HandleCache``).
    """
    f = _as_column(frames, "frames")
    k = f.size
    v = _as_column(values, "values", k)
    codes = _as_codes(tangents, "tangents", k, TANGENT_MODES)
    if isinstance(interpolations, np.ndarray) and interpolations.dtype == np.bool_:
        if interpolations.shape != (k,):
            raise ValueError(f"interpolations: expected {k} flags, got {interpolations.shape}")
        bezier = interpolations
    else:
        names = validate.names_per_key(interpolations, "interpolations", k, None)
        bezier = np.fromiter(map("bezier".__eq__, names), bool, k)
    stored_left = _as_handles(left, "left", k)
    stored_right = _as_handles(right, "right", k)
    before, after = _as_extrapolation(extrapolation)
    validate.choice(smoothing, SMOOTHINGS, "smoothing")
    smooth = smoothing == "continuous-acceleration"
    if k > 1 and np.any(np.diff(f) < 0.0):
        bad = int(np.argmax(np.diff(f) < 0.0))
        raise ValueError(
            f"frames: expected non-decreasing frames, got {f[bad]!r} before {f[bad + 1]!r}"
        )

    modes = {name: codes == code for code, name in enumerate(TANGENT_MODES)}
    kept = modes["aligned"] | modes["free"]
    rows = np.flatnonzero(kept)  # (only their stored handles are read)
    for name, stored in (("left", stored_left), ("right", stored_right)):
        finite = np.isfinite(stored[rows]).all(axis=1)
        if not finite.all():
            bad = int(rows[np.argmin(finite)])
            raise ValueError(
                f"{name}[{bad}]: expected finite handles for an aligned or free key, "
                f"got {stored[bad].tolist()}"
            )

    out_left = np.zeros((k, 2))
    out_right = np.zeros((k, 2))
    if np.any(kept):  # (each masked step below is skipped where its mode is absent)
        out_left[kept] = stored_left[kept]
        out_right[kept] = stored_right[kept]
        out_left[kept, 0] = np.minimum(out_left[kept, 0], f[kept])
        out_right[kept, 0] = np.maximum(out_right[kept, 0], f[kept])

    computed = ~kept
    if k == 1:
        out_left[computed] = (f[0] - _SINGLE_KEY_REACH, v[0])
        out_right[computed] = (f[0] + _SINGLE_KEY_REACH, v[0])
        return out_left, out_right

    is_auto = modes["auto"] | modes["auto-clamped"]
    wrap = before in _CYCLIC and after in _CYCLIC and bool(is_auto[0] and is_auto[-1])
    spacing = cache.spacing(f, wrap, smooth) if cache is not None else _Spacing(f, wrap, smooth)
    px, nx = spacing.px, spacing.nx
    py, ny = _neighbour_values(v, wrap)
    has_both = np.ones(k, dtype=bool)
    if not wrap:
        has_both[[0, -1]] = False

    auto_left, auto_right, extremum = _auto_handles(
        spacing, v, py, ny, modes["auto-clamped"] & has_both
    )

    ends_flat = np.zeros(k, dtype=bool)
    if wrap:
        if extremum[0] or extremum[-1] or f[1] <= f[0] or f[-1] <= f[-2]:
            ends_flat[[0, -1]] = True
    else:
        flatten_first, flatten_last = _flattened_ends(before, after)
        ends_flat[0] = is_auto[0] and flatten_first
        ends_flat[-1] = is_auto[-1] and flatten_last
    auto_left[ends_flat, 1] = v[ends_flat]
    auto_right[ends_flat, 1] = v[ends_flat]

    flat = modes["flat"]
    if np.any(flat):
        auto_left[flat, 1] = v[flat]
        auto_right[flat, 1] = v[flat]
    use_auto = is_auto | flat
    if np.all(use_auto):
        out_left, out_right = auto_left, auto_right
    else:
        out_left[use_auto] = auto_left[use_auto]
        out_right[use_auto] = auto_right[use_auto]

    vector = modes["linear"]
    if np.any(vector):
        out_left[vector, 0] = (f - (f - px) / 3.0)[vector]
        out_left[vector, 1] = (v - (v - py) / 3.0)[vector]
        out_right[vector, 0] = (f + (nx - f) / 3.0)[vector]
        out_right[vector, 1] = (v + (ny - v) / 3.0)[vector]

    natural = modes["natural"]
    if np.any(natural):
        slope = _natural_slopes(f, v, natural, bezier)
        reach_left = (f - px) / 3.0
        reach_right = (nx - f) / 3.0
        out_left[natural, 0] = (f - reach_left)[natural]
        out_left[natural, 1] = (v - slope * reach_left)[natural]
        out_right[natural, 0] = (f + reach_right)[natural]
        out_right[natural, 1] = (v + slope * reach_right)[natural]
    if smooth:
        # Blender's "locked" auto keys: clamped flat as extrema, flattened ends, shared frames.
        shared = np.zeros(k, dtype=bool)
        step = f[1:] <= f[:-1]
        shared[1:] |= step
        shared[:-1] |= step
        if wrap:
            shared[0] |= f[-1] <= f[-2]
        free = is_auto & ~(extremum | ends_flat | shared)
        _smooth(f, v, out_left, out_right, free, vector, modes["auto-clamped"], wrap)
    return out_left, out_right


def clamp_handle_frame(
    key_frame: float, side: str, handle: ArrayLike, neighbour_frame: float | None = None
) -> tuple[float, float]:
    """Return a dragged handle with its frame kept on its own side of its key (and optionally
    short of the neighbouring key).

    A handle on the wrong side lands on the key's frame, its value kept, as Blender stores it
    (BKE_fcurve_handles_recalc_ex); ``Track`` stops there (``neighbour_frame`` None) and leaves a
    handle reaching past the neighbour to ``correct_segment``. With ``neighbour_frame`` the frame is
    also clamped to it, the value kept: a stricter limit that changes the handle's direction.
    """
    if side not in ("left", "right"):
        raise ValueError(f"side: expected 'left' or 'right', got {side!r}")
    point = np.asarray(handle, dtype=np.float64)
    if point.shape != (2,) or not np.all(np.isfinite(point)):
        raise ValueError(f"handle: expected a finite (frame, value) pair, got {handle!r}")
    key = float(key_frame)
    if not np.isfinite(key):
        raise ValueError(f"key_frame: expected a finite frame, got {key_frame!r}")
    sign = 1.0 if side == "right" else -1.0
    x = float(point[0])
    if sign * (x - key) < 0.0:
        x = key
    if neighbour_frame is not None:
        limit = float(neighbour_frame)
        if not np.isfinite(limit) or sign * (limit - key) < 0.0:
            raise ValueError(
                f"neighbour_frame: expected a finite frame on the {side} of {key}, "
                f"got {neighbour_frame!r}"
            )
        if sign * (x - limit) > 0.0:
            x = limit
    return x, float(point[1])


def align_opposite(
    key: ArrayLike, moved_handle: ArrayLike, opposite_handle: ArrayLike
) -> FloatArray:
    """Return the opposite handle turned collinear with the moved one, its length kept.

    Lengths are Euclidean in (frame, value), as Blender's aligned handles. A moved handle on the
    key (no direction) leaves the opposite one as it is. Broadcasts over (..., 2) arrays.
    """
    p = _as_pairs(key, "key")
    moved = _as_pairs(moved_handle, "moved_handle")
    opposite = _as_pairs(opposite_handle, "opposite_handle")
    p, moved, opposite = np.broadcast_arrays(p, moved, opposite)
    direction = p - moved
    moved_length = np.hypot(direction[..., 0], direction[..., 1])
    offset = opposite - p
    opposite_length = np.hypot(offset[..., 0], offset[..., 1])
    scale = np.zeros_like(moved_length)
    usable = moved_length > 1e-12 * (1.0 + np.hypot(p[..., 0], p[..., 1]))
    np.divide(opposite_length, moved_length, out=scale, where=usable)
    aligned = p + scale[..., None] * direction
    return np.where(usable[..., None], aligned, opposite)


def correct_segment(
    p0: ArrayLike, h0: ArrayLike, h1: ArrayLike, p1: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Return (h0', h1') so the segment p0, h0, h1, p1 stays a function of the frame.

    Blender's BKE_fcurve_correct_bezpart: a handle whose frame length exceeds the segment's is
    scaled toward its key to that length (direction kept); first a handle on the wrong side of its
    key moves onto the key's frame. Valid segments come back unchanged. Broadcasts over (..., 2).
    """
    a = _as_pairs(p0, "p0")
    b = _as_pairs(h0, "h0")
    c = _as_pairs(h1, "h1")
    d = _as_pairs(p1, "p1")
    a, b, c, d = np.broadcast_arrays(a, b, c, d)
    if np.any(d[..., 0] < a[..., 0]):
        raise ValueError("p1: expected each segment's end frame ≥ its start frame p0")
    b = b.copy()
    c = c.copy()
    b[..., 0] = np.maximum(b[..., 0], a[..., 0])
    c[..., 0] = np.minimum(c[..., 0], d[..., 0])
    span = d[..., 0] - a[..., 0]
    reach0 = b[..., 0] - a[..., 0]
    reach1 = d[..., 0] - c[..., 0]
    long0 = reach0 > span
    long1 = reach1 > span
    if np.any(long0):  # (most curves have none: nothing to scale)
        fac0 = np.ones_like(span)
        np.divide(span, reach0, out=fac0, where=long0)
        b = np.where(long0[..., None], a + fac0[..., None] * (b - a), b)
        # A shortened handle ends exactly on the other key's frame, free of rounding.
        b[..., 0] = np.where(long0, d[..., 0], b[..., 0])
    if np.any(long1):
        fac1 = np.ones_like(span)
        np.divide(span, reach1, out=fac1, where=long1)
        c = np.where(long1[..., None], d + fac1[..., None] * (c - d), c)
        c[..., 0] = np.where(long1, a[..., 0], c[..., 0])
    return b, c


# --- helpers -----------------------------------------------------------------------------------


class HandleCache:
    """What ``compute_handles`` found from a track's key frames alone (the neighbours' frames,
    the gaps, the auto handles' frame reach), kept for its next calls on the same frames: the
    steps of a value edit (a slider, a value drag) redo only what the values decide.

    The frames are compared with a copy kept here, so a changed frame is never served stale;
    the rest is kept only once the same frames came twice (a track computed once, as a loaded
    scene's are, holds just that copy).
    """

    __slots__ = ("_entry",)

    def __init__(self) -> None:
        self._entry: tuple[FloatArray, bool, bool, _Spacing | None] | None = None

    def spacing(self, frames: FloatArray, wrap: bool, smooth: bool) -> _Spacing:
        """The frame-only part of the handles for these frames (found again if they differ)."""
        entry = self._entry
        if entry is not None:
            kept, kept_wrap, kept_smooth, found = entry
            if (kept_wrap, kept_smooth) == (wrap, smooth) and np.array_equal(kept, frames):
                if found is None:
                    found = _Spacing(frames, wrap, smooth)
                    self._entry = (kept, wrap, smooth, found)
                return found
        self._entry = (frames.copy(), wrap, smooth, None)
        return _Spacing(frames, wrap, smooth)


class _Spacing:
    """Per key, from the frames alone: the previous and next key's frames (real, wrapped or
    mirrored phantoms) and the auto handles' frame geometry (``_auto_handles``)."""

    __slots__ = (
        "f",
        "gap_a",
        "gap_b",
        "left_x",
        "nx",
        "px",
        "reach_a",
        "reach_b",
        "reach_left",
        "reach_right",
        "right_x",
        "usable",
    )

    def __init__(self, f: FloatArray, wrap: bool, smooth: bool) -> None:
        px = np.empty_like(f)
        nx = np.empty_like(f)
        px[1:] = f[:-1]
        nx[:-1] = f[1:]
        if wrap:
            shift_x = f[-1] - f[0]
            px[0] = f[-2] - shift_x
            nx[-1] = f[1] + shift_x
        else:
            px[0] = 2.0 * f[0] - f[1]
            nx[-1] = 2.0 * f[-1] - f[-2]
        ax = f - px
        bx = nx - f
        gap_a = np.where(ax == 0.0, 1.0, ax)
        gap_b = np.where(bx == 0.0, 1.0, bx)
        tx = bx / gap_b + ax / gap_a
        if smooth:
            norm = np.full_like(f, 6.0)
            capped_a, capped_b = gap_a, gap_b
        else:
            norm = tx * _AUTO_FACTOR
            capped_a = np.minimum(gap_a, _GAP_CAP * gap_b)
            capped_b = np.minimum(gap_b, _GAP_CAP * capped_a)
        reach_a = np.zeros_like(f)
        reach_b = np.zeros_like(f)
        usable = norm != 0.0  # both gaps zero: zero-length handles (Blender keeps the old ones)
        np.divide(capped_a, norm, out=reach_a, where=usable)
        np.divide(capped_b, norm, out=reach_b, where=usable)
        self.f, self.px, self.nx = f, px, nx
        self.gap_a, self.gap_b = gap_a, gap_b  # (uncapped: the direction's secants)
        self.reach_a, self.reach_b, self.usable = reach_a, reach_b, usable
        self.left_x = f - tx * reach_a
        self.right_x = f + tx * reach_b
        self.reach_left = self.left_x - f  # negative
        self.reach_right = f - self.right_x  # negative


def _neighbour_values(v: FloatArray, wrap: bool) -> tuple[FloatArray, FloatArray]:
    """The previous and next key's values of every key, as ``_Spacing`` finds their frames."""
    py = np.empty_like(v)
    ny = np.empty_like(v)
    py[1:] = v[:-1]
    ny[:-1] = v[1:]
    if wrap:
        shift_y = v[-1] - v[0]
        py[0] = v[-2] - shift_y
        ny[-1] = v[1] + shift_y
    else:
        py[0] = 2.0 * v[0] - v[1]
        ny[-1] = 2.0 * v[-1] - v[-2]
    return py, ny


def _auto_handles(
    spacing: _Spacing, v: FloatArray, py: FloatArray, ny: FloatArray, clamp: BoolArray
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Blender's auto handles for every key, clamped where ``clamp`` (auto-clamped, two neighbours).

    With smoothing (continuous acceleration, in ``spacing``) the direction is the same but each
    handle's frame length is a third of its own gap, uncapped (calchandleNurb_intern's len = 6):
    the solve of ``_smooth`` then sets the values. Returns (left, right, extremum): extremum
    marks the auto-clamped keys flattened as extrema.
    """
    ay = v - py
    by = ny - v
    ty = by / spacing.gap_b + ay / spacing.gap_a
    left = np.empty((v.size, 2))
    right = np.empty((v.size, 2))
    left[:, 0] = spacing.left_x
    right[:, 0] = spacing.right_x
    left_y = v - ty * spacing.reach_a
    right_y = v + ty * spacing.reach_b

    clamped = clamp & spacing.usable
    if clamped.any():
        below_a, below_b = py - v, ny - v
        extremum = clamped & (
            ((below_a <= 0.0) & (below_b <= 0.0)) | ((below_a >= 0.0) & (below_b >= 0.0))
        )
        slope_key = clamped & ~extremum
        rising = below_a <= 0.0
        left_over = slope_key & np.where(rising, py > left_y, py < left_y)
        right_over = slope_key & np.where(rising, ny < right_y, ny > right_y)
        left_y = np.where(left_over, py, left_y)
        right_y = np.where(right_over, ny, right_y)
        reach_left, reach_right = spacing.reach_left, spacing.reach_right
        realign_right = np.zeros_like(v)
        realign_left = np.zeros_like(v)
        np.divide(v - left_y, reach_left, out=realign_right, where=left_over)
        np.divide(v - right_y, reach_right, out=realign_left, where=right_over)
        right_y = np.where(left_over, v + realign_right * reach_right, right_y)
        left_y = np.where(right_over & ~left_over, v + realign_left * reach_left, left_y)
        left_y = np.where(extremum, v, left_y)
        right_y = np.where(extremum, v, right_y)
    else:
        extremum = clamped
    left[:, 1] = left_y
    right[:, 1] = right_y
    return left, right, extremum


def _smooth(
    f: FloatArray,
    v: FloatArray,
    left: FloatArray,
    right: FloatArray,
    free: BoolArray,
    vector: BoolArray,
    clamped: BoolArray,
    wrap: bool,
) -> None:
    """Blender's continuous-acceleration pass (BKE_nurb_handle_smooth_fcurve), in place.

    Each run of free auto keys, with the keys that bound it, is one tridiagonal system in the
    handles' value offsets h (right handle: key + h, left: key − h/l, l the ratio of the gaps, x
    at thirds), C2 at the inner keys (bezier_eq_continuous). A run's end key is solved with zero
    acceleration if it is a vector key or a free end of the curve (its outer handle mirrored),
    else its handle is fixed and a handle reaching other than a third of the gap corrects the next
    equation (bezier_calc_handle_adj). Auto-clamped keys bound their h so no handle passes a
    neighbour's value or turns back (bezier_clamp, tridiagonal_solve_with_limits). With a wrap and
    both end keys free the runs go through it; if every key is free the track is one cyclic system.
    All runs are solved at once, block by block of a single system.
    """
    k = f.size
    cyclic = wrap and bool(free[0] and free[-1])
    full = cyclic and bool(free[1:-1].all())
    if cyclic:
        # The cycle's points: keys 0 … k−1 (k−1 is key 0 one period on), then 1 … k−1 again.
        ex = np.concatenate([f, f[1:] + (f[-1] - f[0])])
        ey = np.concatenate([v, v[1:] + (v[-1] - v[0])])
        ekey = np.concatenate([np.arange(k), np.arange(1, k)])
    else:
        ex, ey, ekey = f, v, np.arange(k)
    if full:
        starts, ends = np.array([0]), np.array([k - 1])
    elif cyclic:
        fixed = np.flatnonzero(~free[1:-1]) + 1
        starts, ends = fixed, np.append(fixed[1:], fixed[0] + k - 1)
    else:
        bound = ~free
        bound[[0, -1]] = True
        bounds = np.flatnonzero(bound)
        starts, ends = bounds[:-1], bounds[1:]
    solve_first = vector[ekey[starts]] | ((starts == 0) & free[0])
    solve_last = vector[ekey[ends]] | ((ends == k - 1) & free[-1])
    count = ends - starts + 1
    keep = full | (count > 2) | (solve_first != solve_last)
    starts, ends, count = starts[keep], ends[keep], count[keep]
    solve_first, solve_last = solve_first[keep] | full, solve_last[keep] | full
    if starts.size == 0:
        return

    # One row per point of every run: its run, its place in the run, its point of the cycle.
    runs = starts.size
    run = np.repeat(np.arange(runs), count)
    first_row = np.cumsum(count) - count
    i = np.arange(run.size) - first_row[run]
    pos = starts[run] + i
    key = ekey[pos]
    head, tail = i == 0, i == count[run] - 1
    dx = np.ones(run.size)
    dy = np.zeros(run.size)
    dx[~head] = np.diff(ex)[pos[~head] - 1]
    dy[~head] = np.diff(ey)[pos[~head] - 1]
    if full:
        dx[0], dy[0] = dx[-1], dy[-1]
    if np.any(dx <= 0.0):
        # Keys sharing a frame are locked in Blender; a run with a zero gap has no solution.
        bad = np.zeros(runs, dtype=bool)
        bad[run[dx <= 0.0]] = True
        rows = ~bad[run]
        keep_runs = np.flatnonzero(~bad)
        if keep_runs.size == 0:
            return
        starts, ends, count = starts[keep_runs], ends[keep_runs], count[keep_runs]
        solve_first, solve_last = solve_first[keep_runs], solve_last[keep_runs]
        runs = keep_runs.size
        run = np.repeat(np.arange(runs), count)
        first_row = np.cumsum(count) - count
        i, pos, key, head, tail = i[rows], pos[rows], key[rows], head[rows], tail[rows]
        dx, dy = dx[rows], dy[rows]
    following = np.append(dx[1:], 1.0)
    following_dy = np.append(dy[1:], 0.0)
    ratio = np.ones(run.size)
    inner = ~head & ~tail
    ratio[inner] = following[inner] / dx[inner]
    if full:
        ratio[0] = ratio[-1] = dx[1] / dx[0]
    ratio_next = np.append(ratio[1:], 1.0)

    # bezier_eq_continuous everywhere, then the runs' end rows.
    a = ratio * ratio
    b = 2.0 * (ratio + 1.0)
    c = 1.0 / ratio_next
    d = dy * ratio * ratio + following_dy
    lock = np.zeros(run.size, dtype=bool)
    if not full:
        head_rows, tail_rows = first_row, first_row + count - 1
        a[head_rows] = c[tail_rows] = 0.0
        right_end = head_rows[solve_first]  # bezier_eq_noaccel_right
        b[right_end], d[right_end] = 2.0, dy[right_end + 1]
        left_end = tail_rows[solve_last]  # bezier_eq_noaccel_left, l = 1 there
        a[left_end], b[left_end], d[left_end] = 1.0, 2.0, dy[left_end]
        # A fixed end handle is its own value (bezier_lock_unknown); one reaching other than a
        # third of the gap corrects the next point's equation (bezier_calc_handle_adj).
        j = key[head_rows]
        head_adjust = _lock_fixed(
            right[j, 0] - f[j], right[j, 1] - v[j], dx[head_rows + 1], ~solve_first
        )
        j = key[tail_rows]
        tail_adjust = _lock_fixed(f[j] - left[j, 0], v[j] - left[j, 1], dx[tail_rows], ~solve_last)
        for rows, fixed, (rise, _) in (
            (head_rows, ~solve_first, head_adjust),
            (tail_rows, ~solve_last, tail_adjust),
        ):
            fixed_rows = rows[fixed]
            lock[fixed_rows] = True
            a[fixed_rows] = c[fixed_rows] = 0.0
            b[fixed_rows], d[fixed_rows] = 1.0, rise[fixed]
        corrected = ~solve_first & ((count > 2) | solve_last)
        rows = head_rows[corrected] + 1
        b[rows] += ratio[rows] * head_adjust[1][corrected]
        corrected = ~solve_last & ((count > 2) | solve_first)
        b[tail_rows[corrected] - 1] += tail_adjust[1][corrected]

    # bezier_clamp: an auto-clamped point's h stays between 0 and each side's rise.
    flag = clamped[key]
    if cyclic:
        flag = flag | ((pos == k - 1) & bool(clamped[0]))
    high = np.full(run.size, np.inf)
    low = np.full(run.size, -np.inf)
    for rise, has in ((following_dy, ~tail), (dy * ratio, ~head)):
        limited = flag & has
        high[limited] = np.minimum(high[limited], np.maximum(rise[limited], 0.0))
        low[limited] = np.maximum(low[limited], np.minimum(rise[limited], 0.0))
    if full:
        low[0], high[0] = max(low[0], low[-1]), min(high[0], high[-1])
        solved_rows = run.size - 1
        h, ok = _solve_limited(
            a[:solved_rows], b[:solved_rows], c[:solved_rows], d[:solved_rows],
            low[:solved_rows], high[:solved_rows], lock[:solved_rows],
            run[:solved_rows], 1, cyclic=True,
        )  # fmt: skip
        h = np.append(h, h[0])
    else:
        h, ok = _solve_limited(a, b, c, d, low, high, lock, run, runs, cyclic=False)

    # bezier_output_handle: values only (frames stay at thirds), mirrored at the curve's ends.
    good = ok[run]
    rows = np.flatnonzero(good & inner)
    wrapped = pos[rows] == k - 1  # key k − 1 here, its right handle on key 0
    lefts = key[rows]
    left[lefts, 1] = v[lefts] - h[rows] / ratio[rows]
    rights = np.where(wrapped, 0, key[rows])
    right[rights, 1] = v[rights] + h[rows]
    mirror_right = lefts[wrapped]
    mirror_left = rights[wrapped]
    ok_first, ok_last = ok & solve_first, ok & solve_last
    rows = first_row[ok_first]
    j = key[rows]
    right[j, 1] = v[j] + h[rows]
    mirror_left = np.concatenate([mirror_left, j[starts[ok_first] == 0]])
    rows = (first_row + count - 1)[ok_last]
    j = key[rows]
    left[j, 1] = v[j] - h[rows] / ratio[rows]
    mirror_right = np.concatenate([mirror_right, j[ends[ok_last] == k - 1]])
    point = np.column_stack([f, v])
    left[mirror_left] = 2.0 * point[mirror_left] - right[mirror_left]
    right[mirror_right] = 2.0 * point[mirror_right] - left[mirror_right]


def _lock_fixed(
    reach: FloatArray, rise: FloatArray, gap: FloatArray, fixed: BoolArray
) -> tuple[FloatArray, FloatArray]:
    """bezier_calc_handle_adj for the fixed end handles of runs: (the handle's value offset, the
    correction 1 − 3·reach/gap of the next equation), a handle that overlaps a third-of-the-gap
    handle in frame scaled to fit first; zeros where not ``fixed``."""
    fac = np.ones_like(gap)
    np.divide(gap, reach + gap / 3.0, out=fac, where=fixed)
    shrink = np.minimum(fac, 1.0)
    adjust = np.zeros_like(gap)
    np.subtract(1.0, 3.0 * reach * shrink / gap, out=adjust, where=fixed)
    return np.where(fixed, rise * shrink, 0.0), adjust


def _solve_limited(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    d: FloatArray,
    low: FloatArray,
    high: FloatArray,
    lock: BoolArray,
    run: IndexArray,
    runs: int,
    cyclic: bool,
) -> tuple[FloatArray, BoolArray]:
    """Blender's tridiagonal_solve_with_limits for many runs at once (rows grouped by ``run``).

    Solve; in each run lock the rows outside [low, high] at the limit they pass (those whose
    limit is not 0 first, if any); when a run locks nothing, release locked rows whose equation
    pulls them back inside (twice at most each); a run is done when nothing overshoots or moves.
    Returns h and whether each run's solve was finite (Blender keeps the old handles if not).
    """
    a0, b0, c0, d0 = a, b, c, d
    a, b, c, d = a.copy(), b.copy(), c.copy(), d.copy()
    pinned = np.zeros(a.size, dtype=bool)  # rows locked by a limit (not the fixed ends)
    releases = np.zeros(a.size, dtype=np.int8)
    ok = np.ones(runs, dtype=bool)
    h = np.zeros(a.size)
    solve = _solve_cyclic_tridiagonal if cyclic else _solve_tridiagonal
    rows = np.arange(a.size)  # the rows of the runs still going: whole runs, so one system
    while rows.size:
        head, length = _run_heads(run[rows])
        x = solve(a[rows], b[rows], c[rows], d[rows])
        finite = np.logical_and.reduceat(np.isfinite(x), head)
        if not finite.all():
            ok[run[rows[head[~finite]]]] = False
            keep = np.repeat(finite, length)
            rows, x = rows[keep], x[keep]
            if rows.size == 0:
                break
            head, length = _run_heads(run[rows])
        held = lock[rows] | pinned[rows]
        x[held] = d[rows][held]  # a locked row is its value exactly
        h[rows] = x
        lo, hi = low[rows], high[rows]
        over = ~((x >= lo) & (x <= hi))
        target = np.where(x > hi, hi, lo)
        preferred = over & (target != 0.0)
        locking = np.where(np.repeat(_any_per_run(preferred, head), length), preferred, over)
        fresh = rows[locking]
        a[fresh] = c[fresh] = 0.0
        b[fresh], d[fresh] = 1.0, target[locking]
        pinned[fresh] = True
        quiet = ~np.repeat(_any_per_run(locking, head), length)
        previous, following = np.roll(x, 1), np.roll(x, -1)  # one cyclic run: the wrap
        if not cyclic:
            previous[head] = 0.0
            following[head + length - 1] = 0.0
        state = a0[rows] * previous + b0[rows] * x + c0[rows] * following - d0[rows]
        relax = -state * b0[rows]  # bezier_relax_direction: only its sign matters
        release = quiet & pinned[rows] & (releases[rows] < 2)
        release &= ((relax > 0.0) & (x < hi)) | ((relax < 0.0) & (x > lo))
        freed = rows[release]
        a[freed], b[freed], c[freed], d[freed] = a0[freed], b0[freed], c0[freed], d0[freed]
        pinned[freed] = False
        releases[freed] += 1
        going = _any_per_run(over, head) | _any_per_run(release, head)
        rows = rows[np.repeat(going, length)]
    return h, ok


def _run_heads(owner: IndexArray) -> tuple[IndexArray, IndexArray]:
    """Where each run starts in rows grouped by run (owner: each row's run), and its length."""
    head = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]])
    return head, np.diff(head, append=owner.size)


def _any_per_run(mask: BoolArray, head: IndexArray) -> BoolArray:
    """Whether mask holds anywhere in each run (``head``: where each run's rows start)."""
    return np.logical_or.reduceat(mask, head)


def _solve_cyclic_tridiagonal(
    lower: FloatArray, diag: FloatArray, upper: FloatArray, rhs: FloatArray
) -> FloatArray:
    """Solve a cyclic tridiagonal system (lower[0] couples to x[−1], upper[−1] to x[0]) as
    BLI_tridiagonal_solve_cyclic does: Sherman–Morrison on two plain solves."""
    n = diag.size
    if n == 1:
        return rhs / (lower + diag + upper)
    if n == 2:
        return _solve_tridiagonal(
            np.array([0.0, lower[1] + upper[1]]), diag, np.array([lower[0] + upper[0], 0.0]), rhs
        )
    first, last = lower[0], upper[-1]
    if first == 0.0 and last == 0.0:
        return _solve_tridiagonal(lower, diag, upper, rhs)
    reduced = diag.copy()
    reduced[0] -= first
    reduced[-1] -= last
    corner = np.zeros(n)
    corner[0], corner[-1] = first, last
    z = _solve_tridiagonal(lower, reduced, upper, corner)
    x = _solve_tridiagonal(lower, reduced, upper, rhs)
    return x - (x[0] + x[-1]) / (1.0 + z[0] + z[-1]) * z


def _flattened_ends(before: str, after: str) -> tuple[bool, bool]:
    """Whether the first and the last key's auto handles are flattened (no wrap).

    Blender flattens both end keys under constant extrapolation (BKE_fcurve_handles_recalc_ex). It
    has one extrapolation per curve; a cycle (``cycle``, ``cycle-offset``, ``oscillate``) is a
    Cycles modifier over it. So with a cycle on one side only, the other side's mode is that one
    extrapolation and decides for both ends; with cycles on both sides it is the default, constant.
    Without cycles each side decides for its own end (a mix Blender cannot hold).
    """
    cycles_before, cycles_after = before in _MODIFIER_CYCLES, after in _MODIFIER_CYCLES
    if cycles_before != cycles_after:
        underlying = after if cycles_before else before
        return (underlying != "linear",) * 2
    return before != "linear", after != "linear"


def _natural_slopes(
    f: FloatArray, v: FloatArray, natural: BoolArray, bezier: BoolArray
) -> FloatArray:
    """Slopes dv/dframe of the natural keys: C2 across each run, natural ends (others: 0)."""
    k = f.size
    gap = np.diff(f)
    secant = np.zeros_like(gap)
    np.divide(np.diff(v), gap, out=secant, where=gap > 0.0)
    joined = bezier[:-1] & (gap > 0.0)  # segment i can carry a C2 joint
    link = natural[:-1] & natural[1:] & joined
    linked_left = np.concatenate([[False], link])
    linked_right = np.concatenate([link, [False]])

    lower = np.zeros(k)
    diag = np.ones(k)
    upper = np.zeros(k)
    rhs = np.zeros(k)
    start = linked_right & ~linked_left
    end = linked_left & ~linked_right
    inner = linked_left & linked_right
    diag[start | end] = 2.0
    upper[start] = 1.0
    rhs[start] = 3.0 * secant[start[:-1]]
    lower[end] = 1.0
    rhs[end] = 3.0 * secant[end[1:]]
    i = np.flatnonzero(inner)
    if i.size:
        ha, hb = gap[i - 1], gap[i]
        total = ha + hb
        lower[i] = hb / total
        diag[i] = 2.0
        upper[i] = ha / total
        rhs[i] = 3.0 * (hb * secant[i - 1] + ha * secant[i]) / total
    slope = _solve_tridiagonal(lower, diag, upper, rhs)

    alone = natural & ~linked_left & ~linked_right
    from_left = np.concatenate([[False], joined]) & alone
    from_right = np.concatenate([joined, [False]]) & alone
    both = from_left & from_right
    slope[alone] = 0.0
    only_left = from_left & ~both
    only_right = from_right & ~both
    slope[only_left] = secant[only_left[1:]]
    slope[only_right] = secant[only_right[:-1]]
    j = np.flatnonzero(both)
    if j.size:
        ha, hb = gap[j - 1], gap[j]
        slope[j] = (hb * secant[j - 1] + ha * secant[j]) / (ha + hb)
    return slope


def _solve_tridiagonal(
    lower: FloatArray, diag: FloatArray, upper: FloatArray, rhs: FloatArray
) -> FloatArray:
    """Solve a tridiagonal system by cyclic (odd-even) reduction: O(n) work in log n numpy steps.

    Row i reads lower[i]·x[i−1] + diag[i]·x[i] + upper[i]·x[i+1] = rhs[i] (lower[0] and upper[-1]
    ignored). Stable for diagonally dominant systems such as the natural-spline one.
    """
    a = lower.astype(np.float64, copy=True)
    b = diag.astype(np.float64, copy=True)
    c = upper.astype(np.float64, copy=True)
    d = rhs.astype(np.float64, copy=True)
    if b.size == 0:
        return d
    a[0] = 0.0
    c[-1] = 0.0
    levels: list[tuple[FloatArray, FloatArray, FloatArray, FloatArray]] = []
    while b.size > 1:
        levels.append((a, b, c, d))
        ao, bo, co, do = a[1::2], b[1::2], c[1::2], d[1::2]
        ae, be, ce, de = a[0::2].copy(), b[0::2].copy(), c[0::2].copy(), d[0::2].copy()
        m, odd = be.size, bo.size
        alpha = -ae[1:] / bo[: m - 1]
        gamma = -ce[:odd] / bo
        be[1:] += alpha * co[: m - 1]
        de[1:] += alpha * do[: m - 1]
        ae[1:] = alpha * ao[: m - 1]
        be[:odd] += gamma * ao
        de[:odd] += gamma * do
        ce[:odd] = gamma * co
        if m > odd:
            ce[odd:] = 0.0
        a, b, c, d = ae, be, ce, de
    x = d / b
    for a, b, c, d in reversed(levels):
        n = b.size
        full = np.empty(n)
        full[0::2] = x
        following = np.zeros(n // 2)
        following[: (n - 1) // 2] = x[1:]
        full[1::2] = (d[1::2] - a[1::2] * x[: n // 2] - c[1::2] * following) / b[1::2]
        x = full
    return x


def _as_column(data: ArrayLike, name: str, length: int | None = None) -> FloatArray:
    """Return data as a finite non-empty 1-D float64 array (of the given length), or raise."""
    array = validate.numbers_per_key(data, name, length, scalar_ok=False)
    if array.size == 0:
        raise ValueError(f"{name}: expected at least one key")
    return array


def _as_codes(
    data: Sequence[str] | NDArray[np.integer], name: str, length: int, allowed: tuple[str, ...]
) -> IntArray:
    """Return one name per key (or an integer array of indices) as its index in ``allowed``
    (int8 array), or raise."""
    if isinstance(data, np.ndarray) and data.dtype.kind in "iu":
        if data.shape != (length,):
            raise ValueError(f"{name}: expected {length} codes, got shape {data.shape}")
        if length and (int(data.min()) < 0 or int(data.max()) >= len(allowed)):
            bad = int(np.argmax((data < 0) | (data >= len(allowed))))
            raise ValueError(
                f"{name}[{bad}]: expected a code below {len(allowed)}, got {data[bad]}"
            )
        return data.astype(np.int8, copy=False)
    items = validate.names_per_key(data, name, length, allowed)
    lookup = {item: code for code, item in enumerate(allowed)}
    return np.fromiter(map(lookup.__getitem__, items), dtype=np.int8, count=length)


def _as_handles(data: ArrayLike, name: str, length: int) -> FloatArray:
    """Return stored handles as a (k, 2) float64 array, or raise."""
    array = np.asarray(data, dtype=np.float64)
    if array.shape != (length, 2):
        raise ValueError(f"{name}: expected shape ({length}, 2), got {array.shape}")
    return array


def _as_pairs(data: ArrayLike, name: str) -> FloatArray:
    """Return a (..., 2) float64 array of finite (frame, value) pairs, or raise."""
    array = np.asarray(data, dtype=np.float64)
    if array.ndim == 0 or array.shape[-1] != 2:
        raise ValueError(
            f"{name}: expected (frame, value) pairs of shape (..., 2), got {array.shape}"
        )
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected finite numbers")
    return array


def _as_extrapolation(extrapolation: tuple[str, str] | str) -> tuple[str, str]:
    """Return (before, after) extrapolation names, a single name meaning both sides, or raise."""
    pair = (extrapolation, extrapolation) if isinstance(extrapolation, str) else extrapolation
    try:
        before, after = pair
    except (TypeError, ValueError):
        raise ValueError(
            f"extrapolation: expected a name or a (before, after) pair, got {extrapolation!r}"
        ) from None
    for side, value in (("before", before), ("after", after)):
        if value not in EXTRAPOLATIONS:
            raise ValueError(
                f"extrapolation ({side}): expected one of {EXTRAPOLATIONS}, got {value!r}"
            )
    return str(before), str(after)
