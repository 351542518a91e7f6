"""Parameter estimation of the 12 hydrodynamic coefficients (article Section 2.3, Eq. 12).

* :mod:`.model`: the one-DOF models simulated in the fit (Eq. 3-11 restricted to one DOF);
* :mod:`.data`: one run's measured velocities and commanded wrench, per DOF (from bags or
  in-memory samples);
* :mod:`.fit`: the bounded least squares (Eq. 12) and the standard errors;
* :mod:`.identify`: runs -> result (what could not be identified, held-out validation);
* :mod:`.runs`: the identification runs flown by the simulator (``g500 ident-data``);
* :mod:`.report`: the table, the coefficients YAML, the JSON summary and Figures 4-6.

Nothing here imports rospy.
"""
from __future__ import annotations

from .data import excited_dofs, load_bag_records, records_from_arrays, records_from_samples
from .fit import DofEstimate, FitSettings, damping_curve_error, fit_dof, load_settings, nrmse_fit
from .identify import IdentificationResult, identify_bags, identify_records, validate
from .model import (DOFS, DofRecord, DofSpec, IdentificationError, lagged_force, restoring_force, rigid_inertia,
                    simulate_dof)
from .report import coefficients_yaml, format_table, reference_sets, summary, write_figures, write_outputs
from .runs import (LEVELS, REALISTIC_NOISE, FlownRun, IdentRun, Segment, ThrusterLag, fly_run, hover_setpoints,
                   ident_runs, parse_noise, run_currents, validation_runs, write_ident_data)

__all__ = [
    "DOFS", "DofSpec", "DofRecord", "DofEstimate", "IdentificationResult", "IdentificationError",
    "excited_dofs", "records_from_arrays", "records_from_samples", "load_bag_records", "simulate_dof", "lagged_force",
    "rigid_inertia", "restoring_force", "FitSettings", "load_settings", "fit_dof", "validate", "identify_records", "identify_bags", "nrmse_fit",
    "damping_curve_error", "coefficients_yaml", "format_table", "reference_sets", "summary",
    "write_figures", "write_outputs", "LEVELS", "REALISTIC_NOISE", "Segment", "IdentRun", "FlownRun",
    "ident_runs", "validation_runs", "run_currents", "ThrusterLag", "hover_setpoints", "fly_run", "parse_noise", "write_ident_data",
]
