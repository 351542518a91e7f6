"""Typed parameters of the product, loaded from the YAML files in ``config/``.

Every table of the article lives once, in ``config/``; this module turns those files into
frozen dataclasses and checks them. A bad value raises :class:`ParameterError`, whose
message names the parameter (``vehicle.mass``, ``mission.coverage.width``, ...), so that a
node or a command can stop at start with a message the user can act on.

Nothing here imports ROS.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any, Mapping, Sequence

import yaml

__all__ = [
    "CONFIG_DIR",
    "ParameterError",
    "HydroCoefficients",
    "ThrusterPolynomial",
    "ThrusterParams",
    "VehicleParams",
    "PidGains",
    "ControllerParams",
    "CoverageSpec",
    "MissionSpec",
    "NavigationNoise",
    "LinkParams",
    "ScenarioParams",
    "PlantParams",
    "resolve_plant_coefficients",
    "load_yaml",
    "load_coefficients",
    "load_vehicle",
    "load_controller",
    "load_mission",
    "parse_mission",
    "mission_to_mapping",
    "load_scenario",
    "config_path",
]

#: The package's configuration folder. ``G500_CONFIG_DIR`` overrides it (tests, installs).
CONFIG_DIR = Path(os.environ.get("G500_CONFIG_DIR", Path(__file__).resolve().parents[2] / "config"))
if not CONFIG_DIR.is_dir():  # installed layout: share/g500_onshore/config
    _alt = Path(__file__).resolve().parent / "config"
    if _alt.is_dir():
        CONFIG_DIR = _alt


class ParameterError(ValueError):
    """A parameter or mission value is missing, of the wrong type or out of range.

    ``name`` is the dotted parameter name, e.g. ``"vehicle.mass"``.
    """

    def __init__(self, name: str, message: str) -> None:
        super().__init__(f"parameter '{name}': {message}")
        self.name = name


def config_path(name: str) -> Path:
    """Path of a file in ``config/`` (``name`` may also be an absolute or relative path)."""
    p = Path(name)
    if p.is_file():
        return p
    return CONFIG_DIR / name


def load_yaml(path: str | os.PathLike[str], what: str = "file") -> dict[str, Any]:
    """Read a YAML mapping; a missing, unreadable or non-mapping file is a ParameterError."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ParameterError(what, f"cannot read {p}: {exc.strerror or exc}") from exc
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ParameterError(what, f"{p} is not valid YAML: {exc}") from exc
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ParameterError(what, f"{p} must hold a mapping, not {type(data).__name__}")
    return data


def _number(name: str, value: Any, *, positive: bool = False, nonneg: bool = False,
            lo: float | None = None, hi: float | None = None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            if isinstance(value, str):
                value = float(value)
            else:
                raise TypeError
        except (TypeError, ValueError):
            raise ParameterError(name, f"must be a number, got {value!r}") from None
    x = float(value)
    if not math.isfinite(x):
        raise ParameterError(name, f"must be finite, got {x!r}")
    if positive and x <= 0.0:
        raise ParameterError(name, f"must be > 0, got {x!r}")
    if nonneg and x < 0.0:
        raise ParameterError(name, f"must be >= 0, got {x!r}")
    if lo is not None and x < lo:
        raise ParameterError(name, f"must be >= {lo}, got {x!r}")
    if hi is not None and x > hi:
        raise ParameterError(name, f"must be <= {hi}, got {x!r}")
    return x


def _mapping(name: str, value: Any) -> Mapping[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ParameterError(name, f"must be a mapping, got {type(value).__name__}")
    return value


def _vector(name: str, value: Any, n: int | None = None) -> tuple[float, ...]:
    if isinstance(value, str) or not isinstance(value, Sequence):
        raise ParameterError(name, f"must be a list of numbers, got {value!r}")
    if n is not None and len(value) != n:
        raise ParameterError(name, f"must have {n} elements, got {len(value)}")
    return tuple(_number(f"{name}[{i}]", v) for i, v in enumerate(value))


# --------------------------------------------------------------------------- vehicle

@dataclass(frozen=True)
class HydroCoefficients:
    """The 12 hydrodynamic coefficients of Table 2 (added mass and damping, Eq. 4, 10, 11)."""

    X_u: float
    X_udot: float
    X_uu: float
    Y_v: float
    Y_vdot: float
    Y_vv: float
    Z_w: float
    Z_wdot: float
    Z_ww: float
    N_r: float
    N_rdot: float
    N_rr: float

    @staticmethod
    def keys() -> tuple[str, ...]:
        return tuple(f.name for f in fields(HydroCoefficients))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], prefix: str = "coefficients") -> "HydroCoefficients":
        data = _mapping(prefix, data)
        unknown = sorted(set(data) - set(cls.keys()))
        if unknown:
            raise ParameterError(f"{prefix}.{unknown[0]}", f"unknown coefficient; expected {', '.join(cls.keys())}")
        values = {}
        for k in cls.keys():
            if k not in data:
                raise ParameterError(f"{prefix}.{k}", "missing")
            # Damping and added-mass coefficients are <= 0 by convention (Fossen).
            values[k] = _number(f"{prefix}.{k}", data[k], hi=0.0)
        return cls(**values)

    def as_dict(self) -> dict[str, float]:
        return {k: float(getattr(self, k)) for k in self.keys()}


