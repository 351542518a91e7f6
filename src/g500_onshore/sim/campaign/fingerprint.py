"""What a campaign's results depend on, kept in ``campaign.json`` so that a rerun into the same
``--out`` resumes only the same campaign (issue 22).

The fingerprint holds, each under its own name (so that a mismatch can say what differs):

* ``version``: the product's version (``g500_onshore.__version__``);
* ``scenario``: the base scenario's content (the mapping read from its file, but its mode)
  and ``scenario_source`` (its name or file, for the message);
* ``mission``: the mission's content (as a mission file would hold it);
* ``mode`` (the campaign's, else the scenario's), ``grid`` (keys and values in file order), ``seeds``, ``bars``;
* ``config``: the SHA-256 of every file of ``config/`` a run reads: ``vehicle.yaml`` and its
  coefficients file (the controller's model and the default plant), ``controller.yaml``
  (gains, modes), ``bridge.yaml`` (filter, arbiter), and every plant coefficients file the
  runs name (``plant.coefficients``: ``current``, ``previous`` or a file such as
  ``config/plants/perturbed_1.yaml``).

Contents are compared by a SHA-256 of their canonical JSON, so that reformatting a YAML file
(comments, key order in a mapping) does not count, a changed value does.
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any, Mapping

from ... import __version__
from ...params import CONFIG_DIR, load_yaml, mission_to_mapping
from ...params.scenario import PLANT_COEFFICIENTS
from ...params.core import config_path
from .grid import CampaignSpec

__all__ = ["fingerprint", "differences", "config_files", "plant_names"]


def _digest(obj: Any) -> str:
    text = json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def _file_digest(path: Path) -> str:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    except OSError:
        return "unreadable"


def _label(path: Path) -> str:
    """``config/vehicle.yaml`` for a file of the project's config/, else the path as given."""
    try:
        return "config/" + path.resolve().relative_to(CONFIG_DIR.resolve()).as_posix()
    except ValueError:
        return str(path)


def plant_names(spec: CampaignSpec) -> set[str]:
    """Every ``plant.coefficients`` a run of ``spec`` flies: the base scenario's (``current``
    when absent) and the grid's values of ``plant.coefficients`` (or of ``plant``, a mapping)."""
    base = spec.scenario.get("plant") if isinstance(spec.scenario.get("plant"), Mapping) else {}
    names = {str(base.get("coefficients", "current")).strip()}
    for key, values in spec.grid:
        for v in values:
            if key == "plant.coefficients":
                names.add(str(v).strip())
            elif key == "plant" and isinstance(v, Mapping):
                names.add(str(v.get("coefficients", "current")).strip())
    return names


def config_files(spec: CampaignSpec) -> list[Path]:
    """Every configuration file a run of the campaign reads (see the module text)."""
    files = [CONFIG_DIR / "vehicle.yaml", CONFIG_DIR / "controller.yaml", CONFIG_DIR / "bridge.yaml"]
    try:
        cname = load_yaml(files[0], "vehicle").get("coefficients")
    except Exception:  # noqa: BLE001 - a broken vehicle.yaml is reported by its loader, not here
        cname = None
    if isinstance(cname, (str, os.PathLike)) and str(cname):
        cp = Path(cname)
        files.append(cp if cp.is_absolute() or cp.is_file() else files[0].parent / cp)
    for s in sorted(plant_names(spec)):
        files.append(config_path(PLANT_COEFFICIENTS.get(s, s)))
    out: list[Path] = []
    seen: set[str] = set()
    for f in files:
        key = str(Path(f).resolve())
        if key not in seen:
            seen.add(key)
            out.append(Path(f))
    return out


def fingerprint(spec: CampaignSpec) -> dict[str, Any]:
    """The campaign's fingerprint (plain JSON data; see the module text)."""
    return {
        "version": __version__,
        "scenario_source": spec.scenario_source,
        "scenario": _digest({k: v for k, v in spec.scenario.items() if k != "mode"}),
        "mission_source": spec.mission_source or "default",
        "mission": _digest(mission_to_mapping(spec.mission)),
        "mode": spec.scenario.get("mode"),          # the campaign's, else the base scenario's
        "grid": [[k, list(v)] for k, v in spec.grid],
        "seeds": list(spec.seeds),
        "bars": {k: v for k, v in spec.bars},
        "config": {_label(f): _file_digest(f) for f in config_files(spec)},
    }


def _short(value: Any, limit: int = 60) -> str:
    text = value if isinstance(value, str) else json.dumps(value, separators=(",", ":"))
    return text if len(text) <= limit else text[:limit - 3] + "..."


def differences(old: Mapping[str, Any], new: Mapping[str, Any]) -> list[str]:
    """What differs between two fingerprints, one short phrase each (``[]``: the same
    campaign). The sources (scenario and mission names) are named only beside their content."""
    out: list[str] = []
    for key in ("version", "scenario", "mission", "mode", "grid", "seeds", "bars"):
        if old.get(key) == new.get(key):
            continue
        if key in ("scenario", "mission"):
            src = f"{key}_source"
            a, b = old.get(src), new.get(src)
            out.append(f"{key} {_short(a)} -> {_short(b)}" if a != b else f"{key} content of {b}")
        else:
            out.append(f"{key} {_short(old.get(key))} -> {_short(new.get(key))}")
    oc, nc = old.get("config") or {}, new.get("config") or {}
    changed = sorted(k for k in set(oc) | set(nc) if oc.get(k) != nc.get(k))
    if changed:
        out.append("configuration " + ", ".join(changed))
    return out
