"""A campaign's ``report.html`` (self-contained: figures embedded as base64 PNG).

* heat maps of the cross-track RMSE (mean over the seeds of the runs that completed) over the
  two grid keys with the most values: one map per combination of the other keys' values, or,
  when there are more than :data:`MAX_MAPS` of them, one map of their worst case;
* the pass/fail table, one line per grid case;
* the :data:`WORST` worst runs (errors, then runs that did not complete, then the highest
  RMSE), each with the exact ``g500 simulate`` command that replays it; its scenario (the
  fully applied mapping) is saved as ``worst/run-NNNN.yaml`` beside the report and the
  mission as ``mission.yaml``.
"""
from __future__ import annotations

import base64
import html
import io
import itertools
import math
import shlex
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np
import yaml

from .grid import cell
from .runs import verdict

if TYPE_CHECKING:
    from .runner import CampaignOutcome

__all__ = ["write_report", "heatmap_axes", "worst_runs", "replay_command", "MAX_MAPS", "WORST"]

MAX_MAPS = 6
WORST = 10


def heatmap_axes(grid: Sequence[tuple[str, Sequence[Any]]]) -> tuple[list[int], list[int]]:
    """Indices of the (up to two) grid keys with most values (ties: file order), and of the others."""
    order = sorted(range(len(grid)), key=lambda i: (-len(grid[i][1]), i))
    return sorted(order[:2], key=lambda i: order.index(i)), sorted(order[2:])


def _badness(row: dict[str, Any]) -> tuple[int, float]:
    if row.get("error"):
        return (2, 0.0)
    if not row.get("completed"):
        return (1, 0.0)
    r = row.get("rmse")
    return (0, float(r) if r is not None and math.isfinite(float(r)) else math.inf)


def worst_runs(rows_by_index: dict[int, dict[str, Any]], n: int = WORST) -> list[int]:
    """Run indices of the ``n`` worst runs, worst first."""
    return sorted(rows_by_index, key=lambda i: (_badness(rows_by_index[i]), -i), reverse=True)[:n]


def replay_command(mission: Path, scenario: Path) -> str:
    """The ``g500 simulate`` command that flies one run again."""
    return f"g500 simulate --mission {shlex.quote(str(mission))} --scenario {shlex.quote(str(scenario))}"


def _png(fig: Any) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    return base64.b64encode(buf.getvalue()).decode()


def _cell_rmse(rows: list[dict[str, Any]], worst: bool) -> tuple[float, int]:
    """(RMSE of the cell, runs in it that did not complete): mean (or max) over completed runs."""
    ok = [float(r["rmse"]) for r in rows if r.get("completed") and not r.get("error")
          and r.get("rmse") is not None and math.isfinite(float(r["rmse"]))]
    bad = len(rows) - len(ok)
    if not ok:
        return math.nan, bad
    return (max(ok) if worst else float(np.mean(ok))), bad


def _heatmaps(outcome: "CampaignOutcome") -> list[tuple[str, str]]:
    """(title, base64 PNG) of every heat map."""
    spec = outcome.spec
    grid = list(spec.grid)
    if not grid:
        return []
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    axes_i, other_i = heatmap_axes(grid)
    xi = axes_i[0]
    yi = axes_i[1] if len(axes_i) > 1 else None
    xs = grid[xi][1]
    ys = grid[yi][1] if yi is not None else ("",)
    rows = outcome.ordered()
    others = list(itertools.product(*(grid[i][1] for i in other_i)))
    worst = len(others) > MAX_MAPS
    groups = [None] if worst else others
    out = []
    for g in groups:
        z = np.full((len(ys), len(xs)), math.nan)
        bad = np.zeros((len(ys), len(xs)), dtype=int)
        for a, xv in enumerate(xs):
            for b, yv in enumerate(ys):
                sel = [r for r in rows if cell(r[grid[xi][0]]) == cell(xv)
                       and (yi is None or cell(r[grid[yi][0]]) == cell(yv))
                       and (g is None or all(cell(r[grid[i][0]]) == cell(v) for i, v in zip(other_i, g)))]
                if sel:
                    z[b, a], bad[b, a] = _cell_rmse(sel, worst)
        fig, ax = plt.subplots(figsize=(1.1 * len(xs) + 3, 0.7 * len(ys) + 2))
        im = ax.imshow(np.ma.masked_invalid(z), cmap="viridis_r", aspect="auto", origin="lower")
        ax.set_facecolor("#cccccc")
        ax.set_xticks(range(len(xs)), [cell(v) for v in xs])
        ax.set_xlabel(grid[xi][0])
        ax.set_yticks(range(len(ys)), [cell(v) for v in ys])
        if yi is not None:
            ax.set_ylabel(grid[yi][0])
        for b in range(len(ys)):
            for a in range(len(xs)):
                txt = "n/c" if not math.isfinite(z[b, a]) else f"{z[b, a]:.3f}"
                if bad[b, a] and math.isfinite(z[b, a]):
                    txt += f"\n{bad[b, a]} n/c"
                light = not math.isfinite(z[b, a]) or float(im.norm(z[b, a])) < 0.5   # viridis_r: low is light
                ax.text(a, b, txt, ha="center", va="center", fontsize=8, color="black" if light else "white")
        fig.colorbar(im, ax=ax, label="cross-track RMSE [m]")
        if worst:
            title = "worst case over " + ", ".join(grid[i][0] for i in other_i) + " and the seeds"
        elif g:
            title = ", ".join(f"{grid[i][0]} = {cell(v)}" for i, v in zip(other_i, g)) + " (mean over seeds)"
        else:
            title = "mean over seeds"
        ax.set_title(title, fontsize=10)
        out.append((title, _png(fig)))
        plt.close(fig)
    return out


