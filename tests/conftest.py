"""Shared test set-up: Qt renders offscreen; hypothesis runs the same examples on every run.

Property tests are derandomized by default (profile "inbetweener"): CI and the README's test
command draw the same examples each time, so a green main stays green and a red one is red for a
reason in the code. ``HYPOTHESIS_PROFILE=explore python -m pytest`` draws fresh random examples
(1,000 per test that sets no count) to search for new failures; a failure prints the blob that
reproduces it.
"""

import atexit
import os
import shutil
import tempfile

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
# Recovery folders of the editors the tests open go to a folder of this run, never the user's.
if "INBETWEENER_RECOVERY" not in os.environ:
    _recovery = tempfile.mkdtemp(prefix="inbetweener-recovery-")
    os.environ["INBETWEENER_RECOVERY"] = _recovery
    atexit.register(shutil.rmtree, _recovery, True)

from hypothesis import settings

settings.register_profile("inbetweener", deadline=None, print_blob=True, derandomize=True)
settings.register_profile("explore", deadline=None, print_blob=True, max_examples=1000)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "inbetweener"))
