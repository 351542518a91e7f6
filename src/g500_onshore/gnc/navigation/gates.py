"""The navigation filter's gate chain: why a sample is accepted or rejected.

Gates, in this order (each a :class:`Reason`):
``non-finite`` (stamp, pose, velocities, lat/lon) -> ``implausible value`` (beyond the
physical limits ``MAX_*`` below: |N|, |E| > 100 km, |u|, |v| > 5 m/s, ...) ->
``invalid (lat=lon=0)`` -> ``future stamp`` (stamp - now > future_tolerance) -> ``stale``
(now - stamp > max_age) [:func:`input_gate`] -> ``duplicate`` (stamp equal to the last
accepted one) -> ``out-of-order`` (older than the last accepted one; no retrodiction buffer)
[:func:`sequence_gate`] -> ``frozen stream`` (identical content with new stamps for longer
than frozen_after) [:class:`FrozenCheck`] -> ``outlier``: the Mahalanobis distance of the N,
E, D innovation above the chi-square(3) quantile of gate_probability, or any one of the yaw,
u, v, w, r innovations with y_i^2 / S_ii above the chi-square(1) quantile
[:func:`component_d2`] (a DVL, compass or gyro spike with a plausible position would
otherwise be fused: its sigma floor is small and the controller's derivative terms act on the
estimated velocity).

Persistent jumps (a real navigation reset, e.g. 50 m that stays) [:class:`JumpTracker`]: an
outlier is remembered; when ``reinit_after`` consecutive outliers are mutually consistent
(each within ``reinit_consistency`` m of the previous one dead-reckoned with that one's own
velocity and yaw) the filter is re-initialised on the newest one, which is then accepted with
the reason "re-initialised (persistent jump)". Other rejections in between do not break the
run; an accepted (inlier) sample or an inconsistent outlier restarts it.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from g500_onshore.records import NavSample

from ...params import NavFilterSettings
from .model import propagate

__all__ = ["Reason", "Verdict", "input_gate", "sequence_gate", "FrozenCheck", "component_d2", "JumpTracker",
           "MAX_HORIZONTAL", "MIN_DEPTH", "MAX_DEPTH", "MAX_SPEED", "MAX_HEAVE", "MAX_YAW_RATE"]

#: Physical plausibility limits of a Girona500 navigation sample (SI units). A value outside
#: them is a corrupt message, not a measurement: rejected before it can initialise the filter.
MAX_HORIZONTAL = 1.0e5     # |N|, |E| from the navigation origin [m]
MIN_DEPTH, MAX_DEPTH = -10.0, 1.0e4   # [m] (a little above the surface is tolerated)
MAX_SPEED = 5.0            # |u|, |v| [m/s] (Girona500 cruises below 1 m/s)
MAX_HEAVE = 3.0            # |w| [m/s]
MAX_YAW_RATE = 2.0         # |r| [rad/s]

_isfinite = math.isfinite


class Reason:
    """Why a navigation sample was accepted or rejected: plain strings (cheap to count)."""

    ACCEPTED = "accepted"
    INITIALISED = "initialised"
    REINIT_JUMP = "re-initialised (persistent jump)"
    REINIT_GAP = "re-initialised (gap)"
    REINIT_NUMERIC = "re-initialised (numerical)"
    NON_FINITE = "non-finite"
    INVALID = "invalid (lat=lon=0)"
    STALE = "stale"
    DUPLICATE = "duplicate"
    OUT_OF_ORDER = "out-of-order"
    FUTURE = "future stamp"
    OUTLIER = "outlier"
    FROZEN = "frozen stream"
    IMPLAUSIBLE = "implausible value"

    ACCEPTANCES = (ACCEPTED, INITIALISED, REINIT_JUMP, REINIT_GAP, REINIT_NUMERIC)
    REJECTIONS = (NON_FINITE, IMPLAUSIBLE, INVALID, STALE, DUPLICATE, OUT_OF_ORDER, FUTURE, OUTLIER, FROZEN)


class Verdict(NamedTuple):
    """The filter's answer to one sample: ``accepted``, ``reason`` (a :class:`Reason`
    string) and ``d2``, the squared Mahalanobis distance of the position innovation where it
    was computed (else NaN)."""

    accepted: bool
    reason: str
    d2: float = math.nan

    def __bool__(self) -> bool:   # a rejected verdict is falsy (a NamedTuple is always truthy)
        return self.accepted


def input_gate(smp: NavSample, now: float, s: NavFilterSettings) -> str | None:
    """The gates that need no filter state (non-finite, implausible, invalid, future, stale):
    the :class:`Reason` of the first that fails, or None."""
    t = smp.stamp
    n, e, d, u, v, w, r = smp.north, smp.east, smp.depth, smp.u, smp.v, smp.w, smp.r
    lat, lon = smp.latitude, smp.longitude
    # one sum: NaN or +-inf anywhere makes it non-finite (absurd magnitudes that overflow
    # the sum are rejected too, which is what they deserve)
    if not _isfinite(t + now + n + e + d + smp.yaw + u + v + w + r + lat + lon):
        return Reason.NON_FINITE
    if (abs(n) > MAX_HORIZONTAL or abs(e) > MAX_HORIZONTAL or not MIN_DEPTH <= d <= MAX_DEPTH
            or abs(u) > MAX_SPEED or abs(v) > MAX_SPEED or abs(w) > MAX_HEAVE or abs(r) > MAX_YAW_RATE):
        return Reason.IMPLAUSIBLE
    if lat == 0.0 and lon == 0.0 and s.reject_zero_latlon:
        return Reason.INVALID
    if t - now > s.future_tolerance:
        return Reason.FUTURE
    if now - t > s.max_age:
        return Reason.STALE
    return None


def sequence_gate(t: float, t_last: float, s: NavFilterSettings) -> str | None:
    """``duplicate`` / ``out-of-order`` against the newest accepted stamp, or None."""
    if abs(t - t_last) <= s.duplicate_tolerance:
        return Reason.DUPLICATE
    if t < t_last:
        return Reason.OUT_OF_ORDER
    return None


class FrozenCheck:
    """Identical content (everything but the header) with new stamps for longer than
    ``frozen_after`` seconds: a navigator that stopped updating but keeps publishing."""

    __slots__ = ("frozen_after", "_content", "_since", "frozen")

    def __init__(self, frozen_after: float) -> None:
        self.frozen_after = frozen_after
        self._content: tuple | None = None
        self._since = math.nan
        self.frozen = False

    def update(self, smp: NavSample) -> bool:
        """Look at ``smp``; True when the stream is frozen (the sample is then rejected)."""
        content = (smp.north, smp.east, smp.depth, smp.yaw, smp.u, smp.v, smp.w, smp.r, smp.altitude,
                   smp.latitude, smp.longitude, smp.roll, smp.pitch)
        if content == self._content:
            if smp.stamp - self._since > self.frozen_after:
                self.frozen = True
                return True
        else:
            self._content = content
            self._since = smp.stamp
            self.frozen = False
        return False


def component_d2(dyaw: float, du: float, dv: float, dw: float, dr: float,
                 syy: float, suu: float, svv: float, sww: float, srr: float) -> float:
    """The largest normalised squared innovation y_i^2 / S_ii of yaw, u, v, w and r: compared
    with the 1-dof chi-square gate, it catches a single spike of the DVL, the compass or the
    gyro that the position gate cannot see. inf when a variance is not positive."""
    if not (syy > 0.0 and suu > 0.0 and svv > 0.0 and sww > 0.0 and srr > 0.0):
        return math.inf
    return max(dyaw * dyaw / syy, du * du / suu, dv * dv / svv, dw * dw / sww, dr * dr / srr)


class JumpTracker:
    """Consecutive, mutually consistent outliers (module docstring, "Persistent jumps")."""

    __slots__ = ("reinit_after", "consistency", "_ref", "count")

    def __init__(self, reinit_after: int, consistency: float) -> None:
        self.reinit_after = reinit_after
        self.consistency = consistency
        self._ref: NavSample | None = None
        self.count = 0

    def clear(self) -> None:
        """An inlier (or a re-initialisation): the run of outliers is over."""
        self._ref = None
        self.count = 0

    def outlier(self, smp: NavSample) -> bool:
        """Count the outlier ``smp``; True when the filter should re-initialise on it."""
        ref = self._ref
        self.count = self.count + 1 if ref is not None and self._consistent(ref, smp) else 1
        self._ref = smp
        return self.count >= self.reinit_after

    def _consistent(self, ref: NavSample, smp: NavSample) -> bool:
        dt = smp.stamp - ref.stamp
        if dt < 0.0:
            return False
        (n, e, d, *_), _, _, _ = propagate([ref.north, ref.east, ref.depth, ref.yaw, ref.u, ref.v, ref.w, ref.r], dt)
        return math.dist((n, e, d), (smp.north, smp.east, smp.depth)) <= self.consistency
