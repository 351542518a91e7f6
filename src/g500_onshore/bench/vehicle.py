"""Benchmark figures of the vehicle layer: model and integrator, thrusters, navigation sensor.

Bar reasoning (one budget for all of them): the headless closed loop must run >= 1000x real
time, i.e. one simulated second in <= 1 ms for 20 navigation samples, 10 control cycles (EKF
+ guidance + control + allocation) and 20 model steps.

* the plant gets at most 10 % of that budget: 20 RK4 steps in <= 0.1 ms, >= 200 000 steps/s,
  and an open-loop real-time factor >= 10 000 for a 180 s run;
* one bridge cycle must take <= 1 ms at p99 and the closed loop spends <= 1 ms per simulated
  second on 10 cycles: the allocation gets <= 25 us a call, the simulator's setpoint ->
  wrench conversion (10 per simulated second) <= 15 us; the control cycle's own allocation
  (mode "priority", as ``gnc/cycle.py``) <= 5 us;
* 20 sensor samples a second at <= 10 us each keep the sensor within 20 % of the budget;
  the simulator's path (``measure_unchecked``) <= 5 us, within 10 %.
"""
from __future__ import annotations

import math
import time

import numpy as np

from ..params import NavigationNoise, load_vehicle
from ..vehicle.model import DEFAULT_DT, Girona500Model, _test_manoeuvre, convergence_error
from ..vehicle.sensors import NavigationSensor
from ..vehicle.thrusters import ThrusterModel
from .figure import Bar, Figure

N_CALLS = 20000


def _per_call_us(fn, arg, n: int = N_CALLS) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn(arg)
    return (time.perf_counter() - t0) / n * 1e6


def model_figures() -> list[Figure]:
    """Model + integrator speed at :data:`DEFAULT_DT`, and the step-halving error."""
    params = load_vehicle()
    model = Girona500Model(params, (0.1, 0.1732, 0.0))
    dt = DEFAULT_DT
    out: list[Figure] = []

    x: tuple[float, ...] = (0.0,) * 8
    tau = (100.0, 20.0, 50.0, 10.0)
    n = N_CALLS
    t0 = time.perf_counter()
    for _ in range(n):
        x = model.step_tuple(x, tau, dt)
    el = time.perf_counter() - t0
    out.append(Figure("model RK4 step_tuple", n / el, "steps/s", Bar(">=", 200000.0)))

    xa = np.zeros(8)
    ta = np.array(tau)
    t0 = time.perf_counter()
    for _ in range(n):
        xa = model.step(xa, ta, dt)
    el = time.perf_counter() - t0
    out.append(Figure("model RK4 step (numpy in/out)", n / el, "steps/s", Bar(">=", 100000.0)))

    # 180 s open loop through simulate() (tau_fn call + recording each step) and advance().
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        model.simulate(np.zeros(8), _test_manoeuvre, 180.0, dt)
        best = min(best, time.perf_counter() - t0)
    out.append(Figure("model 180 s open-loop simulate() real-time factor", 180.0 / best, "x real time",
                      Bar(">=", 10000.0)))
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        model.advance(np.zeros(8), tau, 180.0, dt)
        best = min(best, time.perf_counter() - t0)
    out.append(Figure("model 180 s open-loop advance() real-time factor", 180.0 / best, "x real time",
                      Bar(">=", 10000.0)))

    err = convergence_error(params, dt)
    out.append(Figure(f"model step-halving error, 60 s manoeuvre at dt={dt}", err, "m", Bar("<=", 1e-3)))
    return out


def thruster_figures() -> list[Figure]:
    """Allocation and setpoint -> wrench cost per call."""
    tm = ThrusterModel(load_vehicle().thrusters)
    out = []
    wrenches = [np.array([120.0, 30.0, -60.0, 8.0]), np.array([400.0, 90.0, 250.0, 40.0])]
    for label, w in zip(("unsaturated", "saturated"), wrenches):
        out.append(Figure(f"thrusters allocate() {label}", _per_call_us(tm.allocate, w), "us/call",
                          Bar("<=", 25.0)))
    sp = (0.3, -0.4, 0.2, 0.2, -0.7)
    for label, fn, bar in (("wrench_tuple_from_setpoints()", tm.wrench_tuple_from_setpoints, 15.0),
                           ("wrench_tuple_unchecked() (simulator path)", tm.wrench_tuple_unchecked, 5.0)):
        out.append(Figure(f"thrusters {label}", _per_call_us(fn, sp), "us/call", Bar("<=", bar)))
    pm = ThrusterModel(load_vehicle().thrusters, saturation="priority")
    for label, w in zip(("unsaturated", "saturated"), ((120.0, 30.0, -60.0, 8.0), (400.0, 90.0, 250.0, 40.0))):
        out.append(Figure(f"thrusters allocate_setpoints() priority {label}", _per_call_us(pm.allocate_setpoints, w),
                          "us/call", Bar("<=", 5.0)))
    return out


def sensor_figures() -> list[Figure]:
    """Cost of one noisy navigation sample (checked, and the simulator's unchecked path)."""
    sensor = NavigationSensor(NavigationNoise(0.1, 0.05, 0.5, 0.02, 0.1), seed=1)
    x = np.array([10.0, 5.0, 4.0, 0.3, 0.5, 0.1, 0.0, 0.02])
    n = N_CALLS
    t0 = time.perf_counter()
    for k in range(n):
        sensor.measure(k * 0.05, x)
    us = (time.perf_counter() - t0) / n * 1e6
    xs = tuple(x.tolist())
    t0 = time.perf_counter()
    for k in range(n):
        sensor.measure_unchecked(k * 0.05, xs)
    us_fast = (time.perf_counter() - t0) / n * 1e6
    return [Figure("sensors NavigationSensor.measure()", us, "us/call", Bar("<=", 10.0)),
            Figure("sensors NavigationSensor.measure_unchecked() (simulator path)", us_fast, "us/call",
                   Bar("<=", 5.0))]


def figures() -> list[Figure]:
    return model_figures() + thruster_figures() + sensor_figures()
