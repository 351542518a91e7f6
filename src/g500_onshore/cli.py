"""The ``g500`` command (SPEC section 7).

Each sub-command is a thin layer: it parses arguments here and calls one function of the
core, named in :data:`COMMANDS` as ``module:function``; that function takes the parsed
``argparse.Namespace`` and returns the exit status. Conventions for every sub-command:

* ``--json`` prints exactly one JSON object on stdout and nothing else there; progress and
  messages go to stderr;
* bad input (a :class:`~g500_onshore.params.ParameterError`, an unreadable or malformed
  file, a bag the command cannot use) prints ``g500 <cmd>: error: <what is wrong>`` on stderr
  and exits with status 2, never a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import json
import math
import sys
from typing import Any, Callable, Sequence

from .jsonsafe import json_safe
from .params import ParameterError

__all__ = ["main", "build_parser", "CommandError", "emit_json", "parse_pair"]


class CommandError(Exception):
    """A user-facing error of a sub-command (printed without a traceback, exit status 2)."""


def emit_json(obj: Any) -> None:
    """Print one JSON object on stdout (non-finite floats become null)."""

    sys.stdout.write(json.dumps(json_safe(obj), allow_nan=False) + "\n")
    sys.stdout.flush()


def parse_pair(text: str) -> tuple[float, float]:
    """``"N,E"`` -> (N, E); used as an argparse ``type`` (accepts ``-12.5,30``)."""
    parts = text.split(",")
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(f"expected N,E (two numbers separated by a comma), got {text!r}")
    try:
        vals = tuple(float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two numbers N,E, got {text!r}") from None
    if not all(math.isfinite(v) for v in vals):
        raise argparse.ArgumentTypeError(f"coordinates must be finite, got {text!r}")
    return vals  # type: ignore[return-value]


def finite_float(text: str) -> float:
    """A finite float, for argparse ``type``."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


