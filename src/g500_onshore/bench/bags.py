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
    from ..trials.bagio.convert import bag_to_ros1_mcap, convert_bag
    from ..trials.bagio.read import trial_from_raw
    from ..trials.bagio.synthetic import synthetic_trial_bag
    from ..trials.bagio.viarosbags import open_ros1_with_rosbags

    out: list[Figure] = []
    with tempfile.TemporaryDirectory() as d:
        bag = Path(d) / "hour.bag"
        wt, n = _best_of(1, lambda: synthetic_trial_bag(bag))
        out.append(Figure("bags.write_rate", n / wt, "msg/s", area=AREA, note="ROS 1, BagWriter"))
        # Interleaved rounds, best of each: the hand-written index reader, rosbags' rosbag1
        # reader feeding the same decoders, and Debian's rosbag merely iterating.
        ours, alt, deb = math.inf, math.inf, math.inf
        cnt: int | None = None
        for _ in range(3):
            t, data = _best_of(1, lambda: read_trial(bag, progress=False))
            ours = min(ours, t)
            t, _ = _best_of(1, lambda: trial_from_raw(open_ros1_with_rosbags(bag), bag))
            alt = min(alt, t)
            t, cnt = _best_of(1, lambda: debian_rosbag_iterate(bag))  # type: ignore[assignment]
            deb = min(deb, t)
        msgs = data.messages  # type: ignore[attr-defined]
        rate = msgs / ours
        out.append(Figure("bags.read_trial_rate", rate, "msg/s", area=AREA, note="ROS 1 bag, one hour, 144 001 msgs"))
        out.append(Figure("bags.read_trial_via_rosbags_reader_rate", msgs / alt, "msg/s", area=AREA,
                          note="rosbags.rosbag1.Reader + the same decoders"))
        out.append(Figure("bags.index_parser_vs_rosbags_reader", alt / ours, "x", Bar(">=", 1.5), area=AREA,
                          note="keep the hand-written ROS 1 index parser only while >= 1.5x"))
        if cnt is None:
            out.append(Figure("bags.read_trial_vs_rosbag", None, "x", Bar(">=", 3.0), area=AREA,
                              note="Debian rosbag not importable"))
        else:
            rrate = cnt / deb
            out.append(Figure("bags.debian_rosbag_iterate_rate", rrate, "msg/s", area=AREA))
            out.append(Figure("bags.read_trial_vs_rosbag", rate / rrate, "x", Bar(">=", 3.0), area=AREA))
        for name, dst, storage in (("rosbag2_sqlite3", "hour_sqlite3", "sqlite3"),
                                   ("rosbag2_mcap", "hour_mcap", "mcap"), ("mcap_file", "hour.mcap", "mcap"),
                                   ("mcap_file_ros1", "hour_ros1.mcap", "")):
            p = (bag_to_ros1_mcap(bag, Path(d) / dst) if not storage
                 else convert_bag(bag, Path(d) / dst, storage=storage))
            t, other = _best_of(2, lambda: read_trial(p, progress=False))
            note = f"same trial; {rate / (msgs / t):.1f}x slower than the ROS 1 bag"
            out.append(Figure(f"bags.read_trial_rate_{name}", other.messages / t, "msg/s",  # type: ignore[attr-defined]
                              area=AREA, note=note))
            if cnt is not None:
                out.append(Figure(f"bags.read_trial_{name}_vs_rosbag", (other.messages / t) / rrate, "x",  # type: ignore[attr-defined]
                                  area=AREA))
    return out
