# SPDX-License-Identifier: Apache-2.0
# The egocentric occupancy grid (against a brute-force world grid), registration against it
# (known turns and shifts), map_server files and the figure-11 PNG.
add_executable(test_mapping test_occupancy_grid.cpp test_scan_match.cpp test_map_files.cpp)
target_link_libraries(test_mapping PRIVATE stereowalk_mapping stereowalk_io
                      GTest::gtest_main stereowalk_test_warnings)
gtest_discover_tests(test_mapping TEST_PREFIX mapping. DISCOVERY_TIMEOUT 60)
