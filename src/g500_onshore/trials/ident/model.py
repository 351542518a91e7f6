"""The one-DOF models simulated in the fit (article Eq. 3-11 restricted to one DOF).

Per DOF the decoupled model of Eq. 3-4 and 9-11 (diagonal M and D, no Coriolis),

    m_a * y' = tau(t) + b + d_1 y + d_2 |y| y,        m_a = m - X_udot (or I_z - N_rdot),

with ``b = W - B`` in heave (the restoring term -g_3 of Eq. 8) and 0 elsewhere, simulated from
the recorded setpoints (zero-order hold, RK4 with forward sensitivities).

Nothing here imports rospy.
"""
from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from ...params import VehicleParams

class IdentificationError(ValueError):
    """The data cannot identify what was asked (no excitation, missing DOF, bad arrays)."""


@dataclass(frozen=True)
class DofSpec:
    """One degree of freedom of Eq. 2: the wrench row, the measured velocity, Table 2 names."""

    key: str            # "X", "Y", "Z", "N"
    row: int            # row of T / index of the wrench
    velocity: str       # "u", "v", "w", "r"
    linear: str         # Table 2 names
    added: str
    quadratic: str
    label: str          # human name
    unit: str           # velocity unit
    threshold: float    # wrench change [N or N m] that counts as excitation


DOFS: dict[str, DofSpec] = {
    "X": DofSpec("X", 0, "u", "X_u", "X_udot", "X_uu", "surge", "m/s", 2.0),
    "Y": DofSpec("Y", 1, "v", "Y_v", "Y_vdot", "Y_vv", "sway", "m/s", 2.0),
    "Z": DofSpec("Z", 2, "w", "Z_w", "Z_wdot", "Z_ww", "heave", "m/s", 2.0),
    "N": DofSpec("N", 3, "r", "N_r", "N_rdot", "N_rr", "yaw", "rad/s", 0.5),
}

#: se/|value| above this marks a coefficient "poorly determined".
POOR_RELATIVE_SE = 0.25
# Setpoints older than SETPOINT_TIMEOUT (COLA2's 0.3 s) are treated as stopped thrusters,
# as the vehicle's controller does (vehicle/cola2.py).


def rigid_inertia(vehicle: VehicleParams, dof: str) -> float:
    """m (Table 1) for X, Y, Z; I_z for N."""
    return float(vehicle.inertia_z if dof == "N" else vehicle.mass)


def restoring_force(vehicle: VehicleParams, dof: str) -> float:
    """The constant term b of the 1-DOF model: -g_i of Eq. 8, i.e. W - B in heave, else 0."""
    return float(vehicle.weight - vehicle.buoyancy) if dof == "Z" else 0.0


@dataclass
class DofRecord:
    """One run's data for one DOF, ready to fit.

    ``t``/``y`` the measured velocity samples (strictly increasing times); ``h`` the
    integration step; ``force`` the wrench component tau_i held over each step
    ``[t[0] + k h, t[0] + (k+1) h)``, ``k = 0 .. len(force) - 1``.
    """

    run: str
    dof: str
    t: np.ndarray
    y: np.ndarray
    h: float
    force: np.ndarray
    t_cmd: np.ndarray = field(default_factory=lambda: np.zeros(0))
    tau_cmd: np.ndarray = field(default_factory=lambda: np.zeros(0))
    setpoint_cmd: np.ndarray | None = None   # setpoint of the DOF's (first) thruster per message

    @property
    def grid(self) -> np.ndarray:
        return self.t[0] + self.h * np.arange(len(self.force) + 1)


# --------------------------------------------------------------------------- model

def _rk4(y0: float, force: Sequence[float], h: float, m: float, d1: float, d2: float,
         sens: bool) -> tuple[list[float], list[tuple[float, float, float, float]] | None]:
    """RK4 of m y' = F + d1 y + d2 |y| y over the held forces, with forward sensitivities.

    Sensitivities w.r.t. (m, d1, d2, y0) are integrated with the same RK4 stages (so they
    are the exact derivatives of the discrete solution).
    """
    im = 1.0 / m
    y = float(y0)
    ys = [y]
    if not sens:
        hh = 0.5 * h
        for F in force:
            k1 = (F + d1 * y + d2 * abs(y) * y) * im
            a = y + hh * k1
            k2 = (F + d1 * a + d2 * abs(a) * a) * im
            a = y + hh * k2
            k3 = (F + d1 * a + d2 * abs(a) * a) * im
            a = y + h * k3
            k4 = (F + d1 * a + d2 * abs(a) * a) * im
            y += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
            ys.append(y)
        return ys, None
    sm = s1 = s2 = 0.0
    s0 = 1.0
    ss = [(sm, s1, s2, s0)]
    hh = 0.5 * h
    h6 = h / 6.0

    def rhs(F: float, y: float, sm: float, s1: float, s2: float, s0: float):
        ay = abs(y)
        f = (F + d1 * y + d2 * ay * y) * im
        J = (d1 + 2.0 * d2 * ay) * im
        return f, J * sm - f * im, J * s1 + y * im, J * s2 + ay * y * im, J * s0

    for F in force:
        a = rhs(F, y, sm, s1, s2, s0)
        b = rhs(F, y + hh * a[0], sm + hh * a[1], s1 + hh * a[2], s2 + hh * a[3], s0 + hh * a[4])
        c = rhs(F, y + hh * b[0], sm + hh * b[1], s1 + hh * b[2], s2 + hh * b[3], s0 + hh * b[4])
        d = rhs(F, y + h * c[0], sm + h * c[1], s1 + h * c[2], s2 + h * c[3], s0 + h * c[4])
        y += h6 * (a[0] + 2.0 * b[0] + 2.0 * c[0] + d[0])
        sm += h6 * (a[1] + 2.0 * b[1] + 2.0 * c[1] + d[1])
        s1 += h6 * (a[2] + 2.0 * b[2] + 2.0 * c[2] + d[2])
        s2 += h6 * (a[3] + 2.0 * b[3] + 2.0 * c[3] + d[3])
        s0 += h6 * (a[4] + 2.0 * b[4] + 2.0 * c[4] + d[4])
        if not math.isfinite(y) or abs(y) > 1e6:
            y = math.copysign(1e6, y) if math.isfinite(y) else 1e6
        ys.append(y)
        ss.append((sm, s1, s2, s0))
    return ys, ss


def simulate_dof(record: DofRecord, m_a: float, d1: float, d2: float, bias: float = 0.0,
                 y0: float | None = None, times: np.ndarray | None = None) -> np.ndarray:
    """Simulated velocity of the 1-DOF model at ``times`` (default the record's samples)."""
    y_start = float(record.y[0]) if y0 is None else float(y0)
    forces = (record.force + bias).tolist()
    ys, _ = _rk4(y_start, forces, record.h, m_a, d1, d2, sens=False)
    tt = record.t if times is None else np.asarray(times, dtype=float)
    return np.interp(tt, record.grid, np.asarray(ys))


def _sim_sens(record: DofRecord, theta: tuple[float, float, float], bias: float,
              y0: float) -> tuple[np.ndarray, np.ndarray]:
    ys, ss = _rk4(y0, (record.force + bias).tolist(), record.h, *theta, sens=True)
    g = record.grid
    y = np.interp(record.t, g, np.asarray(ys))
    S = np.asarray(ss)
    J = np.column_stack([np.interp(record.t, g, S[:, k]) for k in range(4)])
    return y, J
