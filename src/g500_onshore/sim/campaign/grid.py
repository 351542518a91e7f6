"""The campaign file and its grid (SPEC section 10): dotted scenario keys -> value lists,
expanded into their product, times the seeds, every run's scenario validated by the
product's own scenario parser before any run starts.

>>> apply_dotted({"link": {"delay": 0.1, "loss": 0.05}}, "link.delay", 0.3)
{'link': {'delay': 0.3, 'loss': 0.05}}
"""
from __future__ import annotations

import copy
import itertools
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

from ...params import (BUILTIN_SCENARIOS, CONFIG_DIR, MissionSpec, ParameterError, apply_overrides, load_limits,
                       load_mission, load_yaml, parse_scenario)

__all__ = ["CampaignSpec", "Run", "RESULT_METRICS", "apply_dotted", "check_setting", "check_scenario",
           "parse_campaign", "load_campaign", "expand", "cell"]

#: Per-run figures a ``bars:`` entry may bound (value <= bar).
RESULT_METRICS = ("rmse", "mae", "sd", "max_abs", "depth_rmse", "mission_time", "saturation_share")

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


@dataclass(frozen=True)
class CampaignSpec:
    """A parsed campaign file."""

    name: str
    mission: MissionSpec
    mission_source: str                       # the mission file as given ("" = default mission)
    scenario: dict[str, Any]                  # base scenario mapping (as read from its file)
    scenario_source: str                      # built-in name or file path
    mode: str | None
    grid: tuple[tuple[str, tuple[Any, ...]], ...]   # (dotted key, values) in file order
    seeds: tuple[int, ...]
    bars: tuple[tuple[str, float], ...] = ()

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(k for k, _ in self.grid)

    @property
    def runs(self) -> int:
        return math.prod(len(v) for _, v in self.grid) * len(self.seeds)


@dataclass(frozen=True)
class Run:
    """One run of a campaign: its grid values, its seed and the fully applied scenario mapping."""

    index: int                                # position in the expansion (stable for one campaign file)
    values: tuple[Any, ...]                   # one per grid key, in the grid's order
    seed: int
    scenario: dict[str, Any]                  # what ``g500 simulate --scenario FILE`` replays

    def key(self) -> tuple[str, ...]:
        """The run's identity as its results.csv cells (grid values, then the seed)."""
        return tuple(cell(v) for v in self.values) + (cell(self.seed),)

    def label(self, keys: Sequence[str]) -> str:
        return " ".join(f"{k}={cell(v)}" for k, v in zip(keys, self.values)) + f" seed={self.seed}"


def cell(value: Any) -> str:
    """A grid value or seed as a results.csv cell: strings as they are, the rest as JSON."""
    if isinstance(value, str):
        return value
    return json.dumps(value)


def apply_dotted(mapping: Mapping[str, Any], key: str, value: Any, where: str = "campaign.grid.") -> dict[str, Any]:
    """A deep copy of ``mapping`` with the dotted ``key`` (``link.delay``) set to ``value``
    (the params package's one override mechanism, :func:`~g500_onshore.params.apply_overrides`);
    an error names ``where + key`` (``campaign.grid.link.delay``, ``--set link.delay``)."""
    try:
        return apply_overrides(copy.deepcopy(dict(mapping)), {key: copy.deepcopy(value)}, "scenario")
    except ParameterError as exc:
        if exc.detail.startswith("is not a mapping"):
            section = exc.name[len("scenario."):]
            raise ParameterError(f"{where}{key}", f"'{section}' is not a section of the scenario") from None
        raise ParameterError(f"{where}{key}", exc.detail) from None


def check_setting(key: str, where: str) -> None:
    """A key a grid or ``--set`` may set: a dotted scenario key, not ``name`` (and not the
    ``seed`` in a grid: that comes from ``seeds:``)."""
    if key == "name" or not key or any(not p for p in key.split(".")):
        raise ParameterError(where, "not a dotted scenario key")


def _resolve_file(text: str, base_dir: Path) -> Path | None:
    """A file named in the campaign: as given (relative to the working directory), else
    relative to the campaign file's folder, else to the project (``config/...``)."""
    p = Path(text)
    if p.is_file():
        return p
    if p.is_absolute():
        return None
    for q in (base_dir / p, CONFIG_DIR.parent / p):
        if q.is_file():
            return q
    return None


def _seeds(value: Any) -> tuple[int, ...]:
    if value is None:
        return (1,)
    if isinstance(value, bool):
        raise ParameterError("campaign.seeds", f"must be a list of seeds or a count, got {value!r}")
    lim = load_limits()
    if isinstance(value, int):
        if value < 1:
            raise ParameterError("campaign.seeds", f"a count of seeds must be >= 1, got {value}")
        if value > lim.max_seeds:
            raise ParameterError("campaign.seeds", f"{value} seeds are beyond the limit {lim.max_seeds} "
                                 f"({lim.where('max_seeds')})")
        return tuple(range(1, value + 1))
    if not isinstance(value, list) or not value:
        raise ParameterError("campaign.seeds", f"must be a non-empty list of seeds or a count, got {value!r}")
    if len(value) > lim.max_seeds:
        raise ParameterError("campaign.seeds", f"{len(value)} seeds are beyond the limit {lim.max_seeds} "
                             f"({lim.where('max_seeds')})")
    for i, s in enumerate(value):
        if isinstance(s, bool) or not isinstance(s, int) or s < 0:
            raise ParameterError(f"campaign.seeds[{i}]", f"must be a non-negative integer, got {s!r}")
    if len(set(value)) != len(value):
        raise ParameterError("campaign.seeds", f"lists a seed twice: {value}")
    return tuple(value)


