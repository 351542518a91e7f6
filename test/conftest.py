"""The ROS part (``make test-ros``) is dealt out to three processes: its longest tests go first,
so that no long one starts last and leaves the other process idle (longest-first scheduling)."""
from __future__ import annotations

#: node-id fragments of the longest ROS tests, longest first (wall durations of a quiet run, s;
#: the crash rostest runs free at 2x, so it is mostly waiting: the others run beside it)
LONGEST_FIRST = (
    "[crash]",             # 95
    "cola2_body_force_mission",  # 47 (5x)
    "[cola2_vehicle]",     # 29
    "test_netns.py",       # 27 (one group with the RViz test: they run one after the other)
    "robust_plant",        # 24
    "[rate]",              # 22
    "mission_harsh",       # 17
    "test_rviz.py",        # 17
    "[restart]",           # 17
)


def _rank(item) -> int:
    if item.get_closest_marker("rostest") is None:
        return len(LONGEST_FIRST)
    return next((i for i, key in enumerate(LONGEST_FIRST) if key in item.nodeid), len(LONGEST_FIRST))


def pytest_collection_modifyitems(items) -> None:
    items.sort(key=_rank)         # stable: every other test keeps its collection order
