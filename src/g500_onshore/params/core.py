"""The one way every file of ``config/`` is read, checked and overridden.

* :class:`ParameterError` names the dotted parameter (``vehicle.mass``,
  ``scenario.plant.thrust_scale``, ``bridge.navigation_filter.max_age``) so that a node or a
  command stops at start with one line the user can act on;
* :func:`load_yaml` reads a mapping file; :func:`config_path` finds a file in ``config/``;
* the validators :func:`number`, :func:`optional_number`, :func:`integer`, :func:`index`,
  :func:`boolean`, :func:`mapping`, :func:`vector` and :func:`check_keys` (the unknown-key
  check, written once);
* :func:`apply_overrides` is the one override mechanism: dotted keys (``"link.delay"``,
  ``"timeouts.joystick"``) replace values of a nested mapping, whatever the file.

Nothing here imports ROS.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence, TypeVar

import yaml

__all__ = [
    "CONFIG_DIR",
    "ParameterError",
    "UnknownKeyError",
    "YAMLSyntaxError",
    "config_path",
    "load_yaml",
    "number",
    "optional_number",
    "integer",
    "index",
    "boolean",
    "mapping",
    "vector",
    "required",
    "check_keys",
    "flatten",
    "apply_overrides",
    "parse_with_overrides",
]

T = TypeVar("T")

#: libyaml's safe loader where PyYAML was built with it (the wheels and Debian's package are):
#: the same documents as ``yaml.SafeLoader``, ~10x faster. Every config file a process reads
#: goes through it (a bridge reads several at start-up, a test builds parameters by the
#: hundred: the pure-Python scanner was 3/4 of the arbiter's fuzz test).
SAFE_LOADER: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _config_dir() -> Path:
    env = os.environ.get("G500_CONFIG_DIR")
    if env:
        return Path(env)
    src = Path(__file__).resolve().parents[3] / "config"
    if src.is_dir():
        return src
    alt = Path(__file__).resolve().parents[1] / "config"   # installed layout: share/g500_onshore/config
    return alt if alt.is_dir() else src


#: The package's configuration folder. ``G500_CONFIG_DIR`` overrides it (tests, installs).
CONFIG_DIR = _config_dir()


class ParameterError(ValueError):
    """A parameter or mission value is missing, of the wrong type or out of range.

    ``name`` is the dotted parameter name, e.g. ``"vehicle.mass"``.
    """

    def __init__(self, name: str, message: str) -> None:
        super().__init__(f"parameter '{name}': {message}")
        self.name = name
        self.detail = message


class UnknownKeyError(ParameterError):
    """A key the file's schema does not have (raised by :func:`check_keys`)."""


