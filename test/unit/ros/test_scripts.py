"""The executables run under an interpreter that imports rospy, whatever python3 PATH gives."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPTS = Path(__file__).resolve().parents[3] / "scripts"


def _foreign_python() -> str | None:
    """A python3 on the machine that cannot import rospy (e.g. pyenv's), if there is one."""
    for p in os.environ.get("PATH", "").split(os.pathsep) + ["/usr/local/bin", "/root/.pyenv/shims"]:
        c = shutil.which("python3", path=p)
        if c and os.path.realpath(c) not in (os.path.realpath(sys.executable), "/usr/bin/python3.11"):
            r = subprocess.run([c, "-c", "import rospy"], capture_output=True)
            if r.returncode != 0:
                return c
    return None


def test_every_node_executable_is_a_thin_shell() -> None:
    for name in ("onshore_node", "sim_vehicle_node", "link_emulator_node"):
        text = (SCRIPTS / name).read_text()
        assert text.startswith("#!/usr/bin/env python3\n")
        assert f"from g500_onshore.ros.{name} import main" in text and "g500_interpreter.ensure()" in text
        assert os.access(SCRIPTS / name, os.X_OK)
        assert len([ln for ln in text.splitlines() if ln and not ln.startswith("#")]) <= 8


def test_a_foreign_python3_re_runs_with_one_that_imports_rospy(tmp_path: Path) -> None:
    foreign = _foreign_python()
    if foreign is None:
        pytest.skip("no python3 on this machine that lacks rospy")
    probe = tmp_path / "probe"
    probe.write_text(f"import sys\nsys.path.insert(0, {str(SCRIPTS)!r})\nimport g500_interpreter\n"
                     "g500_interpreter.ensure()\nimport rospy, g500_onshore\nprint(sys.executable)\n")
    env = {k: v for k, v in os.environ.items() if k not in ("G500_INTERPRETER_REEXEC", "VIRTUAL_ENV")}
    r = subprocess.run([foreign, str(probe)], capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    used = r.stdout.strip()
    assert os.path.realpath(used) != os.path.realpath(foreign)
