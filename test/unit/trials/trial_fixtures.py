"""Synthetic trial bags with closed-form cross-track errors (shared by the trials tests)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from g500_onshore.records import Command, JoySample, NavSample
from g500_onshore.trials.bagio import BagWriter

AMP = 0.3                 # amplitude A of e(t) = A sin(w t) [m]
PERIOD = 10.0             # s
NAV_HZ = 20.0
LEG = ((0.0, 0.0, 4.0), (100.0, 0.0, 4.0))   # a straight leg due north: e = E
SPEED = 0.5               # m/s along the leg
T_TRACK = 80.0            # s of tracking (8 whole periods)
T_JOY = 10.0              # s of joystick override after it (with a large offset)


def sine_east(t: np.ndarray) -> np.ndarray:
    return AMP * np.sin(2.0 * math.pi * t / PERIOD)


def progress_record(t: float, mode: str = "autonomy", phase: str = "tracking") -> dict:
    return {"t": t, "segment": 0, "start": list(LEG[0]), "target": list(LEG[1]), "active_waypoint": 1,
            "n_waypoints": 2, "phase": phase, "mode": mode, "reason": "", "cross_track": 0.0,
            "psi_d": 0.0, "saturated": False}


def write_sine_bag(path: Path, *, ground_truth: bool = False, nav_offset: float = 0.0, progress: bool = True,
                   joystick: bool = True, latlon: tuple[float, float] = (41.78, 3.03),
                   stamp_base: float = 1000.0, delay: float = 0.0) -> int:
    """Tracking 0..80 s with e = A sin(wt); then (optionally) 10 s of joystick with e = 5 m.

    Navigation (and ground truth) at 20 Hz, setpoints and progress at 10 Hz. With
    ``ground_truth`` the true position has e = A sin(wt) and the navigation is offset by
    ``nav_offset`` east. Navigation bag time = stamp + ``delay`` (link delay).
    """
    n_track = int(T_TRACK * NAV_HZ)
    n_all = n_track + (int(T_JOY * NAV_HZ) if joystick else 0)
    tt = np.arange(n_all) / NAV_HZ
    east = sine_east(tt)
    if joystick:
        east[n_track:] = 5.0
    with BagWriter(path) as w:
        for i, t in enumerate(tt):
            stamp = stamp_base + float(t)
            true = NavSample(stamp=stamp, north=SPEED * t, east=float(east[i]), depth=4.0, yaw=0.0, u=SPEED,
                             latitude=latlon[0], longitude=latlon[1])
            nav = NavSample(stamp=stamp, north=SPEED * t, east=float(east[i]) + nav_offset, depth=4.0, yaw=0.0,
                            u=SPEED, latitude=latlon[0], longitude=latlon[1])
            w.nav(stamp + delay, nav)
            if ground_truth:
                w.ground_truth(stamp, true)
            if i % 2 == 0:
                joy = joystick and i >= n_track
                w.setpoints(stamp, Command(stamp, (-0.3, -0.3, 0.1, 0.1, 0.0),
                                           "open_loop" if joy else "girona500/base_link",
                                           "joystick" if joy else "autonomy"))
                if progress:
                    w.progress(stamp, progress_record(stamp, "joystick" if joy else "autonomy"))
                if joy:
                    w.joy(stamp, JoySample(stamp, (0.0, 0.5, 0.0, 0.0), (0, 1, 0)))
        w.path(stamp_base, LEG)
        return w.count
