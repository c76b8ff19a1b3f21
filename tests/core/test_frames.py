from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import ArrayLike

from core.curve import Curve
from core.frames import frenet_frames, frenet_tangents, look_at, rotation_minimizing_frames
from core.splines import bezier_chain, catmull_rom, linear, natural_cubic


class Helix:
    """(r cos u, r sin u, c u): constant curvature r/w² and torsion c/w², w = √(r² + c²)."""

    def __init__(self, r: float = 2.0, c: float = 0.5, domain: tuple[float, float] = (0, 10)):
        self.r, self.c, self.domain = r, c, domain

    def evaluate(self, u: ArrayLike, n: int = 0) -> np.ndarray:
        u = np.asarray(u, dtype=np.float64)
        phase = u + n * np.pi / 2
        z = {0: self.c * u, 1: self.c + 0 * u}.get(n, 0 * u)
        return np.stack([self.r * np.cos(phase), self.r * np.sin(phase), z], axis=-1)

    def closed_form(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r, c, w = self.r, self.c, np.hypot(self.r, self.c)
        zero, one = 0 * u, 1 + 0 * u
        tangent = np.stack([-r * np.sin(u), r * np.cos(u), c * one], axis=-1) / w
        normal = np.stack([-np.cos(u), -np.sin(u), zero], axis=-1)
        binormal = np.stack([c * np.sin(u), -c * np.cos(u), r * one], axis=-1) / w
        return tangent, normal, binormal


class Polynomial:
    """P(u) = Σ coefficients[k] u^k on a domain; exact derivatives of any order."""

    def __init__(self, coefficients: ArrayLike, domain: tuple[float, float] = (-1.0, 1.0)):
        self.coefficients = np.asarray(coefficients, dtype=np.float64)
        self.domain = domain

    def evaluate(self, u: ArrayLike, n: int = 0) -> np.ndarray:
        u = np.atleast_1d(np.asarray(u, dtype=np.float64))
        out = np.zeros((u.shape[0], self.coefficients.shape[1]))
        for k in range(n, self.coefficients.shape[0]):
            factor = np.prod(np.arange(k - n + 1, k + 1, dtype=np.float64))
            out += factor * self.coefficients[k] * u[:, None] ** (k - n)
        return out


def _circle_2d() -> Polynomial:
    class Circle(Polynomial):
        def evaluate(self, u: ArrayLike, n: int = 0) -> np.ndarray:
            phase = np.asarray(u, dtype=np.float64) + n * np.pi / 2
            return 3.0 * np.stack([np.cos(phase), np.sin(phase)], axis=-1)

    return Circle(np.zeros((1, 2)), domain=(0.0, 2 * np.pi))


def _assert_proper_orthonormal(frames: np.ndarray, atol: float = 1e-12) -> None:
    assert np.all(np.isfinite(frames))
    eye = np.broadcast_to(np.eye(3), frames.shape)
    np.testing.assert_allclose(frames @ np.swapaxes(frames, -1, -2), eye, atol=atol)
    np.testing.assert_allclose(np.linalg.det(frames), 1.0, atol=atol)
    np.testing.assert_allclose(np.cross(frames[..., 0, :], frames[..., 1, :]), frames[..., 2, :],
                               atol=atol)  # fmt: skip


_seeds = st.integers(0, 2**32 - 1)
_kinds = st.sampled_from(["natural", "catmull_rom", "centripetal", "bezier"])


def _random_curve(seed: int, kind: str) -> Curve:
    rng = np.random.default_rng(seed)
    points = rng.uniform(-5.0, 5.0, size=(7, 3))
    if kind == "natural":
        return natural_cubic(points)
    if kind == "catmull_rom":
        return catmull_rom(points)
    if kind == "centripetal":
        return catmull_rom(points, alpha=0.5)
    return bezier_chain(points)


# ---------------------------------------------------------------- Frenet


def test_frenet_frame_of_a_helix_matches_the_closed_form() -> None:
    helix = Helix()
    u = np.linspace(0.0, 10.0, 97)
    frames = frenet_frames(helix, u)
    assert frames.shape == (97, 3, 3)
    for row, expected in zip(range(3), helix.closed_form(u), strict=True):
        np.testing.assert_allclose(frames[:, row], expected, atol=1e-12)
    assert frenet_frames(helix, 2.5).shape == (3, 3)
    np.testing.assert_array_equal(frenet_frames(helix, 2.5), frenet_frames(helix, [2.5])[0])


@settings(deadline=None, max_examples=40)
@given(_seeds, _kinds)
def test_frenet_frames_are_orthonormal_and_right_handed(seed: int, kind: str) -> None:
    curve = _random_curve(seed, kind)
    u = np.linspace(*curve.domain, 301)
    frames = frenet_frames(curve, u)
    _assert_proper_orthonormal(frames)
    # The tangent is the direction of motion wherever the curve moves.
    d1 = curve.evaluate(u, 1)
    speed = np.linalg.norm(d1, axis=1)
    moving = speed > 1e-6 * speed.max()
    np.testing.assert_allclose(frames[moving, 0], d1[moving] / speed[moving, None], atol=1e-9)


@settings(deadline=None, max_examples=40)
@given(_seeds, st.sampled_from(["natural", "catmull_rom", "centripetal", "bezier", "stationary"]))
def test_frenet_tangents_are_the_frames_tangent_rows_bit_for_bit(seed: int, kind: str) -> None:
    if kind == "stationary":  # zero speed, straight and stationary stretches
        curve = linear([[0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 1, 0], [1, 2, 0]])
    else:
        curve = _random_curve(seed, kind)
    rng = np.random.default_rng(seed)
    u = rng.permutation(
        np.concatenate([np.linspace(*curve.domain, 97), rng.uniform(*curve.domain, 9)])
    )
    assert frenet_tangents(curve, u).tobytes() == frenet_frames(curve, u)[:, 0].tobytes()
    one = float(u[3])
    assert frenet_tangents(curve, one).tobytes() == frenet_frames(curve, one)[0].tobytes()


def test_unsorted_queries_give_the_frames_of_the_sorted_ones() -> None:
    curve = natural_cubic([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 1, 0], [4, 1, 2], [5, 0, 0]])
    u = np.array([4.5, 0.2, 3.0, 1.1, 0.7, 2.6, 1.9])
    order = np.argsort(u)
    np.testing.assert_allclose(frenet_frames(curve, u)[order], frenet_frames(curve, u[order]))


