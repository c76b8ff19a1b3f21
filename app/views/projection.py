"""The viewport's camera math, pure numpy: a perspective ``View`` and an ``OrbitCamera``.

A ``View`` is an eye with orthonormal world axes (right, up, forward) and a vertical field of view;
it maps world points to pixels (x right, y down, origin top-left) of a width × height image::

    camera = ((p − eye)·right, (p − eye)·up, (p − eye)·forward)       depth = camera z
    pixel  = (w/2 + f·cx/cz, h/2 − f·cy/cz),   f = (h/2) / tan(fov/2)

Lines are clipped in camera space against the near plane and four side planes a little outside
the image (a guard band), so every pixel coordinate handed to QPainter stays bounded. The axes
follow ``core.orientation``: forward is where the camera looks (its local −z), up is +y.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.curve import FloatArray

__all__ = ["NEAR", "OrbitCamera", "View", "nice_step"]

NEAR = 0.05
"""Distance of the near clipping plane in front of the eye, in scene units."""
GUARD = 0.25
"""Side clipping planes sit this fraction of the image size outside the image."""
WORLD_UP = np.array([0.0, 1.0, 0.0])
MAX_PITCH = math.radians(89.0)


def _unit(v: ArrayLike, name: str) -> FloatArray:
    a = np.asarray(v, dtype=np.float64).reshape(3)
    n = float(np.linalg.norm(a))
    if not (math.isfinite(n) and n > 0.0):
        raise ValueError(f"{name}: expected a finite non-zero 3-vector, got {a.tolist()}")
    return a / n


def nice_step(span: float, count: float) -> float:
    """A step of 1, 2 or 5 × 10^k close to span / count (grid and ruler spacing)."""
    if not (span > 0.0 and count > 0.0 and math.isfinite(span)):
        return 1.0
    raw = span / count
    base = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 5.0, 10.0):
        if raw <= m * base * 1.0000001:
            return m * base
    return 10.0 * base


@dataclass(frozen=True)
class View:
    """A perspective projection: eye, unit axes (right, up, forward), vertical fov in degrees,
    the image size in pixels and the near and far clipping distances (far: none by default)."""

    eye: FloatArray
    right: FloatArray
    up: FloatArray
    forward: FloatArray
    fov: float
    width: float
    height: float
    near: float = NEAR
    far: float = math.inf
    _rotation: FloatArray = field(init=False, repr=False, compare=False)
    _focal: float = field(init=False, repr=False, compare=False)
    _clip: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not (0.0 < self.fov < 180.0):
            raise ValueError(f"fov: expected degrees in (0, 180), got {self.fov!r}")
        if not (0.0 < self.near < self.far):
            raise ValueError(
                f"near, far: expected 0 < near < far, got {self.near!r} and {self.far!r}"
            )
        if not (self.width > 0 and self.height > 0):
            raise ValueError(
                f"width, height: expected positive sizes, got {self.width}×{self.height}"
            )
        object.__setattr__(self, "eye", np.asarray(self.eye, dtype=np.float64).reshape(3))
        object.__setattr__(self, "right", _unit(self.right, "right"))
        object.__setattr__(self, "up", _unit(self.up, "up"))
        object.__setattr__(self, "forward", _unit(self.forward, "forward"))
        object.__setattr__(self, "_rotation", np.stack([self.right, self.up, self.forward]))
        focal = 0.5 * self.height / math.tan(math.radians(self.fov) / 2.0)
        object.__setattr__(self, "_focal", focal)
        object.__setattr__(self, "_clip", self._planes())

    @property
    def focal(self) -> float:
        """Pixels per unit of camera x/z (and y/z) at the image centre."""
        return self._focal

    def to_camera(self, points: ArrayLike) -> FloatArray:
        """Camera coordinates (N, 3) (right, up, depth) of world points (N, 3) or (3,)."""
        p = np.asarray(points, dtype=np.float64)
        return (p - self.eye) @ self._rotation.T

    def _pixels(self, cam: FloatArray) -> FloatArray:
        """Pixels (…, 2) of camera points (…, 3): x = w/2 + f·cx/cz, y = h/2 − f·cy/cz, each
        written in place into the result in that order of operations."""
        f = self._focal
        out = np.empty((*cam.shape[:-1], 2))
        x, y, depth = out[..., 0], out[..., 1], cam[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            np.multiply(f, cam[..., 0], out=x)
            np.divide(x, depth, out=x)
            np.add(0.5 * self.width, x, out=x)
            np.multiply(f, cam[..., 1], out=y)
            np.divide(y, depth, out=y)
            np.subtract(0.5 * self.height, y, out=y)
        return out

    def project(self, points: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(pixels (N, 2), depths (N,)) of world points; pixels are NaN before the near plane or
        beyond the far one."""
        cam = self.to_camera(points)
        xy = self._pixels(cam)
        depth = cam[..., 2]
        outside = depth < self.near
        if self.far < math.inf:
            outside |= depth > self.far
        if outside.any():
            xy[outside] = np.nan
        return xy, depth

    def _planes(self) -> FloatArray:
        """Clip planes (5, 4), or (6, 4) with a far plane, in camera space: (a, b, c, d), inside
        where a·x + b·y + c·z + d ≥ 0."""
        f = self._focal
        hw = 0.5 * self.width * (1.0 + 2.0 * GUARD)
        hh = 0.5 * self.height * (1.0 + 2.0 * GUARD)
        planes = [
            [0.0, 0.0, 1.0, -self.near],
            [-f, 0.0, hw, 0.0],  # f·x ≤ hw·z
            [f, 0.0, hw, 0.0],
            [0.0, -f, hh, 0.0],
            [0.0, f, hh, 0.0],
        ]
        if self.far < math.inf:
            planes.append([0.0, 0.0, -1.0, self.far])
        return np.array(planes)

    def clip_segments(self, a: ArrayLike, b: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Pixel end points (M, 2), (M, 2) of the visible parts of world segments a[i]–b[i] (N, 3);
        segments wholly outside the view are dropped (M ≤ N)."""
        pa, pb, _ = self.clip_segments_kept(a, b)
        return pa, pb

    def clip_segments_kept(
        self, a: ArrayLike, b: ArrayLike
    ) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
        """``clip_segments`` plus the boolean mask (N,) of the segments that were kept."""
        ca = self.to_camera(np.asarray(a, dtype=np.float64).reshape(-1, 3))
        cb = self.to_camera(np.asarray(b, dtype=np.float64).reshape(-1, 3))
        # Liang-Barsky against every plane at once: (5, N) signed distances of both ends.
        planes = self._clip
        da = planes[:, :3] @ ca.T + planes[:, 3:]
        db = planes[:, :3] @ cb.T + planes[:, 3:]
        inside_a, inside_b = da >= 0.0, db >= 0.0
        if inside_a.all() and inside_b.all():  # nothing to cut: t0 = 0 and t1 = 1 everywhere
            d = cb - ca
            return self._pixels(ca + 0.0 * d), self._pixels(ca + d), np.ones(ca.shape[0], bool)
        keep = np.all(inside_a | inside_b, axis=0)
        denom = da - db
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(denom != 0.0, da / denom, 0.0)
        t0 = np.where(~inside_a & inside_b, t, 0.0).max(axis=0, initial=0.0)
        t1 = np.where(inside_a & ~inside_b, t, 1.0).min(axis=0, initial=1.0)
        keep &= t0 <= t1
        c0, d = ca[keep], cb[keep] - ca[keep]
        pa = c0 + t0[keep, None] * d
        pb = c0 + t1[keep, None] * d
        return self._pixels(pa), self._pixels(pb), keep

    def clip_polyline(self, points: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``clip_segments`` of consecutive points (N, 3): the visible parts of a polyline."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if p.shape[0] < 2:
            empty = np.empty((0, 2))
            return empty, empty
        return self.clip_segments(p[:-1], p[1:])

    def units_per_pixel(self, depth: float) -> float:
        """Scene units one pixel spans at the given depth (for pan and for screen-sized marks)."""
        return float(depth) / self.focal


@dataclass
class OrbitCamera:
    """A turntable camera around ``target``: yaw about +y, pitch (positive looks down), distance.

    Only view state: orbiting, panning and zooming never touch the scene.
    """

    target: FloatArray = field(default_factory=lambda: np.zeros(3))
    yaw: float = math.radians(35.0)
    pitch: float = math.radians(25.0)
    distance: float = 60.0
    fov: float = 40.0

    def __post_init__(self) -> None:
        self.target = np.asarray(self.target, dtype=np.float64).reshape(3).copy()

    def _back(self) -> FloatArray:
        """Unit vector from the target to the eye."""
        cp = math.cos(self.pitch)
        return np.array([cp * math.sin(self.yaw), math.sin(self.pitch), cp * math.cos(self.yaw)])

    @property
    def eye(self) -> FloatArray:
        """The eye position in world space."""
        return self.target + self.distance * self._back()

    def axes(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """World (right, up, forward) of the camera; right is always horizontal (no roll)."""
        forward = -self._back()
        right = np.cross(forward, WORLD_UP)
        right /= np.linalg.norm(right)  # |pitch| < 90°: never parallel
        return right, np.cross(right, forward), forward

    def view(self, width: float, height: float) -> View:
        """The projection of this camera into a width × height image."""
        right, up, forward = self.axes()
        return View(self.eye, right, up, forward, self.fov, width, height)

    def orbit(self, dx: float, dy: float) -> None:
        """Turn around the target by a drag of (dx, dy) pixels: the scene follows the mouse."""
        self.yaw = math.remainder(self.yaw - 0.008 * dx, 2.0 * math.pi)
        self.pitch = min(MAX_PITCH, max(-MAX_PITCH, self.pitch + 0.008 * dy))

    def pan(self, dx: float, dy: float, height: float) -> None:
        """Slide the target so the point under the mouse at the target's depth follows the mouse."""
        right, up, _ = self.axes()
        per_pixel = 2.0 * self.distance * math.tan(math.radians(self.fov) / 2.0) / height
        self.target = self.target + per_pixel * (-dx * right + dy * up)

    def zoom(self, steps: float) -> None:
        """Move towards the target by wheel steps (positive: closer), keeping a sane distance."""
        self.distance = min(1e6, max(1e-3, self.distance * 0.85**steps))

    def frame(self, points: ArrayLike, aspect: float = 1.0) -> None:
        """Aim at the centre of the points' bounding box and back off until every point fits the
        view (width / height = aspect) with a small margin; yaw and pitch are kept."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if p.shape[0] == 0:
            p = np.zeros((1, 3))
        self.target = 0.5 * (p.min(axis=0) + p.max(axis=0))
        right, up, forward = self.axes()
        rel = p - self.target
        tan_v = 0.9 * math.tan(math.radians(self.fov) / 2.0)
        tan_h = tan_v * max(aspect, 1e-3)
        depth = rel @ forward
        need = np.maximum(np.abs(rel @ right) / tan_h, np.abs(rel @ up) / tan_v) - depth
        self.distance = float(max(need.max(), (-depth).max() + 10.0 * NEAR, 1.0))

    def look_from(self, eye: ArrayLike, forward: ArrayLike) -> None:
        """Put the eye at ``eye`` looking along ``forward`` (roll dropped), keeping the distance."""
        f = _unit(forward, "forward")
        pitch = math.asin(max(-1.0, min(1.0, -float(f[1]))))
        self.pitch = min(MAX_PITCH, max(-MAX_PITCH, pitch))
        self.yaw = math.atan2(-float(f[0]), -float(f[2]))
        self.target = np.asarray(eye, dtype=np.float64).reshape(3) - self.distance * self._back()
