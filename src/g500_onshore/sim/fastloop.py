"""The headless loop in one compiled call per mission (issue 23, ``docs/performance.md``).

:func:`simulate_fast` flies a mission as :func:`~g500_onshore.sim.loop.simulate_mission`
does and returns the same summary figures (the keys listed in :data:`SUMMARY_KEYS`), with
the whole closed loop of :meth:`MissionLoop.run <g500_onshore.sim.loop.MissionLoop.run>`
(plant + thruster lag, navigator noise, the four link directions with delay, jitter, loss
and outages, the COLA2 vehicle side, the bridge's gates + EKF, predictor, guidance,
control, allocation and the arbiter's autonomy/safety path) in one numba kernel
(``sim/_numba_fastloop.py``; numba is imported only by :func:`load`).

One implementation of each equation: the readable loop stays the definition (and what the
bridge and ``g500 simulate`` run). The kernel takes every parameter from the readable
objects themselves (a :class:`MissionLoop` is built for the run, ~1 ms, and its plant,
sensor, links, filter, predictor, controller, guidance, allocation, arbiter and vehicle side
are read), draws from their own random generators in the readable order, and mirrors each
function statement by statement (the kernel's docstrings name them);
``test/unit/sim/test_fastloop.py`` flies robustness-grid cells both ways and asks for
identical figures.

Scope, decided up-front by :func:`supports` (a pure function of the run's inputs): the
COLA2 vehicle side without scheduled safety events, the ``pathframe`` controller, five
thrusters, no hooks, recorder or series. A run outside it is flown by the readable loop;
so is a run whose kernel meets something it does not implement (the 60 s heartbeat rule
firing, a non-finite state: status codes of the kernel), from the start, so that every
figure is the readable loop's. :func:`simulate_fast` says which engine flew in
``summary["engine"]``.
"""
from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from ..params import BridgeSettings, ControllerParams, MissionSpec, ScenarioParams, VehicleParams
from ..records import NavSample, waypoint_number
from ..trials.indicators import depth_indicators, table4
from .loop import MissionLoop, SimulationResult, simulate_mission

__all__ = ["supports", "simulate_fast", "load", "compile_all", "available", "SUMMARY_KEYS", "ENGINES"]

ENGINES = ("readable", "fast")

#: The summary keys the fast engine gives exactly as the readable loop does (the others of
#: :meth:`MissionLoop.summary` it leaves out; ``filter`` holds its counters only).
SUMMARY_KEYS = ("scenario", "mode", "completed", "stop_reason", "max_time", "mission_time", "waypoints",
                "final_waypoint", "rmse", "mae", "sd", "max_abs", "samples", "nav_rmse", "nav_mae", "nav_sd",
                "nav_max_abs", "nav_samples", "depth_rmse", "depth_reached", "depth_reached_at",
                "depth_error_mean", "saturation_share", "link", "vehicle_side", "bridge_share", "heartbeat",
                "controller_wins", "selector", "recovery_actions", "disable_calls", "captain")

_K: Any = None

#: kernel status -> why the run went back to the readable loop
_STATUS = {1: "the 60 s heartbeat rule fired", 2: "a non-finite plant state", 3: "a non-finite wrench",
           4: "a queue outgrew its arrays", 5: "a guidance input out of scope"}


def available() -> bool:
    """Whether numba can be imported here (without importing it when it cannot)."""
    import importlib.util

    return importlib.util.find_spec("numba") is not None


def load() -> Any:
    """The compiled kernel module (imports numba; the kernel is loaded from numba's disk
    cache, filled at ``make setup`` by :func:`compile_all`)."""
    global _K
    if _K is None:
        from . import _numba_fastloop as k

        _K = k
    return _K


