"""Every benchmark script still runs at a tiny scale and reports figures (no timing asserted)."""

import importlib
import math

import pytest

BENCHMARKS = [
    "cubic_evaluation",
    "arc_length",
    "slerp",
    "track_evaluation",
    "bake",
    "scene_files",
    "editor",
    "big_scene",
    "keytools",
    "slider",
    "bench_gltf",
    "bench_render",
    "expressions",
    "shape",
]


def _leaves(figures, prefix=""):
    for key, value in figures.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


@pytest.mark.parametrize("name", BENCHMARKS)
def test_benchmark_runs_at_small_scale(name, capsys):
    module = importlib.import_module(f"tests.benchmarks.{name}")
    figures = dict(_leaves(module.main(scale=0.01)))
    ratios = {key: value for key, value in figures.items() if "ratio" in key}
    assert ratios, f"{name} reports no ratio: {sorted(figures)}"
    assert all(isinstance(v, float) and math.isfinite(v) and v > 0 for v in ratios.values())
    assert capsys.readouterr().out.strip(), f"{name} printed nothing"
