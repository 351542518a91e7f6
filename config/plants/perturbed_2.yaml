# Perturbed plant 2 of the robustness grid (issue 11): each coefficient of Table 2's
# 'current work' column times a log-uniform random factor in [0.5, 2]
# (numpy default_rng(11), drawn in the order of the keys; factor after each value).
name: perturbed_2
coefficients:
  X_u: -27.258   # x1.253
  X_udot: -183.224   # x0.732
  X_uu: -131.02   # x0.605
  Y_v: -9.231   # x1.491
  Y_vdot: -735.733   # x1.266
  Y_vv: -493.944   # x1.017
  Z_w: -143.738   # x1.551
  Z_wdot: -504.389   # x1.070
  Z_ww: -369.664   # x1.948
  N_r: -10.33   # x0.664
  N_rdot: -47.723   # x1.077
  N_rr: -67.807   # x0.978
