# SPDX-License-Identifier: Apache-2.0
# The rectification map: the grid against OpenCV's full maps, and the map file.
add_executable(test_rectification test_rectify_map.cpp)
target_link_libraries(test_rectification PRIVATE stereowalk_rectification stereowalk_geometry stereowalk_io
                      opencv_core opencv_imgproc opencv_calib3d GTest::gtest_main
                      stereowalk_test_warnings)
gtest_discover_tests(test_rectification TEST_PREFIX rectification. DISCOVERY_TIMEOUT 60)

# The chain on rendered real cameras: calibration, the grid, the engine's rectifier, accuracy.
add_executable(test_rectified_scenes test_rectified_scenes.cpp)
target_link_libraries(test_rectified_scenes PRIVATE stereowalk_rectification stereowalk_calibration
                      stereowalk_scene stereowalk_eval stereowalk_hls GTest::gtest_main
                      stereowalk_test_warnings)
# Each test renders and calibrates its boards again (one process per test): two tests, and
# COST so that ctest -j starts them early.
gtest_discover_tests(test_rectified_scenes TEST_PREFIX rectification. DISCOVERY_TIMEOUT 60
                     PROPERTIES COST 30)
