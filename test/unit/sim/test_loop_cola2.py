"""The headless loop against the COLA2 vehicle side (SPEC 12, issue 20)."""
from __future__ import annotations

import pytest

from g500_onshore.params import ParameterError, load_mission, load_scenario
from g500_onshore.sim.loop import MissionLoop, simulate_mission


@pytest.fixture(scope="module")
def mission():
    return load_mission()


def fly(mission, scenario="harsh", **overrides):
    return simulate_mission(mission, load_scenario(scenario, overrides)).summary


@pytest.fixture(scope="module")
def harsh_cola2_plant(mission):
    return fly(mission, **{"plant.model": "cola2_girona500"})


def test_cola2_side_is_the_default_and_the_bridge_is_in_charge(harsh_cola2_plant):
    s = harsh_cola2_plant
    assert s["vehicle_side"] == "cola2" and s["completed"]
    assert s["rmse"] <= 0.10                                   # issue 20 bar on COLA2's model
    assert s["bridge_share"] >= 0.95
    assert s["recovery_actions"] == [] and s["captain"] == "IDLE"
    # COLA2's controller co-published all along, and the selector dropped it for the bridge's
    assert s["selector"]["dropped"]["girona500/base_link"] > 1000
    assert s["selector"]["passed"]["girona500/onshore/safety"] > 1000
    assert s["heartbeat"]["answered"] > 0.8 * s["heartbeat"]["sent"]


def test_passive_vehicle_still_available(mission):
    s = fly(mission, vehicle_side="passive")
    assert s["vehicle_side"] == "passive" and s["completed"] and "bridge_share" not in s


def test_bad_vehicle_side_names_the_key():
    with pytest.raises(ParameterError, match="scenario.vehicle_side"):
        load_scenario("harsh", {"vehicle_side": "cola3"})


def test_a_stream_framed_like_cola2s_controller_alternates_with_it(mission):
    from g500_onshore.params import load_bridge

    bridge = load_bridge(overrides={"arbiter.frame_ids.autonomy": "girona500/base_link"})
    s = simulate_mission(mission, load_scenario("harsh", {"plant.model": "cola2_girona500", "max_time": 120.0}),
                         bridge=bridge).summary
    assert s["bridge_share"] < 0.7                              # turn about, message by message


def test_plant_with_the_other_matrix_cannot_fly_the_mission(mission):
    s = fly(mission, **{"plant.thrust_matrix": "article", "max_time": 300.0})
    assert not s["completed"]


def test_an_unhealthy_bridge_lets_the_heartbeat_rule_act(mission):
    """No navigation reaches shore after 5 s: the bridge stops answering, the vehicle aborts
    and surfaces 60 s after the last answer."""
    loop = MissionLoop(mission, load_scenario("paper", {"max_time": 70.0}))
    loop.run(tamper=lambda sample, t: sample if t < 5.0 else None)
    s = loop.summary()
    (t, level, text), = s["recovery_actions"]
    assert level == 3 and text == "Missing teleoperation link" and 65.0 < t < 66.5


def test_emergency_surface_surfaces_the_vehicle(mission):
    loop = MissionLoop(mission, load_scenario("paper", {"max_time": 120.0,
                                                        "safety_events": [{"t": 60.0, "level": 4, "text": "leak"}]}))
    loop.run()
    s = loop.summary()
    assert s["recovery_actions"] == [[60.0, 4, "leak"]] and not s["completed"]
    assert loop.x[2] < 0.2                                      # on the surface


