"""Identification data: one run's measured velocities and commanded wrench, per DOF.

Which DOFs a run excites is found from the thrusters that act (surge pair common mode -> X,
surge pair differential -> N, heave pair -> Z, sway thruster -> Y): the body wrench
tau = T f (Eq. 5-6) of every recorded setpoint message is computed through COLA2's thruster
polynomials, and a DOF whose wrench component changes during the run is *excited*.

Nothing here imports rospy.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from ...params import VehicleParams
from ...vehicle.cola2 import SETPOINT_TIMEOUT
from .model import DOFS, DofRecord, IdentificationError

#: samples per integration step of a drift record (a DOF the run does not excite)
DRIFT_STEPS = 4

def excited_dofs(wrench: np.ndarray) -> list[str]:
    """DOFs whose commanded wrench component changes during a run (``wrench``: (n, 4)).

    A constant component (zero, or a constant hover thrust) carries no dynamic information
    and does not count.
    """
    w = np.asarray(wrench, dtype=float)
    if w.ndim != 2 or w.shape[1] != 4 or len(w) == 0:
        return []
    out = []
    for key, spec in DOFS.items():
        col = w[:, spec.row]
        if float(np.ptp(col)) >= spec.threshold:
            out.append(key)
    return out


def _hold(t_cmd: np.ndarray, tau: np.ndarray, times: np.ndarray, timeout: float) -> np.ndarray:
    """Zero-order hold of (t_cmd, tau) sampled at ``times`` (0 before the first / after timeout)."""
    idx = np.searchsorted(t_cmd, times, side="right") - 1
    valid = idx >= 0
    out = np.zeros(len(times))
    ii = np.clip(idx, 0, max(len(t_cmd) - 1, 0))
    if len(t_cmd):
        fresh = valid & ((times - t_cmd[ii]) <= timeout)
        out[fresh] = tau[ii[fresh]]
    return out


def records_from_arrays(run: str, t_nav: np.ndarray, velocities: Mapping[str, np.ndarray],
                        t_cmd: np.ndarray, wrench: np.ndarray, dofs: Iterable[str] | None = None,
                        h: float | None = None, timeout: float = SETPOINT_TIMEOUT,
                        setpoints: np.ndarray | None = None, T: np.ndarray | None = None,
                        drift: bool = True) -> list[DofRecord]:
    """Build the :class:`DofRecord` of each excited DOF of one run.

    ``velocities`` maps ``"u", "v", "w", "r"`` (and ``"yaw"``, the heading [rad]) to arrays
    aligned with ``t_nav``; ``wrench`` is (len(t_cmd), 4), tau = T f of each setpoint message.
    Non-finite samples are dropped. ``drift``: also a record (``excited=False``) of each
    horizontal DOF (surge, sway) that the run does not excite: the vehicle drifts there with
    the current, which the fit estimates.
    """
    t_nav = np.asarray(t_nav, dtype=float)
    t_cmd = np.asarray(t_cmd, dtype=float)
    wrench = np.asarray(wrench, dtype=float)
    if wrench.shape != (len(t_cmd), 4):
        raise IdentificationError(f"{run}: wrench must be ({len(t_cmd)}, 4), got {wrench.shape}")
    sp = None if setpoints is None else np.asarray(setpoints, dtype=float).reshape(len(t_cmd), -1)
    if len(t_cmd) and np.any(np.diff(t_cmd) < 0):
        order = np.argsort(t_cmd, kind="stable")
        t_cmd, wrench = t_cmd[order], wrench[order]
        sp = None if sp is None else sp[order]
    keys = list(dofs) if dofs is not None else excited_dofs(wrench)
    extra = [k for k in ("X", "Y") if k not in keys and DOFS[k].velocity in velocities] if drift else []
    yaw_t, yaw_v = _unwrapped(t_nav, velocities.get("yaw"))
    out: list[DofRecord] = []
    for key in keys + extra:
        spec = DOFS[key]
        excited = key in keys
        y = np.asarray(velocities.get(spec.velocity, np.full(len(t_nav), np.nan)), dtype=float)
        ok = np.isfinite(t_nav) & np.isfinite(y)
        t, yy = t_nav[ok], y[ok]
        if len(t) > 1:
            order = np.argsort(t, kind="stable")
            t, yy = t[order], yy[order]
            keep = np.concatenate(([True], np.diff(t) > 1e-9))
            t, yy = t[keep], yy[keep]
        if len(t) < 20:
            if not excited:
                continue
            raise IdentificationError(f"{run}: too few {spec.velocity} samples ({len(t)}) to identify "
                                      f"{spec.label}")
        step = float(h) if h is not None else float(min(0.05, np.median(np.diff(t))))
        if not excited:
            # no thrust in this DOF: the drift follows the current's slow projection, which
            # RK4 at DRIFT_STEPS samples per step integrates far inside the noise
            step *= DRIFT_STEPS
        n = int(math.ceil((t[-1] - t[0]) / step - 1e-9))
        mids = t[0] + step * (np.arange(n) + 0.5)
        force = _hold(t_cmd, wrench[:, spec.row], mids, timeout)
        spc = None
        if sp is not None and T is not None:
            cols = np.flatnonzero(np.abs(np.asarray(T)[spec.row]) > 0)
            if len(cols):
                spc = sp[:, cols[0]]
        yaw = np.interp(mids, yaw_t, yaw_v) if len(yaw_t) else None
        out.append(DofRecord(run, key, t, yy, step, force, t_cmd, wrench[:, spec.row], spc, yaw, excited))
    return out


def _unwrapped(t_nav: np.ndarray, yaw: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """The finite heading samples, time-ordered and unwrapped (for interpolation)."""
    if yaw is None:
        return np.zeros(0), np.zeros(0)
    y = np.asarray(yaw, dtype=float)
    ok = np.isfinite(t_nav) & np.isfinite(y)
    t, y = t_nav[ok], y[ok]
    order = np.argsort(t, kind="stable")
    return t[order], np.unwrap(y[order])


def _trial_arrays(trial: Any) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray, np.ndarray]:
    """(t_nav, velocities, t_cmd, setpoints (n, 5)) from a ``bags.read_trial`` TrialData."""
    nav = getattr(trial, "navigation", None)
    sp = getattr(trial, "setpoints", None)
    if nav is None or sp is None:
        raise IdentificationError("no navigation or no thruster setpoints recorded")

    def get(obj: Any, name: str) -> Any:
        if isinstance(obj, Mapping):
            return obj.get(name)
        return getattr(obj, name, None)

    def times(obj: Any) -> np.ndarray:
        st = get(obj, "stamp")
        t = get(obj, "t")
        a = np.asarray(st if st is not None and len(st) else t, dtype=float)
        return a

    t_nav = times(nav)
    vel = {k: np.asarray(get(nav, k), dtype=float) for k in ("u", "v", "w", "r", "yaw") if get(nav, k) is not None}
    t_cmd = times(sp)
    values = get(sp, "values")
    if values is None:
        values = get(sp, "setpoints")
    values = np.asarray(values, dtype=float).reshape(len(t_cmd), -1) if len(t_cmd) else np.zeros((0, 5))
    return t_nav, vel, t_cmd, values


def load_bag_records(path: str | Path, vehicle: VehicleParams, thrusters: Any = None, recover: bool = False
                     ) -> tuple[list[DofRecord], list[str], str]:
    """Read one identification bag: its excited DOFs, their records and a note (empty when
    none). ``recover``: a truncated bag gives what was written before the cut."""
    from ..bagio import read_trial
    from ...vehicle.thrusters import ThrusterModel

    tm = thrusters if thrusters is not None else ThrusterModel(vehicle.thrusters)
    trial = read_trial(str(path), progress=False, recover=recover)
    name = Path(path).stem
    cut = (f"{name}: only the part before the damage is used: {trial.warnings[-1]}"
           if trial.recovered and trial.warnings else "")
    try:
        t_nav, vel, t_cmd, values = _trial_arrays(trial)
    except IdentificationError as exc:
        raise IdentificationError(f"{name}: {exc}") from None
    if len(t_cmd) == 0:
        return [], [], "; ".join(x for x in (cut, f"{name}: no thruster setpoints recorded") if x)
    if values.shape[1] != tm.T.shape[1]:
        raise IdentificationError(f"{name}: setpoints have {values.shape[1]} values, "
                                  f"the vehicle has {tm.T.shape[1]} thrusters")
    good = np.all(np.isfinite(values), axis=1)
    t_cmd, values = t_cmd[good], values[good]
    wrench = tm.setpoint_to_force(values) @ tm.T.T
    dofs = excited_dofs(wrench)
    if not dofs:
        return [], [], "; ".join(x for x in (cut, f"{name}: no usable excitation (the thruster setpoints never "
                                                  f"change the wrench by more than the threshold)") if x)
    recs = records_from_arrays(name, t_nav, vel, t_cmd, wrench, dofs, setpoints=values, T=tm.T)
    return recs, dofs, cut


def records_from_samples(run: str, nav: Sequence[Any], commands: Sequence[Any], thrusters: Any,
                         dofs: Iterable[str] | None = None, drift: bool = True) -> list[DofRecord]:
    """Records of one run from ``samples.NavSample`` and ``samples.Command`` lists (in memory)."""
    t_nav = np.array([s.stamp for s in nav], dtype=float)
    vel = {k: np.array([getattr(s, k) for s in nav], dtype=float) for k in ("u", "v", "w", "r", "yaw")}
    t_cmd = np.array([c.stamp for c in commands], dtype=float)
    values = np.array([c.setpoints for c in commands], dtype=float).reshape(len(t_cmd), -1)
    wrench = thrusters.setpoint_to_force(values) @ thrusters.T.T if len(t_cmd) else np.zeros((0, 4))
    return records_from_arrays(run, t_nav, vel, t_cmd, wrench, dofs, setpoints=values, T=thrusters.T,
                               drift=drift)
