"""The live summary of ``g500 monitor`` (trials/monitor.py), fed synthetic streams."""
from __future__ import annotations

import math

import pytest

from g500_onshore.trials.monitor import LiveMonitor, mission_fraction, render


def _progress(t, k=2, n=4, driver="autonomy", reason="", saturated=False, along=5.0):
    return {"t": t, "active_waypoint": k, "n_waypoints": n, "phase": "tracking", "source": driver,
            "mode": driver, "reason": reason, "cross_track": 0.12, "start": [0.0, 0.0, 4.0],
            "target": [10.0, 0.0, 4.0], "along_track": along, "saturated": saturated}


def test_rates_age_waypoint_and_errors() -> None:
    m = LiveMonitor(window=10.0)
    for k in range(400):                      # 20 s of a 20 Hz navigator, fixes 0.15 s old on arrival
        t = 0.05 * k
        m.on_navigation(t + 0.15, t)
    for k in range(200):
        t = 0.1 * k
        m.on_setpoints(t)
        m.on_progress(t, _progress(t, saturated=(k % 4 == 0)))
    m.on_estimate(19.9, 4.3)
    s = m.summary(20.15)
    assert s.nav_rate == pytest.approx(20.0, rel=0.02)
    assert s.setpoint_rate == pytest.approx(10.0, rel=0.02)
    assert s.nav_age == pytest.approx(0.2, abs=1e-9)
    assert s.link_loss == 0.0
    assert (s.waypoint, s.n_waypoints, s.driver) == (3, 4, "autonomy")   # 1-based, as the operator counts
    assert s.cross_track == 0.12 and s.depth_error == pytest.approx(0.3)
    assert s.saturation == pytest.approx(0.25, abs=0.02)
    assert s.elapsed == pytest.approx(19.9) and s.eta is not None and s.eta > 0


def test_link_loss_from_missing_stamps() -> None:
    m = LiveMonitor(window=100.0)
    kept = [k for k in range(1000) if k % 10 != 3]          # 10 % of the fixes lost
    for k in kept:
        m.on_navigation(0.05 * k + 0.1, 0.05 * k)
    assert m.summary(50.0).link_loss == pytest.approx(0.10, abs=0.005)


def test_safety_reason_kept_and_nothing_before_data() -> None:
    m = LiveMonitor()
    s0 = m.summary(1.0)
    assert s0.driver is None and s0.nav_rate is None and s0.link_loss is None and s0.waypoint is None
    assert "--" in render(s0)
    m.on_progress(5.0, _progress(5.0, driver="safety", reason="safety: navigation stale (1.20 s > 1 s)"))
    m.on_progress(6.0, _progress(6.0))
    s = m.summary(6.0)
    assert s.safety_reason == "safety: navigation stale (1.20 s > 1 s)" and s.safety_at == 5.0
    assert s.driver == "autonomy"
    text = render(s)
    assert "navigation stale" in text and "3/4" in text


def test_fraction() -> None:
    assert mission_fraction({"phase": "done"}) == 1.0
    assert mission_fraction({"active_waypoint": 1, "n_waypoints": 3, "start": [0, 0], "target": [10, 0],
                             "along_track": 5.0}) == pytest.approx(0.25)
    assert mission_fraction({"active_waypoint": "x"}) == 0.0
    with pytest.raises(ValueError):
        LiveMonitor(window=0.0)
    m = LiveMonitor()
    m.on_navigation(math.nan, 1.0)
    m.on_estimate(1.0, math.inf)
    assert m.summary(2.0).nav_rate is None


def test_cola2_vehicle_line_output_mode_heartbeat_captain_recovery() -> None:
    m = LiveMonitor()
    m.on_progress(1.0, dict(_progress(1.0), output_mode="body_force", heartbeat_age=0.4, captain="IDLE",
                            vehicle_recovery="EMERGENCY_SURFACE (test)"))
    s = m.summary(1.0)
    assert (s.output_mode, s.heartbeat_age, s.captain) == ("body_force", 0.4, "IDLE")
    text = render(s)
    assert "output body_force" in text and "0.4 s ago" in text and "captain IDLE" in text
    assert "EMERGENCY_SURFACE" in text
    assert "vehicle:" not in render(LiveMonitor().summary(0.0))     # not shown against other vehicles
# ---------------------------------------------------------------- issue 21: the mission's own time
class _ProgressTap:
    """A recorder for the headless loop that keeps the progress records only."""

    def __init__(self) -> None:
        self.records: list[dict] = []

    def progress(self, t, p) -> None:
        self.records.append(p.as_dict())

    def __getattr__(self, name):
        return lambda *a, **k: None


@pytest.fixture(scope="module")
def harsh_progress() -> list[dict]:
    from g500_onshore import params as P
    from g500_onshore.sim.loop import simulate_mission

    tap = _ProgressTap()
    simulate_mission(P.load_mission(P.config_path("mission_harbour.yaml")), P.load_scenario("harsh"), recorder=tap)
    return tap.records


def test_monitor_started_at_60_percent_knows_the_time_left(harsh_progress) -> None:
    recs = harsh_progress
    t_done = next(r["t"] for r in recs if r["phase"] == "done")
    t0 = next(r["mission_start"] for r in recs if math.isfinite(r["mission_start"] or math.nan))
    t60 = t0 + 0.6 * (t_done - t0)
    later = [r for r in recs if t60 <= r["t"] < t_done]
    m = LiveMonitor()                                # started at 60 %: it saw nothing before
    m.on_progress(later[0]["t"], later[0])
    s = m.summary(later[0]["t"])
    left = t_done - later[0]["t"]
    assert s.elapsed == pytest.approx(later[0]["t"] - t0)
    assert s.eta == pytest.approx(left, rel=0.15), (s.eta, left)
    # and the ETA decreases as the vehicle advances (sampled every 10 s)
    etas = []
    for r in later[::100]:
        m.on_progress(r["t"], r)
        etas.append(m.summary(r["t"]).eta)
    assert all(b < a for a, b in zip(etas, etas[1:])), etas


def test_mission_start_survives_the_json_and_old_records_still_count() -> None:
    from g500_onshore.records import Progress
    from g500_onshore.trials.monitor import mission_clock

    p = Progress(t=50.0, mission_start=10.0, path_remaining=30.0, path_length=90.0, active_waypoint=1,
                 n_waypoints=3)
    back = Progress.from_json(p.to_json())
    assert (back.mission_start, back.path_remaining, back.path_length) == (10.0, 30.0, 90.0)
    assert mission_clock(back.as_dict()) == (pytest.approx(40.0), pytest.approx(20.0))
    assert mission_clock(_progress(20.0), t_first_auto=10.0)[0] == pytest.approx(10.0)


def test_strangers_from_the_diagnostics_are_shown() -> None:
    m = LiveMonitor()
    m.on_diagnostics([("g500_onshore: navigation access", {"allowed": "/girona500/navigator", "ignored /spoofer": "12"}),
                      ("g500_onshore: output topics", {"stranger /laptop": "/x", "expected /girona500/controller": "/x",
                                                       "strangers": "1"})])
    s = m.summary(1.0)
    assert s.navigation_ignored == {"/spoofer": 12}
    assert s.output_strangers == ("/laptop",) and s.output_expected == ("/girona500/controller",)
    text = render(s)
    assert "/spoofer (12)" in text and "/laptop" in text and "expected" in text
