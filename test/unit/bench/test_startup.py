"""Start-up: the ``g500 simulate`` path imports no heavy library at import time (issue 15).

The start-up figure itself is a benchmark (``bench/startup.py``); this checks its cause.
"""
from __future__ import annotations

import json
import subprocess
import sys

from g500_onshore.bench import startup

HEAVY = ("scipy", "matplotlib", "rosbags", "filterpy", "pandas", "dask", "tqdm", "rospy")


def test_simulate_path_imports_no_heavy_library() -> None:
    code = ("import sys, json\n"
            "import g500_onshore.cli, g500_onshore.sim.loop, g500_onshore.gnc.cycle, g500_onshore.params\n"
            "from g500_onshore.gnc.navigation import NavigationFilter\n"
            "NavigationFilter()\n"
            f"print(json.dumps(sorted({{m.split('.')[0] for m in sys.modules}} & set({list(HEAVY)!r}))))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert json.loads(out) == []


def test_the_benchmark_runs_g500_simulate_of_this_environment() -> None:
    cmd = startup.simulate_command()
    assert cmd[-4:] == ["simulate", "--scenario", "paper", "--json"]
    assert cmd[0].startswith(sys.executable.rsplit("/", 1)[0])
