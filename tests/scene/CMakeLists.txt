# SPDX-License-Identifier: Apache-2.0
# Scene renderer: ground truth, determinism, photo-consistency, textures, occlusion, CLI files;
# real cameras (lens model, true calibration, rectified truth).
include(GoogleTest)
add_executable(test_scene
  test_camera_rig.cpp
  test_renderer.cpp
  test_textures.cpp
  test_scenes.cpp
  test_real_cameras.cpp)
target_link_libraries(test_scene PRIVATE stereowalk_scene stereowalk_calibration stereowalk_io
  opencv_core
  GTest::gtest_main stereowalk_warnings)
gtest_discover_tests(test_scene TEST_PREFIX "scene." DISCOVERY_TIMEOUT 60)
