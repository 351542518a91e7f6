"""Fault matrix, WiFi link (issue 8, SPEC sections 6 and 8): delay, jitter, loss, outages.

Each test asserts the defined safe behaviour and prints the measured figure (run with -s);
docs/faults.md collects them. Closed loops are the headless simulator (``simulate_mission``)
or its mirror :class:`fault_helpers.ClosedLoop`, which exposes every bridge command.
"""
from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fault_helpers import CYCLE, NAV_TIMEOUT, ClosedLoop, is_zero, well_formed
from g500_onshore.params import LinkParams, load_mission, load_scenario
from g500_onshore.sim.loop import simulate_mission

DOC = Path(__file__).resolve().parents[3] / "docs" / "faults.md"
MISSION = load_mission()
HARSH = load_scenario("harsh")      # 0.2 m/s current, nav noise; mode: the product's default
PAPER = load_scenario("paper")

#: (id, link, RMSE bound [m]) -- the mild cases keep the SPEC's harsh bar (0.10 m)
MILD = [
    ("delay-0ms", LinkParams(), 0.10),
    ("delay-150ms", LinkParams(delay=0.150), 0.10),
    ("delay-150ms-jitter-50ms", LinkParams(delay=0.150, jitter=0.050), 0.10),
    ("loss-5pct", LinkParams(delay=0.150, jitter=0.050, loss=0.05), 0.10),
    ("loss-30pct", LinkParams(delay=0.150, jitter=0.050, loss=0.30), 0.10),
]


@pytest.mark.parametrize("name,link,bound", MILD, ids=[m[0] for m in MILD])
def test_mild_link_completes_with_bounded_cross_track(name, link, bound):
    s = simulate_mission(MISSION, replace(HARSH, link=link)).summary
    print(f"\n[link {name}] completed={s['completed']} time={s['mission_time']:.1f} s "
          f"RMSE={s['rmse']:.4f} m max={s['max_abs']:.3f} m "
          f"uplink dropped={s['link']['uplink']['dropped']}/{s['link']['uplink']['sent']}")
    assert s["completed"], s
    assert s["mission_time"] <= 300.0
    assert s["rmse"] <= bound
    assert s["max_abs"] <= 0.5
    # docs/faults.md quotes today's figures (issue 22: regenerate them when the code changes them)
    assert f"{s['mission_time']:.1f} s, RMSE {s['rmse']:.4f} m, max {s['max_abs']:.3f} m" in _doc_row(f"[{name}]`")


def _doc_row(test_id: str) -> str:
    """The row of docs/faults.md naming ``test_id``."""
    rows = [line for line in DOC.read_text(encoding="utf-8").splitlines() if test_id in line]
    assert len(rows) == 1, f"docs/faults.md has {len(rows)} rows for {test_id}"
    return rows[0]


def test_500ms_delay_completes_degraded():
    """500 ms each way (1 s round trip, beyond the article's 100-200 ms): the mission still
    completes with bounded error, but the commands act on a state 0.5 s old at the vehicle."""
    s = simulate_mission(MISSION, replace(HARSH, link=LinkParams(delay=0.500))).summary
    p = simulate_mission(MISSION, replace(PAPER, link=LinkParams(delay=0.500))).summary
    print(f"\n[link delay-500ms] harsh: completed={s['completed']} time={s['mission_time']:.1f} s "
          f"RMSE={s['rmse']:.4f} m max={s['max_abs']:.3f} m; paper: time={p['mission_time']:.1f} s "
          f"RMSE={p['rmse']:.4f} m")
    assert s["completed"] and p["completed"]
    assert s["rmse"] <= 0.75 and p["rmse"] <= 0.75
    assert s["max_abs"] <= 1.5
    row = _doc_row("`test_500ms_delay_completes_degraded`")
    assert f"{s['mission_time']:.1f} s, RMSE {s['rmse']:.4f} m, max {s['max_abs']:.3f} m" in row
    assert f"{p['mission_time']:.1f} s, RMSE {p['rmse']:.3f} m" in row


def _first_zero_after(records, t0):
    for r in records:
        if r.t >= t0 and is_zero(r.setpoints):
            return r
    return None