def _bars(value: Any) -> tuple[tuple[str, float], ...]:
    if value is None:
        return ()
    if not isinstance(value, Mapping):
        raise ParameterError("campaign.bars", f"must be a mapping of figure -> limit, got {value!r}")
    out = []
    for k, v in value.items():
        if k not in RESULT_METRICS:
            raise ParameterError(f"campaign.bars.{k}", f"unknown figure; expected one of {', '.join(RESULT_METRICS)}")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ParameterError(f"campaign.bars.{k}", f"must be a finite number, got {v!r}")
        out.append((str(k), float(v)))
    return tuple(out)


def check_scenario(mapping: Mapping[str, Any], where: str) -> None:
    """Parse an applied scenario mapping; an error is named ``where: scenario.key: ...``."""
    try:
        parse_scenario(mapping)
    except ParameterError as exc:
        text = str(exc)
        detail = text.split(": ", 1)[1] if text.startswith("parameter '") and ": " in text else text
        raise ParameterError(where, f"{exc.name}: {detail}") from None


def parse_campaign(data: Mapping[str, Any], base_dir: str | Path = ".") -> CampaignSpec:
    """Validate a campaign mapping: every grid value is applied to the base scenario and
    parsed by :func:`params.parse_scenario` (an unknown key or a bad value names it)."""
    base = Path(base_dir)
    if not isinstance(data, Mapping):
        raise ParameterError("campaign", f"must be a mapping, got {type(data).__name__}")
    known = {"name", "mission", "scenario", "mode", "grid", "seeds", "bars"}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ParameterError(f"campaign.{unknown[0]}", f"unknown key; expected one of {', '.join(sorted(known))}")
    name = data.get("name")
    if not isinstance(name, str) or not _NAME.match(name):
        raise ParameterError("campaign.name", f"must be a name of letters, digits, '_', '.', '-', got {name!r}")

    mission_src = data.get("mission")
    if mission_src is None:
        mission, mission_source = load_mission(), ""
    else:
        mp = _resolve_file(str(mission_src), base)
        if mp is None:
            raise ParameterError("campaign.mission", f"cannot find the mission file {mission_src!r}")
        mission, mission_source = load_mission(mp), str(mp)

    sc = data.get("scenario", "paper")
    if not isinstance(sc, str):
        raise ParameterError("campaign.scenario", f"must be a built-in scenario name or a file, got {sc!r}")
    if sc in BUILTIN_SCENARIOS:
        scenario = load_yaml(CONFIG_DIR / "scenarios" / f"{sc}.yaml", "scenario")
        scenario_source = sc
    else:
        sp = _resolve_file(sc, base)
        if sp is None:
            raise ParameterError("campaign.scenario", f"{sc!r} is neither a built-in scenario "
                                 f"({', '.join(BUILTIN_SCENARIOS)}) nor a readable file")
        scenario = load_yaml(sp, "scenario")
        scenario.setdefault("name", sp.stem)
        scenario_source = str(sp)
    mode = data.get("mode")
    if mode is not None:
        scenario = apply_dotted(scenario, "mode", mode)
        check_scenario(scenario, "campaign.mode")
    check_scenario(scenario, "campaign.scenario")

    grid_in = data.get("grid") or {}
    if not isinstance(grid_in, Mapping):
        raise ParameterError("campaign.grid", f"must be a mapping of dotted scenario keys -> value lists")
    seeds = _seeds(data.get("seeds"))
    lim = load_limits()
    size = len(seeds) * math.prod(len(v) if isinstance(v, list) else 1 for v in grid_in.values())
    if size > lim.max_runs:                     # counted before a single run's scenario is built
        raise ParameterError("campaign.grid", f"{size} runs (the grid's value counts x {len(seeds)} seeds) are "
                             f"beyond the limit {lim.max_runs} ({lim.where('max_runs')})")
    grid = []
    for key, values in grid_in.items():
        key = str(key)
        where = f"campaign.grid.{key}"
        if key == "seed":
            raise ParameterError(where, "not a grid key (the seed comes from 'seeds:')")
        check_setting(key, where)
        if not isinstance(values, list) or not values:
            raise ParameterError(where, f"must be a non-empty list of values, got {values!r}")
        cells = [cell(v) for v in values]
        if len(set(cells)) != len(cells):
            raise ParameterError(where, f"lists a value twice: {values}")
        for v in values:               # each value alone on the base scenario: names the culprit
            check_scenario(apply_dotted(scenario, key, v), f"{where} = {cell(v)}")
        grid.append((key, tuple(values)))
    return CampaignSpec(name=name, mission=mission, mission_source=mission_source, scenario=scenario,
                        scenario_source=scenario_source, mode=mode, grid=tuple(grid),
                        seeds=seeds, bars=_bars(data.get("bars")))


def load_campaign(path: str | Path) -> CampaignSpec:
    """Read and validate a campaign YAML file (mission and scenario files are looked up as
    given, then beside the campaign file)."""
    p = Path(path)
    return parse_campaign(load_yaml(p, "campaign"), p.parent)


def expand(spec: CampaignSpec) -> list[Run]:
    """Every run of the campaign: the product of the grid's values (first key slowest), each
    with every seed; every run's applied scenario is parsed before it is returned."""
    runs: list[Run] = []
    keys = spec.keys
    for values in itertools.product(*(v for _, v in spec.grid)):
        mapping = spec.scenario
        for k, v in zip(keys, values):
            mapping = apply_dotted(mapping, k, v)
        label = " ".join(f"{k}={cell(v)}" for k, v in zip(keys, values))
        for seed in spec.seeds:
            m = apply_dotted(mapping, "seed", seed)
            check_scenario(m, f"campaign.grid ({label} seed={seed})")
            runs.append(Run(len(runs), tuple(values), seed, m))
    return runs