def compile_all(recompile: bool = False) -> None:
    """Compile the whole-mission kernel into numba's disk cache (``make setup``, through
    :func:`.kernels.compile_all`): one short mission flown, so that no mission ever compiles.
    ``recompile``: compile again when the warm-up loaded the kernel from the cache (numba's
    cache checks this kernel's own file only, not the ``_numba_kernels`` functions compiled
    into it); a warm-up that compiled it (a fresh clone: no cache) has nothing to redo, which
    saves ~25 s of ``make setup``."""
    from ..params import parse_mission, parse_scenario

    mission = parse_mission({"waypoints": [[0.0, 0.0, 1.0], [10.0, 0.0, 1.0]]}, "warm-up")
    scenario = parse_scenario({"name": "warm-up", "max_time": 1.0})
    summary = simulate_fast(mission, scenario).summary
    if summary["engine"] != "fast":
        raise RuntimeError(f"the fast loop did not fly the warm-up mission: {summary['engine_reason']}")
    fly = load().fly
    stats = getattr(fly, "stats", None)          # numba's Dispatcher.stats: cache hits / misses
    if recompile and (stats is None or stats.cache_hits):
        fly.recompile()


def supports(mission: MissionSpec, scenario: ScenarioParams, controller: ControllerParams | None = None,
             **options: Any) -> tuple[bool, str]:
    """Whether the fast engine implements this run (and if not, why): a pure function of
    the run's inputs, decided before it flies. ``options``: the readable loop's other
    arguments (``recorder``, ``keep_series``, hooks): any of them set is out of scope."""
    for k, v in options.items():
        if v not in (None, False):
            return False, f"option {k} (the readable loop's only)"
    if scenario.vehicle_side != "cola2":
        return False, f"vehicle side {scenario.vehicle_side!r} (only cola2)"
    if scenario.safety_events:
        return False, "scheduled safety events"
    mode = scenario.mode or (controller.mode if controller is not None else None)
    if mode is None:
        from ..params import load_controller

        mode = load_controller().mode
    if mode != "pathframe":
        return False, f"control mode {mode!r} (only pathframe)"
    return True, ""


def _floats(v: Any) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(v, dtype=np.float64))


def _outages(link: Any) -> np.ndarray:
    o = np.zeros((len(link._outages), 2))
    for i, (a, b) in enumerate(link._outages):
        o[i] = (a, b)
    return o


def _thruster_check(name: str, model: Any) -> None:
    if len(model.names) != 5:
        raise _OutOfScope(f"{name}: {len(model.names)} thrusters (only 5)")


class _OutOfScope(Exception):
    pass


