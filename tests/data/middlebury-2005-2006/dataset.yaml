%YAML:1.0
---
# `stereowalk evaluate --dataset tests/data/middlebury-2005-2006`: gt.png / 3 = disparity in px
# (0 = unknown), in every scene (see README.md).
scale: 3
