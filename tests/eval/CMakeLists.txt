# SPDX-License-Identifier: Apache-2.0
# The stereo metrics: sparsification against its brute-force twin, pooled metrics.
add_executable(test_eval test_sparsification.cpp test_metrics.cpp)
target_link_libraries(test_eval PRIVATE stereowalk_eval stereowalk_hls GTest::gtest_main
                      stereowalk_test_warnings)
gtest_discover_tests(test_eval TEST_PREFIX eval. DISCOVERY_TIMEOUT 60)
