# SPDX-License-Identifier: Apache-2.0
# The Kinematics module: forward and leg inverse kinematics against hand-computed poses, the
# floor in the camera frame, frame synchronization and odometry against the simulated robot.
add_executable(test_kinematics
  test_forward_kinematics.cpp
  test_floor_plane.cpp
  test_frame_sync.cpp
  test_odometry.cpp)
target_link_libraries(test_kinematics PRIVATE stereowalk_kinematics stereowalk_robot
  stereowalk_scene GTest::gtest_main stereowalk_test_warnings)
gtest_discover_tests(test_kinematics TEST_PREFIX kinematics. DISCOVERY_TIMEOUT 60)
