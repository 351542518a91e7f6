"""A mission flown across a real network link: two network namespaces (issue 8, last bullet).

The vehicle host (namespace ``g500veh-<pid>``) runs the ROS master and the simulated
Girona500 (``test/netns/vehicle.launch``, harsh scenario: 0.2 m/s current and navigation
noise); the shore host (``g500shore-<pid>``) runs the product's onshore bridge exactly as an
operator would (``launch_xml/onshore.launch`` with ``ROS_MASTER_URI`` = the vehicle's master
and ``ROS_IP`` = its own address). The two are joined by a veth pair (``test/netns/netns_link.py``);
in the ``netem`` case each direction gets ``tc netem delay 75ms 25ms loss 2.5%``. Every
message between the hosts is real TCPROS over that link. The mission is
``test/netns/short_mission.yaml`` (one 15 m leg at 1 m depth) in simulated time: the
simulated vehicle owns ``/clock`` (which crosses the link like every other topic) in lockstep
with the bridge, so that a busy machine slows the mission down instead of starving the bridge
of navigation (on the wall clock this test failed on a loaded machine, issue 14). The judge
waits while simulated time advances (not a fixed wall time), up to a simulated-time limit.

Checked: the mission completes; the cross-track RMSE of the true position is within the
SPEC 8 harsh bar + 20 % (ROS runs within 20 % of the headless bars; the headless run of this
mission gives 0.011 m); the nodes registered with their namespace's address and the bridge's
navigation connection is TCPROS from the vehicle's address; the one-way navigation delay
vehicle -> shore, on the wall clock (both namespaces share the kernel's clock: each host
records when each navigation message arrived), shows the netem delay (or its absence on the
plain link).

Skipped, with the reason, where the machine does not permit it: not root, no iproute2,
``ip netns add`` or veth refused, or (``netem`` case only) no ``sch_netem`` in the kernel.
Everything started is stopped by PID (its own process group) and the namespaces deleted,
whatever happens.
"""
from __future__ import annotations

import importlib.util
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import urlparse

import pytest

from g500_onshore.ros.processes import ros_env, stop_group

ROOT = Path(__file__).resolve().parents[1]
NETNS_DIR = ROOT / "test" / "netns"
MISSION = NETNS_DIR / "short_mission.yaml"
VEHICLE_LAUNCH = NETNS_DIR / "vehicle.launch"
ONSHORE_LAUNCH = ROOT / "launch_xml" / "onshore.launch"
CHECK = NETNS_DIR / "mission_check.py"

NETEM = "delay 75ms 25ms loss 2.5%"
NETEM_DELAY_MS = 75.0
RMSE_BAR = 0.12            # [m] SPEC 8 harsh bar 0.10 m, + 20 % for a ROS run
MAX_MISSION_TIME = 90.0    # [s] of simulated time; headless: 25.3 s
MAX_SIM_TIME = 120.0       # [s] of simulated time the judge waits for "done"
STALL_TIMEOUT = 20.0       # [s] wall without a progress record: the graph is stuck
BRIDGE_START_TIMEOUT = 30.0
CHECK_WALL_TIMEOUT = 150.0  # [s] the judge's last-resort wall limit (simulated time slows under load)
CASE_WALL_LIMIT = 170.0    # [s] per case
MASTER_PORT = 11311        # a fresh namespace has its own ports


