# Perturbed plant 3 of the robustness grid (issue 11): each coefficient of Table 2's
# 'current work' column times a log-uniform random factor in [0.5, 2]
# (numpy default_rng(11), drawn in the order of the keys; factor after each value).
name: perturbed_3
coefficients:
  X_u: -17.747   # x0.816
  X_udot: -284.057   # x1.135
  X_uu: -149.947   # x0.693
  Y_v: -9.414   # x1.520
  Y_vdot: -966.74   # x1.664
  Y_vv: -290.211   # x0.598
  Z_w: -88.523   # x0.955
  Z_wdot: -345.977   # x0.734
  Z_ww: -106.483   # x0.561
  N_r: -26.94   # x1.731
  N_rdot: -40.198   # x0.907
  N_rr: -42.562   # x0.614
