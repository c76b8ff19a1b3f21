"""The ``inbetweener`` command line: for now its version and usage; editor and headless commands
(bake, render, validate, info) arrive with later issues."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

import core


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``inbetweener`` command."""
    parser = argparse.ArgumentParser(
        prog="inbetweener",
        description="Inbetweener: a curve editor for animators, and its headless command line.",
    )
    parser.add_argument("--version", action="version", version=f"inbetweener {core.__version__}")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the process exit code."""
    parser = build_parser()
    parser.parse_args(argv)
    print(f"inbetweener {core.__version__}")
    print("The editor and the headless commands arrive with later issues; see --help.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
