"""Benchmark figures of g500_onshore.trials.analysis (transitional: the code still lives in the domain module)."""
from __future__ import annotations

from ._legacy import figures_of
from .figure import Figure


def figures() -> list[Figure]:
    return figures_of("g500_onshore.trials.analysis")
