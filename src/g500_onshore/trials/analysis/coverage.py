"""Coverage completeness of a trial: how much of the coverage rectangle the sensor covered
(the share of a 0.25 m grid over the rectangle within R_AUV of the track; Sec. 3.3)."""
from __future__ import annotations

import numpy as np

from ...params import CoverageSpec

__all__ = ["coverage_rectangle", "coverage_completeness", "GRID"]

GRID = 0.25                 # m: coverage grid


def coverage_rectangle(spec: CoverageSpec) -> np.ndarray:
    """The four (N, E) corners of the coverage rectangle as an array (``gnc.coverage``)."""
    from ...gnc.coverage import coverage_rectangle as corners

    return np.array(corners(spec), dtype=float)


def coverage_completeness(spec: CoverageSpec, north: np.ndarray, east: np.ndarray,
                          grid: float = GRID) -> float:
    """Percentage of the rectangle within R_AUV (horizontally) of the track points."""
    from scipy.spatial import cKDTree

    corners = coverage_rectangle(spec)
    c1 = corners[0]
    along = corners[1] - c1
    across = corners[3] - c1
    la, lw = np.linalg.norm(along), np.linalg.norm(across)
    sa = (np.arange(max(1, int(np.ceil(la / grid)))) + 0.5) * (la / max(1, int(np.ceil(la / grid))))
    sw = (np.arange(max(1, int(np.ceil(lw / grid)))) + 0.5) * (lw / max(1, int(np.ceil(lw / grid))))
    A, W = np.meshgrid(sa / la, sw / lw, indexing="ij")
    pts = c1 + A.reshape(-1, 1) * along + W.reshape(-1, 1) * across
    track = np.column_stack([north, east])
    track = track[np.all(np.isfinite(track), axis=1)]
    if track.shape[0] == 0:
        return 0.0
    dist, _ = cKDTree(track).query(pts, k=1, distance_upper_bound=spec.radius * (1 + 1e-9))
    return float(100.0 * np.mean(np.isfinite(dist)))
