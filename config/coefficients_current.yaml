# Hydrodynamic coefficients of Girona500, "current work" column of Table 2
# (Villa et al. 2021). Units: N s/m, kg, N s^2/m^2 (yaw: N m s, kg m^2, N m s^2).
name: current_work
coefficients:
  X_u: -21.750
  X_udot: -250.184
  X_uu: -216.423
  Y_v: -6.192
  Y_vdot: -580.969
  Y_vv: -485.538
  Z_w: -92.657
  Z_wdot: -471.215
  Z_ww: -189.788
  N_r: -15.560
  N_rdot: -44.297
  N_rr: -69.364
