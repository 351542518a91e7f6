"""Prediction over the loop delay and the robust mode's design rules (issue 11)."""
from __future__ import annotations

import math
from dataclasses import replace

import pytest

from g500_onshore.gnc.control import Controller, _Axis
from g500_onshore.gnc.prediction import LoopPredictor, PredictorSettings, predictor_settings
from g500_onshore.params import (CONFIG_DIR, ParameterError, PlantParams, load_controller, load_mission, load_scenario,
                                 load_vehicle, load_yaml, parse_controller)
from g500_onshore.sim.loop import MissionLoop, simulate_mission
from g500_onshore.vehicle.model import Girona500Model

VEH = load_vehicle()
X0 = (0.0, 0.0, 4.0, 0.3, 0.2, 0.0, 0.0, 0.0)
TAU = (120.0, -30.0, -81.35, 6.0)


def test_rollout_follows_the_model_under_the_sent_wrench() -> None:
    p = LoopPredictor(VEH, PredictorSettings(step=0.05))
    p.record(-10.0, TAU)
    x = p.rollout(0.0, X0, 1.0)
    ref = Girona500Model(VEH, surface=False).advance(X0, TAU, 1.0)
    for a, b in zip(x, ref.tolist()):
        assert a == pytest.approx(b, abs=5e-3)


def test_a_command_acts_only_after_transit_and_lag() -> None:
    p = LoopPredictor(VEH, PredictorSettings(transit=0.3, lag=0.2, step=0.05))
    p.record(-10.0, (0.0, 0.0, -81.35, 0.0))      # hover: no net heave force
    p.record(0.0, TAU)
    quiet = p.rollout(0.0, X0, 0.5)                # the new wrench is felt from t = 0.5 s
    none = LoopPredictor(VEH, PredictorSettings(step=0.05))
    none.record(-10.0, (0.0, 0.0, -81.35, 0.0))
    assert quiet == pytest.approx(none.rollout(0.0, X0, 0.5), abs=1e-12)
    assert p.wrench_at(0.49) == (0.0, 0.0, -81.35, 0.0) and p.wrench_at(0.5) == TAU
    assert p.rollout(0.0, X0, 1.5)[4] > quiet[4] + 0.05     # then the surge force accelerates it


