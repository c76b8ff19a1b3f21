"""Static similarity transforms (translation, rotation, uniform scale): an object's parent offset.

``Transform(position, orientation, scale)`` maps a point x to ``position + orientation.rotate(
scale · x)`` (the seed's q⁻¹·v·q rotation). Uniform scale commutes with rotation, so transforms
compose and invert exactly into transforms again: what re-parenting with "keep transform" needs
(``core.organise``). ``a.then(b)`` is a first, then b, the order the scene's hierarchy reads in.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from core import validate
from core.curve import FloatArray
from core.quaternion import Quaternion, as_quaternion_array, normalized_rows, rotate_vectors

__all__ = ["Transform"]


class Transform:
    """An immutable translation + rotation + uniform scale (module doc); identity by default."""

    __slots__ = ("_orientation", "_position", "_scale")
    _orientation: FloatArray
    _position: FloatArray
    _scale: float

    def __init__(
        self,
        position: ArrayLike = (0.0, 0.0, 0.0),
        orientation: Quaternion | ArrayLike | None = None,
        scale: float = 1.0,
    ) -> None:
        """position: 3 finite numbers; orientation: a Quaternion or (w, x, y, z), normalised here
        (None: identity); scale: a finite number > 0."""
        p = np.array(validate.vector(position, 3, "position"), dtype=np.float64)
        p.flags.writeable = False
        q = np.array([1.0, 0.0, 0.0, 0.0])
        if orientation is not None:
            q = as_quaternion_array(orientation, "orientation")
            if q.shape != (4,):
                raise ValueError(f"orientation: expected one quaternion, got shape {q.shape}")
            q = normalized_rows(q, "orientation")
            if q[0] < 0.0:
                q = -q  # one sign per rotation: equal transforms compare equal
        q.flags.writeable = False
        object.__setattr__(self, "_position", p)
        object.__setattr__(self, "_orientation", q)
        object.__setattr__(self, "_scale", validate.positive(scale, "scale"))

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError("Transform is immutable")

    def __reduce__(self) -> tuple[type[Transform], tuple[Any, ...]]:
        return (Transform, (self._position.tolist(), self._orientation.tolist(), self._scale))

    def __copy__(self) -> Transform:
        return self

    def __deepcopy__(self, memo: dict[int, Any]) -> Transform:
        return self  # immutable: a snapshot may share it

    @classmethod
    def identity(cls) -> Transform:
        """The transform that changes nothing."""
        return cls()

    @property
    def position(self) -> FloatArray:
        """The translation (3,), read-only."""
        return self._position

    @property
    def orientation(self) -> Quaternion:
        """The rotation, a unit quaternion with w ≥ 0."""
        return Quaternion(*self._orientation.tolist())

    @property
    def quaternion(self) -> FloatArray:
        """The rotation as a read-only (w, x, y, z) array."""
        return self._orientation

    @property
    def scale(self) -> float:
        """The uniform scale (> 0)."""
        return self._scale

    @property
    def is_identity(self) -> bool:
        """Whether it changes nothing (exactly)."""
        # Python floats: the scene asks this of every object at every evaluation.
        return (
            self._scale == 1.0
            and self._position.tolist() == [0.0, 0.0, 0.0]
            and self._orientation.tolist() == [1.0, 0.0, 0.0, 0.0]
        )

    def apply(self, points: ArrayLike) -> FloatArray:
        """The points (3,) or (N, 3) mapped by the transform."""
        v = np.asarray(points, dtype=np.float64)
        return self._position + rotate_vectors(self._orientation, self._scale * v)

    def apply_vectors(self, vectors: ArrayLike) -> FloatArray:
        """Directions or velocities (3,) or (N, 3) mapped (rotated and scaled, not moved)."""
        v = np.asarray(vectors, dtype=np.float64)
        return rotate_vectors(self._orientation, self._scale * v)

    def then(self, later: Transform) -> Transform:
        """This transform followed by ``later``, as one."""
        position = later.apply(self._position)
        q = Quaternion(*self._orientation.tolist()) * later.orientation
        return Transform(position, q, self._scale * later._scale)

    def inverse(self) -> Transform:
        """The transform that undoes this one."""
        q = Quaternion(*self._orientation.tolist()).conjugate()
        position = -rotate_vectors(q.as_array(), self._position) / self._scale
        return Transform(position, q, 1.0 / self._scale)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Transform):
            return NotImplemented
        return (
            self._scale == other._scale
            and bool(np.array_equal(self._position, other._position))
            and bool(np.array_equal(self._orientation, other._orientation))
        )

    def __hash__(self) -> int:
        return hash((self._scale, *self._position.tolist(), *self._orientation.tolist()))

    def __repr__(self) -> str:
        p = ", ".join(f"{v:g}" for v in self._position)
        q = ", ".join(f"{v:g}" for v in self._orientation)
        return f"Transform(position=({p}), orientation=({q}), scale={self._scale:g})"
