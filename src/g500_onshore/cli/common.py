"""What every ``g500`` sub-command shares: the user-facing error, the JSON output and the
argparse value types.

Conventions for every sub-command:

* ``--json`` prints exactly one JSON object on stdout and nothing else there; progress and
  messages go to stderr;
* bad input (a :class:`~g500_onshore.params.ParameterError`, an unreadable or malformed
  file, a bag the command cannot use, an option argparse refuses: :class:`Parser`) prints
  ``g500 <cmd>: error: <what is wrong>`` on stderr, one line, and exits with status 2, never
  a traceback or a usage block (``--help`` has the usage).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any, Sequence

from ..records import json_safe

__all__ = ["CommandError", "Parser", "emit_json", "parse_pair", "finite_float", "join_pair_values", "PAIR_OPTIONS",
           "workers_option", "clamp_workers"]


class CommandError(Exception):
    """A user-facing error of a sub-command (printed without a traceback, exit status 2)."""


class Parser(argparse.ArgumentParser):
    """The ``g500`` argument parser: an argparse error is the one line ``g500 <cmd>: error:
    <message>`` on stderr, exit status 2, without the usage lines (sub-parsers are made of the
    same class by argparse)."""

    def error(self, message: str) -> Any:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())}\n")


def workers_option(text: str) -> int:
    """``--workers N`` for argparse: a whole number from 1 to ``config/limits.yaml``'s
    ``campaign.max_workers``."""
    from ..params import load_limits

    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of workers, got {text!r}") from None
    lim = load_limits()
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1 worker, got {n}")
    if n > lim.max_workers:
        raise argparse.ArgumentTypeError(f"{n} workers are beyond the limit {lim.max_workers} "
                                         f"({lim.where('max_workers')})")
    return n


def clamp_workers(requested: int | None, cpus: int, command: str) -> int:
    """The worker processes to start: ``requested`` (default ``cpus``), at most ``cpus``; a
    clamped request says so in one line on stderr ("--workers 64: this machine has 2 CPUs,
    using 2")."""
    if requested is None:
        return cpus
    if requested > cpus:
        print(f"g500 {command}: --workers {requested}: this machine has {cpus} CPU{'s' if cpus != 1 else ''}, "
              f"using {cpus}", file=sys.stderr)
        return cpus
    return requested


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


#: Options whose value is an "N,E" (or "LAT,LON") pair that may start with "-" (``--corner1 -12.5,30``).
PAIR_OPTIONS = ("--corner1", "--corner2", "--current", "--origin", "--corner1-latlon", "--corner2-latlon")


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
