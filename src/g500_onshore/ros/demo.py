"""``make demo`` / ``g500 demo``: the harbour mission through ROS, recorded, analysed.

1. starts ``launch_xml/demo.launch`` (simulated Girona500 + WiFi link emulator + onshore
   bridge + ``rosbag record``) with its own ROS master on a free port, in simulated time
   ``time_factor`` times faster than the wall clock;
2. follows ``mission_progress`` and shows waypoint k/n, elapsed mission time and an ETA;
3. the bridge ends the launch when the mission is done (or after ``max_mission_time``);
   rosbag closes the bag cleanly on the launch's shutdown;
4. leaves an MCAP copy of the bag beside it (``demo.mcap``, issue 21: for Foxglove and
   PlotJuggler; ``trials/bagio/convert.py``);
5. analyses the bag (``trials/analysis/``) and writes the report into the run folder
   ``runs/<timestamp>/``, then prints the Table 4 indicators beside the article's.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
from datetime import datetime
from pathlib import Path
from typing import Any

from ..params import CONFIG_DIR, load_mission, load_topics
from ..records import Progress, waypoint_number
from ..trials.indicators import ARTICLE_TABLE4
from ..trials.monitor import mission_clock
from .processes import PACKAGE_ROOT, free_port, ros_env, stop_group

__all__ = ["run_demo"]

LAUNCH = PACKAGE_ROOT / "launch_xml" / "demo.launch"   # the package's, whatever G500_CONFIG_DIR says


class _Monitor:
    """Subscribes to the bridge's progress and prints one line per change of waypoint or driver,
    else one every ``PRINT_EVERY`` (2 wall seconds); the cross-track error reads ``--`` until the
    bridge has an estimate."""

    PRINT_EVERY = 2.0   # wall seconds between two unchanged lines

    def __init__(self) -> None:
        self.last: Progress | None = None
        self.t0: float | None = None
        self._printed: tuple = (None, None)
        self._last_print = -math.inf

    def on_progress(self, text: str) -> None:
        try:
            p = Progress.from_json(text)
        except ValueError:
            return
        t = p.t if math.isfinite(p.t) else 0.0
        if self.t0 is None and p.source == "autonomy":
            self.t0 = t
        self.last = p
        k, n = p.active_waypoint, p.n_waypoints
        driver, phase = str(p.source), str(p.phase)
        # the mission's own clock, as the bridge knows it (issue 21; trials/monitor.py)
        el, et = mission_clock(p.as_dict(), self.t0)
        elapsed = el if el is not None else 0.0
        eta = et if et is not None else math.nan
        key = (k, driver if phase != "done" else "done")
        now = time.monotonic()
        if key != self._printed or now - self._last_print > self.PRINT_EVERY:
            self._printed, self._last_print = key, now
            eta_s = f"ETA {eta:5.0f} s" if math.isfinite(eta) else "ETA   --"
            print(self.line(p, k, n, phase, driver, elapsed, eta_s), flush=True)

    @staticmethod
    def line(p: Progress, k: int, n: int, phase: str, driver: str, elapsed: float, eta_s: str) -> str:
        """The progress line (``e = --`` while the bridge has no cross-track estimate)."""
        reason = f" ({p.reason})" if p.reason else ""
        e = p.cross_track
        e_s = f"{float(e):+.3f} m" if isinstance(e, (int, float)) and math.isfinite(e) else "--"
        return (f"  waypoint {waypoint_number(k, n)}/{n}  {phase:8s} driver {driver:9s} "
                f"elapsed {elapsed:6.1f} s  {eta_s}  e = {e_s}{reason}")


def _mcap_copy(bag: Path) -> Path | None:
    """``demo.mcap`` beside the ROS 1 bag (issue 21): ROS 2 profile (rosbags' converter), else
    the ROS 1 profile with the bytes unchanged; None (with a line saying why) if neither works."""
    from ..trials.bagio.convert import bag_to_ros1_mcap, convert_bag

    dst = bag.with_name(bag.name.split(".bag")[0] + ".mcap")
    try:
        return convert_bag(bag, dst, overwrite=True)
    except Exception as exc:  # noqa: BLE001 - the ROS 1 bag is the record; the copy is a convenience
        first = exc
    try:
        if dst.exists():
            dst.unlink()
        return bag_to_ros1_mcap(bag, dst)
    except Exception as exc:  # noqa: BLE001
        print(f"g500 demo: no MCAP copy ({first}; {exc})", flush=True)
        return None


def run_demo(scenario: str = "paper", out: str | None = None, time_factor: float = 20.0,
             wall_timeout: float = 900.0) -> int:
    """Run the demo; returns the exit status (0: mission completed and analysed)."""
    import rospy
    from std_msgs.msg import String

    from ..gnc.coverage import mission_waypoints
    from ..trials.analysis import analyse_trial, metrics
    from ..trials.analysis.events import describe_interval
    from ..trials.bagio import read_trial
    from ..trials.report import write_report

    run_dir = Path(out) if out else Path("runs") / datetime.now().strftime("%Y%m%d-%H%M%S")
    run_dir.mkdir(parents=True, exist_ok=True)
    bag = (run_dir / "demo.bag").resolve()
    mission_file = CONFIG_DIR / "mission_harbour.yaml"
    mission = load_mission(mission_file)
    wps = mission_waypoints(mission)
    total = sum(math.dist(wps[i][:2], wps[i + 1][:2]) for i in range(len(wps) - 1))

    port = free_port()
    env = ros_env((run_dir / "ros_home").resolve(), f"http://127.0.0.1:{port}", "127.0.0.1")
    log = open(run_dir / "roslaunch.log", "w")
    cmd = ["roslaunch", "-p", str(port), str(LAUNCH),
           f"bag:={bag}", f"scenario:={scenario}", f"time_factor:={time_factor}",
           f"mission:={mission_file}"]
    print(f"g500 demo: scenario {scenario}, {len(wps)} waypoints ({total:.1f} m), "
          f"{time_factor:g}x simulated time; run folder {run_dir}", flush=True)
    print(f"g500 demo: its ROS master is http://127.0.0.1:{port}; the operator's view: "
          f"make rviz ROS_MASTER_URI=http://127.0.0.1:{port}  (or g500 monitor with that ROS_MASTER_URI)",
          flush=True)
    proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    mon = _Monitor()
    for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME"):   # this process's monitor node joins it
        os.environ[k] = env[k]
    os.environ.pop("ROS_HOSTNAME", None)
    t_wall = time.monotonic()
    try:
        # wait for the master, then follow the progress topic
        import rosgraph

        while not rosgraph.is_master_online() and proc.poll() is None:
            if time.monotonic() - t_wall > 30:
                raise RuntimeError("the ROS master did not come up within 30 s (see roslaunch.log)")
            time.sleep(0.2)
        if proc.poll() is None:
            rospy.init_node("g500_demo_monitor", anonymous=True, disable_signals=True)
            rospy.Subscriber(load_topics().mission_progress, String, lambda m: mon.on_progress(m.data),
                             queue_size=50)
        while proc.poll() is None:
            if time.monotonic() - t_wall > wall_timeout:
                print(f"g500 demo: wall-clock limit {wall_timeout:.0f} s reached; stopping", flush=True)
                break
            time.sleep(0.2)
    except KeyboardInterrupt:
        print("g500 demo: interrupted; stopping the launch", flush=True)
    finally:
        if proc.poll() is None:
            stop_group(proc, grace=30.0)
        log.close()
        if rospy.core.is_initialized():
            rospy.signal_shutdown("demo finished")
    wall = time.monotonic() - t_wall
    if not bag.exists():
        active = Path(str(bag) + ".active")
        if active.exists():
            print(f"g500 demo: the recorder did not close the bag; analysing what {active.name} holds", flush=True)
            bag = active
        else:
            print(f"g500 demo: error: no bag was recorded (see {run_dir / 'roslaunch.log'})", file=sys.stderr)
            return 2
    mcap = _mcap_copy(bag)
    data = read_trial(bag, recover=True)
    result = analyse_trial(data, mission)
    report = write_report(result, run_dir)
    m = metrics(result)
    (run_dir / "metrics.json").write_text(json.dumps(m, indent=1, default=str) + "\n")
    print(f"\nmission {'completed' if m.get('completed') else 'NOT completed'} in {m.get('mission_time', math.nan):.1f} s "
          f"of simulated time ({wall:.0f} s wall); bag {bag}")
    print(f"Table 4 (cross-track error e(t), {m.get('basis')}, {m.get('samples')} samples):")
    print(f"  {'':6s}{'this run':>12s}{'article (sea)':>16s}")
    for k in ("rmse", "mae", "sd"):
        print(f"  {k.upper():6s}{m.get(k, math.nan):12.4f}{ARTICLE_TABLE4[k]:16.4f}")
    print(f"  max |e| {m.get('max_abs', math.nan):.4f} m; navigation-based RMSE {m.get('nav_rmse', math.nan):.4f} m")
    happened = [describe_interval(iv) for iv in m.get("interruptions", [])]
    happened += [f"navigation gap {g['start']:.1f}-{g['end']:.1f} s ({g['duration']:.2f} s)" for g in m.get("nav_gaps", [])]
    print("what happened: " + ("autonomy drove throughout (no stop, override or navigation gap)" if not happened
                               else f"{len(happened)} interruption(s)"))
    for line in happened:
        print(f"  {line}")
    if mcap is not None:
        print(f"MCAP copy of the bag (Foxglove, PlotJuggler, g500 analyse): {mcap.resolve()}")
    print(f"report: {report.resolve()}")
    return 0 if m.get("completed") else 1

