"""Transition adapter: a domain module's old ``benchmarks() -> list[dict]`` as Figures.

To be removed once every area's benchmark code lives in its ``bench/<area>.py``.
"""
from __future__ import annotations

import importlib
from typing import Any

from .figure import Bar, Figure


def _bar(text: Any) -> Bar | None:
    if text is None:
        return None
    if isinstance(text, (int, float)):
        return Bar("<=", float(text))
    s = str(text).strip()
    for op in ("<=", ">="):
        if s.startswith(op):
            try:
                return Bar(op, float(s[len(op):].strip()))
            except ValueError:
                return None
    return None      # "report", "reference", ...: a reference figure


def figures_of(module: str) -> list[Figure]:
    rows = importlib.import_module(module).benchmarks()
    out = []
    for r in rows:
        bar = _bar(r.get("bar"))
        cond = bool(r.get("holds", True)) if bar is not None else True
        # the old rows folded extra conditions into "holds": keep them as the condition
        fig = Figure(r["name"], r.get("value"), r.get("unit", ""), bar, cond, area=module)
        out.append(fig)
    return out