def _f(x: Any, nd: int = 4) -> str:
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return "-" if not math.isfinite(x) else f"{x:.{nd}f}"
    return html.escape(str(x))


def write_report(outcome: "CampaignOutcome") -> Path:
    """Write ``report.html``, ``worst/run-NNNN.yaml`` and return the report's path."""
    spec, out = outcome.spec, outcome.out.resolve()
    keys = spec.keys
    by_run = {r.index: r for r in outcome.runs}
    rows = outcome.rows
    mission = out / "mission.yaml"
    wdir = out / "worst"
    wdir.mkdir(exist_ok=True)
    worst_html = []
    for i in worst_runs(rows):
        run, row = by_run[i], rows[i]
        sc = wdir / f"run-{i:04d}.yaml"
        sc.write_text(f"# campaign {spec.name}, run {i}: {run.label(keys)}\n"
                      + yaml.safe_dump(run.scenario, sort_keys=False), encoding="utf-8")
        why = verdict(row, spec.bars) or "passed"
        worst_html.append(f"<tr><td>{i}</td><td>{html.escape(run.label(keys))}</td><td>{_f(row['completed'])}</td>"
                          f"<td>{_f(row['rmse'])}</td><td>{_f(row['depth_rmse'])}</td>"
                          f"<td>{html.escape(why)}</td><td><code>{html.escape(replay_command(mission, sc))}</code>"
                          f"</td></tr>")
    cases: dict[tuple[str, ...], list[dict[str, Any]]] = {}
    for i in sorted(rows):
        cases.setdefault(tuple(cell(v) for v in by_run[i].values), []).append(rows[i])
    case_html = []
    for case, rs in cases.items():
        npass = sum(bool(r["passed"]) for r in rs)
        rm = [float(r["rmse"]) for r in rs if r["completed"] and math.isfinite(float(r["rmse"]))]
        cls = "pass" if npass == len(rs) else "fail"
        case_html.append("<tr class='" + cls + "'>" + "".join(f"<td>{html.escape(c)}</td>" for c in case)
                         + f"<td>{npass} / {len(rs)}</td><td>{sum(bool(r['completed']) for r in rs)}</td>"
                         f"<td>{_f(float(np.mean(rm)) if rm else math.nan)}</td>"
                         f"<td>{_f(max(rm) if rm else math.nan)}</td></tr>")
    maps = "".join(f'<figure><img alt="{html.escape(t)}" src="data:image/png;base64,{b}"></figure>'
                   for t, b in _heatmaps(outcome))
    bars = ", ".join(f"{k} &le; {v:g}" for k, v in spec.bars) or "none (a run passes when it completes)"
    npass = sum(bool(r["passed"]) for r in rows.values())
    status = (f"<p><b>Interrupted</b>: {len(rows)} of {len(outcome.runs)} runs finished; run the campaign again "
              f"with <code>--out {html.escape(str(out))}</code> to fly the rest.</p>" if len(rows) < len(outcome.runs)
              else "")
    head = "".join(f"<th>{html.escape(k)}</th>" for k in keys)
    text = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>g500 campaign {html.escape(spec.name)}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1200px}}table{{border-collapse:collapse;margin:1em 0}}
td,th{{border:1px solid #bbb;padding:3px 8px;text-align:right}}tr.fail td{{background:#fde2e2}}
tr.pass td{{background:#e4f6e4}}code{{font-size:85%}}img{{max-width:100%}}</style></head><body>
<h1>Campaign {html.escape(spec.name)}</h1>
<p>Base scenario <code>{html.escape(spec.scenario_source)}</code>, mission
<code>{html.escape(spec.mission_source or 'default (config/mission_harbour.yaml)')}</code>, mode
{html.escape(str(spec.mode or "the scenario's"))}; seeds {', '.join(map(str, spec.seeds))}; bars: {bars}.</p>
<p>{len(rows)} of {len(outcome.runs)} runs finished, {sum(bool(r['completed']) for r in rows.values())} completed
the mission, {npass} passed. Last invocation: {html.escape(outcome.executor)}, {outcome.wall_time:.1f} s wall
({outcome.skipped} runs taken from an earlier invocation).</p>{status}
<h2>Cross-track RMSE [m]</h2>
<p>Cross-track error (Eq. 16) on the true position; grey / n/c: no run of the cell completed the mission.</p>
{maps or '<p>(no grid: one case)</p>'}
<h2>Pass / fail per case</h2>
<table><tr>{head}<th>passed</th><th>completed</th><th>mean RMSE</th><th>worst RMSE</th></tr>{''.join(case_html)}</table>
<h2>The {len(worst_html)} worst runs</h2>
<table><tr><th>run</th><th>case</th><th>completed</th><th>RMSE</th><th>depth RMSE</th><th>verdict</th>
<th>replay</th></tr>{''.join(worst_html)}</table>
</body></html>
"""
    p = out / "report.html"
    p.write_text(text, encoding="utf-8")
    return p
