"""``make bench``: every performance and accuracy figure the spec and the issues name.

One module per area (``bench/<area>.py``), each with ``figures() -> list[Figure]``
(:mod:`.figure`); :mod:`.run` runs them all, prints one table and writes
``build/bench.json``. Domain modules keep no benchmark code, and nothing outside this
package imports it. The figures come from the run itself, never from a file.
"""
from .figure import Bar, Figure, percentile

__all__ = ["Bar", "Figure", "percentile"]
