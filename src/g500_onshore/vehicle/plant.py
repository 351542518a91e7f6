"""The simulated vehicle side, one class for every simulator (SPEC section 10).

:class:`SimulatedVehicle` is what sits on the far side of the buoy link in the headless loop
(``sim/loop.py``), in ``sim_vehicle_node`` and in the fault tests' closed loop:

    setpoints received -> the vehicle side (COLA2's selector, ``cola2/selector.py``, or the
    passive vehicle's watchdog, ``cola2/watchdog.py``) -> thruster curves (setpoint -> force,
    ``thrusters.py``) x thrust_scale -> first-order lag of each thruster's force -> wrench
    tau = T f (Eq. 5-6) -> the 4-DOF model with the *plant's* coefficients and the current
    (``model.py``, Eq. 3-11) -> the navigator's output (``sensors.py``).

Thruster lag: tau_th df/dt = f_cmd - f for each thruster, integrated exactly over a step with
f_cmd held: f(t + dt) = f_cmd + (f(t) - f_cmd) exp(-dt / tau_th). The model's RK4 step holds
the step's *mean* force, f_cmd + (f(t) - f_cmd) (tau_th / dt)(1 - exp(-dt / tau_th)), so the
impulse delivered over the step is exact. As T is linear and every thruster has the same time
constant and scale, the lag and scale act on the wrench T f exactly as on the five forces (the
lag state is kept as the wrench: 4 floats instead of 5).

The controller and the filter never see this object's coefficients: they use ``config/``'s
model. Nothing here imports ROS or reads a clock; times are passed in.
"""
from __future__ import annotations

import math
from typing import Any, Sequence

from ..params import (NavigationNoise, ParameterError, PlantParams, ScenarioParams, VehicleParams,
                      load_coefficients, resolve_plant_coefficients)
from ..records import NavSample
from dataclasses import replace

from ..params import ThrusterPolynomial
from .cola2.watchdog import SETPOINT_TIMEOUT, SetpointWatchdog
from .model import Girona500Model
from .sensors import DEFAULT_ORIGIN, NavigationSensor
from .thrusters import shared_thruster_model

__all__ = ["SimulatedVehicle", "plant_vehicle"]


def plant_vehicle(model: VehicleParams, plant: PlantParams,
                  coefficients_override: str | None = None) -> VehicleParams:
    """The plant's VehicleParams: ``model`` with ``plant.coefficients`` (or the override file,
    e.g. ``g500 simulate --coefficients FILE``), and where the plant says so (SPEC 10, 12): its
    thrusters wired with another named matrix (``plant.thrust_matrix``), its buoyancy
    (``plant.buoyancy_mass`` [kg] -> the displaced volume m_B / rho) and its thrusters'
    maximum force (``plant.max_thrust`` [N]: each curve stretched along the force axis,
    c_i' = c_i (f_max / max_thrust)^i, so that setpoint +-1 gives max_thrust both ways)."""
    src = coefficients_override if coefficients_override else plant.coefficients
    v = model.with_coefficients(resolve_plant_coefficients(src, plant.accept_flagged))
    th = v.thrusters
    if plant.thrust_matrix:
        th = th.with_configuration(plant.thrust_matrix, "scenario.plant.thrust_matrix")
    if plant.max_thrust > 0.0:
        def stretch(poly: ThrusterPolynomial) -> ThrusterPolynomial:
            k = poly.max_force / plant.max_thrust
            return ThrusterPolynomial(tuple(c * k ** i for i, c in enumerate(poly.coefficients)), plant.max_thrust)
        th = th.with_curves(stretch(th.positive), stretch(th.negative))
    if th is not v.thrusters:
        v = replace(v, thrusters=th)
    if plant.buoyancy_mass > 0.0:
        v = replace(v, volume=plant.buoyancy_mass / v.water_density)
    return v


