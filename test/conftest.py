"""The ROS part (``make test-ros``) is dealt out to two processes: its longest tests go first,
so that no long one starts last and leaves the other process idle (longest-first scheduling)."""
from __future__ import annotations

#: node-id fragments of the longest ROS tests, longest first (durations of a quiet run, s)
LONGEST_FIRST = (
    "mission_harsh",       # 25
    "robust_plant",        # 24
    "test_netns.py",       # 22 (one group with the RViz test: they run one after the other)
    "test_rviz.py",        # 17
    "[rate]",              # 16
    "mission_paper",       # 15
    "[restart]",           # 15
)


def _rank(item) -> int:
    if item.get_closest_marker("rostest") is None:
        return len(LONGEST_FIRST)
    return next((i for i, key in enumerate(LONGEST_FIRST) if key in item.nodeid), len(LONGEST_FIRST))


def pytest_collection_modifyitems(items) -> None:
    items.sort(key=_rank)         # stable: every other test keeps its collection order
