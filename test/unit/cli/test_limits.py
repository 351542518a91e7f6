"""Every size a user types is bounded (issue 22, config/limits.yaml): given 1e9, every command
stops with one line, exit 2, before it allocates anything for it. Each command runs as a real
process; its peak resident memory and CPU time come from the kernel's own accounting of that
child (``os.wait4``), so other tests and a busy machine do not blur them."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from g500_onshore.params import ParameterError, load_limits, parse_mission, parse_scenario
from g500_onshore.params.limits import Limits, parse_limits

G500 = str(Path(sys.executable).with_name("g500"))
HUGE = "1e9"


def _files(tmp: Path) -> dict[str, str]:
    def w(name: str, data: object) -> str:
        p = tmp / name
        p.write_text(yaml.safe_dump(data))
        return str(p)

    wide = {"corner1": [0, 0], "corner2": [1e9, 1e9], "width": 1e9, "radius": 0.001, "depth": 1}
    return {
        "area": w("area.yaml", {"coverage": wide}),
        "lanes": w("lanes.yaml", {"coverage": {**wide, "corner2": [1e4, 1e4], "width": 1e4}}),
        "long": w("long.yaml", {"waypoints": [[0, 0, 1], [9e4, 0, 1], [-9e4, 0, 1], [9e4, 1, 1]]}),
        "deep": w("deep.yaml", {"waypoints": [[0, 0, 1], [10, 0, 1e9]]}),
        "seeds": w("seeds.yaml", {"name": "huge", "seeds": 10 ** 9}),
        "grid": w("grid.yaml", {"name": "huge", "seeds": 10000, "grid": {"link.delay": [0.0, 0.1, 0.2]}}),
        "long_scenario": w("long_scenario.yaml", {"name": "long", "max_time": 1e9}),
    }


def _commands(f: dict[str, str]) -> list[list[str]]:
    return [
        ["coverage", "--corner1", "0,0", "--corner2", f"{HUGE},{HUGE}", "--width", HUGE, "--radius", "0.001"],
        ["coverage", "--corner1", "0,0", "--corner2", "1e4,1e4", "--width", "1e4", "--radius", "0.001"],
        ["coverage", "--corner1", "0,0", "--corner2", "10,0", "--width", "5", "--radius", "1", "--depth", HUGE],
        ["simulate", "--mission", f["area"]],
        ["simulate", "--mission", f["lanes"], "--json"],
        ["simulate", "--mission", f["long"]],
        ["simulate", "--mission", f["deep"]],
        ["simulate", "--max-time", HUGE],
        ["simulate", "--set", f"max_time={HUGE}"],
        ["simulate", "--set", f"current.speed={HUGE}"],
        ["simulate", "--scenario", f["long_scenario"]],
        ["campaign", f["seeds"], "--out", "unused"],
        ["campaign", f["grid"], "--out", "unused"],
        ["campaign", f["seeds"], "--workers", "1000000000"],
        ["ident-data", "--out", "unused", "--current", f"{HUGE},30"],
        ["ident-data", "--out", "unused", "--thruster-time-constant", HUGE],
        ["analyse", "no-such.bag", "--mission", f["area"]],
        ["identify", "no-such.bag", "--thruster-time-constant", HUGE],
        ["monitor", "--period", HUGE],
        ["demo", "--time-factor", HUGE],
        ["soak", "--lanes-length", HUGE],
    ]


#: Every other numeric option given 1e9 (argparse refuses them before ``run``: in process, cheap).
IN_PROCESS = [
    ["analyse", "a.bag", "b.bag", "--out", "o", "--workers", HUGE],
    ["campaign", "c.yaml", "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", HUGE],
    ["coverage", "--corner1", "0,0", "--corner2", "10,0", "--width", "5", "--radius", "1", "--tolerance-xy", HUGE],
    ["coverage", "--corner1", "0,0", "--corner2", "10,0", "--width", "5", "--radius", "1", "--surge-velocity", HUGE],
    ["monitor", "--count", HUGE],
    ["soak", "--width", HUGE],
    ["soak", "--time-factor", HUGE],
    ["soak", "--wall-timeout", HUGE],
]


def test_every_command_given_sizes_1e9_stops_in_one_line_with_little_memory(tmp_path: Path) -> None:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    procs = []
    for i, argv in enumerate(_commands(_files(tmp_path))):
        err = (tmp_path / f"err{i}").open("w+")
        procs.append((argv, err, subprocess.Popen([G500, *argv], stdout=subprocess.DEVNULL, stderr=err,
                                                  cwd=tmp_path, env=env)))
    for argv, err, p in procs:
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        text = err.read()
        err.close()
        lines = text.strip().splitlines()
        assert p.returncode == 2, (argv, text)
        assert len(lines) == 1 and lines[0].startswith(f"g500 {argv[0]}: error: "), (argv, text)
        assert "limit" in lines[0] and "config/limits.yaml" in lines[0], (argv, text)
        assert usage.ru_maxrss < 1024 * 1024, (argv, usage.ru_maxrss)           # [KiB]: under 1 GB
        assert usage.ru_utime + usage.ru_stime < 2.0, (argv, usage)              # CPU seconds, not wall


@pytest.mark.parametrize("argv", IN_PROCESS, ids=lambda a: f"{a[0]} {a[-2]}")
def test_every_other_numeric_option_given_1e9_is_one_line(argv: list[str], capsys: pytest.CaptureFixture[str],
                                                          tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from g500_onshore import cli

    monkeypatch.chdir(tmp_path)
    try:
        code = cli.main(argv)
    except SystemExit as exc:       # argparse's own refusal
        code = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith(f"g500 {argv[0]}: error: "), err
    assert "limit" in err[0] and "config/limits.yaml" in err[0], err
    assert not any(tmp_path.iterdir())          # nothing written


def test_the_options_lower_bounds_are_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    from g500_onshore import cli

    for argv, says in ((["monitor", "--period", "0"], "> 0 s"), (["monitor", "--count", "2.5"], "whole number"),
                       (["demo", "--time-factor", "nan"], "finite"), (["simulate", "--seed", "-1"], ">= 0"),
                       (["identify", "x.bag", "--thruster-time-constant", "-1"], ">= 0 s"),
                       (["analyse", "x.bag", "--from", "-1"], ">= 0 s")):
        with pytest.raises(SystemExit) as exc:
            cli.main(argv)
        err = capsys.readouterr().err.strip().splitlines()
        assert exc.value.code == 2 and len(err) == 1 and says in err[0], (argv, err)


def test_the_limits_file_is_the_documented_one() -> None:
    lim = load_limits()
    assert isinstance(lim, Limits) and lim.where("max_lanes") == "config/limits.yaml mission.max_lanes"
    readme = (Path(__file__).resolve().parents[3] / "README.md").read_text()
    for name in ("max_waypoints", "max_lanes", "max_length", "max_extent", "max_depth", "max_time",
                 "max_current_speed", "max_thruster_time_constant", "max_runs", "max_seeds", "max_workers"):
        assert f"`{name}`" in readme, name
    with pytest.raises(ParameterError, match="limits.mission.max_lanes"):
        parse_limits({"mission": {"max_waypoints": 10, "max_lanes": 0}})
    with pytest.raises(ParameterError, match="limits.mission.max_waypoints': missing"):
        parse_limits({"mission": {}})


def test_the_bounds_are_inclusive() -> None:
    lim = load_limits()
    parse_scenario({"max_time": lim.max_time, "current": {"speed": lim.max_current_speed}})
    with pytest.raises(ParameterError, match="scenario.max_time"):
        parse_scenario({"max_time": lim.max_time * 1.001})
    n = lim.max_waypoints
    parse_mission({"waypoints": [[float(i % 2), float(i // 2), 1.0] for i in range(n)]})
    with pytest.raises(ParameterError, match="mission.waypoints"):
        parse_mission({"waypoints": [[float(i % 2), float(i // 2), 1.0] for i in range(n + 1)]})
    # lanes: a 10 m square at 2 R = 10 m / max_lanes needs exactly max_lanes lanes (a path of 50 km)
    area = {"corner1": [0, 0], "corner2": [10, 0], "width": 10}
    parse_mission({"coverage": {**area, "radius": 0.5 * 10 / lim.max_lanes}})
    with pytest.raises(ParameterError, match="max_lanes"):
        parse_mission({"coverage": {**area, "radius": 0.49 * 10 / lim.max_lanes}})