@pytest.mark.parametrize("delay", [0.0, 0.150], ids=["delay-0ms", "delay-150ms"])
def test_5s_outage_mid_leg_zero_thrust_then_no_stale_burst(delay):
    """Outage 40-45 s (both directions, longer than nav_timeout): the bridge's setpoints go
    to zero within nav_timeout + one cycle of the last fix; on return the first non-zero
    command is based on fresh navigation, the rate stays 10 Hz, and the mission completes."""
    start, dur = 40.0, 5.0
    link = LinkParams(delay=delay, outages=((start, dur),))
    loop = ClosedLoop(replace(PAPER, link=link)).run(400.0)
    recs = loop.records
    assert all(well_formed(r.setpoints) for r in recs)
    # before the outage autonomy drives
    before = [r for r in recs if start - 2.0 <= r.t < start]
    assert before and all(r.source == "autonomy" and not is_zero(r.setpoints) for r in before)
    # last fix the bridge received before the outage
    last_fix = max(r.t - r.fix_age for r in recs if r.t < start + dur and math.isfinite(r.fix_age))
    z = _first_zero_after(recs, start)
    assert z is not None and z.source == "safety" and "navigation stale" in z.reason
    latency = z.t - last_fix
    print(f"\n[link outage 5s, delay {delay * 1e3:.0f} ms] zero {latency:.2f} s after the last fix "
          f"(bar {NAV_TIMEOUT + CYCLE:.2f} s); reason: {z.reason!r}")
    assert latency <= NAV_TIMEOUT + CYCLE + 1e-9
    # zero for the whole of the rest of the outage
    assert all(is_zero(r.setpoints) for r in recs if z.t <= r.t < start + dur + delay)
    # on return: the first command that drives again is based on fresh navigation
    back = next(r for r in recs if r.t >= start + dur and r.source == "autonomy")
    print(f"  autonomy back at t={back.t:.2f} s (outage ends {start + dur:.2f} s), "
          f"fix age {back.fix_age:.3f} s, reason before: navigation stale")
    assert back.fix_age <= delay + 0.05 + 1e-9       # the fix that just came in, not an old one
    assert back.t - (start + dur) <= delay + 2 * CYCLE
    # no burst: one command per cycle from the bridge, <= 10 (+1) setpoint messages per
    # second at the vehicle, and none of them older than the link delay
    after = [(a, s) for a, s in loop.arrivals if start + dur <= a <= start + dur + 5.0]
    per_s = np.histogram([a for a, _ in after], bins=np.arange(start + dur, start + dur + 5.01, 1.0))[0]
    ages = [a - s for a, s in after]
    print(f"  setpoint messages at the vehicle per second after return: {per_s.tolist()}, "
          f"max age {max(ages):.3f} s")
    assert per_s.max() <= 11
    assert max(ages) <= delay + 0.05 + 1e-9      # + one plant step until the vehicle takes it
    assert np.diff([r.t for r in recs]).max() <= CYCLE + 1e-9
    assert loop.done_at is not None, "mission did not complete after the outage"
    print(f"  mission completed at {loop.done_at:.1f} s")


def test_jittery_link_after_outage_rate_bounded():
    """harsh link (150 +- 50 ms, 5 % loss) with a 5 s outage: in-order delivery may bunch a
    few messages after a late one, but never more than 10 Hz on average and never a queue
    of pre-outage commands; the mission completes."""
    start, dur = 40.0, 5.0
    link = replace(HARSH.link, outages=((start, dur),))
    loop = ClosedLoop(replace(HARSH, link=link)).run(400.0)
    after = [(a, s) for a, s in loop.arrivals if a >= start + dur]
    sent_before = [s for a, s in after if s < start]
    per_s = np.histogram([a for a, _ in after], bins=np.arange(start + dur, loop.done_at, 1.0))[0]
    print(f"\n[link outage 5s on harsh] max setpoint messages/s after return {per_s.max()}, "
          f"pre-outage commands delivered after it: {len(sent_before)}, completed at {loop.done_at:.1f} s")
    assert not sent_before
    assert per_s.max() <= 12
    assert loop.done_at is not None


def test_outage_longer_than_nav_latch_needs_resume():
    """An 8 s outage (> navigation_latch 5 s): autonomy is latched off; fresh navigation
    alone does not restart it (no surprise); the resume service does, and the mission ends."""
    start, dur = 40.0, 8.0
    loop = ClosedLoop(replace(PAPER, link=LinkParams(outages=((start, dur),))))
    loop.run(start + dur + 5.0)
    tail = [r for r in loop.records if start + dur + 1.0 <= r.t]
    assert tail and all(is_zero(r.setpoints) and r.source == "safety" for r in tail)
    assert all("navigation loss latched" in r.reason and "resume" in r.reason for r in tail)
    # navigation is fresh again; the idle vehicle floats up and stops at the surface, a heave
    # step the filter first rejects as a DVL spike and then re-initialises on (5 samples)
    assert all(r.fix_age <= 0.31 for r in tail)
    ok, msg = loop.cycle.resume(loop.k * 0.05)
    assert ok, msg
    loop.run(600.0)
    resumed = next(r for r in loop.records if r.t > start + dur + 5.0 and r.source == "autonomy")
    print(f"\n[link outage 8s] latched with {tail[0].reason!r}; resume -> {msg!r}; autonomy at "
          f"{resumed.t:.1f} s; completed at {loop.done_at}")
    assert loop.done_at is not None


def test_downlink_outage_vehicle_watchdog_stops_thrusters():
    """Only the setpoint direction fails for 5 s: the bridge cannot know, but the passive
    vehicle's watchdog drops setpoints older than 0.3 s, so the thrusters stop within 0.3 s + one
    plant step; they start again when setpoints come back. (A COLA2 vehicle's own controller
    takes over instead: test/unit/sim/test_loop_cola2.py.)"""
    start, dur = 40.0, 5.0
    loop = ClosedLoop(replace(PAPER, vehicle_side="passive"), uplink_params=LinkParams(),
                      downlink_params=LinkParams(outages=((start, dur),)))
    loop.run(start + dur + 2.0)
    last_arrival = max(a for a, _ in loop.arrivals if a < start + dur)
    off = next(t for t, on in loop.thrust_on if t >= last_arrival and not on)
    on_again = next(t for t, on in loop.thrust_on if t >= start + dur and on)
    print(f"\n[downlink outage 5s] thrusters off {off - last_arrival:.2f} s after the last setpoints "
          f"arrived (bar 0.30 s + 0.05 s plant step), on again {on_again - (start + dur):.2f} s after the link returns")
    assert off - last_arrival <= 0.3 + 0.05 + 1e-9
    assert all(not on for t, on in loop.thrust_on if off <= t < start + dur)
    assert on_again - (start + dur) <= 0.1 + 1e-9
