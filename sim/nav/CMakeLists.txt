# The closed navigation loop: worlds (YAML, random), the robot, the renderer, the engine model,
# the video stream, and the host's perception, mapping and planning, frame by frame.
add_library(stereowalk_nav src/nav_world.cpp src/nav_loop.cpp)
target_include_directories(stereowalk_nav PUBLIC include)
target_link_libraries(stereowalk_nav PUBLIC stereowalk_scene stereowalk_mapping stereowalk_planning
  stereowalk_hls
  PRIVATE stereowalk_robot stereowalk_kinematics stereowalk_perception stereowalk_video
  stereowalk_geometry stereowalk_io opencv_core stereowalk_warnings)
