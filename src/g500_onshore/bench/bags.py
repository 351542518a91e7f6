"""Bag reading speed on the synthetic one-hour trial bag (144 001 messages), beside Debian's
``rosbag`` merely iterating the same bag (``raw=True``), measured in the same run.

Bar (SPEC section 8, a ratio in one run): ``read_trial`` end to end at least 3x the rate at
which Debian ``rosbag`` merely iterates the same bag; the absolute rates are reference figures.
"""
from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

from .figure import Bar, Figure

AREA = "g500_onshore.trials.bagio"
DEBIAN_DIST_PACKAGES = "/usr/lib/python3/dist-packages"


def _best_of(n: int, fn: Callable[[], object]) -> tuple[float, object]:
    best, out = math.inf, None
    for _ in range(n):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def debian_rosbag_iterate(bag: Path) -> int | None:
    """Messages of ``bag`` iterated by Debian's ``rosbag`` (raw), or None when it is absent."""
    if DEBIAN_DIST_PACKAGES not in sys.path:
        sys.path.append(DEBIAN_DIST_PACKAGES)
    try:
        import rosbag  # type: ignore[import-not-found]
    except ImportError:
        return None
    b = rosbag.Bag(str(bag))
    try:
        return sum(1 for _ in b.read_messages(raw=True))
    finally:
        b.close()


def figures() -> list[Figure]:
    from ..trials.bagio import read_trial
    from ..trials.bagio.synthetic import synthetic_trial_bag

    out: list[Figure] = []
    with tempfile.TemporaryDirectory() as d:
        bag = Path(d) / "hour.bag"
        wt, n = _best_of(1, lambda: synthetic_trial_bag(bag))
        out.append(Figure("bags.write_rate", n / wt, "msg/s", area=AREA))
        rt, data = _best_of(3, lambda: read_trial(bag, progress=False))
        rate = data.messages / rt  # type: ignore[attr-defined]
        out.append(Figure("bags.read_trial_rate", rate, "msg/s", area=AREA))
        dt, cnt = _best_of(1, lambda: debian_rosbag_iterate(bag))
        if cnt is None:
            out.append(Figure("bags.read_trial_vs_rosbag", None, "x", Bar(">=", 3.0), area=AREA,
                              note="Debian rosbag not importable"))
        else:
            rrate = cnt / dt  # type: ignore[operator]
            out.append(Figure("bags.debian_rosbag_iterate_rate", rrate, "msg/s", area=AREA))
            out.append(Figure("bags.read_trial_vs_rosbag", rate / rrate, "x", Bar(">=", 3.0), area=AREA))
    return out
