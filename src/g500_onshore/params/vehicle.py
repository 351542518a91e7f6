"""The vehicle: Table 1, the thrusters (Eq. 5-6) and the Table 2 coefficients (``config/vehicle.yaml``,
``config/coefficients_*.yaml``)."""
from __future__ import annotations

import os
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any, Mapping, Sequence

from .core import CONFIG_DIR, ParameterError, apply_overrides, check_keys, load_yaml, mapping, number, vector

__all__ = [
    "HydroCoefficients",
    "ThrusterPolynomial",
    "ThrusterParams",
    "VehicleParams",
    "load_coefficients",
    "parse_vehicle",
    "load_vehicle",
    "Cola2SideParams",
    "load_cola2_side",
]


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
        data = mapping(prefix, data)
        check_keys(prefix, data, cls.keys(), what="coefficient")
        values = {}
        for k in cls.keys():
            if k not in data:
                raise ParameterError(f"{prefix}.{k}", "missing")
            # Damping and added-mass coefficients are <= 0 by convention (Fossen).
            values[k] = number(f"{prefix}.{k}", data[k], hi=0.0)
        return cls(**values)

    def as_dict(self) -> dict[str, float]:
        return {k: float(getattr(self, k)) for k in self.keys()}


@dataclass(frozen=True)
class ThrusterPolynomial:
    """|f| -> |setpoint| polynomial s = c0 + c1|f| + ... + c5|f|^5 for one force sign."""

    coefficients: tuple[float, ...]
    max_force: float


Matrix = tuple[tuple[float, ...], ...]


@dataclass(frozen=True)
class ThrusterParams:
    """Thrust configuration matrix T (Eq. 6, rows X, Y, Z, N) and the thruster curves.

    ``configuration`` names the matrix in use among ``configurations`` (``cola2``, COLA2's
    Girona500 configuration, the default; ``article``, Eq. 6; SPEC 12), or ``custom`` when
    ``configuration_matrix`` gave one explicitly. :meth:`with_configuration` gives the same
    thrusters with another named matrix (a plant flying the other matrix than the controller).
    """

    names: tuple[str, ...]
    matrix: Matrix
    positive: ThrusterPolynomial
    negative: ThrusterPolynomial
    configuration: str = "custom"
    #: every named matrix of the file: ((name, matrix), ...) (a tuple: the params stay hashable)
    configurations: tuple[tuple[str, Matrix], ...] = ()

    @property
    def count(self) -> int:
        return len(self.names)

    def with_configuration(self, name: str, key: str = "vehicle.thrusters.configuration") -> "ThrusterParams":
        """These thrusters with the named configuration matrix (ParameterError naming ``key``)."""
        named = dict(self.configurations)
        if name not in named:
            raise ParameterError(key, f"must be one of {', '.join(named) or '(none defined)'}, got {name!r}")
        return replace(self, matrix=named[name], configuration=name)

    def with_curves(self, positive: ThrusterPolynomial, negative: ThrusterPolynomial) -> "ThrusterParams":
        return replace(self, positive=positive, negative=negative)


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


#: load_coefficients' memo: (resolved path, mtime, size) -> the set and its flagged names (a
#: campaign worker flies thousands of missions on a handful of plant files; parsing the YAML
#: was 2 % of a mission)
_COEFFICIENTS_READ: dict[tuple[str, int, int], tuple[HydroCoefficients, list[str]]] = {}


def load_coefficients(path: str | os.PathLike[str], accept_flagged: bool = False) -> HydroCoefficients:
    """Load a coefficient file: ``coefficients: {X_u: ..., ...}`` (or the 12 keys at top level).

    Files written by ``g500 identify`` have the same shape and load the same way. A file whose
    ``flagged:`` names coefficients (identification from unfit data, issue 22) raises a
    ParameterError unless ``accept_flagged`` (``--accept-flagged``, ``plant.accept_flagged``).
    A file read before and unchanged since (same modification time and size) is not parsed again.
    """
    try:
        st = os.stat(path)
        key = (os.path.realpath(path), st.st_mtime_ns, st.st_size)
    except OSError:
        key = None                      # load_yaml says what is wrong with the path
    if key is not None and key in _COEFFICIENTS_READ:
        coefficients, flagged = _COEFFICIENTS_READ[key]
    else:
        coefficients, flagged = _read_coefficients(path)
        if key is not None:
            _COEFFICIENTS_READ[key] = (coefficients, flagged)
    if flagged and not accept_flagged:
        raise ParameterError("coefficients.flagged",
                             f"{path}: g500 identify flagged {', '.join(flagged)} (unfit data; see the file); "
                             f"to use it anyway, give --accept-flagged (g500 simulate, g500 ident-data) or "
                             f"plant.accept_flagged: true (a scenario or campaign); the bridge refuses it")
    return coefficients


