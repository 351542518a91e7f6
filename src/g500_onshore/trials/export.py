"""``g500 analyse BAG --export csv|mat``: a trial's time series for MATLAB, pandas or a spreadsheet.

Three streams at their own rates, times ``t`` in seconds from the bag's first navigation message
(``bag_time`` is the absolute bag time). Columns (CSV header ``name [unit]``; the ``.mat`` file
holds one variable per column, ``<prefix>_<name>``, as column vectors):

``navigation.csv`` / ``nav_*`` (one row per NavSts of the navigation topic)
    ``t`` [s], ``bag_time`` [s], ``stamp`` [s] (header.stamp), ``north`` ``east`` ``depth`` [m],
    ``yaw`` [rad], ``u`` ``v`` ``w`` [m/s], ``r`` [rad/s], ``altitude`` [m], ``latitude``
    ``longitude`` [deg] (from north/east about the bag's ``NavSts.origin`` with
    :mod:`g500_onshore.geodesy`; empty / NaN where the origin is unknown), ``target_north``
    ``target_east`` ``target_depth`` [m] (the active waypoint), ``desired_yaw`` [rad] (psi_d,
    Eq. 13), ``cross_track_error`` [m] (Eq. 16, positive on the right), ``yaw_error`` [rad],
    ``depth_error`` [m] (depth - target depth), ``counted`` [1/0] (in the Table 4 indicators),
    ``source`` (who drove: autonomy,
    teleoperation, ...; CSV only, ``nav_source`` a cell array of strings in ``.mat``)
``ground_truth.csv`` / ``truth_*`` (simulator bags only: the true state)
    ``t`` ``bag_time`` [s], ``north`` ``east`` ``depth`` [m], ``yaw`` [rad], ``latitude``
    ``longitude`` [deg], ``cross_track_error`` [m], ``counted`` [1/0]
``setpoints.csv`` / ``setpoints_*`` (the thruster setpoints on the bag's setpoints topic)
    ``t`` ``bag_time`` [s], one column per thruster in ``config/vehicle.yaml``'s order
    (``surge_port`` ... ``sway``) [-1..1]; ``frame_id`` (CSV only)

The ``.mat`` file (``trial.mat``, MATLAB 5 format via ``scipy.io.savemat``) also holds
``origin`` [lat lon] deg (NaN when unknown), ``bag`` (the bag's path), ``thruster_names`` and
``units``, a struct mapping every variable name to its unit.
"""
from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .. import geodesy
from .bagio import TrialData

__all__ = ["EXPORT_FORMATS", "export_trial", "bag_origin", "series_tables"]

EXPORT_FORMATS = ("csv", "mat")
#: One stream: (file stem / mat prefix, [(name, unit, values, printf format)]).
Column = tuple[str, str, np.ndarray, str]


def bag_origin(data: TrialData) -> tuple[float, float] | None:
    """The NED origin of the bag's navigation (the first known ``NavSts.origin``), or None."""
    nav = data.navigation
    lat, lon = nav.origin_latitude, nav.origin_longitude
    if lat is None or lon is None:
        return None
    for a, b in zip(lat, lon):
        if geodesy.origin_known(float(a), float(b)):
            return (float(a), float(b))
    return None


def _latlon(north: np.ndarray, east: np.ndarray, olat: np.ndarray | None, olon: np.ndarray | None,
            fallback: tuple[float, float] | None) -> tuple[np.ndarray, np.ndarray]:
    """Per-sample lat/lon about each sample's own origin (a navigator reset moves it); where a
    sample's origin is unknown (0, 0: COLA2's invalid mark) about ``fallback``; NaN where
    neither is known."""
    n = north.shape[0]
    lat, lon = np.full(n, np.nan), np.full(n, np.nan)
    if olat is None or olon is None:
        olat = np.full(n, fallback[0] if fallback else np.nan)
        olon = np.full(n, fallback[1] if fallback else np.nan)
    pairs = np.stack([olat, olon], axis=1).astype(float)
    if fallback is not None:
        known = np.zeros(n, dtype=bool)
        for o in np.unique(pairs[np.all(np.isfinite(pairs), axis=1)], axis=0):
            if geodesy.origin_known(float(o[0]), float(o[1])):
                known |= (pairs[:, 0] == o[0]) & (pairs[:, 1] == o[1])
        pairs[~known] = fallback
    ok_pos = np.isfinite(north) & np.isfinite(east)
    for o in np.unique(pairs[np.all(np.isfinite(pairs), axis=1)], axis=0):
        if not geodesy.origin_known(float(o[0]), float(o[1])):
            continue
        m = ok_pos & (pairs[:, 0] == o[0]) & (pairs[:, 1] == o[1])
        if m.any():
            lat[m], lon[m] = geodesy.ned_to_latlon(north[m], east[m], (float(o[0]), float(o[1])))
    return lat, lon


