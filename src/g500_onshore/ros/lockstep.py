"""Lockstep of the simulated vehicle with the onshore bridge (no rospy here: plain bookkeeping).

As PX4's SITL lockstep and Gazebo do, the simulator that owns ``/clock`` does not let
simulated time run ahead of the graph. :class:`LockstepGate` answers one question for
``sim_vehicle_node`` before each model step: may the clock advance beyond ``t`` now?

It may not while

1. **the bridge has not answered its cycle**: the newest setpoint stamp known (a setpoint
   that reached the vehicle, or one the link emulator reports it received) is a whole control
   period ``period`` or more behind ``t`` (``t - newest >= period - dt / 2``), i.e. the clock
   stands on a control tick the bridge has not computed yet;
2. **a setpoint is due and not there**: the link emulator reported a setpoint (stamp, arrival
   time) in flight, its arrival time is ``<= t``, and it has not reached the vehicle yet (the
   emulator delivers on the ``/clock`` message of that time; a process starved of CPU delays
   it in wall time only).

3. **navigation the link emulator holds is due and not delivered** (issue 21): the emulator
   reported a navigation message (stamp, arrival time) and its arrival is ``<= t``, but the
   emulator has not said yet that it delivered everything due up to that arrival (its
   ``delivered`` watermark, published after each delivery round, is below it);
4. **navigation the vehicle published has not reached the emulator**: a fix stamped half a
   control period or more before ``t`` that the emulator has not reported yet (a starved
   emulator would otherwise relay it late, and the bridge would see it stale in simulated
   time only). Conditions 3 and 4 hold only while an emulator reports navigation (the first
   report turns them on; a guard expiry turns them off until the next report: a dead
   emulator must not cost a guard per fix).
5. **navigation due at the bridge has not been received by it**: a fix due ashore (delivered
   by the emulator at its arrival time; without an emulator, published by the vehicle) two
   control periods or more before ``t`` is newer than the newest navigation stamp the bridge
   says it has received and processed (its ``~navigation_received``, published as each fix is
   processed, not at its cycles: a wait on a cycle's report would stand the clock before the
   cycle that sends it): a bridge whose receiving thread lacked CPU would otherwise see the
   fix stale in simulated time only. A lost fix is covered by the next one received. Only
   while the bridge reports (a guard expiry turns it off until its next report).

A cycle in which the bridge sent nothing (its ``mission_progress`` record says ``"sent":
"nothing"``: idle, paused, body_force before the link's transit is measured, or silent while
the vehicle's own safety acts) or a body force request (stamped at its send time in the
vehicle's clock, which names no tick when a clock offset is corrected) is answered by that
record (:func:`progress_answer`): the clock need not wait for a message that will not come
(it would otherwise cost a guard per cycle).

A setpoint (or body force request) the link model lost (random loss, outage) is reported as
lost: it answers the cycle and is never waited for, so loss never stalls the clock; a lost
navigation message is reported as lost too and never waited for. When a wait lasts longer than
the caller's wall-clock guard, :meth:`expire` releases it: the cycle counts as answered and what
was overdue is forgotten, so the clock advances to the next control tick and waits there again
(a bridge that was stopped, restarted, or never started does not freeze the simulation, and
simulated time barely moves without it: one control period per guard).

Times are simulated seconds (the vehicle's clock); the caller measures the wall-clock guard.
"""
from __future__ import annotations

import json
import math

__all__ = ["LockstepGate", "stamp_key", "progress_answer", "BRIDGE_RECEIVED_TOPIC"]

#: Where the bridge says which navigation it has received (its ``~navigation_received``).
BRIDGE_RECEIVED_TOPIC = "/onshore/navigation_received"


#: [s] a stamp the bridge reports received matches the vehicle's float time within this
ACK_TOLERANCE = 1e-6


def stamp_key(stamp: float) -> int:
    """A stamp as whole nanoseconds (what a ROS time holds): the key matching a setpoint the
    link emulator reported with the one that arrives."""
    return int(round(float(stamp) * 1e9))


def _finite(value: object) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return None
    return float(value)


