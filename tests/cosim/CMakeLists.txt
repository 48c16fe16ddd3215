# SPDX-License-Identifier: Apache-2.0
# The engine RTL through all its ports against the model (slow: a 352x288 frame is ~100k clocks).
add_executable(test_engine_cosim test_engine_cosim.cpp)
target_link_libraries(test_engine_cosim PRIVATE stereowalk_cosim stereowalk_scene stereowalk_io
  stereowalk_regmap GTest::gtest_main stereowalk_test_warnings)
target_compile_definitions(test_engine_cosim PRIVATE STEREOWALK_TEST_DATA="${STEREOWALK_TEST_DATA}")
gtest_discover_tests(test_engine_cosim TEST_PREFIX "cosim." DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 900)

add_executable(test_cosim_cli test_cosim_cli.cpp)
target_link_libraries(test_cosim_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
  stereowalk_test_warnings)
target_compile_definitions(test_cosim_cli PRIVATE STEREOWALK_BIN="$<TARGET_FILE:stereowalk>"
  STEREOWALK_TEST_DATA="${STEREOWALK_TEST_DATA}")
add_dependencies(test_cosim_cli stereowalk)
gtest_discover_tests(test_cosim_cli TEST_PREFIX "cosim." DISCOVERY_TIMEOUT 60)
