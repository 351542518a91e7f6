"""The one record of ``make bench``: a :class:`Figure` with its :class:`Bar`, and the one
percentile convention every benchmark uses.

A figure either has a bar (``Bar("<=", 0.10)``) and then ``holds`` is True or False, or it is
a reference figure (``bar=None``: printed beside the others, e.g. a peer's speed measured in
the same run) and ``holds`` is None; a reference figure never counts as a bar met.

>>> Figure("harsh RMSE", 0.035, "m", Bar("<=", 0.10)).holds
True
>>> Figure("peer real-time factor", 31.0, "x").holds is None
True
>>> Figure("mission time", 212.0, "s", Bar("<=", 300.0), condition=False).holds
False
>>> percentile([1.0, 2.0, 3.0, 4.0], 50)
2.5
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

__all__ = ["Bar", "Figure", "percentile"]

_OPS = ("<=", ">=")


@dataclass(frozen=True)
class Bar:
    """``value <op> limit``, ``op`` one of ``<=`` and ``>=``."""

    op: str
    limit: float

    def __post_init__(self) -> None:
        if self.op not in _OPS:
            raise ValueError(f"bar operator must be one of {', '.join(_OPS)}, got {self.op!r}")
        if not math.isfinite(float(self.limit)):
            raise ValueError(f"bar limit must be finite, got {self.limit!r}")

    def met_by(self, value: float | None) -> bool:
        if value is None or not math.isfinite(float(value)):
            return False
        return float(value) <= self.limit if self.op == "<=" else float(value) >= self.limit

    def __str__(self) -> str:
        return f"{self.op} {self.limit:g}"


@dataclass(frozen=True)
class Figure:
    """One measured figure of ``make bench``.

    ``condition``: what else must be true for the bar to hold (e.g. the mission completed);
    ``note``: a short remark printed beside it (what the figure was measured on).
    """

    name: str
    value: float | None
    unit: str = ""
    bar: Bar | None = None
    condition: bool = True
    note: str = ""
    area: str = ""

    @property
    def holds(self) -> bool | None:
        """True/False against the bar; None for a reference figure (no bar)."""
        if self.bar is None:
            return None
        return bool(self.condition) and self.bar.met_by(self.value)

    def as_dict(self) -> dict:
        return {"name": self.name, "value": self.value, "unit": self.unit,
                "bar": None if self.bar is None else str(self.bar), "holds": self.holds,
                "note": self.note, "area": self.area}


def percentile(values: Sequence[float] | Iterable[float], q: float) -> float:
    """The q-th percentile (0-100) of ``values``, numpy's linear interpolation: the one
    convention of every benchmark (p50, p99 of cycle times, latencies, ...)."""
    arr = np.asarray(list(values) if not isinstance(values, np.ndarray) else values, dtype=float)
    if arr.size == 0:
        return math.nan
    return float(np.percentile(arr, q))