def progress_answer(progress_json: str) -> float | None:
    """The cycle a bridge ``mission_progress`` record answers: its time ``t`` when that cycle
    sent nothing or a body force request (``"sent"``: ``nothing`` / ``body_force``); None when
    it sent setpoints (they carry their cycle's time and answer it themselves) or the record
    cannot be read."""
    if '"nothing"' not in progress_json and '"body_force"' not in progress_json:
        return None                          # the common case, without parsing
    try:
        rec = json.loads(progress_json)
    except ValueError:
        return None
    if not isinstance(rec, dict) or rec.get("sent") not in ("nothing", "body_force"):
        return None
    return _finite(rec.get("t"))


def _nav_key(stamp: float) -> int:
    """A navigation stamp to the microsecond (the vehicle's float time and the ROS time it
    became may differ by a nanosecond of rounding)."""
    return int(round(float(stamp) * 1e6))


class LockstepGate:
    """Bookkeeping of the bridge's answers and the setpoints in flight (see the module docstring).

    ``period``: the bridge's control period [s] (``1 / controller.rate_hz``); ``dt``: the
    simulator's step [s]; ``start``: the simulated time the clock starts at (the first cycle
    awaited is the first tick after it).
    """

    def __init__(self, period: float, dt: float, start: float = 0.0) -> None:
        for name, v in (("period", period), ("dt", dt)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError(f"lockstep {name} must be a positive number, got {v!r}")
        if not math.isfinite(start):
            raise ValueError(f"lockstep start must be finite, got {start!r}")
        self.period = float(period)
        self.dt = float(dt)
        self.newest = float(start)          # newest answered cycle (setpoint stamp) [s]
        self._in_flight: dict[int, list[float]] = {}   # stamp key -> arrival times
        self._early: dict[int, int] = {}    # arrived before the emulator's report: key -> count
        self.answers = 0
        self.lost = 0
        self.expired = 0
        # navigation through the link emulator (conditions 3 and 4)
        self.nav_active = False             # an emulator reports navigation
        self._nav_published: dict[int, float] = {}   # stamp key -> stamp, not reported yet
        self._nav_in_flight: list[tuple[float, float]] = []   # (arrival, stamp) not delivered yet
        self.delivered = -math.inf          # the emulator delivered everything due up to this
        self.nav_lost = 0
        # navigation received by the bridge (condition 5)
        self.ack_active = False             # the bridge reports what it received
        self.received = -math.inf           # the newest navigation stamp the bridge processed
        self.ack_margin = 2.0 * self.period  # [s] after it is due ashore
        self._ack_wait: list[tuple[float, float]] = []        # (due ashore, stamp) not received yet

    # ------------------------------------------------------------------ what happened
    def answer(self, stamp: float, now: float) -> None:
        """The bridge answered the cycle stamped ``stamp`` (stamps later than ``now``, the
        vehicle's clock, are taken as ``now``: a foreign clock cannot open the gate ahead)."""
        if not math.isfinite(stamp):
            return
        self.answers += 1
        self.newest = max(self.newest, min(float(stamp), float(now)))

    def in_flight(self, stamp: float, arrival: float | None, now: float) -> None:
        """The link emulator received the setpoint stamped ``stamp``: it reaches the vehicle at
        ``arrival`` (None or NaN: the link lost it)."""
        self.answer(stamp, now)
        if arrival is None or not math.isfinite(arrival):
            self.lost += 1
            return
        key = stamp_key(stamp)
        if self._early.get(key):
            self._early[key] -= 1
            if not self._early[key]:
                del self._early[key]
            return
        self._in_flight.setdefault(key, []).append(float(arrival))

    def arrived(self, stamp: float, now: float) -> None:
        """A setpoint stamped ``stamp`` reached the vehicle (directly, or through the emulator)."""
        if not math.isfinite(stamp):
            return
        self.answer(stamp, now)
        key = stamp_key(stamp)
        arrivals = self._in_flight.get(key)
        if arrivals:
            arrivals.pop(0)
            if not arrivals:
                del self._in_flight[key]
        elif len(self._early) < 1000:       # the report may come after the message itself
            self._early[key] = self._early.get(key, 0) + 1

    def nav_published(self, stamp: float) -> None:
        """The vehicle published a navigation message stamped ``stamp`` (awaited by the emulator
        only while it reports navigation)."""
        if not math.isfinite(stamp):
            return
        if self.nav_active:
            if len(self._nav_published) < 10000:
                self._nav_published[_nav_key(stamp)] = float(stamp)
        elif self.ack_active:               # no emulator in between: due ashore at once
            self._await_bridge(float(stamp), float(stamp))

    def nav_in_flight(self, stamp: float, arrival: float | None) -> None:
        """The link emulator received the navigation message stamped ``stamp``: it reaches the
        shore at ``arrival`` (None or NaN: the link lost it)."""
        if not self.nav_active:
            self._ack_wait.clear()          # published fixes go through the emulator after all
        self.nav_active = True
        self._nav_published.pop(_nav_key(stamp), None)
        if arrival is None or not math.isfinite(arrival):
            self.nav_lost += 1
            return
        if arrival > self.delivered:
            self._nav_in_flight.append((float(arrival), float(stamp)))
        else:
            self._await_bridge(float(arrival), float(stamp))

    def nav_delivered(self, until: float) -> None:
        """The link emulator delivered every message due up to ``until`` (its clock)."""
        if not math.isfinite(until):
            return
        self.delivered = max(self.delivered, float(until))
        if self._nav_in_flight:
            kept = []
            for a, s in self._nav_in_flight:
                if a > self.delivered:
                    kept.append((a, s))
                else:
                    self._await_bridge(a, s)
            self._nav_in_flight = kept

    def bridge_received(self, stamp: float) -> None:
        """The bridge reports the newest navigation stamp it has received and processed."""
        if not math.isfinite(stamp):
            return
        self.ack_active = True
        self.received = max(self.received, float(stamp))
        if self._ack_wait:
            self._ack_wait = [w for w in self._ack_wait if w[1] > self.received + ACK_TOLERANCE]

    def _await_bridge(self, due: float, stamp: float) -> None:
        if self.ack_active and stamp > self.received + ACK_TOLERANCE and len(self._ack_wait) < 10000:
            self._ack_wait.append((due, stamp))

    # ------------------------------------------------------------------ the decision
    def blocked(self, t: float) -> str | None:
        """Why the clock may not advance beyond ``t`` yet (None: it may)."""
        if t - self.newest >= self.period - 0.5 * self.dt:
            return f"the bridge's cycle at t = {t:.2f} s"
        due = self._due(t)
        if due is not None:
            return f"the setpoints due at t = {due:.3f} s"
        if self.nav_active:
            nav = min((a for a, _ in self._nav_in_flight if a <= t), default=None)
            if nav is not None:
                return f"the navigation due ashore at t = {nav:.3f} s"
            late = t - 0.5 * self.period + 0.5 * self.dt
            sent = min((s for s in self._nav_published.values() if s <= late), default=None)
            if sent is not None:
                return f"the link emulator's receipt of the navigation stamped {sent:.3f} s"
        if self.ack_active and self._ack_wait:
            late = t - self.ack_margin + 0.5 * self.dt
            waited = min((s for due, s in self._ack_wait if due <= late and s > self.received + ACK_TOLERANCE),
                         default=None)
            if waited is not None:
                return f"the bridge's receipt of the navigation stamped {waited:.3f} s"
        return None

    def _due(self, t: float) -> float | None:
        first = None
        for arrivals in self._in_flight.values():
            for a in arrivals:
                if a <= t and (first is None or a < first):
                    first = a
        return first

    def expire(self, t: float) -> None:
        """The wall-clock guard expired while blocked at ``t``: the cycle at ``t`` counts as
        answered and what was overdue is forgotten (the next hold is one period later)."""
        self.expired += 1
        self.newest = max(self.newest, float(t))
        for key in [k for k, arr in self._in_flight.items() if any(a <= t for a in arr)]:
            kept = [a for a in self._in_flight[key] if a > t]
            if kept:
                self._in_flight[key] = kept
            else:
                del self._in_flight[key]
        if self._nav_in_flight or self._nav_published:
            # an emulator that stopped answering: stop waiting on it until it reports again
            self.nav_active = False
            self._nav_in_flight = [w for w in self._nav_in_flight if w[0] > t]
            self._nav_published.clear()
        if self._ack_wait:
            # a bridge that stopped saying what it received: stop waiting on it until it does
            self.ack_active = False
            self._ack_wait.clear()

    def pending(self) -> int:
        """Setpoints reported in flight and not arrived yet."""
        return sum(len(a) for a in self._in_flight.values())

    def nav_pending(self) -> int:
        """Navigation messages reported in flight and not delivered yet."""
        return len(self._nav_in_flight)
