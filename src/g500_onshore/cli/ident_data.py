"""``g500 ident-data``: fly the identification runs in simulation, one bag each."""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .common import emit_json


def register(subparsers: Any) -> argparse.ArgumentParser:
    d = subparsers.add_parser("ident-data", help="fly the identification runs in simulation, one bag each",
                              description="Surge/sway/heave runs at constant setpoints and a surge+yaw zig-zag.")
    d.add_argument("--out", required=True, metavar="DIR")
    d.add_argument("--coefficients", metavar="FILE", help="true coefficients of the simulated plant")
    d.add_argument("--noise", default="realistic", metavar="none|realistic|FILE",
                   help="sensor noise: none, realistic (default) or a YAML of sigmas")
    d.add_argument("--seed", type=int, default=1)
    d.add_argument("--json", action="store_true")
    d.set_defaults(run=run)
    return d


def run(args: argparse.Namespace) -> int:
    """``g500 ident-data --out DIR [--coefficients FILE] [--noise none|realistic|FILE] [--seed N] [--json]``."""
    from ..params import config_path, load_coefficients
    from ..trials.identruns import write_ident_data

    coeffs = getattr(args, "coefficients", None)
    if coeffs is not None:
        coeffs = config_path(coeffs)
        load_coefficients(coeffs)   # clear ParameterError before any flying
    man = write_ident_data(args.out, coeffs, getattr(args, "noise", "realistic"), int(getattr(args, "seed", 1)))
    if getattr(args, "json", False):
        emit_json({"out": str(Path(args.out)), "bags": [r["bag"] for r in man["runs"]],
                   "manifest": str(Path(args.out) / "manifest.json"), "coefficients": man["coefficients"],
                   "noise": man["noise"], "seed": man["seed"],
                   "duration": sum(r["duration"] for r in man["runs"])})
    else:
        for r in man["runs"]:
            print(f"{Path(args.out) / r['bag']}: {', '.join(r['dofs'])}, {r['duration']:.0f} s, "
                  f"{r['navigation_messages']} navigation / {r['setpoint_messages']} setpoint messages")
        print(f"{Path(args.out) / 'manifest.json'}: truth coefficients and noise")
    return 0
