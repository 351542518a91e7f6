"""Where the headless closed loop's time goes (issue 23): per-component wall time of one
``g500 simulate --scenario harsh`` loop, per control cycle and per plant step.

:func:`component_times` flies the harsh scenario's mission once (after a warm-up mission) with
every component's entry point wrapped in a timer (an instance attribute over the bound
method, so that only this loop's objects are timed), subtracts the wrapper's own calibrated
cost per call, and returns (component, calls, total [s]) rows: the plant step, the
navigator, the two link directions, the filter's update and, inside the bridge's cycle, its
estimate, prediction, guidance, control, allocation and arbiter; "cycle: the rest" and "loop
body" are what is left of the cycle's and of the loop's own time. ``docs/performance.md``
quotes this table. The figures are reference figures (no bar): the bars of issue 23 are in
``bench/simulate.py``, ``bench/campaign.py`` and ``bench/grid.py``.
"""
from __future__ import annotations

import time
from typing import Any, Callable

from ..params import load_mission, load_scenario
from ..sim.loop import MissionLoop
from .figure import Figure

__all__ = ["component_times", "figures"]

_clock = time.perf_counter


class _Timer:
    """Accumulates the wall time and the calls of one wrapped callable."""

    def __init__(self, fn: Callable[..., Any]) -> None:
        self.fn, self.total, self.calls = fn, 0.0, 0

    def __call__(self, *a: Any, **k: Any) -> Any:
        t0 = _clock()
        try:
            return self.fn(*a, **k)
        finally:
            self.total += _clock() - t0
            self.calls += 1


def _wrapper_cost(n: int = 20000) -> float:
    """The wall time a :class:`_Timer` adds to one call [s] (its inner clock pair excluded
    from nothing: what the outer timer of a nested one sees)."""
    def noop(*_a: Any) -> None:
        return None

    t = _Timer(noop)
    t0 = _clock()
    for _ in range(n):
        t(1, 2)
    wrapped = (_clock() - t0) / n
    t0 = _clock()
    for _ in range(n):
        noop(1, 2)
    return max(0.0, wrapped - (_clock() - t0) / n)


def component_times(scenario: str = "harsh", kernels: bool = False
                    ) -> tuple[list[tuple[str, int, float]], float, int, int]:
    """(rows of (component, calls, total seconds), loop wall [s], control cycles, plant steps);
    ``kernels``: the loop on the compiled kernels (``sim/kernels.py``)."""
    mission = load_mission()
    sc = load_scenario(scenario)
    MissionLoop(mission, sc, kernels=kernels).run(until=5.0)       # warm-up: caches, first calls
    loop = MissionLoop(mission, sc, kernels=kernels)
    veh, cyc = loop.vehicle, loop.cycle
    timers: dict[str, tuple[_Timer, str]] = {}

    def wrap(obj: Any, attr: str, label: str, parent: str) -> None:
        t = _Timer(getattr(obj, attr))
        setattr(obj, attr, t)
        timers[label] = (t, parent)

    wrap(veh, "step", "plant step (thruster lag + RK4)", "loop")
    wrap(veh, "measure", "navigator sample (noise, NavSample)", "loop")
    wrap(veh, "accept", "vehicle: setpoint watchdog", "loop")
    for name, link in (("uplink", loop.uplink), ("downlink", loop.downlink)):
        wrap(link, "send_unchecked", f"{name}: send", "loop")
        wrap(link, "receive_unchecked", f"{name}: receive", "loop")
    wrap(cyc, "on_navigation", "bridge: on_navigation (gates + EKF update)", "loop")
    wrap(cyc, "step", "bridge: cycle step", "loop")
    wrap(cyc.filter, "estimate", "cycle: EKF estimate to now", "cycle")
    if cyc.predictor is not None:
        wrap(cyc.predictor, "on_fix", "cycle: predictor on_fix (rollout + observer)", "cycle")
        wrap(cyc.predictor, "predict", "cycle: predictor predict (rollout)", "cycle")
        wrap(cyc.predictor, "record", "cycle: predictor record", "cycle")
    wrap(cyc.guidance, "update", "cycle: guidance (LOS, switching)", "cycle")
    wrap(cyc.control, "update_values", "cycle: control (pathframe PIDs, headroom)", "cycle")
    wrap(cyc.thrusters, "allocate_setpoints", "cycle: allocation (x2)", "cycle")
    wrap(cyc.arbiter, "step", "cycle: arbiter", "cycle")
    try:
        t0 = _clock()
        loop.run()
        wall = _clock() - t0
    finally:
        cyc.thrusters.__dict__.pop("allocate_setpoints", None)   # the model is shared: unwrap it
    w = _wrapper_cost()
    rows: list[tuple[str, int, float]] = []
    children = {"loop": 0.0, "cycle": 0.0}
    nested = {"cycle": 0}
    for label, (t, parent) in timers.items():
        own = t.total - t.calls * w
        children[parent] += t.total if parent == "loop" else own
        if parent == "cycle":
            nested["cycle"] += t.calls
        rows.append((label, t.calls, own))
    step_t = timers["bridge: cycle step"][0]
    # the cycle's own work: its time minus its children (each child's wrapper cost counted in it)
    rest = step_t.total - step_t.calls * w - children["cycle"] - nested["cycle"] * w
    rows.append(("cycle: the rest (records, progress, bookkeeping)", step_t.calls, rest))
    rows.append(("loop body (scheduling, indicators, series)", loop.k, wall - children["loop"]))
    return rows, wall, loop.cycles, loop.k


