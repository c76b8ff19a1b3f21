"""Fitting glTF samplers to a channel sampled densely, within a tolerance that is measured.

A channel is its source values at the check frames (every frame of the range and 8 sub-frames
between frames, plus the keys): translation (N, 3), rotation (N, 4, our w, x, y, z) or scale
(N, 1). Keys are chosen among the check frames and written as float32 (times in seconds); every
decision here measures the float32 sampler, reconstructed as ``core.gltf.interpolate`` (the spec)
does, at every check frame between the keys.

- ``exact_cubic``: Hermite keys at given knots whose segments are the cubic polynomials the
  source follows there (each found from four evaluations inside the segment); accepted only when
  the float64 reconstruction matches the source at every check frame to rounding (``EXACT``).
- ``decimate``: keys first at the whole frames and the source's own keys; a segment that misses
  the tolerance at a check frame is split at a check frame in its middle until it holds; then
  keys are removed, every other one at a time, while the merged segment stays within tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from core.curve import FloatArray
from core.gltf.interpolate import angle_degrees

__all__ = ["EXACT", "MAX_TURN", "SUBFRAMES", "Fit", "Fitter", "check_frames", "cubic_from_samples"]

SUBFRAMES = 8
"""Check frames between two whole frames (the issue's "8 sub-frames")."""
EXACT = 1e-9
"""A cubic fit is exact when it differs from the source by at most EXACT × (1 + largest |value|)."""
FIT_POINTS = np.array([1.0, 3.0, 5.0, 7.0]) / 8.0
"""Where in a knot segment the source is evaluated to find its cubic."""
MAX_TURN = 120.0
"""The largest turn (degrees) between two LINEAR rotation keys: slerp's short way stays clear."""
_FIT_INVERSE = np.linalg.inv(np.vander(FIT_POINTS, 4, increasing=True))

IndexArray = NDArray[np.intp]


def check_frames(first: float, last: float, extra: FloatArray) -> FloatArray:
    """Every frame first, first + 1, … and 8 sub-frames between, last, and the ``extra`` frames
    in [first, last]: sorted and distinct."""
    steps = int(np.floor((last - first) * (SUBFRAMES + 1) + 1e-9))
    grid = first + np.arange(steps + 1, dtype=np.float64) / (SUBFRAMES + 1)
    inside = extra[(extra >= first) & (extra <= last)]
    return np.unique(np.concatenate([grid, [first, last], inside]))


def _f32(a: FloatArray) -> FloatArray:
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def _key_times(frames: FloatArray, source: FloatArray, fps: float) -> FloatArray:
    """Each check frame's time as a float32, rounded towards its flatter side: up (a key a hair
    late) where the channel changes faster after the frame than before, else down. At a jump
    (a cycle's boundary, a step) the reader's exact frame then falls on the flat segment, not a
    hair into the ramp that stands for the jump."""
    times = frames / fps
    nearest = np.asarray(times, dtype=np.float32)
    rates = np.linalg.norm(np.diff(source.reshape(frames.size, -1), axis=0), axis=1)
    rates = rates / np.diff(frames) if frames.size > 1 else rates
    before = np.concatenate([[0.0], rates])
    after = np.concatenate([rates, [0.0]])
    written = nearest.astype(np.float64)
    late = (after > before) & (written < times)
    early = (after < before) & (written > times)
    nearest[late] = np.nextafter(nearest[late], np.float32(np.inf))
    nearest[early] = np.nextafter(nearest[early], np.float32(-np.inf))
    return nearest.astype(np.float64)


@dataclass(frozen=True)
class Fit:
    """The keys chosen for one channel: indices into the check frames, the key frames as written
    (float32 seconds × fps), values (k, d) and, for CUBICSPLINE, in- and out-tangents (k, d) per
    frame; ``error`` is the largest measured deviation at the check frames."""

    interpolation: str
    index: IndexArray
    frames: FloatArray
    values: FloatArray
    in_tangents: FloatArray | None
    out_tangents: FloatArray | None
    error: float
    exact: bool


class Fitter:
    """Reconstruction errors of candidate segments of one channel (module doc)."""

    def __init__(
        self,
        frames: FloatArray,
        source: FloatArray,
        rotation: bool,
        fps: float,
        quantize: bool = True,
        in_tangents: FloatArray | None = None,
        out_tangents: FloatArray | None = None,
    ) -> None:
        """frames (m,) the check frames, source (m, d); tangents (m, d) per frame for cubic."""
        self.frames = frames
        self.source = source
        self.rotation = rotation
        self.fps = fps
        q = _f32 if quantize else np.asarray
        self.key_frames = (_key_times(frames, source, fps) if quantize else frames / fps) * fps
        self.values = q(source)
        # Tangents are written per second: quantise them as such.
        self.in_tangents = None if in_tangents is None else q(in_tangents * fps) / fps
        self.out_tangents = None if out_tangents is None else q(out_tangents * fps) / fps

    @property
    def cubic(self) -> bool:
        """Whether segments are Hermite (tangents given) or linear (slerp)."""
        return self.in_tangents is not None

    def errors(self, a: IndexArray, b: IndexArray) -> FloatArray:
        """The largest deviation over the check frames a[i] … b[i] of the segment from key a[i]
        to key b[i] (a < b), for every i."""
        lengths = b - a + 1
        offsets = np.cumsum(lengths) - lengths
        seg = np.repeat(np.arange(a.size), lengths)
        idx = np.arange(int(lengths.sum())) - offsets[seg] + a[seg]
        fa, fb = self.key_frames[a][seg], self.key_frames[b][seg]
        span = fb - fa
        s = np.clip((self.frames[idx] - fa) / span, 0.0, 1.0)[:, None]
        va, vb = self.values[a][seg], self.values[b][seg]
        if self.rotation and not self.cubic:
            vb = np.where((np.einsum("ij,ij->i", va, vb) < 0.0)[:, None], -vb, vb)
            turn = angle_degrees(va, vb)
            angle = turn * (np.pi / 360.0)  # half the rotation angle
            big = np.sin(angle) > 1e-9
            safe = np.where(big, np.sin(angle), 1.0)[:, None]
            w0 = np.where(big[:, None], np.sin((1.0 - s) * angle[:, None]) / safe, 1.0 - s)
            w1 = np.where(big[:, None], np.sin(s * angle[:, None]) / safe, s)
            out = w0 * va + w1 * vb
            out /= np.linalg.norm(out, axis=1)[:, None]
        elif self.cubic:
            assert self.in_tangents is not None and self.out_tangents is not None
            s2 = s * s
            s3 = s2 * s
            d = span[:, None]
            out = (
                (2.0 * s3 - 3.0 * s2 + 1.0) * va
                + (s3 - 2.0 * s2 + s) * d * self.out_tangents[a][seg]
                + (3.0 * s2 - 2.0 * s3) * vb
                + (s3 - s2) * d * self.in_tangents[b][seg]
            )
            if self.rotation:
                out /= np.linalg.norm(out, axis=1)[:, None]
        else:
            out = va + s * (vb - va)
        truth = self.source[idx]
        err = angle_degrees(out, truth) if self.rotation else np.linalg.norm(out - truth, axis=1)
        worst = np.maximum.reduceat(err, offsets)
        if self.rotation and not self.cubic:
            # Near half a turn the short way is a coin toss for a reader: no such segment.
            worst[angle_degrees(self.values[a], self.values[b]) > MAX_TURN] = np.inf
        return worst

    def fit(self, index: IndexArray, interpolation: str, exact: bool = False) -> Fit:
        """The keys at check frames ``index`` with their measured error."""
        error = float(self.errors(index[:-1], index[1:]).max()) if index.size > 1 else 0.0
        tangents: tuple[FloatArray | None, FloatArray | None] = (None, None)
        if self.in_tangents is not None and self.out_tangents is not None:
            tangents = (self.in_tangents[index], self.out_tangents[index])
        return Fit(
            interpolation,
            index,
            self.key_frames[index],
            self.values[index],
            tangents[0],
            tangents[1],
            error,
            exact,
        )

    def decimate(self, primary: IndexArray, tolerance: float) -> Fit:
        """Keys from ``primary`` (sorted check-frame indices with the first and last), split where
        a segment misses ``tolerance``, then thinned while every segment stays within it."""
        keys = np.unique(primary)
        while keys.size > 1:
            a, b = keys[:-1], keys[1:]
            bad = (self.errors(a, b) > tolerance) & (b - a >= 2)
            if not bad.any():
                break
            keys = np.union1d(keys, (a[bad] + b[bad]) // 2)
        changed = True
        while changed and keys.size > 2:
            changed = False
            for parity in (1, 2):
                inner = np.arange(parity, keys.size - 1, 2)
                if inner.size == 0:
                    continue
                ok = self.errors(keys[inner - 1], keys[inner + 1]) <= tolerance
                if ok.any():
                    keys = np.delete(keys, inner[ok])
                    changed = True
        return self.fit(keys, "CUBICSPLINE" if self.cubic else "LINEAR")


def cubic_from_samples(
    starts: FloatArray, ends: FloatArray, samples: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Per-frame derivatives at the start and end of each segment [starts[i], ends[i]] of the
    cubic through ``samples`` (n, 4, d), taken at ``FIT_POINTS`` of each segment."""
    coefficients = np.einsum("ij,njd->nid", _FIT_INVERSE, samples)  # c0 + c1 s + c2 s² + c3 s³
    span = (ends - starts)[:, None]
    start_slope = coefficients[:, 1] / span
    end_slope = (coefficients[:, 1] + 2.0 * coefficients[:, 2] + 3.0 * coefficients[:, 3]) / span
    return start_slope, end_slope


def fit_points(starts: FloatArray, ends: FloatArray) -> FloatArray:
    """The frames (n, 4) where ``cubic_from_samples`` wants the source."""
    return starts[:, None] + (ends - starts)[:, None] * FIT_POINTS
