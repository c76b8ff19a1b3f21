"""The editor keeps freed memory for its next edit step (``app.editor.keep_freed_memory``)."""

from __future__ import annotations

import subprocess
import sys

import pytest

_STEPS = """
import resource, sys
import numpy as np
if sys.argv[1] == "kept":
    from app.editor import keep_freed_memory
    assert keep_freed_memory()
def step():  # an edit step's arrays: a few dozen of a few hundred kB, freed at its end
    arrays = [np.ones(20_000) for _ in range(30)]
    del arrays
step()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(5):
    step()
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def _faults(mode: str) -> int:
    done = subprocess.run(
        [sys.executable, "-c", _STEPS, mode], capture_output=True, text=True, check=True
    )
    return int(done.stdout.strip())


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's malloc only")
def test_steps_after_the_first_reuse_the_freed_heap_instead_of_fresh_pages():
    """Five steps of 30 arrays of 160 kB each: by default malloc gives the freed heap back
    after each and the next faults in ~5 MB of fresh pages again; kept, they reuse it."""
    assert _faults("default") > 2_000  # (the case this setting is for: 5 × 30 × 40 pages)
    assert _faults("kept") < 100
