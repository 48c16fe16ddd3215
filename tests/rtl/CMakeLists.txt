# Verilator testbenches of rtl/, bit for bit against the model's stage functions, and the lint.
include(GoogleTest)

# -Wall: any lint warning fails the Verilator run (warnings are fatal). Randomized X and reset
# values (seeded by the testbench), so that nothing depends on an uninitialized register.
set(_rtl_verilator_args -Wall --x-assign unique --x-initial unique
    "-GLutFile=\"${STEREOWALK_HW_TABLES_DIR}/stereo_rsqrt_lut.memh\"")

# The verilated model is a library of its own, compiled without the project's warning flags
# (Verilator's runtime is not -Wextra clean) and included as a system library.
function(stereowalk_rtl_test name top)
  add_library(${name}_model STATIC)
  set_target_properties(${name}_model PROPERTIES SYSTEM ON)
  add_dependencies(${name}_model stereowalk_hw_tables)
  verilate(${name}_model
    PREFIX V${top}
    TOP_MODULE ${top}
    SOURCES ${STEREOWALK_RTL_DIR}/lint.vlt ${STEREOWALK_RTL_SOURCES_${top}}
    INCLUDE_DIRS ${STEREOWALK_HW_TABLES_DIR}
    VERILATOR_ARGS ${_rtl_verilator_args} ${STEREOWALK_RTL_ARGS_${top}})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${name}_model stereowalk_hls GTest::gtest_main
    stereowalk_test_warnings ${ARGN})
  gtest_discover_tests(${name} TEST_PREFIX "rtl." DISCOVERY_TIMEOUT 60)
endfunction()

set(STEREOWALK_RTL_SOURCES_stereo_rsqrt
  ${STEREOWALK_RTL_DIR}/stereo_rsqrt_rom.sv
  ${STEREOWALK_RTL_DIR}/stereo_rsqrt.sv)
set(STEREOWALK_RTL_ARGS_stereo_rsqrt -GSideBits=32)  # the testbench tags each input
stereowalk_rtl_test(test_rsqrt stereo_rsqrt)

set(STEREOWALK_RTL_SOURCES_stereo_pixel_finish
  ${STEREOWALK_RTL_DIR}/stereo_rsqrt_rom.sv
  ${STEREOWALK_RTL_DIR}/stereo_rsqrt.sv
  ${STEREOWALK_RTL_DIR}/stereo_normalize_score.sv
  ${STEREOWALK_RTL_DIR}/stereo_pixel_finish.sv)
stereowalk_rtl_test(test_pixel_finish stereo_pixel_finish stereowalk_io)
target_compile_definitions(test_pixel_finish PRIVATE
  STEREOWALK_TEST_DATA="${STEREOWALK_TEST_DATA}")

# Verilator -Wall and Yosys synthesis over rtl/, on this build's generated include and table.
add_test(NAME rtl.lint COMMAND ${PROJECT_SOURCE_DIR}/scripts/lint.sh ${STEREOWALK_HW_TABLES_DIR})
