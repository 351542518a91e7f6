"""``g500 simulate``: the headless closed-loop mission, summarised (or one JSON object)."""
from __future__ import annotations

import argparse
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from .common import emit_json


def register(subparsers: Any) -> argparse.ArgumentParser:
    s = subparsers.add_parser("simulate", help="headless closed-loop mission",
                              description="Fly a mission with the simulated Girona500, no ROS needed.")
    s.add_argument("--mission", metavar="FILE", help="mission YAML (default config/mission_harbour.yaml)")
    s.add_argument("--scenario", default="paper", metavar="NAME|FILE",
                   help="built-in scenario (paper, harsh) or a scenario YAML (default paper)")
    s.add_argument("--mode", choices=("paper", "pathframe"), help="control mode (default: the scenario's)")
    s.add_argument("--coefficients", metavar="FILE", help="hydrodynamic coefficients YAML of the plant")
    s.add_argument("--accept-flagged", action="store_true",
                   help="fly a coefficients file that g500 identify flagged (unfit data)")
    s.add_argument("--seed", type=int, help="override the scenario's random seed")
    s.add_argument("--bag", metavar="OUT.bag", help="write a ROS 1 bag with the COLA2 topics")
    s.add_argument("--json", action="store_true", help="print one JSON summary")
    s.set_defaults(run=run)
    return s


def print_summary(s: dict[str, Any], bag: str | None = None) -> None:
    """The human-readable summary of :func:`~g500_onshore.sim.loop.simulate_mission`."""
    print(f"scenario {s['scenario']} (mode {s['mode']}): "
          f"{'completed' if s['completed'] else 'NOT completed'} in {s['mission_time']:.1f} s, "
          f"waypoint {s['final_waypoint'] + 1}/{s['waypoints']}")
    print(f"  cross-track (true position): RMSE {s['rmse']:.4f} m  MAE {s['mae']:.4f} m  "
          f"SD {s['sd']:.4f} m  max {s['max_abs']:.4f} m  ({s['samples']} samples)")
    print(f"  cross-track (navigation):    RMSE {s['nav_rmse']:.4f} m  MAE {s['nav_mae']:.4f} m  "
          f"SD {s['nav_sd']:.4f} m")
    dr = s.get("depth_rmse")
    print(f"  depth RMS error after reaching depth: {dr:.3f} m" if dr is not None and math.isfinite(dr)
          else "  depth: mission depth never reached")
    print(f"  {s['real_time_factor']:.0f}x real time ({s['wall_time']:.2f} s wall)")
    if bag:
        print(f"  bag: {bag}")


def run(args: argparse.Namespace) -> int:
    """Fly the mission; exit status 0 when it completed, 1 when not."""
    from ..params import ParameterError, load_mission, load_scenario, load_vehicle
    from ..sim.loop import simulate_mission

    mission = load_mission(args.mission)
    scenario = load_scenario(args.scenario)
    if args.mode:
        scenario = replace(scenario, mode=args.mode)
    if args.seed is not None:
        scenario = replace(scenario, seed=int(args.seed))
    if getattr(args, "accept_flagged", False):
        scenario = replace(scenario, plant=replace(scenario.plant, accept_flagged=True))
    vehicle = load_vehicle()
    # --coefficients FILE overrides the scenario's plant.coefficients (the plant, never the model)
    coefficients = str(args.coefficients) if args.coefficients else None
    if coefficients is not None and not Path(coefficients).is_file():
        raise ParameterError("--coefficients", f"cannot read {coefficients}")
    if args.bag:
        from ..trials.bagio import BagWriter

        with BagWriter(args.bag, overwrite=True) as rec:
            res = simulate_mission(mission, scenario, vehicle=vehicle, coefficients=coefficients, recorder=rec)
    else:
        res = simulate_mission(mission, scenario, vehicle=vehicle, coefficients=coefficients)
    s = res.summary
    if args.bag:
        s["bag"] = str(Path(args.bag))
    if args.json:
        emit_json(s)
    else:
        print_summary(s, args.bag)
    return 0 if s["completed"] else 1