@pytest.mark.parametrize(
    "line",
    [
        Polynomial([[1.0, 2.0, 3.0], [0.5, -1.0, 2.0]]),  # uniform speed, P'' = 0
        Polynomial([[1.0, 2.0, 3.0], [0.5, -1.0, 2.0], [0.15, -0.3, 0.6]]),  # P'' ∥ P'
        linear([[0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 5.0, 0.0]]),  # along the y axis
    ],
)
def test_a_straight_line_gets_a_constant_normal_and_no_nan(line: Curve) -> None:
    u = np.linspace(line.domain[0] + 0.05, line.domain[1], 50)
    frames = frenet_frames(line, u)
    _assert_proper_orthonormal(frames)
    np.testing.assert_allclose(frames, np.broadcast_to(frames[0], (50, 3, 3)), atol=1e-15)
    # Deterministic: the world axis least aligned with the tangent, made perpendicular.
    tangent = frames[0, 0]
    axis = np.eye(3)[np.argmin(np.abs(tangent))]
    expected = axis - (axis @ tangent) * tangent
    np.testing.assert_allclose(frames[0, 1], expected / np.linalg.norm(expected), atol=1e-15)


def test_a_polyline_keeps_one_normal_across_its_corners() -> None:
    polyline = linear([[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]])
    frames = frenet_frames(polyline, np.linspace(0, 3, 31))
    _assert_proper_orthonormal(frames)
    assert np.all(np.isfinite(frames))


