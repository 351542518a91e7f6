"""trials/report.py: the figures and the self-contained HTML report render."""
from __future__ import annotations

import base64
import re
import struct
from pathlib import Path

from g500_onshore.params import parse_mission
from g500_onshore.trials.analysis import analyse_trial
from g500_onshore.trials.bagio import read_trial
from g500_onshore.trials.report import FIG_SIZE_PX, write_report

import trial_fixtures as tf


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_report_renders_with_valid_figures(tmp_path: Path) -> None:
    bag = tmp_path / "r.bag"
    tf.write_sine_bag(bag, ground_truth=True, nav_offset=0.05)
    mission = parse_mission({"coverage": {"corner1": [0, 0], "corner2": [100, 0], "width": -10, "radius": 5,
                                          "depth": 4}})
    res = analyse_trial(read_trial(bag), mission)
    out = tmp_path / "report"
    html_path = write_report(res, out)
    assert html_path == out / "report.html" and html_path.is_file()
    names = ("fig_ned.png", "fig_errors.png", "fig_track.png", "fig_setpoints.png")
    for n in names:
        data = (out / n).read_bytes()
        assert _png_size(data) == FIG_SIZE_PX, n
    html = html_path.read_text()
    imgs = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)
    assert len(imgs) == len(names)
    for b64 in imgs:
        assert _png_size(base64.b64decode(b64)) == FIG_SIZE_PX
    assert "0.2346" in html and "0.1525" in html and "0.2345" in html
    assert "true position" in html and "on the navigation" in html
    assert "http" not in html.split("<body>")[1].replace("http-equiv", "")   # self-contained
    assert (out / "metrics.json").is_file()
    # the yaw error gets its word: turns included, the crab angle into a current (issue 22)
    row = re.search(r"yaw error RMS / max \[deg\]</td><td>([^<]*)</td>", html)
    assert row and "crab angle" in row.group(1) and "turns at the waypoints" in row.group(1)


def test_report_without_setpoints_or_mission(tmp_path: Path) -> None:
    bag = tmp_path / "p.bag"
    from g500_onshore.records import NavSample
    from g500_onshore.trials.bagio import BagWriter

    with BagWriter(bag) as w:
        for i in range(100):
            t = i / 20
            w.nav(t, NavSample(stamp=t, north=0.5 * t, east=0.1, depth=4.0, yaw=0.0))
            if i % 2 == 0:
                w.progress(t, tf.progress_record(t))
    res = analyse_trial(read_trial(bag))
    p = write_report(res, tmp_path / "o")
    assert _png_size((tmp_path / "o" / "fig_setpoints.png").read_bytes()) == FIG_SIZE_PX
    assert "n/a" in p.read_text()   # no coverage completeness without a mission
