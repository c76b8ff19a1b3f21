from __future__ import annotations

import copy
import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline

from core.handles import (
    SMOOTHINGS,
    TANGENT_MODES,
    HandleCache,
    _solve_cyclic_tridiagonal,
    _solve_tridiagonal,
    align_opposite,
    clamp_handle_frame,
    compute_handles,
    correct_segment,
)
from core.track import Track

F = 2.5614  # Blender's auto-handle divisor

EXTRAPOLATIONS = ("constant", "linear", "cycle", "cycle-offset", "oscillate")


def handles(frames, values, tangent="auto-clamped", extrapolation=("constant", "constant"), **kw):
    """compute_handles with one tangent mode (or a list), Bézier segments, zero stored handles."""
    k = len(frames)
    tangents = [tangent] * k if isinstance(tangent, str) else list(tangent)
    interpolations = kw.pop("interpolations", ["bezier"] * k)
    left = kw.pop("left", np.zeros((k, 2)))
    right = kw.pop("right", np.zeros((k, 2)))
    smoothing = kw.pop("smoothing", "none")
    return compute_handles(
        frames, values, tangents, interpolations, left, right, extrapolation, smoothing
    )


def bezier_value_at(p0, h0, h1, p1, t: float) -> float:
    """Value of one key segment at frame t, x(u) = t solved by bisection (x monotone)."""

    p0, h0, h1, p1 = (np.asarray(p, dtype=float) for p in (p0, h0, h1, p1))

    def point(u: float) -> np.ndarray:
        s = 1.0 - u
        return s**3 * p0 + 3 * s * s * u * h0 + 3 * s * u * u * h1 + u**3 * p1

    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if point(mid)[0] < t:
            lo = mid
        else:
            hi = mid
    return float(point(0.5 * (lo + hi))[1])


def x_derivative(p0, h0, h1, p1, u: np.ndarray) -> np.ndarray:
    """dx/du of Bézier segments (..., 2) on the grid u (..., N)."""
    x = [np.asarray(p)[..., 0][..., None] for p in (p0, h0, h1, p1)]
    s = 1.0 - u
    return 3 * (s * s * (x[1] - x[0]) + 2 * s * u * (x[2] - x[1]) + u * u * (x[3] - x[2]))


# --- An independent scalar port of Blender, per key, in the shape of its C loop -----------------
HD_FREE, HD_AUTO, HD_VECT, HD_AUTO_ANIM = 0, 1, 2, 4
BLENDER_TYPE = {"auto": HD_AUTO, "auto-clamped": HD_AUTO_ANIM, "linear": HD_VECT}


def _is_auto(t: int) -> bool:
    return t in (HD_AUTO, HD_AUTO_ANIM)


def blender_calchandle(bezt: dict, prev: dict | None, nxt: dict | None, smooth=False) -> bool:
    """calchandleNurb_intern for an F-curve; returns 'locked' (flat extremum). With ``smooth``
    (FCURVE_SMOOTH_CONT_ACCEL) the length factor is 6 (frame reach a third of the gap), uncapped."""
    if bezt["h1"] == HD_FREE and bezt["h2"] == HD_FREE:
        return False
    p2 = bezt["vec"][1]
    if prev is None:
        p3 = nxt["vec"][1]
        p1 = [2 * p2[0] - p3[0], 2 * p2[1] - p3[1]]
    else:
        p1 = prev["vec"][1]
    p3 = [2 * p2[0] - p1[0], 2 * p2[1] - p1[1]] if nxt is None else nxt["vec"][1]
    da = [p2[0] - p1[0], p2[1] - p1[1]]
    db = [p3[0] - p2[0], p3[1] - p2[1]]
    len_a = da[0] if da[0] != 0 else 1.0
    len_b = db[0] if db[0] != 0 else 1.0
    locked = False
    if _is_auto(bezt["h1"]) or _is_auto(bezt["h2"]):
        t = [db[0] / len_b + da[0] / len_a, db[1] / len_b + da[1] / len_a]
        length = 6.0 if smooth else t[0] * F
        if length != 0:
            left_bad = right_bad = False
            if not smooth and len_a > 5 * len_b:
                len_a = 5 * len_b
            if not smooth and len_b > 5 * len_a:
                len_b = 5 * len_a
            h1, h2 = bezt["vec"][0], bezt["vec"][2]
            for side in (0, 2):
                kind = bezt["h1"] if side == 0 else bezt["h2"]
                if not _is_auto(kind):
                    continue
                reach = (len_a if side == 0 else len_b) / length
                sign = -1.0 if side == 0 else 1.0
                h = bezt["vec"][side]
                h[0] = p2[0] + sign * t[0] * reach
                h[1] = p2[1] + sign * t[1] * reach
                if kind == HD_AUTO_ANIM and prev is not None and nxt is not None:
                    y1 = prev["vec"][1][1] - p2[1]
                    y2 = nxt["vec"][1][1] - p2[1]
                    if (y1 <= 0 and y2 <= 0) or (y1 >= 0 and y2 >= 0):
                        h[1] = p2[1]
                        locked = True
                    else:
                        limit = prev["vec"][1][1] if side == 0 else nxt["vec"][1][1]
                        # left handle: must stay above prev when rising; right: below next
                        over = (limit > h[1]) if (y1 <= 0) == (side == 0) else (limit < h[1])
                        if over:
                            h[1] = limit
                            if side == 0:
                                left_bad = True
                            else:
                                right_bad = True
            if left_bad or right_bad:
                h1x = h1[0] - p2[0]
                h2x = p2[0] - h2[0]
                if left_bad:
                    h2[1] = p2[1] + ((p2[1] - h1[1]) / h1x) * h2x
                else:
                    h1[1] = p2[1] + ((p2[1] - h2[1]) / h2x) * h1x
    if bezt["h1"] == HD_VECT:
        bezt["vec"][0] = [p2[0] - da[0] / 3, p2[1] - da[1] / 3]
    if bezt["h2"] == HD_VECT:
        bezt["vec"][2] = [p2[0] + db[0] / 3, p2[1] + db[1] / 3]
    return locked


def blender_recalc(frames, values, tangents, left, right, extrapolation, smooth=False):
    """BKE_fcurve_handles_recalc_ex key by key; aligned keys are treated as free (kept); with
    ``smooth`` the curve's auto_smoothing is FCURVE_SMOOTH_CONT_ACCEL."""
    n = len(frames)
    keys = [
        {
            "vec": [list(map(float, left[i])), [float(frames[i]), float(values[i])],
                    list(map(float, right[i]))],
            "h1": BLENDER_TYPE.get(tangents[i], HD_FREE),
            "h2": BLENDER_TYPE.get(tangents[i], HD_FREE),
        }
        for i in range(n)
    ]  # fmt: skip
    before, after = extrapolation
    first, last = keys[0], keys[-1]

    def autoh(b: dict) -> bool:
        return _is_auto(b["h1"]) and _is_auto(b["h2"])

    def shifted(b: dict, frm: dict, to: dict) -> dict:
        out = copy.deepcopy(b)
        d = [to["vec"][1][0] - frm["vec"][1][0], to["vec"][1][1] - frm["vec"][1][1]]
        for p in out["vec"]:
            p[0] += d[0]
            p[1] += d[1]
        return out

    # Blender's one fcu->extend (constant or linear), a Cycles modifier on the cycling sides
    cycling = ("cycle", "cycle-offset", "oscillate")
    if (before in cycling) != (after in cycling):
        extend = (after if before in cycling else before,) * 2
    elif before in cycling:
        extend = ("constant", "constant")  # the default under a modifier cycling both sides
    else:
        extend = (before, after)  # Inbetweener's per-side reading of a mix Blender cannot hold
    cycle = before in ("cycle", "cycle-offset") and after in ("cycle", "cycle-offset")
    cycle = cycle and autoh(first) and autoh(last)
    locked = [False] * n
    prev = shifted(keys[n - 2], last, first) if cycle else None
    for i, bezt in enumerate(keys):
        nxt = keys[i + 1] if i + 1 < n else (shifted(keys[1], first, last) if cycle else None)
        v = bezt["vec"]
        v[0][0] = min(v[0][0], v[1][0])
        v[2][0] = max(v[2][0], v[1][0])
        locked[i] = blender_calchandle(bezt, prev, nxt, smooth)
        constant = extend[0 if i == 0 else 1] == "constant"  # FCURVE_EXTRAPOLATE_CONSTANT
        if autoh(bezt) and not cycle and i in (0, n - 1) and constant:
            v[0][1] = v[2][1] = v[1][1]
            locked[i] = True
        if prev is not None and prev["vec"][1][0] >= v[1][0]:
            locked[i] = True
            if i > 0:
                locked[i - 1] = True
        prev = bezt
    if cycle and (locked[0] or locked[-1]):
        for b in (first, last):
            b["vec"][0][1] = b["vec"][2][1] = b["vec"][1][1]
        locked[0] = locked[-1] = True
    if smooth:
        blender_smooth_fcurve(keys, locked, cycle)
    return np.array([b["vec"][0] for b in keys]), np.array([b["vec"][2] for b in keys])


