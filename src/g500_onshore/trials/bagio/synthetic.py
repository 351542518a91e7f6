"""The synthetic one-hour trial bag of the benchmarks (like the bridge records one)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ...records import Command, NavSample
from .writer import BagWriter

__all__ = ["synthetic_trial_bag"]


def synthetic_trial_bag(path: Path, duration_s: float = 3600.0, nav_hz: float = 20.0,
                         ctrl_hz: float = 10.0) -> int:
    """A one-hour bag like the bridge records: nav 20 Hz, setpoints and progress 10 Hz (144 001 msgs)."""
    rng = np.random.default_rng(7)
    n_nav = int(duration_s * nav_hz)
    n_ctl = int(duration_s * ctrl_hz)
    with BagWriter(path, overwrite=True) as w:
        w.path(0.0, [(0, 0, 4), (40, 0, 4), (40, 10, 4)])
        tn = np.arange(n_nav) / nav_hz
        noise = rng.normal(0, 0.1, n_nav)
        tc = np.arange(n_ctl) / ctrl_hz
        i = j = 0
        while i < n_nav or j < n_ctl:
            if j >= n_ctl or (i < n_nav and tn[i] <= tc[j]):
                tt = float(tn[i])
                w.nav(tt + 0.05, NavSample(stamp=tt, north=0.3 * tt % 40, east=noise[i], depth=4.0, yaw=0.01,
                                           u=0.3, latitude=41.7, longitude=3.0))
                i += 1
            else:
                tt = float(tc[j])
                w.setpoints(tt, Command(tt, (-0.4, -0.4, 0.1, 0.1, 0.0), "girona500/base_link", "autonomy"))
                w.progress(tt, {"t": tt, "segment": 0, "start": [0, 0, 4], "target": [40, 0, 4],
                                "active_waypoint": 1, "n_waypoints": 3, "phase": "tracking", "mode": "autonomy",
                                "reason": "", "cross_track": 0.0, "psi_d": 0.0, "saturated": False})
                j += 1
        return w.count
