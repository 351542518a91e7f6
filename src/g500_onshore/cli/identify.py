"""``g500 identify BAG...``: the 12 hydrodynamic coefficients (Eq. 12) from identification bags."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from .common import CommandError, emit_json


def register(subparsers: Any) -> argparse.ArgumentParser:
    i = subparsers.add_parser("identify", help="estimate the 12 hydrodynamic coefficients (Eq. 12)",
                              description="Nonlinear least squares with bounds on identification bags.")
    i.add_argument("bags", nargs="+", metavar="BAG")
    i.add_argument("--out", metavar="DIR", help="write coefficients.yaml, the table and figures here")
    i.add_argument("--json", action="store_true")
    i.set_defaults(run=run)
    return i


def run(args: argparse.Namespace) -> int:
    """``g500 identify BAG... [--out DIR] [--json]``."""
    from ..params import load_vehicle
    from ..trials.bagio import BagError
    from ..trials.estimation import (DOFS, IdentificationError, _truth_from_manifest, format_table,
                                     identify_bags, summary, write_outputs)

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
