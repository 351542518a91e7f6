"""The quay's live summary of a running bridge (``g500 monitor``): what the operator glances at.

:class:`LiveMonitor` is fed what the ROS graph carries — the bridge's mission progress, the
navigation it receives, the setpoints it sends, its estimate (odometry) — each with the time it
arrived, and :meth:`LiveMonitor.summary` answers, at any time ``now``:

* who drives (joystick, stop, safety, autonomy, idle) and the mission state; waypoint k of n
  (counted from 1, as the operator does) and the phase;
* cross-track error (Eq. 16) and depth error (estimate depth − target depth);
* elapsed mission time and ETA: from the mission's start as the bridge knows it and the path
  remaining it reports (``mission_start``, ``path_remaining``, ``path_length`` of the progress
  record, issue 21), so a monitor started mid-mission is right at once: the bridge's ETA
  (path remaining at its mean tracking speed plus the turns to come, ``gnc/eta.py``). Records without them (an older bridge): from the first
  autonomy record seen and the share of legs behind plus the along-track part of the active one;
* navigation age (now − the newest fix's ``header.stamp``) and rate, setpoint rate, over the
  last ``window`` seconds;
* link loss estimate: the share of navigation fixes missing from the stream, from their
  stamps (the navigator publishes at a steady rate: gaps longer than 1.5 periods count their
  missing fixes; the period is the median interval);
* saturation share of the recent cycles; the last safety reason with its time;
* a COLA2 vehicle's side (issue 20, from the progress record): the output mode, the
  heartbeat's age, the captain's state and the vehicle's recovery action.

Time is passed in (ROS time: simulated under ``/use_sim_time``); nothing here reads a clock
or imports rospy. :func:`render` makes the one-screen text; ``ros/monitor.py`` is the node.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import asdict, dataclass
from typing import Any, Mapping, Sequence

from ..records import Progress, waypoint_number

__all__ = ["LiveMonitor", "MonitorSummary", "mission_clock", "mission_fraction", "render"]

_SAFETY_DRIVERS = ("safety", "stop")


def mission_fraction(progress: Any) -> float:
    """Share of the mission flown, 0..1: legs behind plus the along-track part of the active
    one, from a progress record (a :class:`~g500_onshore.records.Progress` or its JSON mapping:
    active_waypoint, n_waypoints, start, target, along_track, phase)."""
    if isinstance(progress, Mapping):
        get = progress.get
    else:
        def get(key: str, default: Any = None) -> Any:
            return getattr(progress, key, default)
    if get("phase") == "done":
        return 1.0
    try:
        k, n = int(get("active_waypoint") or 0), int(get("n_waypoints") or 0)
    except (TypeError, ValueError):
        return 0.0
    if n < 2 or k < 1:
        return 0.0
    start, target, along = get("start"), get("target"), get("along_track")
    part = 0.0
    if start and target and isinstance(along, (int, float)) and math.isfinite(along):
        leg = math.dist(start[:2], target[:2])
        part = min(1.0, max(0.0, along / leg)) if leg > 0 else 1.0
    return min(1.0, (k - 1 + part) / (n - 1))


def mission_clock(p: Mapping[str, Any], t_first_auto: float | None = None) -> tuple[float | None, float | None]:
    """(elapsed, ETA) [s] of the mission from a progress record's mapping.

    With the bridge's ``mission_start``: elapsed = t - mission_start, and ETA the bridge's
    ``eta`` (:mod:`~g500_onshore.gnc.eta`), else path remaining x elapsed / path flown (the
    mean speed along the path so far; None until 2 % of the path is flown). Otherwise (older records) elapsed counts from ``t_first_auto``,
    the first autonomy record seen, and ETA from :func:`mission_fraction`."""
    t_rec = _finite(p.get("t"))
    done = p.get("phase") == "done"
    start = _finite(p.get("mission_start"))
    remaining, length = _finite(p.get("path_remaining")), _finite(p.get("path_length"))
    if t_rec is not None and start is not None:
        elapsed = max(0.0, t_rec - start)
        if done:
            return elapsed, 0.0
        eta = _finite(p.get("eta"))
        if eta is not None:                    # the bridge's own (gnc/eta.py: speed and turns)
            return elapsed, eta
        if remaining is None or length is None or length <= 0.0:
            return elapsed, None
        flown = length - remaining
        if flown < 0.02 * length or elapsed <= 0.0:
            return elapsed, None
        return elapsed, remaining * elapsed / flown
    elapsed = (t_rec - t_first_auto) if (t_rec is not None and t_first_auto is not None) else None
    if done:
        return elapsed, 0.0
    frac = mission_fraction(p) if p else 0.0
    if elapsed is not None and frac > 0.05:
        return elapsed, elapsed / frac - elapsed
    return elapsed, None


@dataclass(frozen=True)
class MonitorSummary:
    """One refresh of ``g500 monitor`` (``--json`` prints it as one object per line)."""

    t: float
    driver: str | None
    mission_state: str | None
    waypoint: int | None          # 1-based, as the operator counts
    n_waypoints: int | None
    phase: str | None
    cross_track: float | None     # [m]
    depth_error: float | None     # [m], positive: deeper than the target
    elapsed: float | None         # [s] since autonomy first drove
    eta: float | None             # [s]
    nav_age: float | None         # [s]
    nav_rate: float | None        # [Hz]
    setpoint_rate: float | None   # [Hz]
    link_loss: float | None       # share of navigation fixes missing, 0..1
    saturation: float | None      # share of recent cycles with saturated thrusters
    safety_reason: str | None
    safety_at: float | None       # [s] when that reason was last seen
    reason: str | None            # the bridge's current reason for withholding thrust, if any
    output_mode: str | None = None      # setpoints | body_force (issue 20)
    heartbeat_age: float | None = None  # [s] since the vehicle's teleoperation heartbeat
    captain: str | None = None          # the vehicle's captain state
    vehicle_recovery: str | None = None  # the vehicle's newest recovery action
    # strangers on our topics (issue 21, from the bridge's /diagnostics): navigation ignored per
    # publisher, and the other publishers on the bridge's output topics
    navigation_ignored: dict[str, int] | None = None
    output_strangers: tuple[str, ...] | None = None
    output_expected: tuple[str, ...] | None = None

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def _finite(x: Any) -> float | None:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


class LiveMonitor:
    """Aggregates the graph's messages; see the module docstring."""

    def __init__(self, window: float = 10.0) -> None:
        if not window > 0:
            raise ValueError(f"window must be > 0, got {window!r}")
        self.window = float(window)
        self._progress: dict[str, Any] | None = None
        self._progress_times: deque[tuple[float, bool]] = deque()
        self._nav: deque[tuple[float, float]] = deque()        # (arrival, stamp)
        self._sp: deque[float] = deque()
        self._depth: float | None = None
        self._t_auto: float | None = None
        self._safety: tuple[str, float] | None = None
        self._nav_ignored: dict[str, int] | None = None
        self._outputs: tuple[tuple[str, ...], tuple[str, ...]] | None = None

    def _trim(self, q: deque, now: float, key: Any = None) -> None:
        lo = now - self.window
        while q and (q[0] if key is None else key(q[0])) < lo:
            q.popleft()

    # ------------------------------------------------------------------ feeds
    def on_progress(self, now: float, record: Mapping[str, Any]) -> None:
        """A mission_progress record (the bridge's JSON, old or new field names: read as
        :meth:`Progress.labels` reads them)."""
        rec = dict(record)
        self._progress = rec
        driver = Progress.labels(rec)[0].value
        t = _finite(rec.get("t"))
        if driver == "autonomy" and self._t_auto is None and t is not None:
            self._t_auto = t
        self._progress_times.append((now, bool(rec.get("saturated"))))
        self._trim(self._progress_times, now, key=lambda x: x[0])
        reason = rec.get("reason") or ""
        if driver in _SAFETY_DRIVERS and reason:
            self._safety = (str(reason), now)

    def on_diagnostics(self, statuses: Sequence[tuple[str, Mapping[str, str]]]) -> None:
        """The bridge's ``/diagnostics`` statuses as (name, values): its navigation access
        (``ignored <node>`` counts) and its output topics (``stranger <node>`` /
        ``expected <node>``)."""
        for name, values in statuses:
            if name.endswith(": navigation access"):
                ignored = {}
                for k, v in values.items():
                    if k.startswith("ignored "):
                        try:
                            ignored[k[len("ignored "):]] = int(float(v))
                        except ValueError:
                            continue
                self._nav_ignored = ignored
            elif name.endswith(": output topics"):
                self._outputs = (tuple(sorted(k[len("stranger "):] for k in values if k.startswith("stranger "))),
                                 tuple(sorted(k[len("expected "):] for k in values if k.startswith("expected "))))

    def on_navigation(self, now: float, stamp: float) -> None:
        """A navigation fix arrived at ``now`` with ``header.stamp`` = ``stamp``."""
        if math.isfinite(now) and math.isfinite(stamp):
            self._nav.append((now, stamp))
            self._trim(self._nav, now, key=lambda x: x[0])

    def on_setpoints(self, now: float) -> None:
        self._sp.append(now)
        self._trim(self._sp, now)

    def on_estimate(self, now: float, depth: float) -> None:
        """The bridge's estimate (odometry): its depth gives the depth error."""
        if math.isfinite(depth):
            self._depth = float(depth)

    # ------------------------------------------------------------------ answer
    def _rate(self, times: Sequence[float], now: float) -> float | None:
        """Messages per second over the window: (n - 1) / (last - first); a stream that stopped
        (nothing for 3 mean intervals) reports n / window instead, which decays to 0."""
        inside = [t for t in times if t >= now - self.window]
        if not inside:
            return 0.0 if times or self._progress is not None else None
        if len(inside) < 2 or inside[-1] <= inside[0]:
            return len(inside) / self.window
        mean = (inside[-1] - inside[0]) / (len(inside) - 1)
        if now - inside[-1] > 3.0 * mean:
            return len(inside) / self.window
        return 1.0 / mean

    def _loss(self) -> float | None:
        stamps = sorted(s for _, s in self._nav)
        if len(stamps) < 5:
            return None
        gaps = [b - a for a, b in zip(stamps, stamps[1:]) if b > a]
        if not gaps:
            return None
        period = sorted(gaps)[len(gaps) // 2]
        if period <= 0:
            return None
        missing = sum(max(0, round(g / period) - 1) for g in gaps if g > 1.5 * period)
        return missing / (missing + len(stamps))

    def summary(self, now: float) -> MonitorSummary:
        self._trim(self._nav, now, key=lambda x: x[0])
        self._trim(self._sp, now)
        self._trim(self._progress_times, now, key=lambda x: x[0])
        p = self._progress or {}
        k = p.get("active_waypoint")
        n = p.get("n_waypoints")
        k = int(k) if isinstance(k, (int, float)) and not isinstance(k, bool) else None
        n = int(n) if isinstance(n, (int, float)) and not isinstance(n, bool) else None
        target = p.get("target")
        depth_err = None
        if self._depth is not None and isinstance(target, (list, tuple)) and len(target) >= 3:
            t3 = _finite(target[2])
            depth_err = None if t3 is None else self._depth - t3
        elapsed, eta = mission_clock(p, self._t_auto)
        nav_age = (now - self._nav[-1][1]) if self._nav else None
        sats = [s for _, s in self._progress_times]
        driver = state = None
        if p:
            source, mission_state, _ = Progress.labels(p)
            driver, state = source.value, mission_state.value
        return MonitorSummary(
            t=now, driver=driver, mission_state=state,
            waypoint=None if k is None or n is None else waypoint_number(k, n), n_waypoints=n,
            phase=p.get("phase"), cross_track=_finite(p.get("cross_track")), depth_error=depth_err,
            elapsed=elapsed, eta=eta, nav_age=nav_age,
            nav_rate=self._rate([a for a, _ in self._nav], now), setpoint_rate=self._rate(list(self._sp), now),
            link_loss=self._loss(), saturation=(sum(sats) / len(sats)) if sats else None,
            safety_reason=self._safety[0] if self._safety else None,
            safety_at=self._safety[1] if self._safety else None,
            reason=p.get("reason") or None,
            output_mode=p.get("output_mode") or None, heartbeat_age=_finite(p.get("heartbeat_age")),
            captain=p.get("captain") or None, vehicle_recovery=p.get("vehicle_recovery") or None,
            navigation_ignored=None if self._nav_ignored is None else dict(self._nav_ignored),
            output_strangers=None if self._outputs is None else self._outputs[0],
            output_expected=None if self._outputs is None else self._outputs[1],
        )


def _f(x: float | None, fmt: str, unit: str = "") -> str:
    return "--" if x is None else f"{x:{fmt}}{unit}"


def render(s: MonitorSummary) -> str:
    """The one screen of ``g500 monitor`` (plain text, a few lines)."""
    wp = "--" if s.waypoint is None else f"{s.waypoint}/{s.n_waypoints}"
    lines = [
        f"g500 monitor  t = {s.t:9.1f} s   driver {s.driver or '--':9s} mission {s.mission_state or '--':9s}"
        f" waypoint {wp:7s} {s.phase or '':8s}",
        f"  cross-track {_f(s.cross_track, '+.3f', ' m'):>10s}   depth error {_f(s.depth_error, '+.3f', ' m'):>10s}"
        f"   elapsed {_f(s.elapsed, '.0f', ' s'):>7s}   ETA {_f(s.eta, '.0f', ' s'):>7s}",
        f"  navigation age {_f(s.nav_age, '.2f', ' s'):>8s} rate {_f(s.nav_rate, '.1f', ' Hz'):>8s}"
        f"   setpoints {_f(s.setpoint_rate, '.1f', ' Hz'):>8s}   link loss {_f(None if s.link_loss is None else 100 * s.link_loss, '.1f', ' %'):>7s}"
        f"   saturated {_f(None if s.saturation is None else 100 * s.saturation, '.0f', ' %'):>5s}",
        f"  last safety: {s.safety_reason or 'none'}" + (f" (at t = {s.safety_at:.1f} s)" if s.safety_at is not None else ""),
    ]
    if s.output_mode or s.captain or s.vehicle_recovery or s.heartbeat_age is not None:
        lines.append(f"  vehicle: output {s.output_mode or '--'}   heartbeat {_f(s.heartbeat_age, '.1f', ' s ago')}"
                     f"   captain {s.captain or '--'}   recovery {s.vehicle_recovery or '--'}")
    if s.navigation_ignored:
        lines.append("  navigation ignored from " + ", ".join(f"{k} ({v})" for k, v in sorted(s.navigation_ignored.items())))
    if s.output_strangers:
        lines.append("  other publishers on our outputs: " + ", ".join(s.output_strangers))
    if s.output_expected:
        lines.append("  COLA2 nodes on our outputs (expected): " + ", ".join(s.output_expected))
    if s.reason and s.reason != s.safety_reason:
        lines.append(f"  now: {s.reason}")
    return "\n".join(lines)
