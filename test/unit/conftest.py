"""test/unit/ holds no ROS graph tests: ``make test`` runs the ROS part (``-m rostest``) from
``test/`` without ``test/unit/``, so a rostest-marked test here would run in neither part."""
from __future__ import annotations

from pathlib import Path

import pytest

_UNIT = Path(__file__).resolve().parent


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    misplaced = [it.nodeid for it in items
                 if it.get_closest_marker("rostest") and _UNIT in Path(str(it.path)).resolve().parents]
    if misplaced:
        raise pytest.UsageError(f"rostest-marked tests belong in test/, not test/unit/: {', '.join(misplaced)}")
