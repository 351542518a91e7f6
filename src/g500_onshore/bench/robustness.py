"""Robustness bars of issue 11 (SPEC section 10) on the grid's hard corner.

Runs ``config/campaigns/robustness_bench.yaml`` (every plant with thruster lag, thrust loss
and 30 % loss, delays 0.15-0.5 s, currents 0.2 and 0.4 m/s) headless, sequentially, and
reports the worst run of each class of the issue's bars, plus the nominal figures (paper
scenario in paper mode, harsh in the default mode) that must stay within 20 % of
0.027 m / 0.035 m. The whole grid is ``config/campaigns/robustness.yaml``
(``docs/robustness.md``).
"""
from __future__ import annotations

from dataclasses import replace
from typing import Any

from ..params import CONFIG_DIR, load_mission, load_scenario, parse_scenario
from ..sim.campaign.grid import expand, load_campaign
from ..sim.loop import simulate_mission
from .figure import Bar, Figure

CAMPAIGN = CONFIG_DIR / "campaigns" / "robustness_bench.yaml"


def _delay_current(case: dict[str, Any]) -> tuple[float, float]:
    cur = case.get("current", {})
    speed = cur.get("speed", 0.0) if isinstance(cur, dict) else case.get("current.speed", 0.0)
    return float(case.get("link.delay", 0.0)), float(speed)


def figures() -> list[Figure]:
    mission = load_mission()
    out: list[Figure] = []
    paper = simulate_mission(mission, load_scenario("paper")).summary
    harsh = simulate_mission(mission, load_scenario("harsh")).summary
    out.append(Figure("paper scenario, paper mode: RMSE (article's scheme, 0.027 m + 20 %)", paper["rmse"], "m",
                      Bar("<=", 0.027 * 1.2), bool(paper["completed"])))
    out.append(Figure("harsh scenario, default mode: RMSE (0.035 m + 20 %)", harsh["rmse"], "m",
                      Bar("<=", 0.035 * 1.2), bool(harsh["completed"])))
    nominal = float(harsh["mission_time"])
    spec = load_campaign(CAMPAIGN)
    rows = []
    for run in expand(spec):
        case = dict(zip(spec.keys, run.values))
        sc = parse_scenario(run.scenario)
        rows.append((case, simulate_mission(mission, replace(sc, max_time=max(sc.max_time, 2.5 * nominal))).summary))
    classes = (("delay <= 0.15 s, current <= 0.2 m/s", 0.10, lambda d, c: d <= 0.15 and c <= 0.2),
               ("delay <= 0.3 s, current <= 0.3 m/s", 0.15, lambda d, c: d <= 0.3 and c <= 0.3),
               ("delay 0.5 s or current 0.4 m/s", 0.30, lambda d, c: d >= 0.5 or c >= 0.4))
    n = len(rows)
    for label, bar, sel in classes:
        cls = [s for case, s in rows if sel(*_delay_current(case))]
        worst = max((s["rmse"] for s in cls), default=float("nan"))
        out.append(Figure(f"robustness hard corner, {label}: worst RMSE", worst, "m", Bar("<=", bar),
                          all(s["completed"] for s in cls), note=f"{len(cls)} runs"))
    done_late = [s["mission_time"] if s["completed"] else float("inf") for _, s in rows]
    out.append(Figure("robustness hard corner: longest mission / nominal (harsh)", max(done_late) / nominal, "x",
                      Bar("<=", 2.0), note=f"{n} runs, nominal {nominal:.0f} s"))
    out.append(Figure("robustness hard corner: worst depth RMS", max(s["depth_rmse"] for _, s in rows), "m",
                      Bar("<=", 0.2)))
    out.append(Figure("robustness hard corner: highest saturation share", max(s["saturation_share"] for _, s in rows),
                      "", note="share of cycles with the allocation saturated"))
    out.append(Figure("robustness hard corner: real-time factor (median)",
                      sorted(s["real_time_factor"] for _, s in rows)[n // 2], "x"))
    return out
