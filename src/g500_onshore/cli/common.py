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
from typing import Any, Callable, Sequence

from ..records import json_safe

__all__ = ["CommandError", "Parser", "emit_json", "parse_pair", "finite_float", "join_pair_values", "PAIR_OPTIONS",
           "workers_option", "clamp_workers", "number_option", "given_origin"]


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
    return int(_WORKERS(text))


def number_option(what: str, *, lo: float | None = None, lo_open: bool = False, limit: str | None = None,
                  unit: str = "", whole: bool = False) -> Callable[[str], float]:
    """An argparse ``type`` for a numeric option: finite, at least ``lo`` (above it with
    ``lo_open``), at most ``config/limits.yaml``'s bound named ``limit``; ``whole``: a whole
    number (``1e3`` is read as 1000). Every error is one argparse line naming the bound, e.g.
    ``argument --period: 1e+09 s is beyond the limit 86400 s (config/limits.yaml
    commands.max_wait)``."""
    sp = f" {unit}" if unit else ""

    def parse(text: str) -> float:
        try:
            v: float = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"expected a finite number ({what}), got {text!r}")
        if whole:
            if v != int(v):
                raise argparse.ArgumentTypeError(f"expected a whole number ({what}), got {text!r}")
            v = int(v)
        if lo is not None and (v <= lo if lo_open else v < lo):
            raise argparse.ArgumentTypeError(f"expected {what} {'>' if lo_open else '>='} {lo:g}{sp}, got {text}")
        if limit is not None:
            from ..params import load_limits

            lim = load_limits()
            top = getattr(lim, limit)
            if v > top:
                raise argparse.ArgumentTypeError(f"{v:g}{sp} is beyond the limit {top:g}{sp} ({lim.where(limit)})")
        return v

    parse.__name__ = what          # argparse names the type in "invalid <type> value" messages
    return parse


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


_WORKERS = number_option("a number of workers", lo=1, whole=True, limit="max_workers")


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


def given_origin(args: argparse.Namespace) -> tuple[float, float] | None:
    """``--origin LAT,LON``, checked (None when not given): one line on a bad value."""
    if getattr(args, "origin", None) is None:
        return None
    from ..geodesy import check_origin

    try:
        return check_origin(tuple(args.origin))
    except ValueError as exc:
        raise CommandError(f"--origin: {exc}") from None
