model:
  type: compass_gait
ground:
  slope: .nan
