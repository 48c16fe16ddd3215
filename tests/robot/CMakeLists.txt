# SPDX-License-Identifier: Apache-2.0
# The simulated humanoid: true joint angles against true poses, sensors (calibration error,
# noise, delivery), head speed, step limits, determinism.
add_executable(test_robot test_robot.cpp)
target_link_libraries(test_robot PRIVATE stereowalk_robot stereowalk_kinematics stereowalk_scene
  GTest::gtest_main stereowalk_test_warnings)
gtest_discover_tests(test_robot TEST_PREFIX robot. DISCOVERY_TIMEOUT 60)
