"""Make the shared campaign helpers (``campaign_fixtures.py``) importable from the tests here."""
import sys
from pathlib import Path

_HERE = str(Path(__file__).resolve().parent)
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)

from campaign_fixtures import campaign_file  # noqa: E402,F401  (a fixture)
