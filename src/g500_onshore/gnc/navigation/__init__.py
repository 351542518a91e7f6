"""Navigation filter over the COLA2 navigation received on shore (SPEC section 6).

An extended Kalman filter with a constant-velocity model on the article's 4-DOF state
(Eq. 2), behind a chain of gates that rejects corrupt, stale, duplicated, frozen and outlying
samples. Three modules, one concern each:

* :mod:`.gates` -- the gate chain, :class:`Reason` and :class:`Verdict`;
* :mod:`.model` -- the process model (mid-point kinematics of eta_dot = J(psi) nu), its
  Jacobian and its process noise;
* :mod:`.filter` -- :class:`NavigationFilter`, the fast EKF the product runs, and
  :class:`Estimate`.

filterpy is the test oracle of the fast EKF: the SPEC asks for "an EKF (filterpy)"; the
product's filter is the same EKF written out for the model's sparsity (about 4x cheaper per
sample than filterpy's ``ExtendedKalmanFilter``, measured by ``bench/navigation.py``), and the
tests check it against filterpy's ``KalmanFilter`` and ``ExtendedKalmanFilter`` and a dense
numpy form (``test/unit/gnc/navigation/reference.py``).
"""
from .filter import Estimate, NavigationFilter
from .gates import Reason, Verdict

__all__ = ["Estimate", "NavigationFilter", "Reason", "Verdict"]