def _free_auto(bezt: dict, locked: bool) -> bool:
    """is_free_auto_point: both handles auto or auto-clamped and not locked."""
    return _is_auto(bezt["h1"]) and _is_auto(bezt["h2"]) and not locked


def blender_smooth_fcurve(keys: list, locked: list, cyclic: bool) -> None:
    """BKE_nurb_handle_smooth_fcurve: runs of free auto keys, bounded by the others."""
    total = len(keys)
    cyclic = cyclic and _free_auto(keys[0], locked[0]) and _free_auto(keys[-1], locked[-1])
    search_base = 0
    if cyclic:
        for i in range(1, total - 1):
            if not _free_auto(keys[i], locked[i]):
                search_base = i
                break
        if search_base == 0:
            blender_smooth_run(keys, locked, total, 0, total, cyclic)
            return
    start, count, j = search_base, 1, search_base + 1
    for _ in range(1, total):
        if j == total - 1 and cyclic:
            j = 0
        if not _free_auto(keys[j], locked[j]):
            blender_smooth_run(keys, locked, total, start, count + 1, cyclic)
            start, count = j, 1
        else:
            count += 1
        j += 1
    if count > 1:
        blender_smooth_run(keys, locked, total, start, count, cyclic)


def _solve_end(bezt: dict, kind: int, locked: bool, end: bool) -> bool:
    """bezier_check_solve_end_handle."""
    return kind == HD_VECT or (end and _is_auto(kind) and not locked)


def _handle_adj(size: list, dx: float) -> float:
    """bezier_calc_handle_adj (scales size in place when it overlaps a third of the gap)."""
    fac = dx / (size[0] + dx / 3.0)
    if fac < 1.0:
        size[0] *= fac
        size[1] *= fac
    return 1.0 - 3.0 * size[0] / dx


def _bezier_clamp(hmax, hmin, i, dy, no_reverse, no_overshoot):
    if dy > 0:
        if no_overshoot:
            hmax[i] = min(hmax[i], dy)
        if no_reverse:
            hmin[i] = 0.0
    elif dy < 0:
        if no_reverse:
            hmax[i] = 0.0
        if no_overshoot:
            hmin[i] = max(hmin[i], dy)
    elif no_reverse or no_overshoot:
        hmax[i] = hmin[i] = 0.0


def _dense_cyclic_solve(a, b, c, d):
    """BLI_tridiagonal_solve_cyclic by a dense solve (a[0] couples to x[−1], c[−1] to x[0])."""
    n = len(b)
    m = np.zeros((n, n))
    for i in range(n):
        m[i, i] += b[i]
        m[i, (i - 1) % n] += a[i]
        m[i, (i + 1) % n] += c[i]
    with np.errstate(all="ignore"):
        try:
            x = np.linalg.solve(m, np.array(d, dtype=float))
        except np.linalg.LinAlgError:
            return None
    return x if np.all(np.isfinite(x)) else None


def _solve_with_limits(a, b, c, d, hmin, hmax, n):
    """tridiagonal_solve_with_limits, step by step."""
    a0, b0, c0, d0 = list(a), list(b), list(c), list(d)
    is_locked, unlocks = [False] * n, [0] * n
    while True:
        h = _dense_cyclic_solve(a[:n], b[:n], c[:n], d[:n])
        if h is None:
            return None
        for i in range(n):  # a locked unknown: the Thomas solve returns its value exactly
            if a[i] == c[i] == 0.0 and b[i] == 1.0:
                h[i] = d[i]
        overshoot = unlocked = locked = False
        every = False
        while True:
            for i in range(n):
                if hmin[i] <= h[i] <= hmax[i]:
                    continue
                overshoot = True
                target = hmax[i] if h[i] > hmax[i] else hmin[i]
                if target != 0.0 or every:
                    is_locked[i] = True
                    a[i] = c[i] = 0.0
                    b[i], d[i] = 1.0, target
                    locked = True
            every = True
            if not (overshoot and not locked):
                break
        if not locked:
            for i in range(n):
                if not is_locked[i] or unlocks[i] >= 2:
                    continue
                state = a0[i] * h[(i + n - 1) % n] + b0[i] * h[i] + c0[i] * h[(i + 1) % n] - d0[i]
                relax = -state * b0[i]
                if (relax > 0 and h[i] < hmax[i]) or (relax < 0 and h[i] > hmin[i]):
                    a[i], b[i], c[i], d[i] = a0[i], b0[i], c0[i], d0[i]
                    is_locked[i] = False
                    unlocks[i] += 1
                    unlocked = True
        if not (overshoot or unlocked):
            return h


def _output_handle(bezt: dict, right: bool, dy: float, endpoint: bool) -> None:
    """bezier_output_handle: the handle's value set (its frame kept), mirrored at an end."""
    idx = 2 if right else 0
    own, other = (bezt["h2"], bezt["h1"]) if right else (bezt["h1"], bezt["h2"])
    if own not in (HD_AUTO, HD_AUTO_ANIM, HD_VECT):
        return
    key = bezt["vec"][1]
    bezt["vec"][idx] = [bezt["vec"][idx][0], key[1] + dy]
    if endpoint and other in (HD_AUTO, HD_AUTO_ANIM, HD_VECT):
        bezt["vec"][2 - idx] = [2 * key[0] - bezt["vec"][idx][0], 2 * key[1] - bezt["vec"][idx][1]]


def blender_smooth_run(keys, locked, total, start, count, cycle):
    """bezier_handle_calc_smooth_fcurve for the count points from start (wrapping if cycle), in
    C's float arithmetic: a zero gap divides to inf or NaN and the solve then fails."""
    with np.errstate(all="ignore"):
        _smooth_run(keys, locked, total, start, count, cycle)


def _smooth_run(keys, locked, total, start, count, cycle):
    if count < 2:
        return
    full = start == 0 and count == total and cycle
    first = keys[start]
    last_index = start + count - total if start + count > total else start + count - 1
    last = keys[last_index]
    solve_first = _solve_end(first, first["h2"], locked[start], start == 0)
    solve_last = _solve_end(last, last["h1"], locked[last_index], start + count == total)
    if count == 2 and not full and solve_first == solve_last:
        return
    dx, dy = [np.float64(math.nan)] * count, [np.float64(math.nan)] * count
    j = start + 1
    for i in range(1, count):
        dx[i] = np.float64(keys[j]["vec"][1][0] - keys[j - 1]["vec"][1][0])
        dy[i] = np.float64(keys[j]["vec"][1][1] - keys[j - 1]["vec"][1][1])
        if cycle and j == total - 1:
            j = 0
        j += 1
    ell = [1.0] * count
    if full:
        dx[0], dy[0] = dx[count - 1], dy[count - 1]
        ell[0] = ell[count - 1] = dx[1] / dx[0]
    for i in range(1, count - 1):
        ell[i] = dx[i + 1] / dx[i]
    hmax, hmin = [math.inf] * count, [-math.inf] * count
    clamped_cur = HD_AUTO_ANIM in (first["h1"], first["h2"])
    j = start + 1
    for i in range(1, count):
        clamped_prev = clamped_cur
        clamped_cur = HD_AUTO_ANIM in (keys[j]["h1"], keys[j]["h2"])
        if cycle and j == total - 1:
            j = 0
            clamped_cur = clamped_cur or HD_AUTO_ANIM in (keys[0]["h1"], keys[0]["h2"])
        _bezier_clamp(hmax, hmin, i - 1, dy[i], clamped_prev, clamped_prev)
        _bezier_clamp(hmax, hmin, i, dy[i] * ell[i], clamped_cur, clamped_cur)
        j += 1
    a, b, c, d = ([0.0] * count for _ in range(4))

    def continuous(i):  # bezier_eq_continuous
        a[i], b[i], c[i] = ell[i] ** 2, 2.0 * (ell[i] + 1), 1.0 / ell[i + 1]
        d[i] = dy[i] * ell[i] ** 2 + dy[i + 1]

    first_adj = last_adj = 0.0
    solve_count = count
    if full:
        solve_count = count - 1
        hmin[0], hmax[0] = max(hmin[0], hmin[count - 1]), min(hmax[0], hmax[count - 1])
        solve_first = solve_last = True
        continuous(0)
    else:
        if not solve_first:
            key, handle = first["vec"][1], first["vec"][2]
            size = [handle[0] - key[0], handle[1] - key[1]]
            first_adj = _handle_adj(size, dx[1])
            a[0], b[0], c[0], d[0] = 0.0, 1.0, 0.0, size[1]
        else:  # bezier_eq_noaccel_right
            a[0], b[0], c[0], d[0] = 0.0, 2.0, 1.0 / ell[1], dy[1]
        n = count - 1
        if not solve_last:
            key, handle = last["vec"][1], last["vec"][0]
            size = [key[0] - handle[0], key[1] - handle[1]]
            last_adj = _handle_adj(size, dx[n])
            a[n], b[n], c[n], d[n] = 0.0, 1.0, 0.0, size[1]
        else:  # bezier_eq_noaccel_left
            a[n], b[n], c[n], d[n] = ell[n] ** 2, 2.0 * ell[n], 0.0, dy[n] * ell[n] ** 2
    for i in range(1, count - 1):
        continuous(i)
    if not full:
        if count > 2 or solve_last:
            b[1] += ell[1] * first_adj
        if count > 2 or solve_first:
            b[count - 2] += last_adj
    h = _solve_with_limits(a, b, c, d, hmin, hmax, solve_count)
    if h is None:
        return
    h = list(h) + ([h[0]] if full else [])
    j = start + 1
    for i in range(1, count - 1):
        end = j == total - 1
        _output_handle(keys[j], False, -h[i] / ell[i], end)
        if end:
            j = 0
        _output_handle(keys[j], True, h[i], end)
        j += 1
    if solve_first:
        _output_handle(first, True, h[0], start == 0)
    if solve_last:
        _output_handle(last, False, -h[count - 1] / ell[count - 1], start + count == total)


