"""Shared test set-up: Qt renders offscreen; hypothesis has no deadline (CI machines vary)."""

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from hypothesis import settings

settings.register_profile("inbetweener", deadline=None, print_blob=True)
settings.load_profile("inbetweener")
