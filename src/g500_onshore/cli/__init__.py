"""The ``g500`` command (SPEC section 7): one module per sub-command.

Each module of :data:`COMMANDS` owns its argparse sub-parser and its printing:
``register(subparsers)`` adds the sub-parser (and sets ``run`` as its default), ``run(args)
-> int`` calls the domain functions with typed arguments and prints what they return. The
domain packages never import this package. Conventions (see :mod:`.common`): ``--json``
prints exactly one JSON object on stdout; bad input prints ``g500 <cmd>: error: <what is
wrong>`` on stderr and exits with status 2, never a traceback.

A command module imports its domain modules inside ``run``, so that ``g500 simulate`` does
not pay for importing what ``g500 identify`` needs.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import Sequence

from ..params import ParameterError
from .common import CommandError, Parser, emit_json, finite_float, join_pair_values, parse_pair

__all__ = ["main", "build_parser", "CommandError", "emit_json", "parse_pair", "finite_float",
           "join_pair_values", "COMMANDS"]

#: The sub-command modules (``g500_onshore.cli.<module>``), in the order ``--help`` lists them.
COMMANDS: tuple[str, ...] = ("coverage", "simulate", "analyse", "ident_data", "identify", "monitor", "campaign", "demo", "soak")


def build_parser() -> argparse.ArgumentParser:
    p = Parser(
        prog="g500",
        description="Onshore GNC tools for the Girona500 AUV (Villa et al. 2021).",
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return p


def os_error_text(exc: OSError) -> str:
    """One line for an OSError: ``PATH: reason`` (``cannot write /proc/x.bag: No such file or
    directory``), or the error's own message when it names no file."""
    if exc.filename is not None and exc.strerror:
        return f"cannot use {exc.filename}: {exc.strerror}"
    return " ".join(str(exc).split())


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args, extra = parser.parse_known_args(join_pair_values(sys.argv[1:] if argv is None else list(argv)))
    if extra:                       # named after the sub-command, as its own errors are
        parser.exit(2, f"g500 {args.command}: error: unrecognized arguments: {' '.join(extra)}\n")
    try:
        return int(args.run(args) or 0)
    except (ParameterError, CommandError) as exc:
        print(f"g500 {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:         # stdout closed early (``g500 coverage ... | head``): not an error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:          # a path that cannot be read or written (missing, a folder, no permission)
        print(f"g500 {args.command}: error: {os_error_text(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"g500 {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