@dataclass(frozen=True)
class ThrusterPolynomial:
    """|f| -> |setpoint| polynomial s = c0 + c1|f| + ... + c5|f|^5 for one force sign."""

    coefficients: tuple[float, ...]
    max_force: float


@dataclass(frozen=True)
class ThrusterParams:
    """Thrust configuration matrix T (Eq. 6, rows X, Y, Z, N) and the thruster curves."""

    names: tuple[str, ...]
    matrix: tuple[tuple[float, ...], ...]
    positive: ThrusterPolynomial
    negative: ThrusterPolynomial

    @property
    def count(self) -> int:
        return len(self.names)


@dataclass(frozen=True)
class VehicleParams:
    """Table 1 and the environment constants, plus the Table 2 coefficients in use."""

    mass: float
    volume: float
    inertia_z: float
    l_y1: float
    l_y2: float
    water_density: float
    gravity: float
    coefficients: HydroCoefficients
    thrusters: ThrusterParams

    @property
    def weight(self) -> float:
        """W = m g (Eq. 7) [N]."""
        return self.mass * self.gravity

    @property
    def buoyancy(self) -> float:
        """B = rho g nabla (Eq. 7) [N]."""
        return self.water_density * self.gravity * self.volume

    @property
    def net_buoyancy(self) -> float:
        """B - W [N]; positive: the vehicle floats up (about 81 N for Girona500 in sea water)."""
        return self.buoyancy - self.weight

    def with_coefficients(self, coefficients: HydroCoefficients) -> "VehicleParams":
        return replace(self, coefficients=coefficients)


def load_coefficients(path: str | os.PathLike[str]) -> HydroCoefficients:
    """Load a coefficient file: ``coefficients: {X_u: ..., ...}`` (or the 12 keys at top level).

    Files written by ``g500 identify`` have the same shape and load the same way.
    """
    data = load_yaml(path, "coefficients")
    table = data.get("coefficients", data)
    table = {k: v for k, v in _mapping("coefficients", table).items() if k in HydroCoefficients.keys()
             or not isinstance(v, (dict, list, str))}
    return HydroCoefficients.from_mapping(table)


def _matrix_entry(name: str, value: Any, arms: Mapping[str, float]) -> float:
    if isinstance(value, str):
        key = value.strip()
        sign = 1.0
        if key.startswith("-"):
            sign, key = -1.0, key[1:].strip()
        elif key.startswith("+"):
            key = key[1:].strip()
        if key in arms:
            return sign * arms[key]
    return _number(name, value)