def test_an_inflection_carries_the_previous_normal_through() -> None:
    s_curve = Polynomial([[0, 0, 0], [1, 0, 0], [0, 0, 0], [0, 1, 0]])  # (u, u³, 0)
    frames = frenet_frames(s_curve, np.array([-0.5, -0.1, 0.0, 0.1, 0.5]))
    _assert_proper_orthonormal(frames)
    np.testing.assert_allclose(frames[2, 0], [1, 0, 0], atol=1e-15)
    # Concave down before the inflection (normal −y), carried at u = 0, then the Frenet flip.
    np.testing.assert_allclose(frames[1:3, 1], [[0, -1, 0]] * 2, atol=0.05)
    np.testing.assert_allclose(frames[2, 1], [0, -1, 0], atol=1e-15)
    np.testing.assert_allclose(frames[3, 1], [0, 1, 0], atol=0.05)
    # The carried normal comes from the curve, not from the other queries: alone or not, the
    # inflection gets the same frame.
    np.testing.assert_array_equal(frenet_frames(s_curve, [0.0, 0.1])[0], frames[2])
    np.testing.assert_array_equal(frenet_frames(s_curve, 0.0), frames[2])


def test_a_natural_spline_end_has_the_same_frame_alone_as_in_a_bake() -> None:
    # P'' = 0 at a natural spline's ends: the normal is carried from the curve next to them.
    curve = natural_cubic([[0, 0, 0], [1, 1, 0], [2, 0, 1], [3, 2, 1]])
    u = np.linspace(0.0, 3.0, 31)
    baked = frenet_frames(curve, u)
    for i in (0, 15, 30):
        np.testing.assert_array_equal(frenet_frames(curve, u[i]), baked[i])
    near_start = frenet_frames(curve, 1e-3)
    assert float(baked[0, 1] @ near_start[1]) > 0.99


def test_zero_speed_ends_take_the_tangent_from_the_second_derivative() -> None:
    # p0 = p1 and p2 = p3: P' vanishes at both ends of the segment.
    p0, p2 = np.array([0.0, 0.0, 0.0]), np.array([1.0, 2.0, 0.0])
    curve = bezier_chain([p0, p0, p2, p2])
    frames = frenet_frames(curve, np.array([0.0, 1e-4, 1.0 - 1e-4, 1.0]))
    _assert_proper_orthonormal(frames)
    direction = (p2 - p0) / np.linalg.norm(p2 - p0)
    np.testing.assert_allclose(frames[:, 0], [direction] * 4, atol=1e-12)


