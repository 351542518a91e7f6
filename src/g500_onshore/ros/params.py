"""Reading the nodes' parameters from the ROS parameter server into the core's dataclasses.

The launch files ``rosparam load`` the YAML files of ``config/`` into each node's private
namespace (``~controller``, ``~bridge``, ``~topics``, ``~mission``, ``~vehicle``), so every
value can be overridden with a ``<param>`` or ``<rosparam>`` in a launch file. What the
parameter server holds is applied over the files as dotted-key overrides, the one override
mechanism of :mod:`g500_onshore.params` (:func:`~g500_onshore.params.apply_overrides`), whose
loaders check the values and raise a :class:`~g500_onshore.params.ParameterError` with a
dotted name (``controller.pid.north.kp``);
:func:`ros_name` turns that into the ROS parameter a user sets (``/onshore/controller/pid/north/kp``)
so that a node can stop at start with a message naming it.

The functions take a ``get(name, default)`` callable (``rospy.get_param``) so that they can be
tested without a ROS master; rospy is only imported by :func:`rospy_getter`.
"""
from __future__ import annotations

import math
import os
from typing import Any, Callable, Mapping, Sequence

from .. import params as P
from ..params.core import integer

__all__ = [
    "Getter",
    "MISSING",
    "rospy_getter",
    "ros_name",
    "parameter_message",
    "section",
    "get_bool",
    "get_number",
    "get_int",
    "get_str",
    "topic_names",
    "load_vehicle_params",
    "load_controller_params",
    "load_mission_params",
    "load_scenario_params",
    "load_bridge_settings",
    "file_section",
    "default_state_file",
    "TOPIC_DEFAULTS",
]

Getter = Callable[[str, Any], Any]


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = _Missing()

#: Girona500 default topic names (SPEC section 3): those of ``config/topics.yaml``, read
#: through the same loader the bag tools use (one list of topics for the whole product).
TOPIC_DEFAULTS: dict[str, str] = P.load_topics().as_dict()


def rospy_getter() -> Getter:
    """``rospy.get_param`` (imported here so that the rest of the module needs no ROS)."""
    import rospy

    return rospy.get_param


def ros_name(dotted: str, node_name: str = "~") -> str:
    """A core parameter name (``controller.pid.north.kp``, ``mission.waypoints[2]``) -> the ROS
    parameter under the node's private namespace (``/onshore/controller/pid/north/kp``).

    Index suffixes stay as they are (``/onshore/mission/waypoints[2]``): a ROS list item has no
    parameter name of its own.
    """
    base = node_name.rstrip("/") if node_name not in ("", "~") else "~"
    return f"{base}/{dotted.replace('.', '/')}"


def parameter_message(exc: P.ParameterError, node_name: str = "~") -> str:
    """The one-line start-up error of a node: the ROS parameter, the core name, what is wrong."""
    text = str(exc)
    prefix = f"parameter '{exc.name}': "
    what = text[len(prefix):] if text.startswith(prefix) else text
    return f"bad parameter {ros_name(exc.name, node_name)} ({exc.name}): {what}"