def test_observer_learns_a_constant_disturbance() -> None:
    """The plant is pushed by a constant force the model does not know: the estimate converges to it."""
    s = PredictorSettings(step=0.05, observer_time_constant=1.0)
    p = LoopPredictor(VEH, s)
    p.record(-1.0, (0.0, 0.0, -VEH.net_buoyancy, 0.0))
    model = Girona500Model(VEH, surface=False)
    push = (40.0, 0.0, 0.0, 0.0)                    # yaw 0: body X = North
    x = (0.0, 0.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    tau = (push[0], 0.0, -VEH.net_buoyancy, 0.0)
    for k in range(400):                            # 20 s of fixes at 20 Hz
        p.on_fix(0.05 * k, x)
        x = tuple(model.step_tuple(x, tau, 0.05))
    assert p.disturbance[0] == pytest.approx(40.0, rel=0.05)
    assert abs(p.disturbance[1]) < 1.0 and abs(p.disturbance[2]) < 1.0


def test_predictor_settings_come_from_config_and_name_bad_keys() -> None:
    c = load_controller(mode="pathframe")
    s, auto = predictor_settings(c)
    assert auto and s.lag == c.pathframe.prediction.lag
    with pytest.raises(ParameterError) as exc:
        load_controller(mode="pathframe", overrides={"modes.pathframe.prediction.lag": -1})
    assert exc.value.name == "controller.modes.pathframe.prediction.lag"


def test_robust_mode_settings_have_no_defaults_in_code() -> None:
    data = load_yaml(CONFIG_DIR / "controller.yaml", "controller")
    del data["modes"]["pathframe"]["cruise_speed"]
    with pytest.raises(ParameterError) as exc:
        parse_controller(data, mode="pathframe")
    assert exc.value.name == "controller.modes.pathframe.cruise_speed"
    c = load_controller(mode="pathframe")
    assert Controller(c, VEH).cruise == c.pathframe.cruise_speed


def test_bandwidth_falls_with_the_loop_delay() -> None:
    ctl = Controller(load_controller(mode="pathframe"), VEH)
    ph, w0 = ctl.phase, ctl.w0["yaw"]
    gains = []
    for delay in (0.0, 0.4, 1.2):
        ctl._schedule(delay)
        w = w0 / (1.0 + w0 * delay / ph)
        assert ctl.ax_yaw.kd == pytest.approx(2.0 * ctl.ax_yaw.zeta * ctl.inertia[3] * w)
        gains.append(ctl.ax_yaw.kd)
    assert gains[0] > gains[1] > gains[2]
    # Table 3's yaw K_D / I on the previous plant is 6.7 rad/s; at a 0.4 s loop delay the
    # robust mode's is well below it
    prev = load_vehicle(coefficients="coefficients_previous.yaml")
    i_prev = prev.inertia_z - prev.coefficients.N_rdot
    assert 271.85 / i_prev == pytest.approx(6.68, abs=0.01)
    ctl._schedule(0.4)
    assert ctl.ax_yaw.kd / i_prev < 0.6 * 271.85 / i_prev


def test_anti_windup_never_pushes_further_into_saturation() -> None:
    a = _Axis(100.0, 1.0, 4.0, 1e9)
    a.tune(0.5)
    a.update(1.0, 0.0, 0.1, False)                 # positive error, positive output
    i0 = a.integral
    for _ in range(100):                            # saturated for 10 s with the same error
        a.update(1.0, 0.0, 0.1, True)
    assert a.integral == i0
    a.update(-1.0, 0.0, 0.1, True)                  # an error that pulls back: it integrates
    assert a.integral < i0


def test_heave_and_yaw_integrators_hold_only_when_their_own_part_is_cut() -> None:
    # the priority allocation keeps heave and yaw whole: a saturated sway thruster must not
    # freeze the yaw integral at a stale value (it then cancelled the crab into a cross
    # current on perturbed plant 1, docs/robustness.md)
    ctl = Controller(load_controller(mode="pathframe"), VEH)
    leg = ((0.0, 0.0, 4.0), (0.0, 50.0, 4.0))

    def cycle(t: float) -> None:
        ctl.update_values(t, 0.0, 0.0, 3.5, 0.0, 0.0, 0.0, 0.0, 0.0, *leg, 0.5, False)

    cycle(0.0)
    ctl.saturated, ctl.saturated_zn = True, False
    y0, z0 = ctl.ax_yaw.integral, ctl.ax_down.integral
    cycle(0.1)
    cycle(0.2)
    assert ctl.ax_yaw.integral > y0 and ctl.ax_down.integral > z0
    ctl.saturated_zn = True                       # heave/yaw cut too: push no further
    y1, z1 = ctl.ax_yaw.integral, ctl.ax_down.integral
    cycle(0.3)
    assert ctl.ax_yaw.integral == y1 and ctl.ax_down.integral == z1


def test_the_cycle_flags_heave_yaw_saturation_only_when_they_alone_exceed_the_thrusters() -> None:
    from g500_onshore.gnc.cycle import ControlCycle
    from g500_onshore.params import load_bridge
    from g500_onshore.records import NavSample

    c = ControlCycle(vehicle=VEH, controller=load_controller(mode="pathframe"), mission=load_mission(),
                     settings=load_bridge())
    for k in range(21):
        t = 0.05 * k
        c.on_navigation(NavSample(stamp=t, north=1e-3 * math.sin(7.0 * t), east=0.0, depth=4.0, yaw=0.0, u=0.0,
                                  latitude=41.77, longitude=3.03, origin_latitude=41.77, origin_longitude=3.03), t)
    flags = []
    for t, wrench in ((1.0, (400.0, 300.0, -81.0, 5.0)), (1.1, (0.0, 0.0, -81.0, 500.0)), (1.2, (10.0, 5.0, -81.0, 1.0))):
        c.control.update_values = lambda *a, w=wrench: (w, (0.0, 0.0, 0.0), 0.0, 0.0)  # type: ignore[method-assign]
        c.step(t)
        flags.append((c.control.saturated, c.control.saturated_zn))
    assert flags == [(True, False), (True, True), (False, False)]


def test_robust_mode_holds_the_path_on_a_plant_it_was_not_tuned_on() -> None:
    m = load_mission()
    sc = load_scenario("harsh", {"plant.coefficients": "previous", "plant.thruster_time_constant": 0.2,
                                 "plant.thrust_scale": 0.85, "link.delay": 0.3, "link.loss": 0.3,
                                 "current.speed": 0.2, "current.direction_deg": 90.0})
    assert sc.plant == PlantParams("previous", 0.2, 0.85)
    robust = simulate_mission(m, sc).summary
    paper = simulate_mission(m, replace(sc, mode="paper")).summary
    assert robust["completed"] and robust["rmse"] <= 0.15 and robust["depth_rmse"] <= 0.2
    assert robust["rmse"] < 0.5 * paper["rmse"]


def test_the_cycle_measures_the_fix_age_and_predicts_with_it() -> None:
    m = load_mission()
    sc = load_scenario("harsh", {"link.delay": 0.3, "link.jitter": 0.0})
    loop = MissionLoop(m, sc).run(20.0)
    assert loop.cycle.fix_age == pytest.approx(0.3, abs=0.03)
    assert loop.cycle.predictor.transit == pytest.approx(loop.cycle.fix_age)
    assert loop.cycle.control.loop_delay > 0.6


def test_load_scenario_validates_dotted_keys() -> None:
    sc = load_scenario("harsh", {"link.delay": 0.5, "seed": 3})
    assert sc.link.delay == 0.5 and sc.seed == 3 and sc.current_speed == 0.2
    with pytest.raises(ParameterError) as exc:
        load_scenario("harsh", {"plant.thrust_scale": 0.0})
    assert exc.value.name == "scenario.plant.thrust_scale"
    assert math.isfinite(sc.max_time)
