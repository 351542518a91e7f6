"""ros/demo.py's progress monitor reads Progress records, old and new, and ignores junk."""
from __future__ import annotations

from g500_onshore.records import Driver, Phase, Progress
from g500_onshore.ros.demo import _Monitor
from g500_onshore.trials.monitor import mission_fraction


def test_monitor_follows_new_and_old_records(capsys) -> None:
    m = _Monitor()
    m.on_progress("not json")
    m.on_progress("[1, 2]")
    assert m.last is None and m.t0 is None
    m.on_progress(Progress(t=3.0, source=Driver.IDLE).to_json())
    assert m.t0 is None
    m.on_progress(Progress(t=4.0, source=Driver.AUTONOMY, active_waypoint=1, n_waypoints=3,
                           start=(0.0, 0.0, 4.0), target=(10.0, 0.0, 4.0), along_track=5.0).to_json())
    assert m.t0 == 4.0 and mission_fraction(m.last) == 0.25
    m.on_progress('{"t": 9.0, "mode": "done", "phase": "done", "active_waypoint": 2, "n_waypoints": 3}')
    assert m.last.mission_state == "completed" and mission_fraction(m.last) == 1.0
    out = capsys.readouterr().out
    assert "driver autonomy" in out and "waypoint 3/3" in out


# issue 14 item 6: no ``nan`` before the first estimate; one line per change, else every 2 s

import math  # noqa: E402

import pytest  # noqa: E402


def _rec(**kw) -> str:
    base = dict(t=1.0, source=Driver.AUTONOMY, active_waypoint=1, n_waypoints=4, phase=Phase.TRACKING)
    base.update(kw)
    return Progress(**base).to_json()


def test_no_estimate_prints_dashes(capsys: pytest.CaptureFixture) -> None:
    _Monitor().on_progress(_rec(t=0.1, active_waypoint=0, source=Driver.SAFETY, reason="safety: no navigation",
                                cross_track=math.nan))
    out = capsys.readouterr().out
    assert "e = --" in out and "nan" not in out.lower()
    assert "(safety: no navigation)" in out


def test_estimate_prints_signed_metres(capsys: pytest.CaptureFixture) -> None:
    _Monitor().on_progress(_rec(cross_track=-0.0123))
    assert "e = -0.012 m" in capsys.readouterr().out


def test_unchanged_progress_is_throttled(capsys: pytest.CaptureFixture) -> None:
    m = _Monitor()
    m.on_progress(_rec(cross_track=0.1))
    m.on_progress(_rec(t=1.1, cross_track=0.1))                            # unchanged, within 2 s
    m.on_progress(_rec(t=1.2, cross_track=0.1, source=Driver.JOYSTICK))    # the driver changed
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 2 and "joystick" in lines[1]
    assert _Monitor.PRINT_EVERY == 2.0


def test_the_demo_leaves_an_mcap_copy_of_its_bag(tmp_path) -> None:
    """Issue 21: demo.mcap beside demo.bag, holding the same navigation."""
    from g500_onshore.records import NavSample
    from g500_onshore.ros.demo import _mcap_copy
    from g500_onshore.trials.bagio import BagWriter, read_trial

    bag = tmp_path / "demo.bag"
    with BagWriter(bag) as w:
        for i in range(5):
            w.nav(1.0 + 0.1 * i, NavSample(1.0 + 0.1 * i, float(i), 0.0, 4.0, 0.0, latitude=41.7, longitude=3.0))
    mcap = _mcap_copy(bag)
    assert mcap == tmp_path / "demo.mcap" and mcap.is_file()
    nav = read_trial(mcap, progress=False).navigation
    assert [float(v) for v in nav.north] == [0.0, 1.0, 2.0, 3.0, 4.0]


def test_the_demo_line_counts_from_the_missions_start() -> None:
    m = _Monitor()
    m.on_progress(Progress(t=50.0, source=Driver.AUTONOMY, active_waypoint=2, n_waypoints=4, mission_start=10.0,
                           path_remaining=30.0, path_length=90.0, eta=44.0).to_json())
    assert "elapsed   40.0 s" in m.line(m.last, 2, 4, "tracking", "autonomy", 40.0, "ETA    44 s")
