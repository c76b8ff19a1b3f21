"""The fast paths a slider's live step takes on long tracks, each against the general way it
replaces: handles from stored codes = handles from names; record unions and differences =
numpy's set routines; a record's remap of a set = of a generator."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.edits import TrackEdit, _difference, _union
from core.handles import TANGENT_MODES, compute_handles
from core.track import INTERPOLATIONS

index_sets = st.sets(st.integers(0, 60), max_size=40)


@settings(max_examples=200, deadline=None)
@given(a=index_sets, b=index_sets, shuffle=st.booleans())
def test_union_and_difference_equal_numpys(a, b, shuffle):
    left = np.array(sorted(a), dtype=np.intp)
    right = np.array(sorted(b), dtype=np.intp)
    if shuffle:
        right = right[::-1].copy()  # not increasing: the general way
    assert np.array_equal(_union(left, right), np.union1d(left, right))
    assert np.array_equal(_union(left, left), left)
    assert np.array_equal(_difference(left, right), np.setdiff1d(left, right))
    assert np.array_equal(_difference(left, np.empty(0, dtype=np.intp)), left)


@settings(max_examples=80, deadline=None)
@given(
    values=st.lists(st.floats(-50, 50, allow_nan=False), min_size=2, max_size=14),
    data=st.data(),
)
def test_handles_from_codes_equal_handles_from_names(values, data):
    k = len(values)
    frames = np.cumsum(data.draw(st.lists(st.floats(0.5, 5.0), min_size=k, max_size=k)))
    modes = data.draw(st.lists(st.sampled_from(TANGENT_MODES), min_size=k, max_size=k))
    names = data.draw(st.lists(st.sampled_from(INTERPOLATIONS), min_size=k, max_size=k))
    extrapolation = data.draw(st.sampled_from([("constant", "constant"), ("linear", "cycle")]))
    left = np.column_stack([frames - 1.0, values])
    right = np.column_stack([frames + 1.0, values])
    by_name = compute_handles(frames, values, modes, names, left, right, extrapolation)
    codes = np.array([TANGENT_MODES.index(m) for m in modes], dtype=np.int8)
    bezier = np.array([n == "bezier" for n in names])
    by_code = compute_handles(frames, values, codes, bezier, left, right, extrapolation)
    for a, b in zip(by_name, by_code, strict=True):
        assert np.array_equal(a, b)


def test_bad_codes_and_flags_are_refused_naming_the_place():
    frames, values = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    handles = np.zeros((2, 2))
    with pytest.raises(ValueError, match=r"tangents\[1\]: expected a code below 7, got 9"):
        compute_handles(frames, values, np.array([0, 9]), ["bezier"] * 2, handles, handles)
    with pytest.raises(ValueError, match="interpolations: expected 2 flags"):
        compute_handles(frames, values, ["auto"] * 2, np.array([True]), handles, handles)


@given(keys=st.sets(st.integers(-3, 30), max_size=20))
def test_remap_of_a_set_equals_remap_of_a_generator(keys):
    record = TrackEdit.make(np.array([2, -1, 0, 1, *range(3, 24)]), 24)  # 25 keys → 24
    assert record.remap(frozenset(keys)) == record.remap(iter(sorted(keys)))
