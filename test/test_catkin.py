"""The package builds as an ordinary catkin package in a workspace (catkin_make, Debian ROS)."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from g500_onshore.ros.processes import PACKAGE_ROOT, ros_env


@pytest.mark.rostest
def test_catkin_make_builds_and_installs_the_package(tmp_path: Path) -> None:
    catkin_make = shutil.which("catkin_make", path="/usr/bin")
    assert catkin_make, "Debian's catkin is not installed (make setup installs it)"
    ws = tmp_path / "ws"
    (ws / "src").mkdir(parents=True)
    (ws / "src" / "g500_onshore").symlink_to(PACKAGE_ROOT, target_is_directory=True)
    env = ros_env(tmp_path / "ros_home")
    # SPEC 2: catkin_make with a Debian interpreter and /usr/bin ahead on PATH
    env["PATH"] = os.pathsep.join(["/usr/bin", env["PATH"]])
    env.pop("ROS_PACKAGE_PATH", None)
    env["PWD"] = str(ws)              # catkin_make takes the workspace from $PWD
    cmd = [catkin_make, f"-DPYTHON_EXECUTABLE={sys.executable}", "install"]
    r = subprocess.run(cmd, cwd=ws, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    # the devel space relays the executables with the interpreter catkin was given; the
    # install space keeps "#!/usr/bin/env python3" (catkin rewrites only "env python")
    for name in ("onshore_node", "sim_vehicle_node", "link_emulator_node"):
        devel = ws / "devel" / "lib" / "g500_onshore" / name
        inst = ws / "install" / "lib" / "g500_onshore" / name
        assert devel.is_file() and inst.is_file(), name
        assert devel.read_text().splitlines()[0] == f"#!{sys.executable}"
        assert inst.read_text().splitlines()[0] == "#!/usr/bin/env python3"
    share = ws / "install" / "share" / "g500_onshore"
    assert (share / "launch_xml" / "sim.launch").is_file()
    assert (share / "config" / "vehicle.yaml").is_file()
    # the devel space finds the package and its Python code
    probe = ("source devel/setup.bash && rospack find g500_onshore && "
             f"{sys.executable} -c 'import g500_onshore.params as p; print(p.load_vehicle().mass)'")
    r = subprocess.run(["bash", "-c", probe], cwd=ws, env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr[-2000:]
    lines = r.stdout.split()
    assert Path(lines[0]).resolve() == PACKAGE_ROOT.resolve()
    assert float(lines[-1]) == 180.0