def series_tables(result: dict[str, Any], data: TrialData, thruster_names: Sequence[str],
                  origin: tuple[float, float] | None = None) -> list[tuple[str, list[Column]]]:
    """The exported streams of an analysed trial (:func:`~.analysis.analyse_trial`'s result);
    ``origin`` (lat, lon) [deg]: the NED origin where the bag's own ``NavSts.origin`` is unknown."""
    s = result["series"]
    t0 = float(result["t0_abs"])
    nav = data.navigation
    origin = bag_origin(data) or origin
    lat, lon = _latlon(nav.north, nav.east, nav.origin_latitude, nav.origin_longitude, origin)
    ref = np.asarray(s["ref"], dtype=float).reshape(-1, 3)
    f_t, f_m, f_a, f_d = "%.6f", "%.4f", "%.6f", "%.9f"
    navc: list[Column] = [
        ("t", "s", s["t"], f_t), ("bag_time", "s", nav.t, f_t), ("stamp", "s", nav.stamp, f_t),
        ("north", "m", nav.north, f_m), ("east", "m", nav.east, f_m), ("depth", "m", nav.depth, f_m),
        ("yaw", "rad", nav.yaw, f_a), ("u", "m/s", nav.u, f_a), ("v", "m/s", nav.v, f_a), ("w", "m/s", nav.w, f_a),
        ("r", "rad/s", nav.r, f_a), ("altitude", "m", nav.altitude, f_m),
        ("latitude", "deg", lat, f_d), ("longitude", "deg", lon, f_d),
        ("target_north", "m", ref[:, 0], f_m), ("target_east", "m", ref[:, 1], f_m),
        ("target_depth", "m", ref[:, 2], f_m), ("desired_yaw", "rad", s["psi_d"], f_a),
        ("cross_track_error", "m", s["e"], f_m), ("yaw_error", "rad", s["yaw_err"], f_a),
        ("depth_error", "m", nav.depth - ref[:, 2], f_m),
        ("counted", "1/0", np.asarray(s["counted"], dtype=float), "%d"),
        ("source", "", np.asarray(s["source"], dtype=object), "%s"),
    ]
    out: list[tuple[str, list[Column]]] = [("navigation", navc)]
    tr = s.get("truth")
    gt = data.ground_truth
    if tr is not None and gt is not None:
        glat, glon = _latlon(gt.north, gt.east, gt.origin_latitude, gt.origin_longitude, origin)
        out.append(("ground_truth", [
            ("t", "s", tr["t"], f_t), ("bag_time", "s", gt.t, f_t), ("north", "m", gt.north, f_m),
            ("east", "m", gt.east, f_m), ("depth", "m", gt.depth, f_m), ("yaw", "rad", gt.yaw, f_a),
            ("latitude", "deg", glat, f_d), ("longitude", "deg", glon, f_d),
            ("cross_track_error", "m", tr["e"], f_m), ("counted", "1/0", np.asarray(tr["counted"], dtype=float), "%d"),
        ]))
    sp = data.setpoints
    if sp is not None and len(sp):
        vals = np.asarray(sp.values, dtype=float).reshape(len(sp), -1)
        names = list(thruster_names) + [f"thruster_{i + 1}" for i in range(len(thruster_names), vals.shape[1])]
        cols: list[Column] = [("t", "s", sp.t - t0, f_t), ("bag_time", "s", sp.t, f_t)]
        cols += [(names[i], "-1..1", vals[:, i], "%.6f") for i in range(vals.shape[1])]
        cols.append(("frame_id", "", np.asarray(sp.frame_id, dtype=object), "%s"))
        out.append(("setpoints", cols))
    return out


def _cell(v: Any, fmt: str) -> str:
    if fmt == "%s":
        return "" if v is None else str(v)
    x = float(v)
    if not np.isfinite(x):
        return ""
    return fmt % (int(round(x)) if fmt == "%d" else x)


def _write_csv(path: Path, cols: list[Column]) -> None:
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow([f"{n} [{u}]" if u else n for n, u, _, _ in cols])
        arrays = [(np.asarray(a), f) for _, _, a, f in cols]
        for i in range(arrays[0][0].shape[0]):
            w.writerow([_cell(a[i], f) for a, f in arrays])


def _write_mat(path: Path, tables: list[tuple[str, list[Column]]], data: TrialData,
               thruster_names: Sequence[str]) -> None:
    from scipy.io import savemat

    prefix = {"navigation": "nav", "ground_truth": "truth", "setpoints": "setpoints"}
    mdict: dict[str, Any] = {}
    units: dict[str, str] = {}
    for stem, cols in tables:
        for n, u, a, f in cols:
            key = f"{prefix[stem]}_{n}"
            if f == "%s":
                mdict[key] = np.array([str(x) for x in a], dtype=object).reshape(-1, 1)
            else:
                mdict[key] = np.asarray(a, dtype=float).reshape(-1, 1)
            units[key] = u
    origin = bag_origin(data) or origin
    mdict["origin"] = np.array([[origin[0], origin[1]]]) if origin else np.full((1, 2), np.nan)
    units["origin"] = "deg"
    mdict["bag"] = str(data.path)
    mdict["thruster_names"] = np.array(list(thruster_names), dtype=object).reshape(1, -1)
    mdict["units"] = units
    savemat(str(path), mdict, do_compression=True, oned_as="column")


def export_trial(result: dict[str, Any], data: TrialData, fmt: str, out_dir: str | os.PathLike[str],
                 thruster_names: Sequence[str] | None = None,
                 origin: tuple[float, float] | None = None) -> list[Path]:
    """Write the time series of an analysed trial as CSV files or one ``.mat`` file in
    ``out_dir`` (created); returns the paths written. ``origin``: see :func:`series_tables`."""
    if fmt not in EXPORT_FORMATS:
        raise ValueError(f"export format must be one of {', '.join(EXPORT_FORMATS)}, got {fmt!r}")
    if thruster_names is None:
        from ..params import load_vehicle

        thruster_names = load_vehicle().thrusters.names
    tables = series_tables(result, data, thruster_names, origin)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if fmt == "mat":
        p = out / "trial.mat"
        _write_mat(p, tables, data, thruster_names)
        return [p]
    paths = []
    for stem, cols in tables:
        p = out / f"{stem}.csv"
        _write_csv(p, cols)
        paths.append(p)
    return paths
