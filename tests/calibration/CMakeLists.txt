# SPDX-License-Identifier: Apache-2.0
# Stereo calibration on rendered checkerboards (the simulator's real cameras as the truth), the
# rectification it gives, and the refusal of bad input.
add_executable(test_calibration test_calibration.cpp)
target_link_libraries(test_calibration PRIVATE stereowalk_calibration stereowalk_scene
                      opencv_calib3d opencv_core GTest::gtest_main stereowalk_test_warnings)
gtest_discover_tests(test_calibration TEST_PREFIX calibration. DISCOVERY_TIMEOUT 60)
