"""ros/demo.py's progress monitor reads Progress records, old and new, and ignores junk."""
from __future__ import annotations

from g500_onshore.records import Driver, Progress
from g500_onshore.ros.demo import _Monitor


def test_monitor_follows_new_and_old_records(capsys) -> None:
    m = _Monitor()
    m.on_progress("not json")
    m.on_progress("[1, 2]")
    assert m.last is None and m.t0 is None
    m.on_progress(Progress(t=3.0, source=Driver.IDLE).to_json())
    assert m.t0 is None
    m.on_progress(Progress(t=4.0, source=Driver.AUTONOMY, active_waypoint=1, n_waypoints=3,
                           start=(0.0, 0.0, 4.0), target=(10.0, 0.0, 4.0), along_track=5.0).to_json())
    assert m.t0 == 4.0 and m._fraction(m.last, 1, 3) == 0.25
    m.on_progress('{"t": 9.0, "mode": "done", "phase": "done", "active_waypoint": 2, "n_waypoints": 3}')
    assert m.last.mission_state == "completed" and m._fraction(m.last, 2, 3) == 1.0
    out = capsys.readouterr().out
    assert "driver autonomy" in out and "waypoint 3/3" in out
