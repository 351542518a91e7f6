# Perturbed plant 1 of the robustness grid (issue 11): each coefficient of Table 2's
# 'current work' column times a log-uniform random factor in [0.5, 2]
# (numpy default_rng(11), drawn in the order of the keys; factor after each value).
name: perturbed_1
coefficients:
  X_u: -12.997   # x0.598
  X_udot: -249.934   # x0.999
  X_uu: -249.122   # x1.151
  Y_v: -3.222   # x0.520
  Y_vdot: -356.602   # x0.614
  Y_vv: -879.087   # x1.811
  Z_w: -51.079   # x0.551
  Z_wdot: -282.047   # x0.599
  Z_ww: -353.337   # x1.862
  N_r: -18.424   # x1.184
  N_rdot: -36.94   # x0.834
  N_rr: -70.468   # x1.016
