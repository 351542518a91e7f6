"""Benchmark figures of the ROS end-to-end latency of the onshore bridge (SPEC 8, issue 8).

:func:`g500_onshore.ros.latency_bench.measure` runs the graph (roscore, the real bridge, an
echo node and a client, each in its own process) and returns the raw statistics; this module
turns them into figures with their bars (stated before measuring):

* end-to-end: wall time from a NavSts publish (rospy, tcp_nodelay) to the receipt of the
  Setpoints of the first bridge cycle after the NavSts arrived; loopback TCPROS; includes the
  wait for the next tick of the 10 Hz cycle (uniform 0-100 ms): median <= half a cycle + 10 ms,
  p99 <= one cycle + 10 ms;
* the bridge's processing: Setpoints ``header.stamp`` (the ROS time its cycle ran at) to its
  receipt: cycle step + conversion + rospy publish + TCPROS back to a subscriber, p99 <= 10 ms;
* the control thread's wake-up lateness: the stamp minus the multiple of the 0.1 s period it
  belongs to, p99 <= 10 ms;
* transport: publish call to the callback start of a second subscriber of the navigation
  topic in its own rospy process (the bridge does not expose its callback time), p99 <= 5 ms;
* the ``cycle_ms_p99`` the running bridge reports on ``/diagnostics`` (EKF + guidance +
  control + allocation + arbiter, its last 1000 cycles) while the latency was measured,
  <= 1 ms (SPEC 8).
"""
from __future__ import annotations

import math

from ..ros.latency_bench import DEFAULT_DURATION, measure
from .figure import Bar, Figure

E2E_MEDIAN_BAR_MS = 60.0      # half a 10 Hz cycle (mean phase wait 50 ms) + 10 ms
E2E_P99_BAR_MS = 110.0        # one 10 Hz cycle + 10 ms
PROCESSING_P99_BAR_MS = 10.0  # cycle (<= 1 ms, SPEC 8) + rospy publish + loopback, with margin
LATENESS_P99_BAR_MS = 10.0    # the control thread wakes within 10 ms of its tick
TRANSPORT_P99_BAR_MS = 5.0    # TCPROS loopback with tcp_nodelay
CYCLE_P99_BAR_MS = 1.0        # SPEC 8: one control cycle <= 1 ms at the 99th percentile


def figures(duration: float = DEFAULT_DURATION) -> list[Figure]:
    r = measure(duration=duration)
    e2e, pr, la, tr = r["e2e"], r["processing"], r["lateness"], r["transport"]
    wall = f"graph run {r['wall_time']:.1f} s"
    wait = f"tick wait median {r['wait']['median']:.1f} ms, p99 {r['wait']['p99']:.1f} ms"
    out = [
        Figure("ros e2e NavSts publish -> Setpoints it causes, received, median", e2e["median"], "ms",
               Bar("<=", E2E_MEDIAN_BAR_MS), note=f"{e2e['n']} samples, {wait}"),
        Figure("ros e2e NavSts publish -> Setpoints it causes, received, p99", e2e["p99"], "ms",
               Bar("<=", E2E_P99_BAR_MS), note=f"{e2e['n']} samples, {wait}"),
        Figure("ros bridge processing: cycle tick -> Setpoints received, p99", pr["p99"], "ms",
               Bar("<=", PROCESSING_P99_BAR_MS), note=f"{pr['n']} samples"),
        Figure("ros bridge control thread wake-up lateness after its tick, p99", la["p99"], "ms",
               Bar("<=", LATENESS_P99_BAR_MS), note=f"{la['n']} samples"),
        Figure("ros transport NavSts publish -> subscriber callback (echo node), p99", tr["p99"], "ms",
               Bar("<=", TRANSPORT_P99_BAR_MS), note=f"{tr['n']} samples, {wall}"),
    ]
    cyc = r.get("node_cycle_ms_p99")
    out.append(Figure("ros bridge node's own control cycle time p99 (/diagnostics)", cyc, "ms",
                      Bar("<=", CYCLE_P99_BAR_MS), condition=cyc is not None and math.isfinite(cyc),
                      note="SPEC 8"))
    return out
