"""The synthetic-bag helpers of ``test/unit/trials/trial_fixtures.py`` are used here too."""
import sys
from pathlib import Path

_TRIALS = str(Path(__file__).resolve().parent.parent / "trials")
if _TRIALS not in sys.path:
    sys.path.insert(0, _TRIALS)
