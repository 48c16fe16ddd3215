# SPDX-License-Identifier: Apache-2.0
# The simulated world: textured floor, boxes, walls and decals, the stereo head, and a ray-cast
# renderer producing stereo pairs with exact ground truth.
add_library(stereowalk_scene
  src/camera_rig.cpp
  src/texture.cpp
  src/world.cpp
  src/renderer.cpp
  src/scenes.cpp
  src/real_cameras.cpp
  src/checkerboard.cpp)
target_include_directories(stereowalk_scene PUBLIC include)
# stereowalk_calibration: the true calibration's ideal rectification is the one `calibrate` uses.
target_link_libraries(stereowalk_scene PUBLIC Eigen3::Eigen stereowalk_io stereowalk_geometry
  opencv_core
  PRIVATE stereowalk_calibration Threads::Threads stereowalk_warnings)
