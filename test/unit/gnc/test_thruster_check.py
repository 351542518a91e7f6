"""The pre-dive thruster check (issue 20) against the headless plant: the right matrix passes,
the other matrix (the yaw row of the article's Eq. 6 vs COLA2's) is named inverted, disabled
thrusters give no response, and the joystick / lost navigation abort it."""
from __future__ import annotations

from dataclasses import replace

import pytest

from g500_onshore.gnc.thruster_check import AXES, ThrusterCheck
from g500_onshore.gnc.navigation import NavigationFilter
from g500_onshore.params import PlantParams, load_bridge, load_scenario, load_vehicle
from g500_onshore.vehicle.plant import SimulatedVehicle, plant_vehicle
from g500_onshore.vehicle.thrusters import shared_thruster_model

DT = 0.05


def flipped_yaw(v):
    """The same vehicle with the yaw row of T negated (the other Girona500 matrix)."""
    m = v.thrusters.matrix
    rows = (m[0], m[1], m[2], tuple(-x for x in m[3]))
    return replace(v, thrusters=replace(v.thrusters, matrix=rows))


def flipped_surge(v):
    """The same vehicle with the surge row of T negated (a positive setpoint pushing ahead)."""
    m = v.thrusters.matrix
    rows = (tuple(-x for x in m[0]), m[1], m[2], m[3])
    return replace(v, thrusters=replace(v.thrusters, matrix=rows))


class _Cola2Allocation:
    """body_force mode: each pulse a BodyForceReq (NORMAL, roll and pitch disabled, stamped at
    send time) that COLA2's controller merges and allocates with the VEHICLE's configuration."""

    def __init__(self) -> None:
        from g500_onshore.params import load_cola2_side
        from g500_onshore.vehicle.cola2 import Cola2Controller, vehicle_thrusters

        self.ctrl = Cola2Controller(vehicle_thrusters(load_vehicle(), load_cola2_side()))

    def __call__(self, t: float, w, x):
        from g500_onshore.vehicle.cola2 import BodyForceRequest

        self.ctrl.navigation(t, x[2], (x[4], x[5], x[6], x[7]))
        self.ctrl.request(BodyForceRequest(t, "/onshore_bridge", 10, (w[0], w[1], w[2], 0.0, 0.0, w[3]),
                                           (False, False, False, True, True, False)), t)
        return self.ctrl.step(t, True).setpoints


def fly_check(plant_params, *, thrusters_enabled: bool = True, abort_at: float | None = None,
              lose_nav_at: float | None = None, allocate=None) -> ThrusterCheck:
    """The check in setpoints mode (``allocate`` None: the bridge allocates with the configured
    matrix) or through ``allocate(t, wrench, x)`` (body_force: COLA2's); the plant (COLA2's
    0.1 s thruster lag, previous coefficients) flies with ``plant_params``."""
    model = load_vehicle()
    bridge_alloc = shared_thruster_model(model.thrusters, "priority")
    alloc = allocate or (lambda t, w, x: bridge_alloc.allocate_setpoints(w)[0])
    plant = PlantParams(coefficients="previous", thruster_time_constant=0.1)
    veh = SimulatedVehicle(plant_vehicle(plant_params, plant), plant, seed=3,
                           noise=load_scenario("harsh").navigation_noise)
    nav_filter = NavigationFilter(load_bridge().navigation)     # what the bridge reads the response from
    chk = ThrusterCheck(load_bridge().thruster_check)
    assert chk.start(0.0)[0]
    x = (0.0, 0.0, 0.0, 0.0,   # at the surface, where the check is flown
          0.0, 0.0, 0.0, 0.0)
    t = 0.0
    k = 0
    while t < chk.duration + 5.0:
        if k % 2 == 0:                                   # the bridge's 10 Hz cycle
            if abort_at is not None and t >= abort_at:
                chk.abort(t, "the operator took control with the joystick")
            if lose_nav_at is None or t < lose_nav_at:
                nav_filter.update(veh.measure(t, x), t + 0.15)    # arrives 150 ms later
            est = nav_filter.estimate(t + 0.15)
            vel = est.body_velocity if est is not None and est.healthy else None
            w = chk.step(t, vel)
            if w is None:
                if not chk.running:
                    break
            sp = alloc(t, w, x) if (w is not None and thrusters_enabled) else (0.0,) * 5
            veh.accept(t, sp)
        x = veh.step(t, x, DT)
        t += DT
        k += 1
    return chk


