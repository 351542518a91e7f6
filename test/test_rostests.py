"""Runs each ``test/rostest/*.test`` with Debian's ``rostest`` (a real ROS graph with its own
master, in simulated time) and checks the JUnit results rostest writes.

Dealt out to the ROS part's two pytest-xdist processes (each rostest starts its own master on a
port of its own, in its own ROS_HOME). Each has a wall-clock timeout; on failure the rostest output is printed. The results
are read from ``$ROS_HOME/test_results/g500_onshore/*.xml`` of a fresh ROS_HOME per test, so
that a stale result of an earlier run cannot pass for this one.
"""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from g500_onshore.ros.processes import ros_env

ROOT = Path(__file__).resolve().parents[1]
ROSTEST_DIR = ROOT / "test" / "rostest"
#: ``G500_ROSTEST_EXTRA=1`` adds ``test/rostest/extra/*.test``: rostests too long for ``make test``
#: (the crash rostest in the body_force output mode).
TESTS = sorted(ROSTEST_DIR.glob("*.test")) + (sorted((ROSTEST_DIR / "extra").glob("*.test"))
                                              if os.environ.get("G500_ROSTEST_EXTRA") == "1" else [])
PACKAGE = "g500_onshore"

#: Busy processes beside each rostest (``G500_CPU_HOG=2``: two ``while 1: pass`` loops, issue
#: 21's "quay laptop is busy"; each ends by itself after the rostest's timeout at the latest).
#: ``tools/mission_repeat.py`` runs the mission rostests this way ten times over.
CPU_HOG = int(os.environ.get("G500_CPU_HOG", "0") or 0)

#: Wall-clock limit per rostest [s] (the graphs run 10-20x faster than real time).
DEFAULT_TIMEOUT = 150.0
TIMEOUTS = {"crash": 240.0, "crash_body_force": 240.0, "mission_paper": 180.0, "mission_harsh": 200.0, "robust_plant": 200.0}


def _results(ros_home: Path) -> tuple[int, list[str]]:
    """(number of test cases, failure/error descriptions) from rostest's JUnit files."""
    folder = ros_home / "test_results" / PACKAGE
    cases, problems = 0, []
    for f in sorted(folder.glob("*.xml")):
        # rostest-*.xml is rostest's summary (one case per <test>, failed when a test node wrote
        # no results); rosunit-*.xml are the test nodes' own unittest cases
        summary = f.name.startswith("rostest-")
        try:
            root = ET.parse(f).getroot()
        except ET.ParseError as exc:
            problems.append(f"{f.name}: unreadable JUnit XML ({exc})")
            continue
        for case in root.iter("testcase"):
            cases += 0 if summary else 1
            for tag in ("failure", "error"):
                for el in case.findall(tag):
                    problems.append(f"{f.name}: {case.get('classname')}.{case.get('name')}: {tag}: "
                                    f"{(el.get('message') or el.text or '').strip()[:2000]}")
    return cases, problems


@pytest.mark.rostest
@pytest.mark.parametrize("test_file", TESTS, ids=[p.stem for p in TESTS])
def test_rostest(test_file: Path, tmp_path: Path) -> None:
    rostest = shutil.which("rostest", path=ros_env(tmp_path)["PATH"])
    assert rostest, "Debian's rostest is not installed (make setup installs python3-rostest)"
    ros_home = tmp_path / "ros_home"
    ros_home.mkdir()
    timeout = TIMEOUTS.get(test_file.stem, DEFAULT_TIMEOUT)
    hogs = [subprocess.Popen([sys.executable, "-c", "import time\nend = time.monotonic() + %f\n"
                              "while time.monotonic() < end: pass" % timeout]) for _ in range(CPU_HOG)]
    t0 = time.monotonic()
    try:
        _run_rostest(rostest, test_file, ros_home, timeout, t0)
    finally:
        for h in hogs:
            h.kill()
            h.wait()


def _run_rostest(rostest: str, test_file: Path, ros_home: Path, timeout: float, t0: float) -> None:
    proc = subprocess.Popen([rostest, str(test_file)], cwd=str(ROOT), env=ros_env(ros_home),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        timed_out = False
    except subprocess.TimeoutExpired:
        timed_out = True
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            try:
                os.killpg(proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                proc.wait(timeout=10)
                break
            except subprocess.TimeoutExpired:
                continue
        out, _ = proc.communicate()
    wall = time.monotonic() - t0
    print(f"rostest {test_file.name}: {wall:.1f} s wall, exit {proc.returncode}")
    # mission_test.py's (and cola2_bridge_test.py's) figures (tools/mission_repeat.py reads them), from the JUnit files' output
    for f in sorted((ros_home / "test_results" / PACKAGE).glob("*.xml")):
        for line in f.read_text(errors="replace").splitlines():
            for tag in ("MISSION_RESULT", "SPOOF_RESULT", "CRASH_RESULT", "COLA2_RESULT"):
                if tag in line:
                    print(line[line.index(tag):])
    cases, problems = _results(ros_home)
    ok = not timed_out and proc.returncode == 0 and cases > 0 and not problems
    if not ok:
        logs = sorted((ros_home / "log").rglob("*.log"))
        tail = "\n".join(f"--- {p.relative_to(ros_home)} (tail)\n" + "\n".join(
            p.read_text(errors="replace").splitlines()[-30:]) for p in logs if p.stat().st_size)
        print(out)
        print(tail)
    assert not timed_out, f"{test_file.name} did not finish within {timeout:g} s wall"
    assert cases > 0, f"{test_file.name}: no JUnit test results written (exit {proc.returncode})"
    assert not problems, "\n".join(problems)
    assert proc.returncode == 0, f"{test_file.name}: rostest exited with {proc.returncode}"
