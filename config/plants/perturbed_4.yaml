# Perturbed plant 4 of the robustness grid (issue 11): each coefficient of Table 2's
# 'current work' column times a log-uniform random factor in [0.5, 2]
# (numpy default_rng(11), drawn in the order of the keys; factor after each value).
name: perturbed_4
coefficients:
  X_u: -27.659   # x1.272
  X_udot: -165.568   # x0.662
  X_uu: -377.563   # x1.745
  Y_v: -4.183   # x0.676
  Y_vdot: -304.114   # x0.523
  Y_vv: -320.677   # x0.660
  Z_w: -74.819   # x0.807
  Z_wdot: -451.336   # x0.958
  Z_ww: -333.262   # x1.756
  N_r: -20.457   # x1.315
  N_rdot: -35.452   # x0.800
  N_rr: -35.503   # x0.512
