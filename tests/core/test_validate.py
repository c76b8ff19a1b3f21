"""``core.validate.indices``: key indices from a list are checked and sorted as from an array,
with the same results and the same refusals (a list of Python ints takes the array's way)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from core import validate


@given(st.lists(st.integers(0, 199), min_size=1, max_size=60))
def test_a_list_gives_the_sorted_distinct_indices_an_array_gives(items):
    from_list = validate.indices(items, 200)
    from_array = validate.indices(np.array(items), 200)
    expected = np.array(sorted(set(items)), dtype=np.intp)
    np.testing.assert_array_equal(from_list, expected)
    np.testing.assert_array_equal(from_array, expected)
    assert from_list.dtype == from_array.dtype == np.intp


@pytest.mark.parametrize(
    ("items", "message"),
    [
        ([1, True], "indices[1]: expected an integer index, got True"),
        ([1, 2.0], "indices[1]: expected an integer index, got 2.0"),
        ([3, 200], "indices[1]: expected 0 ≤ index < 200, got 200"),
        ([-1, 3], "indices[0]: expected 0 ≤ index < 200, got -1"),
        ([2**70], "indices[0]: expected 0 ≤ index < 200, got 1180591620717411303424"),
        ([], "indices: expected at least one key index"),
    ],
)
def test_bad_indices_in_a_list_are_refused_naming_the_first(items, message):
    with pytest.raises(ValueError) as caught:
        validate.indices(items, 200)
    assert str(caught.value) == message


@given(st.lists(st.integers(-5, 50), max_size=40))
def test_sorted_distinct_is_numpys_unique(items):
    rows = np.array(items, dtype=np.intp)
    np.testing.assert_array_equal(validate.sorted_distinct(rows), np.unique(rows))
