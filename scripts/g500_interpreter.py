"""Pick an interpreter that can import rospy, whatever python3 comes first on PATH.

The executables in this folder start with ``#!/usr/bin/env python3``. On a machine whose
first ``python3`` is not Debian's (pyenv, conda, ...), rospy cannot be imported; then
:func:`ensure` re-runs the executable with, in this order, ``$G500_PYTHON``, the project's
virtual environment (``.venv/bin/python`` beside ``scripts/``) and Debian's
``/usr/bin/python3``. Not an executable itself (no shebang): imported by the three nodes.
"""
import os
import sys

_GUARD = "G500_INTERPRETER_REEXEC"


def _importable() -> bool:
    try:
        import rospy  # noqa: F401
        import g500_onshore  # noqa: F401
    except ImportError:
        return False
    return True


def ensure() -> None:
    if _importable():
        return
    here = os.path.dirname(os.path.realpath(__file__))
    candidates = [os.environ.get("G500_PYTHON", ""),
                  os.path.join(here, os.pardir, ".venv", "bin", "python"),
                  "/usr/bin/python3"]
    current = os.path.realpath(sys.executable)
    if not os.environ.get(_GUARD):
        for c in candidates:
            if c and os.access(c, os.X_OK) and os.path.realpath(c) != current:
                os.environ[_GUARD] = "1"
                os.execv(c, [c] + sys.argv)
    sys.exit(f"{os.path.basename(sys.argv[0])}: cannot import rospy and g500_onshore with {sys.executable}; "
             "run `make setup` (it makes .venv from Debian's /usr/bin/python3) or set G500_PYTHON")
