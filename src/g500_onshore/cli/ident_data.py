"""``g500 ident-data``: fly the identification runs in simulation, one bag each (in a current
and with thruster lag when asked), and the held-out validation runs."""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .common import emit_json, number_option, parse_pair


def speed_direction(text: str) -> tuple[float, float]:
    """``"SPEED,DIRECTION"`` [m/s, deg] for argparse (the direction may be negative)."""
    try:
        speed, direction = parse_pair(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"expected SPEED,DIRECTION (m/s and deg, e.g. 0.08,30), got {text!r}") \
            from None
    bounded(abs(speed), "max_current_speed", "m/s")
    return speed, direction


def bounded(value: float, limit: str, unit: str) -> float:
    """``value`` at most ``config/limits.yaml``'s ``limit``, else an argparse error (the sign
    is checked where the value is used)."""
    from ..params import load_limits

    lim = load_limits()
    top = getattr(lim, limit)
    if value > top:
        raise argparse.ArgumentTypeError(f"{value:g} {unit} is beyond the limit {top:g} {unit} ({lim.where(limit)})")
    return value


#: ``--thruster-time-constant TAU`` [s] of ident-data and identify: >= 0, within ``config/limits.yaml``
time_constant = number_option("a time constant", lo=0.0, limit="max_thruster_time_constant", unit="s")
#: ``--seed N`` of ident-data and simulate: a whole number >= 0
SEED = number_option("a seed", lo=0, whole=True)


def register(subparsers: Any) -> argparse.ArgumentParser:
    d = subparsers.add_parser("ident-data", help="fly the identification runs in simulation, one bag each",
                              description="Surge/sway/heave runs at constant setpoints and a surge+yaw zig-zag, "
                                          "and held-out val_* runs at other levels.")
    d.add_argument("--out", required=True, metavar="DIR")
    d.add_argument("--coefficients", metavar="FILE", help="true coefficients of the simulated plant")
    d.add_argument("--accept-flagged", action="store_true",
                   help="use a coefficients file that g500 identify flagged (unfit data)")
    d.add_argument("--noise", default="realistic", metavar="none|realistic|FILE",
                   help="sensor noise: none, realistic (default) or a YAML of sigmas")
    d.add_argument("--seed", type=SEED, default=1, help="random seed (default 1)")
    d.add_argument("--current", type=speed_direction, metavar="SPEED,DIRECTION",
                   help="fly in a constant current [m/s, deg clockwise from north]; each run's direction "
                        "is varied by the seed (+-90 deg)")
    d.add_argument("--thruster-time-constant", type=time_constant, default=0.0, metavar="TAU",
                   help="first-order lag of every thruster's force [s] (default 0: none)")
    d.add_argument("--no-validation", action="store_true",
                   help="only the four estimation runs (default: also the held-out val_* runs)")
    d.add_argument("--json", action="store_true")
    d.set_defaults(run=run)
    return d


def run(args: argparse.Namespace) -> int:
    """``g500 ident-data --out DIR [--coefficients FILE] [--noise none|realistic|FILE] [--seed N]
    [--current SPEED,DIRECTION] [--thruster-time-constant TAU] [--no-validation] [--json]``."""
    from ..params import config_path, load_coefficients
    from ..trials.ident import write_ident_data

    coeffs = getattr(args, "coefficients", None)
    if coeffs is not None:
        coeffs = config_path(coeffs)
        table = load_coefficients(coeffs, accept_flagged=bool(getattr(args, "accept_flagged", False)))
        if getattr(args, "accept_flagged", False):
            coeffs = table          # loaded once here; write_ident_data would refuse the flagged file
    man = write_ident_data(args.out, coeffs, getattr(args, "noise", "realistic"), int(getattr(args, "seed", 1)),
                           current=getattr(args, "current", None),
                           thruster_time_constant=float(getattr(args, "thruster_time_constant", 0.0)),
                           validation=not getattr(args, "no_validation", False))
    if getattr(args, "json", False):
        emit_json({"out": str(Path(args.out)), "bags": [r["bag"] for r in man["runs"]],
                   "manifest": str(Path(args.out) / "manifest.json"), "coefficients": man["coefficients"],
                   "noise": man["noise"], "seed": man["seed"], "current": man["current"],
                   "thruster_time_constant": man["thruster_time_constant"],
                   "validation_bags": [r["bag"] for r in man["runs"] if r["role"] == "validation"],
                   "duration": sum(r["duration"] for r in man["runs"])})
    else:
        for r in man["runs"]:
            print(f"{Path(args.out) / r['bag']}: {r['role']}, {', '.join(r['dofs'])}, {r['duration']:.0f} s, "
                  f"{r['navigation_messages']} navigation / {r['setpoint_messages']} setpoint messages")
        print(f"{Path(args.out) / 'manifest.json'}: truth coefficients, currents, lag and noise")
    return 0
