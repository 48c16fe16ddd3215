# SPDX-License-Identifier: Apache-2.0
# The planner against the MovingAI benchmark (tests/data/movingai) and a brute-force Dijkstra;
# potential margins, shortcuts, goals off the grid; head motion.
add_executable(test_planning test_planner.cpp)
target_link_libraries(test_planning PRIVATE stereowalk_planning stereowalk_io GTest::gtest_main
                      stereowalk_test_warnings)
target_compile_definitions(test_planning PRIVATE STEREOWALK_TEST_DATA="${STEREOWALK_TEST_DATA}")
gtest_discover_tests(test_planning TEST_PREFIX planning. DISCOVERY_TIMEOUT 60)