def load_vehicle(path: str | os.PathLike[str] | None = None,
                 coefficients: str | os.PathLike[str] | HydroCoefficients | None = None,
                 overrides: Mapping[str, Any] | None = None) -> VehicleParams:
    """Load ``config/vehicle.yaml`` (or ``path``) and its coefficient set.

    ``coefficients`` selects another Table 2 set: a file path, a name in ``config/``
    (``coefficients_previous.yaml``), or a :class:`HydroCoefficients`. ``overrides`` replaces
    top-level keys (e.g. ``{"water_density": 1000.0}``).
    """
    p = Path(path) if path is not None else CONFIG_DIR / "vehicle.yaml"
    data = dict(load_yaml(p, "vehicle"))
    if overrides:
        data.update(overrides)
    mass = _number("vehicle.mass", data.get("mass"), positive=True)
    volume = _number("vehicle.volume", data.get("volume"), positive=True)
    inertia = _number("vehicle.inertia_z", data.get("inertia_z"), positive=True)
    l_y1 = _number("vehicle.l_y1", data.get("l_y1"), positive=True)
    l_y2 = _number("vehicle.l_y2", data.get("l_y2"), positive=True)
    rho = _number("vehicle.water_density", data.get("water_density", 1025.0), positive=True)
    grav = _number("vehicle.gravity", data.get("gravity", 9.81), positive=True)

    if isinstance(coefficients, HydroCoefficients):
        coeffs = coefficients
    else:
        cname = coefficients if coefficients is not None else data.get("coefficients", "coefficients_current.yaml")
        cpath = Path(cname)
        if not cpath.is_absolute() and not cpath.is_file():
            cpath = p.parent / cname
        coeffs = load_coefficients(cpath)

    th = _mapping("vehicle.thrusters", data.get("thrusters"))
    names = tuple(str(n) for n in th.get("names", ()))
    if not names:
        raise ParameterError("vehicle.thrusters.names", "missing")
    rows = th.get("configuration_matrix")
    if not isinstance(rows, Sequence) or len(rows) != 4:
        raise ParameterError("vehicle.thrusters.configuration_matrix", "must have 4 rows (X, Y, Z, N)")
    arms = {"l_y1": l_y1, "l_y2": l_y2}
    matrix = []
    for i, row in enumerate(rows):
        if not isinstance(row, Sequence) or len(row) != len(names):
            raise ParameterError(f"vehicle.thrusters.configuration_matrix[{i}]",
                                 f"must have {len(names)} entries, one per thruster")
        matrix.append(tuple(_matrix_entry(f"vehicle.thrusters.configuration_matrix[{i}][{j}]", v, arms)
                            for j, v in enumerate(row)))

    def poly(key: str) -> ThrusterPolynomial:
        m = _mapping(f"vehicle.thrusters.{key}", th.get(key))
        c = _vector(f"vehicle.thrusters.{key}.coefficients", m.get("coefficients"), 6)
        fmax = _number(f"vehicle.thrusters.{key}.max_force", m.get("max_force"), positive=True)
        return ThrusterPolynomial(c, fmax)

    thrusters = ThrusterParams(names, tuple(matrix), poly("positive"), poly("negative"))
    return VehicleParams(mass, volume, inertia, l_y1, l_y2, rho, grav, coeffs, thrusters)


# --------------------------------------------------------------------------- control

@dataclass(frozen=True)
class PidGains:
    """One PID of Table 3. ``integral_limit`` bounds |ki * integral| (anti-windup) [N or N m]."""

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    integral_limit: float = math.inf


@dataclass(frozen=True)
class ControllerParams:
    """Guidance and control parameters (Section 3.1-3.2, Table 3).

    ``mode``: ``"paper"`` reproduces the article's scheme; ``"pathframe"`` is the product's
    default (see ``gnc/control.py``). ``extra`` carries mode-specific settings from the
    ``modes.<mode>`` section of ``config/controller.yaml``.
    """

    rate_hz: float
    mode: str
    north: PidGains
    east: PidGains
    down: PidGains
    yaw: PidGains
    los: PidGains
    extra: Mapping[str, Any] = field(default_factory=dict)


def _pid(name: str, value: Any) -> PidGains:
    m = _mapping(name, value)
    if "kp" not in m:
        raise ParameterError(f"{name}.kp", "missing")
    return PidGains(
        kp=_number(f"{name}.kp", m["kp"], nonneg=True),
        ki=_number(f"{name}.ki", m.get("ki", 0.0), nonneg=True),
        kd=_number(f"{name}.kd", m.get("kd", 0.0), nonneg=True),
        integral_limit=(math.inf if m.get("integral_limit") is None
                        else _number(f"{name}.integral_limit", m["integral_limit"], positive=True)),
    )


