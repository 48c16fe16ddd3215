# SPDX-License-Identifier: Apache-2.0
# Camera sensor model: registers and SCCB behaviour, the image model against closed forms, AGC,
# AWB and read noise.
include(GoogleTest)
add_executable(test_camera
  test_sensor_registers.cpp
  test_sensor_image.cpp
  test_sensor_loops.cpp)
target_link_libraries(test_camera PRIVATE stereowalk_camera stereowalk_scene GTest::gtest_main
  stereowalk_test_warnings)
gtest_discover_tests(test_camera TEST_PREFIX "camera." DISCOVERY_TIMEOUT 60)
