"""WiFi gateway-buoy link emulator: relays topics through :class:`~g500_onshore.vehicle.link.LinkModel`.

Each relay subscribes one topic as ``rospy.AnyMsg`` (no deserialisation) and republishes the
raw bytes on another topic with the same type, md5sum and definition (taken from the first
message's connection header), after the link model's delay and jitter, minus its random loss
and outages. Stamps are untouched, so the receiver sees the delay as it would over the buoy.
In-order delivery (one TCP stream) is the link model's default.

Parameters (private):

* ``scenario`` (paper/harsh/file) and ``link`` (``{delay, jitter, loss, outages}`` overriding the
  scenario's link section), ``seed`` (relay i uses seed + i);
* ``relays``: a list of ``{name, from, to}`` (optionally with its own ``delay``, ``jitter``,
  ``loss``, ``outages``, ``reorder``). Default: navigation vehicle -> shore
  (``/girona500/navigator/navigation`` -> ``/shore/girona500/navigator/navigation``) and
  setpoints shore -> vehicle (``/shore/girona500/controller/thruster_setpoints`` ->
  ``/girona500/controller/thruster_setpoints``);
* ``poll_period`` (0.01 s of ROS time): how often arrivals are delivered on the wall clock
  (under ``/use_sim_time`` they are delivered on every ``/clock`` message instead);
* ``ledger_topic`` (``/girona500/sim/link_ledger``).

Outage times are ROS times (simulated seconds under ``/use_sim_time``).

Send time. A message whose type begins with a ``Header`` is handed to the link model at
``max(now, header.stamp)``: a message cannot leave before it was stamped, and an emulator
whose own clock lags (a process short of CPU) does not shorten the link's delay.

Simulated time and lockstep. Under ``/use_sim_time`` the relays deliver on every ``/clock``
message (each arrival at the first clock tick at or after it, as the headless simulator's
fixed step does) and at once when a message is already due on arrival, instead of polling.
For every ``cola2_msgs/Setpoints`` message received the node publishes on ``~ledger_topic``
(``/girona500/sim/link_ledger``, ``std_msgs/Float64MultiArray``) ``[stamp, arrival]``: the
time the link model will deliver it, or NaN when it lost it (random loss or outage) or no
subscriber is connected yet. The
simulated vehicle holds its clock on that ledger (``sim_vehicle_node``, lockstep): it knows
that the bridge answered a cycle as soon as the setpoints leave the shore, waits for
delivered setpoints only when they are due, and never waits for a lost one.
``cola2_msgs/BodyForceReq`` (COLA2's request output mode) is reported on the same ledger:
a request answers the bridge's cycle as a setpoint message does.

Navigation in lockstep (issue 21). For every ``cola2_msgs/NavSts`` message received the node
publishes ``[stamp, arrival]`` on ``~nav_ledger_topic`` (``/girona500/sim/link_nav_ledger``;
arrival NaN: lost), and after each delivery round on a ``/clock`` message the time it
delivered everything up to on ``~delivered_topic`` (``/girona500/sim/link_delivered``,
``std_msgs/Float64``). The simulated vehicle then holds the clock until the navigation due
ashore has left the emulator, so a starved emulator cannot make a fix stale in simulated time.
A message due on receipt is delivered before it is reported.
"""
from __future__ import annotations

import math
import struct
import sys
import threading
from typing import Any, Mapping

from .. import params as P
from ..params.core import boolean
from ..vehicle.link import LinkModel
from . import params as RP
from .pubsub import synchronous_publisher

__all__ = ["LinkEmulatorNode", "Relay", "DEFAULT_RELAYS", "relay_class", "main"]

