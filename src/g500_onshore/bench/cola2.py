"""Issue 20's bars, headless: the bridge against the COLA2-faithful vehicle side (SPEC 12).

The headless loop (``sim/loop.py``) with the COLA2 vehicle side (selector, co-publishing
controller, heartbeat with its 60 s rule, captain, safety supervisor), COLA2's own Girona500
model as plant (``plant.model: cola2_girona500``) and the harsh link, in each output mode:

* the default mission: cross-track RMSE <= 0.10 m, no recovery action raised, the bridge in
  charge >= 95 % (``setpoints``: of the mission's time the selector passed the bridge's
  message; ``body_force``: of the vehicle's control cycles the merged request was the
  bridge's);
* an emergency surface raised at 40.5 s: the vehicle's "safety" setpoints hold the thrusters
  within 1.5 s in ``body_force`` (the bridge sends no setpoints) and within 2.5 s in
  ``setpoints`` (status period 1 s + the link + the selector's 1 s), and for as long as it
  lasts (to the end of the run);
* a mission of more than 10 minutes (a larger coverage rectangle) with the bridge answering
  the heartbeat: no recovery action.

The same figures through ROS are the cola2_* rostests (README "A COLA2 24 vehicle").
"""
from __future__ import annotations

import math

from ..params import load_mission, load_scenario, parse_mission
from ..sim.loop import MissionLoop
from .figure import Bar, Figure

MODES = ("setpoints", "body_force")
#: [s] when the vehicle raises EMERGENCY_SURFACE (half a status period after a status)
EMERGENCY_AT = 40.5
TAKEOVER_BAR = {"setpoints": 2.5, "body_force": 1.5}
#: > 10 minutes of mission at the default speed (about 12 min)
LONG_MISSION = {"coverage": {"corner1": [0.0, 0.0], "corner2": [110.0, 0.0], "width": -35.0, "radius": 5.0,
                             "depth": 4.0}}


def _scenario(**extra):
    return load_scenario("harsh", {"plant.model": "cola2_girona500", **extra})


def mission_figures(mode: str) -> list[Figure]:
    loop = MissionLoop(load_mission(), _scenario(), output_mode=mode)
    loop.run()
    s = loop.summary()
    done = bool(s["completed"])
    note = f"{s['output_mode']}, mission {s['mission_time']:.0f} s"
    return [Figure(f"cola2 {mode}: cross-track RMSE", s["rmse"], "m", Bar("<=", 0.10), done, note),
            Figure(f"cola2 {mode}: bridge in charge", s["bridge_share"], "share", Bar(">=", 0.95), done, note),
            Figure(f"cola2 {mode}: recovery actions raised", float(len(s["recovery_actions"])), "", Bar("<=", 0.0),
                   done, note)]


def emergency_figure(mode: str) -> Figure:
    """Seconds from the vehicle's EMERGENCY_SURFACE to the first instant from which on its
    "safety" setpoints are the ones in force (to the end of the run, 20 s later)."""
    events = [{"t": EMERGENCY_AT, "level": 4, "text": "bench emergency surface"}]
    loop = MissionLoop(load_mission(), _scenario(max_time=EMERGENCY_AT + 20.0, safety_events=events),
                       output_mode=mode)
    frames: list[tuple[float, str]] = []
    loop.run(on_step=lambda lp, t: frames.append((t, lp.side.selector.frame_in_force(t))))
    after = [(t, f) for t, f in frames if t >= EMERGENCY_AT]
    last_other = max((t for t, f in after if f != "safety"), default=-math.inf)
    held = [t for t, _ in after if t > last_other]
    took = held[0] - EMERGENCY_AT if held else math.inf
    silent = not loop.cycle.resume(frames[-1][0])[0]
    return Figure(f"cola2 {mode}: emergency surface takes the thrusters", took, "s", Bar("<=", TAKEOVER_BAR[mode]),
                  silent and bool(held), "held to the end, resume refused")


def long_mission_figure() -> list[Figure]:
    loop = MissionLoop(parse_mission(LONG_MISSION), _scenario(max_time=1200.0))
    loop.run()
    s = loop.summary()
    long_enough = s["completed"] and s["mission_time"] >= 600.0
    hb = s["heartbeat"]
    note = f"mission {s['mission_time']:.0f} s, heartbeat answered {hb['answered']} of {hb['sent']}"
    return [Figure("cola2 10-minute mission: recovery actions raised", float(len(s["recovery_actions"])), "",
                   Bar("<=", 0.0), long_enough, note)]


def figures() -> list[Figure]:
    out: list[Figure] = []
    for mode in MODES:
        out += mission_figures(mode)
    out += [emergency_figure(mode) for mode in MODES]
    out += long_mission_figure()
    return out