def test_the_right_matrix_passes_every_axis() -> None:
    chk = fly_check(load_vehicle())
    assert chk.state == "passed", chk.message
    assert chk.verdicts() == {a: "pass" for a in AXES}
    assert "passed" in chk.message


def test_the_other_matrix_is_named_inverted_in_yaw() -> None:
    chk = fly_check(flipped_yaw(load_vehicle()))
    assert chk.state == "failed"
    v = chk.verdicts()
    assert v["yaw"] == "inverted" and v["surge"] == v["sway"] == v["heave"] == "pass"
    assert "yaw inverted" in chk.message and "thrust matrix" in chk.message


def test_a_vehicle_whose_surge_pushes_ahead_is_named_inverted_in_surge() -> None:
    chk = fly_check(flipped_surge(load_vehicle()))
    v = chk.verdicts()
    assert chk.state == "failed" and v["surge"] == "inverted"
    assert v["sway"] == v["heave"] == v["yaw"] == "pass" and "surge inverted" in chk.message


def test_body_force_checks_cola2s_allocation_passes_on_its_matrix_names_the_other() -> None:
    """In body_force the pulses are requests COLA2 allocates itself: a vehicle built as COLA2's
    configuration says passes; one whose yaw is the other way round is named inverted."""
    chk = fly_check(load_vehicle(), allocate=_Cola2Allocation())
    assert chk.state == "passed", chk.message
    chk = fly_check(flipped_yaw(load_vehicle()), allocate=_Cola2Allocation())
    assert chk.state == "failed" and chk.verdicts()["yaw"] == "inverted"


def test_autonomy_is_refused_until_it_passes_or_the_operator_overrides() -> None:
    s = load_bridge().thruster_check
    assert s.required                                    # the file's default
    chk = ThrusterCheck(s)
    assert "has not passed" in chk.refusal() and "thruster_check.required: false" in chk.refusal()
    assert ThrusterCheck(replace(s, required=False)).refusal() == ""        # the operator's override
    assert fly_check(load_vehicle(), thrusters_enabled=False).refusal()      # failed: still refused
    assert fly_check(load_vehicle()).refusal() == ""


def test_disabled_thrusters_give_no_response() -> None:
    chk = fly_check(load_vehicle(), thrusters_enabled=False)
    assert chk.state == "failed"
    assert set(chk.verdicts().values()) == {"no response"}
    assert "thrusters enabled" in chk.message


def test_the_joystick_aborts_it_with_zero_wrench_after() -> None:
    chk = fly_check(load_vehicle(), abort_at=4.0)
    assert chk.state == "aborted" and "joystick" in chk.message
    assert chk.step(10.0, (0.0, 0.0, 0.0, 0.0)) is None and not chk.passed


def test_lost_navigation_aborts_it() -> None:
    chk = fly_check(load_vehicle(), lose_nav_at=6.0)
    assert chk.state == "aborted" and "navigation" in chk.message


def test_pulses_are_bounded_and_one_axis_at_a_time() -> None:
    s = load_bridge().thruster_check
    chk = ThrusterCheck(s)
    chk.start(0.0)
    seen = set()
    t = 0.0
    while chk.running:
        w = chk.step(t, (0.0, 0.0, 0.0, 0.0))
        if w is not None:
            nz = [i for i, x in enumerate(w) if x != 0.0]
            assert len(nz) <= 1
            for i in nz:
                assert abs(w[i]) <= max(s.magnitude.values())
                seen.add(i)
        t += 0.1
    assert seen == {0, 1, 2, 3}
    assert t == pytest.approx(chk.duration, abs=0.25)
    assert chk.state == "failed"        # no motion at all: no response
