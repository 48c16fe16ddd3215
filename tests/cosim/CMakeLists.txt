# The engine RTL through all its ports against the model (slow: a 352x288 frame is ~100k clocks).
add_executable(test_engine_cosim test_engine_cosim.cpp)
target_link_libraries(test_engine_cosim PRIVATE stereowalk_cosim stereowalk_scene stereowalk_io
  stereowalk_regmap GTest::gtest_main stereowalk_test_warnings)
target_compile_definitions(test_engine_cosim PRIVATE STEREOWALK_TEST_DATA="${STEREOWALK_TEST_DATA}")
gtest_discover_tests(test_engine_cosim TEST_PREFIX "cosim." DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 900)