def test_downlink_outage_hands_the_thrusters_to_the_vehicles_controller(mission):
    """The bridge's setpoints stop arriving: 1 s after the last one (the selector's window),
    COLA2's controller output passes (its zero-velocity hold below 1 m); the bridge's take over
    again at its first message after the outage."""
    from g500_onshore.params import LinkParams

    start, dur = 40.0, 5.0
    loop = MissionLoop(mission, load_scenario("paper", {"max_time": start + dur + 3.0}),
                       downlink=LinkParams(outages=((start, dur),)))
    frames, arrivals = [], []
    loop.run(on_step=lambda lp, t: frames.append((t, lp.side.selector.frame_in_force(t))),
             on_arrival=lambda t, sent, sp: arrivals.append(t))
    bridge = "girona500/onshore/safety"
    last_arrival = max(t for t in arrivals if t < start + dur)
    took = next(t for t, f in frames if t > last_arrival and f == "girona500/base_link")
    assert 1.0 - 1e-6 <= took - last_arrival <= 1.0 + 0.1 + 1e-6     # the 1 s window, then the next cycle
    back = next(t for t, f in frames if t >= start + dur and f == bridge)
    assert back - (start + dur) <= 0.1 + 1e-9
    assert loop.side.controller.wins["controller/zero_velocity_hold"] > 0


@pytest.fixture(scope="module")
def harsh_body_force(mission):
    loop = MissionLoop(mission, load_scenario("harsh", {"plant.model": "cola2_girona500"}), output_mode="body_force")
    loop.run()
    return loop.summary()


def test_body_force_mode_flies_the_mission_through_cola2s_controller(harsh_body_force):
    """Issue 20's bar in body_force mode, headless: COLA2's model, the harsh link, the requests
    merged and allocated by the vehicle's controller."""
    s = harsh_body_force
    assert s["output_mode"] == "body_force" and s["completed"]
    assert s["rmse"] <= 0.10 and s["recovery_actions"] == []
    assert s["bridge_share"] >= 0.95                            # the merged request was ours
    assert s["controller_wins"]["/onshore_bridge"] > 1500
    assert s["body_force"]["transit_p90"] < load_bridge_output().body_force.max_transit
    assert s["selector"]["passed"].get("girona500/onshore/safety", 0) == 0     # no setpoints of ours


def load_bridge_output():
    from g500_onshore.params import load_bridge

    return load_bridge().output


def test_body_force_needs_the_cola2_side_and_a_known_mode(mission):
    with pytest.raises(ParameterError, match="output_mode"):
        MissionLoop(mission, load_scenario("harsh", {"vehicle_side": "passive"}), output_mode="body_force")
    with pytest.raises(ParameterError, match="output_mode"):
        MissionLoop(mission, load_scenario("harsh"), output_mode="wrench")


def test_body_force_emergency_surface_takes_the_thrusters_within_1_5_s_and_keeps_them(mission):
    t_ev = 40.5
    loop = MissionLoop(mission, load_scenario("harsh", {"plant.model": "cola2_girona500", "max_time": 60.0,
                                                        "safety_events": [{"t": t_ev, "level": 4, "text": "leak"}]}),
                       output_mode="body_force")
    frames = []
    loop.run(on_step=lambda lp, t: frames.append((t, lp.side.selector.frame_in_force(t))))
    after = [(t, f) for t, f in frames if t >= t_ev]
    took = next(t for t, f in after if f == "safety")
    assert took - t_ev <= 1.5
    assert all(f == "safety" for t, f in after if t >= took)        # for as long as it lasts
    assert loop.cycle.arbiter.vehicle_safety and "EMERGENCY_SURFACE" in loop.cycle.arbiter.recovery_text
    assert not loop.cycle.resume(60.0)[0]                            # no resume while it stands


def test_a_lossy_link_does_not_end_the_mission_through_the_safety_status_rule(mission):
    """The robustness grid's 30 % loss: the vehicle's 1 Hz supervisor status is lost four in a
    row often enough that the old 4.5 s freshness latch ended this mission at t = 138.6 s
    (seed 2); with config/bridge.yaml's timeouts.safety_status (9.5 s: nine in a row) it
    completes. The rule itself still acts: with 4.5 s the same run latches."""
    from g500_onshore.params import load_bridge

    lossy = load_scenario("paper", {"link.loss": 0.3, "seed": 2})
    s = simulate_mission(mission, lossy).summary
    assert s["completed"], s.get("stop")
    strict = simulate_mission(mission, lossy, bridge=load_bridge(overrides={"timeouts.safety_status": 4.5})).summary
    assert not strict["completed"]
