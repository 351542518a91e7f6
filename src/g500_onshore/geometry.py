"""Plane geometry of the path-following problem, once: angle wrapping, the leg's course
(Eq. 14), the cross-track error (Eq. 16) and the along-track distance.

Each function works on Python floats and, element-wise, on numpy arrays (the analysis of a
whole trial), with the same formula. Conventions: NED, yaw positive clockwise seen from
above, radians.

>>> round(wrap_angle(3 * math.pi / 2), 6) == round(-math.pi / 2, 6)
True
>>> cross_track_error(0.0, 1.0, (0.0, 0.0), (10.0, 0.0))   # leg north, vehicle 1 m east
1.0
>>> along_track(4.0, 1.0, (0.0, 0.0), (10.0, 0.0))
4.0
"""
from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

__all__ = ["wrap_angle", "path_angle", "cross_track_error", "along_track", "leg_frame"]

_PI = math.pi
_TWO_PI = 2.0 * math.pi


def wrap_angle(a: Any) -> Any:
    """Wrap an angle (float or array) to [-pi, pi)."""
    return (a + _PI) % _TWO_PI - _PI


def path_angle(start_ne: Sequence[float], end_ne: Sequence[float]) -> float:
    """chi_p of the leg start -> end (Eq. 14): atan2(E_{k+1} - E_k, N_{k+1} - N_k) [rad]."""
    return math.atan2(float(end_ne[1]) - float(start_ne[1]), float(end_ne[0]) - float(start_ne[0]))


def leg_frame(start_ne: Sequence[float], end_ne: Sequence[float]) -> tuple[float, float]:
    """(sin chi_p, cos chi_p) of a leg: what Eq. 16 and the along-track distance need."""
    chi = path_angle(start_ne, end_ne)
    return math.sin(chi), math.cos(chi)


def cross_track_error(n: Any, e: Any, start_ne: Any, end_ne: Any) -> Any:
    """Cross-track error of Eq. 16, e = -(N - N_k) sin chi_p + (E - E_k) cos chi_p [m],
    positive on the RIGHT of the leg (leg north, vehicle east of it).

    Scalars: ``start_ne``/``end_ne`` are (N, E) points. Arrays: ``n``, ``e`` of shape (m,)
    and ``start_ne``/``end_ne`` either one point or (m, 2+) arrays of per-sample leg ends;
    legs with no horizontal extent give NaN there.
    """
    if isinstance(n, np.ndarray) or isinstance(start_ne, np.ndarray) and np.ndim(start_ne) == 2:
        s = np.atleast_2d(np.asarray(start_ne, dtype=float))
        t = np.atleast_2d(np.asarray(end_ne, dtype=float))
        dn, de = t[:, 0] - s[:, 0], t[:, 1] - s[:, 1]
        chi = np.arctan2(de, dn)
        out = -(np.asarray(n, dtype=float) - s[:, 0]) * np.sin(chi) + (np.asarray(e, dtype=float) - s[:, 1]) * np.cos(chi)
        out = np.asarray(out, dtype=float)
        degenerate = np.hypot(dn, de) < 1e-9
        if degenerate.any():
            out = np.where(np.broadcast_to(degenerate, out.shape), np.nan, out)
        return out
    sin_c, cos_c = leg_frame(start_ne, end_ne)
    return -(n - float(start_ne[0])) * sin_c + (e - float(start_ne[1])) * cos_c


def along_track(n: Any, e: Any, start_ne: Any, end_ne: Any) -> Any:
    """Distance travelled along the leg from its start, (N - N_k) cos chi_p + (E - E_k) sin chi_p [m]."""
    if isinstance(n, np.ndarray):
        s = np.atleast_2d(np.asarray(start_ne, dtype=float))
        t = np.atleast_2d(np.asarray(end_ne, dtype=float))
        chi = np.arctan2(t[:, 1] - s[:, 1], t[:, 0] - s[:, 0])
        return (n - s[:, 0]) * np.cos(chi) + (e - s[:, 1]) * np.sin(chi)
    sin_c, cos_c = leg_frame(start_ne, end_ne)
    return (n - float(start_ne[0])) * cos_c + (e - float(start_ne[1])) * sin_c
