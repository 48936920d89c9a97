ground:
  slope: 0.02
---
ground:
  slope: 0.03