class SimulatedVehicle:
    """The plant of one run (see the module docstring).

    ``vehicle``: Table 1 + thrusters + the plant's coefficients (see :func:`plant_vehicle`);
    ``plant``: lag and thrust scale; ``current_ned`` [m/s]; ``noise`` and ``seed`` for the
    navigator. ``accept(t, setpoints)`` takes a setpoint message received at ``t``;
    ``step(t, x, dt)`` advances the true state ``x`` by ``dt`` with the setpoints in force at
    ``t``; ``measure(t, x)`` / ``truth(t, x)`` give the navigator's output.
    """

    def __init__(self, vehicle: VehicleParams, plant: PlantParams = PlantParams(),
                 current_ned: Sequence[float] = (0.0, 0.0, 0.0), *, noise: NavigationNoise = NavigationNoise(),
                 seed: int = 1, setpoint_timeout: float = SETPOINT_TIMEOUT,
                 origin: Sequence[float] = DEFAULT_ORIGIN, seabed_depth: float = 20.0,
                 setpoint_source: Any = None) -> None:
        tc, scale = plant.thruster_time_constant, plant.thrust_scale
        if not (isinstance(tc, (int, float)) and math.isfinite(tc) and tc >= 0.0):
            raise ParameterError("plant.thruster_time_constant", f"must be finite and >= 0, got {tc!r}")
        if not (isinstance(scale, (int, float)) and math.isfinite(scale) and scale > 0.0):
            raise ParameterError("plant.thrust_scale", f"must be finite and > 0, got {scale!r}")
        self.params = plant
        self.vehicle = vehicle
        self.model = Girona500Model(vehicle, current_ned)
        self.thrusters = shared_thruster_model(vehicle.thrusters)
        self.n_thrusters = vehicle.thrusters.count
        #: what the thrusters follow: ``current(t)`` of the COLA2 selector (``setpoint_source``,
        #: fed by the vehicle side) or of the passive vehicle's 0.3 s watchdog
        self.watchdog = setpoint_source if setpoint_source is not None else SetpointWatchdog(
            setpoint_timeout, self.n_thrusters)
        self.sensor = NavigationSensor(noise, seed=seed, origin_latitude=origin[0], origin_longitude=origin[1],
                                       seabed_depth=seabed_depth)
        self.time_constant = float(tc)
        self.thrust_scale = float(scale)
        self._sp_for: tuple[float, ...] | None = None
        self._cmd: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        #: the delivered wrench (lag state) [X, Y, Z, N]
        self.wrench: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        self._lag_dt = math.nan
        self._decay = 0.0
        self._mean = 0.0

    @classmethod
    def from_scenario(cls, scenario: ScenarioParams, model: VehicleParams, *,
                      coefficients_override: str | None = None, **kw) -> "SimulatedVehicle":
        """The plant a scenario describes (``scenario.plant``, current, navigation noise, seed)."""
        return cls(plant_vehicle(model, scenario.plant, coefficients_override), scenario.plant,
                   scenario.current_ned, noise=scenario.navigation_noise, seed=scenario.seed, **kw)

    # ------------------------------------------------------------------ setpoints
    def accept(self, t: float, setpoints: Sequence[float]) -> str | None:
        """A setpoint message received at ``t`` (COLA2's rules); None, or why it was refused."""
        return self.watchdog.accept(t, setpoints)

    def setpoints(self, t: float) -> tuple[float, ...]:
        """The setpoints in force at ``t`` (zeros once the newest is stale)."""
        return self.watchdog.current(t)

    def commanded_wrench(self, t: float) -> tuple[float, float, float, float]:
        """T f of the setpoints in force at ``t``, times the thrust scale (before the lag)."""
        sp = self.watchdog.current(t)
        if sp is not self._sp_for:        # setpoints change at 10 Hz at most: convert once
            self._sp_for = sp
            w = self.thrusters.wrench_tuple_unchecked(sp)
            k = self.thrust_scale
            self._cmd = w if k == 1.0 else (w[0] * k, w[1] * k, w[2] * k, w[3] * k)
        return self._cmd

    # ------------------------------------------------------------------ dynamics
    def _lag_factors(self, dt: float) -> None:
        tc = self.time_constant
        a = math.exp(-dt / tc)
        self._lag_dt, self._decay, self._mean = dt, a, tc / dt * (1.0 - a)

    def step(self, t: float, x: Sequence[float], dt: float) -> tuple[float, ...]:
        """The true state after ``dt`` from ``x`` at ``t`` (setpoints of ``t`` held)."""
        cmd = self.commanded_wrench(t)
        if self.time_constant <= 0.0:
            self.wrench = cmd
            return self.model.step_tuple(x, cmd, dt)
        if dt != self._lag_dt:
            self._lag_factors(dt)
        a, m = self._decay, self._mean
        w = self.wrench
        c0, c1, c2, c3 = cmd
        d0, d1, d2, d3 = w[0] - c0, w[1] - c1, w[2] - c2, w[3] - c3
        tau = (c0 + m * d0, c1 + m * d1, c2 + m * d2, c3 + m * d3)
        self.wrench = (c0 + a * d0, c1 + a * d1, c2 + a * d2, c3 + a * d3)
        return self.model.step_tuple(x, tau, dt)

    # ------------------------------------------------------------------ navigator
    def measure(self, t: float, x: Sequence[float]) -> NavSample:
        """The navigator's noisy output at ``t`` for the true state ``x`` (8 finite floats)."""
        return self.sensor.measure_unchecked(t, x)

    def truth(self, t: float, x: Sequence[float]) -> NavSample:
        return self.sensor.truth(t, x)
