# SPDX-License-Identifier: Apache-2.0
# The host's stereo camera: camera.yaml and disparity to 3D points, against the renderer's
# ground truth.
add_executable(test_geometry test_stereo_camera.cpp test_lens.cpp)
target_link_libraries(test_geometry PRIVATE stereowalk_geometry stereowalk_scene
                      GTest::gtest_main stereowalk_test_warnings)
gtest_discover_tests(test_geometry TEST_PREFIX geometry. DISCOVERY_TIMEOUT 60)