def figures() -> list[Figure]:
    out = _component_figures()
    try:
        rows = compiled_arithmetic()
    except ImportError:
        return out + [Figure("profile: compiled kernels not measured (numba not installed)", None, "")]
    for name, py, fromp, inside in rows:
        out.append(Figure(f"kernel {name}: readable", py, "us/call"))
        out.append(Figure(f"kernel {name}: compiled, called from Python", fromp, "us/call"))
        out.append(Figure(f"kernel {name}: compiled, called from compiled code", inside, "us/call",
                          note="what a loop compiled whole would pay"))
    return out


def _component_figures() -> list[Figure]:
    rows, wall, cycles, steps = component_times()
    out = [Figure("profile harsh loop: wall (timers on, wrapper cost subtracted per call)", wall, "s",
                  note=f"{cycles} control cycles, {steps} plant steps")]
    for label, calls, total in rows:
        out.append(Figure(f"profile harsh loop: {label}", total / cycles * 1e6, "us/cycle",
                          note=f"{calls} calls, {total / max(calls, 1) * 1e6:.2f} us/call, "
                               f"{total / wall * 100:.0f} % of the loop"))
    return out


def compiled_arithmetic(n: int = 20000) -> list[tuple[str, float, float, float]]:
    """(kernel, readable us/call, kernel called from Python us/call, kernel called from
    compiled code us/call) for the three kernels of ``sim/kernels.py`` on harsh-mission
    inputs: what the arithmetic costs once compiled, and what calling it from Python adds
    (the dispatch: boxing tuples, unboxing arrays). The third column is what a loop compiled
    whole would pay (the design ``docs/performance.md`` names as the next step)."""
    import numba
    import numpy as np

    from ..sim import kernels

    k = kernels.load()
    mission, sc = load_mission(), load_scenario("harsh")
    loop = MissionLoop(mission, sc)
    loop.run(until=60.0)
    model, pr, filt = loop.vehicle.model, loop.cycle.predictor, loop.cycle.filter
    step = kernels._FastStep(k.rk4_step, model)
    lin, quad, inv_m, gz, surface = step.consts
    vc = model._vc
    x0, tau, dt = loop.x, (120.0, 10.0, -60.0, 5.0), 0.05

    @numba.njit
    def chain_step(x, tau, dt, vc, lin, quad, inv_m, gz, surface, n):
        for _ in range(n):
            x = k.rk4_step(x, tau, dt, vc, lin, quad, inv_m, gz, surface)[1]
        return x

    @numba.njit
    def chain_rollout(ts, ws, t0, x, n_steps, h, hm, lin, quad, dist, gz, delay, n):
        acc = 0.0
        for i in range(n):
            acc += k.rollout(ts, ws, t0 + 1e-7 * i, x, n_steps, h, hm, lin, quad, dist, gz, delay)[0]
        return acc

    @numba.njit
    def chain_fuse(xl, pa, pb, zl, dt, rl, qn, g1, g2, n):
        acc = 0.0
        for i in range(n):
            acc += k.fuse(xl, pa, pb, zl, dt + 1e-9 * i, rl, qn, g1, g2)[1]
        return acc

    def per_call(fn: Callable[[], Any], calls: int) -> float:
        fn()
        best = float("inf")
        for _ in range(3):
            t0 = _clock()
            fn()
            best = min(best, (_clock() - t0) / calls)
        return best * 1e6

    def loop_of(fn: Callable[[], Any]) -> Callable[[], None]:
        def run() -> None:
            for _ in range(n // 10):
                fn()
        return run

    out = []
    py = per_call(loop_of(lambda: model.step_tuple(x0, tau, dt)), n // 10)
    fromp = per_call(loop_of(lambda: step(x0, tau, dt)), n // 10)
    inside = per_call(lambda: chain_step(x0, tau, dt, vc, lin, quad, inv_m, gz, surface, n), n)
    out.append(("plant RK4 step", py, fromp, inside))

    fp = kernels._FastPredictor.__new__(kernels._FastPredictor)
    ts, ws = np.array(pr._t), np.array(pr._w)
    t0f, xf = pr._fix
    t1 = t0f + 1.0
    span = min(t1 - t0f, pr.settings.max_horizon)
    steps = max(1, int(np.ceil(span / pr.settings.step - 1e-9)))
    h = span / steps
    d = tuple(pr.disturbance)
    args = (ts, ws, t0f, xf, steps, h, pr._hinv(h), pr._lin, pr._quad, d, pr._gz, pr.delay)
    py = per_call(loop_of(lambda: pr.rollout(t0f, xf, t1)), n // 10)
    fromp = per_call(loop_of(lambda: k.rollout(*args)), n // 10)
    inside = per_call(lambda: chain_rollout(*args, n), n)
    out.append((f"predictor rollout ({steps} steps)", py, fromp, inside))
    del fp

    xl, pa, pb, rl = tuple(filt._xl), filt._pa, filt._pb, tuple(filt._rl)
    zl = tuple(v + 0.01 for v in xl)
    q = filt._qn
    qn = (q.qa, q.qw, q.qr, q.qp, q.qy)
    g1, g2 = float(filt.settings.gate_threshold), float(filt.settings.gate_threshold_component)
    fast = kernels._FastFuse(k, filt)
    smp = None

    def readable() -> None:
        filt._xl, filt._pa, filt._pb = list(xl), pa, pb
        type(filt)._fuse(filt, smp, list(zl), filt._t + 0.05, 0.05)

    def from_python() -> None:
        filt._xl, filt._pa, filt._pb = list(xl), pa, pb
        fast(smp, list(zl), filt._t + 0.05, 0.05)

    t_keep = filt._t
    py = per_call(loop_of(readable), n // 10)
    filt._t = t_keep
    fromp = per_call(loop_of(from_python), n // 10)
    filt._t = t_keep
    inside = per_call(lambda: chain_fuse(xl, pa, pb, zl, 0.05, rl, qn, g1, g2, n), n)
    out.append(("EKF predict + gates + update", py, fromp, inside))
    return out
