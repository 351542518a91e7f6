"""Fly a campaign on an executor: skip the runs already in ``results.csv``, append each run's
row as it finishes, stop cleanly on Ctrl-C, then write ``campaign.json`` and ``report.html``.

A folder is resumed only by the same campaign: ``campaign.json`` holds the campaign's
fingerprint (:mod:`.fingerprint`), written before the first run; a folder of another campaign
(or results without a fingerprint) stops with :class:`CampaignMismatch` naming what differs,
unless ``force``, which moves the old outputs to a dated subfolder ``previous-<time>/`` and
starts over.
"""
from __future__ import annotations

import datetime
import json
import shutil
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import yaml

from ...records import json_safe
from ...params import mission_to_mapping
from .executors import Executor
from .fingerprint import differences, fingerprint
from .grid import CampaignSpec, Run, expand
from .results import ResultsFile, columns, round_float
from .runs import DEFAULT_ENGINE, ENGINES, RunTask, error_row, fly, verdict

__all__ = ["CampaignOutcome", "CampaignMismatch", "OUTPUTS", "run_campaign", "summary", "check_out", "mismatch",
           "move_aside"]

#: What a campaign writes in its folder (moved aside together by ``force``).
OUTPUTS = ("results.csv", "results.csv.tmp", "campaign.json", "report.html", "mission.yaml", "worst")


class CampaignMismatch(ValueError):
    """The output folder holds another campaign's results (the message says what differs)."""


@dataclass
class CampaignOutcome:
    """What a campaign invocation leaves: every finished row (in expansion order)."""

    spec: CampaignSpec
    out: Path
    runs: list[Run]
    rows: dict[int, dict[str, Any]] = field(default_factory=dict)   # run index -> results row
    skipped: int = 0               # runs found finished in results.csv
    interrupted: bool = False
    wall_time: float = 0.0         # of this invocation [s]
    executor: str = ""
    fingerprint: dict[str, Any] = field(default_factory=dict)
    moved_to: Path | None = None   # where ``force`` put an earlier campaign's outputs
    engine: str = DEFAULT_ENGINE   # the loop the runs were flown on (the same figures either way)

    def ordered(self) -> list[dict[str, Any]]:
        return [self.rows[i] for i in sorted(self.rows)]


def _row(spec: CampaignSpec, run: Run, figures: dict[str, Any]) -> dict[str, Any]:
    row: dict[str, Any] = dict(zip(spec.keys, run.values))
    row["seed"] = run.seed
    row.update({k: round_float(v) if isinstance(v, float) else v for k, v in figures.items()})
    row["passed"] = verdict(row, spec.bars) == ""
    return {c: row[c] for c in columns(spec.keys)}


def summary(outcome: CampaignOutcome, *, with_results: bool = True) -> dict[str, Any]:
    """The campaign's summary (``--json`` and ``campaign.json``)."""
    spec = outcome.spec
    rows = outcome.ordered()
    failed = []
    for r in rows:
        why = verdict(r, spec.bars)
        if why:
            failed.append({**{k: r[k] for k in spec.keys}, "seed": r["seed"], "reason": why})
    out: dict[str, Any] = {
        "name": spec.name,
        "runs": len(outcome.runs),
        "finished": len(rows),
        "completed": sum(bool(r["completed"]) for r in rows),
        "passed": sum(bool(r["passed"]) for r in rows),
        "failed": failed,
        "wall_time": outcome.wall_time,
        "out": str(outcome.out),
        "interrupted": outcome.interrupted,
        "skipped": outcome.skipped,
        "executor": outcome.executor,
        "engine": outcome.engine,
        "scenario": spec.scenario_source,
        "mission": spec.mission_source or "default",
        "mode": spec.mode,
        "grid": {k: list(v) for k, v in spec.grid},
        "seeds": list(spec.seeds),
        "bars": dict(spec.bars),
    }
    if with_results:
        out["results"] = rows
    return out


def _write_json(outcome: CampaignOutcome) -> None:
    data = summary(outcome, with_results=False)
    data["fingerprint"] = outcome.fingerprint
    (outcome.out / "campaign.json").write_text(json.dumps(json_safe(data), indent=1, allow_nan=False) + "\n")


def check_out(spec: CampaignSpec, out: str | Path) -> tuple[dict[str, Any], list[str]]:
    """The campaign's fingerprint and what differs from the campaign already in ``out``
    (``[]``: nothing there, or the same campaign). Results without a readable fingerprint
    count as another campaign."""
    outdir = Path(out)
    fp = fingerprint(spec)
    meta, results = outdir / "campaign.json", outdir / "results.csv"
    if meta.exists():
        try:
            old = json.loads(meta.read_text(encoding="utf-8")).get("fingerprint")
        except (OSError, ValueError, AttributeError):
            old = None
        if not isinstance(old, dict):
            return fp, ["its campaign.json has no fingerprint (an older version, or not a campaign)"]
        return fp, differences(old, fp)
    if results.exists() and results.stat().st_size > 0:
        return fp, ["its results.csv has no campaign.json beside it"]
    return fp, []


