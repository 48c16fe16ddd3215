# SPDX-License-Identifier: Apache-2.0
# Register-map generator tests (regmap/gen_regmap.py) and the docs/registers.md freshness check.
get_filename_component(_regmap_repo ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_program(STEREOWALK_VERILATOR verilator)
find_program(STEREOWALK_SDCC sdcc)

# Validation errors, and the generated headers checked by cc, c++, sdcc and verilator
# (the last two are skipped when not found).
add_test(NAME regmap.generator
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_gen_regmap.py)
set(_regmap_env
  STEREOWALK_REGMAP_GENERATOR=${_regmap_repo}/regmap/gen_regmap.py
  STEREOWALK_REGMAP_TOML=${_regmap_repo}/regmap/stereo_regs.toml
  CC=${CMAKE_C_COMPILER}
  CXX=${CMAKE_CXX_COMPILER})
if(STEREOWALK_VERILATOR)
  list(APPEND _regmap_env VERILATOR=${STEREOWALK_VERILATOR})
endif()
if(STEREOWALK_SDCC)
  list(APPEND _regmap_env SDCC=${STEREOWALK_SDCC})
endif()
set_tests_properties(regmap.generator PROPERTIES ENVIRONMENT "${_regmap_env}" TIMEOUT 300
                     LABELS regmap)

# docs/registers.md is committed; it must be what the build generated from stereo_regs.toml.
# On failure: cp ${STEREOWALK_REGMAP_MARKDOWN} docs/registers.md
if(NOT STEREOWALK_REGMAP_MARKDOWN)
  message(FATAL_ERROR "tests/regmap needs regmap/ (add_subdirectory(regmap) comes first)")
endif()
add_test(NAME regmap.docs_up_to_date
         COMMAND ${CMAKE_COMMAND} -E compare_files --ignore-eol
                 ${STEREOWALK_REGMAP_MARKDOWN} ${_regmap_repo}/docs/registers.md)
set_tests_properties(regmap.docs_up_to_date PROPERTIES LABELS regmap)
# The same for docs/camera-registers.md and camera_regs.toml.
# On failure: cp ${STEREOWALK_CAMERA_REGMAP_MARKDOWN} docs/camera-registers.md
add_test(NAME regmap.camera_docs_up_to_date
         COMMAND ${CMAKE_COMMAND} -E compare_files --ignore-eol
                 ${STEREOWALK_CAMERA_REGMAP_MARKDOWN} ${_regmap_repo}/docs/camera-registers.md)
set_tests_properties(regmap.camera_docs_up_to_date PROPERTIES LABELS regmap)
