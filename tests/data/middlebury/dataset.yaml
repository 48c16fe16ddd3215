%YAML:1.0
---
# `stereowalk evaluate --dataset tests/data/middlebury`: gt.pgm / scale = disparity in px
# (0 = unknown); the scale differs per scene (see README.md).
scale: 4
scenes:
  tsukuba: { scale: 16 }
  venus: { scale: 8 }
  teddy: { scale: 4 }
  cones: { scale: 4 }
