# SPDX-License-Identifier: Apache-2.0
# The floor by randomized Hough transform and the point classes: synthetic planes, and rendered
# scenes through the engine model against the renderer's ground truth.
add_executable(test_perception test_floor.cpp test_edge_filter.cpp test_speckle_filter.cpp
               test_view_registration.cpp)
target_link_libraries(test_perception PRIVATE stereowalk_perception stereowalk_floor_eval
                      stereowalk_scene stereowalk_hls
                      GTest::gtest_main stereowalk_test_warnings)
gtest_discover_tests(test_perception TEST_PREFIX perception. DISCOVERY_TIMEOUT 60)
