# SPDX-License-Identifier: Apache-2.0
# The one user-facing binary: `stereowalk <subcommand>`.
# Parameter files (JSON of register values), shared by the binary and the tests.
add_library(stereowalk_engine_config STATIC engine_config.cpp)
target_include_directories(stereowalk_engine_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stereowalk_engine_config PUBLIC stereowalk_error stereowalk_hls CLI11::CLI11
  PRIVATE stereowalk_regmap nlohmann_json::nlohmann_json stereowalk_warnings)

add_executable(stereowalk main.cpp cmd_render.cpp cmd_match.cpp cmd_evaluate.cpp cmd_link.cpp
  cmd_floor.cpp cmd_evaluate_floor.cpp cmd_plan.cpp cmd_nav.cpp link_script.cpp cmd_calibrate.cpp
  camera_option.cpp cmd_rectify_map.cpp)
# One translation unit per four sources: each subcommand's file spends most of its compile time
# in the same headers (CLI11, OpenCV, Eigen, nlohmann-json), 10-20 s apiece.
set_target_properties(stereowalk PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
# `nav` finds the built-in worlds (configs/worlds) in the source tree.
target_compile_definitions(stereowalk PRIVATE STEREOWALK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(stereowalk PRIVATE stereowalk_engine_config stereowalk_scene stereowalk_hls stereowalk_io stereowalk_eval
  stereowalk_regmap stereowalk_board stereowalk_link stereowalk_perception stereowalk_floor_eval stereowalk_planning stereowalk_mapping stereowalk_nav stereowalk_calibration stereowalk_rectification CLI11::CLI11 nlohmann_json::nlohmann_json opencv_calib3d opencv_core
  stereowalk_warnings)
if(STEREOWALK_RTL)
  # `cosim`, `match --engine rtl` and `link --engine rtl` run the Verilated engine.
  target_sources(stereowalk PRIVATE cmd_cosim.cpp)
  target_link_libraries(stereowalk PRIVATE stereowalk_cosim)
  target_compile_definitions(stereowalk PRIVATE STEREOWALK_HAS_RTL=1)
endif()
