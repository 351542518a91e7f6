"""`g500 identify` and `g500 ident-data` (transitional home: these move to cli/identify.py and
cli/ident_data.py with the cli/ package; the domain functions they call return data)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ...params import config_path, load_coefficients, load_vehicle
from .fit import identify_bags
from .model import DOFS, IdentificationError
from .report import _truth_from_manifest, format_table, summary, write_outputs
from .runs import write_ident_data

def cli_identify(args: argparse.Namespace) -> int:
    """``g500 identify BAG... [--out DIR] [--json]``."""
    from ...cli import CommandError, emit_json
    from ..bags import BagError

    paths = [Path(p) for p in args.bags]
    for p in paths:
        if not p.is_file():
            raise CommandError(f"{p}: no such bag")
    vehicle = load_vehicle()
    try:
        result = identify_bags(paths, vehicle)
    except (IdentificationError, BagError) as exc:
        raise CommandError(str(exc)) from None
    truth = _truth_from_manifest(paths)
    files: list[str] = []
    if getattr(args, "out", None):
        files = write_outputs(result, args.out, vehicle, truth)
    missing = result.missing_coefficients()
    if missing:
        for d, why in result.missing.items():
            print(f"g500 identify: {why}: {DOFS[d].linear}, {DOFS[d].added}, {DOFS[d].quadratic} "
                  f"not identified", file=sys.stderr)
    for note in result.notes:
        print(f"g500 identify: {note}", file=sys.stderr)
    if getattr(args, "json", False):
        summ = summary(result, truth)
        summ["files"] = files
        emit_json(summ)
    else:
        print(format_table(result, truth))
        for f in files:
            print(f"wrote {f}")
    return 0


def cli_ident_data(args: argparse.Namespace) -> int:
    """``g500 ident-data --out DIR [--coefficients FILE] [--noise none|realistic|FILE] [--seed N] [--json]``."""
    coeffs = getattr(args, "coefficients", None)
    if coeffs is not None:
        coeffs = config_path(coeffs)
        load_coefficients(coeffs)   # clear ParameterError before any flying
    man = write_ident_data(args.out, coeffs, getattr(args, "noise", "realistic"), int(getattr(args, "seed", 1)))
    if getattr(args, "json", False):
        from ...cli import emit_json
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