# --- Blender's own numbers (source/blender/blenkernel/intern/fcurve_test.cc) ---------------------


def test_auto_clamped_extremum_matches_blenders_test_numbers():
    # BKE_fcurve_keyframe_move_value_with_handles: keys inserted with default (auto-clamped) handles
    left, right = handles([1.0, 8.0, 14.0], [7.5, 15.0, 8.2])
    np.testing.assert_allclose(left[1], [5.2671194, 15.0], rtol=0, atol=2e-6)
    np.testing.assert_allclose(right[1], [10.342469, 15.0], rtol=0, atol=2e-6)


def test_two_default_keys_evaluate_like_blender():
    # evaluate_fcurve InterpolationBezier, "Test with default handles"
    f, v = [1.0, 2.0], [7.0, 13.0]
    left, right = handles(f, v)
    p0, p1 = np.array([1.0, 7.0]), np.array([2.0, 13.0])
    for t, expected in ((1.25, 7.8297067), (1.50, 10.0), (1.75, 12.170294)):
        assert bezier_value_at(p0, right[0], left[1], p1, t) == pytest.approx(expected, abs=2e-6)


# --- Hand-worked cases ----------------------------------------------------------------------------


def test_auto_handle_slope_is_the_mean_secant_and_reach_is_gap_over_2_5614():
    left, right = handles([0.0, 2.0, 6.0], [0.0, 2.0, 10.0], "auto", ("linear", "linear"))
    # secants 1 and 2 → slope 1.5; handle frame reach = own gap / 2.5614
    np.testing.assert_allclose(left[1], [2 - 2 / F, 2 - 1.5 * 2 / F], rtol=1e-14)
    np.testing.assert_allclose(right[1], [2 + 4 / F, 2 + 1.5 * 4 / F], rtol=1e-14)


def test_end_keys_point_at_their_neighbour_with_reach_0_3904_gap():
    left, right = handles([0.0, 2.0, 6.0], [0.0, 2.0, 10.0], "auto", ("linear", "linear"))
    np.testing.assert_allclose(right[0], [2 / F, 2 / F], rtol=1e-14)
    np.testing.assert_allclose(left[0], [-2 / F, -2 / F], rtol=1e-14)
    np.testing.assert_allclose(left[2], [6 - 4 / F, 10 - 8 / F], rtol=1e-14)
    assert abs(1 / F - 0.3904) < 1e-4


def test_each_gap_counts_at_most_five_times_the_other():
    left, right = handles([0.0, 1.0, 21.0], [0.0, 1.0, 2.0], "auto")
    assert right[1, 0] - 1.0 == pytest.approx(5.0 / F)  # gap 20 capped at 5 × 1
    assert 1.0 - left[1, 0] == pytest.approx(1.0 / F)
    left, right = handles([0.0, 20.0, 21.0], [0.0, 1.0, 2.0], "auto")
    assert 20.0 - left[1, 0] == pytest.approx(5.0 / F)


def test_constant_extrapolation_flattens_auto_end_keys_per_side():
    f, v = [0.0, 2.0, 6.0], [0.0, 2.0, 10.0]
    for mode in ("auto", "auto-clamped"):
        left, right = handles(f, v, mode, ("constant", "linear"))
        assert left[0, 1] == right[0, 1] == 0.0
        assert right[2, 1] == pytest.approx(10 + 8 / F)
        left, right = handles(f, v, mode, ("linear", "constant"))
        assert right[0, 1] == pytest.approx(2 / F)
        assert left[2, 1] == right[2, 1] == 10.0


def test_a_cycle_on_one_side_leaves_the_flattening_to_the_other_sides_mode_for_both_ends():
    # Blender: one extrapolation, the cycle a modifier over it; flattened iff that is constant
    f, v = [0.0, 2.0, 6.0], [0.0, 2.0, 10.0]
    pointing_first = ([-2 / F, -2 / F], [2 / F, 2 / F])  # at the neighbour, reach gap / 2.5614
    pointing_last = ([6 - 4 / F, 10 - 8 / F], [6 + 4 / F, 10 + 8 / F])
    for mode in ("auto", "auto-clamped"):
        for cycle in ("cycle", "cycle-offset", "oscillate"):
            for pair in (("linear", cycle), (cycle, "linear")):
                left, right = handles(f, v, mode, pair)
                np.testing.assert_allclose([left[0], right[0]], pointing_first, rtol=1e-14)
                np.testing.assert_allclose([left[2], right[2]], pointing_last, rtol=1e-14)
            for pair in (("constant", cycle), (cycle, "constant")):
                left, right = handles(f, v, mode, pair)
                assert left[0, 1] == right[0, 1] == 0.0 and left[2, 1] == right[2, 1] == 10.0
    track = Track.from_keys(f, v, extrapolation=("linear", "cycle"))
    np.testing.assert_allclose(track.right_handles[2], pointing_last[1], rtol=1e-14)


def test_auto_clamped_is_flat_at_an_extremum_and_at_an_equal_neighbour():
    left, right = handles([0.0, 1.0, 3.0, 4.0], [0.0, 5.0, 5.0, 1.0], "auto-clamped")
    assert left[1, 1] == right[1, 1] == 5.0  # equal to its next neighbour
    assert left[2, 1] == right[2, 1] == 5.0  # equal to its previous neighbour, a maximum
    auto_left, _ = handles([0.0, 1.0, 3.0, 4.0], [0.0, 5.0, 5.0, 1.0], "auto")
    assert auto_left[1, 1] != 5.0
    np.testing.assert_array_equal(left[:, 0], auto_left[:, 0])


def test_auto_clamped_clamps_an_overshooting_handle_and_realigns_the_other():
    left, right = handles([0.0, 1.0, 2.0], [0.0, 0.1, 10.0], "auto-clamped")
    # auto slope 5 would take the left handle to 0.1 − 5/2.5614 < 0: clamped to the neighbour's 0
    np.testing.assert_allclose(left[1], [1 - 1 / F, 0.0], atol=1e-15)
    # the right handle keeps its reach and turns collinear: 0.1 + 0.1 · (reach_r / reach_l)
    np.testing.assert_allclose(right[1], [1 + 1 / F, 0.2], rtol=1e-14)
    auto_left, _ = handles([0.0, 1.0, 2.0], [0.0, 0.1, 10.0], "auto")
    assert auto_left[1, 1] == pytest.approx(0.1 - 5 / F)


def test_auto_clamped_end_keys_are_not_clamped():
    f, v = [0.0, 1.0, 2.0], [0.0, 0.1, 10.0]
    clamped = handles(f, v, "auto-clamped", "linear")
    free_auto = handles(f, v, "auto", "linear")
    for side in (0, 1):
        np.testing.assert_array_equal(clamped[side][[0, 2]], free_auto[side][[0, 2]])


