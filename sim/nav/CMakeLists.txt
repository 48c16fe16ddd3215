# SPDX-License-Identifier: Apache-2.0
# The stereo head of the loop (StereoHead): the simulated board, with the model engine or the
# Verilated RTL (in builds with STEREOWALK_RTL, through stereowalk_board) as its FPGA. A target
# of its own, so that its tests need none of the loop's host stack.
add_library(stereowalk_nav_head src/stereo_head.cpp)
target_include_directories(stereowalk_nav_head PUBLIC include)
target_link_libraries(stereowalk_nav_head PUBLIC stereowalk_board stereowalk_cosim_types
  stereowalk_camera stereowalk_link stereowalk_hls
  PRIVATE stereowalk_regmap stereowalk_video stereowalk_rectification stereowalk_warnings)

# The closed navigation loop: worlds (YAML, random), the robot, the renderer, the engine model,
# the video stream, and the host's perception, mapping and planning, frame by frame.
add_library(stereowalk_nav src/nav_world.cpp src/nav_loop.cpp src/nav_video.cpp)
target_include_directories(stereowalk_nav PUBLIC include)
target_link_libraries(stereowalk_nav PUBLIC stereowalk_scene stereowalk_mapping stereowalk_planning
  stereowalk_hls stereowalk_nav_head stereowalk_robot stereowalk_perception
  PRIVATE stereowalk_kinematics stereowalk_video
  stereowalk_geometry stereowalk_io stereowalk_rectification stereowalk_board opencv_core
  opencv_imgproc opencv_videoio stereowalk_warnings)
