"""``results.csv`` of a campaign: one row per finished run, appended (and flushed) as each run
finishes, read back to resume a campaign where it stopped.

Cells: grid values and the seed as :func:`grid.cell` writes them (strings as they are, numbers
as JSON), ``completed``/``passed`` as ``true``/``false``, figures with
:data:`SIGNIFICANT_DIGITS` significant digits (:func:`format_float`: ``230.2``, never
``230.20000000000002``; empty when there is none), ``error`` the message of a run that
raised. A run's figures are rounded the same way in memory (:func:`round_float`), so the
``--json`` output, ``results.csv`` and a resumed campaign agree exactly.
"""
from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

from ...params import ParameterError
from .grid import cell
from .runs import METRICS

__all__ = ["columns", "ResultsFile", "SIGNIFICANT_DIGITS", "format_float", "round_float"]

_BOOLS = ("completed", "passed")

#: Significant digits of a figure in results.csv and summary.csv (float noise beyond them).
SIGNIFICANT_DIGITS = 12


def format_float(x: float) -> str:
    """A finite float with :data:`SIGNIFICANT_DIGITS` significant digits, trailing zeros
    dropped (``230.20000000000002`` -> ``230.2``); ``""`` when not finite."""
    return f"{x:.{SIGNIFICANT_DIGITS}g}" if math.isfinite(x) else ""


def round_float(x: float) -> float:
    """``x`` as :func:`format_float` writes it (non-finite values unchanged)."""
    return float(format_float(x)) if math.isfinite(x) else x


def columns(keys: Sequence[str]) -> list[str]:
    """results.csv's columns: every grid key by dotted name, the seed, the figures, the verdict."""
    return [*keys, "seed", *METRICS, "passed", "error"]


def _text(name: str, value: Any) -> str:
    if name in _BOOLS:
        return "true" if value else "false"
    if name == "error":
        return str(value or "")
    if name in METRICS and isinstance(value, float):      # grid values and seeds: as grid.cell writes them
        return format_float(value)
    return cell(value)


def _value(name: str, text: str) -> Any:
    if name in _BOOLS:
        return text == "true"
    if name == "error":
        return text
    return float(text) if text else math.nan


class ResultsFile:
    """The campaign's results.csv (created with its header if absent)."""

    def __init__(self, path: str | Path, keys: Sequence[str]) -> None:
        self.path = Path(path)
        self.keys = list(keys)
        self.columns = columns(keys)

    def finished(self) -> dict[tuple[str, ...], dict[str, Any]]:
        """The runs already in the file, by their key cells (grid values, seed): their figures,
        typed. A row cut short (the campaign was killed while writing it) is dropped from the
        file. A file of another campaign (other columns) is a ParameterError."""
        if not self.path.exists():
            return {}
        text = self.path.read_text(encoding="utf-8")
        rows = list(csv.reader(io.StringIO(text)))
        if not rows:
            return {}
        if rows[0] != self.columns:
            raise ParameterError("campaign.out", f"{self.path} holds the results of another campaign "
                                 f"(columns {', '.join(rows[0])})")
        n = len(self.columns)
        good = [r for r in rows[1:] if len(r) == n]
        if len(good) != len(rows) - 1 or not text.endswith("\n"):
            if not text.endswith("\n") and good and rows[-1] is good[-1]:
                good.pop()          # the last line has no newline: it may be cut
            self._rewrite(good)
        nk = len(self.keys) + 1
        return {tuple(r[:nk]): {c: _value(c, t) for c, t in zip(self.columns[nk:], r[nk:])} for r in good}

    def _rewrite(self, rows: list[list[str]]) -> None:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.columns)
        w.writerows(rows)
        tmp = self.path.with_suffix(".csv.tmp")
        tmp.write_text(buf.getvalue(), encoding="utf-8")
        tmp.replace(self.path)

    def append(self, row: Mapping[str, Any]) -> None:
        """Append one row (the header first if the file is new); written whole and flushed."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        new = not self.path.exists() or self.path.stat().st_size == 0
        if new:
            w.writerow(self.columns)
        w.writerow([_text(c, row[c]) for c in self.columns])
        with self.path.open("a", encoding="utf-8") as f:
            f.write(buf.getvalue())
            f.flush()