def _arguments(loop: MissionLoop) -> tuple[Any, ...]:
    """The kernel's arguments, every one read from ``loop``'s readable objects."""
    k = load()
    veh, cyc, side = loop.vehicle, loop.cycle, loop.side
    model, pth = veh.model, veh.thrusters
    ctl, pr, gd, arb = cyc.control, cyc.predictor, cyc.guidance, cyc.arbiter
    if pr is None or side is None:
        raise _OutOfScope("no predictor or no COLA2 side")
    for name, m in (("plant", pth), ("bridge", cyc.thrusters), ("vehicle side", side.thrusters),
                    ("headroom", ctl._thrusters)):
        _thruster_check(name, m)
    fp = np.zeros(k.N_FP)
    dt = loop.dt
    fp[k.DT], fp[k.NAV_EVERY], fp[k.CTRL_EVERY] = dt, loop.nav_every, loop.ctrl_every
    fp[k.K_END] = int(math.floor(loop.scenario.max_time / dt + 1e-9))
    fp[k.K0] = loop.k
    fp[k.G_Z], fp[k.SURFACE] = model.g_z, 1.0 if model.surface else 0.0
    fp[k.TC], fp[k.THRUST_SCALE] = veh.time_constant, veh.thrust_scale
    if veh.time_constant > 0.0:
        veh._lag_factors(dt)            # the readable lag factors, exp(-dt / tc) and the mean
        fp[k.LAG_A], fp[k.LAG_M] = veh._decay, veh._mean
    sensor = veh.sensor
    fp[k.NOISY] = 1.0 if sensor._noisy else 0.0
    filt = cyc.filter
    s = filt.settings
    fp[k.F_MAX_AGE], fp[k.F_FUTURE], fp[k.F_DUP] = s.max_age, s.future_tolerance, s.duplicate_tolerance
    fp[k.F_REINIT_AFTER], fp[k.F_CONSIST], fp[k.F_REINIT_GAP] = s.reinit_after, s.reinit_consistency, s.reinit_gap
    fp[k.F_HAS_FROZEN] = 0.0 if s.frozen_after is None else 1.0
    fp[k.F_FROZEN_AFTER] = math.inf if s.frozen_after is None else s.frozen_after
    fp[k.F_MAX_SIGMA] = s.max_position_sigma
    fp[k.F_GATE], fp[k.F_GATE_C] = s.gate_threshold, s.gate_threshold_component
    # R from the sensor's variances, by the filter's own _set_noise (a probe sample)
    probe = NavSample(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                      sensor._pos_var, sensor._ori_var, sensor.frame_id)
    filt._set_noise(probe)
    if filt._ignored_seen:
        raise _OutOfScope("ignored variances")
    rl = _floats(filt._rl)
    q = filt._qn
    qn = _floats((q.qa, q.qw, q.qr, q.qp, q.qy))
    st = pr.settings
    fp[k.PR_STEP], fp[k.PR_MAX_H], fp[k.PR_LAG] = st.step, st.max_horizon, st.lag
    fp[k.PR_TRANSIT], fp[k.PR_TC] = pr.transit, st.observer_time_constant
    fp[k.PR_ENABLED], fp[k.PR_AUTO], fp[k.PR_GZ] = 1.0 if st.enabled else 0.0, 1.0 if cyc._auto_transit else 0.0, pr._gz
    fp[k.C_CRUISE], fp[k.C_DECEL], fp[k.C_ZFF] = ctl.cruise, ctl.decel, ctl.z_ff
    fp[k.C_DAMP_FF], fp[k.C_DIST_FF], fp[k.C_CRAB] = float(ctl.damping_ff), float(ctl.dist_ff), float(ctl.crab)
    fp[k.C_MAX_CRAB], fp[k.C_PHASE] = ctl.max_crab, ctl.phase
    fp[k.C_W_POS], fp[k.C_W_DEPTH] = ctl.w0["position"], ctl.w0["depth"]
    fp[k.C_W_YAW], fp[k.C_W_SPEED] = ctl.w0["yaw"], ctl.w0["speed"]
    fp[k.C_SPEED_RATIO], fp[k.C_ALONG_LIMIT] = ctl.speed_ratio, ctl.along_limit
    fp[k.C_ALONG_SHARE], fp[k.C_ALONG_FLOOR] = ctl.along_share, ctl.along_floor
    fp[k.C_XU], fp[k.C_XUU] = ctl._xu, ctl._xuu
    if ctl._tuned_for != 0.0:
        raise _OutOfScope("controller not freshly built")
    axes = (ctl.ax_cross, ctl.ax_north, ctl.ax_east, ctl.ax_down, ctl.ax_yaw, ctl.ax_speed)
    ax_inertia = _floats([a.inertia for a in axes])
    ax_zeta = _floats([a.zeta for a in axes])
    ax_ratio = _floats([a.ratio for a in axes])
    ax_limit = _floats([a.limit for a in axes])
    ax_k0 = _floats([[a.kp for a in axes], [a.kd for a in axes], [a.ki for a in axes]])
    los = gd.los
    fp[k.L_KP], fp[k.L_KI], fp[k.L_ILIM] = los.gains.kp, los.gains.ki, los.integral_limit
    bt = cyc.thrusters
    fp[k.A_MAXP], fp[k.A_MAXN], fp[k.A_ZF] = bt.max_positive, bt.max_negative, bt.zero_force
    ht = ctl._thrusters
    fp[k.H_MAXP], fp[k.H_MAXN] = ht.max_positive, ht.max_negative
    a = arb.settings
    fp[k.AR_NAV_TIMEOUT] = a.nav_timeout
    fp[k.AR_NAV_LATCH] = math.inf if a.nav_latch_after is None else a.nav_latch_after
    fp[k.AR_SAFETY_TIMEOUT] = math.inf if a.safety_timeout is None else a.safety_timeout
    vt, vc_ = side.thrusters, side.controller
    fp[k.V_ENABLED] = 1.0 if side.switch.enabled else 0.0
    fp[k.V_HOLD_DEPTH], fp[k.V_NAV_TIMEOUT] = vc_.hold_depth, vc_.navigation_timeout
    fp[k.V_MAXP], fp[k.V_MAXN], fp[k.V_ZF] = vt.max_positive, vt.max_negative, vt.zero_force
    fp[k.S_WINDOW], fp[k.S_TIMEOUT] = side.selector.window, side.selector.timeout
    hb = side.heartbeat
    fp[k.HB_PERIOD], fp[k.HB_TIMEOUT], fp[k.HB_T0] = hb.period, hb.timeout, hb._next
    if hb.last_answer != hb._next:
        raise _OutOfScope("heartbeat not freshly built")
    fp[k.STATUS_PERIOD] = side.params.safety_status_period
    fp[k.LOOP_HEALTH_CYCLE], fp[k.LOOP_HEALTH_NAV] = 0.5, 1.0     # MissionLoop._vehicle_tick
    from ..vehicle.cola2.selector import frame_rank

    frames = arb._frames
    frame_rank_ = np.array([frame_rank(frames["autonomy"]), frame_rank(frames["safety"]), frame_rank(frames["idle"]),
                            frame_rank(vc_.frame_id)], dtype=np.int64)
    links = (loop.uplink, loop.downlink, loop.hb_up, loop.hb_down)
    for ln in links:
        if ln.reorder:
            raise _OutOfScope("a reordering link")
    lf = _floats([[ln._delay, ln._jitter, ln._loss, ln._last_arrival] for ln in links])
    hold = vc_.hold
    return (fp, _floats(loop.x), _floats(pth._T_rows), _floats(pth._pos_sl), _floats(pth._pos_fl),
            _floats(pth._neg_sl), _floats(pth._neg_fl), _floats(model._vc), _floats(model.linear_damping),
            _floats(model.quadratic_damping), _floats(model._inv_m), _floats(sensor._sigma),
            rl, qn, _floats(bt._P_rows), _floats(bt._pos_cl), _floats(bt._neg_cl), _floats(bt._T_rows),
            _floats(bt._pos_sl), _floats(bt._pos_fl), _floats(bt._neg_sl), _floats(bt._neg_fl), _floats(ht._P_rows),
            _floats(pr.mass), _floats(pr._lin), _floats(pr._quad), _floats(st.disturbance_limit),
            ax_inertia, ax_zeta, ax_ratio, ax_limit, ax_k0,
            _floats(gd.waypoints), _floats(gd.acceptance_radii), _floats(gd.yaw_tolerances),
            _floats(vt._P_rows), _floats(vt._pos_cl), _floats(vt._neg_cl),
            _floats(hold.KP), _floats(hold.KI), _floats(hold.I_MAX), frame_rank_,
            lf, _outages(loop.uplink), _outages(loop.downlink), _outages(loop.hb_up), _outages(loop.hb_down),
            sensor._rng, loop.uplink._rng, loop.downlink._rng, loop.hb_up._rng, loop.hb_down._rng)


