"""WiFi buoy link model: delay, jitter, loss, outages, ordering, determinism."""
import math

import numpy as np
import pytest

from g500_onshore.params import LinkParams, ParameterError
from g500_onshore.vehicle.link import LinkModel


def run(link, n=2000, period=0.05):
    """Send n numbered items at a fixed period, receive every 1 ms; return (sent, arrival, item)."""
    got = []
    t_end = n * period + 5.0
    k = 0
    for step in range(int(t_end / 0.001) + 1):
        t = step * 0.001
        while k < n and k * period <= t + 1e-12:
            link.send(k * period, k)
            k += 1
        got.extend(link.receive_timed(t))
    return got


def test_zero_impairment_delivers_at_the_same_time():
    link = LinkModel(LinkParams(), seed=0)
    for t in (0.0, 0.05, 0.1):
        link.send(t, ("nav", t))
        assert link.receive(t) == [("nav", t)]
    assert link.stats() == {"sent": 3, "dropped": 0, "dropped_loss": 0, "dropped_outage": 0,
                            "delivered": 3, "pending": 0}


def test_constant_delay():
    link = LinkModel(LinkParams(delay=0.15), seed=0)
    link.send(1.0, "a")
    assert link.pending() == 1 and link.next_arrival() == pytest.approx(1.15)
    assert link.receive(1.1499) == []
    assert link.receive(1.15) == ["a"]
    assert link.pending() == 0


def test_jitter_statistics_and_order():
    got = run(LinkModel(LinkParams(delay=0.15, jitter=0.05), seed=1))
    arrivals = np.array([a for a, _, _ in got])
    delays = np.array([a - s for a, s, _ in got])
    assert [i for _, _, i in got] == list(range(2000))          # in order, none lost
    assert np.all(np.diff(arrivals) >= 0.0)
    assert np.all(delays >= 0.0)
    # FIFO only ever raises a delay (head-of-line blocking at a 50 ms period): mean slightly
    # above 0.15, spread somewhat below the jitter.
    assert 0.15 <= delays.mean() < 0.17
    assert 0.03 < delays.std() < 0.05
    # Sent far apart (1 s), items never queue behind each other: Gaussian delays.
    got = run(LinkModel(LinkParams(delay=0.15, jitter=0.05), seed=1), n=2000, period=1.0)
    delays = np.array([a - s for a, s, _ in got])
    assert delays.mean() == pytest.approx(0.15, abs=0.005)
    assert delays.std() == pytest.approx(0.05, rel=0.06)


def test_reorder_mode_keeps_gaussian_delays():
    got = run(LinkModel(LinkParams(delay=0.15, jitter=0.05), seed=2, reorder=True))
    delays = np.array([a - s for a, s, _ in got])
    assert delays.mean() == pytest.approx(0.15, abs=0.005)
    assert delays.std() == pytest.approx(0.05, rel=0.06)
    assert [i for _, _, i in got] != sorted(i for _, _, i in got)   # some items overtook


def test_jitter_larger_than_delay_never_negative():
    got = run(LinkModel(LinkParams(delay=0.01, jitter=0.1), seed=3), n=500)
    assert all(a >= s for a, s, _ in got)


def test_loss_rate():
    link = LinkModel(LinkParams(loss=0.05), seed=4)
    n = 20000
    for k in range(n):
        link.send(k * 0.05, k)
    got = link.receive(math.inf)
    lost = n - len(got)
    assert link.dropped_loss == lost and link.dropped == lost
    assert abs(lost - 0.05 * n) < 4 * math.sqrt(n * 0.05 * 0.95)
    assert got == sorted(got)


def test_outage_is_half_open():
    link = LinkModel(LinkParams(delay=0.1, outages=((2.0, 1.5),)), seed=5)
    for k in range(100):
        link.send(k * 0.05, k)
    got = link.receive(10.0)
    sent_times = [k * 0.05 for k in got]
    assert not any(2.0 <= t < 3.5 for t in sent_times)
    assert 40 not in got and 70 in got                             # 2.0 dropped, 3.5 delivered
    assert link.dropped_outage == 30 and link.dropped_loss == 0
    assert link.in_outage(2.0) and link.in_outage(3.49) and not link.in_outage(3.5)


def test_deterministic_for_a_seed():
    p = LinkParams(delay=0.15, jitter=0.05, loss=0.05, outages=((10.0, 2.0),))
    a = run(LinkModel(p, seed=9), n=600)
    b = run(LinkModel(p, seed=9), n=600)
    c = run(LinkModel(p, seed=10), n=600)
    assert a == b
    assert a != c


def test_counters_add_up():
    link = LinkModel(LinkParams(delay=0.2, jitter=0.05, loss=0.1, outages=((1.0, 0.5),)), seed=11)
    for k in range(100):
        link.send(k * 0.05, k)
    link.receive(3.0)
    st = link.stats()
    assert st["sent"] == 100
    assert st["sent"] == st["dropped"] + st["delivered"] + st["pending"]
    assert st["pending"] > 0 and st["dropped_outage"] == 10


def test_bad_inputs():
    with pytest.raises(ParameterError, match="link.loss"):
        LinkModel(LinkParams(loss=1.5), seed=0)
    with pytest.raises(ParameterError, match="link.delay"):
        LinkModel(LinkParams(delay=-0.1), seed=0)
    with pytest.raises(ParameterError, match="link.jitter"):
        LinkModel(LinkParams(jitter=math.nan), seed=0)
    with pytest.raises(ParameterError, match=r"link.outages\[0\]"):
        LinkModel(LinkParams(outages=((1.0, 0.0),)), seed=0)
    with pytest.raises(ParameterError, match="seed"):
        LinkModel(LinkParams(), seed=-3)
    link = LinkModel(LinkParams(), seed=0)
    with pytest.raises(ValueError, match="send time"):
        link.send(math.nan, "x")
    with pytest.raises(ValueError, match="receive time"):
        link.receive(math.nan)


def test_unchecked_paths_behave_as_send_and_receive():
    params = LinkParams(delay=0.15, jitter=0.05, loss=0.05, outages=((3.0, 1.0),))
    a, b = LinkModel(params, seed=4), LinkModel(params, seed=4)
    got_a, got_b = [], []
    for k in range(2000):
        t = 0.005 * k
        if k % 10 == 0:
            a.send(t, k)
            b.send_unchecked(t, k)
        got_a.append(a.receive(t))
        got_b.append(list(b.receive_unchecked(t)))
    assert got_a == got_b and a.stats() == b.stats()
    assert sum(map(len, got_a)) > 150


def test_send_returns_the_arrival_time_or_none_when_lost() -> None:
    from g500_onshore.params import LinkParams
    from g500_onshore.vehicle.link import LinkModel

    link = LinkModel(LinkParams(delay=0.2, jitter=0.0, loss=0.0, outages=((1.0, 1.0),)), seed=0)
    assert link.send(0.5, "a") == pytest.approx(0.7)
    assert link.send(1.5, "b") is None            # in the outage
    assert link.receive(0.7) == ["a"]
