"""trials/analysis/ (events.py) + report.py: the report tells what happened (issue 14 item 5).

A bag with known events: safety stops (navigation stale, with varying numbers), a supervisor
abort, a joystick override and a navigation gap longer than the bridge's timeout; the mission
then completes. Each must appear as an interval with its reason, as a warning, in the
report's table and as a band on Fig. 11/12; a completed mission reached every waypoint.
"""
from __future__ import annotations

import numpy as np
import pytest

from g500_onshore.records import NavSample
from g500_onshore.trials.analysis import analyse_trial
from g500_onshore.trials.analysis.events import interruptions, navigation_gaps
from g500_onshore.trials.bagio import BagWriter, read_trial
from g500_onshore.trials.report import write_report

import trial_fixtures as tf

BASE = 1000.0
GAP = (30.0, 32.0)                 # no navigation [s]: 2 s > the bridge's 1 s timeout
STALE = (31.0, 32.5)               # safety stop: navigation stale
JOY = (40.0, 45.0)                 # joystick override
ABORT = (50.0, 52.0)               # supervisor abort
DONE = 58.0
N_WAYPOINTS = 4


def _driver(t: float) -> tuple[str, str, str]:
    """(source, reason, phase) of the progress record at t."""
    if t >= DONE:
        return "idle", "mission completed", "done"
    if STALE[0] <= t < STALE[1]:
        return "safety", f"safety: navigation stale ({1.0 + (t - STALE[0]):.2f} s > 1 s)", "tracking"
    if JOY[0] <= t < JOY[1]:
        return "joystick", "", "tracking"
    if ABORT[0] <= t < ABORT[1]:
        return "safety", "safety: supervisor abort latched (safety supervisor: battery low)", "tracking"
    return "autonomy", "", "tracking"


def _write(path) -> None:
    with BagWriter(path) as w:
        for i in range(int(60.0 * 20)):
            t = i / 20.0
            stamp = BASE + t
            if not (GAP[0] < t < GAP[1]):
                w.nav(stamp, NavSample(stamp=stamp, north=0.5 * t, east=0.0, depth=4.0, yaw=0.0, u=0.5,
                                       latitude=41.78, longitude=3.03))
            if i % 2 == 0:
                source, reason, phase = _driver(t)
                rec = tf.progress_record(stamp, source, phase)
                # the mission's waypoints as the bridge counts them: the last one is active at the end
                rec.update(reason=reason, n_waypoints=N_WAYPOINTS,
                           active_waypoint=1 if t < 20 else (2 if t < 40 else 3))
                if 19.0 <= t < 20.0 or 39.0 <= t < 40.0:
                    rec["phase"] = "turning"
                w.progress(stamp, rec)


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    path = tmp_path_factory.mktemp("events") / "events.bag"
    _write(path)
    return analyse_trial(read_trial(path))


def test_every_stop_abort_and_override_is_an_interval_with_its_reason(result) -> None:
    ivs = result["interruptions"]
    assert [iv["kind"] for iv in ivs] == ["safety stop", "joystick override", "supervisor abort"]
    stale, joy, abort = ivs
    assert stale["start"] == pytest.approx(STALE[0]) and stale["end"] == pytest.approx(STALE[1])
    assert stale["reason"].startswith("safety: navigation stale (1.00 s")
    assert stale["reasons"] == []           # the same reason with other numbers is not repeated
    assert joy["start"] == pytest.approx(JOY[0]) and joy["duration"] == pytest.approx(JOY[1] - JOY[0])
    assert "battery low" in abort["reason"] and abort["end"] == pytest.approx(ABORT[1])
    assert result["interruption_counts"] == {"safety stop": 1, "joystick override": 1, "supervisor abort": 1}


def test_a_navigation_gap_beyond_the_bridge_timeout_is_listed(result) -> None:
    assert result["nav_timeout"] == pytest.approx(1.0)        # config/bridge.yaml
    (gap,) = result["nav_gaps"]
    assert gap["start"] == pytest.approx(GAP[0]) and gap["end"] == pytest.approx(GAP[1])
    assert gap["duration"] == pytest.approx(2.0)


def test_warnings_tell_what_happened(result) -> None:
    text = "\n".join(result["warnings"])
    for what in ("safety stop 31.0-32.5 s", "joystick override 40.0-45.0 s", "supervisor abort 50.0-52.0 s",
                 "navigation gap 30.0-32.0 s (2.00 s > the bridge's navigation timeout 1 s)"):
        assert what in text, what


def test_a_completed_mission_reached_all_its_waypoints(result) -> None:
    assert result["completed"] and result["n_waypoints"] == N_WAYPOINTS
    assert result["waypoints_reached"] == N_WAYPOINTS


def test_report_table_and_bands(result, tmp_path) -> None:
    html = write_report(result, tmp_path / "r").read_text()
    section = html.split("<h2>What happened</h2>")[1].split("<h2>")[0]
    assert section.count("<tr>") == 1 + 4                  # header + 3 interruptions + 1 gap
    assert "supervisor abort" in section and "battery low" in section
    assert "no navigation for longer than the bridge&#x27;s timeout" in section
    assert "<li>none</li>" not in html


def test_bands_are_drawn_on_fig_11_and_12(result) -> None:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from g500_onshore.trials import report

    fig, ax = plt.subplots()
    report._shade_events(ax, result)
    labels = [p.get_label() for p in ax.patches]
    plt.close(fig)
    assert len(ax.patches) == 4
    assert {"safety stop", "joystick override", "supervisor abort", "navigation gap"} <= set(labels)


