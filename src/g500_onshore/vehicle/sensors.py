"""Navigation sensor model: what COLA2's navigator publishes (``cola2_msgs/NavSts``).

The real navigator fuses AHRS, depth sensor, DVL, GPS and USBL in an EKF (article Section
2.1, Figure 1). The product's simulator does not model those sensors one by one: it produces
the navigator's *output* from the true state, with independent Gaussian errors of the
standard deviations in :class:`g500_onshore.params.NavigationNoise`, drawn from a seeded
``numpy.random.Generator`` (deterministic for a given seed and call sequence).

Fields of a :class:`~g500_onshore.records.NavSample` produced here:

* ``north``, ``east``, ``depth`` [m] (+ noise ``position`` on N and E, ``depth`` on D);
* ``yaw`` [rad] wrapped to [-π, π) (+ noise ``yaw_deg``), ``roll = pitch = 0``;
* ``u, v, w`` [m/s]: body velocities *over ground* (the DVL in bottom lock: the model's ν, not
  the velocity through the water) (+ noise ``velocity``); ``r`` [rad/s] (+ ``yaw_rate_deg``);
* ``altitude`` = seabed_depth − measured depth, floored at 0 [m] (flat seabed);
* ``latitude``/``longitude`` [deg] from the measured N, E around the origin, with
  :mod:`g500_onshore.geodesy` (``LocalFrame.fast_latlon``); never exactly (0, 0), COLA2's
  "invalid navigation" mark;
* ``position_variance`` = (σ_N², σ_E², σ_D²), ``orientation_variance`` = (0, 0, σ_ψ²) [rad²].

Geodesy: the product's one conversion, :mod:`g500_onshore.geodesy` (COLA2's local tangent
plane on WGS-84; ``ned_to_latlon``/``latlon_to_ned`` are re-exported here); the sensor uses its
second-order expansion about the origin (below 0.1 mm within 1 km), for speed.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike

from .. import geodesy
from ..geodesy import WGS84_A, WGS84_F, check_origin, earth_radii
from ..params import NavigationNoise, ParameterError
from ..records import NavSample
from .model import _floats

__all__ = ["NavigationSensor", "ned_to_latlon", "latlon_to_ned", "earth_radii",
           "DEFAULT_ORIGIN", "WGS84_A", "WGS84_F"]

#: Origin used by default: the harbour of Sant Feliu de Guíxols (Girona, Spain) [deg].
DEFAULT_ORIGIN = (41.7775, 3.0345)
_PI = math.pi
_TWO_PI = 2.0 * math.pi
#: Samples' worth of Gaussian errors drawn at once (see NavigationSensor.__init__).
_BLOCK = 256


def _check_origin(origin: Sequence[float]) -> tuple[float, float]:
    return check_origin(origin)


def ned_to_latlon(north: float, east: float, origin: Sequence[float] = DEFAULT_ORIGIN) -> tuple[float, float]:
    """NED offsets [m] from ``origin`` (lat, lon) [deg] -> (latitude, longitude) [deg]
    (:func:`g500_onshore.geodesy.ned_to_latlon`, default origin the simulator's)."""
    return geodesy.ned_to_latlon(north, east, origin)


def latlon_to_ned(latitude: float, longitude: float,
                  origin: Sequence[float] = DEFAULT_ORIGIN) -> tuple[float, float]:
    """(latitude, longitude) [deg] -> (north, east) [m] from ``origin``
    (:func:`g500_onshore.geodesy.latlon_to_ned`, default origin the simulator's)."""
    return geodesy.latlon_to_ned(latitude, longitude, origin)


class NavigationSensor:
    """COLA2 navigator output from the simulator's true state (see the module docstring).

    ``noise``: standard deviations; ``seed``: for the Gaussian errors (required, so every
    run says which stream it used); ``origin_latitude``/``origin_longitude`` [deg]: the NED
    origin (default: Sant Feliu de Guíxols harbour); ``seabed_depth`` [m] for the altitude;
    ``frame_id`` for the samples' header.
    """

    def __init__(self, noise: NavigationNoise = NavigationNoise(), *, seed: int,
                 origin_latitude: float = DEFAULT_ORIGIN[0], origin_longitude: float = DEFAULT_ORIGIN[1],
                 seabed_depth: float = 20.0, frame_id: str = "girona500/base_link") -> None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ParameterError("sensor.seed", f"must be a non-negative integer, got {seed!r}")
        for name in ("position", "depth", "yaw_deg", "velocity", "yaw_rate_deg"):
            v = getattr(noise, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0.0):
                raise ParameterError(f"navigation_noise.{name}", f"must be finite and >= 0, got {v!r}")
        try:
            lat0, lon0 = _check_origin((origin_latitude, origin_longitude))
        except ValueError as exc:
            raise ParameterError("sensor.origin", str(exc)) from None
        if not (math.isfinite(seabed_depth) and seabed_depth > 0.0):
            raise ParameterError("sensor.seabed_depth", f"must be finite and > 0, got {seabed_depth!r}")
        self.noise = noise
        self.seed = int(seed)
        self.origin = (lat0, lon0)
        self.seabed_depth = float(seabed_depth)
        self.frame_id = frame_id
        self._rng = np.random.default_rng(self.seed)
        self._latlon = geodesy.LocalFrame(lat0, lon0).fast_latlon
        self._sigma = (float(noise.position), float(noise.position), float(noise.depth),
                       math.radians(noise.yaw_deg), float(noise.velocity), float(noise.velocity),
                       float(noise.velocity), math.radians(noise.yaw_rate_deg))
        self._noisy = any(s > 0.0 for s in self._sigma)
        sp, sd, sy = self._sigma[0], self._sigma[2], self._sigma[3]
        self._pos_var = (sp * sp, sp * sp, sd * sd)
        self._ori_var = (0.0, 0.0, sy * sy)
        # Gaussian errors are drawn in blocks of _BLOCK samples (8 values each): a Generator's
        # standard_normal gives the same stream in one call as in many, so the samples are the
        # same as with one draw of 8 per call (tested), at a fraction of the per-call cost.
        self._noise: list[float] = []
        self._noise_i = 0

    @staticmethod
    def _state(x: ArrayLike | Sequence[float]) -> list[float]:
        xs = _floats("x", x, 8)          # [N, E, D, psi, u, v, w, r]
        if not all(math.isfinite(v) for v in xs):
            raise ValueError(f"x must be finite, got {xs}")
        return xs

    def _sample(self, t: float, xs: Sequence[float], pos_var: tuple[float, float, float],
                ori_var: tuple[float, float, float]) -> NavSample:
        n, e, d, psi, u, v, w, r = xs
        lat0, lon0 = self.origin
        lat, lon = self._latlon(n, e)
        if lat == 0.0 and lon == 0.0:   # never COLA2's invalid mark for valid navigation
            lon = 1e-12
        alt = self.seabed_depth - d
        # positional: NavSample's field order (stamp, north, east, depth, yaw, u, v, w, r,
        # altitude, latitude, longitude, origin_latitude, origin_longitude, roll, pitch,
        # position_variance, orientation_variance, frame_id)
        return NavSample(t, n, e, d, (psi + _PI) % _TWO_PI - _PI, u, v, w, r, alt if alt > 0.0 else 0.0,
                         lat, lon, lat0, lon0, 0.0, 0.0, pos_var, ori_var, self.frame_id)

    def _draw(self) -> list[float]:
        """The next 8 standard normal values of the sensor's stream."""
        i = self._noise_i
        if i >= len(self._noise):
            self._noise = self._rng.standard_normal(8 * _BLOCK).tolist()
            i = 0
        self._noise_i = i + 8
        return self._noise[i:i + 8]

    def measure(self, t: float, x: ArrayLike | Sequence[float]) -> NavSample:
        """A noisy navigation sample at time t [s] (``stamp``) for true state x (8)."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"t must be finite, got {t!r}")
        return self.measure_unchecked(t, self._state(x))

    def measure_unchecked(self, t: float, xs: Sequence[float]) -> NavSample:
        """:meth:`measure` for callers that hand over a finite float time and a sequence of 8
        finite floats (the simulator's RK4 state, checked by the model): no validation."""
        if self._noisy:
            s0, s1, s2, s3, s4, s5, s6, s7 = self._sigma
            z0, z1, z2, z3, z4, z5, z6, z7 = self._draw()
            x0, x1, x2, x3, x4, x5, x6, x7 = xs
            xs = (x0 + s0 * z0, x1 + s1 * z1, x2 + s2 * z2, x3 + s3 * z3, x4 + s4 * z4, x5 + s5 * z5,
                  x6 + s6 * z6, x7 + s7 * z7)
        return self._sample(t, xs, self._pos_var, self._ori_var)

    def truth(self, t: float, x: ArrayLike | Sequence[float]) -> NavSample:
        """The noise-free sample (same fields, zero variances) for true state x at time t."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"t must be finite, got {t!r}")
        return self._sample(t, self._state(x), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
