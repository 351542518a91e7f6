"""The operator's joystick as the arbiter needs it: checked messages, button presses, a wrench.

:class:`JoystickInput` looks at each :class:`~g500_onshore.records.JoySample` once (in
arrival order) and

* ignores a malformed one -- too few axes/buttons, non-finite or |axis| > 1, a non-finite
  or backwards stamp -- counting it and keeping the last warning, and never raises; an
  ignored message does not refresh :attr:`JoystickInput.valid_stamp` (so a stream of garbage
  ends in "joystick lost" in the arbiter);
* maps the axes of a valid one to the body wrench [X, Y, Z, N] (:func:`joystick_wrench`);
* reports the button presses it carries (:class:`Presses`). A press is the button down in a
  message whose previous valid message had it up, or down in the first valid message ever:
  the joystick driver publishes on change, so the operator's first message may already carry
  the press, and in an emergency the first press must act. A button held down does not press
  again. (A take-control button stuck down at start takes control: the safe direction, the
  operator's neutral axes mean zero thrust.)

Nothing here reads a clock: stamps come with the samples.
"""
from __future__ import annotations

import math
from typing import Any, NamedTuple, Sequence

from ..params import JoystickSettings

__all__ = ["Presses", "JoystickInput", "joystick_wrench"]

_isfinite = math.isfinite


def _deadband(a: float, db: float) -> float:
    m = abs(a)
    if m <= db:
        return 0.0
    return math.copysign((m - db) / (1.0 - db), a)


def joystick_wrench(axes: Sequence[float], settings: JoystickSettings) -> tuple[float, float, float, float]:
    """Body wrench [X, Y, Z, N] from Joy axes.

    Each of surge/sway/heave/yaw: sign * max_wrench * deadband(axes[index]) (the deadband
    rescaled so that the output is continuous). The caller has checked the axes (finite,
    |a| <= 1, enough of them).
    """
    db = settings.deadband
    sg = settings.signs
    mw = settings.max_wrench
    ix = settings.axes
    # "+ 0.0" turns -0.0 into 0.0
    return (sg[0] * mw[0] * _deadband(axes[ix[0]], db) + 0.0, sg[1] * mw[1] * _deadband(axes[ix[1]], db) + 0.0,
            sg[2] * mw[2] * _deadband(axes[ix[2]], db) + 0.0, sg[3] * mw[3] * _deadband(axes[ix[3]], db) + 0.0)


class Presses(NamedTuple):
    """The button presses a valid message carries (module docstring: what counts as one)."""

    take_control: bool
    stop: bool


_NONE = Presses(False, False)


class JoystickInput:
    """Validation, axes mapping and button presses of one joystick stream (module docstring)."""

    def __init__(self, settings: JoystickSettings) -> None:
        self.settings = settings
        self.reset()

    def reset(self) -> None:
        self.last_stamp = -math.inf                 # stamp of the newest message looked at (valid or not)
        self.valid_stamp: float | None = None       # stamp of the newest valid message
        self.wrench: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        self.malformed = 0
        self.last_warning = ""
        # as if released before the first message: a first message with a button down presses it
        self._take_control_prev = False
        self._stop_prev = False
        self._last_obj: Any = None

    def _warn(self, text: str) -> None:
        self.malformed += 1
        self.last_warning = "joystick message ignored: " + text

    def feed(self, joy: Any) -> Presses | None:
        """Look at ``joy``: the presses it carries, or None when it is ignored (malformed, or
        the same message again). Never raises."""
        js = self.settings
        if joy is self._last_obj:
            return None                     # the same message object again
        self._last_obj = joy
        try:
            stamp = float(joy.stamp)
            axes = joy.axes
            buttons = joy.buttons
        except (AttributeError, TypeError, ValueError):
            self._warn("not a joystick sample")
            return None
        if stamp == self.last_stamp:
            return None                     # the same message again: nothing new
        if not _isfinite(stamp):
            self._warn(f"non-finite stamp {stamp!r}")
            return None
        if stamp < self.last_stamp:
            self._warn(f"stamp {stamp:.3f} older than the previous {self.last_stamp:.3f}")
            return None
        self.last_stamp = stamp
        try:
            n_axes, n_buttons = len(axes), len(buttons)
        except TypeError:
            self._warn("axes/buttons are not sequences")
            return None
        if n_axes < js.min_axes or n_buttons < js.min_buttons:
            self._warn(f"{n_axes} axes / {n_buttons} buttons, need at least {js.min_axes} / {js.min_buttons}")
            return None
        try:
            vals = [float(a) for a in axes]
            tc = bool(buttons[js.button_take_control])
            st = bool(buttons[js.button_stop])
        except (TypeError, ValueError):
            self._warn("axes or buttons are not numbers")
            return None
        for i, a in enumerate(vals):
            if not _isfinite(a):
                self._warn(f"axis {i} is {a!r}")
                return None
            if abs(a) > 1.0:
                self._warn(f"axis {i} = {a:g} outside [-1, 1]")
                return None
        self.valid_stamp = stamp
        self.wrench = joystick_wrench(vals, js)
        presses = Presses(tc and not self._take_control_prev, st and not self._stop_prev)
        self._take_control_prev, self._stop_prev = tc, st
        return presses if presses.take_control or presses.stop else _NONE
