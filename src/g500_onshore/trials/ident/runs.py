"""The article's identification runs (Section 2.3), flown by the simulated Girona500.

Four runs, one bag each, with the COLA2 navigation (20 Hz) and thruster setpoint (10 Hz)
topics, as they would be recorded on the vehicle:

* ``ident_surge``: both surge thrusters at the same constant setpoint, steps of 0.25, 0.50,
  0.75, 1.00 forward (and 0.50, 1.00 astern), each held until the speed settles, then a
  zero-thrust coast-down (which separates added mass from damping);
* ``ident_sway``: the sway thruster at +-0.25 ... +-1.00 (right and left side, Fig. 5);
* ``ident_heave``: the heave pair downwards at -0.25 ... -1.00 (Fig. 6 shows -0.75, -1.00)
  and upwards, with zero-thrust segments in between (the vehicle is ~81 N buoyant, so it
  rises then);
* ``ident_zigzag``: a constant forward surge setpoint with a differential component switched
  from side to side at several amplitudes (the surge + yaw zig-zag of Fig. 4).

In the surge, sway and zig-zag runs the heave pair holds the constant thrust that cancels the
net buoyancy (what the depth controller would do); a constant wrench component is not an
excitation, so those runs do not count as heave runs.

Validation runs (``val_*``, :func:`validation_runs`) excite the same DOFs with other levels,
orders and durations; ``g500 identify --validate`` simulates them with the fitted model.

The runs can be flown in a constant current (each run's direction varied by the seed,
:func:`run_currents`) and with a first-order lag of the thrusters (:class:`ThrusterLag`), so
that the estimator can be checked on known truth. The vehicle starts each run drifting with
the water (at rest relative to it), as it would after waiting at the start point.

Nothing here imports rospy.
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ...params import (HydroCoefficients, NavigationNoise, ParameterError, VehicleParams,
                      load_vehicle, load_yaml)

__all__ = [
    "Segment",
    "IdentRun",
    "LEVELS",
    "REALISTIC_NOISE",
    "ident_runs",
    "hover_setpoints",
    "fly_run",
    "ThrusterLag",
    "run_currents",
    "validation_runs",
    "write_ident_data",
    "parse_noise",
]

#: The article's constant setpoint levels.
LEVELS = (0.25, 0.50, 0.75, 1.00)
#: "realistic" navigation noise: DVL 0.015 m/s, AHRS yaw 0.5 deg, gyro 0.2 deg/s, depth 0.02 m.
REALISTIC_NOISE = NavigationNoise(position=0.1, depth=0.02, yaw_deg=0.5, velocity=0.015, yaw_rate_deg=0.2)
NAV_RATE = 20.0
SETPOINT_RATE = 10.0


@dataclass(frozen=True)
class Segment:
    """Constant setpoints (5, thruster order of vehicle.yaml) held for ``duration`` [s]."""

    duration: float
    setpoints: tuple[float, ...]
    label: str = ""


@dataclass(frozen=True)
class IdentRun:
    """One identification run: its name (bag stem), the DOFs it excites, its segments."""

    name: str
    dofs: tuple[str, ...]
    segments: tuple[Segment, ...]
    #: depth [m] the run starts at: the heave run's buoyant coasts and up-steps climb ~110 m
    #: in all, so it starts deep enough to stay below the surface (which bounds the model)
    start_depth: float = 10.0

    @property
    def duration(self) -> float:
        return float(sum(s.duration for s in self.segments))


class ThrusterLag:
    """First-order lag of every thruster's force, t_th f' = f_cmd - f, integrated exactly over a
    step with f_cmd held; :meth:`step` returns the step's *mean* force (the exact impulse),
    which the model's RK4 step then holds. With one time constant for all thrusters and T
    linear, the lag acts on the wrench tau = T f exactly as on the forces, so the state is the
    wrench (4 floats). The same scheme as the simulated plant's lag (vehicle/plant.py on the
    robustness branch): this class is the one place to swap for it.

    The lag starts in equilibrium with the first command it is given.
    """

    def __init__(self, time_constant: float) -> None:
        tc = time_constant
        if isinstance(tc, bool) or not isinstance(tc, (int, float)) or not math.isfinite(tc) or tc < 0:
            raise ParameterError("thruster_time_constant", f"must be a number >= 0 [s], got {tc!r}")
        self.time_constant = float(tc)
        self.state: tuple[float, ...] | None = None
        self._dt = math.nan
        self._a = self._beta = 0.0

    def step(self, command: Sequence[float], dt: float) -> tuple[float, ...]:
        """The mean wrench over the next ``dt`` for the held ``command``; advances the state."""
        cmd = tuple(float(c) for c in command)
        if self.time_constant <= 0.0:
            self.state = cmd
            return cmd
        if self.state is None:
            self.state = cmd
        if dt != self._dt:
            a = math.exp(-dt / self.time_constant)
            self._dt, self._a, self._beta = dt, a, self.time_constant / dt * (1.0 - a)
        a, b = self._a, self._beta
        e = [f - c for f, c in zip(self.state, cmd)]
        self.state = tuple(c + a * d for c, d in zip(cmd, e))
        return tuple(c + b * d for c, d in zip(cmd, e))


def run_currents(speed: float, direction_deg: float, count: int, seed: int) -> list[tuple[float, float]]:
    """The NED current (V_N, V_E) [m/s] of each of ``count`` runs: ``speed`` towards
    ``direction_deg`` (clockwise from north) plus a per-run offset drawn uniformly in +-90 deg
    from the ``seed`` (the current turns between runs, as in a harbour over a day)."""
    for name, v in (("current.speed", speed), ("current.direction", direction_deg)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ParameterError(name, f"must be a finite number, got {v!r}")
    if speed < 0:
        raise ParameterError("current.speed", f"must be >= 0 [m/s], got {speed!r}")
    rng = np.random.default_rng([int(seed), 16])
    out = []
    for off in rng.uniform(-90.0, 90.0, size=count):
        a = math.radians(direction_deg + off)
        out.append((float(speed * math.cos(a)), float(speed * math.sin(a))))
    return out


def hover_setpoints(vehicle: VehicleParams, thrusters: Any = None) -> tuple[float, float]:
    """Heave-pair setpoints whose thrust cancels the net buoyancy B - W (w stays ~0)."""
    from ...vehicle.thrusters import ThrusterModel

    tm = thrusters if thrusters is not None else ThrusterModel(vehicle.thrusters)
    # tau_Z = -(f3 + f4) must equal B - W (Eq. 8: M w' = tau_Z - D w + (W - B)).
    f = -0.5 * vehicle.net_buoyancy
    s = float(tm.force_to_setpoint(np.array([f]))[0])
    return s, s


def ident_runs(vehicle: VehicleParams | None = None, hold: float = 30.0, coast: float = 15.0,
               idle: float = 5.0, levels: Sequence[float] = LEVELS, zigzag_hold: float = 20.0,
               zigzag_amplitudes: Sequence[float] = (0.1, 0.2, 0.3), zigzag_surge: float = 0.6,
               zigzag_cycles: int = 2) -> list[IdentRun]:
    """The four runs. Durations are rounded to the 10 Hz setpoint period."""
    veh = vehicle if vehicle is not None else load_vehicle()
    hz = hover_setpoints(veh)

    def r10(x: float) -> float:
        return round(float(x) * SETPOINT_RATE) / SETPOINT_RATE

    def seg(d: float, s1=0.0, s2=0.0, s3=None, s4=None, s5=0.0, label="") -> Segment:
        s3 = hz[0] if s3 is None else s3
        s4 = hz[1] if s4 is None else s4
        return Segment(r10(d), (float(s1), float(s2), float(s3), float(s4), float(s5)), label)

    surge = [seg(idle, label="idle")]
    for s in levels:   # negative setpoint pushes forward (T's -1 entries)
        surge += [seg(hold, -s, -s, label=f"forward {s:.2f}"), seg(coast, label="coast")]
    for s in (levels[1], levels[-1]) if len(levels) > 1 else levels:
        surge += [seg(hold, s, s, label=f"astern {s:.2f}"), seg(coast, label="coast")]

    sway = [seg(idle, label="idle")]
    for s in levels:
        sway += [seg(hold, s5=s, label=f"right {s:.2f}"), seg(coast, label="coast"),
                 seg(hold, s5=-s, label=f"left {-s:.2f}"), seg(coast, label="coast")]

    heave = [seg(idle, s3=0.0, s4=0.0, label="idle")]
    for s in levels:   # negative heave setpoints push down
        heave += [seg(hold, s3=-s, s4=-s, label=f"down {-s:.2f}"), seg(coast, s3=0.0, s4=0.0, label="coast"),
                  seg(hold * 2 / 3, s3=s, s4=s, label=f"up {s:.2f}"), seg(coast, s3=0.0, s4=0.0, label="coast")]

    zig = [seg(idle, label="idle"), seg(zigzag_hold * 0.75, -zigzag_surge, -zigzag_surge, label="straight")]
    for a in zigzag_amplitudes:
        for _ in range(zigzag_cycles):
            zig += [seg(zigzag_hold, -zigzag_surge + a, -zigzag_surge - a, label=f"turn +{a:.2f}"),
                    seg(zigzag_hold, -zigzag_surge - a, -zigzag_surge + a, label=f"turn -{a:.2f}")]
    zig += [seg(coast, label="coast")]
    return [IdentRun("ident_surge", ("X",), tuple(surge)),
            IdentRun("ident_sway", ("Y",), tuple(sway)),
            IdentRun("ident_heave", ("Z",), tuple(heave), start_depth=150.0),
            IdentRun("ident_zigzag", ("X", "N"), tuple(zig))]


def validation_runs(vehicle: VehicleParams | None = None) -> list[IdentRun]:
    """Held-out runs (``val_surge``, ``val_sway``, ``val_heave``, ``val_zigzag``): the same DOFs
    as :func:`ident_runs` at other setpoint levels (0.35, 0.65, 0.90), hold times and zig-zag
    amplitudes, for validation with a model fitted on the others."""
    runs = ident_runs(vehicle, hold=20.0, coast=10.0, levels=(0.35, 0.65, 0.90), zigzag_hold=15.0,
                      zigzag_amplitudes=(0.15, 0.25), zigzag_surge=0.45, zigzag_cycles=1)
    return [IdentRun(r.name.replace("ident_", "val_"), r.dofs, r.segments, r.start_depth) for r in runs]


@dataclass
class FlownRun:
    """A flown run: navigation samples, setpoint commands and the true states."""

    run: IdentRun
    nav: list            # list[samples.NavSample]
    commands: list       # list[samples.Command]
    truth: np.ndarray    # (n_nav, 9): t, x(8)
    truth_samples: list  # list[samples.NavSample] of the true state (ground-truth topic)


def fly_run(run: IdentRun, vehicle: VehicleParams, noise: NavigationNoise, seed: int,
            start: Sequence[float] | None = None, t0: float = 0.0, dt: float = 0.05,
            current_ned: Sequence[float] = (0.0, 0.0), thruster_time_constant: float = 0.0) -> FlownRun:
    """Fly ``run`` open loop: setpoints at 10 Hz (zero-order hold), navigation at 20 Hz.

    ``current_ned`` (V_N, V_E) [m/s]; ``thruster_time_constant`` [s] of :class:`ThrusterLag`.
    ``start``: the initial state x (default: drifting with the water, heading north, at the
    run's ``start_depth``)."""
    vn, ve = (float(current_ned[0]), float(current_ned[1]))
    if start is None:
        start = (0.0, 0.0, run.start_depth, 0.0, vn, ve, 0.0, 0.0)
    from ...records import Command
    from ...vehicle.model import Girona500Model
    from ...vehicle.sensors import NavigationSensor
    from ...vehicle.thrusters import ThrusterModel

    model = Girona500Model(vehicle, (vn, ve, 0.0))
    tm = ThrusterModel(vehicle.thrusters)
    lag = ThrusterLag(thruster_time_constant) if thruster_time_constant else None
    sensor = NavigationSensor(noise, seed=seed)
    per_cmd = int(round(1.0 / (SETPOINT_RATE * dt)))
    x = tuple(float(v) for v in start)
    nav, cmds, truth, tsam = [], [], [], []
    k = 0
    for seg in run.segments:
        sp = tuple(float(s) for s in seg.setpoints)
        tau = tuple(float(v) for v in tm.wrench_from_setpoints(np.array(sp)))
        n = int(round(seg.duration / dt))
        for _ in range(n):
            t = t0 + k * dt
            if k % per_cmd == 0:
                cmds.append(Command(stamp=t, setpoints=sp, frame_id="open_loop", source="ident"))
            nav.append(sensor.measure(t, x))
            tsam.append(sensor.truth(t, x))
            truth.append((t,) + x)
            x = model.step_tuple(x, tau if lag is None else lag.step(tau, dt), dt)
            k += 1
    t = t0 + k * dt
    nav.append(sensor.measure(t, x))
    tsam.append(sensor.truth(t, x))
    truth.append((t,) + x)
    return FlownRun(run, nav, cmds, np.array(truth), tsam)


def parse_noise(spec: str | NavigationNoise | None) -> NavigationNoise:
    """``none``, ``realistic`` or a YAML file of sigmas (NavigationNoise fields, at top level
    or under ``navigation_noise``)."""
    if isinstance(spec, NavigationNoise):
        return spec
    s = "realistic" if spec is None else str(spec)
    if s == "none":
        return NavigationNoise()
    if s == "realistic":
        return REALISTIC_NOISE
    p = Path(s)
    if not p.is_file():
        raise ParameterError("noise", f"{s!r} is neither 'none', 'realistic' nor a readable YAML file")
    data = load_yaml(p, "noise")
    data = data.get("navigation_noise", data)
    names = set(NavigationNoise.__dataclass_fields__)
    vals = {}
    for k, v in data.items():
        if k not in names:
            raise ParameterError(f"noise.{k}", f"unknown key; expected {', '.join(sorted(names))}")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
            raise ParameterError(f"noise.{k}", f"must be a number >= 0, got {v!r}")
        vals[k] = float(v)
    return NavigationNoise(**vals)


def write_ident_data(out: str | Path, coefficients: str | Path | HydroCoefficients | None = None,
                     noise: str | NavigationNoise | None = "realistic", seed: int = 1,
                     runs: Sequence[IdentRun] | None = None, current: tuple[float, float] | None = None,
                     thruster_time_constant: float = 0.0, validation: bool = True) -> dict:
    """Fly the runs and write one bag each plus ``manifest.json`` (the truth); returns the manifest.

    ``runs`` default: :func:`ident_runs`, and :func:`validation_runs` too when ``validation``.
    ``current``: (speed [m/s], direction [deg]), each run's direction varied by the seed
    (:func:`run_currents`); ``thruster_time_constant`` [s] of every thruster's lag."""
    from ..bagio import BagWriter

    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError("seed", f"must be a non-negative integer, got {seed!r}")
    veh = load_vehicle(coefficients=coefficients) if coefficients is not None else load_vehicle()
    nz = parse_noise(noise)
    roles: list[str]
    if runs is not None:
        runs = list(runs)
        roles = ["estimation"] * len(runs)
    else:
        runs = ident_runs(veh)
        roles = ["estimation"] * len(runs)
        if validation:
            val = validation_runs(veh)
            runs += val
            roles += ["validation"] * len(val)
    lag = ThrusterLag(thruster_time_constant).time_constant        # checks it
    currents = (run_currents(float(current[0]), float(current[1]), len(runs), seed) if current is not None
                else [(0.0, 0.0)] * len(runs))
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    manifest: dict[str, Any] = {
        "coefficients_file": str(coefficients) if not isinstance(coefficients, HydroCoefficients)
        and coefficients is not None else ("(given)" if coefficients is not None else "coefficients_current.yaml"),
        "coefficients": veh.coefficients.as_dict(),
        "mass": veh.mass, "inertia_z": veh.inertia_z, "net_buoyancy": veh.net_buoyancy,
        "noise": asdict(nz), "seed": seed, "thruster_time_constant": lag,
        "current": None if current is None else {"speed": float(current[0]), "direction_deg": float(current[1])},
        "runs": [],
    }
    for i, run in enumerate(runs):
        flown = fly_run(run, veh, nz, seed=seed * 1000 + i + 1, current_ned=currents[i],
                        thruster_time_constant=lag)
        path = outdir / f"{run.name}.bag"
        if path.exists():
            path.unlink()
        with BagWriter(path) as bw:
            for c in flown.commands:
                bw.setpoints(c.stamp, c)
            for s in flown.nav:
                bw.nav(s.stamp, s)
            for s in flown.truth_samples:
                bw.ground_truth(s.stamp, s)
        tr = flown.truth
        vel = {k: (float(tr[:, 5 + j].min()), float(tr[:, 5 + j].max())) for j, k in enumerate("uvwr")}
        manifest["runs"].append({
            "bag": path.name, "role": roles[i], "dofs": list(run.dofs), "duration": run.duration,
            "current_ned": list(currents[i]),
            "navigation_messages": len(flown.nav), "setpoint_messages": len(flown.commands),
            "velocity_range": vel,
            "segments": [{"duration": s.duration, "setpoints": list(s.setpoints), "label": s.label}
                         for s in run.segments],
        })
    (outdir / "manifest.json").write_text(json.dumps(manifest, indent=1), encoding="utf-8")
    return manifest