def _summary(loop: MissionLoop, io: np.ndarray, fo: np.ndarray, arrays: tuple[np.ndarray, ...],
             wall: float) -> dict[str, Any]:
    """:meth:`MissionLoop.summary`'s figures (:data:`SUMMARY_KEYS`) from the kernel's outputs."""
    k = load()
    e_true, e_nav, depth_t, depth_err = (a[:int(io[k.O_NSAMP])] for a in arrays)
    done = bool(io[k.O_DONE])
    kk = int(io[k.O_K])
    dt = loop.dt
    sim_time = float(fo[k.F_DONE_AT]) if done else (kk - 1) * dt
    n_wp = len(loop.waypoints)
    s: dict[str, Any] = {
        "scenario": loop.scenario.name, "mode": loop.controller.mode, "completed": done,
        "stop_reason": "completed" if done else "time_limit", "max_time": loop.scenario.max_time,
        "mission_time": sim_time, "waypoints": n_wp,
        "final_waypoint": waypoint_number(int(io[k.O_LAST_AW]) if io[k.O_HAVE_LAST] else 0, n_wp),
    }
    s.update(table4(e_true))
    s.update({f"nav_{key}": v for key, v in table4(e_nav).items()})
    s.update(depth_indicators(depth_t, depth_err))
    cycles = int(io[k.O_CYCLES])
    s["saturation_share"] = int(io[k.O_SAT]) / cycles if cycles else 0.0

    def link(i: int) -> dict[str, int]:
        b = k.O_LINK + 5 * i
        sent, loss, outage, delivered, pending = (int(v) for v in io[b:b + 5])
        return {"sent": sent, "dropped": loss + outage, "dropped_loss": loss, "dropped_outage": outage,
                "delivered": delivered, "pending": pending}

    s["link"] = {"uplink": link(0), "downlink": link(1)}
    s["filter"] = {"accepted": int(io[k.O_F_ACCEPTED]), "rejected_total": int(io[k.O_F_REJECTED]),
                   "initialisations": int(io[k.O_F_INIT]), "reinit_jump": int(io[k.O_F_REINIT_JUMP]),
                   "reinit_gap": int(io[k.O_F_REINIT_GAP]), "reinit_numeric": int(io[k.O_F_REINIT_NUM])}
    s["vehicle_side"] = loop.scenario.vehicle_side
    side = loop.side
    bt = float(fo[k.F_BRIDGE_TIME]) + (sim_time - float(fo[k.F_CHARGE_T]) if int(fo[k.F_IN_CHARGE]) == 1 else 0.0)
    s["bridge_share"] = bt / sim_time if sim_time > 0.0 else 0.0
    frames = loop.cycle.arbiter._frames
    names = (frames["autonomy"], frames["safety"], frames["idle"], side.controller.frame_id)
    passed: dict[str, int] = {}
    dropped: dict[str, int] = {}
    for i, name in enumerate(names):
        for counts, v in ((passed, int(io[k.O_SEL + i])), (dropped, int(io[k.O_SEL + 4 + i]))):
            if v:
                counts[name] = counts.get(name, 0) + v
    s["selector"] = {"passed": passed, "dropped": dropped, "refused": 0}
    from ..vehicle.cola2.controller import HOLD_REQUESTER

    wins = int(io[k.O_WINS_HOLD])
    s["controller_wins"] = {HOLD_REQUESTER: wins} if wins else {}
    s["recovery_actions"] = []
    last_answer = float(fo[k.F_LAST_ANSWER])
    s["heartbeat"] = {"sent": int(io[k.O_HB_SENT]), "answered": int(io[k.O_HB_ANSWERED]),
                      "age": (kk - 1) * dt - last_answer}
    s["disable_calls"] = []
    s["captain"] = side.captain.state.name
    s["wall_time"] = wall
    s["real_time_factor"] = sim_time / wall if wall > 0 else math.inf
    return s


