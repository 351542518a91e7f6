"""One JSON convention for every file and stream the product writes.

JSON has no NaN or infinity: a figure that could not be computed (no samples, never
reached) is written as ``null``. Tuples become lists, numpy scalars and arrays plain Python.
"""
from __future__ import annotations

import math
from typing import Any, Mapping

__all__ = ["json_safe"]


def json_safe(x: Any) -> Any:
    """A copy of ``x`` that ``json.dumps(..., allow_nan=False)`` accepts.

    >>> json_safe({"rmse": float("nan"), "wp": (1.0, 2), "ok": True})
    {'rmse': None, 'wp': [1.0, 2], 'ok': True}
    """
    if x is None or isinstance(x, (bool, int, str)):
        return x
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, Mapping):
        return {str(k): json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    if hasattr(x, "tolist"):          # numpy arrays and scalars
        return json_safe(x.tolist())
    if hasattr(x, "item"):
        return json_safe(x.item())
    return str(x)
