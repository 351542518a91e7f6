"""The article's path-following indicators (Section 4.3, Table 4) and the depth figure.

Shared by the headless simulator and the bag analysis, so both report the same numbers.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["table4", "depth_indicators", "ARTICLE_TABLE4", "DEPTH_REACHED_TOLERANCE"]

#: Table 4 of the article: Girona500 at sea (control scenario II) [m].
ARTICLE_TABLE4 = {"rmse": 0.2346, "mae": 0.1525, "sd": 0.2345}

#: The mission depth counts as "first reached" once |D - D_ref| is at most this [m].
DEPTH_REACHED_TOLERANCE = 0.1


def table4(e: np.ndarray) -> dict[str, float]:
    """RMSE, MAE and SD (population standard deviation) of the cross-track error e(t).

    >>> r = table4(np.array([0.1, -0.1, 0.1, -0.1]))
    >>> round(r["rmse"], 6), round(r["mae"], 6), round(r["sd"], 6), r["samples"]
    (0.1, 0.1, 0.1, 4)

    ``max_abs`` is the largest |e|. An empty input gives NaN figures and ``samples`` 0;
    non-finite samples are an error (they would silently poison the figures).
    """
    e = np.asarray(e, dtype=float).ravel()
    if e.size == 0:
        nan = math.nan
        return {"rmse": nan, "mae": nan, "sd": nan, "max_abs": nan, "samples": 0}
    if not np.all(np.isfinite(e)):
        raise ValueError(f"cross-track error has {int(np.sum(~np.isfinite(e)))} non-finite samples")
    return {
        "rmse": float(np.sqrt(np.mean(e * e))),
        "mae": float(np.mean(np.abs(e))),
        "sd": float(np.std(e)),   # population SD (ddof = 0), as the article's Table 4
        "max_abs": float(np.max(np.abs(e))),
        "samples": int(e.size),
    }


def depth_indicators(t: np.ndarray, depth_error: np.ndarray,
                     tolerance: float = DEPTH_REACHED_TOLERANCE) -> dict[str, float | bool | None]:
    """Depth holding: RMS of D - D_ref from the first instant |D - D_ref| <= ``tolerance``.

    Returns ``depth_rmse`` (NaN when the depth was never reached), ``depth_reached`` and
    ``depth_reached_at`` (time of first reaching), and ``depth_error_mean`` over the same
    samples (the steady offset, e.g. the paper mode's (B - W)/K_P).

    >>> d = depth_indicators(np.array([0., 1., 2., 3.]), np.array([-1.0, -0.05, 0.1, -0.1]))
    >>> d["depth_reached_at"], round(d["depth_rmse"], 4)
    (1.0, 0.0866)
    """
    t = np.asarray(t, dtype=float).ravel()
    err = np.asarray(depth_error, dtype=float).ravel()
    hit = np.nonzero(np.abs(err) <= tolerance)[0]
    if hit.size == 0:
        return {"depth_rmse": math.nan, "depth_reached": False, "depth_reached_at": None,
                "depth_error_mean": float(np.mean(err)) if err.size else math.nan}
    tail = err[hit[0]:]
    return {"depth_rmse": float(np.sqrt(np.mean(tail * tail))), "depth_reached": True,
            "depth_reached_at": float(t[hit[0]]), "depth_error_mean": float(np.mean(tail))}
