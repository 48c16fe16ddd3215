# SPDX-License-Identifier: Apache-2.0
# host/io: PLY, PFM and OutputSet (images are exercised through the CLI and the model).
add_executable(test_io test_ply.cpp test_pfm.cpp test_output_set.cpp)
target_link_libraries(test_io PRIVATE stereowalk_io GTest::gtest_main stereowalk_test_warnings)
gtest_discover_tests(test_io TEST_PREFIX io. DISCOVERY_TIMEOUT 60)
