# SPDX-License-Identifier: Apache-2.0
add_executable(test_hls test_fixed_point.cpp test_stereo_model.cpp test_model_accuracy.cpp
  test_rectify.cpp)
target_link_libraries(test_hls PRIVATE stereowalk_hls stereowalk_reference stereowalk_scene
  stereowalk_io stereowalk_eval stereowalk_engine_config GTest::gtest_main opencv_calib3d stereowalk_test_warnings)
target_compile_definitions(test_hls PRIVATE STEREOWALK_TEST_DATA="${STEREOWALK_TEST_DATA}"
  STEREOWALK_CONFIGS="${PROJECT_SOURCE_DIR}/configs")
gtest_discover_tests(test_hls TEST_PREFIX "hls." DISCOVERY_TIMEOUT 60)
