"""Benchmark figures of the trial-bag analysis (``trials/analysis/``): end-to-end speed.

``read_trial`` + ``analyse_trial`` on a generated one-hour bag as the bridge records it
(navigation 20 Hz, setpoints and progress 10 Hz). Bar: >= 150 000 messages/s.
"""
from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

from ..trials.analysis import analyse_trial
from ..trials.bagio import read_trial
from ..trials.bagio.synthetic import synthetic_trial_bag
from .figure import Bar, Figure


def figures() -> list[Figure]:
    with tempfile.TemporaryDirectory() as d:
        bag = Path(d) / "hour.bag"
        synthetic_trial_bag(bag)
        best = math.inf
        for _ in range(2):
            t0 = time.perf_counter()
            data = read_trial(bag, progress=False)
            analyse_trial(data)
            best = min(best, time.perf_counter() - t0)
    rate = data.messages / best
    return [Figure("analysis.end_to_end_rate", rate, "msg/s", Bar(">=", 150_000.0))]
