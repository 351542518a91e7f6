"""Starting and stopping ROS processes from Python (demo, benchmarks, tests).

No rospy here: these helpers build the environment a ROS 1 process needs on Debian
(the project's venv interpreter first on PATH, then /usr/bin; the package on
ROS_PACKAGE_PATH), find a free port for a private master, and stop a process group
cleanly (SIGINT first: roslaunch and rospy shut down on it, rosbag closes its bag).
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

__all__ = ["PACKAGE_ROOT", "free_port", "ros_env", "stop_group"]

#: The package root (where package.xml is).
PACKAGE_ROOT = Path(__file__).resolve().parents[3]


def free_port() -> int:
    """A TCP port on 127.0.0.1 that is free now (for a private ROS master)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def ros_env(ros_home: Path, master_uri: str | None = None, ip: str | None = None) -> dict[str, str]:
    """The environment for a ROS process of this package.

    ``master_uri``: ROS_MASTER_URI to set (None: removed, e.g. for rostest, which starts its
    own master); ``ip``: ROS_IP to set (ROS_HOSTNAME is then removed).
    """
    env = dict(os.environ)
    # the venv's python3 first (Debian's interpreter + the pinned packages), then Debian's
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), "/usr/bin", env.get("PATH", "")])
    env["ROS_PACKAGE_PATH"] = str(PACKAGE_ROOT)
    env["ROS_HOME"] = str(ros_home)
    env["ROS_LOG_DIR"] = str(Path(ros_home) / "log")
    env["PYTHONUNBUFFERED"] = "1"
    env["MPLBACKEND"] = "Agg"
    if master_uri is None:
        env.pop("ROS_MASTER_URI", None)
    else:
        env["ROS_MASTER_URI"] = master_uri
    if ip is not None:
        env["ROS_IP"] = ip
        env.pop("ROS_HOSTNAME", None)
    return env


def stop_group(p: subprocess.Popen, grace: float = 5.0) -> None:
    """Stop the process group of ``p`` (started with ``start_new_session=True``): SIGINT,
    then SIGTERM, then SIGKILL, waiting ``grace`` s after each; then whatever is left of the
    group (roslaunch's nodes)."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        if p.poll() is not None:
            break
        try:
            os.killpg(p.pid, sig)
        except ProcessLookupError:
            break
        try:
            p.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            continue
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