CONTROL_MODES = ("paper", "pathframe")


def load_controller(path: str | os.PathLike[str] | None = None, mode: str | None = None,
                    overrides: Mapping[str, Any] | None = None) -> ControllerParams:
    """Load ``config/controller.yaml`` (or ``path``); ``mode`` overrides the file's mode."""
    p = Path(path) if path is not None else CONFIG_DIR / "controller.yaml"
    data = dict(load_yaml(p, "controller"))
    if overrides:
        data.update(overrides)
    m = str(mode if mode is not None else data.get("mode", "pathframe"))
    if m not in CONTROL_MODES:
        raise ParameterError("controller.mode", f"must be one of {', '.join(CONTROL_MODES)}, got {m!r}")
    pid = _mapping("controller.pid", data.get("pid"))
    extra = _mapping(f"controller.modes.{m}", _mapping("controller.modes", data.get("modes")).get(m))
    return ControllerParams(
        rate_hz=_number("controller.rate_hz", data.get("rate_hz", 10.0), positive=True),
        mode=m,
        north=_pid("controller.pid.north", pid.get("north")),
        east=_pid("controller.pid.east", pid.get("east")),
        down=_pid("controller.pid.down", pid.get("down")),
        yaw=_pid("controller.pid.yaw", pid.get("yaw")),
        los=_pid("controller.los", data.get("los")),
        extra=dict(extra),
    )


# --------------------------------------------------------------------------- mission

@dataclass(frozen=True)
class CoverageSpec:
    """A coverage rectangle (Section 3.3): corners 1 and 2, signed width W, radius R_AUV."""

    corner1: tuple[float, float]
    corner2: tuple[float, float]
    width: float
    radius: float
    depth: float = 0.0


@dataclass(frozen=True)
class MissionSpec:
    """A mission as written in a YAML file: a coverage rectangle or explicit waypoints.

    Waypoints of a coverage mission are laid by :func:`g500_onshore.gnc.coverage.mission_waypoints`.
    ``acceptance_radii`` / ``yaw_tolerances_deg`` hold per-waypoint values where the file
    gives them (else ``None``).
    """

    coverage: CoverageSpec | None
    waypoints: tuple[tuple[float, float, float], ...] | None
    acceptance_radius: float = 1.0
    yaw_tolerance_deg: float = 1.0
    acceptance_radii: tuple[float, ...] | None = None
    yaw_tolerances_deg: tuple[float, ...] | None = None
    source: str = ""


