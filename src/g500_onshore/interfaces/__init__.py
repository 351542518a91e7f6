"""COLA2 message definitions, shipped once, and the two ways the product uses them.

The ``msg/`` folder beside this file holds the ``cola2_msgs`` definitions of SPEC section 3,
field for field as COLA2 ships them, so that md5sums agree with a real vehicle. From those
files this module builds

* a ``rosbags`` typestore (ROS 1 Noetic types plus ``cola2_msgs/msg/*``) for reading and
  writing bags without ROS (:func:`typestore`), and
* rospy message classes (:func:`rospy_class`): the real ``cola2_msgs`` package when it is
  importable, otherwise classes generated at run time by ``genpy`` from the same text, with
  no build step.

Nothing here imports rospy.
"""
from __future__ import annotations

import functools
import importlib
from pathlib import Path
from typing import Any

__all__ = [
    "MSG_DIR",
    "PACKAGE",
    "MESSAGE_NAMES",
    "typestore",
    "bag_typename",
    "msg_definition",
    "rospy_class",
    "rospy_classes",
    "using_real_cola2_msgs",
]

MSG_DIR = Path(__file__).resolve().parent / "msg"
PACKAGE = "cola2_msgs"
#: Every cola2_msgs type the product ships, by short name.
MESSAGE_NAMES: tuple[str, ...] = tuple(sorted(p.stem for p in MSG_DIR.glob("*.msg")))


def bag_typename(name: str) -> str:
    """``"NavSts"`` or ``"cola2_msgs/NavSts"`` -> the rosbags name ``"cola2_msgs/msg/NavSts"``."""
    if "/" not in name:
        return f"{PACKAGE}/msg/{name}"
    pkg, _, rest = name.partition("/")
    return name if rest.startswith("msg/") else f"{pkg}/msg/{rest}"


def _ros1_name(name: str) -> str:
    return bag_typename(name).replace("/msg/", "/")


@functools.lru_cache(maxsize=1)
def typestore() -> Any:
    """The rosbags typestore: ``Stores.ROS1_NOETIC`` plus the shipped ``cola2_msgs`` types."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC)
    types: dict[str, Any] = {}
    for name in MESSAGE_NAMES:
        text = (MSG_DIR / f"{name}.msg").read_text(encoding="utf-8")
        types.update(get_types_from_msg(text, bag_typename(name)))
    store.register(types)
    return store


def msg_definition(name: str) -> tuple[str, str]:
    """(full ROS 1 message definition with dependencies, md5sum) of a type.

    This is the text a ROS 1 bag's connection header and a TCPROS handshake carry.
    """
    return typestore().generate_msgdef(bag_typename(name), ros_version=1)


@functools.lru_cache(maxsize=1)
def _real_package() -> Any | None:
    try:
        mod = importlib.import_module(f"{PACKAGE}.msg")
    except ImportError:
        return None
    return mod if all(hasattr(mod, n) for n in ("NavSts", "Setpoints")) else None


def using_real_cola2_msgs() -> bool:
    """True when an installed ``cola2_msgs`` Python package provides the classes."""
    return _real_package() is not None


@functools.lru_cache(maxsize=None)
def rospy_class(name: str) -> type:
    """The rospy message class of ``cola2_msgs/<name>`` (also accepts ``std_msgs/Header`` etc.).

    Non-COLA2 types come from their Debian Python packages. COLA2 types come from an
    installed ``cola2_msgs`` when there is one, else from ``genpy.dynamic`` fed with the
    definition built from the shipped ``.msg`` files.
    """
    full = _ros1_name(name)
    pkg, short = full.split("/")
    if pkg != PACKAGE:
        return getattr(importlib.import_module(f"{pkg}.msg"), short)
    real = _real_package()
    if real is not None and hasattr(real, short):
        return getattr(real, short)
    if short not in MESSAGE_NAMES:
        raise KeyError(f"unknown message type {full!r}; shipped: {', '.join(MESSAGE_NAMES)}")
    import genpy.dynamic

    text, md5 = msg_definition(short)
    classes = genpy.dynamic.generate_dynamic(full, text)
    cls = classes[full]
    if cls._md5sum != md5:  # pragma: no cover - would mean genpy and rosbags disagree
        raise RuntimeError(f"md5sum mismatch for {full}: genpy {cls._md5sum} vs rosbags {md5}")
    return cls


def rospy_classes() -> dict[str, type]:
    """All shipped COLA2 types as rospy classes, by short name."""
    return {n: rospy_class(n) for n in MESSAGE_NAMES}
