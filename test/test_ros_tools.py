"""The operator's own ROS tools on the COLA2 topics with no COLA2 installed (issue 13 part 5).

The cola2_msgs package built from the shipped definitions (``interfaces/package.py``) lets
Debian's ``rosmsg show`` find the definitions and ``rostopic echo`` load the classes; a real
simulated graph (sim vehicle + bridge, private master) gives it something to echo.
"""
from __future__ import annotations

import contextlib
import json
import sys
import shutil
import subprocess
import time
from pathlib import Path
from typing import Iterator

import pytest

from g500_onshore.interfaces import rospy_class
from g500_onshore.interfaces.package import build_package, python_dir, share_dir
from g500_onshore.ros.processes import PACKAGE_ROOT, free_port, ros_env, stop_group

pytestmark = pytest.mark.rostest


@pytest.fixture(scope="module")
def cola2_env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    root = build_package(tmp_path_factory.mktemp("cola2_ws"))
    env = ros_env(tmp_path_factory.mktemp("ros_home"))
    env["ROS_PACKAGE_PATH"] = f"{share_dir(root).parent}:{env['ROS_PACKAGE_PATH']}"
    env["PYTHONPATH"] = f"{python_dir(root)}:{env.get('PYTHONPATH', '')}".rstrip(":")
    return env


def test_rosmsg_show_and_md5(cola2_env: dict[str, str]) -> None:
    out = subprocess.run(["rosmsg", "show", "cola2_msgs/NavSts"], env=cola2_env, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    for field in ("global_position", "body_velocity", "orientation_rate", "position_variance"):
        assert field in out.stdout
    for name in ("NavSts", "Setpoints", "SafetySupervisorStatus"):
        md5 = subprocess.run(["rosmsg", "md5", f"cola2_msgs/{name}"], env=cola2_env, capture_output=True,
                             text=True, timeout=60)
        assert md5.stdout.strip() == rospy_class(name)._md5sum, (name, md5.stdout, md5.stderr)


def test_generated_classes_import_under_debian_python(cola2_env: dict[str, str]) -> None:
    code = "import cola2_msgs.msg as m; print(m.NavSts._md5sum, m.Setpoints._type)"
    out = subprocess.run(["/usr/bin/python3", "-c", code], env=cola2_env, capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == [rospy_class("NavSts")._md5sum, "cola2_msgs/Setpoints"]


def _echo(topic: str, env: dict[str, str], timeout: float = 60.0) -> str:
    out = subprocess.run(["rostopic", "echo", "-n", "1", topic], env=env, capture_output=True, text=True,
                         timeout=timeout)
    assert out.returncode == 0, f"rostopic echo {topic}: exit {out.returncode}: {out.stderr[-2000:]}"
    return out.stdout


@contextlib.contextmanager
def _sim_graph(env: dict[str, str], log_path: Path, wait_topic: str) -> Iterator[subprocess.Popen]:
    """The simulated mission (sim vehicle + bridge, paper scenario, 2x) on the master of ``env``;
    yields once ``wait_topic`` is advertised; always stopped again."""
    port = env["ROS_MASTER_URI"].rsplit(":", 1)[1]
    log = open(log_path, "w")
    proc = subprocess.Popen(["roslaunch", "-p", port, str(PACKAGE_ROOT / "launch_xml" / "sim.launch"),
                             "scenario:=paper", "link:=false", "time_factor:=2", "bridge_output:=log"],
                            env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline = time.monotonic() + 60.0
        while wait_topic not in subprocess.run(["rostopic", "list"], env=env, capture_output=True, text=True,
                                               timeout=30).stdout.split():
            assert proc.poll() is None, f"roslaunch ended early (exit {proc.returncode}; see {log_path})"
            assert time.monotonic() < deadline, "the simulated graph did not come up within 60 s"
            time.sleep(0.5)
        yield proc
    finally:
        stop_group(proc, grace=10.0)
        log.close()


def _master_env(base: dict[str, str]) -> dict[str, str]:
    return dict(base, ROS_MASTER_URI=f"http://127.0.0.1:{free_port()}", ROS_IP="127.0.0.1")


def test_rostopic_echo_during_a_simulated_mission(cola2_env: dict[str, str], tmp_path: Path) -> None:
    assert shutil.which("rostopic", path=cola2_env["PATH"]), "Debian's rostopic is not installed"
    env = _master_env(cola2_env)
    with _sim_graph(env, tmp_path / "roslaunch.log", "/girona500/controller/thruster_setpoints"):
        nav = _echo("/girona500/navigator/navigation", env)
        for field in ("global_position:", "latitude:", "body_velocity:", "orientation_rate:", "yaw:"):
            assert field in nav, nav
        sp = _echo("/girona500/controller/thruster_setpoints", env)
        assert "setpoints:" in sp and "frame_id:" in sp, sp


def test_monitor_json_on_a_live_graph(tmp_path: Path) -> None:
    """``g500 monitor --json`` on a running simulated mission: one JSON object per refresh."""
    env = _master_env(ros_env(tmp_path / "ros_home"))
    with _sim_graph(env, tmp_path / "roslaunch.log", "/girona500/onshore/odometry"):
        out = subprocess.run([sys.executable, "-m", "g500_onshore.cli", "monitor", "--json", "--count", "6"],
                             env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    lines = [json.loads(ln) for ln in out.stdout.splitlines()]
    assert len(lines) == 6
    last = lines[-1]
    assert last["driver"] == "autonomy" and last["n_waypoints"] == 4 and 1 <= last["waypoint"] <= 4
    assert 15.0 < last["nav_rate"] < 25.0 and 7.0 < last["setpoint_rate"] < 13.0   # 20 Hz / 10 Hz of ROS time
    assert last["nav_age"] < 0.5 and last["link_loss"] < 0.02
    assert last["depth_error"] is not None and last["cross_track"] is not None
