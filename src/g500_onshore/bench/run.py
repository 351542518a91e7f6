"""Run every area's figures, print one table, write ``build/bench.json``.

``python -m g500_onshore.bench [--only AREA ...] [--json PATH]`` (``make bench``).
"""
from __future__ import annotations

import argparse
import importlib
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

from .figure import Figure

#: Areas in the order the table shows them: ``g500_onshore.bench.<area>.figures()``.
AREAS = ("vehicle", "guidance", "navigation", "arbiter", "simulate", "startup", "robustness", "bags", "analysis",
         "ident", "latency", "campaign", "profile", "grid", "cola2", "viz")


def _fmt(v: Any) -> str:
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return str(v)
        a = abs(v)
        return f"{v:.3g}" if a < 0.01 else f"{v:,.4g}" if a < 1e5 else f"{v:,.0f}"
    return str(v)


def run(areas: tuple[str, ...] = AREAS) -> list[Figure]:
    figs: list[Figure] = []
    for area in areas:
        t0 = time.perf_counter()
        try:
            got = [f if f.area else Figure(f.name, f.value, f.unit, f.bar, f.condition, f.note, area)
                   for f in importlib.import_module(f"g500_onshore.bench.{area}").figures()]
        except Exception as exc:  # noqa: BLE001 - a broken area is reported, the others still run
            from .figure import Bar
            got = [Figure(f"{area}: FAILED ({type(exc).__name__}: {exc})", None, "", Bar(">=", 0.0), False,
                          area=area)]
        figs.extend(got)
        print(f"  {area}: {len(got)} figures in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return figs


def table(figs: list[Figure]) -> str:
    w = max(len(f.name) for f in figs) + 2
    uw = max(8, max(len(f.unit) for f in figs) + 2)
    lines = [f"{'figure':<{w}}{'value':>14}  {'unit':<{uw}}{'bar':<12}holds"]
    for f in figs:
        mark = "-" if f.holds is None else ("yes" if f.holds else "NO")
        bar = "reference" if f.bar is None else str(f.bar)
        lines.append(f"{f.name:<{w}}{_fmt(f.value):>14}  {f.unit:<{uw}}{bar:<12}{mark}"
                     + (f"  ({f.note})" if f.note else ""))
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="g500-bench", description="Every figure of make bench against its bar.")
    p.add_argument("--json", default="build/bench.json", help="where to write the figures")
    p.add_argument("--only", nargs="*", choices=AREAS, help="areas to run (default: all)")
    a = p.parse_args(argv)
    figs = run(tuple(a.only) if a.only else AREAS)
    print(table(figs))
    Path(a.json).parent.mkdir(parents=True, exist_ok=True)
    Path(a.json).write_text(json.dumps([f.as_dict() for f in figs], indent=1, default=str) + "\n")
    barred = [f for f in figs if f.holds is not None]
    bad = [f for f in barred if not f.holds]
    print(f"{len(barred) - len(bad)} of {len(barred)} figures with a bar meet it "
          f"({len(figs) - len(barred)} reference figures); written to {a.json}")
    for f in bad:
        print(f"  NOT MET: {f.name} = {_fmt(f.value)} {f.unit} (bar {f.bar})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