def _read_coefficients(path: str | os.PathLike[str]) -> tuple[HydroCoefficients, list[str]]:
    data = load_yaml(path, "coefficients")
    table = data.get("coefficients", data)
    table = {k: v for k, v in mapping("coefficients", table).items() if k in HydroCoefficients.keys()
             or not isinstance(v, (dict, list, str))}
    flagged = data.get("flagged") if "coefficients" in data else None
    names = [str(k) for k in flagged] if isinstance(flagged, (dict, list)) else []
    return HydroCoefficients.from_mapping(table), names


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
    return number(name, value)


def _matrix(key: str, rows: Any, names: Sequence[str], arms: Mapping[str, float]) -> Matrix:
    """A 4 x len(names) matrix of numbers or lever-arm names, checked (full row rank)."""
    if not isinstance(rows, Sequence) or isinstance(rows, str) or len(rows) != 4:
        raise ParameterError(key, "must have 4 rows (X, Y, Z, N)")
    matrix = []
    for i, row in enumerate(rows):
        if not isinstance(row, Sequence) or isinstance(row, str) or len(row) != len(names):
            raise ParameterError(f"{key}[{i}]", f"must have {len(names)} entries, one per thruster")
        matrix.append(tuple(_matrix_entry(f"{key}[{i}][{j}]", v, arms) for j, v in enumerate(row)))
    import numpy as np

    if np.linalg.matrix_rank(np.array(matrix, dtype=float)) != 4:
        raise ParameterError(key, "must have full row rank 4 (every DOF actuated)")
    return tuple(matrix)


_KEYS = ("mass", "volume", "inertia_z", "l_y1", "l_y2", "water_density", "gravity", "coefficients", "thrusters")


def parse_vehicle(data: Mapping[str, Any], coefficients: HydroCoefficients) -> VehicleParams:
    """Check a vehicle mapping (the shape of ``config/vehicle.yaml``) with its coefficient set."""
    data = mapping("vehicle", data)
    check_keys("vehicle", data, _KEYS)
    mass = number("vehicle.mass", data.get("mass"), positive=True)
    volume = number("vehicle.volume", data.get("volume"), positive=True)
    inertia = number("vehicle.inertia_z", data.get("inertia_z"), positive=True)
    l_y1 = number("vehicle.l_y1", data.get("l_y1"), positive=True)
    l_y2 = number("vehicle.l_y2", data.get("l_y2"), positive=True)
    rho = number("vehicle.water_density", data.get("water_density"), positive=True)
    grav = number("vehicle.gravity", data.get("gravity"), positive=True)

    th = mapping("vehicle.thrusters", data.get("thrusters"))
    check_keys("vehicle.thrusters", th, ("names", "configuration", "configurations", "configuration_matrix",
                                         "positive", "negative"))
    names = tuple(str(n) for n in th.get("names", ()))
    if not names:
        raise ParameterError("vehicle.thrusters.names", "missing")
    arms = {"l_y1": l_y1, "l_y2": l_y2}
    named = mapping("vehicle.thrusters.configurations", th.get("configurations"))
    configurations = tuple((str(k), _matrix(f"vehicle.thrusters.configurations.{k}", rows, names, arms))
                           for k, rows in named.items())
    if th.get("configuration_matrix") is not None:
        # an explicit matrix wins over the named ones (a one-off vehicle)
        matrix = _matrix("vehicle.thrusters.configuration_matrix", th["configuration_matrix"], names, arms)
        configuration = "custom"
    else:
        configuration = th.get("configuration")
        if not isinstance(configuration, str) or configuration not in dict(configurations):
            raise ParameterError("vehicle.thrusters.configuration",
                                 f"must be one of {', '.join(dict(configurations)) or '(none defined)'}, "
                                 f"got {configuration!r}")
        matrix = dict(configurations)[configuration]

    def poly(key: str) -> ThrusterPolynomial:
        m = mapping(f"vehicle.thrusters.{key}", th.get(key))
        check_keys(f"vehicle.thrusters.{key}", m, ("coefficients", "max_force"))
        c = vector(f"vehicle.thrusters.{key}.coefficients", m.get("coefficients"), 6)
        fmax = number(f"vehicle.thrusters.{key}.max_force", m.get("max_force"), positive=True)
        return ThrusterPolynomial(c, fmax)

    thrusters = ThrusterParams(names, matrix, poly("positive"), poly("negative"), configuration, configurations)
    return VehicleParams(mass, volume, inertia, l_y1, l_y2, rho, grav, coefficients, thrusters)


