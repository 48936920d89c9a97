model:
  type: [compass_gait