def parse_mission(data: Mapping[str, Any], source: str = "") -> MissionSpec:
    """Check a mission mapping (see SPEC section 7) and return a :class:`MissionSpec`."""
    data = _mapping("mission", data)
    known = {"coverage", "waypoints", "acceptance_radius", "yaw_tolerance_deg"}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ParameterError(f"mission.{unknown[0]}", f"unknown key; expected one of {', '.join(sorted(known))}")
    has_cov, has_wp = "coverage" in data, "waypoints" in data
    if has_cov == has_wp:
        raise ParameterError("mission", "give exactly one of 'coverage' or 'waypoints'")
    acc = _number("mission.acceptance_radius", data.get("acceptance_radius", 1.0), positive=True)
    tol = _number("mission.yaw_tolerance_deg", data.get("yaw_tolerance_deg", 1.0), positive=True, hi=180.0)
    accs = tols = None
    if has_wp:
        raw = data["waypoints"]
        if isinstance(raw, str) or not isinstance(raw, Sequence) or len(raw) < 2:
            raise ParameterError("mission.waypoints", "must be a list of at least 2 [N, E, D] points")
        wps = []
        accs_l: list[float] = []
        tols_l: list[float] = []
        for i, w in enumerate(raw):
            name = f"mission.waypoints[{i}]"
            if isinstance(w, Mapping):
                pos = _vector(f"{name}.position", w.get("position"), 3)
                accs_l.append(_number(f"{name}.acceptance_radius", w.get("acceptance_radius", acc), positive=True))
                tols_l.append(_number(f"{name}.yaw_tolerance_deg", w.get("yaw_tolerance_deg", tol),
                                      positive=True, hi=180.0))
            else:
                pos = _vector(name, w, 3)
                accs_l.append(acc)
                tols_l.append(tol)
            if pos[2] < 0.0:
                raise ParameterError(f"{name}[2]", f"depth must be >= 0 (positive down), got {pos[2]}")
            wps.append(pos)
        for i in range(1, len(wps)):
            if math.dist(wps[i][:2], wps[i - 1][:2]) < 1e-6:
                raise ParameterError(f"mission.waypoints[{i}]", "repeats the previous waypoint's (N, E)")
        accs, tols = tuple(accs_l), tuple(tols_l)
        return MissionSpec(None, tuple(wps), acc, tol, accs, tols, source)
    c = _mapping("mission.coverage", data["coverage"])
    for k in c:
        if k not in ("corner1", "corner2", "width", "radius", "depth"):
            raise ParameterError(f"mission.coverage.{k}", "unknown key")
    for k in ("corner1", "corner2", "width", "radius"):
        if k not in c:
            raise ParameterError(f"mission.coverage.{k}", "missing")
    c1 = _vector("mission.coverage.corner1", c["corner1"], 2)
    c2 = _vector("mission.coverage.corner2", c["corner2"], 2)
    if math.dist(c1, c2) < 1e-6:
        raise ParameterError("mission.coverage.corner2", "must differ from corner1 (zero length)")
    width = _number("mission.coverage.width", c["width"])
    if abs(width) < 1e-6:
        raise ParameterError("mission.coverage.width", "must be non-zero (sign: negative = area on the left)")
    radius = _number("mission.coverage.radius", c["radius"], positive=True)
    depth = _number("mission.coverage.depth", c.get("depth", 0.0), nonneg=True)
    return MissionSpec(CoverageSpec(c1, c2, width, radius, depth), None, acc, tol, None, None, source)


def mission_to_mapping(spec: MissionSpec) -> dict[str, Any]:
    """The mission as the mapping of a mission file (``parse_mission`` reads it back)."""
    out: dict[str, Any] = {}
    if spec.coverage is not None:
        c = spec.coverage
        out["coverage"] = {"corner1": list(c.corner1), "corner2": list(c.corner2), "width": c.width,
                           "radius": c.radius, "depth": c.depth}
    else:
        wps = []
        for i, w in enumerate(spec.waypoints or ()):
            acc = spec.acceptance_radii[i] if spec.acceptance_radii else spec.acceptance_radius
            tol = spec.yaw_tolerances_deg[i] if spec.yaw_tolerances_deg else spec.yaw_tolerance_deg
            if acc == spec.acceptance_radius and tol == spec.yaw_tolerance_deg:
                wps.append(list(w))
            else:
                wps.append({"position": list(w), "acceptance_radius": acc, "yaw_tolerance_deg": tol})
        out["waypoints"] = wps
    out["acceptance_radius"] = spec.acceptance_radius
    out["yaw_tolerance_deg"] = spec.yaw_tolerance_deg
    return out


def load_mission(path: str | os.PathLike[str] | None = None) -> MissionSpec:
    """Load a mission YAML file (default ``config/mission_harbour.yaml``)."""
    p = Path(path) if path is not None else CONFIG_DIR / "mission_harbour.yaml"
    return parse_mission(load_yaml(p, "mission"), str(p))


# --------------------------------------------------------------------------- scenario

@dataclass(frozen=True)
class NavigationNoise:
    """Standard deviations of the navigation sensor model (Gaussian, seeded)."""

    position: float = 0.0      # N, E [m]
    depth: float = 0.0         # D [m]
    yaw_deg: float = 0.0       # psi [deg]
    velocity: float = 0.0      # u, v, w (DVL) [m/s]
    yaw_rate_deg: float = 0.0  # r [deg/s]