def load_vehicle(path: str | os.PathLike[str] | None = None,
                 coefficients: str | os.PathLike[str] | HydroCoefficients | None = None,
                 overrides: Mapping[str, Any] | None = None) -> VehicleParams:
    """Load ``config/vehicle.yaml`` (or ``path``) and its coefficient set.

    ``coefficients`` selects another Table 2 set: a file path, a name in ``config/``
    (``coefficients_previous.yaml``), or a :class:`HydroCoefficients`. ``overrides`` maps
    dotted names to values (e.g. ``{"water_density": 1000.0}``, see
    :func:`~g500_onshore.params.core.apply_overrides`).
    """
    p = Path(path) if path is not None else CONFIG_DIR / "vehicle.yaml"
    data = apply_overrides(load_yaml(p, "vehicle"), overrides, "vehicle")
    if isinstance(coefficients, HydroCoefficients):
        coeffs = coefficients
    else:
        cname = coefficients if coefficients is not None else data.get("coefficients")
        if not isinstance(cname, (str, os.PathLike)) or not str(cname):
            raise ParameterError("vehicle.coefficients", f"must name a coefficients file, got {cname!r}")
        cpath = Path(cname)
        if not cpath.is_absolute() and not cpath.is_file():
            cpath = p.parent / cname
        coeffs = load_coefficients(cpath)
    return parse_vehicle(data, coeffs)


@dataclass(frozen=True)
class Cola2SideParams:
    """The simulated vehicle's own software (``config/cola2_girona500.yaml``, SPEC 12):
    ``thrust_matrix`` the configuration of ``vehicle.yaml`` its controller allocates with,
    ``thrusters_enabled_at_start`` (COLA2's Girona500: false), the status periods [s]."""

    thrust_matrix: str = "cola2"
    thrusters_enabled_at_start: bool = False
    safety_status_period: float = 1.0
    captain_status_period: float = 0.5


def load_cola2_side(path: str | os.PathLike[str] | None = None,
                    overrides: Mapping[str, Any] | None = None) -> Cola2SideParams:
    """Load ``config/cola2_girona500.yaml`` (or ``path``); ``thrust_matrix`` is checked against
    ``vehicle.yaml``'s named configurations."""
    from .core import boolean

    p = Path(path) if path is not None else CONFIG_DIR / "cola2_girona500.yaml"
    data = apply_overrides(load_yaml(p, "cola2"), overrides, "cola2")
    check_keys("cola2", data, [f.name for f in fields(Cola2SideParams)])
    d = Cola2SideParams()
    matrix = data.get("thrust_matrix", d.thrust_matrix)
    load_vehicle().thrusters.with_configuration(str(matrix), "cola2.thrust_matrix")
    return Cola2SideParams(
        thrust_matrix=str(matrix),
        thrusters_enabled_at_start=boolean("cola2.thrusters_enabled_at_start",
                                           data.get("thrusters_enabled_at_start", d.thrusters_enabled_at_start)),
        safety_status_period=number("cola2.safety_status_period",
                                    data.get("safety_status_period", d.safety_status_period), positive=True, hi=1.0),
        captain_status_period=number("cola2.captain_status_period",
                                     data.get("captain_status_period", d.captain_status_period), positive=True,
                                     hi=1.0),
    )
