# SPDX-License-Identifier: Apache-2.0
# The register map: stereo_regs.toml is the single source; gen_regmap.py turns it, at build time,
# into the Verilog, C99 (firmware), C++17 (model, host) and Markdown views under
# ${CMAKE_CURRENT_BINARY_DIR}/generated/stereowalk/regmap/.
#
#   C++:     target_link_libraries(x PRIVATE stereowalk_regmap)
#            #include "stereowalk/regmap/stereo_regs.hpp"
#   C:       #include "stereowalk/regmap/stereo_regs.h"   (same target)
#   Verilog: -I${STEREOWALK_REGMAP_VERILOG_DIR}, `include "stereo_regs.vh" inside the module; a
#            custom command that reads it should DEPEND on ${STEREOWALK_REGMAP_VERILOG_HEADER}
#            and its target add_dependencies(... stereowalk_regmap_gen).
#   RTL:     the register block ${STEREOWALK_REGS_SV} (module stereo_regs) and a second copy of
#            stereo_regs.vh (${STEREOWALK_REGS_VH}) land in the RTL's generated directory
#            ${CMAKE_BINARY_DIR}/rtl/generated (STEREOWALK_HW_TABLES_DIR, the -I and -y of the
#            RTL's Verilator runs and of scripts/lint.sh); target stereowalk_regs_rtl.

if(NOT Python3_EXECUTABLE)
  find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter)
elseif(Python3_VERSION VERSION_LESS 3.11)
  message(FATAL_ERROR "regmap: gen_regmap.py needs Python 3.11 or newer (tomllib); "
                      "found ${Python3_EXECUTABLE} ${Python3_VERSION}")
endif()

set(_regmap_map ${CMAKE_CURRENT_SOURCE_DIR}/stereo_regs.toml)
set(_regmap_gen ${CMAKE_CURRENT_SOURCE_DIR}/gen_regmap.py)
set(_regmap_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/stereowalk/regmap)
set(_regmap_outputs
  ${_regmap_dir}/stereo_regs.vh
  ${_regmap_dir}/stereo_regs.h
  ${_regmap_dir}/stereo_regs.hpp
  ${_regmap_dir}/registers.md)

add_custom_command(
  OUTPUT ${_regmap_outputs}
  COMMAND ${Python3_EXECUTABLE} ${_regmap_gen} ${_regmap_map}
          --verilog ${_regmap_dir}/stereo_regs.vh
          --c ${_regmap_dir}/stereo_regs.h
          --cpp ${_regmap_dir}/stereo_regs.hpp
          --markdown ${_regmap_dir}/registers.md
  DEPENDS ${_regmap_map} ${_regmap_gen}
  COMMENT "Generating the register map from stereo_regs.toml"
  VERBATIM)

# The camera sensor's map (regmap/camera_regs.toml): C for the firmware, C++ for the host and the
# sensor model (namespace stereowalk::regmap::camera), Markdown for docs/camera-registers.md.
set(_camera_map ${CMAKE_CURRENT_SOURCE_DIR}/camera_regs.toml)
set(_camera_outputs
  ${_regmap_dir}/camera_regs.h
  ${_regmap_dir}/camera_regs.hpp
  ${_regmap_dir}/camera-registers.md)
add_custom_command(
  OUTPUT ${_camera_outputs}
  COMMAND ${Python3_EXECUTABLE} ${_regmap_gen} ${_camera_map}
          --c ${_regmap_dir}/camera_regs.h
          --cpp ${_regmap_dir}/camera_regs.hpp --cpp-namespace stereowalk::regmap::camera
          --markdown ${_regmap_dir}/camera-registers.md
  DEPENDS ${_camera_map} ${_regmap_gen}
  COMMENT "Generating the camera sensor register map from camera_regs.toml"
  VERBATIM)

# ALL: the headers (and the Markdown tables, which the docs test compares) exist after any build.
add_custom_target(stereowalk_regmap_gen ALL DEPENDS ${_regmap_outputs} ${_camera_outputs})

