# The rimless wheel (McGeer 1990; Coleman, Chatterjee & Ruina 1997): a 1 kg hub on 8 massless spokes
# of 1 m, rolling down a 0.1 rad slope. Described only through the walker interface
# (include/stridemap/model/rimless_wheel.hpp). Its gait is known in closed form (docs/conventions.md,
# section 11): post-impact rate 1.2244 rad/s, multiplier cos^2(2 alpha) = 0.5 at any slope, and it
# stops rolling below a slope of 0.0682 rad.
model:
  type: rimless_wheel
  spokes: 8
  spoke_length: 1.0
  wheel_mass: 1.0
ground:
  slope: 0.1
initial:
  q: [-0.392699081699]
  qd: [1.2244]
simulate:
  steps: 20
