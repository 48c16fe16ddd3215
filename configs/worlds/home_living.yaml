%YAML:1.0
---
# A living room and a bedroom behind a texture-poor (plain white) partition wall with a doorway:
# the robot starts by the sofa and walks through the door to the bed. Metres, x forward, y left.
# A plain wall gives the stereo engine nothing to match: the robot must not take unseen floor
# for free floor (see nav_loop.cpp, "cells it looked at and never saw").
name: home_living
start: [ 0.45, 1.0 ]
start_yaw: 0.0
goal: [ 3.7, 1.9 ]
goal_radius: 0.25
floor: { texture: wood, seed: 21 }
walls:
  # The rooms' outer walls (textured wallpaper).
  - { from: [ 0.0, 0.0 ], to: [ 4.6, 0.0 ], height: 0.9, thickness: 0.06, texture: wood, seed: 29 }
  - { from: [ 0.0, 2.8 ], to: [ 4.6, 2.8 ], height: 0.9, thickness: 0.06, texture: wood, seed: 29 }
  - { from: [ 0.0, 0.0 ], to: [ 0.0, 2.8 ], height: 0.9, thickness: 0.06, texture: speckle, seed: 22 }
  - { from: [ 4.6, 0.0 ], to: [ 4.6, 2.8 ], height: 0.9, thickness: 0.06, texture: speckle, seed: 23 }
  # The partition, plain white, with a 0.7 m doorway at y 1.3 .. 2.0.
  - { from: [ 2.4, 0.0 ], to: [ 2.4, 1.3 ], height: 0.9, thickness: 0.08, texture: white }
  - { from: [ 2.4, 2.0 ], to: [ 2.4, 2.8 ], height: 0.9, thickness: 0.08, texture: white }
boxes:
  # Living room: sofa along the top wall, a low table, a chair, a floor cushion.
  - { centre: [ 1.0, 2.45 ], size: [ 0.9, 0.45, 0.40 ], yaw: 0.0, texture: carpet, seed: 24 }
  - { centre: [ 1.1, 1.6 ], size: [ 0.55, 0.40, 0.35 ], yaw: 0.1, texture: wood, seed: 25 }
  - { centre: [ 1.7, 0.55 ], size: [ 0.35, 0.35, 0.45 ], yaw: 0.4, texture: checker }
  - { centre: [ 2.0, 1.25 ], size: [ 0.25, 0.25, 0.10 ], yaw: 0.0, texture: speckle, seed: 26 }
  # Bedroom: the bed along the top wall, a shelf.
  - { centre: [ 3.9, 2.45 ], size: [ 1.0, 0.6, 0.45 ], yaw: 0.0, texture: carpet, seed: 27 }
  - { centre: [ 3.2, 0.35 ], size: [ 0.7, 0.3, 0.8 ], yaw: 0.0, texture: speckle, seed: 28 }
