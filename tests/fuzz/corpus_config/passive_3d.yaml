# Passive 3D walking on a 0.02 rad slope (paper Fig. 2): no control at all. The roll is not energised
# by gravity, so the walker falls; the periodic gaits that exist are unstable (stridemap analyze).
model:
  type: biped3d
ground:
  slope: 0.02
control:
  terms: []
initial:
  q: [0.0, -0.19, 0.38]
  qd: [-0.51, 0.86, -0.4]
  side: right
section:
  map: stride
simulate:
  steps: 20
