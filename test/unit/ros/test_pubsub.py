"""ros/pubsub.py: the simulation's synchronous publishers."""
from __future__ import annotations

import warnings

import pytest

from g500_onshore.ros.pubsub import synchronous_publisher


class _Rospy:
    """rospy.Publisher's signature and its warning when no queue size is given."""

    def __init__(self) -> None:
        self.made: list[tuple] = []

    def Publisher(self, topic, data_class, queue_size=None, **kwargs):  # noqa: N802 - rospy's name
        if queue_size is None:
            warnings.warn("The publisher should be created with an explicit keyword argument 'queue_size'. "
                          "Please see ...", SyntaxWarning, stacklevel=2)
        self.made.append((topic, data_class, queue_size, kwargs))
        return len(self.made)


def test_no_queue_no_warning_and_the_other_arguments_passed_on() -> None:
    r = _Rospy()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert synchronous_publisher(r, "/clock", int, tcp_nodelay=True, latch=False) == 1
    assert r.made == [("/clock", int, None, {"tcp_nodelay": True, "latch": False})]
    with pytest.warns(SyntaxWarning):                  # only that call is silenced
        r.Publisher("/x", int)


def test_a_queue_size_is_refused() -> None:
    with pytest.raises(TypeError, match="no queue"):
        synchronous_publisher(_Rospy(), "/clock", int, queue_size=10)
