# SPDX-License-Identifier: Apache-2.0
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json stereowalk_io
  opencv_imgcodecs opencv_core
  stereowalk_test_warnings)
target_compile_definitions(test_cli PRIVATE STEREOWALK_BIN="$<TARGET_FILE:stereowalk>"
  STEREOWALK_TEST_DATA="${STEREOWALK_TEST_DATA}")
add_dependencies(test_cli stereowalk)
gtest_discover_tests(test_cli TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)

# `evaluate --dataset` on both real data sets (every scene through three matchers; a few s here,
# more on a slow machine or under a sanitizer):
# COST so that ctest -j starts it early.
add_executable(test_evaluate_datasets test_evaluate_datasets.cpp)
target_link_libraries(test_evaluate_datasets PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
  stereowalk_eval stereowalk_io stereowalk_engine_config stereowalk_test_warnings)
target_compile_definitions(test_evaluate_datasets PRIVATE STEREOWALK_BIN="$<TARGET_FILE:stereowalk>"
  STEREOWALK_TEST_DATA="${STEREOWALK_TEST_DATA}")
add_dependencies(test_evaluate_datasets stereowalk)
gtest_discover_tests(test_evaluate_datasets TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 COST 10)
