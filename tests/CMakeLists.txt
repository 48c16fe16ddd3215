# SPDX-License-Identifier: Apache-2.0
include(GoogleTest)

# Tests count pixels in longs and report ratios as doubles: -Wconversion there is noise.
add_library(stereowalk_test_warnings INTERFACE)
target_compile_options(stereowalk_test_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)

# An independent implementation of the engine's specification, the model's second twin.
add_library(stereowalk_reference STATIC reference/census_reference.cpp)
target_include_directories(stereowalk_reference PUBLIC reference)
target_link_libraries(stereowalk_reference PUBLIC stereowalk_hls PRIVATE stereowalk_warnings)

# Test data copied from ../shared/data (see tests/data/README.md for sources and citations).
set(STEREOWALK_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Every tracked source file carries its licence line (scripts/spdx.py --fix adds it).
add_test(NAME repository.spdx_headers
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/spdx.py ${PROJECT_SOURCE_DIR})
set_tests_properties(repository.spdx_headers PROPERTIES SKIP_RETURN_CODE 77)

add_subdirectory(regmap)
add_subdirectory(hls)
add_subdirectory(eval)
add_subdirectory(scene)
add_subdirectory(camera)
add_subdirectory(cli)
add_subdirectory(video)
add_subdirectory(firmware_mcs51)
add_subdirectory(link)
add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(rectification)
add_subdirectory(kinematics)
add_subdirectory(robot)
add_subdirectory(perception)
add_subdirectory(mapping)
add_subdirectory(planning)
add_subdirectory(firmware)
add_subdirectory(board)
add_subdirectory(nav)
add_subdirectory(calibration)
if(STEREOWALK_RTL)
  add_subdirectory(rtl)
  add_subdirectory(cosim)
endif()
# The formal proofs need Yosys and a solver, not Verilator.
add_subdirectory(formal)
