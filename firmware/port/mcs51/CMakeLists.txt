# SPDX-License-Identifier: Apache-2.0
# The firmware for the stereo board's 8052 (11.0592 MHz, 8 KiB ROM, 256 bytes of internal RAM,
# 1 KiB of external RAM, the FPGA at 0x8000): ${STEREOWALK_FIRMWARE_SOURCES} and this port
# compiled by SDCC into stereowalk_fw.ihx (Intel HEX), and size_report.txt, its size against
# the budget below. Target stereowalk_fw_mcs51 (in ALL) when sdcc is found; skipped otherwise.
#
#   ${STEREOWALK_MCS51_IHX}   the image; ${STEREOWALK_MCS51_MEM} and ${STEREOWALK_MCS51_MAP}
#                             SDCC's memory and linker maps of it
#   tests/firmware_mcs51      firmware.mcs51_budget (the report's check) and
#                             firmware.mcs51_s51_replay (the image in the s51 simulator)

find_program(STEREOWALK_SDCC sdcc)
if(NOT STEREOWALK_SDCC)
  message(STATUS "firmware/port/mcs51: sdcc not found, the 8051 image is not built")
  set(STEREOWALK_MCS51_IHX "" CACHE INTERNAL "")
  return()
endif()

# --model-small: variables in the 128 directly addressable bytes of internal RAM, the fastest
# code (size_report.txt shows how full they are). The port keeps its receive FIFO in a page of
# pdata, which leaves no room for --model-medium's variables.

# The budget: the 8052's ROM and internal RAM, the board's external RAM.
set(STEREOWALK_MCS51_CODE_BUDGET 8192)
set(STEREOWALK_MCS51_IRAM_BUDGET 256)
set(STEREOWALK_MCS51_XRAM_BUDGET 1024)
# What the stack may need at most, counted on the code SDCC 4.2 generates (non-reentrant
# functions keep their locals in data, so the stack holds return addresses and the registers
# pushed around calls and by interrupts):
#   main loop  the deepest chain, main > fw_poll > take_byte > fw_link_handle > execute >
#              fw_camera_read > ready > hal_millis: 14 bytes of return addresses, 8 pushed: 22
#   interrupts the forwarding one (low priority: vector 2, 14 registers saved, fw_uart_rx_isr and
#              mark_error 5): 21; on top of it a high-priority one, the serial one (2 + 5): 7
# 50 in all; the reserve leaves a third more for the firmware to grow. firmware.mcs51_s51_replay
# checks the stack the replay reaches (s51 records the highest SP: 30 bytes) against it.
set(STEREOWALK_MCS51_STACK_RESERVE 68)

execute_process(COMMAND ${STEREOWALK_SDCC} --version OUTPUT_VARIABLE _sdcc_version
                ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" _sdcc_version "${_sdcc_version}")

set(_out ${CMAKE_CURRENT_BINARY_DIR})
set(_ihx ${_out}/stereowalk_fw.ihx)
set(_mem ${_out}/stereowalk_fw.mem)
set(_map ${_out}/stereowalk_fw.map)
set(_report ${_out}/size_report.txt)

set(_sdcc_flags -mmcs51 --model-small --std-c99)
# The sources include "stereowalk/regmap/stereo_regs.h": the directory two above the headers'.
cmake_path(GET STEREOWALK_REGMAP_C_DIR PARENT_PATH _regmap_include)
cmake_path(GET _regmap_include PARENT_PATH _regmap_include)
set(_includes
  -I${CMAKE_CURRENT_SOURCE_DIR}
  -I${PROJECT_SOURCE_DIR}/firmware/include
  -I${PROJECT_SOURCE_DIR}/firmware/src
  -I${_regmap_include})
file(GLOB _headers CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/firmware/include/*/*.h
  ${PROJECT_SOURCE_DIR}/firmware/include/*/*/*.h
  ${PROJECT_SOURCE_DIR}/firmware/src/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(APPEND _headers
  ${STEREOWALK_REGMAP_C_DIR}/stereo_regs.h ${STEREOWALK_REGMAP_C_DIR}/camera_regs.h)

# main.c first: SDCC links the module with main() first.
set(_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/main.c
  ${CMAKE_CURRENT_SOURCE_DIR}/hal_mcs51.c
  ${STEREOWALK_FIRMWARE_SOURCES})
set(_rels "")
foreach(_src IN LISTS _sources)
  get_filename_component(_name ${_src} NAME_WE)
  set(_rel ${_out}/${_name}.rel)
  # fw_uart_rx_isr runs in an interrupt: no local of a function in its file may share overlay
  # RAM with the main loop's (SDCC overlays the locals of functions that call no other).
  set(_extra "")
  if(_name STREQUAL "fw_rx")
    set(_extra --nooverlay)
  endif()
  add_custom_command(
    OUTPUT ${_rel}
    COMMAND ${STEREOWALK_SDCC} ${_sdcc_flags} ${_extra} ${_includes} -c ${_src} -o ${_rel}
    DEPENDS ${_src} ${_headers}
    COMMENT "SDCC ${_name}.c"
    VERBATIM)
  list(APPEND _rels ${_rel})
endforeach()

add_custom_command(
  OUTPUT ${_ihx} ${_mem} ${_map}
  COMMAND ${STEREOWALK_SDCC} ${_sdcc_flags} --iram-size ${STEREOWALK_MCS51_IRAM_BUDGET}
          --xram-loc 0 ${_rels} -o ${_ihx}
  DEPENDS ${_rels}
  COMMENT "SDCC link stereowalk_fw.ihx"
  VERBATIM)

set(STEREOWALK_MCS51_SIZE_REPORT_COMMAND
  ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/size_report.py
  --mem ${_mem} --rel ${_rels}
  --code-budget ${STEREOWALK_MCS51_CODE_BUDGET} --iram-budget ${STEREOWALK_MCS51_IRAM_BUDGET}
  --stack-reserve ${STEREOWALK_MCS51_STACK_RESERVE} --xram-budget ${STEREOWALK_MCS51_XRAM_BUDGET}
  --title "stereowalk_fw.ihx (SDCC ${_sdcc_version}, --model-small, 8052)")
add_custom_command(
  OUTPUT ${_report}
  COMMAND ${STEREOWALK_MCS51_SIZE_REPORT_COMMAND} --output ${_report}
  DEPENDS ${_ihx} ${_mem} ${CMAKE_CURRENT_SOURCE_DIR}/size_report.py
  COMMENT "8051 image size against the budget (size_report.txt)"
  VERBATIM)

add_custom_target(stereowalk_fw_mcs51 ALL DEPENDS ${_report})
add_dependencies(stereowalk_fw_mcs51 stereowalk_regmap_gen)

set(STEREOWALK_MCS51_IHX ${_ihx} CACHE INTERNAL "The 8051 firmware image (Intel HEX)")
set(STEREOWALK_MCS51_MEM ${_mem} CACHE INTERNAL "SDCC's memory map of the 8051 image (.mem)")
set(STEREOWALK_MCS51_MAP ${_map} CACHE INTERNAL "SDCC's linker map of the 8051 image (.map)")
set(STEREOWALK_MCS51_SIZE_REPORT_COMMAND ${STEREOWALK_MCS51_SIZE_REPORT_COMMAND}
    CACHE INTERNAL "size_report.py's command line for the 8051 image (its budget check)")
set(STEREOWALK_MCS51_STACK_RESERVE ${STEREOWALK_MCS51_STACK_RESERVE}
    CACHE INTERNAL "Stack bytes the 8051 image's budget reserves")
