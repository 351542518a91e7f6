"""config/onshore.rviz names only topics that the bridge or COLA2 publish (issue 13)."""
from __future__ import annotations

from pathlib import Path

import yaml

from g500_onshore.ros.rviz import RVIZ_CONFIG, config_topics

TOPICS = yaml.safe_load((Path(RVIZ_CONFIG).parent / "topics.yaml").read_text())


def test_config_topics_are_ours_or_cola2s() -> None:
    named = config_topics()
    assert named, "the config subscribes something"
    known = set(TOPICS.values())
    unknown = [t for t in named if t not in known]
    assert not unknown, f"topics in onshore.rviz that neither the bridge nor COLA2 publish: {unknown}"
    for key in ("odometry", "markers", "track", "path", "navigator_odometry"):
        assert TOPICS[key] in named, key


def test_fixed_frame_is_world_ned() -> None:
    data = yaml.safe_load(Path(RVIZ_CONFIG).read_text())
    assert data["Visualization Manager"]["Global Options"]["Fixed Frame"] == "world_ned"


def test_config_topics_finds_nested_keys(tmp_path: Path) -> None:
    f = tmp_path / "x.rviz"
    f.write_text("A: {Displays: [{Topic: /a}, {Marker Topic: /b, Sub: [{Topic: /c}]}]}\n")
    assert config_topics(f) == ["/a", "/b", "/c"]
