"""Clock offset between navigation stamps and the bridge's clock (issue 14, item 3)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from g500_onshore.gnc.clock import ClockOffset, ClockSettings, parse_clock
from g500_onshore.gnc.navigation import NavigationFilter, Reason
from g500_onshore.params import CONFIG_DIR, ParameterError, load_yaml
from g500_onshore.records import NavSample

CONFIG = parse_clock(load_yaml(CONFIG_DIR / "bridge.yaml", "bridge")["clock"])
AUTO = dataclasses.replace(CONFIG, offset="auto")


def stream(offset, duration=60.0, rate=20.0, delay=(0.10, 0.20), seed=4):
    """(sample, arrival) of a vehicle going 0.5 m/s north: stamps on a clock ``offset`` s
    ahead of the bridge's, each message delayed by a seeded uniform link delay."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(int(duration * rate)):
        t = k / rate
        smp = NavSample(stamp=t + offset, north=0.5 * t, east=0.0, depth=4.0, yaw=0.0, u=0.5, v=0.0, w=0.0, r=0.0,
                        latitude=41.98, longitude=3.21)
        out.append((smp, t + float(rng.uniform(*delay))))
    return out


def fly(settings, offset):
    clock, nf = ClockOffset(settings), NavigationFilter()
    verdicts = []
    for smp, arrival in stream(offset):
        clock.observe(smp.stamp, arrival)
        verdicts.append(nf.update(dataclasses.replace(smp, stamp=clock.correct(smp.stamp)), arrival))
    return clock, nf, verdicts


def test_default_is_strict_zero():
    assert CONFIG.offset == 0.0 and not CONFIG.auto
    assert CONFIG.tolerance > 0.0 and CONFIG.window > CONFIG.bin > 0.0


@pytest.mark.parametrize("offset,reason,words", [(3.0, Reason.FUTURE, "2.9 s ahead"),
                                                  (-3.0, Reason.STALE, "3.1 s behind")])
def test_strict_rejects_and_names_the_measured_offset(offset, reason, words):
    clock, nf, verdicts = fly(CONFIG, offset)
    assert not any(v.accepted for v in verdicts)
    assert {v.reason for v in verdicts} == {reason}
    # the minimum of arrival - stamp = -offset + the link's minimum delay (0.10 s)
    assert clock.estimate == pytest.approx(-offset + 0.10, abs=0.01)
    text = clock.explain(reason)
    assert text.startswith(reason + " (") and words in text and "synchronise the clocks (chrony)" in text
    assert "clock_offset: auto" in text                      # what to do about it
    assert clock.correction == 0.0                           # strict: stamps untouched
    name, level, message, values = clock.status()
    assert level == 1 and words in message


@pytest.mark.parametrize("offset", [3.0, -3.0])
def test_auto_corrects_and_flies(offset):
    clock, nf, verdicts = fly(AUTO, offset)
    assert sum(v.accepted for v in verdicts) >= 0.99 * len(verdicts)
    est = nf.estimate(60.2)
    assert est.healthy and est.north == pytest.approx(0.5 * 60.2, abs=0.15)
    assert clock.correction == pytest.approx(-offset + 0.10, abs=0.01)
    assert "stamps corrected by" in clock.describe()
    assert ("ahead" if offset > 0 else "behind") in clock.describe()


def test_synchronised_clocks_report_nothing_and_auto_leaves_stamps_alone():
    clock, nf, verdicts = fly(AUTO, 0.0)
    assert all(v.accepted for v in verdicts)
    assert clock.describe() == "" and clock.correction == 0.0 and not clock.beyond_tolerance
    assert clock.status()[1] == 0
    assert "within the 0.5 s tolerance" in clock.explain(Reason.STALE)


def test_one_corrupt_stamp_does_not_move_the_estimate():
    clock = ClockOffset(AUTO)
    for smp, arrival in stream(0.0, duration=20.0):
        clock.observe(smp.stamp, arrival)
    clock.observe(1.0e5, 20.0)                               # one stamp a day ahead
    clock.observe(math.nan, 20.01)                           # and one unreadable: ignored
    assert clock.estimate == pytest.approx(0.10, abs=0.01) and clock.correction == 0.0


def test_offset_change_is_followed_within_the_window():
    clock = ClockOffset(AUTO)
    for smp, arrival in stream(0.0, duration=40.0):
        clock.observe(smp.stamp, arrival)
    for smp, arrival in stream(3.0, duration=80.0):          # the vehicle clock was stepped
        clock.observe(smp.stamp + 40.0, arrival + 40.0)
    assert clock.estimate == pytest.approx(-2.9, abs=0.01)


def test_fixed_offset_is_added_to_every_stamp():
    clock = ClockOffset(dataclasses.replace(CONFIG, offset=-3.0))
    assert clock.correct(10.0) == 7.0


@pytest.mark.parametrize("key,value,name", [("offset", "soon", "bridge.clock.offset"),
                                            ("window", 0, "bridge.clock.window"),
                                            ("bin", 100.0, "bridge.clock.bin"),
                                            ("tolerance", -1, "bridge.clock.tolerance"),
                                            ("typo", 1, "bridge.clock.typo")])
def test_bad_clock_parameter_is_named(key, value, name):
    data = dict(offset=0, window=30.0, bin=1.0, tolerance=0.5)
    data[key] = value
    with pytest.raises(ParameterError) as exc:
        parse_clock(data)
    assert exc.value.name == name


def test_auto_is_parsed():
    assert parse_clock(dict(offset="auto", window=30.0, bin=1.0, tolerance=0.5)) == ClockSettings("auto", 30.0, 1.0, 0.5)
