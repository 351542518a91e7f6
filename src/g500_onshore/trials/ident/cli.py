"""`g500 identify` and `g500 ident-data` (transitional home: these move to cli/identify.py and
cli/ident_data.py with the cli/ package; the domain functions they call return data)."""
from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from ...params import ParameterError, config_path, load_coefficients, load_vehicle
from .fit import load_settings
from .identify import identify_bags
from .model import DOFS, IdentificationError
from .report import _truth_from_manifest, format_table, manifest_truth, summary, write_outputs
from .runs import write_ident_data


def cli_identify(args: argparse.Namespace) -> int:
    """``g500 identify BAG... [--validate BAG...] [--thruster-time-constant TAU] [--out DIR] [--json]``."""
    from ...cli import CommandError, emit_json
    from ..bags import BagError

    paths = [Path(p) for p in args.bags]
    held = [Path(p) for p in (getattr(args, "validate", None) or [])]
    for p in paths + held:
        if not p.is_file():
            raise CommandError(f"{p}: no such bag")
    vehicle = load_vehicle()
    settings = load_settings()
    tc = getattr(args, "thruster_time_constant", None)
    if tc is not None:
        if tc < 0:
            raise ParameterError("thruster_time_constant", f"must be >= 0 [s], got {tc!r}")
        settings = replace(settings, thruster_time_constant=float(tc))
    try:
        result = identify_bags(paths, vehicle, settings, held)
    except (IdentificationError, BagError) as exc:
        raise CommandError(str(exc)) from None
    truth = _truth_from_manifest(paths)
    flown = manifest_truth(paths)
    files: list[str] = []
    if getattr(args, "out", None):
        files = write_outputs(result, args.out, vehicle, truth, flown=flown)
    missing = result.missing_coefficients()
    if missing:
        for d, why in result.missing.items():
            print(f"g500 identify: {why}: {DOFS[d].linear}, {DOFS[d].added}, {DOFS[d].quadratic} "
                  f"not identified", file=sys.stderr)
    for note in result.notes:
        print(f"g500 identify: {note}", file=sys.stderr)
    if getattr(args, "json", False):
        summ = summary(result, truth, flown)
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
    cur = getattr(args, "current", None)
    man = write_ident_data(args.out, coeffs, getattr(args, "noise", "realistic"), int(getattr(args, "seed", 1)),
                           current=cur, thruster_time_constant=float(getattr(args, "thruster_time_constant", 0.0)),
                           validation=not getattr(args, "no_validation", False))
    if getattr(args, "json", False):
        from ...cli import emit_json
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
        print(f"{Path(args.out) / 'manifest.json'}: truth coefficients and noise")
    return 0
