"""Make the shared campaign helpers (``campaign_fixtures.py``, and ``trials/trial_fixtures.py``) importable from the tests here."""
import sys
from pathlib import Path

_HERE = str(Path(__file__).resolve().parent)
_TRIALS = str(Path(__file__).resolve().parents[2] / "trials")   # trial_fixtures.py (synthetic bags)
for _p in (_HERE, _TRIALS):
    if _p not in sys.path:
        sys.path.insert(0, _p)

from campaign_fixtures import campaign_file  # noqa: E402,F401  (a fixture)
