"""Stand-ins for the ROS side shared by the tests here (no master needed)."""
from __future__ import annotations

from typing import Any, Callable

_NO_DEFAULT = object()


def getter(values: dict) -> Callable[..., Any]:
    """A stand-in for rospy.get_param over a dict of private parameters."""
    def get(name, default=_NO_DEFAULT):
        key = name.lstrip("~")
        if key in values:
            return values[key]
        if default is _NO_DEFAULT:
            raise KeyError(name)
        return default
    return get
