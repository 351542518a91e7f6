"""Many trial bags of one day analysed in parallel on a campaign executor (``g500 analyse
BAG [BAG ...] --out DIR``): a report per bag (``DIR/<bag name>/report.html``, as ``g500
analyse BAG --out``) and one summary table, ``DIR/summary.csv``, a row per bag in the order
given. A bag that cannot be analysed is a row with its error; the others go on."""
from __future__ import annotations

import csv
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

from ...params import MissionSpec
from .executors import Executor
from .results import format_float

__all__ = ["SUMMARY_COLUMNS", "BagTask", "analyse_one", "analyse_bags", "report_dirs"]

#: summary.csv's columns (figures as ``g500 analyse BAG --json`` names them).
SUMMARY_COLUMNS = ("bag", "report", "basis", "completed", "mission_time", "waypoints_reached", "n_waypoints",
                   "rmse", "mae", "sd", "max_abs", "samples", "depth_rmse", "saturation_share",
                   "coverage_completeness", "warnings", "error")


@dataclass(frozen=True)
class BagTask:
    bag: str
    out: str                                  # the bag's report folder
    mission: MissionSpec | None = None
    navigation_topic: str | None = None
    recover: bool = False
    replay: bool = False                      # --mission: legs replayed from it (trials.analysis.window)
    window: tuple[float | None, float | None] = (None, None)   # --from/--to [s from the bag start]


def report_dirs(bags: Sequence[str | Path], out: str | Path) -> list[Path]:
    """One report folder per bag, named after the bag (``name``, ``name-2``, ... if two bags
    share a name)."""
    seen: dict[str, int] = {}
    dirs = []
    for b in bags:
        p = Path(b)
        stem = (p.name[:-len(p.suffix)] if p.suffix else p.name) or "bag"
        seen[stem] = seen.get(stem, 0) + 1
        dirs.append(Path(out) / (stem if seen[stem] == 1 else f"{stem}-{seen[stem]}"))
    return dirs


def analyse_one(task: BagTask) -> dict[str, Any]:
    """Analyse one bag and write its report; the summary row (``error`` set if it failed)."""
    from ...trials.analysis import analyse_window, metrics
    from ...trials.bagio import read_trial
    from ...trials.report import write_report

    row: dict[str, Any] = {c: None for c in SUMMARY_COLUMNS}
    row["bag"] = task.bag
    try:
        data = read_trial(task.bag, navigation_topic=task.navigation_topic, recover=task.recover, progress=False)
        result = analyse_window(data, task.mission, replay=task.replay, t_from=task.window[0], t_to=task.window[1])
        html = write_report(result, task.out)
    except Exception as exc:  # noqa: BLE001 - one bad bag must not stop the day's batch
        row["error"] = f"{type(exc).__name__}: {exc}"
        return row
    m = metrics(result)
    for c in SUMMARY_COLUMNS[2:-2]:
        row[c] = m.get(c)
    row["report"] = str(html)
    row["warnings"] = len(m.get("warnings") or [])
    row["error"] = ""
    return row


def _cell(v: Any) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    return format_float(v) if isinstance(v, float) else str(v)


def analyse_bags(bags: Sequence[str | Path], out: str | Path, executor: Executor, *,
                 mission: MissionSpec | None = None, navigation_topic: str | None = None,
                 recover: bool = False, progress: bool = True, replay: bool = False,
                 window: tuple[float | None, float | None] = (None, None)) -> list[dict[str, Any]]:
    """Analyse ``bags`` on ``executor``; write every report and ``out/summary.csv``; the rows
    in the order of ``bags``."""
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    tasks = [BagTask(str(b), str(d), mission, navigation_topic, recover, replay, window)
             for b, d in zip(bags, report_dirs(bags, out))]
    rows: list[dict[str, Any] | None] = [None] * len(tasks)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(tasks), unit="bag", file=sys.stderr, dynamic_ncols=True, desc="analyse")
    try:
        for i, res in executor.unordered(analyse_one, tasks):
            if isinstance(res, BaseException):
                res = {**{c: None for c in SUMMARY_COLUMNS}, "bag": tasks[i].bag,
                       "error": f"{type(res).__name__}: {res}"}
            rows[i] = res
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    done = [r for r in rows if r is not None]
    with (outdir / "summary.csv").open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(SUMMARY_COLUMNS)
        for r in done:
            w.writerow([_cell(r[c]) for c in SUMMARY_COLUMNS])
    return done
