"""WiFi gateway-buoy link model (the article's onshore <-> vehicle link, Section 3.4 / 4.1).

One :class:`LinkModel` is one direction of one ROS connection (e.g. navigation vehicle ->
shore, or setpoints shore -> vehicle). Items are handed over with ``send(t, item)`` and
collected with ``receive(t)``; times are plain seconds on the caller's clock.

Behaviour, for each item sent at time t:

1. **Outage**: if t lies in any outage interval [start, start + duration) the item is lost
   (the radio is down; the publisher's queue does not survive it).
2. **Loss**: otherwise it is lost with probability ``loss`` (one uniform draw per item).
3. **Delay**: otherwise it arrives at t + max(0, delay + jitter * N(0, 1)).
4. **No reordering** (default): a real TCPROS connection is one TCP stream, which delivers in
   order, so the arrival time is raised to at least the previous delivered item's arrival
   (``arrival = max(t + delay_i, last_arrival)``): a late item holds back the ones behind it
   (head-of-line blocking). ``reorder=True`` drops that rule (UDPROS-like) for tests of a
   receiver's out-of-order handling.

Random draws come from ``numpy.random.default_rng(seed)``: for each item not in an outage, one
uniform draw for the loss (when loss > 0), then one normal draw for the jitter (when jitter > 0;
drawn even for an item that is then lost), so a run is reproducible for a given seed and send
sequence.
A zero-impairment link (no delay, jitter, loss or outage) delivers each item at the time it was
sent: ``send(t, x)`` then ``receive(t)`` returns ``[x]``.
"""
from __future__ import annotations

import heapq
import math
from typing import Any, Sequence

import numpy as np

from ..params import LinkParams, ParameterError

__all__ = ["LinkModel"]


class LinkModel:
    """A lossy, delayed, jittery, in-order link (see the module docstring)."""

    def __init__(self, params: LinkParams = LinkParams(), *, seed: int, reorder: bool = False) -> None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ParameterError("link.seed", f"must be a non-negative integer, got {seed!r}")
        for name in ("delay", "jitter"):
            v = getattr(params, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0.0):
                raise ParameterError(f"link.{name}", f"must be finite and >= 0, got {v!r}")
        if not (isinstance(params.loss, (int, float)) and 0.0 <= params.loss <= 1.0):
            raise ParameterError("link.loss", f"must be within [0, 1], got {params.loss!r}")
        outages = []
        for i, o in enumerate(params.outages):
            try:
                start, dur = float(o[0]), float(o[1])
            except (TypeError, ValueError, IndexError):
                raise ParameterError(f"link.outages[{i}]", f"must be (start, duration), got {o!r}") from None
            if not (math.isfinite(start) and math.isfinite(dur) and start >= 0.0 and dur > 0.0):
                raise ParameterError(f"link.outages[{i}]", "start must be >= 0 and duration > 0")
            outages.append((start, start + dur))
        self.params = params
        self.seed = int(seed)
        self.reorder = bool(reorder)
        self._outages = tuple(sorted(outages))
        self._rng = np.random.default_rng(self.seed)
        self._delay = float(params.delay)
        self._jitter = float(params.jitter)
        self._loss = float(params.loss)
        self._queue: list[tuple[float, int, float, Any]] = []   # (arrival, seq, sent, item)
        self._seq = 0
        self._last_arrival = -math.inf
        self.sent = 0
        self.dropped_loss = 0
        self.dropped_outage = 0
        self.delivered = 0

    @property
    def dropped(self) -> int:
        """Items lost (random loss + outages)."""
        return self.dropped_loss + self.dropped_outage

    def in_outage(self, t: float) -> bool:
        """Whether time t falls in an outage interval [start, start + duration)."""
        return any(a <= t < b for a, b in self._outages)

    def send(self, t: float, item: Any) -> float | None:
        """Hand ``item`` to the link at time t [s] (it may be lost; see the module docstring).
        Returns its arrival time, or None when the link lost it."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"send time must be finite, got {t!r}")
        return self.send_unchecked(t, item)

    def send_unchecked(self, t: float, item: Any) -> float | None:
        """:meth:`send` for callers that pass a finite float ``t`` (the simulator's clock)."""
        self.sent += 1
        if self._outages and self.in_outage(t):
            self.dropped_outage += 1
            return None
        lost = self._rng.random() < self._loss if self._loss > 0.0 else False
        z = self._rng.standard_normal() if self._jitter > 0.0 else 0.0
        if lost:
            self.dropped_loss += 1
            return None
        arrival = t + max(0.0, self._delay + self._jitter * z)
        if not self.reorder:
            arrival = max(arrival, self._last_arrival)
            self._last_arrival = arrival
        heapq.heappush(self._queue, (arrival, self._seq, t, item))
        self._seq += 1
        return arrival

    def receive_timed(self, t: float) -> list[tuple[float, float, Any]]:
        """``(arrival, sent, item)`` for every item arrived by time t, in arrival order."""
        t = float(t)
        if math.isnan(t):
            raise ValueError("receive time must not be NaN")
        q = self._queue
        out = []
        while q and q[0][0] <= t:
            arrival, _, sent, item = heapq.heappop(q)
            out.append((arrival, sent, item))
        self.delivered += len(out)
        return out

    def receive(self, t: float) -> list[Any]:
        """Items whose arrival time is <= t [s], in arrival order (removed from the link)."""
        return [item for _, _, item in self.receive_timed(t)]

    def receive_unchecked(self, t: float) -> Sequence[Any]:
        """:meth:`receive` for callers that pass a float ``t`` that is not NaN (the
        simulator's clock); cheap when nothing has arrived, the common case."""
        q = self._queue
        if not q or q[0][0] > t:
            return ()
        out = []
        pop = heapq.heappop
        while q and q[0][0] <= t:
            out.append(pop(q)[3])
        self.delivered += len(out)
        return out

    def pending(self) -> int:
        """Items in flight (sent, not lost, not yet received)."""
        return len(self._queue)

    def next_arrival(self) -> float | None:
        """Arrival time of the next item in flight, or None."""
        return self._queue[0][0] if self._queue else None

    def stats(self) -> dict[str, int]:
        """Counters: sent, dropped (= dropped_loss + dropped_outage), delivered, pending."""
        return {"sent": self.sent, "dropped": self.dropped, "dropped_loss": self.dropped_loss,
                "dropped_outage": self.dropped_outage, "delivered": self.delivered,
                "pending": self.pending()}