def test_vector_handles_sit_a_third_of_the_way_to_each_neighbour():
    left, right = handles([0.0, 3.0, 9.0], [0.0, 6.0, 0.0], "linear")
    np.testing.assert_allclose(left[1], [2.0, 4.0])
    np.testing.assert_allclose(right[1], [5.0, 4.0])
    np.testing.assert_allclose(right[0], [1.0, 2.0])
    np.testing.assert_allclose(left[0], [-1.0, -2.0])  # continues the line through the phantom
    np.testing.assert_allclose(right[2], [11.0, -2.0])


def test_vector_end_keys_are_not_flattened():
    _, right = handles([0.0, 3.0], [0.0, 6.0], "linear", "constant")
    np.testing.assert_allclose(right[0], [1.0, 2.0])


def test_flat_handles_are_horizontal_with_auto_reach():
    f, v = [0.0, 2.0, 6.0, 7.0], [0.0, 2.0, 10.0, -3.0]
    left, right = handles(f, v, "flat", "linear")
    auto_left, auto_right = handles(f, v, "auto", "linear")
    np.testing.assert_array_equal(left[:, 1], v)
    np.testing.assert_array_equal(right[:, 1], v)
    np.testing.assert_array_equal(left[:, 0], auto_left[:, 0])
    np.testing.assert_array_equal(right[:, 0], auto_right[:, 0])


def test_free_and_aligned_keys_keep_their_handles_on_their_side():
    stored_left = np.array([[-1.0, 3.0], [2.5, 7.0], [9.0, 1.0]])
    stored_right = np.array([[1.0, 3.0], [1.0, 9.0], [11.0, 0.0]])
    left, right = handles(
        [0.0, 2.0, 10.0],
        [0.0, 5.0, 0.0],
        ["free", "aligned", "free"],
        left=stored_left,
        right=stored_right,
    )
    np.testing.assert_array_equal(left[[0, 2]], stored_left[[0, 2]])
    np.testing.assert_array_equal(right[[0, 2]], stored_right[[0, 2]])
    np.testing.assert_array_equal(left[1], [2.0, 7.0])  # was right of its key: onto its frame
    np.testing.assert_array_equal(right[1], [2.0, 9.0])


def test_stored_handles_of_computed_keys_are_ignored():
    stored = np.full((3, 2), np.nan)
    left, right = handles([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], "auto", left=stored, right=stored)
    assert np.all(np.isfinite(left)) and np.all(np.isfinite(right))


def test_a_single_key_gets_flat_handles_one_frame_each_side():
    for mode in ("auto-clamped", "auto", "natural", "flat", "linear"):
        left, right = handles([5.0], [2.0], mode, "linear")
        np.testing.assert_array_equal(left, [[4.0, 2.0]])
        np.testing.assert_array_equal(right, [[6.0, 2.0]])
    left, right = handles([5.0], [2.0], "free", left=[[3.0, 0.0]], right=[[8.0, 9.0]])
    np.testing.assert_array_equal(left, [[3.0, 0.0]])
    np.testing.assert_array_equal(right, [[8.0, 9.0]])


def test_two_auto_keys_under_linear_extrapolation_make_a_straight_line():
    left, right = handles([0.0, 4.0], [1.0, 9.0], "auto-clamped", "linear")
    slope = 2.0
    for x, y in (*left, *right):
        assert y - 1.0 == pytest.approx(slope * x)
    assert right[0, 0] == pytest.approx(4 / F)


def test_coincident_values_give_flat_handles_in_every_computed_mode():
    for mode in ("auto-clamped", "auto", "natural", "flat", "linear"):
        for ex in EXTRAPOLATIONS:
            left, right = handles([0.0, 1.0, 3.0, 7.0], [4.0] * 4, mode, ex)
            np.testing.assert_array_equal(left[:, 1], 4.0)
            np.testing.assert_array_equal(right[:, 1], 4.0)


def test_keys_on_one_frame_give_finite_handles():
    for mode in ("auto-clamped", "auto", "natural", "flat", "linear"):
        left, right = handles([0.0, 1.0, 1.0, 1.0, 2.0], [0.0, 1.0, 2.0, 3.0, 0.0], mode)
        assert np.all(np.isfinite(left)) and np.all(np.isfinite(right))


# --- Cycles ---------------------------------------------------------------------------------------


def test_cycle_computes_end_handles_through_the_wrap():
    f, v = [0.0, 1.0, 3.0, 4.0], [0.0, 2.0, 1.0, 0.0]
    left, right = handles(f, v, "auto", ("cycle", "cycle"))
    # first key's previous neighbour: key 2 shifted by (first − last) = (−4, 0) → (−1, 1)
    # secants −1 and 2 → slope 0.5, gaps 1 and 1
    np.testing.assert_allclose(left[0], [-1 / F, -0.5 / F], rtol=1e-14)
    np.testing.assert_allclose(right[0], [1 / F, 0.5 / F], rtol=1e-14)
    # last key's next neighbour: key 1 shifted by (+4, 0) → (5, 2): the same geometry
    np.testing.assert_allclose(right[3] - [4.0, 0.0], right[0], rtol=1e-14)
    np.testing.assert_allclose(left[3] - [4.0, 0.0], left[0], rtol=1e-14)


def test_cycle_offset_shifts_the_wrapped_neighbours_in_value():
    f, v = [0.0, 1.0, 2.0], [0.0, 2.0, 3.0]
    left, right = handles(f, v, "auto", ("cycle-offset", "cycle-offset"))
    # previous of the first key: key 1 shifted by (−2, −3) → (−1, −1); secants 1 and 2
    np.testing.assert_allclose(right[0], [1 / F, 1.5 / F], rtol=1e-14)
    np.testing.assert_allclose(left[2], [2 - 1 / F, 3 - 1.5 / F], rtol=1e-14)


def test_plain_cycle_also_shifts_in_value_like_blender():
    # BKE_fcurve_handles_recalc_ex shifts the wrapped copies by the whole first−last difference
    f, v = [0.0, 1.0, 2.0], [0.0, 2.0, 3.0]
    plain = handles(f, v, "auto", ("cycle", "cycle"))
    offset = handles(f, v, "auto", ("cycle-offset", "cycle-offset"))
    np.testing.assert_array_equal(plain[0], offset[0])
    np.testing.assert_array_equal(plain[1], offset[1])


def test_cycle_with_an_extremum_at_the_ends_flattens_both_end_keys():
    f, v = [0.0, 1.0, 3.0, 4.0], [0.0, 2.0, 1.0, 0.5]
    # cycle-offset: the first key's previous is key 2 shifted by (−4, −0.5) → (−1, 0.5): a minimum
    left, right = handles(f, v, "auto-clamped", ("cycle-offset", "cycle"))
    assert left[0, 1] == right[0, 1] == 0.0
    assert left[3, 1] == right[3, 1] == 0.5


def test_cycle_flattens_both_ends_when_only_the_last_key_is_a_clamped_extremum():
    f, v = [0.0, 1.0, 3.0, 4.0], [0.0, 2.0, 1.0, 0.5]
    tangents = ["auto", "auto-clamped", "auto-clamped", "auto-clamped"]
    left, right = handles(f, v, tangents, ("cycle-offset", "cycle-offset"))
    assert left[0, 1] == right[0, 1] == 0.0  # an auto key, flattened with its clamped partner
    assert left[3, 1] == right[3, 1] == 0.5
    z = np.zeros((4, 2))
    want = blender_recalc(f, v, tangents, z, z, ("cycle-offset", "cycle-offset"))
    np.testing.assert_allclose(left, want[0], rtol=1e-13)
    np.testing.assert_allclose(right, want[1], rtol=1e-13)


def test_cycle_with_keys_on_one_frame_at_an_end_flattens_both_ends_like_blender():
    f, v = [0.0, 1.0, 2.0, 2.0], [0.0, 1.0, 3.0, 5.0]
    left, right = handles(f, v, "auto", ("cycle", "cycle"))
    z = np.zeros((4, 2))
    want = blender_recalc(f, v, ["auto"] * 4, z, z, ("cycle", "cycle"))
    np.testing.assert_allclose(left, want[0], rtol=1e-13)
    np.testing.assert_allclose(right, want[1], rtol=1e-13)
    assert left[0, 1] == right[0, 1] == 0.0 and left[3, 1] == right[3, 1] == 5.0


def test_cycle_needs_both_sides_cyclic_and_auto_end_keys():
    f, v = [0.0, 1.0, 3.0, 4.0], [0.0, 2.0, 1.0, 0.0]
    left, right = handles(f, v, "auto", ("cycle", "constant"))
    assert left[0, 1] == right[0, 1] == 0.0  # no wrap: flattened like constant
    tangents = ["auto", "auto", "auto", "linear"]
    left, right = handles(f, v, tangents, ("cycle", "cycle"))
    assert left[0, 1] == right[0, 1] == 0.0
    np.testing.assert_allclose(right[3], [4 + 1 / 3, -1 / 3])


