"""What every ``g500`` sub-command shares: the user-facing error, the JSON output and the
argparse value types.

Conventions for every sub-command:

* ``--json`` prints exactly one JSON object on stdout and nothing else there; progress and
  messages go to stderr;
* bad input (a :class:`~g500_onshore.params.ParameterError`, an unreadable or malformed
  file, a bag the command cannot use) prints ``g500 <cmd>: error: <what is wrong>`` on stderr
  and exits with status 2, never a traceback.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any, Sequence

from ..records import json_safe

__all__ = ["CommandError", "emit_json", "parse_pair", "finite_float", "join_pair_values", "PAIR_OPTIONS"]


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
