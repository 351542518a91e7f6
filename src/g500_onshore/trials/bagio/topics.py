"""Topic names of the trial-bag layout (``config/topics.yaml``).

Transitional home: the configuration package takes these over (issue 15); until then the
bridge's ROS parameters import :func:`load_topics` from here.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, fields
from pathlib import Path

from ...params import CONFIG_DIR, load_yaml

__all__ = ["Topics", "load_topics"]


@dataclass(frozen=True)
class Topics:
    """Topic names of ``config/topics.yaml`` (SPEC section 3)."""

    navigation: str = "/girona500/navigator/navigation"
    thruster_setpoints: str = "/girona500/controller/thruster_setpoints"
    joy: str = "/girona500/joy"
    safety_status: str = "/girona500/safety_supervisor/status"
    ground_truth: str = "/girona500/sim/ground_truth"
    mission_progress: str = "/girona500/onshore/mission_progress"
    cross_track_error: str = "/girona500/onshore/cross_track_error"
    desired_yaw: str = "/girona500/onshore/desired_yaw"
    path: str = "/girona500/onshore/path"
    mission: str = "/girona500/onshore/mission"
    odometry: str = "/girona500/onshore/odometry"
    markers: str = "/girona500/onshore/markers"
    track: str = "/girona500/onshore/track"
    tf: str = "/tf"
    navigator_odometry: str = "/girona500/navigator/odometry"


def load_topics(path: str | os.PathLike[str] | None = None) -> Topics:
    """Read ``config/topics.yaml`` (or ``path``) into :class:`Topics`.

    Keys not in the file keep their Girona500 defaults; unknown keys or non-string values
    raise :class:`~g500_onshore.params.ParameterError` naming the key.
    """
    from ...params import ParameterError

    p = Path(path) if path is not None else CONFIG_DIR / "topics.yaml"
    data = load_yaml(p, "topics")
    names = {f.name for f in fields(Topics)}
    kw: dict[str, str] = {}
    for k, v in data.items():
        if k not in names:
            raise ParameterError(f"topics.{k}", f"unknown topic key; expected one of {', '.join(sorted(names))}")
        if not isinstance(v, str) or not v.strip():
            raise ParameterError(f"topics.{k}", f"must be a topic name string, got {v!r}")
        kw[k] = v.strip()
    return Topics(**kw)
