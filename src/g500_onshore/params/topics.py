"""ROS topic names (SPEC section 3; ``config/topics.yaml``): one loader for the nodes
(``ros/params.py``, the ``~topics`` launch parameters) and the bag reader and writer."""
from __future__ import annotations

import os
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any, Mapping

from .core import CONFIG_DIR, ParameterError, apply_overrides, check_keys, load_yaml, mapping

__all__ = ["Topics", "OPTIONAL_TOPICS", "parse_topics", "load_topics"]

#: Topics that may be switched off with an empty name (e.g. no safety supervisor).
OPTIONAL_TOPICS = frozenset({"safety_status"})


@dataclass(frozen=True)
class Topics:
    """Topic names of ``config/topics.yaml`` (SPEC section 3); see that file for types."""

    navigation: str
    thruster_setpoints: str
    joy: str
    safety_status: str
    ground_truth: str
    mission_progress: str
    cross_track_error: str
    desired_yaw: str
    path: str
    mission: str
    odometry: str
    markers: str
    track: str
    tf: str
    navigator_odometry: str
    # the COLA2 vehicle side (SPEC 12): topics, then the Trigger services
    body_force_req: str = "/girona500/controller/body_force_req"
    merged_body_force_req: str = "/girona500/controller/merged_body_force_req"
    teleoperation_ack: str = "/girona500/teleoperation/ack"
    teleoperation_answer: str = "/girona500/input_to_teleoperation/ack"
    captain_status: str = "/girona500/captain/captain_status"
    enable_thrusters: str = "/girona500/controller/enable_thrusters"
    disable_thrusters: str = "/girona500/controller/disable_thrusters"
    enable_external_mission: str = "/girona500/captain/enable_external_mission"
    disable_external_mission: str = "/girona500/captain/disable_external_mission"

    def as_dict(self) -> dict[str, str]:
        return asdict(self)


def parse_topics(data: Mapping[str, Any]) -> Topics:
    """Check a topics mapping: every key of :class:`Topics`, each a topic name (an empty
    name only for :data:`OPTIONAL_TOPICS`)."""
    data = mapping("topics", data)
    names = [f.name for f in fields(Topics)]
    check_keys("topics", data, names, what="topic key")
    kw: dict[str, str] = {}
    for k in names:
        if k not in data:
            raise ParameterError(f"topics.{k}", "missing")
        v = data[k]
        if k in OPTIONAL_TOPICS and v in ("", None):
            kw[k] = ""
            continue
        if not isinstance(v, str) or not v.strip():
            raise ParameterError(f"topics.{k}", f"must be a non-empty topic name, got {v!r}")
        kw[k] = v.strip()
    return Topics(**kw)


def load_topics(path: str | os.PathLike[str] | None = None,
                overrides: Mapping[str, Any] | None = None) -> Topics:
    """``config/topics.yaml``; a ``path`` (a topics file) replaces the names it gives, and
    ``overrides`` (``{"joy": "/my/joy"}``) the names they give."""
    data = load_yaml(CONFIG_DIR / "topics.yaml", "topics")
    if path is not None:
        data = apply_overrides(data, load_yaml(Path(path), "topics"), "topics")
    return parse_topics(apply_overrides(data, overrides, "topics"))