def mismatch(out: Path, diffs: list[str]) -> CampaignMismatch:
    """The one-line refusal to resume another campaign's folder."""
    return CampaignMismatch(f"{out} holds another campaign ({'; '.join(diffs)}): --force starts over "
                            f"(the old results are moved to {out}/previous-<time>/), or choose another --out")


def move_aside(out: str | Path, now: datetime.datetime | None = None) -> Path | None:
    """Move a campaign's outputs in ``out`` to ``out/previous-<YYYYmmdd-HHMMSS>/``; the
    folder (``None`` when there was nothing to move)."""
    outdir = Path(out)
    present = [outdir / n for n in OUTPUTS if (outdir / n).exists()]
    if not present:
        return None
    stamp = (now or datetime.datetime.now()).strftime("%Y%m%d-%H%M%S")
    dest = outdir / f"previous-{stamp}"
    i = 2
    while dest.exists():
        dest = outdir / f"previous-{stamp}-{i}"
        i += 1
    dest.mkdir()
    for p in present:
        shutil.move(str(p), str(dest / p.name))
    return dest


def run_campaign(spec: CampaignSpec, executor: Executor, out: str | Path, *, clock: Callable[[], float],
                 progress: bool = True, report: bool = True, force: bool = False,
                 engine: str = DEFAULT_ENGINE) -> CampaignOutcome:
    """Fly every run of ``spec`` not yet in ``out/results.csv`` on ``executor``.

    ``clock`` gives the wall time [s] (``time.perf_counter``). A run that raises is recorded
    with its error and the campaign goes on; Ctrl-C cancels what has not finished and keeps
    every finished row (running again with the same ``out`` flies only the rest). A folder of
    another campaign raises :class:`CampaignMismatch` before any run, unless ``force`` (its
    outputs are then moved to ``out/previous-<time>/`` and the campaign starts over).
    ``engine``: ``fast`` or ``readable`` (:mod:`.runs`; the same figures).
    """
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    runs = expand(spec)
    outdir = Path(out)
    fp, diffs = check_out(spec, outdir)
    if diffs and not force:
        raise mismatch(outdir, diffs)
    moved = move_aside(outdir) if force else None
    outdir.mkdir(parents=True, exist_ok=True)
    results = ResultsFile(outdir / "results.csv", spec.keys)
    outcome = CampaignOutcome(spec, outdir, runs, executor=executor.description, fingerprint=fp, moved_to=moved,
                              engine=engine)
    done = results.finished()
    for r in runs:
        got = done.get(r.key())
        if got is not None:
            outcome.rows[r.index] = _row(spec, r, {k: v for k, v in got.items() if k != "passed"})
    outcome.skipped = len(outcome.rows)
    (outdir / "mission.yaml").write_text(yaml.safe_dump(mission_to_mapping(spec.mission), sort_keys=False))
    _write_json(outcome)           # the fingerprint is there before the first run (an interrupted run resumes)
    todo = [r for r in runs if r.index not in outcome.rows]

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(runs), initial=outcome.skipped, unit="run", file=sys.stderr, dynamic_ncols=True,
                   desc=spec.name)
    failures = sum(not r["passed"] for r in outcome.rows.values())

    def record(pos: int, res: Any) -> None:
        nonlocal failures
        run = todo[pos]
        figures = error_row(f"{type(res).__name__}: {res}") if isinstance(res, BaseException) else res[1]
        row = _row(spec, run, figures)
        results.append(row)
        outcome.rows[run.index] = row
        failures += not row["passed"]
        if bar is not None:
            bar.set_postfix_str(f"{failures} failed", refresh=False)
            bar.update(1)

    t0 = clock()
    try:
        for pos, res in executor.unordered(fly, [RunTask(r.index, spec.mission, r.scenario, engine=engine)
                                                     for r in todo]):
            record(pos, res)
    except KeyboardInterrupt:
        outcome.interrupted = True
        for pos, res in executor.cancel():        # finished while we were stopping: kept too
            record(pos, res)
    finally:
        if bar is not None:
            bar.close()
    outcome.wall_time = clock() - t0
    _write_json(outcome)
    if report and outcome.rows:
        from .report import write_report

        write_report(outcome)
    return outcome

