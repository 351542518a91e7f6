"""RViz (Debian's rviz) with config/onshore.rviz under a virtual X server (Debian's xvfb), on a
live simulated mission: it must come up, stay up and log no error (issue 13 part 2)."""
from __future__ import annotations

import re
import shutil
import subprocess
import time
from pathlib import Path

import pytest

from g500_onshore.ros.processes import PACKAGE_ROOT, free_port, ros_env, stop_group
from g500_onshore.ros.rviz import start_xvfb

# The ROS part runs on two processes (`make test`): RViz renders in software (llvmpipe) and the
# netns missions start two hosts' graphs; the two share one process so that they never overlap.
pytestmark = [pytest.mark.rostest, pytest.mark.xdist_group("desktop_and_netns")]


def _tail(path: Path, chars: int = 2000) -> str:
    try:
        return path.read_text(errors="replace")[-chars:]
    except OSError:
        return "(none)"


#: roslaunch's line when a node ends; rviz.launch respawns RViz (see there)
DIED = "process has died"


def test_rviz_stays_up_without_errors(tmp_path: Path) -> None:
    for exe in ("rviz", "Xvfb", "roslaunch"):
        assert shutil.which(exe, path=ros_env(tmp_path)["PATH"]), f"{exe} is not installed (make setup installs it)"
    port = free_port()
    env = ros_env(tmp_path / "ros_home", f"http://127.0.0.1:{port}", "127.0.0.1")
    xvfb, display = start_xvfb(tmp_path)
    env["DISPLAY"] = display
    sim_log = open(tmp_path / "sim.log", "w")
    rviz_log_path = tmp_path / "rviz.log"
    rviz_log = open(rviz_log_path, "w")
    sim = subprocess.Popen(["roslaunch", "-p", str(port), str(PACKAGE_ROOT / "launch_xml" / "sim.launch"),
                            "scenario:=harsh", "time_factor:=2", "bridge_output:=log"], env=env,
                           stdout=sim_log, stderr=subprocess.STDOUT, start_new_session=True)
    rviz = None

    def died() -> int:
        return _tail(rviz_log_path, 10**7).count(DIED)

    def state() -> str:
        sim_log.flush()
        rviz_log.flush()
        return (f"roslaunch {'running' if rviz is None or rviz.poll() is None else f'exit {rviz.returncode}'}; "
                f"Xvfb {'running' if xvfb.poll() is None else f'exited {xvfb.returncode}'}; simulated graph "
                f"{'running' if sim.poll() is None else f'exited {sim.returncode}'}\n"
                f"--- rviz.launch output:\n{_tail(rviz_log_path, 3000)}\n"
                f"--- xvfb.log:\n{_tail(tmp_path / 'xvfb.log')}\n--- sim.log:\n{_tail(tmp_path / 'sim.log')}")

    try:
        deadline = time.monotonic() + 60.0
        while subprocess.run(["rostopic", "list"], env=env, capture_output=True, text=True,
                             timeout=30).stdout.find("/girona500/onshore/odometry") < 0:
            assert sim.poll() is None, "the simulated graph ended early"
            assert time.monotonic() < deadline, "the simulated graph did not come up"
            time.sleep(0.5)
        rviz = subprocess.Popen(["roslaunch", str(PACKAGE_ROOT / "launch_xml" / "rviz.launch")], env=env,
                                stdout=rviz_log, stderr=subprocess.STDOUT, start_new_session=True)
        # RViz subscribes to the config's topics once it is up: wait for its subscription
        deadline = time.monotonic() + 60.0
        while True:
            info = subprocess.run(["rostopic", "info", "/girona500/onshore/markers"], env=env, capture_output=True,
                                  text=True, timeout=30).stdout
            if "g500_onshore_rviz" in info:
                break
            assert rviz.poll() is None, f"RViz's roslaunch exited at start\n{state()}"
            assert time.monotonic() < deadline, f"RViz did not subscribe within 60 s\n{state()}"
            time.sleep(0.5)
        # Debian's rviz under software OpenGL crashes now and then while it makes its GL
        # context (SIGSEGV/SIGABRT in its start-up, about 1 start in 8 here); rviz.launch
        # respawns it. One such start is tolerated (and shown); more, or any once it is up, fail.
        at_start = died()
        if at_start:
            print(f"RViz crashed {at_start}x while starting and was respawned:\n{_tail(rviz_log_path, 1500)}")
        assert at_start <= 1, f"RViz crashed {at_start} times while starting\n{state()}"
        time.sleep(6.0)           # let it render the live mission for a while (12 s of it)
        assert rviz.poll() is None and died() == at_start, f"RViz died while rendering the mission\n{state()}"
    finally:
        if rviz is not None:
            stop_group(rviz, grace=10.0)
        stop_group(sim, grace=10.0)
        stop_group(xvfb, grace=5.0)
        sim_log.close()
        rviz_log.close()
    out = _tail(rviz_log_path, 10**7)
    errors = [ln for ln in out.splitlines() if re.search(r"\[\s*ERROR\]|\bERROR\b", ln)]
    assert not errors, "RViz logged errors:\n" + "\n".join(errors[:20])
