"""``make bench``: every performance and accuracy figure the spec names, against its bar.

Each area exposes ``benchmarks() -> list[dict]`` (keys ``name``, ``value``, ``unit``, ``bar``,
``holds``); this module runs them all, prints one table and writes ``build/bench.json``.
The figures come from the run itself, never from a file.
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

#: Modules with a ``benchmarks()`` function, in the order the table shows them.
AREAS = (
    "g500_onshore.vehicle",
    "g500_onshore.gnc.guidance",
    "g500_onshore.gnc.navigation",
    "g500_onshore.gnc.arbiter",
    "g500_onshore.trials.simulate",
    "g500_onshore.trials.bags",
    "g500_onshore.trials.analysis",
    "g500_onshore.trials.estimation",
    "g500_onshore.ros.latency_bench",
)


def _fmt(v: Any) -> str:
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return str(v)
        a = abs(v)
        return f"{v:.3g}" if a < 0.01 else f"{v:,.4g}" if a < 1e5 else f"{v:,.0f}"
    return str(v)


def run(areas: tuple[str, ...] = AREAS) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    for mod in areas:
        t0 = time.perf_counter()
        try:
            fn = getattr(importlib.import_module(mod), "benchmarks")
            got = list(fn())
        except Exception as exc:  # a broken area is reported, the others still run
            got = [{"name": f"{mod}: FAILED ({type(exc).__name__}: {exc})", "value": None, "unit": "",
                    "bar": "runs", "holds": False}]
        for r in got:
            r.setdefault("area", mod)
        rows.extend(got)
        print(f"  {mod}: {len(got)} figures in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return rows


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="g500-bench", description=__doc__.splitlines()[0])
    p.add_argument("--json", default="build/bench.json", help="where to write the figures")
    p.add_argument("--only", nargs="*", help="module names to run (default: all)")
    a = p.parse_args(argv)
    rows = run(tuple(a.only) if a.only else AREAS)
    w = max(len(r["name"]) for r in rows) + 2
    uw = max(8, max(len(str(r.get("unit", ""))) for r in rows) + 2)
    bw = max(22, max(len(str(r.get("bar", ""))) for r in rows) + 2)
    print(f"{'figure':<{w}}{'value':>14}  {'unit':<{uw}}{'bar':<{bw}}holds")
    for r in rows:
        bar = r.get("bar")
        info = bar is None or r.get("holds") is None          # a reference figure, no bar
        mark = "-" if info else ("yes" if r.get("holds") else "NO")
        print(f"{r['name']:<{w}}{_fmt(r.get('value')):>14}  {str(r.get('unit', '')):<{uw}}"
              f"{'reference' if bar is None else str(bar):<{bw}}{mark}")
    Path(a.json).parent.mkdir(parents=True, exist_ok=True)
    Path(a.json).write_text(json.dumps(rows, indent=1, default=str) + "\n")
    barred = [r for r in rows if r.get("bar") is not None and r.get("holds") is not None]
    bad = [r for r in barred if not r.get("holds")]
    print(f"{len(barred) - len(bad)} of {len(barred)} figures with a bar meet it "
          f"({len(rows) - len(barred)} reference figures); written to {a.json}")
    for r in bad:
        print(f"  NOT MET: {r['name']} = {_fmt(r.get('value'))} {r.get('unit', '')} (bar {r.get('bar')})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
