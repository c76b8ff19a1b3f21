"""Quaternions for orientation keys: the value type, slerp and squad, in the seed's convention.

Convention (the seed lecture's): ``q.rotate(v) = q⁻¹ · v · q`` with v a pure quaternion, so
``(p * q).rotate(v) == q.rotate(p.rotate(v))``: a product reads left to right, first p then q.
``Quaternion.from_axis_angle(axis, θ)`` turns vectors by +θ right-handed about axis, which makes it
``(cos θ/2, −sin θ/2 · axis)``, the conjugate of the usual *active* quaternion (scipy, glTF:
``q · v · q⁻¹``). ``Quaternion.from_active`` and ``Quaternion.to_active`` are the one crossing
between the two. Quaternions are (w, x, y, z). q and −q are the same rotation but unequal values.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.curve import FloatArray, as_parameter

# slerp falls back to normalised lerp below this angle (radians) between the two quaternions; the
# difference from the true arc there is O(θ³) ≈ 1e-19.
SLERP_LERP_BELOW = 1e-6
# from_matrix accepts a matrix whose MᵀM differs from I, and det from 1, by at most this.
MATRIX_TOLERANCE = 1e-6
# A quaternion whose squared norm is within this of 1 is used as given (so ends stay exact).
_UNIT_SLACK = 1e-15
_TINY = float(np.finfo(np.float64).tiny)  # the smallest normal float
_HUGE = float(np.finfo(np.float64).max)
_BLOCK = 8192


def _real(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name}: expected a real number, got {value!r}")
    result = float(value)
    if not math.isfinite(result):
        raise ValueError(f"{name}: expected a finite number, got {result}")
    return result


class Quaternion:
    """An immutable quaternion w + xi + yj + zk; as a rotation, ``rotate(v) = q⁻¹ v q``."""

    __slots__ = ("_w", "_x", "_y", "_z")
    __array_ufunc__ = None  # so that numpy scalars defer to __rmul__ instead of broadcasting

    _w: float
    _x: float
    _y: float
    _z: float

    def __init__(self, w: float, x: float, y: float, z: float) -> None:
        for slot, value in zip(self.__slots__, (w, x, y, z), strict=True):
            object.__setattr__(self, slot, _real(value, slot[1]))

    @classmethod
    def _of_finite(cls, w: float, x: float, y: float, z: float) -> Quaternion:
        """A quaternion of Python floats the caller has checked finite (in bulk, with numpy):
        the per-component checks of ``__init__`` are what a scene's poses spend most on."""
        q = object.__new__(cls)
        setter = object.__setattr__
        setter(q, "_w", w)
        setter(q, "_x", x)
        setter(q, "_y", y)
        setter(q, "_z", z)
        return q

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"Quaternion is immutable: cannot set {name!r}")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"Quaternion is immutable: cannot delete {name!r}")

    def __reduce__(self) -> tuple[type[Quaternion], tuple[float, float, float, float]]:
        return (Quaternion, (self._w, self._x, self._y, self._z))

    # -- construction -------------------------------------------------------------------------

    @classmethod
    def identity(cls) -> Quaternion:
        """The identity rotation (1, 0, 0, 0)."""
        return cls(1.0, 0.0, 0.0, 0.0)

    @classmethod
    def from_array(cls, array: ArrayLike) -> Quaternion:
        """A quaternion from an array-like (w, x, y, z) of shape (4,)."""
        a = np.asarray(array, dtype=np.float64)
        if a.shape != (4,):
            raise ValueError(f"array: expected shape (4,) (w, x, y, z), got {a.shape}")
        return cls(*a.tolist())

    @classmethod
    def from_axis_angle(cls, axis: ArrayLike, angle: float) -> Quaternion:
        """The unit q whose ``rotate`` turns vectors by +angle (radians), right-handed, about axis.

        That is (cos(angle/2), −sin(angle/2)·axis/|axis|); a zero axis raises.
        """
        a = np.asarray(axis, dtype=np.float64)
        if a.shape != (3,) or not np.all(np.isfinite(a)):
            raise ValueError(f"axis: expected 3 finite numbers, got {np.asarray(axis).tolist()}")
        length = math.hypot(*a.tolist())
        if length == 0.0:
            raise ValueError("axis: the zero vector has no direction")
        half = 0.5 * _real(angle, "angle")
        s = -math.sin(half) / length
        return cls(math.cos(half), s * a[0], s * a[1], s * a[2])

    @classmethod
    def from_active(cls, w: float, x: float, y: float, z: float) -> Quaternion:
        """Convert a quaternion of the active convention (scipy, glTF: v' = p v p⁻¹) to ours.

        It is the conjugate; scipy gives (x, y, z, w) unless ``as_quat(scalar_first=True)``.
        """
        return cls(w, -_real(x, "x"), -_real(y, "y"), -_real(z, "z"))

    @classmethod
    def from_matrix(cls, matrix: ArrayLike) -> Quaternion:
        """The unit q (w ≥ 0) with ``q.to_matrix() == matrix``, by Shepperd's method.

        Raises ValueError unless matrix is a 3×3 rotation (orthonormal to MATRIX_TOLERANCE, det +1).
        """
        m = np.asarray(matrix, dtype=np.float64)
        if m.shape != (3, 3):
            raise ValueError(f"matrix: expected shape (3, 3), got {m.shape}")
        if not np.all(np.isfinite(m)):
            raise ValueError("matrix: expected finite numbers")
        error = float(np.max(np.abs(m.T @ m - np.eye(3))))
        if error > MATRIX_TOLERANCE:
            raise ValueError(f"matrix: not orthonormal (|MᵀM − I| = {error:.3g})")
        det = float(np.linalg.det(m))
        if abs(det - 1.0) > MATRIX_TOLERANCE:
            raise ValueError(f"matrix: not a rotation (determinant {det:.6g}, expected +1)")
        (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = m.tolist()
        trace = m00 + m11 + m22
        # Branch on the largest of 4w², 4x², 4y², 4z² (less 1) so the divisor is ≥ 1/2.
        branch = int(np.argmax([trace, m00, m11, m22]))
        if branch == 0:
            r = math.sqrt(1.0 + trace)
            f = 0.5 / r
            w, x, y, z = 0.5 * r, (m12 - m21) * f, (m20 - m02) * f, (m01 - m10) * f
        elif branch == 1:
            r = math.sqrt(1.0 + m00 - m11 - m22)
            f = 0.5 / r
            w, x, y, z = (m12 - m21) * f, 0.5 * r, (m01 + m10) * f, (m02 + m20) * f
        elif branch == 2:
            r = math.sqrt(1.0 - m00 + m11 - m22)
            f = 0.5 / r
            w, x, y, z = (m20 - m02) * f, (m01 + m10) * f, 0.5 * r, (m12 + m21) * f
        else:
            r = math.sqrt(1.0 - m00 - m11 + m22)
            f = 0.5 / r
            w, x, y, z = (m01 - m10) * f, (m02 + m20) * f, (m12 + m21) * f, 0.5 * r
        if w < 0.0:
            w, x, y, z = -w, -x, -y, -z
        n = math.hypot(w, x, y, z)
        return cls(w / n, x / n, y / n, z / n)

    # -- components ---------------------------------------------------------------------------

    @property
    def w(self) -> float:
        """The scalar part."""
        return self._w

    @property
    def x(self) -> float:
        """The i component."""
        return self._x

    @property
    def y(self) -> float:
        """The j component."""
        return self._y

    @property
    def z(self) -> float:
        """The k component."""
        return self._z

    def as_array(self) -> FloatArray:
        """The components as a new float64 array [w, x, y, z]."""
        return np.array([self._w, self._x, self._y, self._z])

    def to_active(self) -> FloatArray:
        """The same rotation in the active convention (scipy, glTF), as an array [w, x, y, z]."""
        return np.array([self._w, -self._x, -self._y, -self._z])

    def __iter__(self) -> Iterator[float]:
        return iter((self._w, self._x, self._y, self._z))

    # -- algebra ------------------------------------------------------------------------------

    def __mul__(self, other: object) -> Quaternion:
        if isinstance(other, Quaternion):
            a1, b1, c1, d1 = self._w, self._x, self._y, self._z
            a2, b2, c2, d2 = other._w, other._x, other._y, other._z
            return Quaternion(
                a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2,
                a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2,
                a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2,
                a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2,
            )
        if isinstance(other, numbers.Real) and not isinstance(other, bool):
            s = float(other)
            return Quaternion(s * self._w, s * self._x, s * self._y, s * self._z)
        return NotImplemented

    def __rmul__(self, other: object) -> Quaternion:
        if isinstance(other, numbers.Real) and not isinstance(other, bool):
            return self * other
        return NotImplemented

    def __neg__(self) -> Quaternion:
        return Quaternion(-self._w, -self._x, -self._y, -self._z)

    def conjugate(self) -> Quaternion:
        """(w, −x, −y, −z): the inverse rotation, and the inverse itself for unit quaternions."""
        return Quaternion(self._w, -self._x, -self._y, -self._z)

    def norm(self) -> float:
        """The Euclidean length of (w, x, y, z)."""
        return math.hypot(self._w, self._x, self._y, self._z)

    def normalized(self) -> Quaternion:
        """This quaternion scaled to unit norm (same rotation); the zero quaternion raises."""
        n = self.norm()
        if n == 0.0:
            raise ValueError("quaternion: the zero quaternion cannot be normalised")
        return Quaternion(self._w / n, self._x / n, self._y / n, self._z / n)

    def inverse(self) -> Quaternion:
        """The multiplicative inverse conj(q)/|q|²; the zero quaternion raises."""
        n2 = self._w**2 + self._x**2 + self._y**2 + self._z**2
        if n2 == 0.0:
            raise ValueError("quaternion: the zero quaternion has no inverse")
        return Quaternion(self._w / n2, -self._x / n2, -self._y / n2, -self._z / n2)

    def dot(self, other: Quaternion) -> float:
        """The 4-D dot product; for unit quaternions, the cosine of half the angle between them."""
        if not isinstance(other, Quaternion):
            raise ValueError(f"other: expected a Quaternion, got {type(other).__name__}")
        return self._w * other._w + self._x * other._x + self._y * other._y + self._z * other._z

    # -- as a rotation ------------------------------------------------------------------------

    def rotate(self, v: ArrayLike) -> FloatArray:
        """q⁻¹ · v · q for v of shape (3,) or (N, 3); a non-zero non-unit q is the same rotation."""
        return rotate_vectors(self.as_array(), v)

    def to_matrix(self) -> FloatArray:
        """The 3×3 matrix M with ``M @ v == q.rotate(v)``."""
        w, x, y, z = normalized_rows(self.as_array(), "quaternion").tolist()
        return np.array(
            [
                [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)],
                [2.0 * (x * y - w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + w * x)],
                [2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)],
            ]
        )

    @property
    def angle(self) -> float:
        """The rotation angle in [0, π] (radians), about ``axis``."""
        w, x, y, z = self.normalized()
        return 2.0 * math.atan2(math.hypot(x, y, z), abs(w))

    @property
    def axis(self) -> FloatArray:
        """The unit axis that ``angle`` turns about, right-handed; (1, 0, 0) for the identity."""
        w, x, y, z = self.normalized()
        length = math.hypot(x, y, z)
        if length == 0.0:
            return np.array([1.0, 0.0, 0.0])
        s = -math.copysign(1.0, w)  # the seed convention carries −sin(θ/2)·axis
        # Divide (not multiply by 1/length): 1/length overflows for subnormal lengths.
        return np.array([s * x / length, s * y / length, s * z / length])

    # -- value semantics ----------------------------------------------------------------------

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return (self._w, self._x, self._y, self._z) == (other._w, other._x, other._y, other._z)

    def __hash__(self) -> int:
        return hash((Quaternion, self._w, self._x, self._y, self._z))

    def __repr__(self) -> str:
        return f"Quaternion({self._w!r}, {self._x!r}, {self._y!r}, {self._z!r})"


