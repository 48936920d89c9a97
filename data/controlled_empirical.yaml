# The paper's second controlled 3D gait (Fig. 7): tau = tau_lc + tau_emp (Eqs. 28-29, k = 3000 N m/J as
# printed) on level ground, with the pitch controller of data/controlled_spline.yaml.
#
# What we found (tests/test_data_configs.cpp checks each point):
# - As printed, the empirical law has a stable limit cycle in this model: spectral radius 0.48, step
#   time 0.692 s, stance pitch -0.253 rad after impact, roll -0.092 rad at heel strike. This config
#   starts on it (initial state = the fixed point found by `stridemap analyze`).
# - Its basin does not contain the paper's initial state (Eqs. 22-23) nor the spline gait: started
#   there, the roll rate escapes in finite time within the first step (the law is quadratic in the
#   lateral CoM velocity with a large gain; CVODES reports the blow-up as an integrator failure, with
#   Adams and with BDF alike): `stridemap simulate data/controlled_empirical.yaml
#   --set initial.q=[0,-0.19,0.38] --set initial.qd=[-0.51,0.86,-0.4]`.
# - E_f is taken as m_t rdot_Cy^2 / 2 (the printed m_t r_Cy^2 / 2 is not an energy; the text says it
#   "includes the frontal plane velocity only"). The torque sign for right support is +1 (sign -1 falls
#   in the first steps). Lower gains also walk: k = 50 ... 1000 give stable cycles from this state.
model:
  type: biped3d
ground:
  slope: 0.0
control:
  terms: [lc, empirical_roll]
  energy_feedback:
    zeta: 10.0
    mu: -5.32393227185
    virtual_slope: 0.02
    E0: 150.348626733
  empirical_roll:
    k: 3000.0
    sign: 1.0
    coefficients: [-0.0024, -0.5337, 46.79, 151.42, 657.95, -2087.1, -11926.0]
initial:
  q: [-0.0923361852637, -0.252766492587, 0.342192885349]
  qd: [-0.314049949342, 0.62047341338, -0.211239483369]
  side: right
section:
  map: stride
simulate:
  steps: 100
