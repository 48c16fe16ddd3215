add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json stereowalk_io
  opencv_imgcodecs opencv_core
  stereowalk_test_warnings)
target_compile_definitions(test_cli PRIVATE STEREOWALK_BIN="$<TARGET_FILE:stereowalk>"
  STEREOWALK_TEST_DATA="${STEREOWALK_TEST_DATA}")
add_dependencies(test_cli stereowalk)
gtest_discover_tests(test_cli TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)