class YAMLSyntaxError(ParameterError):
    """A file that is not valid YAML, as one line: ``FILE:LINE:COL: <what> is not valid YAML:
    <problem>`` (line and column 1-based, where the parser stopped)."""

    def __init__(self, what: str, path: Path, exc: Exception) -> None:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        context = getattr(exc, "context", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark is not None else str(path)
        detail = " ".join(f"{problem}{f' ({context})' if context else ''}".split())
        ValueError.__init__(self, f"{where}: {what} is not valid YAML: {detail}")
        self.name = what
        self.detail = f"{where}: not valid YAML: {detail}"


def config_path(name: str | os.PathLike[str]) -> Path:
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
        data = yaml.load(text, Loader=SAFE_LOADER)
    except yaml.YAMLError as exc:
        raise YAMLSyntaxError(what, p, exc) from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ParameterError(what, f"{p} must hold a mapping, not {type(data).__name__}")
    return data


# --------------------------------------------------------------------------- validators

def number(name: str, value: Any, *, positive: bool = False, nonneg: bool = False,
           lo: float | None = None, hi: float | None = None) -> float:
    """A finite float (numeric strings accepted), optionally > 0, >= 0 or within [lo, hi]."""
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


def optional_number(name: str, value: Any, **kw: Any) -> float | None:
    """``None`` (YAML ``null``: "off") or a :func:`number`."""
    return None if value is None else number(name, value, **kw)


def integer(name: str, value: Any, *, lo: int | None = None, hi: int | None = None, what: str = "an integer") -> int:
    """An int (not a bool, not a float), optionally within [lo, hi]."""
    if isinstance(value, bool) or not isinstance(value, int) or (lo is not None and value < lo) \
            or (hi is not None and value > hi):
        raise ParameterError(name, f"must be {what}, got {value!r}")
    return int(value)


def index(name: str, value: Any) -> int:
    """A non-negative integer index (a Joy axis or button)."""
    return integer(name, value, lo=0, what="a non-negative integer index")


def boolean(name: str, value: Any) -> bool:
    """``true`` or ``false`` (YAML booleans only)."""
    if not isinstance(value, bool):
        raise ParameterError(name, f"must be true or false, got {value!r}")
    return value


def mapping(name: str, value: Any) -> Mapping[str, Any]:
    """A mapping (``None``: empty)."""
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ParameterError(name, f"must be a mapping, got {type(value).__name__}")
    return value


def vector(name: str, value: Any, n: int | None = None) -> tuple[float, ...]:
    """A list of finite numbers (of length ``n``); element i is named ``name[i]``."""
    if isinstance(value, str) or not isinstance(value, Sequence):
        raise ParameterError(name, f"must be a list of numbers, got {value!r}")
    if n is not None and len(value) != n:
        raise ParameterError(name, f"must have {n} elements, got {len(value)}")
    return tuple(number(f"{name}[{i}]", v) for i, v in enumerate(value))


def required(name: str, m: Mapping[str, Any], key: str) -> Any:
    """``m[key]``, or a ParameterError naming ``name.key`` as missing."""
    if key not in m:
        raise ParameterError(f"{name}.{key}", "missing")
    return m[key]


def check_keys(name: str, m: Mapping[str, Any], known: Iterable[str], what: str = "key") -> None:
    """Every key of ``m`` is one of ``known`` (else an :class:`UnknownKeyError` naming it)."""
    known = set(known)
    unknown = sorted(str(k) for k in set(m) - known)
    if unknown:
        expected = f"; expected one of {', '.join(sorted(known))}" if known else "; this section takes no keys"
        raise UnknownKeyError(f"{name}.{unknown[0]}", f"unknown {what}{expected}")


# --------------------------------------------------------------------------- overrides

def flatten(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A nested mapping -> ``{"a.b.c": value}``: lists and scalars are leaves, an empty mapping
    adds nothing. ``apply_overrides(base, flatten(over))`` merges ``over`` into ``base``
    mapping by mapping."""
    out: dict[str, Any] = {}
    for k, v in data.items():
        key = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, Mapping):
            out.update(flatten(v, key))
        else:
            out[key] = v
    return out


def apply_overrides(data: Mapping[str, Any], overrides: Mapping[str, Any] | None,
                    prefix: str = "") -> dict[str, Any]:
    """A copy of ``data`` with ``{"section.key[.sub]": value}`` applied (sections are created
    when missing; the original mapping is not changed).

    A key without dots replaces a top-level value as a whole. Overriding below a value that
    is not a mapping is a ParameterError naming ``prefix.section``; unknown keys are left to
    the parser's :func:`check_keys` (see :func:`parse_with_overrides`).
    """
    out = dict(data)
    for dotted, value in (overrides or {}).items():
        parts = str(dotted).split(".")
        if not all(parts):
            raise ParameterError(_join(prefix, str(dotted)), "is not a dotted parameter name")
        node = out
        for i, p in enumerate(parts[:-1]):
            child = node.get(p)
            if child is None:
                child = {}
            elif not isinstance(child, Mapping):
                raise ParameterError(_join(prefix, ".".join(parts[:i + 1])),
                                     "is not a mapping; cannot override below it")
            child = dict(child)
            node[p] = child
            node = child
        node[parts[-1]] = value
    return out


def _join(prefix: str, name: str) -> str:
    return f"{prefix}.{name}" if prefix else name


def parse_with_overrides(parse: Callable[[Mapping[str, Any]], T], data: Mapping[str, Any],
                         overrides: Mapping[str, Any] | None, prefix: str) -> T:
    """``parse(apply_overrides(data, overrides))``; an unknown key that came from an override
    is reported under the override's full dotted name (``scenario.linkk.delay``)."""
    merged = apply_overrides(data, overrides, prefix)
    try:
        return parse(merged)
    except UnknownKeyError as exc:
        for k in overrides or {}:
            full = _join(prefix, str(k))
            if full == exc.name or full.startswith(exc.name + "."):
                raise UnknownKeyError(full, exc.detail) from None
        raise