@dataclass(frozen=True)
class LinkParams:
    """WiFi buoy link: one-way delay, jitter (std of the delay), loss probability, outages."""

    delay: float = 0.0
    jitter: float = 0.0
    loss: float = 0.0
    outages: tuple[tuple[float, float], ...] = ()   # (start [s], duration [s])


@dataclass(frozen=True)
class PlantParams:
    """The simulated vehicle when it is not the controller's model (SPEC section 10).

    ``coefficients``: ``current`` | ``previous`` (Table 2's columns) | a coefficients YAML path;
    ``thruster_time_constant`` [s]: first-order lag of each thruster's force (0: none);
    ``thrust_scale``: delivered / commanded thrust of every thruster.
    """

    coefficients: str = "current"
    thruster_time_constant: float = 0.0
    thrust_scale: float = 1.0


#: Names of Table 2's columns as plant coefficient sets -> files in ``config/``.
PLANT_COEFFICIENT_SETS = {"current": "coefficients_current.yaml", "previous": "coefficients_previous.yaml"}


def resolve_plant_coefficients(name_or_path: str | os.PathLike[str]) -> Path:
    """The coefficients file of ``plant.coefficients``: a Table 2 column name or a path
    (relative paths also tried under ``config/``)."""
    s = str(name_or_path)
    if s in PLANT_COEFFICIENT_SETS:
        return CONFIG_DIR / PLANT_COEFFICIENT_SETS[s]
    p = Path(s)
    if p.is_file():
        return p
    if not p.is_absolute() and (CONFIG_DIR / p).is_file():
        return CONFIG_DIR / p
    raise ParameterError("scenario.plant.coefficients",
                         f"{s!r} is neither {' nor '.join(PLANT_COEFFICIENT_SETS)} nor a readable file")


def parse_plant(data: Any, prefix: str = "scenario.plant") -> PlantParams:
    """``plant:`` of a scenario (or the sim node's ``~plant`` parameters) -> PlantParams."""
    m = _mapping(prefix, data)
    known = {f.name for f in fields(PlantParams)}
    for k in m:
        if k not in known:
            raise ParameterError(f"{prefix}.{k}", f"unknown key; expected one of {', '.join(sorted(known))}")
    coeffs = m.get("coefficients", "current")
    if not isinstance(coeffs, (str, os.PathLike)) or not str(coeffs):
        raise ParameterError(f"{prefix}.coefficients", f"must be current, previous or a file path, got {coeffs!r}")
    coeffs = str(coeffs)
    try:
        resolve_plant_coefficients(coeffs)
    except ParameterError as exc:
        raise ParameterError(f"{prefix}.coefficients", str(exc).split(": ", 1)[-1]) from None
    return PlantParams(
        coefficients=coeffs,
        thruster_time_constant=_number(f"{prefix}.thruster_time_constant",
                                       m.get("thruster_time_constant", 0.0), nonneg=True, hi=10.0),
        thrust_scale=_number(f"{prefix}.thrust_scale", m.get("thrust_scale", 1.0), positive=True, hi=2.0),
    )


@dataclass(frozen=True)
class ScenarioParams:
    """A closed-loop run's environment: current, sensor noise, link, limits, seed."""

    name: str = "custom"
    mode: str | None = None            # control mode; None = the controller file's default
    current_speed: float = 0.0         # [m/s]
    current_direction_deg: float = 0.0  # direction the water flows towards, from North, clockwise
    navigation_noise: NavigationNoise = NavigationNoise()
    link: LinkParams = LinkParams()
    max_time: float = 600.0            # [s] of mission time before the run is declared failed
    seed: int = 1
    #: initial (N, E, D, yaw_deg) of the vehicle; None: at the first waypoint, facing the first leg
    start: tuple[float, float, float, float] | None = None
    #: the simulated vehicle (coefficients, thruster lag, thrust scale); default: the model
    plant: PlantParams = PlantParams()

    @property
    def current_ned(self) -> tuple[float, float, float]:
        a = math.radians(self.current_direction_deg)
        return (self.current_speed * math.cos(a), self.current_speed * math.sin(a), 0.0)


BUILTIN_SCENARIOS = ("paper", "harsh")