def test_a_cusp_points_along_the_curve_leaving_it() -> None:
    cusp = Polynomial([[0, 0, 0], [0, 0, 0], [0, 1, 0], [1, 0, 0.5]])  # (u³, u², u³/2)
    frames = frenet_frames(cusp, np.array([-1e-3, 0.0, 1e-3]))
    _assert_proper_orthonormal(frames)
    np.testing.assert_allclose(frames[1, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(frames[1, 0], frames[2, 0], atol=2e-3)
    np.testing.assert_allclose(frames[1, 0], -frames[0, 0], atol=2e-3)
    # The binormal is the limit direction of P' × P'' = (u²/2)·P'' × P''' on both sides.
    np.testing.assert_allclose(frames[:, 2], [frames[1, 2]] * 3, atol=2e-3)


def test_a_stationary_curve_gets_the_world_axes() -> None:
    point = Polynomial([[1.0, 2.0, 3.0]], domain=(0.0, 1.0))
    frames = frenet_frames(point, np.linspace(0, 1, 5))
    np.testing.assert_array_equal(frames, np.broadcast_to(np.eye(3), (5, 3, 3)))


def test_a_stationary_stretch_borrows_the_previous_tangent() -> None:
    curve = linear([[0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 1, 0]])  # segment 1 stands still
    frames = frenet_frames(curve, np.array([0.5, 1.5, 2.5]))
    np.testing.assert_allclose(frames[:, 0], [[1, 0, 0], [1, 0, 0], [0, 1, 0]], atol=1e-15)
    np.testing.assert_allclose(frenet_frames(curve, [1.5, 2.5])[0, 0], [0, 1, 0], atol=1e-15)


def test_a_2d_curve_is_framed_in_the_plane_z_equals_zero() -> None:
    circle = _circle_2d()
    u = np.linspace(0, 2 * np.pi, 13)
    frames = frenet_frames(circle, u)
    _assert_proper_orthonormal(frames)
    np.testing.assert_allclose(frames[:, 1], np.stack([-np.cos(u), -np.sin(u), 0 * u], 1),
                               atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(frames[:, 2], [[0, 0, 1]] * 13, atol=1e-12)


def test_frenet_rejects_bad_tolerance_and_bad_curves() -> None:
    with pytest.raises(ValueError, match="tolerance"):
        frenet_frames(Helix(), 0.5, tolerance=0.0)
    with pytest.raises(ValueError, match="curve: expected 2-D or 3-D"):
        frenet_frames(Polynomial(np.ones((3, 4))), 0.5)
    with pytest.raises(ValueError, match="u: expected finite"):
        frenet_frames(Helix(), [0.0, np.nan])


# ---------------------------------------------------------------- rotation-minimising


def _helix_rmf_normal(helix: Helix, u: np.ndarray) -> np.ndarray:
    """RMF normal starting at the Frenet normal: rotated from it by θ = −∫τ ds = −c·u/w."""
    _, normal, binormal = helix.closed_form(u)
    theta = -helix.c * (u - helix.domain[0]) / np.hypot(helix.r, helix.c)
    return np.cos(theta)[:, None] * normal + np.sin(theta)[:, None] * binormal


def test_rmf_of_a_helix_matches_the_closed_form() -> None:
    helix = Helix()
    u = np.array([-3.0, -0.4, 0.0, 0.37, 2.0, 5.5, 9.99, 10.0])  # also before the domain start
    frames = rotation_minimizing_frames(helix, u)
    _assert_proper_orthonormal(frames)
    np.testing.assert_allclose(frames[:, 0], helix.closed_form(u)[0], atol=1e-12)
    np.testing.assert_allclose(frames[:, 1], _helix_rmf_normal(helix, u), atol=1e-10)
    # Uniform steps only (no refinement): 4th order, error ∝ step⁴.
    errors = [
        np.abs(
            rotation_minimizing_frames(helix, u, steps_per_unit=n, max_turn=np.pi)[:, 1]
            - _helix_rmf_normal(helix, u)
        ).max()
        for n in (8, 16)
    ]
    assert 1e-9 < errors[1] < 1e-7
    assert 12 < errors[0] / errors[1] < 20
    # Refinement where the tangent turns fast brings a coarse grid to the fine accuracy.
    refined = rotation_minimizing_frames(helix, u, steps_per_unit=1, max_turn=0.05)
    np.testing.assert_allclose(refined[:, 1], _helix_rmf_normal(helix, u), atol=1e-9)


def test_rmf_is_independent_of_the_query_spacing() -> None:
    curve = natural_cubic(np.random.default_rng(7).uniform(-5, 5, size=(8, 3)))
    fine = np.linspace(0.0, 7.0, 701)
    coarse = fine[::70]
    np.testing.assert_allclose(
        rotation_minimizing_frames(curve, coarse),
        rotation_minimizing_frames(curve, fine)[::70],
        atol=1e-14,
    )
    single = rotation_minimizing_frames(curve, 4.9)
    beyond = rotation_minimizing_frames(curve, [4.9, 7.6, -0.3])  # past both ends of the domain
    np.testing.assert_allclose(beyond[0], single, atol=1e-14)
    np.testing.assert_allclose(single, rotation_minimizing_frames(curve, fine)[490], atol=1e-14)
    shuffled = np.random.default_rng(1).permutation(fine)
    np.testing.assert_allclose(
        rotation_minimizing_frames(curve, shuffled),
        rotation_minimizing_frames(curve, fine)[np.searchsorted(fine, shuffled)],
        atol=1e-14,
    )


@settings(deadline=None, max_examples=25)
@given(_seeds, _kinds)
def test_rmf_frames_are_orthonormal_and_follow_the_tangent(seed: int, kind: str) -> None:
    curve = _random_curve(seed, kind)
    u = np.linspace(*curve.domain, 97)
    frames = rotation_minimizing_frames(curve, u)
    _assert_proper_orthonormal(frames)
    np.testing.assert_allclose(frames[:, 0], frenet_frames(curve, u)[:, 0], atol=1e-12)


@settings(deadline=None, max_examples=25)
@given(_seeds, st.sampled_from(["natural", "catmull_rom"]))
def test_rmf_has_no_twist_about_the_tangent(seed: int, kind: str) -> None:
    curve = _random_curve(seed, kind)
    h = 1e-5
    u = np.linspace(0.05, curve.domain[1] - 0.05, 60)
    u = u[np.abs(u - np.round(u)) > 2 * h]  # joints are only C1 for Catmull-Rom
    frames = rotation_minimizing_frames(curve, u)

    def central(step: float) -> np.ndarray:
        ahead = rotation_minimizing_frames(curve, u + step)[:, 1]
        return (ahead - rotation_minimizing_frames(curve, u - step)[:, 1]) / (2 * step)

    # Richardson: a central difference errs by about h²·N‴/6, large where the frame turns fast
    # (near a slow point |dN/du| reaches hundreds); combining h and h/2 cancels that term.
    dn = (4.0 * central(h / 2) - central(h)) / 3.0
    speed = np.linalg.norm(curve.evaluate(u, 1), axis=1)
    twist = np.einsum("ij,ij->i", dn, frames[:, 2]) / speed  # dN/ds · B
    # Against the scale of the turning: dN/ds · T = −(curvature component), not small.
    np.testing.assert_allclose(twist, 0.0, atol=1e-6 * (1 + np.abs(dn).max()))


def test_frenet_twists_where_the_rmf_does_not() -> None:
    helix = Helix()
    u, h = np.linspace(1, 9, 9), 1e-5
    w = np.hypot(helix.r, helix.c)
    for frames_of, expected in ((frenet_frames, helix.c / w**2), (rotation_minimizing_frames, 0)):
        dn = (frames_of(helix, u + h)[:, 1] - frames_of(helix, u - h)[:, 1]) / (2 * h * w)
        twist = np.einsum("ij,ij->i", dn, frames_of(helix, u)[:, 2])
        np.testing.assert_allclose(twist, expected, atol=1e-8)


def test_rmf_of_a_planar_curve_keeps_the_plane_normal() -> None:
    planar = natural_cubic(np.random.default_rng(3).uniform(-5, 5, size=(7, 2)))  # 2-D: z = 0
    u = np.linspace(0.0, 6.0, 121)
    frames = rotation_minimizing_frames(planar, u)
    _assert_proper_orthonormal(frames)
    # Starting from the Frenet normal (in the plane), the binormal stays the plane normal …
    start_binormal = frames[0, 2]
    np.testing.assert_allclose(np.abs(start_binormal), [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(frames[:, 2], np.broadcast_to(start_binormal, (121, 3)), atol=1e-13)
    # … and starting from the plane normal, the normal stays it (Frenet would flip at inflections).
    up = rotation_minimizing_frames(planar, u, initial_normal=[0, 0, 1])
    np.testing.assert_allclose(up[:, 1], [[0, 0, 1]] * 121, atol=1e-13)


def test_rmf_of_a_straight_line_is_constant() -> None:
    line = Polynomial([[1.0, 2.0, 3.0], [0.5, -1.0, 2.0], [0.3, -0.6, 1.2]], domain=(0.0, 2.0))
    frames = rotation_minimizing_frames(line, np.linspace(-0.8, 2, 29))  # P' = 0 at u = −5/6
    _assert_proper_orthonormal(frames)
    np.testing.assert_allclose(frames, np.broadcast_to(frames[0], frames.shape), atol=1e-13)
    np.testing.assert_allclose(frames[0], frenet_frames(line, 0.0), atol=1e-13)


def test_rmf_initial_normal_is_projected_and_validated() -> None:
    helix = Helix()
    tangent, _, binormal = (v[0] for v in helix.closed_form(np.array([0.0])))
    frames = rotation_minimizing_frames(helix, [0.0, 3.0], initial_normal=2 * binormal + tangent)
    np.testing.assert_allclose(frames[0, 1], binormal, atol=1e-13)
    # The frame started from B is the one started from N turned a quarter about the tangent.
    from_n = rotation_minimizing_frames(helix, 3.0)
    np.testing.assert_allclose(frames[1, 1], from_n[2], atol=1e-10)
    # Along the start tangent there is no normal to project: the least aligned world axis, ⟂.
    along = rotation_minimizing_frames(helix, 0.0, initial_normal=3 * tangent)
    axis = np.eye(3)[np.argmin(np.abs(tangent))]
    expected = axis - (axis @ tangent) * tangent
    np.testing.assert_allclose(along[1], expected / np.linalg.norm(expected), atol=1e-12)
    with pytest.raises(ValueError, match=r"initial_normal: .* the zero vector"):
        rotation_minimizing_frames(helix, 1.0, initial_normal=[0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="initial_normal: expected 3"):
        rotation_minimizing_frames(helix, 1.0, initial_normal=[1, 2, 3, 4])


def test_rmf_survives_zero_speed_and_stationary_stretches() -> None:
    curve = bezier_chain([[0, 0, 0], [0, 0, 0], [1, 2, 0], [1, 2, 0], [1, 2, 0], [3, 0, 1],
                          [4, 1, 1]])  # fmt: skip
    frames = rotation_minimizing_frames(curve, np.linspace(0, 2, 41))
    _assert_proper_orthonormal(frames)
    point = Polynomial([[1.0, 2.0, 3.0]], domain=(0.0, 1.0))
    np.testing.assert_allclose(
        rotation_minimizing_frames(point, [0.0, 0.5]), [np.eye(3)] * 2, atol=1e-15
    )


def test_rmf_evaluates_the_curve_only_inside_its_domain_unless_asked() -> None:
    class Strict(Helix):
        def evaluate(self, u: ArrayLike, n: int = 0) -> np.ndarray:
            values = np.asarray(u)
            assert np.all((values >= self.domain[0]) & (values <= self.domain[1])), values
            return super().evaluate(u, n)

    strict = Strict(domain=(0.0, 2.0 + 1 / 3))  # the end is not on the uniform grid
    u = np.array([0.0, 1.0, 2.0, 2.0 + 1 / 3])
    frames = rotation_minimizing_frames(strict, u)
    np.testing.assert_allclose(frames[:, 1], _helix_rmf_normal(strict, u), atol=1e-10)


def test_rmf_rejects_bad_arguments() -> None:
    with pytest.raises(ValueError, match="steps_per_unit"):
        rotation_minimizing_frames(Helix(), 1.0, steps_per_unit=0)
    with pytest.raises(ValueError, match="u: spans"):
        rotation_minimizing_frames(Helix(), 1e9)


# ---------------------------------------------------------------- look-at


def test_look_at_down_the_negative_z_axis_is_the_lecture_camera() -> None:
    frame = look_at([0, 0, 0], [0, 0, -5])
    np.testing.assert_allclose(frame, [[1, 0, 0], [0, 1, 0], [0, 0, -1]], atol=1e-15)
    assert np.linalg.det(frame) == pytest.approx(-1.0)  # rows u, v, w are left-handed
    np.testing.assert_allclose(np.cross(frame[0], frame[1]), -frame[2], atol=1e-15)


def test_look_at_by_hand() -> None:
    frame = look_at([1, 1, 1], [4, 1, 1])  # along +x: right = x × y = z, up = z × x = y
    np.testing.assert_allclose(frame, [[0, 0, 1], [0, 1, 0], [1, 0, 0]], atol=1e-15)
    frame = look_at([0, 0, 0], [1, 0, -1], up=[0, 0, 2])  # non-unit up is fine
    s = np.sqrt(0.5)
    np.testing.assert_allclose(frame, [[0, -1, 0], [s, 0, s], [s, 0, -s]], atol=1e-15)


@settings(deadline=None)
@given(_seeds)
def test_look_at_rows_are_orthonormal_and_keep_up_on_top(seed: int) -> None:
    rng = np.random.default_rng(seed)
    position, target, up = rng.uniform(-5, 5, size=(3, 3))
    frame = look_at(position, target, up)
    np.testing.assert_allclose(frame @ frame.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(frame) == pytest.approx(-1.0)
    view = (target - position) / np.linalg.norm(target - position)
    np.testing.assert_allclose(frame[2], view, atol=1e-12)
    assert frame[0] @ up == pytest.approx(0.0, abs=1e-12)
    assert frame[1] @ up >= 0.0
    # As a rotation: columns (u, v, −w) are proper and map the OpenGL camera's −z to the view.
    rotation = np.stack([frame[0], frame[1], -frame[2]], axis=1)
    assert np.linalg.det(rotation) == pytest.approx(1.0)
    np.testing.assert_allclose(rotation @ [0, 0, -1], view, atol=1e-12)


def test_look_at_straight_down_or_up_keeps_right_along_x() -> None:
    down = look_at([0, 5, 0], [0, 0, 0])
    np.testing.assert_allclose(down, [[1, 0, 0], [0, 0, -1], [0, -1, 0]], atol=1e-15)
    up = look_at([0, 0, 0], [0, 5, 0])
    np.testing.assert_allclose(up, [[1, 0, 0], [0, 0, 1], [0, 1, 0]], atol=1e-15)
    # The limit of tilting a −z-facing camera towards the pole.
    np.testing.assert_allclose(look_at([0, 5, 0], [0, 0, -1e-7]), down, atol=1e-6)
    # Another up: the fallback right is the axis least aligned with it, made ⟂ w.
    np.testing.assert_allclose(
        look_at([0, 0, 0], [0, 0, -2], up=[0, 0, 1]),
        [[1, 0, 0], [0, 1, 0], [0, 0, -1]],
        atol=1e-15,
    )


def test_look_at_is_vectorised_over_positions_and_targets() -> None:
    rng = np.random.default_rng(5)
    positions = rng.uniform(-5, 5, size=(6, 3))
    target = np.array([0.5, 0.0, -0.5])
    frames = look_at(positions, target)
    assert frames.shape == (6, 3, 3)
    for i in range(6):
        np.testing.assert_allclose(frames[i], look_at(positions[i], target), atol=1e-15)
    targets = rng.uniform(-5, 5, size=(6, 3))
    frames = look_at([0, 0, 0], targets, up=[0, 0, 1])
    np.testing.assert_allclose(frames[3], look_at([0, 0, 0], targets[3], [0, 0, 1]), atol=1e-15)
    assert look_at([[0, 0, 0]], [0, 0, 1]).shape == (1, 3, 3)


def test_look_at_rejects_coincident_points_and_bad_shapes() -> None:
    with pytest.raises(ValueError, match="position, target: coincide at index 1"):
        look_at([[0, 0, 0], [1, 2, 3]], [1, 2, 3])
    with pytest.raises(ValueError, match="up: expected a non-zero"):
        look_at([0, 0, 0], [1, 0, 0], up=[0, 0, 0])
    with pytest.raises(ValueError, match="position: expected shape"):
        look_at([0, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="target: expected finite"):
        look_at([0, 0, 0], [np.inf, 0, 0])
    with pytest.raises(ValueError, match="do not broadcast"):
        look_at(np.zeros((2, 3)), np.ones((3, 3)))


def test_reused_rotation_minimizing_state_gives_the_same_frames() -> None:
    from core.frames import rotation_minimizing_frames_from, rotation_minimizing_state
    from core.splines import catmull_rom

    rng = np.random.default_rng(3)
    curve = catmull_rom(np.cumsum(rng.normal(size=(7, 3)), axis=0))
    lo, hi = curve.domain
    u = np.concatenate([[lo, hi], rng.uniform(lo, hi, 40)])
    state = rotation_minimizing_state(curve)
    singles = np.array([rotation_minimizing_frames_from(curve, state, x) for x in u])
    expected = np.array([rotation_minimizing_frames(curve, x) for x in u])
    np.testing.assert_array_equal(singles, expected)
    with pytest.raises(ValueError, match="u"):
        rotation_minimizing_frames_from(curve, state, hi + 1.0)