def simulate_fast(mission: MissionSpec, scenario: ScenarioParams, *, vehicle: VehicleParams | None = None,
                  plant: VehicleParams | None = None, coefficients: str | None = None,
                  controller: ControllerParams | None = None, bridge: BridgeSettings | None = None
                  ) -> SimulationResult:
    """Fly ``mission`` in ``scenario`` on the compiled kernel where :func:`supports` says so
    (else, or when the kernel leaves its scope, on the readable loop): the summary of
    :func:`~g500_onshore.sim.loop.simulate_mission` (:data:`SUMMARY_KEYS` identical), with
    ``engine`` ("fast" | "readable") and ``engine_reason`` (why readable, "" when fast)."""
    kw = dict(vehicle=vehicle, plant=plant, coefficients=coefficients, controller=controller, bridge=bridge)
    ok, why = supports(mission, scenario, controller)
    if ok and not available():
        ok, why = False, "numba is not installed"
    if ok:
        wall0 = time.perf_counter()
        loop = MissionLoop(mission, scenario, **kw)
        try:
            args = _arguments(loop)
        except _OutOfScope as exc:
            ok, why = False, str(exc)
        else:
            k = load()
            cap = int(args[0][k.K_END]) // loop.nav_every + 2
            arrays = tuple(np.empty(cap) for _ in range(4))
            io = np.zeros(k.N_IO, dtype=np.int64)
            fo = np.zeros(k.N_FO)
            status = k.fly(*args, *arrays, io, fo)
            if status == 0:
                s = _summary(loop, io, fo, arrays, time.perf_counter() - wall0)
                s["engine"], s["engine_reason"] = "fast", ""
                return SimulationResult(s)
            ok, why = False, f"the kernel met {_STATUS.get(int(status), f'status {status}')}"
    result = simulate_mission(mission, scenario, **kw)
    result.summary["engine"], result.summary["engine_reason"] = "readable", why
    return result