NODE_NAME = "link_emulator"
#: Where the emulator reports each setpoint message's fate ([stamp, arrival or NaN]).
LEDGER_TOPIC = "/girona500/sim/link_ledger"
SETPOINTS_TYPE = "cola2_msgs/Setpoints"
#: The bridge's outputs: each message answers its cycle (the setpoint ledger).
ANSWER_TYPES = (SETPOINTS_TYPE, "cola2_msgs/BodyForceReq")
NAVIGATION_TYPE = "cola2_msgs/NavSts"
#: Where the emulator reports each navigation message's fate, and how far it has delivered.
NAV_LEDGER_TOPIC = "/girona500/sim/link_nav_ledger"
DELIVERED_TOPIC = "/girona500/sim/link_delivered"
SHORE_PREFIX = "/shore"

DEFAULT_RELAYS = (
    {"name": "navigation", "from": "/girona500/navigator/navigation",
     "to": SHORE_PREFIX + "/girona500/navigator/navigation"},
    {"name": "setpoints", "from": SHORE_PREFIX + "/girona500/controller/thruster_setpoints",
     "to": "/girona500/controller/thruster_setpoints"},
    {"name": "body_force_req", "from": SHORE_PREFIX + "/girona500/controller/body_force_req",
     "to": "/girona500/controller/body_force_req"},
)


def relay_class(header: Mapping[str, str]) -> type:
    """A ``rospy.AnyMsg`` subclass carrying the type, md5sum and definition of a connection.

    Publishing a received AnyMsg with it forwards the raw bytes under the original type.
    """
    import rospy

    typ, md5 = header.get("type"), header.get("md5sum")
    if not typ or not md5 or typ == "*" or md5 == "*":
        raise ValueError(f"connection header without a concrete type/md5sum: {dict(header)!r}")
    name = "Relayed_" + typ.replace("/", "_")
    return type(name, (rospy.AnyMsg,), {"_type": typ, "_md5sum": md5,
                                        "_full_text": header.get("message_definition", ""),
                                        "_has_header": False})


def starts_with_header(definition: str) -> bool:
    """Whether a message definition's first field is a ``std_msgs/Header``."""
    for line in definition.splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            return line.split()[0] in ("Header", "std_msgs/Header")
    return False


def header_stamp(buff: bytes) -> float | None:
    """``header.stamp`` [s] of a serialised message that begins with a Header (uint32 seq,
    uint32 secs, uint32 nsecs), or None when the buffer is too short."""
    if buff is None or len(buff) < 12:
        return None
    secs, nsecs = struct.unpack_from("<II", buff, 4)
    return secs + 1e-9 * nsecs


class Relay:
    """One direction of one topic through one link model."""

    def __init__(self, node: "LinkEmulatorNode", name: str, src: str, dst: str, link: LinkModel) -> None:
        import rospy

        self.rospy = rospy
        self.node, self.name, self.src, self.dst, self.link = node, name, src, dst, link
        self.pub: Any = None
        self.type = ""
        self.stamped = False
        self._lock = threading.Lock()
        self._deliver_lock = threading.Lock()      # pop + publish stay in arrival order
        self.sub = rospy.Subscriber(src, rospy.AnyMsg, self._on_message, queue_size=100, tcp_nodelay=True)

    def _on_message(self, msg: Any) -> None:
        try:
            if self.pub is None:
                header = getattr(msg, "_connection_header", None) or {}
                cls = relay_class(header)
                latch = header.get("latching", "0") == "1"
                self.pub = self.rospy.Publisher(self.dst, cls, queue_size=100, latch=latch, tcp_nodelay=True)
                self.type = cls._type
                self.stamped = starts_with_header(cls._full_text)
                self.rospy.loginfo(f"link_emulator: relaying {self.src} -> {self.dst} ({self.type})")
            now = self.node.now()
            stamp = header_stamp(getattr(msg, "_buff", None)) if self.stamped else None
            t = max(now, stamp) if stamp is not None and math.isfinite(stamp) else now
            with self._lock:
                arrival = self.link.send(t, msg)
            if arrival is not None and arrival <= self.node.clock_now():
                self.deliver(self.node.clock_now())     # due already: delivered, then reported
            if stamp is not None and self.type in ANSWER_TYPES:
                # a message sent before anyone subscribed reaches no one: lost, for the ledger
                reaches = arrival is not None and self.pub.get_num_connections() > 0
                self.node.report(stamp, arrival if reaches else None)
            elif stamp is not None and self.type == NAVIGATION_TYPE:
                self.node.report_navigation(stamp, arrival)
        except Exception as exc:  # noqa: BLE001 - never raise into rospy's callback thread
            self.rospy.logwarn_throttle(5.0, f"link_emulator: {self.name}: message dropped: {exc!r}")

    def deliver(self, t: float) -> int:
        """Publish every message arrived by time t; returns how many."""
        with self._deliver_lock:
            with self._lock:
                items = self.link.receive(t)
            for m in items:
                try:
                    self.pub.publish(m)
                except Exception as exc:  # noqa: BLE001 - e.g. publish during shutdown
                    self.rospy.logwarn_throttle(5.0, f"link_emulator: {self.name}: publish failed: {exc!r}")
        return len(items)

    def stats(self) -> dict[str, int]:
        with self._lock:
            return self.link.stats()