# -- array level --------------------------------------------------------------------------------


def as_quaternion_array(q: Quaternion | ArrayLike, name: str) -> FloatArray:
    """q (a Quaternion or an array-like) as a finite float64 array (4,) or (N, 4), or a
    ValueError naming ``name``."""
    a = q.as_array() if isinstance(q, Quaternion) else np.asarray(q, dtype=np.float64)
    if a.ndim not in (1, 2) or a.shape[-1] != 4:
        raise ValueError(f"{name}: expected shape (4,) or (N, 4) (w, x, y, z), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: expected finite numbers")
    return a


def normalized_rows(a: FloatArray, name: str) -> FloatArray:
    """Quaternion rows (..., 4) scaled to unit norm (already-unit rows unchanged); zero rows raise
    a ValueError naming ``name``.

    A row whose squared norm overflows or underflows (a component beyond ~1e154 or all below
    ~1e-154) is first divided by its largest component, so it keeps its direction instead of
    becoming zero or NaN."""
    n2 = np.einsum("...i,...i->...", a, a)
    if not (n2.ndim == 0 and _TINY <= float(n2) <= _HUGE):  # (one ordinary row: done, fast)
        extreme = ~((n2 >= _TINY) & (n2 <= _HUGE))
        if np.any(extreme):
            largest = np.where(extreme, np.max(np.abs(a), axis=-1), 1.0)
            if np.any(largest == 0.0):
                raise ValueError(f"{name}: the zero quaternion is not a rotation")
            a = a / largest[..., None]
            n2 = np.einsum("...i,...i->...", a, a)
    scale = np.where(np.abs(n2 - 1.0) <= _UNIT_SLACK, 1.0, 1.0 / np.sqrt(n2))
    return a * scale[..., None]


