# The paper's controlled 3D gait (Fig. 6): tau = tau_lc + tau_spl (Eq. 30 + Eq. 27) on level ground.
# The paper leaves zeta, mu, the virtual slope and E0 unstated. We fix zeta = 10 1/s and the virtual
# slope to the passive slope of Fig. 2 (0.02 rad), and solve for E0 and mu so that the symmetric limit
# cycle has the paper's stance pitch after impact (-0.19 rad) and step time (0.725 s, the spline's t_f):
#   stridemap design data/controlled_spline.yaml --free control.energy_feedback.E0,control.energy_feedback.mu \
#       --target q2=-0.19,step_time=0.725
# Only negative mu works in our sense of q3 (positive mu: the walker falls in the first stride; the
# denominator mu qd2 + qd3 then also crosses zero). The initial state is the designed limit cycle.
model:
  type: biped3d
  m1: 5.0
  m2: 10.0
  m3: 5.0
  l1: 1.0
  l2: 0.3
  l3: 1.0
ground:
  slope: 0.0
control:
  terms: [lc, spline_roll]
  energy_feedback:
    zeta: 10.0
    mu: -5.32393227185
    virtual_slope: 0.02
    E0: 150.348626733
  spline_roll:          # Eq. (26) boundary conditions as printed in the text (right support)
    q1_start: 0.0
    qd1_start: -0.51
    q1_end: 0.0
    qd1_end: 0.63
    duration: 0.725
    kp_rate: 1000.0
    kd_rate: 1000.0
initial:
  q: [0.000847345587477, -0.19, 0.381341321151]
  qd: [-0.540275628865, 0.819416616595, -0.375864423531]
  side: right
section:
  map: stride
simulate:
  steps: 100
