"""Driving a generator of steps to its end, as the pose cache does between events."""

from __future__ import annotations

from collections.abc import Generator
from typing import Any


def run_steps(steps: Generator[None, None, Any]) -> tuple[int, Any]:
    """(how many steps it took, what it returned)."""
    count = 0
    while True:
        try:
            next(steps)
            count += 1
        except StopIteration as done:
            return count, done.value
