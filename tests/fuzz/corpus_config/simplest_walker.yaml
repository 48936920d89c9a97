# Garcia, Chatterjee, Ruina & Coleman (1998): the simplest walking model on a slope gamma = 0.009,
# where the long-period gait is stable. Time is dimensionless (units of sqrt(l/g)).
model:
  type: simplest_walker
ground:
  slope: 0.009
initial:
  q: [0.2003, 0.4006]
  qd: [-0.1998, -0.0158]
simulate:
  steps: 20
