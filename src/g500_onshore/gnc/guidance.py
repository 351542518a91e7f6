"""LOS guidance and cascade waypoint switching (article Section 3.1, Eq. 13-17, Section 4.2).

Conventions: NED, yaw positive clockwise seen from above, radians. On the leg from
(N_k, E_k) to (N_{k+1}, E_{k+1}):

* path-tangential angle (Eq. 14): ``chi_p = atan2(E_{k+1} - E_k, N_{k+1} - N_k)``;
* cross-track error (Eq. 16): ``e = -(N - N_k) sin chi_p + (E - E_k) cos chi_p``, positive
  when the vehicle is on the RIGHT of the leg (e.g. leg north, vehicle east of it);
* along-track distance: ``s = (N - N_k) cos chi_p + (E - E_k) sin chi_p``;
* velocity-path relative angle (Eq. 15): ``chi_r = arctan(-K_P e - K_I int e)``, within
  (-90 deg, 90 deg) by construction;
* desired course (Eq. 13, sideslip beta neglected): ``psi_d = chi_p + chi_r``.

Cascade switching (Eq. 17 and Section 4.2): when the vehicle enters the sphere of acceptance
``(N_{k+1} - N)^2 + (E_{k+1} - E)^2 + (D_{k+1} - D)^2 <= R_{k+1}^2`` the course of the next leg
is selected (phase ``"turning"``: ``psi_d`` = chi_p of the next leg, the target stays at
waypoint k+1 so the position controller holds it); the next leg becomes active only once
``|wrap(psi - psi_d)| <`` the waypoint's yaw tolerance (1 deg in the article). Entering the
last waypoint's sphere ends the mission (phase ``"done"``). Once entered, the turning phase is
latched: drifting out of the sphere does not undo the course selection.

Time is passed in by the caller (seconds on any clock); nothing here reads a clock.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Mapping, Sequence

from ..params import PidGains
from ..geometry import wrap_angle

__all__ = [
    "cross_track_error",
    "along_track",
    "path_angle",
    "LosGuidance",
    "GuidanceOutput",
    "PathGuidance",
]

Point3 = tuple[float, float, float]

#: Default bound of |K_I * int e| (the integral's share of the arctan argument of Eq. 15) when
#: the gains give no finite ``integral_limit``: tan(45 deg) = 1, i.e. the integral alone may
#: ask for at most 45 deg of crab angle, more than any current the vehicle can fight needs.
DEFAULT_LOS_INTEGRAL_LIMIT = 1.0

_DEGENERATE = 1e-9   # a leg shorter than this horizontally has no course of its own [m]
_isfinite = math.isfinite
_PI = math.pi
_TWO_PI = 2.0 * math.pi
_PHASES = ("tracking", "turning", "done")


def _check_finite(**values: float) -> None:
    for k, v in values.items():
        if not math.isfinite(v):
            raise ValueError(f"guidance input '{k}' must be finite, got {v!r}")


def path_angle(start_ne: Sequence[float], end_ne: Sequence[float]) -> float:
    """chi_p of the leg start -> end (Eq. 14) [rad]."""
    return math.atan2(float(end_ne[1]) - float(start_ne[1]), float(end_ne[0]) - float(start_ne[0]))


def cross_track_error(n: float, e: float, start_ne: Sequence[float], end_ne: Sequence[float]) -> float:
    """Cross-track error e of Eq. 16, with chi_p of Eq. 14 [m]; positive right of the leg."""
    chi_p = path_angle(start_ne, end_ne)
    return -(n - float(start_ne[0])) * math.sin(chi_p) + (e - float(start_ne[1])) * math.cos(chi_p)


def along_track(n: float, e: float, start_ne: Sequence[float], end_ne: Sequence[float]) -> float:
    """Distance travelled along the leg from its start, projected on chi_p [m]."""
    chi_p = path_angle(start_ne, end_ne)
    return (n - float(start_ne[0])) * math.cos(chi_p) + (e - float(start_ne[1])) * math.sin(chi_p)


class LosGuidance:
    """chi_r of Eq. 15, with the integral of the cross-track error and anti-windup.

    The integral ``I`` is advanced by rectangles ``I += e * dt`` with ``dt`` the difference of
    the caller's times (the first call after :meth:`reset` only sets the time reference; a
    time that goes backwards is not integrated and only moves the reference). Anti-windup:
    ``I`` is clamped so that ``|K_I * I| <= integral_limit`` (``gains.integral_limit`` if
    finite, else :data:`DEFAULT_LOS_INTEGRAL_LIMIT`). With ``K_I = 0`` (Table 3) the integral
    stays 0 and the law is the article's proportional LOS.
    """

    def __init__(self, gains: PidGains, integral_limit: float | None = None) -> None:
        if not (math.isfinite(gains.kp) and gains.kp >= 0.0):
            raise ValueError(f"LOS kp must be finite and >= 0, got {gains.kp!r}")
        if not (math.isfinite(gains.ki) and gains.ki >= 0.0):
            raise ValueError(f"LOS ki must be finite and >= 0, got {gains.ki!r}")
        limit = integral_limit if integral_limit is not None else gains.integral_limit
        if limit is None or not math.isfinite(limit):
            limit = DEFAULT_LOS_INTEGRAL_LIMIT
        if limit <= 0.0:
            raise ValueError(f"LOS integral limit must be > 0, got {limit!r}")
        self.gains = gains
        self.integral_limit = float(limit)
        self.integral = 0.0
        self._t: float | None = None

    def reset(self) -> None:
        """Zero the integral and forget the time reference (at the start of each leg)."""
        self.integral = 0.0
        self._t = None

    def update(self, e: float, t: float) -> float:
        """Advance the integral to time ``t`` and return chi_r (Eq. 15) [rad]."""
        if not _isfinite(e + t):
            _check_finite(cross_track=e, t=t)
        if self._t is not None and t > self._t and self.gains.ki > 0.0:
            self.integral += e * (t - self._t)
            bound = self.integral_limit / self.gains.ki
            self.integral = min(bound, max(-bound, self.integral))
        self._t = t
        return self.chi_r(e)

    def chi_r(self, e: float) -> float:
        """chi_r = arctan(-K_P e - K_I I) with the current integral, no state change."""
        return math.atan(-self.gains.kp * e - self.gains.ki * self.integral)


@dataclass
class GuidanceOutput:
    """One guidance cycle's result.

    ``segment``: index i of the leg path[i] -> path[i+1] in :attr:`PathGuidance.path` (which
    may start with the vehicle's position, see :meth:`PathGuidance.start`); ``start``/
    ``target``: that leg's end points (N, E, D); ``chi_p``, ``chi_r``, ``psi_d`` [rad]: while
    tracking, Eq. 14, 15, 13 on the active leg; while turning, chi_p of the NEXT leg, chi_r = 0
    and psi_d = chi_p; when done, the last leg's chi_p. ``cross_track`` (Eq. 16),
    ``along_track`` and ``distance_to_target`` (3-D, Eq. 17) are always relative to the active
    leg ``start -> target``. ``active_waypoint``: index in the mission's waypoint list of
    ``target``; ``switched``: True on the cycle a new leg became active. ``yaw_error`` =
    wrap(psi - psi_d).
    """

    segment: int
    start: Point3
    target: Point3
    chi_p: float
    chi_r: float
    psi_d: float
    cross_track: float
    along_track: float
    distance_to_target: float
    phase: str
    active_waypoint: int
    n_waypoints: int
    switched: bool
    yaw_error: float = 0.0

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def _per_waypoint(name: str, values: float | Sequence[float], n: int) -> list[float]:
    if isinstance(values, (int, float)):
        out = [float(values)] * n
    else:
        out = [float(v) for v in values]
    if len(out) != n:
        raise ValueError(f"{name}: {len(out)} values for {n} waypoints")
    for i, v in enumerate(out):
        if not (math.isfinite(v) and v > 0.0):
            raise ValueError(f"{name}[{i}] must be finite and > 0, got {v!r}")
    return out


class PathGuidance:
    """Waypoint-list guidance: LOS on the active leg and cascade switching (see module text).

    ``waypoints``: the mission's (N, E, D) list; ``acceptance_radii`` (R_{k+1} of Eq. 17) and
    ``yaw_tolerances_rad``: one per waypoint, or a single number for all. A waypoint's values
    apply when it is the target: its sphere, and the yaw tolerance of the turn made there.

    Usage: :meth:`start` once with the vehicle's position, then :meth:`update` every cycle.
    :meth:`snapshot` / :meth:`restore` carry mission progress over a node restart;
    :meth:`skip_to` makes another waypoint the target. Both take effect at the next
    :meth:`update`, whose position becomes the start of the resumed leg.
    """

    def __init__(self, waypoints: Sequence[Sequence[float]], los_gains: PidGains,
                 acceptance_radii: float | Sequence[float], yaw_tolerances_rad: float | Sequence[float]) -> None:
        wps: list[Point3] = []
        for i, w in enumerate(waypoints):
            if len(w) != 3:
                raise ValueError(f"waypoints[{i}] must be (N, E, D), got {w!r}")
            p = (float(w[0]), float(w[1]), float(w[2]))
            if not all(math.isfinite(v) for v in p):
                raise ValueError(f"waypoints[{i}] must be finite, got {p!r}")
            wps.append(p)
        if not wps:
            raise ValueError("waypoints: at least one waypoint is needed")
        self.waypoints: tuple[Point3, ...] = tuple(wps)
        self.acceptance_radii = _per_waypoint("acceptance_radii", acceptance_radii, len(wps))
        self.yaw_tolerances = _per_waypoint("yaw_tolerances_rad", yaw_tolerances_rad, len(wps))
        self.los = LosGuidance(los_gains)
        # Path actually flown: points and the mission index of each (-1 = a start position).
        self._path: list[Point3] = []
        self._index: list[int] = []
        self._seg = 0
        self._phase = "tracking"
        self._started = False
        self._pending: tuple[str, int] | None = None
        # per-leg (course, has horizontal extent) of the path they were computed for
        self._legs_of: list[Point3] | None = None
        self._legs: dict[int, tuple[float, bool]] = {}

    # ------------------------------------------------------------------ properties
    @property
    def n_waypoints(self) -> int:
        return len(self.waypoints)

    @property
    def path(self) -> tuple[Point3, ...]:
        """Points of the path being flown (the mission's waypoints, maybe after a start point)."""
        return tuple(self._path)

    @property
    def started(self) -> bool:
        return self._started

    @property
    def phase(self) -> str:
        if self._pending is not None:
            return self._pending[0]
        return self._phase if self._started else "tracking"

    @property
    def active_waypoint(self) -> int:
        """Mission index of the current target (the first waypoint before :meth:`start`)."""
        if self._pending is not None:
            return self._pending[1]
        return self._index[self._seg + 1] if self._started else 0

    # ------------------------------------------------------------------ set-up
    def _inside(self, k: int, n: float, e: float, d: float) -> bool:
        """Eq. 17 for mission waypoint k."""
        wn, we, wd = self.waypoints[k]
        return (wn - n) ** 2 + (we - e) ** 2 + (wd - d) ** 2 <= self.acceptance_radii[k] ** 2

    def _build(self, phase: str, k: int, position: Point3) -> None:
        """Make mission waypoint k the target in ``phase``; the leg starts at ``position``
        (tracking) or at waypoint k-1 (turning, so the reported cross-track keeps its leg)."""
        n = self.n_waypoints
        if phase == "done":
            k = n - 1
            prev = self.waypoints[k - 1] if k >= 1 else position
            self._path, self._index = [prev, self.waypoints[k]], [k - 1 if k >= 1 else -1, k]
        elif phase == "turning" and k < n - 1:
            if k >= 1:
                self._path = list(self.waypoints[k - 1:])
                self._index = list(range(k - 1, n))
            else:  # turning at waypoint 0 after a leg from a start position
                self._path = [position] + list(self.waypoints)
                self._index = [-1] + list(range(n))
        else:
            phase = "tracking"  # ("turning" at the last waypoint cannot happen: that is "done")
            self._path = [position] + list(self.waypoints[k:])
            self._index = [-1] + list(range(k, n))
        self._seg = 0
        self._phase = phase
        self._started = True
        self.los.reset()

    def start(self, position: Sequence[float], t: float) -> None:
        """Begin the mission from ``position`` (N, E, D) at time ``t``.

        If the vehicle is inside the first waypoint's sphere (Eq. 17) the first leg is
        waypoint 0 -> 1; otherwise the first leg runs from the current position to waypoint 0
        (the position is prepended to :attr:`path`; mission indices keep their meaning).
        """
        p = (float(position[0]), float(position[1]), float(position[2]))
        _check_finite(north=p[0], east=p[1], depth=p[2], t=float(t))
        self._pending = None
        if self._inside(0, *p):
            if self.n_waypoints == 1:
                self._build("done", 0, p)
                return
            self._path = list(self.waypoints)
            self._index = list(range(self.n_waypoints))
            self._seg, self._phase, self._started = 0, "tracking", True
            self.los.reset()
        else:
            self._build("tracking", 0, p)

    def snapshot(self) -> dict[str, Any]:
        """Mission progress as plain data (JSON/YAML/ROS-parameter friendly)."""
        return {
            "version": 1,
            "active_waypoint": self.active_waypoint,
            "phase": self.phase,
            "n_waypoints": self.n_waypoints,
            "waypoints": [list(w) for w in self.waypoints],
        }

    def restore(self, state: Mapping[str, Any]) -> None:
        """Resume from a :meth:`snapshot` of the same mission (ValueError otherwise).

        The active waypoint and phase are kept; the next :meth:`update`'s position is the start
        of the resumed leg (a "turning" state resumes the turn at its waypoint).
        """
        if not isinstance(state, Mapping):
            raise ValueError(f"guidance snapshot must be a mapping, got {type(state).__name__}")
        try:
            k = state["active_waypoint"]
            phase = state["phase"]
            n = state["n_waypoints"]
        except KeyError as exc:
            raise ValueError(f"guidance snapshot lacks '{exc.args[0]}'") from None
        if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < self.n_waypoints:
            raise ValueError(f"guidance snapshot: active_waypoint {k!r} not in 0..{self.n_waypoints - 1}")
        if phase not in _PHASES:
            raise ValueError(f"guidance snapshot: phase {phase!r} not one of {', '.join(_PHASES)}")
        if n != self.n_waypoints:
            raise ValueError(f"guidance snapshot is of a mission with {n} waypoints, this one has "
                             f"{self.n_waypoints}")
        wps = state.get("waypoints")
        if wps is not None:
            try:
                same = len(wps) == self.n_waypoints and all(
                    math.dist(tuple(map(float, a)), b) < 1e-6 for a, b in zip(wps, self.waypoints))
            except (TypeError, ValueError):
                same = False
            if not same:
                raise ValueError("guidance snapshot is of another mission (waypoints differ)")
        self._pending = (str(phase), int(k))

    def skip_to(self, index: int) -> None:
        """Make mission waypoint ``index`` the target, from the position of the next update."""
        if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < self.n_waypoints:
            raise ValueError(f"skip_to: waypoint index {index!r} not in 0..{self.n_waypoints - 1}")
        self._pending = ("tracking", index)

    # ------------------------------------------------------------------ cycle
    def _leg(self, i: int) -> tuple[float, bool]:
        """(:meth:`_leg_course`, whether the leg has a horizontal extent) of path leg i,
        computed once per path (a path list is replaced, never changed in place)."""
        if self._legs_of is not self._path:
            self._legs_of, self._legs = self._path, {}
        leg = self._legs.get(i)
        if leg is None:
            a, b = self._path[i], self._path[i + 1]
            leg = self._legs[i] = (self._leg_course(i), math.hypot(b[0] - a[0], b[1] - a[1]) > _DEGENERATE)
        return leg

    def _leg_course(self, i: int) -> float:
        """chi_p of path leg i; a leg with no horizontal extent (e.g. a pure descent onto a
        waypoint) takes the course of the nearest following, else preceding, proper leg."""
        order = list(range(i, len(self._path) - 1)) + list(range(i - 1, -1, -1))
        for j in order:
            a, b = self._path[j], self._path[j + 1]
            if math.hypot(b[0] - a[0], b[1] - a[1]) > _DEGENERATE:
                return path_angle(a, b)
        return 0.0

    def _output(self, n: float, e: float, d: float, psi: float, t: float, switched: bool) -> GuidanceOutput:
        i = self._seg
        a, b = self._path[i], self._path[i + 1]
        chi_leg, proper = self._leg(i)
        s, c = math.sin(chi_leg), math.cos(chi_leg)
        xte = -(n - a[0]) * s + (e - a[1]) * c          # Eq. 16
        ate = (n - a[0]) * c + (e - a[1]) * s
        dist = math.sqrt((b[0] - n) ** 2 + (b[1] - e) ** 2 + (b[2] - d) ** 2)
        if self._phase == "tracking":
            chi_p = chi_leg
            if proper:
                chi_r = self.los.update(xte, t)            # Eq. 15
            else:
                chi_r = 0.0
            psi_d = (chi_p + chi_r + _PI) % _TWO_PI - _PI  # Eq. 13, beta neglected (wrap_angle)
        elif self._phase == "turning":
            chi_p = self._leg(i + 1)[0]
            chi_r = 0.0
            psi_d = (chi_p + _PI) % _TWO_PI - _PI
        else:
            chi_p, chi_r = chi_leg, 0.0
            psi_d = (chi_p + _PI) % _TWO_PI - _PI
        # positional, in field order: segment, start, target, chi_p, chi_r, psi_d, cross_track,
        # along_track, distance_to_target, phase, active_waypoint, n_waypoints, switched, yaw_error
        return GuidanceOutput(i, a, b, chi_p, chi_r, psi_d, xte, ate, dist, self._phase, self._index[i + 1],
                              len(self.waypoints), switched, (psi - psi_d + _PI) % _TWO_PI - _PI)

    def update(self, t: float, n: float, e: float, d: float, psi: float) -> GuidanceOutput:
        """One guidance cycle at time ``t`` with the vehicle at (n, e, d), heading ``psi``.

        Not started yet: starts here. Applies a pending :meth:`restore` / :meth:`skip_to`.
        """
        t, n, e, d, psi = float(t), float(n), float(e), float(d), float(psi)
        if not _isfinite(t + n + e + d + psi):      # (a sum that overflows is checked one by one)
            _check_finite(t=t, north=n, east=e, depth=d, yaw=psi)
        switched = False
        if self._pending is not None:
            phase, k = self._pending
            self._pending = None
            self._build(phase, k, (n, e, d))
            switched = True
        elif not self._started:
            self.start((n, e, d), t)
            switched = True
        if self._phase == "tracking":
            target_k = self._index[self._seg + 1]
            if self._inside(target_k, n, e, d):            # Eq. 17
                last = self._seg + 1 == len(self._path) - 1
                self._phase = "done" if last else "turning"
        if self._phase == "turning":
            target_k = self._index[self._seg + 1]
            chi_next = self._leg(self._seg + 1)[0]
            if abs(wrap_angle(psi - chi_next)) < self.yaw_tolerances[target_k]:
                self._seg += 1
                self._phase = "tracking"
                self.los.reset()
                switched = True
                # The new leg's target may already hold (very short leg): handled next cycle.
        return self._output(n, e, d, psi, t, switched)
