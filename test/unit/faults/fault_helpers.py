"""Shared helpers of the fault-matrix tests (issue 8).

:class:`ClosedLoop` is ``sim/loop.py``'s loop (plant -> navigator -> uplink ->
``ControlCycle`` -> downlink -> COLA2 setpoint watchdog -> plant) run through its hooks,
and records every command the bridge sends and every setpoint message the vehicle receives,
so that the tests can look at what happens during and after a link fault. Hooks let a test
tamper with navigation, add joystick/safety messages or call services at given times.

:func:`straight_cycle` / :func:`nav_at` give a ``ControlCycle`` on a straight leg and the
navigation of a vehicle sliding along it, for the tests that drive the cycle by hand.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Callable

from g500_onshore.gnc.cycle import ControlCycle, CycleResult
from g500_onshore.params import BridgeSettings, load_bridge
from g500_onshore.params import (LinkParams, MissionSpec, ScenarioParams, load_controller, load_mission,
                                 load_vehicle, parse_mission)
from g500_onshore.records import NavSample
from g500_onshore.sim.loop import MissionLoop

ZERO = (0.0,) * 5
VEHICLE = load_vehicle()
BRIDGE = load_bridge()
NAV_TIMEOUT = BRIDGE.arbiter.nav_timeout            # 1.0 s (config/bridge.yaml)
JOY_TIMEOUT = BRIDGE.arbiter.joystick.timeout       # 0.5 s
CYCLE = 0.1                                         # 10 Hz control cycle


def is_zero(sp) -> bool:
    return all(x == 0.0 for x in sp)


def well_formed(sp) -> bool:
    return len(sp) == 5 and all(math.isfinite(x) and -1.0 <= x <= 1.0 for x in sp)


@dataclass
class Record:
    """One bridge cycle as the tests see it."""

    t: float
    setpoints: tuple[float, ...]
    source: str
    reason: str
    mission_state: str
    phase: str
    waypoint: int
    cross_track: float
    fix_age: float          # t - stamp of the newest accepted navigation fix (inf: none yet)
    result: CycleResult


@dataclass
class ClosedLoop:
    """The headless closed loop (``sim.loop.MissionLoop``) with the bridge's commands
    exposed (see the module docstring)."""

    scenario: ScenarioParams
    mission: MissionSpec | None = None
    bridge: BridgeSettings | None = None
    autostart: bool = True
    uplink_params: LinkParams | None = None      # default: scenario.link
    downlink_params: LinkParams | None = None    # default: scenario.link
    records: list[Record] = field(default_factory=list)
    arrivals: list[tuple[float, float]] = field(default_factory=list)   # (received, sent) at the vehicle
    thrust_on: list[tuple[float, bool]] = field(default_factory=list)   # (t, watchdog output non-zero)

    def __post_init__(self) -> None:
        self.mission = self.mission or load_mission()
        self.loop = MissionLoop(self.mission, self.scenario, vehicle=VEHICLE, bridge=self.bridge or BRIDGE,
                                uplink=self.uplink_params, downlink=self.downlink_params,
                                autostart=self.autostart)
        self.cycle = self.loop.cycle
        self.watchdog = self.loop.vehicle.watchdog

    @property
    def k(self) -> int:
        return self.loop.k

    @property
    def x(self) -> tuple[float, ...]:
        return self.loop.x

    @property
    def done_at(self) -> float | None:
        return self.loop.done_at

    def _record(self, loop: MissionLoop, t: float, res: CycleResult) -> None:
        cmd, p = res.command, res.progress
        last = self.cycle.filter.last_stamp
        self.records.append(Record(t, cmd.setpoints, cmd.source, cmd.reason, p.mission_state, p.phase,
                                   p.active_waypoint, res.cross_track,
                                   t - last if math.isfinite(last) else math.inf, res))

    def _arrival(self, t: float, sent: float, _item: Any) -> None:
        self.arrivals.append((t, sent))      # when the vehicle's loop takes it

    def _step(self, loop: MissionLoop, t: float) -> None:
        self.thrust_on.append((t, not is_zero(loop.vehicle.setpoints(t))))

    def run(self, until: float, *, hook: Callable[["ClosedLoop", float], None] | None = None,
            tamper: Callable[[NavSample, float], NavSample | None] | None = None,
            stop_when_done: bool = True) -> "ClosedLoop":
        """Advance to ``until`` [s] (or mission end). ``hook(loop, t)`` runs before each bridge
        cycle; ``tamper(sample, t)`` may replace or drop (None) each navigation sample as it
        arrives on shore."""
        self.loop.run(until, hook=None if hook is None else (lambda _l, t: hook(self, t)), tamper=tamper,
                      on_cycle=self._record, on_arrival=self._arrival, on_step=self._step,
                      stop_when_done=stop_when_done)
        return self


# --------------------------------------------------------------------------- hand-driven cycle

#: A straight 40 m leg due East at 4 m depth, then one more leg (so the mission does not end).
LEG_MISSION = parse_mission({"waypoints": [[0.0, 0.0, 4.0], [0.0, 40.0, 4.0], [20.0, 40.0, 4.0]]})
LAT0, LON0 = 41.78, 3.03
SPEED = 0.5


def nav_at(t: float, *, north: float = 0.0, yaw: float = math.pi / 2, speed: float = SPEED,
           **kw: Any) -> NavSample:
    """Navigation of a vehicle sliding East along LEG_MISSION at ``speed`` (stamp ``t``)."""
    base = NavSample(stamp=t, north=north, east=speed * t, depth=4.0, yaw=yaw, u=speed,
                     latitude=LAT0 + 1e-6 * north, longitude=LON0 + 1e-6 * speed * t)
    return replace(base, **kw) if kw else base


_CONTROLLERS: dict[str | None, Any] = {}


def straight_cycle(autostart: bool = True, bridge: BridgeSettings | None = None,
                   mission: MissionSpec | None = None, mode: str | None = None) -> ControlCycle:
    if mode not in _CONTROLLERS:
        _CONTROLLERS[mode] = load_controller(mode=mode)
    return ControlCycle(vehicle=VEHICLE, controller=_CONTROLLERS[mode], mission=mission or LEG_MISSION,
                        settings=bridge or BRIDGE, autostart=autostart)


def drive(cycle: ControlCycle, t0: float, t1: float, *, nav: Callable[[float], NavSample | None] = nav_at,
          delay: float = 0.1, joy: Callable[[float], Any] | None = None) -> list[CycleResult]:
    """Feed navigation at 20 Hz (arriving ``delay`` after its stamp) and step at 10 Hz over
    [t0, t1); ``nav(t)`` may return None (nothing arrives); ``joy(t)`` a JoySample or None."""
    out = []
    n = round((t1 - t0) * 20)
    for i in range(n):
        now = t0 + i * 0.05
        s = nav(now - delay) if nav is not None else None
        if s is not None:
            cycle.on_navigation(s, now)
        if joy is not None:
            j = joy(now)
            if j is not None:
                cycle.on_joystick(j, now)
        if i % 2 == 0:
            out.append(cycle.step(now))
    return out