def _link_module():
    spec = importlib.util.spec_from_file_location("g500_netns_link", NETNS_DIR / "netns_link.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod        # dataclasses resolve the module by name
    spec.loader.exec_module(mod)
    return mod


NL = _link_module()


class Procs:
    """Processes this test started (each its own session: pgid = pid); stopped in reverse."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.items: list[tuple[str, subprocess.Popen, object]] = []

    def start(self, name: str, argv: list[str], env: dict[str, str]) -> subprocess.Popen:
        log = open(self.folder / f"{name}.log", "w", encoding="utf-8")  # noqa: SIM115 - closed in stop
        p = subprocess.Popen(argv, cwd=str(ROOT), env=env, stdout=log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, start_new_session=True)
        self.items.append((name, p, log))
        return p

    def log(self, name: str) -> str:
        try:
            return (self.folder / f"{name}.log").read_text(errors="replace")
        except OSError:
            return ""

    def stop(self, name: str) -> None:
        for i, (n, p, log) in enumerate(self.items):
            if n == name:
                stop_group(p)
                log.close()
                del self.items[i]
                return

    def stop_all(self) -> None:
        while self.items:
            self.stop(self.items[-1][0])

    def tails(self, lines: int = 25) -> str:
        out = []
        for f in sorted(self.folder.glob("*.log")):
            text = f.read_text(errors="replace").splitlines()[-lines:]
            out.append(f"--- {f.name}\n" + "\n".join(text))
        return "\n".join(out)


def _wait_log(procs: Procs, name: str, text: str, timeout: float, proc: subprocess.Popen) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if text in procs.log(name):
            return True
        if proc.poll() is not None:
            return False
        time.sleep(0.1)
    return False


def _link_delay_ms(vehicle: dict, shore: dict) -> dict:
    spec = importlib.util.spec_from_file_location("g500_netns_check", CHECK)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)     # (imports rospy: the ROS tests run with it)
    return mod.link_delay_ms(vehicle, shore)


@pytest.mark.rostest
@pytest.mark.xdist_group("desktop_and_netns")     # never beside the RViz test (see test_rviz.py)
@pytest.mark.parametrize("netem", ["", NETEM], ids=["veth", "veth_netem"])
def test_mission_across_namespaces(netem: str, tmp_path: Path) -> None:
    for tool in ("roscore", "roslaunch"):
        assert shutil.which(tool, path=ros_env(tmp_path)["PATH"]), \
            f"Debian's {tool} is not installed (make setup installs the ROS packages)"
    t0 = time.monotonic()
    link = NL.Link()
    procs = Procs(tmp_path)
    try:
        try:
            link.up()
            if netem:
                link.impair(netem)
        except NL.LinkUnavailable as exc:
            pytest.skip(f"network namespace link not available here: {exc}")
        veh, shore = link.vehicle_ip, link.shore_ip
        env_v = ros_env(tmp_path / "vehicle_home", f"http://{veh}:{MASTER_PORT}", veh)
        env_s = ros_env(tmp_path / "shore_home", f"http://{veh}:{MASTER_PORT}", shore)
        for e in (env_v, env_s):
            Path(e["ROS_LOG_DIR"]).mkdir(parents=True)
        print(f"link: {link.vehicle_ns} {veh} <-> {link.shore_ns} {shore}; {link.qdiscs()}")

        # the vehicle runs the master; the bridge joins it from the shore and is up before the
        # vehicle starts moving (as an operator starts the bridge, then the vehicle's mission)
        procs.start("roscore", link.argv(link.vehicle_ns, ["roscore", "-p", str(MASTER_PORT)]), env_v)
        bridge = procs.start("bridge", link.argv(link.shore_ns, [
            "roslaunch", "--wait", str(ONSHORE_LAUNCH), f"mission:={MISSION}", "autostart:=true",
            "state_file:=", "restore_state:=false", "use_sim_time:=true",
            # a simulated vehicle: the operator overrides the pre-dive check (issue 20)
            "thruster_check_required:=false", "enable_thrusters:=true"]), env_s)
        assert _wait_log(procs, "bridge", "waypoints, ", BRIDGE_START_TIMEOUT, bridge), \
            f"the bridge did not start within {BRIDGE_START_TIMEOUT:g} s\n{procs.tails()}"
        probe_out, check_out = tmp_path / "vehicle_probe.json", tmp_path / "check.json"
        procs.start("probe", link.argv(link.vehicle_ns, [sys.executable, str(CHECK), "--role", "vehicle",
                                                          "--out", str(probe_out)]), env_v)
        procs.start("vehicle", link.argv(link.vehicle_ns, ["roslaunch", "--wait", str(VEHICLE_LAUNCH)]), env_v)
        check = procs.start("check", link.argv(link.shore_ns, [
            sys.executable, str(CHECK), "--out", str(check_out), "--wall-timeout", str(CHECK_WALL_TIMEOUT),
            "--stall-timeout", str(STALL_TIMEOUT), "--max-sim-time", str(MAX_SIM_TIME)]), env_s)
        left = CASE_WALL_LIMIT - (time.monotonic() - t0)
        try:
            check.wait(timeout=max(5.0, left))
        except subprocess.TimeoutExpired:
            pytest.fail(f"the judge did not finish within {CASE_WALL_LIMIT:g} s wall\n{procs.tails()}")
        procs.stop("probe")                   # SIGINT: it writes what it saw on shutdown
        assert check_out.is_file(), f"the judge wrote no result (exit {check.returncode})\n{procs.tails()}"
        r = json.loads(check_out.read_text())
        probe = json.loads(probe_out.read_text()) if probe_out.is_file() else {}
        delay = _link_delay_ms(probe.get("nav_wall") or {}, r.get("nav_wall") or {})
        wall = time.monotonic() - t0
        print(f"NETNS_RESULT link={'netem ' + netem if netem else 'plain veth'} completed={r['completed']} "
              f"mission_time={r.get('mission_time', float('nan')):.1f}s rmse={r.get('rmse', float('nan')):.4f}m "
              f"mae={r.get('mae', float('nan')):.4f}m max_abs={r.get('max_abs', float('nan')):.4f}m "
              f"samples={r.get('samples')} nav_delay_ms={delay} setpoints={probe.get('setpoints')} "
              f"stop={r.get('stop')} wall={wall:.1f}s")
        ok = r["completed"] and r.get("rmse", 1e9) <= RMSE_BAR
        if not ok:
            print(procs.tails())

        # the graph really spans the two hosts, over TCPROS across the veth pair
        assert urlparse(r.get("onshore_uri", "")).hostname == shore, r
        assert urlparse(r.get("sim_vehicle_uri", "")).hostname == veh, r
        links = r.get("navigation_links") or []
        assert any(c[3] == "TCPROS" and veh in str(c[6]) for c in links), \
            f"the bridge's navigation connection is not TCPROS from {veh}: {links}"
        # the mission, judged as the ROS mission rostests judge it
        assert r["completed"], f"mission not completed ({r.get('stop')}; last phase {r.get('final_phase')}, " \
                               f"waypoint {r.get('final_waypoint')} of {r.get('n_waypoints')})"
        assert r["mission_time"] <= MAX_MISSION_TIME, f"mission time {r['mission_time']:.1f} s"
        assert r["samples"] > 100, f"only {r['samples']} cross-track samples"
        assert r["rmse"] <= RMSE_BAR, f"cross-track RMSE {r['rmse']:.4f} m > {RMSE_BAR} m"
        # the link delay vehicle -> shore: netem's (75 ms +- 25 ms) or a plain veth's (about nothing)
        assert delay["n"] > 100, f"only {delay['n']} navigation messages seen on both hosts"
        age = delay["median"]
        if netem:
            assert age >= 0.6 * NETEM_DELAY_MS, f"navigation delay {age:.1f} ms: netem not in effect?"
        else:
            assert age < 20.0, f"navigation delay {age:.1f} ms on a plain veth pair"
    finally:
        procs.stop_all()
        for ns in (link.vehicle_ns, link.shore_ns):
            for pid in link.pids(ns):          # only processes of our own namespaces
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        problems = link.down()
        assert not problems, problems