def _link_params(base: P.LinkParams, over: Mapping[str, Any], name: str) -> P.LinkParams:
    data: dict[str, Any] = {"delay": base.delay, "jitter": base.jitter, "loss": base.loss,
                            "outages": [list(o) for o in base.outages]}
    for k in ("delay", "jitter", "loss", "outages"):
        if k in over:
            data[k] = over[k]
    try:
        return P.parse_scenario({"link": data}).link
    except P.ParameterError as exc:
        sub = exc.name.split("scenario.link.", 1)[-1]
        raise P.ParameterError(f"{name}.{sub}", str(exc).split(": ", 1)[-1]) from None


class LinkEmulatorNode:
    def __init__(self) -> None:
        import rospy

        self.rospy = rospy
        get = rospy.get_param
        scenario = RP.load_scenario_params(get)
        self.poll_period = RP.get_number(get, "poll_period", 0.01, positive=True, hi=1.0)
        relays = get("~relays", [dict(r) for r in DEFAULT_RELAYS])
        if not isinstance(relays, (list, tuple)) or not relays:
            raise P.ParameterError("relays", f"must be a non-empty list of {{name, from, to}}, got {relays!r}")
        self.relays: list[Relay] = []
        for i, r in enumerate(relays):
            pname = f"relays[{i}]"
            if not isinstance(r, Mapping):
                raise P.ParameterError(pname, f"must be a mapping {{name, from, to}}, got {r!r}")
            for k in ("from", "to"):
                if not isinstance(r.get(k), str) or not r[k].strip():
                    raise P.ParameterError(f"{pname}.{k}", "must be a topic name")
            if rospy.resolve_name(r["from"]) == rospy.resolve_name(r["to"]):
                raise P.ParameterError(f"{pname}.to", "must differ from 'from' (the relay would feed itself)")
            lp = _link_params(scenario.link, r, pname)
            reorder = boolean(f"{pname}.reorder", r.get("reorder", False))
            model = LinkModel(lp, seed=scenario.seed + i, reorder=reorder)
            name = str(r.get("name", f"relay{i}"))
            self.relays.append(Relay(self, name, r["from"], r["to"], model))
            rospy.loginfo(f"link_emulator: {name}: {r['from']} -> {r['to']}: delay {lp.delay:g} s, "
                          f"jitter {lp.jitter:g} s, loss {lp.loss:g}, outages {list(lp.outages)}")
        from std_msgs.msg import Float64MultiArray

        self._last_report = None
        self._clock_t = -math.inf
        # the lockstep's bookkeeping, local to the simulation: written in this thread (ros/pubsub.py)
        self.pub_ledger = synchronous_publisher(rospy, RP.get_str(get, "ledger_topic", LEDGER_TOPIC),
                                                Float64MultiArray, tcp_nodelay=True)
        self._ledger_msg = Float64MultiArray
        from std_msgs.msg import Float64

        self.pub_nav_ledger = synchronous_publisher(rospy, RP.get_str(get, "nav_ledger_topic", NAV_LEDGER_TOPIC),
                                                    Float64MultiArray, tcp_nodelay=True)
        self.pub_delivered = synchronous_publisher(rospy, RP.get_str(get, "delivered_topic", DELIVERED_TOPIC),
                                                   Float64, tcp_nodelay=True)
        self._delivered_msg = Float64
        if bool(get("/use_sim_time", False)):
            from rosgraph_msgs.msg import Clock

            self.timer = None
            self.sub_clock = rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=1000, tcp_nodelay=True)
        else:
            self.timer = rospy.Timer(rospy.Duration(self.poll_period), self._poll)

    def now(self) -> float:
        return self.rospy.get_time()

    def clock_now(self) -> float:
        """The newest delivery time: the newest ``/clock`` seen (simulated time), else ROS time."""
        return self._clock_t if self.timer is None else self.now()

    def report(self, stamp: float, arrival: float | None) -> None:
        """Ledger: the setpoints stamped ``stamp`` reach the vehicle at ``arrival`` (None: lost)."""
        try:
            self.pub_ledger.publish(self._ledger_msg(data=[stamp, math.nan if arrival is None else arrival]))
        except Exception as exc:  # noqa: BLE001 - e.g. publish during shutdown
            self.rospy.logwarn_throttle(5.0, f"link_emulator: ledger publish failed: {exc!r}")

    def report_navigation(self, stamp: float, arrival: float | None) -> None:
        """Navigation ledger: the fix stamped ``stamp`` reaches the shore at ``arrival`` (None: lost)."""
        try:
            self.pub_nav_ledger.publish(self._ledger_msg(data=[stamp, math.nan if arrival is None else arrival]))
        except Exception as exc:  # noqa: BLE001 - e.g. publish during shutdown
            self.rospy.logwarn_throttle(5.0, f"link_emulator: navigation ledger publish failed: {exc!r}")

    def _on_clock(self, msg: Any) -> None:
        t = msg.clock.secs + 1e-9 * msg.clock.nsecs
        if t < self._clock_t - 1.0:
            self.rospy.logwarn("link_emulator: /clock jumped back %.1f s", self._clock_t - t)
        self._clock_t = t
        self._poll(None, t)
        try:
            self.pub_delivered.publish(self._delivered_msg(data=t))
        except Exception as exc:  # noqa: BLE001 - e.g. publish during shutdown
            self.rospy.logwarn_throttle(5.0, f"link_emulator: delivered publish failed: {exc!r}")

    def _poll(self, _event: Any, t: float | None = None) -> None:
        try:
            t = self.now() if t is None else t
            for r in self.relays:
                if r.pub is not None:
                    r.deliver(t)
            if self._last_report is None:
                self._last_report = t
            elif t - self._last_report >= 30.0:
                self._last_report = t
                self.rospy.loginfo("link_emulator: " + "; ".join(f"{r.name}: {r.stats()}" for r in self.relays))
        except Exception as exc:  # noqa: BLE001 - a timer callback must not die
            self.rospy.logwarn_throttle(5.0, f"link_emulator: poll failed: {exc!r}")


def main(argv: list[str] | None = None) -> None:
    import rospy

    rospy.init_node(NODE_NAME, argv=argv if argv is not None else sys.argv)
    try:
        LinkEmulatorNode()
    except (P.ParameterError, ValueError) as exc:
        msg = RP.parameter_message(exc, rospy.get_name()) if isinstance(exc, P.ParameterError) else str(exc)
        rospy.logfatal(f"link_emulator: {msg}")
        sys.stderr.write(f"link_emulator: {msg}\n")
        sys.exit(2)
    rospy.spin()
