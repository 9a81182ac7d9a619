%YAML:1.0
---
profile: false
ball:
  classes: [ball]
  morphology: [erode, dilate]
  min_pixels: 9
obstacles:
  band_edges_mm: [30, 250, 800, 2500]
  thresholds: [80, 80, 80]