add_library(stereowalk_regmap INTERFACE)
add_library(stereowalk::regmap ALIAS stereowalk_regmap)
target_include_directories(stereowalk_regmap INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Interface-library dependencies are followed by every consumer (CMake >= 3.19): the headers are
# generated before anything that links stereowalk_regmap compiles.
add_dependencies(stereowalk_regmap stereowalk_regmap_gen)

set(STEREOWALK_REGMAP_VERILOG_DIR ${_regmap_dir}
    CACHE INTERNAL "Directory of the generated stereo_regs.vh (Verilog include path)")
set(STEREOWALK_REGMAP_VERILOG_HEADER ${_regmap_dir}/stereo_regs.vh
    CACHE INTERNAL "The generated stereo_regs.vh")
set(STEREOWALK_REGMAP_MARKDOWN ${_regmap_dir}/registers.md
    CACHE INTERNAL "The generated registers.md (docs/registers.md must equal it)")
set(STEREOWALK_CAMERA_REGMAP_MARKDOWN ${_regmap_dir}/camera-registers.md
    CACHE INTERNAL "The generated camera-registers.md (docs/camera-registers.md must equal it)")
set(STEREOWALK_REGMAP_C_DIR ${_regmap_dir}
    CACHE INTERNAL "Directory holding the generated C headers stereo_regs.h and camera_regs.h (the include root is two levels up: they are included as stereowalk/regmap/*.h)")

# ---- The register block RTL (stereo_regs.sv) ----------------------------------------------------
# Into the RTL's generated directory, next to stereo_fixed_point.vh. rtl/ is configured after
# regmap/, so the path is spelled here; tests/rtl checks that it is STEREOWALK_HW_TABLES_DIR.
set(_regs_rtl_dir ${CMAKE_BINARY_DIR}/rtl/generated)
set(_regs_rtl_sv ${_regs_rtl_dir}/stereo_regs.sv)
set(_regs_rtl_vh ${_regs_rtl_dir}/stereo_regs.vh)
set(_regs_rtl_command ${Python3_EXECUTABLE} ${_regmap_gen} ${_regmap_map}
    --rtl ${_regs_rtl_sv} --verilog ${_regs_rtl_vh})

add_custom_command(
  OUTPUT ${_regs_rtl_sv} ${_regs_rtl_vh}
  COMMAND ${_regs_rtl_command}
  DEPENDS ${_regmap_map} ${_regmap_gen}
  COMMENT "Generating the register block stereo_regs.sv from stereo_regs.toml"
  VERBATIM)
add_custom_target(stereowalk_regs_rtl ALL DEPENDS ${_regs_rtl_sv} ${_regs_rtl_vh})

# verilate() runs Verilator at configure time already: generate the files now too when they are
# missing or older than the map (python-stdlib only, nothing to build first).
if(NOT EXISTS ${_regs_rtl_sv} OR NOT EXISTS ${_regs_rtl_vh}
   OR ${_regmap_map} IS_NEWER_THAN ${_regs_rtl_sv} OR ${_regmap_gen} IS_NEWER_THAN ${_regs_rtl_sv})
  execute_process(COMMAND ${_regs_rtl_command}
                  RESULT_VARIABLE _regs_rtl_result ERROR_VARIABLE _regs_rtl_error)
  if(NOT _regs_rtl_result EQUAL 0)
    message(FATAL_ERROR "regmap: cannot generate ${_regs_rtl_sv}:\n${_regs_rtl_error}")
  endif()
endif()

set(STEREOWALK_REGS_SV ${_regs_rtl_sv}
    CACHE INTERNAL "The generated register block stereo_regs.sv (module stereo_regs)")
set(STEREOWALK_REGS_VH ${_regs_rtl_vh}
    CACHE INTERNAL "The copy of stereo_regs.vh in the RTL's generated directory")
