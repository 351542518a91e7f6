"""trials/bagio/series.py: the columns of decoded records."""
from __future__ import annotations

from g500_onshore.records import Progress
from g500_onshore.trials.bagio.series import ProgressSeries, label_values


def test_label_values_are_progress_labels_record_by_record() -> None:
    records = [
        {"t": 0.0, "source": "autonomy", "mission_state": "running", "phase": "tracking"},
        {"t": 0.1, "source": "joystick", "mission_state": "paused", "phase": "tracking"},
        {"t": 0.2, "mode": "autonomy", "phase": "turning"},            # before Progress existed
        {"t": 0.3, "mode": "done", "phase": "done"},
        {"t": 0.4, "source": "nobody", "phase": "flying"},            # unknown values
        {"t": 0.5, "source": ["not", "hashable"], "mission_state": {"x": 1}},
        {"t": 0.6},
    ] * 3
    source, state = label_values(records)
    want = [Progress.labels(r) for r in records]
    assert source == [s.value for s, _, _ in want]
    assert state == [m.value for _, m, _ in want]
    series = ProgressSeries.from_records([r["t"] for r in records], records)
    assert list(series.source) == source and list(series.mission_state) == state
