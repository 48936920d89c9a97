# The paper's controlled 3D gait (Fig. 6): tau = tau_lc + tau_spl on level ground.
model:
  type: biped3d
ground:
  slope: 0.0
control:
  terms: [lc, spline_roll]
  energy_feedback:
    zeta: 10.0
    mu: -1.0
    virtual_slope: 0.02
    E0: 0.0
initial:
  q: [0.0, -0.19, 0.38]
  qd: [-0.51, 0.86, -0.4]
  side: right
simulate:
  steps: 20
