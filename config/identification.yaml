# g500 identify: what the fit estimates beside the 12 hydrodynamic coefficients (issue 16;
# README "Parameter estimation").
thruster_time_constant: null   # [s] first-order lag of every thruster's force; null: estimated
estimate_current: true         # a constant current (north, east) per run, as nuisance parameters
poor_relative_se: 0.25         # se / |value| above this: the coefficient is "poorly determined"
