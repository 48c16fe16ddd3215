# SPDX-License-Identifier: Apache-2.0
# The RTL of the stereo engine.
#
# hls_cpp/tools/gen_hw_tables turns fixed_point.hpp into the Verilog view of the formats, at
# build time, into ${STEREOWALK_HW_TABLES_DIR}:
#   stereo_fixed_point.vh    localparams, `include'd inside every module (-I this dir)
# Custom commands that read them DEPEND on ${STEREOWALK_HW_TABLES} and their targets
# add_dependencies(... stereowalk_hw_tables). Verilator testbenches live in tests/rtl/.

set(_hw_dir ${CMAKE_BINARY_DIR}/rtl/generated)
set(_hw_outputs ${_hw_dir}/stereo_fixed_point.vh)
set(_hw_tool_source ${PROJECT_SOURCE_DIR}/hls_cpp/tools/gen_hw_tables.cpp)

add_executable(gen_hw_tables ${_hw_tool_source})
target_link_libraries(gen_hw_tables PRIVATE stereowalk_hls stereowalk_warnings)

add_custom_command(
  OUTPUT ${_hw_outputs}
  COMMAND gen_hw_tables ${_hw_dir}
  DEPENDS gen_hw_tables
  COMMENT "Generating the RTL's fixed-point include from fixed_point.hpp"
  VERBATIM)
add_custom_target(stereowalk_hw_tables ALL DEPENDS ${_hw_outputs})

# verilate() runs Verilator once at configure time already, before anything is built, so the
# first configure also generates the files (same tool, compiled by try_run; it needs only the
# header-only fixed_point.hpp). The build-time command above keeps them up to date.
if(NOT EXISTS ${_hw_dir}/stereo_fixed_point.vh)
  try_run(_hw_run _hw_compiled
    SOURCES ${_hw_tool_source}
    CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${PROJECT_SOURCE_DIR}/hls_cpp/include"
    CXX_STANDARD 20
    CXX_STANDARD_REQUIRED ON
    COMPILE_OUTPUT_VARIABLE _hw_compile_log
    RUN_OUTPUT_VARIABLE _hw_run_log
    ARGS ${_hw_dir})
  if(NOT _hw_compiled OR NOT _hw_run EQUAL 0)
    message(FATAL_ERROR "rtl: cannot bootstrap gen_hw_tables:\n${_hw_compile_log}\n${_hw_run_log}")
  endif()
endif()

set(STEREOWALK_HW_TABLES_DIR ${_hw_dir}
    CACHE INTERNAL "Directory of the generated stereo_fixed_point.vh")
set(STEREOWALK_HW_TABLES ${_hw_outputs} CACHE INTERNAL "The generated RTL include")
set(STEREOWALK_RTL_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "RTL sources and lint.vlt")

# A static library for a verilate()d model: compiled without the project's warnings
# (Verilator's runtime is not -Wextra clean), seen as a system library by its users, always
# optimized and never instrumented by the sanitizers (generated code; the harnesses that call
# it are ours and stay instrumented). Optional second argument: the optimization level
# (default -O2; the unit testbenches' small models take -O1, which compiles faster).
function(stereowalk_verilated_library name)
  set(_opt -O2)
  if(ARGC GREATER 1)
    set(_opt ${ARGV1})
  endif()
  add_library(${name} STATIC)
  set_target_properties(${name} PROPERTIES SYSTEM ON)
  add_dependencies(${name} stereowalk_hw_tables)
  target_compile_options(${name} PRIVATE ${_opt} -g0
    $<$<BOOL:${STEREOWALK_SANITIZE}>:-fno-sanitize=all>)
endfunction()

# Verilator (Debian's package ships its CMake config in /usr/share/verilator): verilate() for
# the testbenches in tests/rtl/.
if(STEREOWALK_RTL)
  find_package(verilator REQUIRED HINTS $ENV{VERILATOR_ROOT} /usr/share/verilator)
endif()

# Every module of the engine (rtl/stereo_engine.sv and below), in dependency order, with the
# generated register block: for the co-simulation (sim/cosim) and the RTL tests.
set(STEREOWALK_ENGINE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_reset_sync.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_mcu_bus.sv
  ${STEREOWALK_REGS_SV}
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_param_set.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_input_sync.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_census.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_line_delay.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_cost_unit.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_min_search.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_lr_check.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_pixel_finish.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_core.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_result_fifo.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_bt656_formatter.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_rectifier.sv
  ${CMAKE_CURRENT_SOURCE_DIR}/stereo_engine.sv
  CACHE INTERNAL "The engine's RTL sources")
