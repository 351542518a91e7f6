"""``g500 identify BAG...``: the 12 hydrodynamic coefficients (Eq. 12) from identification bags,
with a current per run and the thrusters' time constant; held-out validation runs.

Exit status: 0 fit; 2 bad input; 3 (:data:`UNFIT`) the data are unfit for identification:
a DOF the bags excite is not excited as an identification run is (trials/ident/excitation.py)
or a coefficient is flagged (config/identification.yaml's bounds). One line on stderr names
the DOFs and coefficients; the outputs are still written, coefficients.yaml with ``flagged:``
(it then loads as a plant only with ``--accept-flagged``)."""
from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

from .common import CommandError, emit_json
from .ident_data import time_constant

#: exit status of an identification from unfit data (README "Parameter estimation")
UNFIT = 3


def register(subparsers: Any) -> argparse.ArgumentParser:
    i = subparsers.add_parser("identify", help="estimate the 12 hydrodynamic coefficients (Eq. 12)",
                              description="Nonlinear least squares with bounds on identification bags; a "
                                          "constant current per run and the thrusters' time constant are "
                                          "estimated with the coefficients.")
    i.add_argument("bags", nargs="+", metavar="BAG")
    i.add_argument("--validate", nargs="+", default=[], metavar="BAG",
                   help="held-out runs: simulated with the fitted model, their NRMSE reported beside the fit")
    i.add_argument("--thruster-time-constant", type=time_constant, metavar="TAU",
                   help="the thrusters' time constant [s] if known (default: config/identification.yaml; "
                        "null there: estimated)")
    i.add_argument("--recover", action="store_true",
                   help="use what a truncated bag holds before the damage (a note says so)")
    i.add_argument("--out", metavar="DIR", help="write coefficients.yaml, the table and figures here")
    i.add_argument("--json", action="store_true")
    i.set_defaults(run=run)
    return i


def run(args: argparse.Namespace) -> int:
    """``g500 identify BAG... [--validate BAG...] [--thruster-time-constant TAU] [--out DIR] [--json]``."""
    from ..params import load_vehicle
    from ..trials.bagio import BagError
    from ..trials.ident import DOFS, IdentificationError, format_table, identify_bags, load_settings, summary, \
        write_outputs
    from ..trials.ident.report import _truth_from_manifest, manifest_truth

    paths = [Path(p) for p in args.bags]
    held = [Path(p) for p in (getattr(args, "validate", None) or [])]
    for p in paths + held:
        if not p.is_file():
            raise CommandError(f"{p}: no such bag")
    vehicle = load_vehicle()
    settings = load_settings()
    tc = getattr(args, "thruster_time_constant", None)
    if tc is not None:
        settings = replace(settings, thruster_time_constant=float(tc))
    try:
        result = identify_bags(paths, vehicle, settings, held, recover=bool(getattr(args, "recover", False)))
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
    flagged = result.flagged()
    if result.unfit or flagged:
        by_reason: dict[str, list[str]] = {}
        for d, why in result.unfit.items():
            by_reason.setdefault(why, []).append(f"{DOFS[d].label} ({d})")
        unfit_names = {n for d in result.unfit for n in (DOFS[d].linear, DOFS[d].added, DOFS[d].quadratic)}
        rest = [k for k in flagged if k not in unfit_names]
        parts = [f"{', '.join(ds)} not identifiable: {why}" for why, ds in by_reason.items()] + \
                ([f"flagged {', '.join(rest)} (see the table)"] if rest else [])
        print(f"g500 identify: unfit: {'; '.join(parts)}", file=sys.stderr)
        return UNFIT
    return 0
