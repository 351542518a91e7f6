"""Headless closed loop: the simulated Girona500 and the onshore control cycle, no ROS.

The loop runs exactly the pipeline the bridge runs (``gnc/cycle.py``): navigation message ->
filter -> guidance -> control -> allocation -> setpoints, with the WiFi buoy link model in
both directions and the vehicle's COLA2 setpoint watchdog. Time is simulated:

* the plant (``vehicle/model.py``, Eq. 3-11) steps at ``dt`` = 0.05 s;
* the navigator publishes at 20 Hz (``vehicle/sensors.py``), up the link to shore;
* the bridge runs its cycle at the controller rate (10 Hz), setpoints go down the link;
* the vehicle applies the newest setpoints younger than 0.3 s (``vehicle/cola2.py``).

Indicators (Table 4) are computed on the TRUE position at every navigation instant while
the autonomy tracks a leg (what the sensor actually covered), with the navigation-based
figures beside them (``nav_rmse``, ...).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..gnc.coverage import mission_waypoints
from ..gnc.cycle import ControlCycle
from ..params import BridgeSettings, load_bridge
from ..params import (ControllerParams, MissionSpec, ParameterError, ScenarioParams, VehicleParams,
                      load_controller, load_vehicle)
from ..vehicle.cola2 import SetpointWatchdog
from ..vehicle.link import LinkModel
from ..vehicle.model import DEFAULT_DT, Girona500Model
from ..vehicle.sensors import NavigationSensor
from ..vehicle.thrusters import ThrusterModel
from .indicators import depth_indicators, table4

__all__ = ["SimulationResult", "initial_state", "simulate_mission"]

NAV_RATE_HZ = 20.0


@dataclass
class SimulationResult:
    """Summary and time series of one headless run."""

    summary: dict[str, Any]
    series: dict[str, np.ndarray] = field(default_factory=dict)


def initial_state(scenario: ScenarioParams, waypoints: list[tuple[float, float, float]]) -> list[float]:
    """The vehicle's state at t = 0: the scenario's ``start``, else at rest on the first
    waypoint facing the first leg (shared by the headless loop and the ROS sim vehicle)."""
    if scenario.start is not None:
        n, e, d, yaw_deg = scenario.start
        return [n, e, d, math.radians(yaw_deg), 0.0, 0.0, 0.0, 0.0]
    (n0, e0, d0), (n1, e1, _) = waypoints[0], waypoints[1]
    return [n0, e0, d0, math.atan2(e1 - e0, n1 - n0), 0.0, 0.0, 0.0, 0.0]


def simulate_mission(
    mission: MissionSpec,
    scenario: ScenarioParams,
    *,
    vehicle: VehicleParams | None = None,
    plant: VehicleParams | None = None,
    controller: ControllerParams | None = None,
    bridge: BridgeSettings | None = None,
    recorder: Any | None = None,
    keep_series: bool = False,
) -> SimulationResult:
    """Fly ``mission`` in ``scenario``; return the summary (and series if asked).

    ``vehicle`` is the model the controller believes (its feed-forward), ``plant`` the
    simulated vehicle (default: the same). ``recorder`` (a :class:`trials.bagio.BagWriter`)
    receives what a ``rosbag record`` on shore would: navigation as received, setpoints as
    sent, mission progress, and the true state on the ground-truth topic.
    """
    vehicle = vehicle or load_vehicle()
    plant = plant or vehicle
    mode = scenario.mode
    controller = controller or load_controller(mode=mode)
    if mode is not None and controller.mode != mode:
        controller = replace(controller, mode=mode)
    bridge = bridge or load_bridge()
    waypoints = mission_waypoints(mission)
    if len(waypoints) < 2:
        raise ParameterError("mission.waypoints", "a simulated mission needs at least 2 waypoints")

    model = Girona500Model(plant, scenario.current_ned)
    thrusters = ThrusterModel(plant.thrusters)
    sensor = NavigationSensor(scenario.navigation_noise, seed=scenario.seed)
    uplink = LinkModel(scenario.link, seed=scenario.seed * 7919 + 1)
    downlink = LinkModel(scenario.link, seed=scenario.seed * 7919 + 2)
    watchdog = SetpointWatchdog()
    cycle = ControlCycle(vehicle=vehicle, controller=controller, mission=mission, settings=bridge,
                         autostart=True)

    dt = DEFAULT_DT
    nav_every = max(1, round(1.0 / (NAV_RATE_HZ * dt)))
    ctrl_every = max(1, round(1.0 / (controller.rate_hz * dt)))
    x = tuple(initial_state(scenario, waypoints))
    if not all(math.isfinite(v) for v in x):
        raise ParameterError("scenario.start", f"the initial state must be finite, got {list(x)}")
    max_steps = int(math.ceil(scenario.max_time / dt))
    step_tuple = model.step_tuple
    # Internal fast paths (the same computations without the public entry points' checks:
    # the loop's clock is a finite float, the RK4 state is checked finite by the model, and
    # the watchdog hands over only setpoints it validated).
    wrench_of = thrusters.wrench_tuple_unchecked
    measure = sensor.measure_unchecked
    up_send, up_receive = uplink.send_unchecked, uplink.receive_unchecked
    down_send, down_receive = downlink.send_unchecked, downlink.receive_unchecked
    accept, current = watchdog.accept, watchdog.current
    on_navigation, cycle_step = cycle.on_navigation, cycle.step
    atan2, sin, cos = math.atan2, math.sin, math.cos

    # Indicator samples: (t, e_true, e_nav, depth_true, depth_ref) at navigation instants.
    e_true: list[float] = []
    e_nav: list[float] = []
    depth_t: list[float] = []
    depth_err: list[float] = []
    sat_cycles = 0
    cycles = 0
    series: dict[str, list] = {k: [] for k in ("t", "north", "east", "depth", "yaw", "e", "psi_d", "segment")}
    done_at: float | None = None
    last = None
    wall0 = time.perf_counter()
    leg: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None
    leg_frame: tuple[float, float, float, float, float] | None = None   # (n0, e0, d1, sin chi, cos chi)
    tracking = False
    if recorder is not None:
        recorder.path(0.0, waypoints)
        recorder.mission(0.0, mission)
    sp_last: tuple[float, ...] | None = None
    tau: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)

    for k in range(max_steps + 1):
        t = k * dt
        # --- vehicle side: navigator publishes, thrusters act ---------------------------
        if k % nav_every == 0:
            meas = measure(t, x)
            up_send(t, meas)
            if recorder is not None:
                recorder.ground_truth(t, sensor.truth(t, x))
            if tracking:
                n0, e0, d1, s, c = leg_frame  # type: ignore[misc]
                e_true.append(-(x[0] - n0) * s + (x[1] - e0) * c)            # Eq. 16, true position
                e_nav.append(-(meas.north - n0) * s + (meas.east - e0) * c)  # Eq. 16, navigation
                depth_t.append(t)
                depth_err.append(x[2] - d1)
        for item in down_receive(t):
            accept(t, item)
        # --- shore side: the bridge's control cycle ---------------------------------------
        for sample in up_receive(t):
            on_navigation(sample, t)
            if recorder is not None:
                recorder.nav(t, sample)
        if k % ctrl_every == 0:
            last = cycle_step(t)
            cycles += 1
            cmd = last.command
            sat_cycles += bool(cmd.saturated)
            down_send(t, cmd.setpoints)
            if recorder is not None:
                recorder.setpoints(t, cmd)
                recorder.progress(t, last.progress)
                recorder.float64("cross_track_error", t, last.cross_track)
                recorder.float64("desired_yaw", t, last.psi_d)
            g = last.guidance
            tracking = g is not None and last.progress.source == "autonomy" and g.phase != "done"
            new_leg = (g.start, g.target) if g is not None else None
            if new_leg != leg:
                leg = new_leg
                if leg is not None:
                    (n0, e0, _), (n1, e1, d1) = leg
                    chi = atan2(e1 - e0, n1 - n0)
                    leg_frame = (n0, e0, d1, sin(chi), cos(chi))
            if keep_series:
                series["t"].append(t)
                series["north"].append(x[0]); series["east"].append(x[1]); series["depth"].append(x[2])
                series["yaw"].append(x[3]); series["e"].append(last.cross_track)
                series["psi_d"].append(last.psi_d); series["segment"].append(g.segment if g else -1)
            if g is not None and g.phase == "done" and done_at is None:
                done_at = t
                break
        # --- plant ------------------------------------------------------------------------
        sp = current(t)
        if sp is not sp_last:          # setpoints change at 10 Hz at most: allocate once
            sp_last, tau = sp, wrench_of(sp)
        x = step_tuple(x, tau, dt)
    wall = time.perf_counter() - wall0

    sim_time = done_at if done_at is not None else max_steps * dt
    summary: dict[str, Any] = {
        "scenario": scenario.name,
        "mode": controller.mode,
        "completed": done_at is not None,
        "mission_time": sim_time,
        "waypoints": len(waypoints),
        "final_waypoint": last.guidance.active_waypoint if last and last.guidance else 0,
    }
    summary.update(table4(np.asarray(e_true)))
    summary.update({f"nav_{k}": v for k, v in table4(np.asarray(e_nav)).items()})
    summary.update(depth_indicators(np.asarray(depth_t), np.asarray(depth_err)))
    summary["saturation_share"] = sat_cycles / cycles if cycles else 0.0
    summary["link"] = {"uplink": uplink.stats(), "downlink": downlink.stats()}
    summary["filter"] = cycle.filter_health()
    summary["wall_time"] = wall
    summary["real_time_factor"] = sim_time / wall if wall > 0 else math.inf
    return SimulationResult(summary, {k: np.asarray(v) for k, v in series.items()} if keep_series else {})
