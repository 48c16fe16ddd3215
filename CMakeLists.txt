# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(stereowalk VERSION 0.1.0 LANGUAGES C CXX)

# Stereo head (RTL + bit-accurate model), firmware and navigation host of Sabe et al. (QRIO).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STEREOWALK_NATIVE "Compile for the build machine's CPU (-march=native); results stay bit-exact" ON)
option(STEREOWALK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STEREOWALK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STEREOWALK_BUILD_BENCH "Build the Google Benchmark targets" ON)
# The Verilated RTL: its tests, the co-simulation, `stereowalk cosim` and `match --engine rtl`.
# The asan preset turns it off (generated code, slow to build twice; the release run covers it).
option(STEREOWALK_RTL "Build the Verilated RTL, its tests and the co-simulation" ON)
# The matching window is fixed at synthesis in the RTL; the model follows the same setting.
set(STEREOWALK_WINDOW 9 CACHE STRING "Cost aggregation window side (odd, 5..11), fixed at synthesis")
set_property(CACHE STEREOWALK_WINDOW PROPERTY STRINGS 5 7 9 11)
# The engine's other synthesis parameters (the defaults are the paper's: 352x288, 64 units): the
# RTL's, and the model engine's on the simulated board, which must look the same.
set(STEREOWALK_ENGINE_WIDTH 352 CACHE STRING "Engine image width (RTL parameter Width)")
set(STEREOWALK_ENGINE_HEIGHT 288 CACHE STRING "Engine image height (RTL parameter Height)")
set(STEREOWALK_ENGINE_UNITS 64 CACHE STRING "Parallel matching units (RTL parameter NumUnits)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_library(stereowalk_warnings INTERFACE)
target_compile_options(stereowalk_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)
if(STEREOWALK_NATIVE)
  add_compile_options(-march=native)
endif()
if(STEREOWALK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(regmap)
add_subdirectory(hls_cpp)
add_subdirectory(rtl)
add_subdirectory(firmware)
add_subdirectory(host)
add_subdirectory(sim)

if(STEREOWALK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(STEREOWALK_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