def parse_scenario(data: Mapping[str, Any], default_name: str = "custom") -> ScenarioParams:
    data = _mapping("scenario", data)
    known = {"name", "mode", "current", "navigation_noise", "link", "max_time", "seed", "start", "plant"}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ParameterError(f"scenario.{unknown[0]}", f"unknown key; expected one of {', '.join(sorted(known))}")
    mode = data.get("mode")
    if mode is not None and mode not in CONTROL_MODES:
        raise ParameterError("scenario.mode", f"must be one of {', '.join(CONTROL_MODES)}, got {mode!r}")
    cur = _mapping("scenario.current", data.get("current"))
    nn = _mapping("scenario.navigation_noise", data.get("navigation_noise"))
    noise = NavigationNoise(**{f.name: _number(f"scenario.navigation_noise.{f.name}", nn.get(f.name, 0.0), nonneg=True)
                               for f in fields(NavigationNoise)})
    for k in nn:
        if k not in {f.name for f in fields(NavigationNoise)}:
            raise ParameterError(f"scenario.navigation_noise.{k}", "unknown key")
    ln = _mapping("scenario.link", data.get("link"))
    for sec, m, keys in (("current", cur, ("speed", "direction_deg")), ("link", ln, ("delay", "jitter", "loss", "outages"))):
        for k in m:
            if k not in keys:
                raise ParameterError(f"scenario.{sec}.{k}", f"unknown key; expected one of {', '.join(keys)}")
    outages = []
    for i, o in enumerate(ln.get("outages") or []):
        if isinstance(o, Mapping):
            o = (o.get("start"), o.get("duration"))
        start, dur = _vector(f"scenario.link.outages[{i}]", o, 2)
        if start < 0 or dur <= 0:
            raise ParameterError(f"scenario.link.outages[{i}]", "start must be >= 0 and duration > 0")
        outages.append((start, dur))
    link = LinkParams(
        delay=_number("scenario.link.delay", ln.get("delay", 0.0), nonneg=True),
        jitter=_number("scenario.link.jitter", ln.get("jitter", 0.0), nonneg=True),
        loss=_number("scenario.link.loss", ln.get("loss", 0.0), lo=0.0, hi=1.0),
        outages=tuple(outages),
    )
    seed = data.get("seed", 1)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError("scenario.seed", f"must be a non-negative integer, got {seed!r}")
    start = None
    if data.get("start") is not None:
        st = _mapping("scenario.start", data["start"])
        for k in st:
            if k not in ("north", "east", "depth", "yaw_deg"):
                raise ParameterError(f"scenario.start.{k}", "unknown key; expected north, east, depth, yaw_deg")
        start = (_number("scenario.start.north", st.get("north", 0.0)),
                 _number("scenario.start.east", st.get("east", 0.0)),
                 _number("scenario.start.depth", st.get("depth", 0.0), nonneg=True),
                 _number("scenario.start.yaw_deg", st.get("yaw_deg", 0.0)))
    return ScenarioParams(
        name=str(data.get("name", default_name)),
        start=start,
        plant=parse_plant(data.get("plant")),
        mode=mode,
        current_speed=_number("scenario.current.speed", cur.get("speed", 0.0), nonneg=True),
        current_direction_deg=_number("scenario.current.direction_deg", cur.get("direction_deg", 0.0)),
        navigation_noise=noise,
        link=link,
        max_time=_number("scenario.max_time", data.get("max_time", 600.0), positive=True),
        seed=seed,
    )


def load_scenario(name_or_path: str | os.PathLike[str]) -> ScenarioParams:
    """A built-in scenario by name (``paper``, ``harsh``) or a scenario YAML file."""
    s = str(name_or_path)
    if s in BUILTIN_SCENARIOS:
        p = CONFIG_DIR / "scenarios" / f"{s}.yaml"
    else:
        p = Path(s)
        if not p.is_file():
            raise ParameterError("scenario", f"{s!r} is neither a built-in scenario "
                                 f"({', '.join(BUILTIN_SCENARIOS)}) nor a readable file")
    return parse_scenario(load_yaml(p, "scenario"), default_name=p.stem)