#: sub-command -> "module:function" implementing it.
COMMANDS: dict[str, str] = {
    "coverage": "g500_onshore.gnc.coverage:cli_coverage",
    "simulate": "g500_onshore.trials.simulate:cli_simulate",
    "analyse": "g500_onshore.trials.analysis:cli_analyse",
    "ident-data": "g500_onshore.trials.estimation:cli_ident_data",
    "identify": "g500_onshore.trials.estimation:cli_identify",
    "demo": "g500_onshore.ros.demo:cli_demo",
    "monitor": "g500_onshore.cli:cli_monitor",
}


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="g500",
        description="Onshore GNC tools for the Girona500 AUV (Villa et al. 2021).",
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND", required=True)

    c = sub.add_parser("coverage", help="lay the coverage path of a rectangle (Section 3.3)",
                       description="Waypoints of the back-and-forth coverage path of a rectangle.")
    c.add_argument("--corner1", type=parse_pair, required=True, metavar="N,E", help="corner 1 (N1,E1) [m]")
    c.add_argument("--corner2", type=parse_pair, required=True, metavar="N,E", help="corner 2 (N2,E2) [m]")
    c.add_argument("--width", type=finite_float, required=True, metavar="W",
                   help="signed width [m]; negative: area on the left of corner1->corner2")
    c.add_argument("--radius", type=finite_float, required=True, metavar="R", help="coverage radius R_AUV [m]")
    c.add_argument("--depth", type=finite_float, default=0.0, metavar="D", help="waypoint depth [m] (default 0)")
    c.add_argument("--json", action="store_true", help="print one JSON object")

    s = sub.add_parser("simulate", help="headless closed-loop mission",
                       description="Fly a mission with the simulated Girona500, no ROS needed.")
    s.add_argument("--mission", metavar="FILE", help="mission YAML (default config/mission_harbour.yaml)")
    s.add_argument("--scenario", default="paper", metavar="NAME|FILE",
                   help="built-in scenario (paper, harsh) or a scenario YAML (default paper)")
    s.add_argument("--mode", choices=("paper", "pathframe"), help="control mode (default: the scenario's)")
    s.add_argument("--coefficients", metavar="FILE", help="hydrodynamic coefficients YAML of the plant")
    s.add_argument("--seed", type=int, help="override the scenario's random seed")
    s.add_argument("--bag", metavar="OUT.bag", help="write a ROS 1 bag with the COLA2 topics")
    s.add_argument("--json", action="store_true", help="print one JSON summary")

    a = sub.add_parser("analyse", help="Table 4 indicators and report from a trial bag",
                       description="Analyse a trial bag (bridge, rosbag record on a vehicle, or simulator).")
    a.add_argument("bag", metavar="BAG")
    a.add_argument("--mission", metavar="FILE", help="mission YAML, used when the bag has no mission progress")
    a.add_argument("--out", metavar="DIR", help="write report.html, figures and metrics.json here")
    a.add_argument("--navigation-topic", default=None, help="NavSts topic (default from config/topics.yaml)")
    a.add_argument("--recover", action="store_true",
                   help="analyse what can be recovered from a truncated bag (the report says so)")
    a.add_argument("--json", action="store_true", help="print the indicators as one JSON object")

    d = sub.add_parser("ident-data", help="fly the identification runs in simulation, one bag each",
                       description="Surge/sway/heave runs at constant setpoints and a surge+yaw zig-zag.")
    d.add_argument("--out", required=True, metavar="DIR")
    d.add_argument("--coefficients", metavar="FILE", help="true coefficients of the simulated plant")
    d.add_argument("--noise", default="realistic", metavar="none|realistic|FILE",
                   help="sensor noise: none, realistic (default) or a YAML of sigmas")
    d.add_argument("--seed", type=int, default=1)
    d.add_argument("--json", action="store_true")

    i = sub.add_parser("identify", help="estimate the 12 hydrodynamic coefficients (Eq. 12)",
                       description="Nonlinear least squares with bounds on identification bags.")
    i.add_argument("bags", nargs="+", metavar="BAG")
    i.add_argument("--out", metavar="DIR", help="write coefficients.yaml, the table and figures here")
    i.add_argument("--json", action="store_true")

    mo = sub.add_parser("monitor", help="live one-screen summary of a running bridge (from the ROS graph)",
                        description="Follow a running bridge at $ROS_MASTER_URI: who drives, waypoint k/n, errors, "
                                    "ETA, navigation age and rate, setpoint rate, link loss, saturation, safety.")
    mo.add_argument("--json", action="store_true", help="one JSON object per line instead of the screen")
    mo.add_argument("--period", type=finite_float, default=1.0, help="seconds between refreshes (default 1)")
    mo.add_argument("--count", type=int, default=None, help="stop after this many refreshes (default: Ctrl-C)")
    mo.add_argument("--navigation-topic", default=None, help="the navigation the bridge receives "
                    "(default from config/topics.yaml)")
    mo.add_argument("--setpoints-topic", default=None, help="the setpoints the bridge sends (default from config/topics.yaml)")

    m = sub.add_parser("demo", help="the harbour mission through ROS, analysed (what `make demo` runs)")
    m.add_argument("--scenario", default="harsh", metavar="NAME|FILE",
                   help="built-in scenario (paper, harsh) or a scenario YAML (default harsh)")
    m.add_argument("--out", metavar="DIR", help="run folder (default runs/<timestamp>)")
    m.add_argument("--time-factor", type=float, default=10.0, help="simulated seconds per wall second")
    return p


def cli_monitor(args: argparse.Namespace) -> int:
    """``g500 monitor``: see :mod:`g500_onshore.ros.monitor`."""
    from .ros.monitor import MasterUnreachable, run_monitor

    if not args.period > 0:
        raise CommandError(f"--period must be > 0, got {args.period!r}")
    if args.count is not None and args.count < 1:
        raise CommandError(f"--count must be >= 1, got {args.count!r}")
    try:
        run_monitor(json_lines=args.json, period=args.period, count=args.count,
                    navigation_topic=args.navigation_topic, setpoints_topic=args.setpoints_topic)
    except MasterUnreachable as exc:
        raise CommandError(str(exc)) from None
    return 0


def _resolve(spec: str) -> Callable[[argparse.Namespace], int]:
    mod, _, fn = spec.partition(":")
    return getattr(importlib.import_module(mod), fn)


#: Options whose value is an "N,E" pair that may start with "-" (``--corner1 -12.5,30``).
PAIR_OPTIONS = ("--corner1", "--corner2")


def join_pair_values(argv: Sequence[str]) -> list[str]:
    """Rewrite ``--corner1 -12.5,30`` into ``--corner1=-12.5,30`` (argparse would take the
    value for an option because it starts with "-" and is not a plain negative number)."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        tok = argv[i]
        if tok == "--":
            out.extend(argv[i:])
            break
        nxt = argv[i + 1] if i + 1 < len(argv) else None
        if tok in PAIR_OPTIONS and nxt is not None and nxt.startswith("-") and "," in nxt:
            out.append(f"{tok}={nxt}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(join_pair_values(sys.argv[1:] if argv is None else list(argv)))
    try:
        return int(_resolve(COMMANDS[args.command])(args) or 0)
    except (ParameterError, CommandError, FileNotFoundError) as exc:
        print(f"g500 {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"g500 {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