def section(get: Getter, name: str, default: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The private parameter ``~name`` as a dict (missing: ``default`` or ``{}``)."""
    value = get(f"~{name}", MISSING)
    if value is MISSING or value is None:
        return dict(default or {})
    if not isinstance(value, Mapping):
        raise P.ParameterError(name, f"must be a mapping (a YAML dictionary), got {value!r}")
    return dict(value)


def get_number(get: Getter, name: str, default: float, *, positive: bool = False, nonneg: bool = False,
               lo: float | None = None, hi: float | None = None) -> float:
    """``~name`` as a finite float, checked (ParameterError naming ``name``)."""
    value = get(f"~{name}", default)
    return P.number(name, value, positive=positive, nonneg=nonneg, lo=lo, hi=hi)


def get_int(get: Getter, name: str, default: int, *, lo: int | None = None) -> int:
    """``~name`` as an int (not a bool), checked (ParameterError naming ``name``)."""
    value = get(f"~{name}", default)
    return integer(name, value, lo=lo, what="an integer" if lo is None else f"an integer >= {lo}")


def get_bool(get: Getter, name: str, default: bool) -> bool:
    value = get(f"~{name}", default)
    if isinstance(value, bool):
        return value
    if isinstance(value, str) and value.strip().lower() in ("true", "false", "1", "0", "yes", "no"):
        return value.strip().lower() in ("true", "1", "yes")
    if isinstance(value, int) and value in (0, 1):
        return bool(value)
    raise P.ParameterError(name, f"must be true or false, got {value!r}")


def get_str(get: Getter, name: str, default: str, *, allow_empty: bool = True) -> str:
    value = get(f"~{name}", default)
    if not isinstance(value, str):
        raise P.ParameterError(name, f"must be a string, got {value!r}")
    if not allow_empty and not value.strip():
        raise P.ParameterError(name, "must not be empty")
    return value


def topic_names(get: Getter, keys: Sequence[str] | None = None) -> dict[str, str]:
    """Topic names: ``~topics`` over ``config/topics.yaml`` (the bag tools' loader); an empty
    name switches an optional topic off (``safety_status``)."""
    out = P.load_topics(overrides=section(get, "topics")).as_dict()
    if keys is not None:
        missing = [k for k in keys if k not in out]
        if missing:
            raise P.ParameterError(f"topics.{missing[0]}", "missing")
        return {k: out[k] for k in keys}
    return out


def load_vehicle_params(get: Getter) -> P.VehicleParams:
    """``~vehicle`` (overrides of ``config/vehicle.yaml``) and ``~coefficients`` (a Table 2 file:
    a path, or a name in ``config/`` such as ``coefficients_previous.yaml``)."""
    overrides = section(get, "vehicle")
    coeff = get("~coefficients", MISSING)
    if coeff is MISSING or coeff in (None, ""):
        coeff = None
    elif isinstance(coeff, Mapping):
        coeff = P.HydroCoefficients.from_mapping(coeff)
    elif not isinstance(coeff, str):
        raise P.ParameterError("coefficients", f"must be a file name or a mapping, got {coeff!r}")
    else:
        cpath = P.config_path(coeff)
        if not cpath.is_file():
            raise P.ParameterError("coefficients", f"no such file: {coeff}")
        coeff = str(cpath)
    return P.load_vehicle(coefficients=coeff, overrides=P.flatten(overrides) or None)


def file_section(get: Getter, name: str, default_file: str) -> tuple[dict[str, Any], str]:
    """A configuration section: the YAML file ``~<name>_file`` (default ``config/<default_file>``)
    with the parameter-server mapping ``~<name>`` merged over it, key by key.

    So a launch file may ``rosparam load`` the whole file into ``~<name>`` or set only the values
    it changes (each leaf is a dotted-key override, :func:`~g500_onshore.params.apply_overrides`);
    and a file value the parameter server cannot hold (YAML ``null``: XML-RPC has no nil) still
    comes from the file. Returns (mapping, description of the source).
    """
    fname = get(f"~{name}_file", "") or default_file
    if not isinstance(fname, str):
        raise P.ParameterError(f"{name}_file", f"must be a file name, got {fname!r}")
    path = P.config_path(fname)
    if not path.is_file():
        raise P.ParameterError(f"{name}_file", f"no such file: {fname}")
    base = P.load_yaml(path, name)
    over = section(get, name)
    return P.apply_overrides(base, P.flatten(over), name), (f"{path} + ~{name}" if over else str(path))


def load_controller_params(get: Getter) -> P.ControllerParams:
    """``~controller`` over ``~controller_file`` (``config/controller.yaml``); ``~mode`` overrides
    the control mode; with no ``~mode``, a ``~scenario`` naming a mode (simulation) sets it."""
    data, _ = file_section(get, "controller", "controller.yaml")
    mode = get("~mode", MISSING)
    mode = None if mode is MISSING or mode in (None, "") else str(mode)
    if mode is None and get("~scenario", "") not in ("", None):
        mode = load_scenario_params(get).mode
    return P.parse_controller(data, mode)


def load_bridge_settings(get: Getter) -> Any:
    """``~bridge`` over ``~bridge_file`` (``config/bridge.yaml``) -> ``BridgeSettings``;
    ``~output_mode`` (setpoints | body_force; empty: the file's) over ``output.mode``."""
    data, origin = file_section(get, "bridge", "bridge.yaml")
    mode = get("~output_mode", "")
    if mode not in ("", None):
        if mode not in P.OUTPUT_MODES:
            raise P.ParameterError("output_mode", f"must be one of {', '.join(P.OUTPUT_MODES)}, got {mode!r}")
        data = dict(data)
        data["output"] = dict(data.get("output") or {}, mode=mode)
    return P.parse_bridge(data, origin=origin)


def load_mission_params(get: Getter, origin: Sequence[float] | None = None) -> P.MissionSpec:
    """``~mission`` (a mission file ``rosparam load``-ed there) or else ``~mission_file``
    (default ``config/mission_harbour.yaml``; a COLA2 mission ``.xml`` is read about ``~origin``
    ("LAT,LON", when set), else ``origin``, else its own: :func:`g500_onshore.params.load_mission`)."""
    data = get("~mission", MISSING)
    if data is not MISSING and data is not None:
        if not isinstance(data, Mapping):
            raise P.ParameterError("mission", f"must be a mapping (coverage: or waypoints:), got {data!r}")
        return P.parse_mission(dict(data), origin="rosparam ~mission")
    path = get("~mission_file", "")
    if not path:
        return P.load_mission()
    if not isinstance(path, str):
        raise P.ParameterError("mission_file", f"must be a file name, got {path!r}")
    p = P.config_path(path)
    if not p.is_file():
        raise P.ParameterError("mission_file", f"no such file: {path}")
    given = get("~origin", "")
    if given not in ("", None):
        from .. import geodesy

        try:
            origin = geodesy.parse_origin(given) if isinstance(given, str) else geodesy.check_origin(given)
        except (TypeError, ValueError) as exc:
            raise P.ParameterError("origin", str(exc)) from None
    return P.load_mission(p, origin)


def load_scenario_params(get: Getter) -> P.ScenarioParams:
    """``~scenario`` (a built-in name, ``paper`` or ``harsh``, or a scenario file; default
    ``paper``), with the sections ``~current``, ``~navigation_noise``, ``~link`` and ``~plant``
    (and the scalars ``~seed``, ``~max_time``) overriding the file's, key by key (dotted-key
    overrides, as a campaign grid names them)."""
    name = get("~scenario", "paper")
    if not isinstance(name, str) or not name.strip():
        raise P.ParameterError("scenario", f"must be a scenario name or file, got {name!r}")
    path = P.scenario_path(name.strip())
    overrides: dict[str, Any] = {}
    for key in ("current", "navigation_noise", "link", "plant"):
        overrides.update(P.flatten(section(get, key), key))
    for key in ("seed", "max_time"):
        v = get(f"~{key}", MISSING)
        if v is not MISSING and v is not None:
            overrides[key] = v
    try:
        return P.scenario_from_mapping(P.load_yaml(path, "scenario"), overrides, default_name=path.stem)
    except P.ParameterError as exc:
        # "scenario.link.delay" -> the ROS parameter that overrides it is ~link/delay
        name = exc.name[len("scenario."):] if exc.name.startswith("scenario.") else exc.name
        raise P.ParameterError(name, exc.detail) from None


def default_state_file() -> str:
    """``$ROS_HOME/g500_onshore/bridge_state.json`` (ROS_HOME defaults to ``~/.ros``)."""
    home = os.environ.get("ROS_HOME") or os.path.join(os.path.expanduser("~"), ".ros")
    return os.path.join(home, "g500_onshore", "bridge_state.json")


def finite_vector(name: str, value: Any, n: int) -> tuple[float, ...]:
    """A list parameter of n finite numbers (ParameterError naming it).

    A string is read as YAML first, so that ``<param name="x" value="[1, 2]"/>`` (which roslaunch
    passes as text) and ``$(arg ...)`` values work as well as ``<rosparam>`` lists.
    """
    if isinstance(value, str):
        import yaml

        try:
            value = yaml.safe_load(value)
        except yaml.YAMLError:
            raise P.ParameterError(name, f"must be a list of {n} numbers, got {value!r}") from None
    vals = P.vector(name, value, n)
    if not all(math.isfinite(v) for v in vals):
        raise P.ParameterError(name, "must be finite")
    return vals
