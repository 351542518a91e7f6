"""link_emulator_node's helpers for the lockstep ledger: which messages carry a Header, and
their stamp read from the raw bytes (no deserialisation)."""
from __future__ import annotations

import io

import pytest

from g500_onshore.interfaces import rospy_class
from g500_onshore.ros.convert import values_to_setpoints
from g500_onshore.ros.link_emulator_node import header_stamp, starts_with_header


def test_setpoints_and_navsts_start_with_a_header() -> None:
    for name in ("Setpoints", "NavSts"):
        assert starts_with_header(rospy_class(name)._full_text), name
    assert not starts_with_header("# a comment\nfloat64 data\n")
    assert starts_with_header("# comment first\n\nstd_msgs/Header header\nfloat64[] x\n")


def test_stamp_read_from_the_serialised_setpoints() -> None:
    msg = values_to_setpoints((0.1, 0.2, 0.0, 0.0, -0.1), 141.9, "girona500/base_link")
    buf = io.BytesIO()
    msg.serialize(buf)
    assert header_stamp(buf.getvalue()) == pytest.approx(141.9, abs=1e-9)


@pytest.mark.parametrize("raw", [None, b"", b"\x00" * 11])
def test_short_buffer_has_no_stamp(raw) -> None:
    assert header_stamp(raw) is None
