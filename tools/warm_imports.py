"""Import every module of the product and the test tools once (``make setup``).

uv installs the pins without compiling their bytecode (pip compiled every installed module:
half of its ~35 s). Importing is what makes Python write the bytecode of exactly the modules a
process loads, so after this no test process compiles a library module again.
"""
from __future__ import annotations

import importlib
import pkgutil
import sys

# the test tools and the engines that the product imports lazily (inside functions)
EXTRA = ("pytest", "xdist", "hypothesis", "hypothesis.strategies", "distributed", "dask.bag",
         "scipy.optimize", "scipy.integrate", "scipy.signal", "scipy.stats", "scipy.io",
         "matplotlib.pyplot", "mcap.reader", "mcap.writer", "zstandard", "numba", "pymap3d")


def main() -> int:
    import g500_onshore

    names = [m.name for m in pkgutil.walk_packages(g500_onshore.__path__, "g500_onshore.")
             if not m.name.endswith(".__main__")]          # those run a command when imported
    failed = []
    for name in (*names, *EXTRA):
        try:
            importlib.import_module(name)
        except Exception as exc:  # a module that needs what setup has not built yet: reported only
            failed.append(f"{name}: {type(exc).__name__}: {exc}")
    for line in failed:
        print(f"warm_imports: not imported: {line}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