def test_interval_rules_on_arrays() -> None:
    t = np.arange(10.0)
    src = np.array(["autonomy", "safety", "safety", "autonomy", "stop", "stop", "idle", "idle", "autonomy",
                    "joystick"], dtype=object)
    why = np.array(["", "a", "b 2", "", "operator stop", "operator stop", "mission paused", "mission paused",
                    "", ""], dtype=object)
    ivs = interruptions(t, src, why, t0=0.0, t_start=0.0)
    assert [(iv["kind"], iv["start"], iv["end"]) for iv in ivs] == [
        ("safety stop", 1.0, 3.0), ("operator stop", 4.0, 6.0), ("autonomy off", 6.0, 8.0),
        ("joystick override", 9.0, 9.0)]
    assert ivs[0]["reasons"] == ["b 2"]
    assert interruptions(t, src, why, t0=0.0, t_start=5.5)[0]["kind"] == "autonomy off"
    assert navigation_gaps(np.array([0.0, 0.5, 2.0, 2.1]), 1.0, 0.0) == [{"start": 0.5, "end": 2.0, "duration": 1.5}]
    # a recorder stall: bag times jump, the stamps do not (navigation never stopped)
    assert navigation_gaps(np.array([0.0, 0.5, 2.0, 2.1]), 1.0, 0.0, stamp=np.array([0.0, 0.05, 0.1, 0.15])) == []


def test_waypoint_events_arrivals_and_turn_times() -> None:
    from g500_onshore.trials.analysis.events import waypoint_events

    t = np.arange(8.0)
    phase = np.array(["tracking", "tracking", "turning", "turning", "tracking", "", "turning", "done"], dtype=object)
    active = np.array([1, 1, 1, 1, 2, 2, 2, 2])
    ev = waypoint_events(t, phase, active, t0=1.0)
    # arrival at 1 (t = 2), turned for 2 s; arrival at 2 (t = 6), the "" record keeps the phase
    assert ev == [{"waypoint": 1, "arrival": 1.0, "turn_time": 2.0}, {"waypoint": 2, "arrival": 5.0, "turn_time": None}]


def test_intervals_split_at_gaps_and_describe_interval() -> None:
    from g500_onshore.trials.analysis.events import describe_interval, intervals

    t = np.array([0.0, 1.0, 2.0, 2.5, 5.0, 5.5, 6.0])
    flag = np.array([False, True, True, True, True, False, True])
    assert intervals(t, flag, t0=0.0) == [[1.0, 2.5], [5.0, 5.0], [6.0, 6.0]]   # a 2.5 s gap splits a run
    assert intervals(t, np.zeros(7, bool), 0.0) == []
    iv = {"kind": "safety stop", "start": 12.34, "end": 13.44, "duration": 1.1, "reason": "navigation stale",
          "reasons": ["lost link"]}
    assert describe_interval(iv) == "safety stop 12.3-13.4 s (1.1 s): navigation stale; then lost link"


def test_a_bridge_that_went_silent_is_an_interval() -> None:
    from g500_onshore.trials.analysis.events import SILENT

    t = np.r_[np.arange(0.0, 10.0, 0.1), np.arange(21.0, 30.0, 0.1)]      # no progress 9.9-21 s
    src = np.array(["autonomy"] * 100 + ["idle"] * 5 + ["autonomy"] * (len(t) - 105), dtype=object)
    why = np.array([""] * 100 + ["mission paused"] * 5 + [""] * (len(t) - 105), dtype=object)
    ivs = interruptions(t, src, why, 0.0, 0.0)
    gap = [iv for iv in ivs if iv["kind"] == SILENT]
    assert len(gap) == 1 and gap[0]["start"] == pytest.approx(9.9) and gap[0]["end"] == pytest.approx(21.0)
    assert any(iv["kind"] == "autonomy off" and iv["start"] == pytest.approx(21.0) for iv in ivs)


def test_the_latched_stop_that_ended_an_unfinished_mission_is_an_interval(tmp_path) -> None:
    """A mission that never completes (the bridge latched a safety stop at 20 s and nobody
    resumed): what stopped it runs past the last autonomy record to the end of the bag and
    is in "what happened" with its reason (it was cut at the last autonomy record before)."""
    path = tmp_path / "latched.bag"
    why = "safety: safety supervisor status lost (none for more than 9.5 s) (latched: call resume)"
    with BagWriter(path) as w:
        for i in range(int(40.0 * 20)):
            t = i / 20.0
            stamp = BASE + t
            w.nav(stamp, NavSample(stamp=stamp, north=0.5 * min(t, 20.0), east=0.0, depth=4.0, yaw=0.0,
                                   u=0.5 if t < 20.0 else 0.0, latitude=41.78, longitude=3.03))
            if i % 2 == 0:
                source = "autonomy" if t < 20.0 else "safety"
                rec = tf.progress_record(stamp, source, "tracking")
                rec.update(reason="" if t < 20.0 else why, n_waypoints=N_WAYPOINTS, active_waypoint=1)
                w.progress(stamp, rec)
    res = analyse_trial(read_trial(path))
    assert not res["completed"]
    (iv,) = res["interruptions"]
    assert iv["kind"] == "safety stop" and iv["reason"] == why
    assert iv["start"] == pytest.approx(20.0, abs=0.11) and iv["end"] == pytest.approx(39.9, abs=0.11)
