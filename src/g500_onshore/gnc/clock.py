"""The offset between the navigation stamps and this computer's clock (issue 14, item 3).

On a trial the onshore computer and the vehicle may not be synchronised. Every navigation
message gives ``arrival - stamp = link delay - (how far the stamps are ahead)``; its minimum
over a window is therefore the clock offset plus the link's minimum delay:

    m = min over the window of (arrival - stamp)        (m < 0: stamps ahead of this clock)

:class:`ClockOffset` estimates m robustly (the median of the per-``bin`` minima over the
``window``: one corrupt stamp cannot move it) and

* reports a constant offset beyond ``tolerance`` in plain words: "navigation stamps are
  3.2 s ahead of this computer's clock: synchronise the clocks (chrony)";
* with ``offset: auto`` corrects each stamp by the estimate (``stamp + m``) while |m| is
  beyond the tolerance, so the bridge flies. The corrected stamps keep the messages'
  spacing; what is lost is the link's minimum delay (the corrected stamp of the fastest
  message is its arrival time), so the filter's delay compensation is short by that much;
* with a number (``offset: 0``, the default: today's strict behaviour) adds that fixed
  correction and only measures: a sample rejected as stale or future then says what was
  measured (:meth:`ClockOffset.explain`).

Nothing here reads a clock: arrival times are passed in.
"""
from __future__ import annotations

import math
from collections import deque

from ..params.bridge import ClockSettings, parse_clock

__all__ = ["ClockSettings", "ClockOffset", "parse_clock"]


class ClockOffset:
    """The measured clock offset of a navigation stream (module docstring)."""

    def __init__(self, settings: ClockSettings) -> None:
        self.settings = settings
        self._bins: deque[list[float]] = deque()     # [bin index, min(arrival - stamp)], oldest first
        self._estimate: float | None = None
        self.samples = 0

    def observe(self, stamp: float, arrival: float) -> None:
        """One navigation message stamped ``stamp`` arrived at ``arrival`` (non-finite: ignored)."""
        d = arrival - stamp
        if not math.isfinite(d):
            return
        s = self.settings
        k = math.floor(arrival / s.bin)
        bins = self._bins
        if bins and bins[-1][0] == k:
            if d < bins[-1][1]:
                bins[-1][1] = d
                self._estimate = None
        elif bins and k < bins[-1][0]:
            bins.clear()                               # the clock jumped back (a restarted simulation)
            bins.append([k, d])
            self._estimate = None
        else:
            bins.append([k, d])
            while bins[0][0] <= k - s.window / s.bin:
                bins.popleft()
            self._estimate = None
        self.samples += 1

    @property
    def estimate(self) -> float | None:
        """min(arrival - stamp) = offset + the link's minimum delay [s] (the median of the
        per-bin minima); None before the first message."""
        if self._estimate is None and self._bins:
            mins = sorted(b[1] for b in self._bins)
            n = len(mins)
            self._estimate = mins[n // 2] if n % 2 else 0.5 * (mins[n // 2 - 1] + mins[n // 2])
        return self._estimate

    @property
    def beyond_tolerance(self) -> bool:
        m = self.estimate
        return m is not None and abs(m) > self.settings.tolerance

    @property
    def correction(self) -> float:
        """What :meth:`correct` adds to a stamp now [s]."""
        s = self.settings
        if not s.auto:
            return float(s.offset)
        return self.estimate if self.beyond_tolerance else 0.0     # type: ignore[return-value]

    def correct(self, stamp: float) -> float:
        """``stamp`` on this computer's clock (module docstring)."""
        return stamp + self.correction

    def describe(self) -> str:
        """The measured offset in plain words ("" while it is within the tolerance)."""
        m = self.estimate
        if m is None or not self.beyond_tolerance:
            return ""
        if m < 0.0:
            text = (f"navigation stamps are {-m:.1f} s ahead of this computer's clock: "
                    f"synchronise the clocks (chrony)")
        else:
            text = (f"navigation stamps are {m:.1f} s behind this computer's clock (or every message is "
                    f"delayed by at least that): synchronise the clocks (chrony)")
        if self.settings.auto:
            text += f"; stamps corrected by {m:+.1f} s (clock_offset: auto)"
        else:
            text += "; or set clock_offset: auto"
        return text

    def explain(self, reason: str) -> str:
        """A stale / future-stamp rejection ``reason`` with the measured offset named."""
        m = self.estimate
        if m is None:
            return reason
        words = self.describe()
        if words:
            return f"{reason} ({words})"
        return f"{reason} (measured arrival - stamp: {m:+.2f} s, within the {self.settings.tolerance:g} s tolerance)"

    def status(self) -> tuple[str, int, str, dict[str, str]]:
        """(name, level 0/1, message, values) for ``/diagnostics``."""
        m = self.estimate
        words = self.describe()
        values = {"mode": str(self.settings.offset), "min_arrival_minus_stamp": "none" if m is None else f"{m:.3f}",
                  "correction": f"{self.correction:.3f}", "samples": str(self.samples),
                  "tolerance": f"{self.settings.tolerance:g}"}
        return ("g500_onshore: clock offset", 1 if words else 0, words or ("no navigation yet" if m is None else "ok"),
                values)
