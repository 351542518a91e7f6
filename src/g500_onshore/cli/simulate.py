"""``g500 simulate``: the headless closed-loop mission, summarised (or one JSON object).

``--set dotted.key=value`` (repeatable) changes the scenario as a campaign's grid does (the
same :func:`~g500_onshore.sim.campaign.grid.apply_dotted` and scenario parser; the value is
read as YAML: ``0.3``, ``previous``, ``[1, 2]``); ``--mode``, ``--seed`` and ``--max-time``
are applied after it. ``--max-time`` [s] bounds the mission time (default: the scenario's
``max_time``); when it is reached first, the summary says so (``stop_reason: time_limit``).
"""
from __future__ import annotations

import argparse
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from .common import CommandError, emit_json, given_origin, parse_pair
from .ident_data import SEED


def setting(text: str) -> tuple[str, Any]:
    """``dotted.key=value`` for argparse: the key and the value read as YAML."""
    import yaml

    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise argparse.ArgumentTypeError(f"expected dotted.key=value (e.g. link.delay=0.3), got {text!r}")
    try:
        return key, yaml.safe_load(value)
    except yaml.YAMLError as exc:
        raise argparse.ArgumentTypeError(f"{key}: the value {value!r} is not valid YAML: "
                                         f"{' '.join(str(getattr(exc, 'problem', exc)).split())}") from None


def seconds_limit(text: str) -> float:
    """``--max-time S`` for argparse: > 0 and within ``config/limits.yaml``."""
    from ..params import ParameterError
    from ..params.scenario import max_time

    try:
        return max_time("--max-time", text)
    except ParameterError as exc:
        raise argparse.ArgumentTypeError(exc.detail) from None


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
    s.add_argument("--seed", type=SEED, help="override the scenario's random seed")
    s.add_argument("--max-time", type=seconds_limit, metavar="SECONDS",
                   help="mission time limit [s] (default: the scenario's max_time)")
    s.add_argument("--set", type=setting, action="append", default=[], metavar="KEY=VALUE", dest="settings",
                   help="set a dotted scenario key, as a campaign grid does (repeatable), e.g. link.delay=0.3")
    s.add_argument("--origin", type=parse_pair, metavar="LAT,LON",
                   help="the simulated navigator's NED origin [deg] (NavSts.origin: the bag's lat/lon, a COLA2 "
                        ".xml mission converted about it; default the mission's <ned_origin>, else the simulator's)")
    s.add_argument("--bag", metavar="OUT.bag", help="write a ROS 1 bag with the COLA2 topics")
    s.add_argument("--json", action="store_true", help="print one JSON summary")
    s.set_defaults(run=run)
    return s


def print_summary(s: dict[str, Any], bag: str | None = None) -> None:
    """The human-readable summary of :func:`~g500_onshore.sim.loop.simulate_mission`."""
    if s["completed"]:
        how = f"completed in {s['mission_time']:.1f} s"
    else:
        how = f"NOT completed: {s.get('stop', 'time limit reached')}"
    print(f"scenario {s['scenario']} (mode {s['mode']}): {how}, waypoint {s['final_waypoint']}/{s['waypoints']}")
    print(f"  cross-track (true position): RMSE {s['rmse']:.4f} m  MAE {s['mae']:.4f} m  "
          f"SD {s['sd']:.4f} m  max {s['max_abs']:.4f} m  ({s['samples']} samples)")
    print(f"  cross-track (navigation):    RMSE {s['nav_rmse']:.4f} m  MAE {s['nav_mae']:.4f} m  "
          f"SD {s['nav_sd']:.4f} m")
    fp = s.get("final_position")
    if fp:
        print(f"  ended at N {fp['north']:.2f} m  E {fp['east']:.2f} m  D {fp['depth']:.2f} m  "
              f"({fp['latitude']:.7f}, {fp['longitude']:.7f}; origin {s['origin'][0]:.7f}, {s['origin'][1]:.7f})")
    dr = s.get("depth_rmse")
    print(f"  depth RMS error after reaching depth: {dr:.3f} m" if dr is not None and math.isfinite(dr)
          else "  depth: mission depth never reached")
    print(f"  {s['real_time_factor']:.0f}x real time ({s['wall_time']:.2f} s wall)")
    if bag:
        print(f"  bag: {bag}")


def run(args: argparse.Namespace) -> int:
    """Fly the mission; exit status 0 when it completed, 1 when not."""
    from ..params import ParameterError, load_mission, load_scenario, load_vehicle, scenario_from_mapping
    from ..sim.loop import simulate_mission

    origin = given_origin(args)
    mission = load_mission(args.mission, origin)
    origin = origin or mission.latlon_origin      # a COLA2 mission's own origin is the navigator's
    settings = list(getattr(args, "settings", None) or [])
    if settings:
        from ..params import load_yaml, scenario_path
        from ..sim.campaign.grid import apply_dotted, check_setting

        sp = scenario_path(args.scenario)
        data = load_yaml(sp, "scenario")
        data.setdefault("name", sp.stem)
        for key, value in settings:
            check_setting(key, f"--set {key}")
            data = apply_dotted(data, key, value, where="--set ")
        scenario = scenario_from_mapping(data, default_name=sp.stem)
    else:
        scenario = load_scenario(args.scenario)
    if args.mode:
        scenario = replace(scenario, mode=args.mode)
    if args.seed is not None:
        scenario = replace(scenario, seed=int(args.seed))
    limit_from = "the scenario's max_time"
    if getattr(args, "max_time", None) is not None:
        scenario = replace(scenario, max_time=float(args.max_time))
        limit_from = "--max-time"
    elif any(k == "max_time" for k, _ in settings):
        limit_from = "--set max_time"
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
            res = simulate_mission(mission, scenario, vehicle=vehicle, coefficients=coefficients, recorder=rec,
                                   origin=origin)
    else:
        res = simulate_mission(mission, scenario, vehicle=vehicle, coefficients=coefficients, origin=origin)
    s = res.summary
    if s["stop_reason"] == "time_limit":
        s["stop"] = f"time limit {scenario.max_time:g} s reached ({limit_from})"
    if args.bag:
        s["bag"] = str(Path(args.bag))
    if args.json:
        emit_json(s)
    else:
        print_summary(s, args.bag)
    return 0 if s["completed"] else 1
