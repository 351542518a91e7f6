"""One waypoint numbering everywhere a person reads it (issue 22, README "Waypoint
numbering"): waypoints 1..n, "k/n" heading to waypoint k; the 0-based ``active_waypoint``
stays the machine's index. One state (heading to the second of four waypoints) read by the
bridge's log, the demo, the monitor, the restart message and the report gives "2" everywhere."""
from __future__ import annotations

import types

from g500_onshore.gnc.mission_state import describe_snapshot
from g500_onshore.records import Driver, Phase, Progress, waypoint_number
from g500_onshore.trials.monitor import LiveMonitor

HEADING_TO_SECOND = dict(t=5.0, source=Driver.AUTONOMY, phase=Phase.TRACKING, active_waypoint=1, n_waypoints=4,
                         start=(0.0, 0.0, 1.0), target=(10.0, 0.0, 1.0), along_track=2.0)


def test_the_number_is_the_index_plus_one_never_beyond_n() -> None:
    assert [waypoint_number(i, 4) for i in range(5)] == [1, 2, 3, 4, 4]
    assert waypoint_number(6) == 7


def test_bridge_log_demo_monitor_and_restart_say_the_same_number(capsys) -> None:
    from g500_onshore.ros.demo import _Monitor
    from g500_onshore.ros.onshore_node import OnshoreNode

    p = Progress(**HEADING_TO_SECOND)
    logged: list[str] = []
    node = OnshoreNode.__new__(OnshoreNode)           # only the log method, no ROS graph
    node.rospy = types.SimpleNamespace(loginfo=logged.append, logwarn=logged.append)
    node._last_logged = None
    node._log_changes(5.0, types.SimpleNamespace(progress=p, command=types.SimpleNamespace(source="autonomy",
                                                                                             reason="")))
    assert logged == ["onshore: t=5.0 s: autonomy, waypoint 2 of 4 (tracking)"]

    _Monitor().on_progress(p.to_json())
    assert "waypoint 2/4" in capsys.readouterr().out

    live = LiveMonitor()
    live.on_progress(5.0, p.as_dict())
    assert live.summary(5.0).waypoint == 2

    assert describe_snapshot({"guidance": {"active_waypoint": 1, "n_waypoints": 4}}) == "was on waypoint 2 of 4"


def test_report_table_numbers_from_one(tmp_path) -> None:
    from g500_onshore.trials.report import _waypoint

    assert [_waypoint(i) for i in (0, 1, 3, -1)] == ["1", "2", "4", "?"]