def test_oscillate_treats_the_ends_as_without_cycles():
    f, v = [0.0, 1.0, 3.0, 4.0], [0.0, 2.0, 1.0, 0.0]
    osc = handles(f, v, "auto", ("oscillate", "oscillate"))
    const = handles(f, v, "auto", ("constant", "constant"))
    np.testing.assert_array_equal(osc[0], const[0])
    np.testing.assert_array_equal(osc[1], const[1])


# --- The vectorised port against the scalar one ---------------------------------------------------

_blender_modes = st.sampled_from(["auto", "auto-clamped", "linear", "free", "aligned"])


@st.composite
def blender_tracks(draw):
    k = draw(st.integers(2, 9))
    gaps = draw(st.lists(st.sampled_from([0.0, 0.5, 1.0, 2.0, 3.25, 7.0, 30.0]), min_size=k - 1,
                         max_size=k - 1))  # fmt: skip
    # A key whose neighbours both share its frame is a documented deviation (zero-length handles)
    assume(gaps[0] > 0 and gaps[-1] > 0)
    assume(all(a > 0 or b > 0 for a, b in itertools.pairwise(gaps)))
    frames = np.concatenate([[draw(st.integers(-10, 10))], gaps]).cumsum()
    values = draw(st.lists(st.sampled_from([-3.0, 0.0, 0.5, 1.0, 2.0, 8.0]), min_size=k,
                           max_size=k))  # fmt: skip
    modes = draw(st.lists(_blender_modes, min_size=k, max_size=k))
    offsets = draw(st.lists(st.floats(-3, 3), min_size=4 * k, max_size=4 * k))
    o = np.array(offsets).reshape(k, 4)
    left = np.stack([frames + o[:, 0], np.array(values) + o[:, 1]], axis=1)
    right = np.stack([frames + o[:, 2], np.array(values) + o[:, 3]], axis=1)
    ex = (draw(st.sampled_from(EXTRAPOLATIONS)), draw(st.sampled_from(EXTRAPOLATIONS)))
    return frames, np.array(values), modes, left, right, ex


@settings(deadline=None, max_examples=300)
@given(blender_tracks(), st.sampled_from(SMOOTHINGS))
def test_vectorised_handles_match_a_scalar_port_of_blender(track, smoothing):
    frames, values, modes, left, right, ex = track
    interpolations = ["bezier"] * len(frames)
    got = compute_handles(frames, values, modes, interpolations, left, right, ex, smoothing)
    want = blender_recalc(frames, values, modes, left, right, ex, smoothing != "none")
    # The port solves each run densely; the vectorised pass by cyclic reduction of all at once.
    tol = 1e-12 if smoothing == "none" else 1e-9
    np.testing.assert_allclose(got[0], want[0], rtol=tol, atol=tol)
    np.testing.assert_allclose(got[1], want[1], rtol=tol, atol=tol)


def test_cycle_cases_match_the_scalar_port():
    f = np.array([0.0, 1.0, 3.0, 4.0, 7.0])
    for v in ([0.0, 2.0, 1.0, 0.0, 0.5], [0.0, 1.0, 2.0, 3.0, 4.0], [1.0, 0.0, 2.0, 3.0, 1.0]):
        for ex in (("cycle", "cycle"), ("cycle-offset", "cycle"), ("cycle", "cycle-offset")):
            for mode in ("auto", "auto-clamped"):
                z = np.zeros((5, 2))
                got = compute_handles(f, v, [mode] * 5, ["bezier"] * 5, z, z, ex)
                want = blender_recalc(f, v, [mode] * 5, z, z, ex)
                np.testing.assert_allclose(got[0], want[0], rtol=1e-13, atol=1e-13)
                np.testing.assert_allclose(got[1], want[1], rtol=1e-13, atol=1e-13)


# --- Continuous acceleration ---------------------------------------------------------------------

ACCEL = "continuous-acceleration"


def _key_slopes(frames, values, left, right):
    """(outgoing, incoming) slope of each key's handles."""
    return (right[:, 1] - values) / (right[:, 0] - frames), (values - left[:, 1]) / (
        frames - left[:, 0]
    )


def _random_keys(seed, k=9):
    rng = np.random.default_rng(seed)
    frames = np.cumsum(rng.uniform(0.3, 4.0, k))
    return frames, rng.normal(scale=3.0, size=k)


