%YAML:1.0
---
# The ROBODEX 2002 stage of the paper's figure 10: 2 m long, 1 m wide, obstacles on it; the robot
# starts at the left end and walks to the right end. Metres, world frame x forward, y left.
name: robodex
start: [ 0.2, 0.5 ]
start_yaw: 0.0
goal: [ 1.8, 0.5 ]
goal_radius: 0.12
floor: { texture: carpet, seed: 7 }
# The stage's rim: low walls the robot must not walk over.
walls:
  - { from: [ -0.05, -0.05 ], to: [ 2.05, -0.05 ], height: 0.06, thickness: 0.04, texture: wood, seed: 2 }
  - { from: [ -0.05, 1.05 ], to: [ 2.05, 1.05 ], height: 0.06, thickness: 0.04, texture: wood, seed: 3 }
  - { from: [ -0.05, -0.05 ], to: [ -0.05, 1.05 ], height: 0.06, thickness: 0.04, texture: wood, seed: 4 }
  - { from: [ 2.05, -0.05 ], to: [ 2.05, 1.05 ], height: 0.06, thickness: 0.04, texture: wood, seed: 5 }
boxes:
  - { centre: [ 0.65, 0.62 ], size: [ 0.20, 0.26, 0.25 ], yaw: 0.2, texture: speckle, seed: 11 }
  - { centre: [ 1.35, 0.30 ], size: [ 0.20, 0.20, 0.35 ], yaw: -0.3, texture: wood, seed: 14 }
  - { centre: [ 1.62, 0.90 ], size: [ 0.16, 0.16, 0.15 ], yaw: 0.5, texture: speckle, seed: 12 }
# A back wall behind the stage, for the camera to see something far.
  - { centre: [ 3.0, 0.5 ], size: [ 0.1, 4.0, 1.2 ], yaw: 0.0, texture: speckle, seed: 13 }
