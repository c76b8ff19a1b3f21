"""Every benchmark script still runs at a tiny scale and reports figures (no timing asserted)."""

import importlib

import pytest

BENCHMARKS = ["cubic_evaluation", "arc_length", "slerp"]


@pytest.mark.parametrize("name", BENCHMARKS)
def test_benchmark_runs_at_small_scale(name, capsys):
    module = importlib.import_module(f"tests.benchmarks.{name}")
    figures = module.main(scale=0.01)
    assert isinstance(figures, dict) and figures
    assert any("ratio" in key for key in figures), f"{name} reports no ratio: {sorted(figures)}"
    assert capsys.readouterr().out.strip(), f"{name} printed nothing"
