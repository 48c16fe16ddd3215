# SPDX-License-Identifier: Apache-2.0
# The host's link client against the firmware's host build, with a line that loses, corrupts
# and injects frames (no RTL: runs under the sanitizers too).
add_executable(test_link_client test_link_client.cpp)
target_link_libraries(test_link_client PRIVATE stereowalk_link stereowalk_firmware_host
                      stereowalk_board GTest::gtest_main stereowalk_test_warnings)
gtest_discover_tests(test_link_client TEST_PREFIX link. DISCOVERY_TIMEOUT 60)
