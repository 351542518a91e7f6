# Hydrodynamic coefficients of Girona500, "previous work" column of Table 2
# (Villa et al. 2021; from the COLA2 simulation package).
name: previous_work
coefficients:
  X_u: -40.0
  X_udot: -90.0
  X_uu: -163.0
  Y_v: -40.0
  Y_vdot: -90.0
  Y_vv: -600.0
  Z_w: -40.0
  Z_wdot: -90.0
  Z_ww: -600.0
  N_r: -10.0
  N_rdot: 0.0
  N_rr: -80.0
