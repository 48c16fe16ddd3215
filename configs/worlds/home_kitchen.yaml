%YAML:1.0
---
# A kitchen and a hallway: the robot starts between the counter and the table and leaves by the
# door at the far end into the hallway, turning left. The counter's front is plain white (no
# texture to match). Metres, x forward, y left.
name: home_kitchen
start: [ 0.4, 0.6 ]
start_yaw: 0.0
goal: [ 3.2, 2.3 ]
goal_radius: 0.25
floor: { texture: carpet, seed: 31 }
walls:
  - { from: [ 0.0, 0.0 ], to: [ 3.0, 0.0 ], height: 0.9, thickness: 0.06, texture: speckle, seed: 32 }
  - { from: [ 0.0, 0.0 ], to: [ 0.0, 1.8 ], height: 0.9, thickness: 0.06, texture: speckle, seed: 33 }
  - { from: [ 3.0, 0.0 ], to: [ 3.0, 1.8 ], height: 0.9, thickness: 0.06, texture: wood, seed: 39 }
  # The wall between kitchen and hallway, with a 0.7 m door at x 2.1 .. 2.8.
  - { from: [ 0.0, 1.8 ], to: [ 2.1, 1.8 ], height: 0.9, thickness: 0.08, texture: wood, seed: 39 }
  - { from: [ 2.8, 1.8 ], to: [ 3.0, 1.8 ], height: 0.9, thickness: 0.08, texture: wood, seed: 39 }
  # The hallway beyond.
  - { from: [ 0.0, 2.8 ], to: [ 4.5, 2.8 ], height: 0.9, thickness: 0.06, texture: speckle, seed: 34 }
  - { from: [ 3.0, 1.8 ], to: [ 4.5, 1.8 ], height: 0.9, thickness: 0.06, texture: speckle, seed: 35 }
boxes:
  # The counter along the bottom wall, plain white.
  - { centre: [ 1.6, 0.25 ], size: [ 1.6, 0.45, 0.85 ], yaw: 0.0, texture: white }
  # The table and two chairs.
  - { centre: [ 1.3, 1.25 ], size: [ 0.7, 0.5, 0.70 ], yaw: 0.0, texture: wood, seed: 36 }
  - { centre: [ 0.75, 1.25 ], size: [ 0.3, 0.3, 0.45 ], yaw: 0.2, texture: checker }
  - { centre: [ 1.95, 1.35 ], size: [ 0.3, 0.3, 0.45 ], yaw: -0.3, texture: speckle, seed: 37 }
  # A bin by the door.
  - { centre: [ 2.8, 1.0 ], size: [ 0.25, 0.25, 0.40 ], yaw: 0.0, texture: speckle, seed: 38 }
