# SPDX-License-Identifier: Apache-2.0
# The robot's stereo head (StereoHead): rendered scenes through the simulated board, one frame at
# a time, against the model; with STEREOWALK_RTL also the Verilated RTL against the model engine.
add_executable(test_stereo_head test_stereo_head.cpp)
target_link_libraries(test_stereo_head PRIVATE stereowalk_nav_head stereowalk_board stereowalk_scene
                      stereowalk_video GTest::gtest_main stereowalk_test_warnings)
if(STEREOWALK_RTL)
  target_compile_definitions(test_stereo_head PRIVATE STEREOWALK_TEST_RTL=1)
endif()
gtest_discover_tests(test_stereo_head TEST_PREFIX nav. DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300)

# The worlds and the closed loop (render, board, host stack, robot).
add_executable(test_nav test_nav_world.cpp test_nav_loop.cpp)
target_include_directories(test_nav PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
target_link_libraries(test_nav PRIVATE stereowalk_nav stereowalk_scene stereowalk_io
                      GTest::gtest_main stereowalk_test_warnings)
target_compile_definitions(test_nav PRIVATE STEREOWALK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(STEREOWALK_RTL)
  target_compile_definitions(test_nav PRIVATE STEREOWALK_TEST_RTL=1)
endif()
# The walks take 20-50 s each: started first (COST, as rtl.lint), they overlap the short tests.
gtest_discover_tests(test_nav TEST_PREFIX nav. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST 40)
