"""The selection's pruning: keys that no longer exist leave, a long selection that is all still
there is kept as it is (its bounds remembered, never stale)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from app import selection as selection_module
from app.selection import pruned


def test_a_selection_all_still_there_is_kept_as_the_same_set():
    keys = frozenset(range(3, 40))
    out = pruned({("ball", "x"): keys}, lambda obj, channel: 40)
    assert out[("ball", "x")] is keys


def test_the_remembered_bounds_of_a_set_do_not_keep_it_once_its_track_shrinks():
    """The same set checked against a track that lost keys: the missing keys are dropped
    though the set's bounds were remembered from a check it passed."""
    keys = frozenset({0, 5, 9})
    assert pruned({("ball", "x"): keys}, lambda obj, channel: 10)[("ball", "x")] is keys
    assert pruned({("ball", "x"): keys}, lambda obj, channel: 6) == {("ball", "x"): {0, 5}}
    assert pruned({("ball", "x"): keys}, lambda obj, channel: None) == {}


@settings(deadline=None, max_examples=80)
@given(st.lists(st.frozensets(st.integers(-3, 30), max_size=12), min_size=1, max_size=20),
       st.lists(st.integers(0, 30), min_size=1, max_size=20))  # fmt: skip
def test_pruning_many_sets_in_turn_keeps_exactly_the_keys_inside_each_track(sets, sizes):
    """More sets than are remembered, each against changing sizes: always the keys in range
    (the remembered bounds belong to their own set, whatever ids Python reuses)."""
    for i, keys in enumerate(sets * 2):
        size = sizes[i % len(sizes)]
        out = pruned({("ball", "x"): keys}, lambda obj, channel, n=size: n)
        expected = frozenset(k for k in keys if 0 <= k < size)
        assert out.get(("ball", "x"), frozenset()) == expected
    assert len(selection_module._BOUNDS) <= selection_module._BOUNDS_KEPT
