"""The viewport's projection (``app.views.projection``): clipping a batch of segments."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from app.views.projection import OrbitCamera


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 40), st.integers(0, 2**32 - 1), st.floats(0.05, 2.0))
def test_segments_in_view_clip_alike_alone_and_beside_one_that_is_cut(count, seed, spread):
    view = OrbitCamera(distance=30.0).view(320, 220)
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(count, 3)) * spread
    b = a + rng.normal(size=(count, 3)) * spread
    pa, pb, kept = view.clip_segments_kept(a, b)
    assert kept.all()  # all in view: none cut (the batch without any plane crossing)
    eye_to_far = np.array([view.eye, view.eye + 500.0 * view.forward])  # crosses the near plane
    qa, qb, both = view.clip_segments_kept(
        np.concatenate([a, eye_to_far[:1]]), np.concatenate([b, eye_to_far[1:]])
    )
    assert both.all()
    # (a batch's camera coordinates may differ in the last bit from another batch's: BLAS)
    assert np.allclose(qa[:count], pa, rtol=0, atol=1e-9)
    assert np.allclose(qb[:count], pb, rtol=0, atol=1e-9)
    assert np.allclose(pa, view.project(a)[0], rtol=0, atol=1e-9)
    assert np.allclose(pb, view.project(b)[0], rtol=0, atol=1e-9)
    assert np.isfinite(qa[count]).all()  # the cut one starts at the near plane, not the eye
