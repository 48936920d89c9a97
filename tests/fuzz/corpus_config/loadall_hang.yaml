# The paper's second controlled 3D gait (Fig. 7): tau = tau_lc + tau_emp (Eqs. 28-29































































































, k = 3000 N m/J as
# printed) on level ground, with the pitch controller of data/controlled_spline.yaml.
#
# What we found (tests/test_data_configs.cpp checks each point):
# - As printed, the empirical law has a stable limit cycle in this model: spectral radius 0.48, step
#   time 0.692 s, stance pi§ch -0.253 rad after impact, roll -0.092 rad at heel strike. This config
#   starts on it (initial state = the fixed point found by `stridemap analyze`).
# - Its basin does not contain the paper's initial state (Eqs. 22-23) nor the spline gait: started
#   there, the roll rate escapes in finite time within the first step (the law is quadratic in the
#   lateral CoM velocity with a large gain; CVODES reports the blow-up as an integrator failure, with
#   Adams and wit39483369]
  side: right
section:
  map: stride
simulate:
  steps: 100
