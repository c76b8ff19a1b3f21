"""The fuzzer in the suite: 2,500 mutated scenes (lists of at most 2,000 items) load or are
refused with a SceneFileError, each in under a second and within the memory bound.

``python -m tests.fuzz --long`` runs 100,000 with lists of up to 100,000 items.
"""

from __future__ import annotations

import os

from tests import fuzz

CASES = int(os.environ.get("INBETWEENER_FUZZ_CASES", "2500"))


def test_mutated_scenes_load_or_are_refused_and_nothing_else_happens():
    report = fuzz.run(seed=20261220, count=CASES, big=False, memory_every=10)
    failures = [f"{what} [{' + '.join(case.mutations)}]" for what, case in report.failures]
    assert failures == [], report.summary()
    assert report.tried == CASES
    assert report.refused + report.loaded == CASES
    assert report.loaded > CASES // 20, "the mutations should leave some scenes valid"
    assert report.slowest_s < fuzz.SLOW_S
    assert report.measured == len(range(0, CASES, 10))