def multiply_rows(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise Hamilton product a·b of quaternion arrays (..., 4): rotate by a first, then b."""
    a1, b1, c1, d1 = np.moveaxis(a, -1, 0)
    a2, b2, c2, d2 = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2,
            a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2,
            a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2,
            a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2,
        ],
        axis=-1,
    )


def _conjugate(a: FloatArray) -> FloatArray:
    return a * np.array([1.0, -1.0, -1.0, -1.0])


def rotate_vectors(q: Quaternion | ArrayLike, v: ArrayLike) -> FloatArray:
    """Row-wise q⁻¹ · v · q: q (4,) or (N, 4), v (3,) or (N, 3), broadcast; → (3,) or (N, 3).

    The quaternions need not be unit (they are normalised; zero raises).
    """
    qa = as_quaternion_array(q, "q")
    va = np.asarray(v, dtype=np.float64)
    if va.ndim not in (1, 2) or va.shape[-1] != 3:
        raise ValueError(f"v: expected shape (3,) or (N, 3), got {va.shape}")
    if not np.all(np.isfinite(va)):
        raise ValueError("v: expected finite numbers")
    if qa.ndim == 2 and va.ndim == 2 and qa.shape[0] != va.shape[0]:
        raise ValueError(f"q, v: {qa.shape[0]} quaternions for {va.shape[0]} vectors")
    n = np.sqrt(np.einsum("...i,...i->...", qa, qa))
    if np.any(n == 0.0):
        raise ValueError("q: the zero quaternion is not a rotation")
    w, ux, uy, uz = np.moveaxis(qa, -1, 0) / n
    vx, vy, vz = np.moveaxis(va, -1, 0)
    # With p = conj(q) = (w, −u) this is p v p⁻¹ = v + w·t + t × u, t = 2 v × u.
    tx = 2.0 * (vy * uz - vz * uy)
    ty = 2.0 * (vz * ux - vx * uz)
    tz = 2.0 * (vx * uy - vy * ux)
    return np.stack(
        [
            vx + w * tx + (ty * uz - tz * uy),
            vy + w * ty + (tz * ux - tx * uz),
            vz + w * tz + (tx * uy - ty * ux),
        ],
        axis=-1,
    )


def quaternion_log(q: Quaternion | ArrayLike) -> Any:
    """The quaternion logarithm (ln|q|, θ·n) of q = |q|(cos θ, sin θ·n), θ ∈ [0, π].

    Rows of an (N, 4) array are done at once; a Quaternion gives a Quaternion. For a unit q the
    result is the pure quaternion (0, θ·n) (θ is half the rotation angle). log(−1) is taken about x.
    """
    a = as_quaternion_array(q, "q")
    w = a[..., 0]
    v = a[..., 1:]
    r = np.sqrt(np.einsum("...i,...i->...", v, v))
    n = np.sqrt(w * w + r * r)
    if np.any(n == 0.0):
        raise ValueError("q: the zero quaternion has no logarithm")
    theta = np.arctan2(r, w)
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = np.where(r > 0.0, theta / r, 1.0 / np.abs(w))
    out = np.empty_like(a)
    out[..., 0] = np.log(n)
    out[..., 1:] = v * factor[..., None]
    out[..., 1] = np.where((r == 0.0) & (w < 0.0), np.pi, out[..., 1])
    return Quaternion.from_array(out) if isinstance(q, Quaternion) else out


def quaternion_exp(q: Quaternion | ArrayLike) -> Any:
    """The quaternion exponential e^w (cos|v|, sin|v|·v/|v|); a pure q gives a unit quaternion.

    Rows of an (N, 4) array are done at once; a Quaternion gives a Quaternion.
    """
    a = as_quaternion_array(q, "q")
    v = a[..., 1:]
    r = np.sqrt(np.einsum("...i,...i->...", v, v))
    scale = np.exp(a[..., 0])
    out = np.empty_like(a)
    out[..., 0] = scale * np.cos(r)
    out[..., 1:] = v * (scale * np.sinc(r / np.pi))[..., None]
    return Quaternion.from_array(out) if isinstance(q, Quaternion) else out


def angular_distance(q1: Quaternion | ArrayLike, q2: Quaternion | ArrayLike) -> Any:
    """The angle in [0, π] of the rotation taking q1 to q2 (sign-blind), row-wise for (N, 4).

    A float for two single quaternions, else an (N,) array. Stable for tiny angles.
    """
    a = normalized_rows(as_quaternion_array(q1, "q1"), "q1")
    b = normalized_rows(as_quaternion_array(q2, "q2"), "q2")
    b = b * np.where(np.einsum("...i,...i->...", a, b) < 0.0, -1.0, 1.0)[..., None]
    result = 4.0 * np.arctan2(np.linalg.norm(b - a, axis=-1), np.linalg.norm(b + a, axis=-1))
    return float(result) if result.ndim == 0 else result


# -- interpolation ------------------------------------------------------------------------------


def _arc(a: FloatArray, b: FloatArray) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """For unit rows a, b (M, 4): the angle θ between them, the unit B ⊥ a in their plane, and
    the rows where θ < SLERP_LERP_BELOW (B is then arbitrary). b = −a gets some B ⊥ a."""
    d = b - a
    theta = 2.0 * np.arctan2(np.linalg.norm(d, axis=1), np.linalg.norm(b + a, axis=1))
    perp = d - np.einsum("ij,ij->i", d, a)[:, None] * a
    perp -= np.einsum("ij,ij->i", perp, a)[:, None] * a  # twice, so B ⊥ a to rounding
    length = np.linalg.norm(perp, axis=1)
    tiny = theta < SLERP_LERP_BELOW
    degenerate = length < 1e-9
    if np.any(degenerate):
        w, x, y, z = a[degenerate].T
        perp[degenerate] = np.stack([-x, w, -z, y], axis=1)
        length[degenerate] = 1.0
    return theta, perp / length[:, None], tiny


def slerp_rows(a: FloatArray, b: FloatArray, u: FloatArray) -> FloatArray:
    """Row-wise slerp of unit rows a, b (N, 4) at u (N,), along the arc as given (no flip)."""
    theta, big_b, tiny = _arc(a, b)
    angle = u * theta
    out = np.cos(angle)[:, None] * a + np.sin(angle)[:, None] * big_b
    if np.any(tiny):
        t = u[tiny, None]
        lerp = (1.0 - t) * a[tiny] + t * b[tiny]
        out[tiny] = lerp / np.linalg.norm(lerp, axis=1)[:, None]
    end = u == 1.0
    out[end] = b[end]
    out[u == 0.0] = a[u == 0.0]
    return out


def slerp(q1: Quaternion | ArrayLike, q2: Quaternion | ArrayLike, u: ArrayLike) -> Any:
    """Spherical linear interpolation from q1 (u = 0) to q2 (u = 1), the short way, constant speed.

    q1, q2: Quaternions or arrays (4,), normalised. When q1·q2 < 0, −q2 is used, so u = 1 gives
    exactly −q2 (the same rotation). u = 0 gives exactly q1. u outside [0, 1] extrapolates.
    A float u gives a Quaternion; an (N,) array gives an (N, 4) array.
    """
    a = normalized_rows(as_quaternion_array(q1, "q1"), "q1")
    b = normalized_rows(as_quaternion_array(q2, "q2"), "q2")
    if a.ndim != 1 or b.ndim != 1:
        raise ValueError("q1, q2: expected single quaternions of shape (4,)")
    uu, scalar = as_parameter(u)
    if float(a @ b) < 0.0:
        b = -b
    theta, big_b, tiny = _arc(a[None, :], b[None, :])
    lerp = bool(tiny[0])
    basis = np.stack([a, b if lerp else big_b[0]])
    out = np.empty((len(uu), 4))
    weights = np.empty((min(len(uu), _BLOCK), 2))
    # Blocks that stay in cache, and a (m, 2) @ (2, 4) product, run ~3× faster than whole-array
    # broadcasting (measured, see tests/benchmarks/slerp.py).
    for start in range(0, len(uu), _BLOCK):
        block = uu[start : start + _BLOCK]
        w = weights[: len(block)]
        o = out[start : start + _BLOCK]
        if lerp:
            np.subtract(1.0, block, out=w[:, 0])
            w[:, 1] = block
            np.matmul(w, basis, out=o)
            o /= np.linalg.norm(o, axis=1)[:, None]
        else:
            angle = block * theta[0]
            np.cos(angle, out=w[:, 0])
            np.sin(angle, out=w[:, 1])
            np.matmul(w, basis, out=o)
        o[block == 1.0] = b
        o[block == 0.0] = a
    return Quaternion(*out[0].tolist()) if scalar else out


def _squad_controls(keys: FloatArray) -> FloatArray:
    """Shoemake's inner control quaternions s_i for hemisphere-consistent unit keys (k, 4).

    s_i = q_i · exp(−(log(q_i⁻¹ q_{i+1}) + log(q_i⁻¹ q_{i−1})) / 4), which equals
    exp(−(log(q_{i+1} q_i⁻¹) + log(q_{i−1} q_i⁻¹)) / 4) · q_i: the construction is an identity of
    quaternion algebra, the same in either rotation convention. End keys get s = q.
    """
    controls = keys.copy()
    if len(keys) > 2:
        q = keys[1:-1]
        inverse = _conjugate(q)
        log_next = quaternion_log(multiply_rows(inverse, keys[2:]))
        log_prev = quaternion_log(multiply_rows(inverse, keys[:-2]))
        tangent = -0.25 * (log_next + log_prev)
        tangent[:, 0] = 0.0  # logs of unit quaternions are pure
        controls[1:-1] = multiply_rows(q, quaternion_exp(tangent))
    return controls


def squad(keys: Sequence[Quaternion | ArrayLike] | FloatArray, u: ArrayLike) -> Any:
    """Shoemake's squad through keys (k ≥ 2) at u ∈ [0, k − 1], key i at u = i; C1 in rotation.

    Keys are normalised and made hemisphere-consistent (each negated if its dot with the previous
    one is negative), and squad passes exactly through those (so through ±keys[i]). The end keys
    use s = q (segments next to the ends start and stop like slerp's tangent); two keys give slerp.
    A float u gives a Quaternion; an (N,) array gives an (N, 4) array.
    """
    if isinstance(keys, Quaternion):
        raise ValueError("keys: expected a sequence of at least 2 quaternions, got one")
    rows = [as_quaternion_array(k, f"keys[{i}]") for i, k in enumerate(keys)]
    if len(rows) < 2 or any(r.shape != (4,) for r in rows):
        raise ValueError("keys: expected a sequence of at least 2 quaternions (w, x, y, z)")
    q = np.array([normalized_rows(r, f"keys[{i}]") for i, r in enumerate(rows)])
    for k in range(1, len(q)):
        if q[k] @ q[k - 1] < 0.0:
            q[k] = -q[k]
    s = _squad_controls(q)
    uu, scalar = as_parameter(u)
    last = len(q) - 1
    if np.any((uu < 0.0) | (uu > last)):
        raise ValueError(f"u: expected values in [0, {last}], got {uu[(uu < 0) | (uu > last)][:3]}")
    seg = np.minimum(np.floor(uu).astype(np.intp), last - 1)
    t = uu - seg
    outer = slerp_rows(q[seg], q[seg + 1], t)
    inner = slerp_rows(s[seg], s[seg + 1], t)
    out = slerp_rows(outer, inner, 2.0 * t * (1.0 - t))
    return Quaternion(*out[0].tolist()) if scalar else out
