"""bench/: the areas moved out of the domain modules build their Figures themselves."""
from __future__ import annotations

import ast
import math
from pathlib import Path

import pytest

import g500_onshore.bench as bench
from g500_onshore.bench import guidance, latency
from g500_onshore.bench import simulate as bsim
from g500_onshore.bench.figure import Figure

from g500_onshore.bench.run import AREAS


@pytest.mark.parametrize("area", AREAS)
def test_every_area_builds_its_own_figures(area: str) -> None:
    path = Path(bench.__file__).parent / f"{area}.py"
    tree = ast.parse(path.read_text())
    assert any(isinstance(n, ast.FunctionDef) and n.name == "figures" for n in tree.body)
    # nothing of the domain's old benchmarks() -> list[dict] convention is left to adapt
    mods = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert "_legacy" not in mods and not (path.parent / "_legacy.py").exists()


@pytest.mark.parametrize("module", ["g500_onshore.vehicle", "g500_onshore.vehicle.model",
                                    "g500_onshore.vehicle.thrusters", "g500_onshore.vehicle.sensors",
                                    "g500_onshore.gnc.guidance", "g500_onshore.sim.loop",
                                    "g500_onshore.trials.analysis", "g500_onshore.ros.latency_bench",
                                    "g500_onshore.trials.bagio"])
def test_domain_modules_keep_no_benchmark_code(module: str) -> None:
    import importlib

    m = importlib.import_module(module)
    assert not hasattr(m, "benchmarks")
    assert not hasattr(m, "cycle_times")


def test_guidance_figure_is_a_p99_with_its_bar() -> None:
    (fig,) = guidance.figures(n=200)
    assert isinstance(fig, Figure) and fig.name == "guidance.update_p99" and fig.unit == "us"
    assert fig.bar is not None and fig.bar.op == "<=" and fig.bar.limit == 100.0
    assert fig.value > 0.0 and math.isfinite(fig.value)


def test_latency_figures_from_the_measured_statistics(monkeypatch: pytest.MonkeyPatch) -> None:
    def stats(median: float, p99: float, n: int = 10) -> dict:
        return {"median": median, "p99": p99, "max": p99, "n": n}

    raw = {"e2e": stats(55.0, 120.0), "wait": stats(50.0, 99.0), "processing": stats(2.0, 4.0),
           "lateness": stats(1.0, 3.0), "transport": stats(0.5, 1.0), "wall_time": 30.0,
           "node_cycle_ms_p99": None}
    monkeypatch.setattr(latency, "measure", lambda duration: raw)
    figs = {f.name: f for f in latency.figures(1.0)}
    assert len(figs) == 6
    median = figs["ros e2e NavSts publish -> Setpoints it causes, received, median"]
    assert median.value == 55.0 and median.holds is True
    assert figs["ros e2e NavSts publish -> Setpoints it causes, received, p99"].holds is False  # 120 > 110
    # no cycle time on /diagnostics: the bar is not met, not a crash
    assert figs["ros bridge node's own control cycle time p99 (/diagnostics)"].holds is False


def test_peer_path_is_beside_the_repository(tmp_path: Path) -> None:
    repo = tmp_path / "wt" / "me"
    repo.mkdir(parents=True)
    assert bsim.peer_path(repo) is None
    peer = tmp_path / "shared" / "peers" / "PythonVehicleSimulator" / "src" / "python_vehicle_simulator"
    peer.mkdir(parents=True)
    assert bsim.peer_path(repo) == peer.parent
    assert bsim.peer_path(tmp_path / "main") == peer.parent


def test_peer_figures_without_the_peer_report_ours_alone(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(bsim, "peer_path", lambda: None)
    monkeypatch.setattr(bsim, "process_real_time_factor", lambda: (200.0, 4.0, 50.0, 900.0))
    (fig,) = bsim.peer_figures(repeats=1)
    assert fig.value == 50.0 and fig.bar is None and "peer not found" in fig.note


def test_peer_ratio_against_the_spec_bar(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setattr(bsim, "peer_path", lambda: tmp_path)
    runs = iter([(200.0, 5.0, 40.0, 800.0), (200.0, 4.0, 50.0, 900.0)])
    monkeypatch.setattr(bsim, "process_real_time_factor", lambda: next(runs))
    monkeypatch.setattr(bsim, "peer_real_time_factor", lambda path: 10.0)
    ours, peer, ratio, loop = bsim.peer_figures(repeats=2)
    assert ours.value == 50.0 and "4.00 s wall" in ours.note and peer.value == 10.0 and peer.holds is None
    assert ratio.value == pytest.approx(5.0) and ratio.bar.limit == 10.0 and ratio.holds is False
    assert loop.value == pytest.approx(90.0) and loop.holds is None