@pytest.mark.parametrize("seed", range(5))
def test_continuous_acceleration_of_auto_keys_is_the_natural_spline_under_linear_extrapolation(
    seed,
):
    frames, values = _random_keys(seed)
    left, right = handles(frames, values, "auto", "linear", smoothing=ACCEL)
    spline = CubicSpline(frames, values, bc_type="natural")
    out, incoming = _key_slopes(frames, values, left, right)
    np.testing.assert_allclose(out, spline(frames, 1), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(incoming, spline(frames, 1), rtol=1e-12, atol=1e-12)
    gaps = np.diff(frames)  # frames at thirds of each gap: x(u) is linear, no solve
    np.testing.assert_allclose(right[:-1, 0] - frames[:-1], gaps / 3, rtol=1e-14)
    np.testing.assert_allclose(frames[1:] - left[1:, 0], gaps / 3, rtol=1e-14)


@pytest.mark.parametrize("seed", range(5))
def test_constant_extrapolation_flattens_the_ends_into_the_clamped_spline(seed):
    frames, values = _random_keys(seed)
    left, right = handles(frames, values, "auto", "constant", smoothing=ACCEL)
    spline = CubicSpline(frames, values, bc_type="clamped")
    out, incoming = _key_slopes(frames, values, left, right)
    np.testing.assert_allclose(out, spline(frames, 1), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(incoming, spline(frames, 1), rtol=1e-12, atol=1e-12)
    assert left[0, 1] == right[0, 1] == values[0] and left[-1, 1] == right[-1, 1] == values[-1]


@pytest.mark.parametrize("mode", ["cycle", "cycle-offset"])
def test_a_cycle_of_auto_keys_is_solved_cyclically_into_the_periodic_spline(mode):
    frames, values = _random_keys(7)
    left, right = handles(frames, values, "auto", (mode, mode), smoothing=ACCEL)
    # the wrap shifts by the whole change (like Blender, for both kinds): periodic after detrending
    trend = (values[-1] - values[0]) / (frames[-1] - frames[0])
    spline = CubicSpline(frames, values - trend * (frames - frames[0]), bc_type="periodic")
    out, incoming = _key_slopes(frames, values, left, right)
    np.testing.assert_allclose(out, spline(frames, 1) + trend, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(incoming, spline(frames, 1) + trend, rtol=1e-12, atol=1e-12)


def test_vector_keys_bounding_a_run_are_solved_with_zero_acceleration():
    frames, values = _random_keys(3, k=6)
    tangents = ["linear", "auto", "auto", "auto", "auto", "linear"]
    left, right = handles(frames, values, tangents, "constant", smoothing=ACCEL)
    spline = CubicSpline(frames, values, bc_type="natural")  # vector ends are never flattened
    out, incoming = _key_slopes(frames, values, left, right)
    np.testing.assert_allclose(out[:-1], spline(frames[:-1], 1), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(incoming[1:], spline(frames[1:], 1), rtol=1e-12, atol=1e-12)
    # at the track's ends the solved handle is mirrored onto the outer one (bezier_output_handle)
    ends = np.array([[frames[0], values[0]], [frames[-1], values[-1]]])
    np.testing.assert_allclose(left[0], 2 * ends[0] - right[0], rtol=1e-14)
    np.testing.assert_allclose(right[-1], 2 * ends[1] - left[-1], rtol=1e-14)


def test_auto_clamped_extrema_stay_flat_and_split_the_runs():
    frames = np.array([0.0, 1.0, 2.5, 4.0, 5.0, 7.0, 8.0])
    values = np.array([0.0, 1.0, 3.0, 2.0, 1.5, 0.5, 4.0])
    left, right = handles(frames, values, "auto-clamped", "linear", smoothing=ACCEL)
    assert left[2, 1] == right[2, 1] == 3.0  # a maximum: flat
    assert left[5, 1] == right[5, 1] == 0.5  # a minimum: flat
    # between them: the spline with zero slope at both ends, as long as no limit is reached
    spline = CubicSpline(frames[2:6], values[2:6], bc_type="clamped")
    out, incoming = _key_slopes(frames, values, left, right)
    np.testing.assert_allclose(out[2:6], spline(frames[2:6], 1), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(incoming[2:6], spline(frames[2:6], 1), rtol=1e-12, atol=1e-12)


def test_auto_clamped_limits_lock_a_handle_that_would_pass_its_neighbour():
    frames = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    values = np.array([0.0, 0.1, 10.0, 10.1, 20.0])
    left, right = handles(frames, values, "auto-clamped", "linear", smoothing=ACCEL)
    free_left, _ = handles(frames, values, "auto", "linear", smoothing=ACCEL)
    assert free_left[1, 1] < values[0]  # the free solve passes the neighbour's value …
    assert left[1, 1] == values[0]  # … the clamped one stops on it and re-solves the rest
    lo, hi = np.minimum(values[:-1], values[1:]), np.maximum(values[:-1], values[1:])
    for control in (right[:-1, 1], left[1:, 1]):
        assert np.all(control >= lo - 1e-12) and np.all(control <= hi + 1e-12)
    z = np.zeros((5, 2))
    want = blender_recalc(frames, values, ["auto-clamped"] * 5, z, z, ("linear",) * 2, True)
    np.testing.assert_allclose(left, want[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(right, want[1], rtol=1e-12, atol=1e-12)


def test_a_fixed_handle_bounds_the_run_with_its_value_and_corrects_for_its_reach():
    frames = np.array([0.0, 2.0, 3.5, 6.0, 7.0])
    values = np.array([0.0, 3.0, 1.0, 2.0, 5.0])
    stored = np.array([[-1.0, 0.0], [0, 0], [0, 0], [0, 0], [0, 0]])
    given = np.array([[1.5, 2.0], [0, 0], [0, 0], [0, 0], [0, 0]])  # reach 0.75 of the gap
    tangents = ["free", "auto", "auto", "auto", "auto"]
    left, right = handles(frames, values, tangents, "linear", left=stored, right=given,
                          smoothing=ACCEL)  # fmt: skip
    np.testing.assert_array_equal(right[0], [1.5, 2.0])
    want = blender_recalc(frames, values, tangents, stored, given, ("linear",) * 2, True)
    np.testing.assert_allclose(left, want[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(right, want[1], rtol=1e-12, atol=1e-12)
    # the reach changes the solve (bezier_calc_handle_adj): not the thirds-handle answer
    thirds = given.copy()
    thirds[0] = [2.0 / 3.0, 2.0 * (2.0 / 3.0) / 1.5]  # the same slope at a third of the gap
    other = handles(frames, values, tangents, "linear", left=stored, right=thirds,
                    smoothing=ACCEL)  # fmt: skip
    assert abs(other[1][1, 1] - right[1, 1]) > 1e-3


def test_two_free_end_keys_keep_the_first_pass_handles_as_blender_skips_the_solve():
    left, right = handles([0.0, 4.0], [1.0, 9.0], "auto-clamped", "linear", smoothing=ACCEL)
    np.testing.assert_allclose(right[0], [4 / 3, 1 + 8 / 3])  # along the line, a third out
    np.testing.assert_allclose(left[1], [4 - 4 / 3, 9 - 8 / 3])


@settings(deadline=None, max_examples=60)
@given(
    st.lists(st.floats(0.2, 6.0), min_size=2, max_size=10),
    st.data(),
    st.sampled_from(["linear", "constant", "cycle"]),
)
def test_runs_of_auto_keys_are_c2_at_every_inner_key(gaps, data, ex):
    frames = np.concatenate([[0.0], np.cumsum(gaps)])
    k = frames.size
    values = np.array(data.draw(st.lists(st.floats(-10, 10), min_size=k, max_size=k)))
    tangents = data.draw(st.lists(st.sampled_from(["auto", "linear"]), min_size=k, max_size=k))
    left, right = handles(frames, values, tangents, ex, smoothing=ACCEL)
    p = np.stack([frames, values], axis=1)
    # second derivative per frame² of each segment at its ends (x is linear: handles at thirds)
    h0, h1, p0, p1 = right[:-1], left[1:], p[:-1], p[1:]
    dx = np.diff(frames)
    start = 6 * (p0[:, 1] - 2 * h0[:, 1] + h1[:, 1]) / dx**2
    end = 6 * (h0[:, 1] - 2 * h1[:, 1] + p1[:, 1]) / dx**2
    auto = np.array([t == "auto" for t in tangents])
    inner = np.flatnonzero(auto[1:-1]) + 1
    scale = 1 + np.abs(values).max() / dx.min() ** 2
    np.testing.assert_allclose(end[inner - 1], start[inner], rtol=0, atol=1e-9 * scale)


@settings(deadline=None)
@given(st.integers(1, 40), st.integers(0, 2**32 - 1))
def test_cyclic_tridiagonal_solver_matches_a_dense_solve(n, seed):
    rng = np.random.default_rng(seed)
    a, c, d = rng.normal(size=(3, n))
    b = np.abs(a) + np.abs(c) + 0.5 + rng.random(n)
    matrix = np.diag(b)
    for i in range(n):
        matrix[i, (i - 1) % n] += a[i]
        matrix[i, (i + 1) % n] += c[i]
    np.testing.assert_allclose(_solve_cyclic_tridiagonal(a, b, c, d), np.linalg.solve(matrix, d),
                               rtol=1e-10, atol=1e-12)  # fmt: skip


def test_smoothing_names_are_checked():
    with pytest.raises(ValueError, match="smoothing"):
        handles([0.0, 1.0], [0.0, 1.0], smoothing="bezier")


# --- Natural (C2) runs ----------------------------------------------------------------------------


def _slopes(frames, values, left, right):
    return (right[:, 1] - values) / (right[:, 0] - frames), (values - left[:, 1]) / (
        frames - left[:, 0]
    )


def test_natural_keys_follow_scipys_natural_spline():
    f = np.array([0.0, 1.5, 2.0, 5.0, 6.0, 9.5])
    v = np.array([0.0, 2.0, -1.0, 3.0, 3.5, 0.0])
    left, right = handles(f, v, "natural")
    spline = CubicSpline(f, v, bc_type="natural")
    out_slope, in_slope = _slopes(f, v, left, right)
    np.testing.assert_allclose(out_slope, spline(f, 1), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(in_slope, spline(f, 1), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(right[:, 0] - f, np.r_[np.diff(f), f[-1] - f[-2]] / 3)
    for i in range(len(f) - 1):
        for t in np.linspace(f[i], f[i + 1], 7)[1:-1]:
            got = bezier_value_at([f[i], v[i]], right[i], left[i + 1], [f[i + 1], v[i + 1]], t)
            assert got == pytest.approx(float(spline(t)), abs=1e-9)


def test_natural_runs_end_at_other_modes_and_at_non_bezier_segments():
    f = np.array([0.0, 1.0, 3.0, 4.0, 6.0, 7.0, 8.5, 10.0])
    v = np.array([0.0, 2.0, 1.0, 5.0, 4.0, 0.0, 2.0, 1.0])
    modes = ["natural"] * 3 + ["auto"] + ["natural"] * 4
    interp = ["bezier"] * 5 + ["linear"] + ["bezier"] * 2
    left, right = handles(f, v, modes, interpolations=interp)
    out_slope, _ = _slopes(f, v, left, right)
    for run in ([0, 1, 2], [4, 5], [6, 7]):
        spline = CubicSpline(f[run], v[run], bc_type="natural")
        np.testing.assert_allclose(out_slope[run], spline(f[run], 1), rtol=1e-12, atol=1e-12)


def test_a_lone_natural_key_takes_the_natural_spline_through_its_neighbours():
    f = np.array([0.0, 1.0, 4.0])
    v = np.array([0.0, 3.0, 0.0])
    left, right = handles(f, v, ["auto", "natural", "auto"])
    expected = CubicSpline(f, v, bc_type="natural")(1.0, 1)
    assert _slopes(f, v, left, right)[0][1] == pytest.approx(float(expected))
    assert float(expected) == pytest.approx((3 * 3.0 + 1 * -1.0) / 4)
    interp = ["bezier", "constant", "bezier"]
    left, right = handles(f, v, ["auto", "natural", "auto"], interpolations=interp)
    assert _slopes(f, v, left, right)[0][1] == pytest.approx(3.0)  # only the joined secant


def test_natural_end_keys_are_not_flattened_by_constant_extrapolation():
    left, right = handles([0.0, 1.0], [0.0, 3.0], "natural", "constant")
    np.testing.assert_allclose(right[0], [1 / 3, 1.0])
    np.testing.assert_allclose(left[0], [-1 / 3, -1.0])


@settings(deadline=None)
@given(st.integers(1, 60), st.integers(0, 2**32 - 1))
def test_tridiagonal_solver_matches_a_dense_solve(n, seed):
    rng = np.random.default_rng(seed)
    a, c, d = rng.normal(size=(3, n))
    b = np.abs(a) + np.abs(c) + 0.5 + rng.random(n)
    matrix = np.diag(b) + np.diag(a[1:], -1) + np.diag(c[:-1], 1)
    np.testing.assert_allclose(_solve_tridiagonal(a, b, c, d), np.linalg.solve(matrix, d),
                               rtol=1e-10, atol=1e-12)  # fmt: skip


# --- Properties over whole tracks -----------------------------------------------------------------


_computed_modes = st.sampled_from(TANGENT_MODES[:5])


@st.composite
def tracks(draw, modes=_computed_modes):
    k = draw(st.integers(2, 12))
    gaps = draw(st.lists(st.floats(0.1, 40.0), min_size=k - 1, max_size=k - 1))
    frames = np.concatenate([[0.0], np.cumsum(gaps)])
    values = np.array(draw(st.lists(st.floats(-100, 100), min_size=k, max_size=k)))
    tangents = draw(st.lists(modes, min_size=k, max_size=k))
    ex = (draw(st.sampled_from(EXTRAPOLATIONS)), draw(st.sampled_from(EXTRAPOLATIONS)))
    return frames, values, tangents, ex


@settings(deadline=None)
@given(tracks(modes=st.just("auto-clamped")))
def test_auto_clamped_handles_never_overshoot_their_segments_keys(track):
    frames, values, tangents, ex = track
    left, right = handles(frames, values, tangents, ex)
    lo = np.minimum(values[:-1], values[1:])
    hi = np.maximum(values[:-1], values[1:])
    tol = 1e-9 * (1 + np.abs(values).max())
    for control in (right[:-1, 1], left[1:, 1]):
        assert np.all(control >= lo - tol) and np.all(control <= hi + tol)


@settings(deadline=None)
@given(tracks())
def test_computed_handles_never_make_a_segment_run_backwards(track):
    frames, values, tangents, ex = track
    left, right = handles(frames, values, tangents, ex)
    p = np.stack([frames, values], axis=1)
    u = np.linspace(0.0, 1.0, 101)
    assert np.all(x_derivative(p[:-1], right[:-1], left[1:], p[1:], u) >= -1e-9)
    assert np.all(left[:, 0] <= frames) and np.all(right[:, 0] >= frames)


@settings(deadline=None, max_examples=60)
@given(tracks(modes=st.sampled_from(["auto-clamped", "auto-clamped", "auto", "linear"])))
def test_continuous_acceleration_keeps_auto_clamped_handles_between_the_keys(track):
    frames, values, tangents, ex = track
    left, right = handles(frames, values, tangents, ex, smoothing=ACCEL)
    lo = np.minimum(values[:-1], values[1:])
    hi = np.maximum(values[:-1], values[1:])
    tol = 1e-9 * (1 + np.abs(values).max())
    clamped = np.array([t == "auto-clamped" for t in tangents])
    for control, owner in ((right[:-1, 1], clamped[:-1]), (left[1:, 1], clamped[1:])):
        assert np.all(control[owner] >= lo[owner] - tol)
        assert np.all(control[owner] <= hi[owner] + tol)
    p = np.stack([frames, values], axis=1)
    u = np.linspace(0.0, 1.0, 101)
    assert np.all(x_derivative(p[:-1], right[:-1], left[1:], p[1:], u) >= -1e-9)


# --- Segment correction, dragging, alignment ------------------------------------------------------


def test_correct_segment_scales_an_overlong_handle_toward_its_key():
    h0, h1 = correct_segment([0.0, 0.0], [4.0, 8.0], [1.5, 1.0], [2.0, 1.0])
    np.testing.assert_allclose(h0, [2.0, 4.0])  # reach 4 > span 2: halved, direction kept
    np.testing.assert_array_equal(h1, [1.5, 1.0])


def test_correct_segment_moves_wrong_side_handles_onto_their_keys_frame():
    h0, h1 = correct_segment([0.0, 0.0], [-1.0, 2.0], [3.0, 5.0], [2.0, 1.0])
    np.testing.assert_array_equal(h0, [0.0, 2.0])
    np.testing.assert_array_equal(h1, [2.0, 5.0])


def test_correct_segment_of_zero_span_collapses_handles_onto_keys():
    h0, h1 = correct_segment([1.0, 0.0], [2.0, 1.0], [0.0, 3.0], [1.0, 2.0])
    np.testing.assert_array_equal(h0, [1.0, 0.0])
    np.testing.assert_array_equal(h1, [1.0, 2.0])


@st.composite
def segments(draw):
    m = draw(st.integers(1, 8))
    start = np.array(draw(st.lists(st.floats(-50, 50), min_size=m, max_size=m)))
    span = np.array(draw(st.lists(st.floats(0.0, 20.0), min_size=m, max_size=m)))
    reach = draw(st.lists(st.floats(-3.0, 3.0), min_size=2 * m, max_size=2 * m))
    heights = draw(st.lists(st.floats(-50, 50), min_size=4 * m, max_size=4 * m))
    r = np.array(reach).reshape(m, 2) * np.maximum(span, 1.0)[:, None]
    y = np.array(heights).reshape(m, 4)
    p0 = np.stack([start, y[:, 0]], axis=1)
    p1 = np.stack([start + span, y[:, 3]], axis=1)
    h0 = np.stack([start + r[:, 0], y[:, 1]], axis=1)
    h1 = np.stack([start + span - r[:, 1], y[:, 2]], axis=1)
    return p0, h0, h1, p1


@settings(deadline=None)
@given(segments())
def test_corrected_segments_are_monotone_in_frame(seg):
    p0, h0, h1, p1 = seg
    c0, c1 = correct_segment(p0, h0, h1, p1)
    u = np.linspace(0.0, 1.0, 401)
    scale = 1e-9 * (1 + np.abs(p0[:, 0]).max() + np.abs(p1[:, 0]).max())
    assert np.all(x_derivative(p0, c0, c1, p1, u) >= -scale)
    np.testing.assert_array_equal(correct_segment(p0, c0, c1, p1)[0], c0)  # idempotent
    np.testing.assert_array_equal(correct_segment(p0, c0, c1, p1)[1], c1)


@settings(deadline=None)
@given(segments())
def test_correct_segment_leaves_valid_segments_unchanged(seg):
    p0, h0, h1, p1 = seg
    span = p1[:, 0] - p0[:, 0]
    valid = (h0[:, 0] >= p0[:, 0]) & (h0[:, 0] - p0[:, 0] <= span)
    valid &= (h1[:, 0] <= p1[:, 0]) & (p1[:, 0] - h1[:, 0] <= span)
    c0, c1 = correct_segment(p0, h0, h1, p1)
    np.testing.assert_array_equal(c0[valid], h0[valid])
    np.testing.assert_array_equal(c1[valid], h1[valid])


@settings(deadline=None)
@given(segments())
def test_correct_segment_corrects_each_segment_of_a_batch_as_it_would_alone(seg):
    """A batch with long and valid handles mixed (or none long: nothing scaled) gives each
    segment the bits it gets corrected on its own."""
    p0, h0, h1, p1 = seg
    c0, c1 = correct_segment(p0, h0, h1, p1)
    for i in range(p0.shape[0]):
        alone = correct_segment(p0[i], h0[i], h1[i], p1[i])
        np.testing.assert_array_equal(c0[i], alone[0])
        np.testing.assert_array_equal(c1[i], alone[1])


def test_correct_segment_accepts_single_segments_and_rejects_reversed_ones():
    h0, h1 = correct_segment([0, 0], [1, 1], [2, 2], [3, 3])
    assert h0.shape == h1.shape == (2,)
    with pytest.raises(ValueError, match="p1"):
        correct_segment([[3.0, 0.0]], [[4.0, 0.0]], [[0.0, 0.0]], [[1.0, 0.0]])


def test_clamp_handle_frame_keeps_a_dragged_handle_between_its_key_and_neighbour():
    assert clamp_handle_frame(10.0, "right", (8.0, 3.0), 20.0) == (10.0, 3.0)
    assert clamp_handle_frame(10.0, "right", (25.0, 3.0), 20.0) == (20.0, 3.0)
    assert clamp_handle_frame(10.0, "right", (15.0, 3.0), 20.0) == (15.0, 3.0)
    assert clamp_handle_frame(10.0, "left", (12.0, -1.0), 0.0) == (10.0, -1.0)
    assert clamp_handle_frame(10.0, "left", (-5.0, -1.0), 0.0) == (0.0, -1.0)
    assert clamp_handle_frame(10.0, "left", (-5.0, -1.0)) == (-5.0, -1.0)
    assert clamp_handle_frame(10.0, "right", (5.0, 2.0), None) == (10.0, 2.0)


def test_clamped_drags_keep_the_segment_monotone():
    rng = np.random.default_rng(7)
    for _ in range(200):
        a, b = sorted(rng.uniform(-10, 10, 2))
        h0 = clamp_handle_frame(a, "right", rng.uniform(-30, 30, 2), b)
        h1 = clamp_handle_frame(b, "left", rng.uniform(-30, 30, 2), a)
        u = np.linspace(0, 1, 201)
        d = x_derivative(np.array([a, 0.0]), np.array(h0), np.array(h1), np.array([b, 0.0]), u)
        assert np.all(d >= -1e-9)


def test_clamp_handle_frame_rejects_bad_arguments():
    with pytest.raises(ValueError, match="side"):
        clamp_handle_frame(0.0, "up", (1.0, 0.0), 2.0)
    with pytest.raises(ValueError, match="neighbour_frame"):
        clamp_handle_frame(0.0, "right", (1.0, 0.0), -2.0)
    with pytest.raises(ValueError, match="handle"):
        clamp_handle_frame(0.0, "right", (1.0, np.nan), 2.0)


def test_align_opposite_turns_the_other_handle_collinear_keeping_its_length():
    out = align_opposite([0.0, 0.0], [3.0, 4.0], [-1.0, 0.0])
    np.testing.assert_allclose(out, [-0.6, -0.8])
    out = align_opposite([1.0, 1.0], [0.0, 1.0], [1.0, 3.0])
    np.testing.assert_allclose(out, [3.0, 1.0])


def test_align_opposite_with_a_handle_on_its_key_changes_nothing_and_broadcasts():
    np.testing.assert_array_equal(align_opposite([1.0, 1.0], [1.0, 1.0], [2.0, 5.0]), [2.0, 5.0])
    keys = np.zeros((3, 2))
    moved = np.array([[1.0, 0.0], [0.0, 2.0], [0.0, 0.0]])
    out = align_opposite(keys, moved, [[0.0, 5.0], [3.0, 4.0], [7.0, 7.0]])
    np.testing.assert_allclose(out, [[-5.0, 0.0], [0.0, -5.0], [7.0, 7.0]])


@settings(deadline=None)
@given(
    st.tuples(st.floats(-10, 10), st.floats(-10, 10)),
    st.tuples(st.floats(-10, 10), st.floats(-10, 10)),
    st.tuples(st.floats(-10, 10), st.floats(-10, 10)),
)
def test_aligned_handles_are_collinear_and_opposite(key, moved, opposite):
    key, moved, opposite = map(np.array, (key, moved, opposite))
    out = align_opposite(key, moved, opposite)
    a, b = moved - key, out - key
    if np.hypot(*a) > 1e-6:
        assert np.hypot(*b) == pytest.approx(np.hypot(*(opposite - key)), abs=1e-9)
        assert a[0] * b[1] - a[1] * b[0] == pytest.approx(0.0, abs=1e-8)
        assert a @ b <= 1e-9


# --- Arguments ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"tangents": ["auto", "smooth"]}, r"tangents\[1\]"),
        ({"tangents": ["auto"]}, "tangents"),
        ({"frames": [1.0, 0.0]}, "frames"),
        ({"frames": [0.0, np.inf]}, "frames"),
        ({"values": [0.0]}, "values"),
        ({"interpolations": ["bezier"]}, "interpolations"),
        ({"left": np.zeros((3, 2))}, "left"),
        ({"tangents": ["free", "auto"], "right": [[np.nan, 0.0], [0.0, 0.0]]}, r"right\[0\]"),
        ({"extrapolation": ("constant", "bounce")}, "extrapolation"),
        ({"extrapolation": ("constant",)}, "extrapolation"),
    ],
)
def test_bad_arguments_raise_value_errors_naming_them(kwargs, match):
    args = {
        "frames": [0.0, 1.0],
        "values": [0.0, 1.0],
        "tangents": ["auto", "auto"],
        "interpolations": ["bezier", "bezier"],
        "left": np.zeros((2, 2)),
        "right": np.zeros((2, 2)),
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        compute_handles(**args)


def test_one_extrapolation_name_means_both_sides():
    f, v = [0.0, 2.0, 6.0], [0.0, 2.0, 10.0]
    for name in EXTRAPOLATIONS:
        one = handles(f, v, "auto", name)
        two = handles(f, v, "auto", (name, name))
        np.testing.assert_array_equal(one[0], two[0])
        np.testing.assert_array_equal(one[1], two[1])


def _bits(pair):
    return [np.ascontiguousarray(side).tobytes() for side in pair]


@settings(deadline=None, max_examples=200)
@given(
    blender_tracks(),
    blender_tracks(),
    st.sampled_from(SMOOTHINGS),
    st.sampled_from(SMOOTHINGS),
    st.sampled_from(["same object", "equal copy", "last key moved", "other frames"]),
)
def test_a_handle_cache_gives_the_bits_of_an_uncached_call(first, second, smooth_1, smooth_2, how):
    """A cache filled by one call, then used for another (the same frames with other values,
    modes and extrapolation, or other frames), gives exactly what no cache gives, each time."""
    f1, v1, m1, l1, r1, ex1 = first
    f2, v2, m2, l2, r2, ex2 = second
    k = min(len(f1), len(f2))
    if how != "other frames":
        f1, v1, m1, l1, r1 = f1[:k], v1[:k], m1[:k], l1[:k], r1[:k]
        v2, m2, l2, r2 = v2[:k], m2[:k], l2[:k], r2[:k]
        f2 = f1 if how == "same object" else f1.copy()
        if how == "last key moved":
            f2[-1] += 0.25
    cache = HandleCache()
    calls = [
        (f1, v1, m1, ["bezier"] * len(f1), l1, r1, ex1, smooth_1),
        (f2, v2, m2, ["bezier"] * len(f2), l2, r2, ex2, smooth_2),
    ]
    for args in [*calls, calls[0]]:
        assert _bits(compute_handles(*args, cache=cache)) == _bits(compute_handles(*args))


def test_a_handle_cache_sees_frames_changed_in_place():
    """The cache compares the frames with its own copy: an array changed in place after a call
    is not taken for the frames it held."""
    frames = np.array([0.0, 1.0, 3.0, 4.0, 8.0])
    values = np.array([0.0, 2.0, 1.0, 3.0, 0.0])
    args = (["auto"] * 5, ["bezier"] * 5, np.zeros((5, 2)), np.zeros((5, 2)))
    cache = HandleCache()
    before = compute_handles(frames, values, *args, cache=cache)
    frames[2] = 2.0
    got = compute_handles(frames, values, *args, cache=cache)
    assert _bits(got) == _bits(compute_handles(frames.copy(), values, *args))
    assert not np.array_equal(got[0], before[0])


def test_track_copies_share_a_handle_cache_without_seeing_each_others_frames():
    """A copy whose keys moved in frame and the original edited in value alone: each gets the
    handles a fresh track of its own keys gets (the shared cache never serves the other's)."""
    frames = np.arange(12.0) ** 1.2
    values = np.sin(frames)
    track = Track.from_keys(frames, values)
    other = track.copy()
    other.move_keys([3, 4], 0.3, 0.0)
    assert other.left_handles.shape == (12, 2)  # (handles computed for the moved frames)
    track.set_keys([2, 3, 4, 5], values=[1.0, -1.0, 2.0, 0.5])
    for live in (track, other):
        fresh = Track.from_keys(live.frames, live.values)
        assert live.left_handles.tobytes() == fresh.left_handles.tobytes()
        assert live.right_handles.tobytes() == fresh.right_handles.tobytes()


def test_a_handle_cache_keeps_more_than_the_frames_only_once_they_came_twice():
    """A track computed once (a loaded scene's) keeps only a copy of its frames; the frames'
    own results are kept from their second call on, and dropped when other frames come."""
    frames = np.array([0.0, 1.0, 3.0, 4.0])
    args = ([0.0, 1.0, 0.0, 2.0], ["auto"] * 4, ["bezier"] * 4, np.zeros((4, 2)), np.zeros((4, 2)))
    cache = HandleCache()
    compute_handles(frames, *args, cache=cache)
    assert cache._entry is not None and cache._entry[3] is None
    compute_handles(frames.copy(), *args, cache=cache)
    kept = cache._entry[3]
    assert kept is not None
    compute_handles(frames, *args, cache=cache)
    assert cache._entry[3] is kept
    compute_handles(frames + 1.0, *args, cache=cache)
    assert cache._entry[3] is None
