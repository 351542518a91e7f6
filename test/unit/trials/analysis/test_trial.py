"""trials/analysis/ (trial.py, legs.py, coverage.py): Table 4 indicators in closed form, ground truth, offline replay, CLI."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from g500_onshore import cli, interfaces
from g500_onshore.params import CoverageSpec, parse_mission
from g500_onshore.records import Command, NavSample
from g500_onshore.trials.analysis import analyse_trial, metrics
from g500_onshore.trials.analysis.coverage import coverage_completeness, coverage_rectangle
from g500_onshore.params import load_topics
from g500_onshore.trials.bagio import BagError, BagWriter, read_trial

import trial_fixtures as tf

A = tf.AMP


def test_closed_form_indicators_and_joystick_exclusion(tmp_path: Path) -> None:
    p = tmp_path / "sine.bag"
    tf.write_sine_bag(p)
    r = analyse_trial(read_trial(p))
    # e(t) = A sin(wt) sampled uniformly over 8 whole periods (joystick part with e = 5 m excluded)
    assert r["basis"] == "navigation"
    assert r["samples"] == int(tf.T_TRACK * tf.NAV_HZ)
    assert r["rmse"] == pytest.approx(A / math.sqrt(2), rel=1e-9)
    assert r["sd"] == pytest.approx(A / math.sqrt(2), rel=1e-9)
    assert r["mae"] == pytest.approx(2 * A / math.pi, rel=2e-3)
    assert r["max_abs"] == pytest.approx(A, rel=1e-9)
    assert r["nav_rmse"] == r["rmse"] and "truth_rmse" not in r
    assert len(r["joystick_intervals"]) == 1
    a, b = r["joystick_intervals"][0]
    assert a == pytest.approx(tf.T_TRACK, abs=0.11) and b == pytest.approx(tf.T_TRACK + tf.T_JOY, abs=0.2)
    assert r["nav_rate_hz"] == pytest.approx(tf.NAV_HZ, rel=1e-3)
    assert r["nav_gaps_over"] == 0 and r["nav_out_of_order"] == 0
    assert r["depth_rmse"] == 0.0 and r["saturation_share"] == 0.0
    assert not r["completed"]


def test_ground_truth_is_the_headline_and_navigation_beside(tmp_path: Path) -> None:
    p = tmp_path / "gt.bag"
    tf.write_sine_bag(p, ground_truth=True, nav_offset=0.1, joystick=False)
    m = metrics(analyse_trial(read_trial(p)))
    assert m["basis"] == "ground_truth"
    assert m["rmse"] == pytest.approx(A / math.sqrt(2), rel=1e-9) and m["truth_rmse"] == m["rmse"]
    # navigation offset by a constant c: RMSE^2 = A^2/2 + c^2, SD unchanged
    assert m["nav_rmse"] == pytest.approx(math.sqrt(A * A / 2 + 0.01), rel=1e-6)
    assert m["nav_sd"] == pytest.approx(A / math.sqrt(2), rel=1e-6)
    assert m["nav_max_abs"] == pytest.approx(A + 0.1, rel=1e-9)
    json.dumps(cli_clean(m))  # JSON-ready


def cli_clean(m: dict) -> dict:
    import io
    import sys

    buf, old = io.StringIO(), sys.stdout
    sys.stdout = buf
    try:
        cli.emit_json(m)
    finally:
        sys.stdout = old
    return json.loads(buf.getvalue())


def _plain_vehicle_bag(p: Path, wps: list, joystick_from: float | None = None) -> None:
    """Like `rosbag record` on a vehicle: navigation and setpoints only, no progress, no path."""
    topics = load_topics()
    with BagWriter(p) as w:
        t = 0.0
        for i in range(1600):
            t = i / 20.0
            e = A * math.sin(2 * math.pi * t / 10.0)
            w.nav(t, NavSample(stamp=t, north=0.5 * t, east=e, depth=4.0, yaw=0.0, latitude=41.0, longitude=3.0),
                  topic=topics.navigation)
            if i % 2 == 0:
                joy = joystick_from is not None and t >= joystick_from
                w.setpoints(t, Command(t, (-0.3, -0.3, 0.0, 0.0, 0.0), "open_loop" if joy else "girona500/base_link",
                                       "x"))


def test_plain_rosbag_record_replays_legs_from_the_mission(tmp_path: Path) -> None:
    p = tmp_path / "plain.bag"
    _plain_vehicle_bag(p, [], joystick_from=40.0)
    mission = parse_mission({"waypoints": [[0, 0, 4], [100, 0, 4]], "acceptance_radius": 1.0})
    d = read_trial(p)
    with pytest.raises(BagError, match="--mission"):
        analyse_trial(d)
    r = analyse_trial(d, mission)
    assert r["leg_source"].startswith("replay")
    assert r["samples"] == 800                   # 0..40 s under autonomy, then joystick
    assert r["rmse"] == pytest.approx(A / math.sqrt(2), rel=1e-9)
    assert r["joystick_intervals"][0][0] == pytest.approx(40.0)


def test_debian_rosbag_bag_analyses(tmp_path: Path) -> None:
    rosbag = pytest.importorskip("rosbag")
    import rospy
    from std_msgs.msg import String

    NavSts = interfaces.rospy_class("NavSts")
    topics = load_topics()
    p = tmp_path / "deb.bag"
    b = rosbag.Bag(str(p), "w")
    try:
        for i in range(1600):
            t = 50.0 + i / 20.0
            m = NavSts()
            m.header.stamp = rospy.Time.from_sec(t)
            m.position.north, m.position.east, m.position.depth = 0.5 * (t - 50), A * math.sin(2 * math.pi * (t - 50) / 10), 4.0
            m.global_position.latitude, m.global_position.longitude = 41.0, 3.0
            b.write(topics.navigation, m, rospy.Time.from_sec(t))
            if i % 2 == 0:
                b.write(topics.mission_progress, String(data=json.dumps(tf.progress_record(t))), rospy.Time.from_sec(t))
    finally:
        b.close()
    r = analyse_trial(read_trial(p))
    assert r["samples"] == 1600 and r["rmse"] == pytest.approx(A / math.sqrt(2), rel=1e-6)


def test_turning_counts_by_default_and_tracking_only_beside(tmp_path: Path) -> None:
    p = tmp_path / "turn.bag"
    with BagWriter(p) as w:
        for i in range(400):
            t = i / 20.0
            turning = t >= 10.0
            e = 1.0 if turning else A * math.sin(2 * math.pi * t / 10.0)
            w.nav(t, NavSample(stamp=t, north=0.5 * t, east=e, depth=4.0, yaw=0.0, latitude=1.0, longitude=1.0))
            if i % 2 == 0:
                rec = tf.progress_record(t, phase="turning" if turning else "tracking")
                w.progress(t, rec)
    d = read_trial(p)
    r = analyse_trial(d)
    assert r["samples"] == 400 and r["tracking_samples"] == 200
    assert r["tracking_rmse"] == pytest.approx(A / math.sqrt(2), rel=1e-9)
    assert r["rmse"] == pytest.approx(math.sqrt((A * A / 2 * 200 + 200) / 400), rel=1e-9)
    assert r["waypoint_events"][0]["waypoint"] == 1 and r["waypoint_events"][0]["arrival"] == pytest.approx(10.0)
    r2 = analyse_trial(d, include_turning=False)
    assert r2["samples"] == 200


def test_coverage_rectangle_side_and_completeness() -> None:
    spec = CoverageSpec((0.0, 0.0), (40.0, 0.0), -20.0, 5.0, 4.0)
    rect = coverage_rectangle(spec)
    assert np.allclose(rect, [[0, 0], [40, 0], [40, -20], [0, -20]])   # W < 0: left of north = west
    n = np.linspace(0, 40, 801)
    # two lanes at E = -5 and -15 cover the 20 m width with R = 5
    full = coverage_completeness(spec, np.r_[n, n], np.r_[np.full_like(n, -5.0), np.full_like(n, -15.0)])
    half = coverage_completeness(spec, n, np.full_like(n, -5.0))
    assert full > 99.0 and half == pytest.approx(50.0, abs=1.5)


def test_a_crab_into_the_current_is_a_yaw_error_the_course_does_not_share(tmp_path: Path) -> None:
    """Issue 22: on a leg flown crabbed 10 deg into a cross current, the heading is off psi_d by the
    crab while the course over ground (psi + atan2(v, u)) follows it; the summary says so."""
    p = tmp_path / "crab.bag"
    crab = math.radians(-10.0)          # heading 10 deg left of the northward leg, drifting right
    with BagWriter(p) as w:
        for i in range(400):
            t = i / 20.0
            w.nav(t, NavSample(stamp=t, north=0.5 * t, east=0.0, depth=4.0, yaw=crab, u=0.5 * math.cos(crab),
                               v=-0.5 * math.sin(crab), latitude=1.0, longitude=1.0))
            if i % 2 == 0:
                w.progress(t, tf.progress_record(t))
    r = analyse_trial(read_trial(p))
    assert r["yaw_rmse_deg_tracking"] == pytest.approx(10.0, abs=1e-6)
    assert r["course_rmse_deg_tracking"] == pytest.approx(0.0, abs=1e-6)
    from g500_onshore.cli.analyse import summary_text

    text = summary_text(metrics(r))
    assert "on the legs 10.00 deg, course over ground 0.00 deg" in text and "crab" in text
