"""Vehicle layer (SPEC section 9): the plant and its I/O, article Section 2.

* :mod:`.model`     -- the 4-DOF Girona500 model (Eq. 2-11) and its RK4 integrator;
* :mod:`.thrusters` -- Eq. 5-6, allocation with saturation, force <-> setpoint polynomials;
* :mod:`.sensors`   -- the COLA2 navigator's output (NavSts) from the true state, with noise;
* :mod:`.link`      -- the WiFi buoy link (delay, jitter, loss, outages, in order);
* :mod:`.plant`     -- the simulated plant (other coefficients, lag, scale, matrix, buoyancy);
* :mod:`.cola2`     -- the vehicle's COLA2 software (SPEC 12): selector, controller, heartbeat,
  captain, safety supervisor.

Nothing here imports ROS.
"""
from .link import LinkModel
from .model import DEFAULT_DT, DOFS, STATE_NAMES, Girona500Model
from .sensors import NavigationSensor, latlon_to_ned, ned_to_latlon
from .thrusters import SATURATION_MODES, Allocation, ThrusterModel

__all__ = [
    "Girona500Model", "STATE_NAMES", "DOFS", "DEFAULT_DT",
    "ThrusterModel", "Allocation", "SATURATION_MODES",
    "NavigationSensor", "ned_to_latlon", "latlon_to_ned",
    "LinkModel",
]
