# g500 identify: what the fit estimates beside the 12 hydrodynamic coefficients (issue 16;
# README "Parameter estimation"), and when it refuses the data (issue 22).
thruster_time_constant: null   # [s] first-order lag of every thruster's force; null: estimated
estimate_current: true         # a constant current (north, east) per run, as nuisance parameters

# Flags: a flagged coefficient is marked in the table, the JSON (flagged) and coefficients.yaml
# (flagged:), which then loads as a plant or model only with --accept-flagged; exit status 3.
poor_relative_se: 0.25         # se / |value| above this: "poorly determined", flagged
max_correlation: 0.99          # |correlation| of two coefficients of one DOF above this: both flagged
lag_z: 1.96                    # the thruster lag is reported only when estimate > lag_z se (95 % interval excludes 0)

# Excitation check (trials/ident/excitation.py): the article's runs hold setpoint steps of
# 0.25-1.00 in one DOF at a time. A run failing it is left out; a DOF with no run left is unfit.
min_hold: 3.0                  # [s] a hold: the commanded wrench of the run's excited DOFs constant this long
min_hold_fraction: 0.5         # holds cover at least this fraction of a run
min_levels: 2                  # distinct non-zero held levels per DOF (both signs count)
min_setpoint: 0.25             # the largest held thruster setpoint of a DOF, in magnitude
