# Planar compass gait (Goswami, Thuilot & Espiau 1998): legs m = 5 kg at the midpoints of 1 m legs,
# hip mass 10 kg, on a 3 degree slope, where the passive gait is a stable period-1 limit cycle.
model:
  type: compass_gait
  leg_mass: 5.0
  hip_mass: 10.0
  a: 0.5
  b: 0.5
ground:
  slope: 0.0523598775598   # 3 deg
initial:
  q: [-0.271, 0.542]
  qd: [1.092, -0.715]
simulate:
  steps: 20
