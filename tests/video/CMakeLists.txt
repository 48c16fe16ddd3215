# SPDX-License-Identifier: Apache-2.0
# The video output format: reference encoder and decoder (host/video).
add_executable(test_video test_bt656.cpp)
target_link_libraries(test_video PRIVATE stereowalk_video GTest::gtest_main
  stereowalk_test_warnings)
gtest_discover_tests(test_video TEST_PREFIX "video." DISCOVERY_TIMEOUT 60)
