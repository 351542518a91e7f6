"""The joystick input: presses (the first message counts), validation, the axes mapping."""
from __future__ import annotations

import math

from g500_onshore.gnc.joystick import JoystickInput, Presses, joystick_wrench
from g500_onshore.params import load_bridge
from g500_onshore.records import JoySample

JS = load_bridge().arbiter.joystick


def joy(t, tc=0, stop=0, axes=(0.0,) * 6):
    return JoySample(t, tuple(axes), (tc, stop, 0, 0))


def test_first_message_with_a_button_down_is_a_press():
    j = JoystickInput(JS)
    assert j.feed(joy(0.0, tc=1)) == Presses(True, False)
    assert j.feed(joy(0.1, tc=1)) == Presses(False, False)          # held
    assert j.feed(joy(0.2, tc=0)) == Presses(False, False)          # released
    assert j.feed(joy(0.3, tc=1)) == Presses(True, False)           # pressed again
    assert JoystickInput(JS).feed(joy(0.0, stop=1)) == Presses(False, True)


def test_ignored_messages_return_none_and_keep_the_button_state():
    j = JoystickInput(JS)
    assert j.feed(joy(0.0, tc=1)).take_control
    assert j.feed(JoySample(0.1, (math.nan,) * 6, (0, 0, 0, 0))) is None   # malformed: not a release
    assert j.feed(joy(0.2, tc=1)) == Presses(False, False)
    assert j.malformed == 1 and "axis 0" in j.last_warning
    m = joy(0.3)
    j.feed(m)
    assert j.feed(m) is None                                          # the same object again
    assert j.valid_stamp == 0.3


def test_wrench_of_a_valid_message():
    j = JoystickInput(JS)
    axes = (0.0, 1.0, 0.0, 0.0, 0.0, 0.0)
    j.feed(joy(0.0, axes=axes))
    assert j.wrench == joystick_wrench(axes, JS) and j.wrench[0] == JS.max_wrench[0]
