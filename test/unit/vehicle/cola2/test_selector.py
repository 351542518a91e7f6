"""SPEC 12, the setpoints selector, fact by fact."""
import math

import pytest

from g500_onshore.vehicle.cola2 import SetpointsSelector, frame_rank

A = (0.1, 0.2, 0.3, 0.4, 0.5)
B = (-0.5, -0.4, -0.3, -0.2, -0.1)


@pytest.mark.parametrize("frame,rank", [
    ("radio_open_loop", 3), ("girona500/radio_open_loop", 3), ("open_loop", 2), ("girona500/open_loop_teleop", 2),
    ("safety", 1), ("girona500/onshore/safety", 1), ("girona500/base_link", 0), ("", 0), ("SAFETY", 0)])
def test_rank_is_a_substring_of_frame_id(frame, rank):
    assert frame_rank(frame) == rank


@pytest.mark.parametrize("high,low", [("radio_open_loop", "open_loop"), ("open_loop", "x/safety"),
                                      ("safety", "girona500/base_link"), ("radio_open_loop", "girona500/base_link")])
def test_higher_rank_drops_lower_within_one_second_of_its_arrival(high, low):
    s = SetpointsSelector()
    assert s.accept(10.0, high, A) is None
    assert s.accept(10.5, low, B) is not None           # dropped
    assert s.current(10.5) == A
    assert s.accept(11.0, low, B) is not None           # exactly 1.0 s: still within the window
    assert s.accept(11.05, low, B) is None              # past 1 s after the higher one's arrival
    assert s.current(11.05) == B
    assert s.dropped[low] == 2 and s.passed[low] == 1 and s.passed[high] == 1


def test_lower_rank_never_blocks_higher():
    s = SetpointsSelector()
    assert s.accept(0.0, "girona500/base_link", B) is None
    assert s.accept(0.01, "open_loop", A) is None
    assert s.current(0.01) == A


def test_equal_ranks_alternate_message_by_message():
    s = SetpointsSelector()
    seen = []
    for i in range(10):
        t = 0.05 * i
        frame, vals = ("girona500/base_link", A) if i % 2 == 0 else ("bridge/base_link_like", B)
        assert s.accept(t, frame, vals) is None
        seen.append(s.current(t))
    assert seen == [A, B] * 5


def test_window_counts_from_arrival_time_not_from_any_stamp():
    # The selector sees only arrival times: a higher-ranked message arriving late still blocks
    # for 1 s from when it arrived.
    s = SetpointsSelector()
    s.accept(5.0, "open_loop", A)
    assert s.accept(5.99, "safety", B) is not None
    s.accept(7.0, "open_loop", A)                        # arrives again at 7.0
    assert s.accept(7.9, "safety", B) is not None
    assert s.accept(8.1, "safety", B) is None


def test_zeros_after_one_second_with_nothing_accepted():
    s = SetpointsSelector()
    assert s.current(0.0) == (0.0,) * 5                  # nothing yet
    s.accept(1.0, "safety", A)
    assert s.current(2.0) == A
    assert s.current(2.001) == (0.0,) * 5
    assert s.frame_in_force(1.5) == "safety" and s.frame_in_force(2.5) == ""
    # dropped messages do not keep the thrusters alive
    s.accept(3.0, "open_loop", A)
    s.accept(3.5, "safety", B)                           # dropped
    assert s.current(4.2) == (0.0,) * 5


def test_exactly_five_values_clipped_and_finite():
    s = SetpointsSelector()
    assert "expected 5" in s.accept(0.0, "safety", (0.1,) * 4)
    assert "expected 5" in s.accept(0.0, "safety", (0.1,) * 6)
    assert "non-finite" in s.accept(0.0, "safety", (0.1, math.nan, 0, 0, 0))
    assert "non-finite" in s.accept(0.0, "safety", (0.1, math.inf, 0, 0, 0))
    assert s.refused == 4 and s.current(0.0) == (0.0,) * 5
    assert s.accept(0.1, "safety", (2.0, -3.0, 0.5, 1.0, -1.0)) is None
    assert s.current(0.1) == (1.0, -1.0, 0.5, 1.0, -1.0)


def test_malformed_higher_rank_message_does_not_block():
    s = SetpointsSelector()
    s.accept(0.0, "open_loop", (math.nan,) * 5)
    assert s.accept(0.1, "safety", A) is None
