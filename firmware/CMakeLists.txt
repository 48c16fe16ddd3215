# SPDX-License-Identifier: Apache-2.0
# The stereo board's microcontroller firmware (C99, 8-bit) and the link protocol it shares with
# the host.
#
#   stereowalk_link_protocol  link_protocol.h + CRC-16 and COBS (C), linked by the host client too
#   stereowalk_firmware_host  firmware/src built for the host with port/host (HAL -> HostHal)
#   port/mcs51                the same sources for an 8051 with SDCC (see port/mcs51/CMakeLists.txt)

add_library(stereowalk_link_protocol STATIC src/link_crc16.c src/link_cobs.c)
target_include_directories(stereowalk_link_protocol PUBLIC include)
target_compile_options(stereowalk_link_protocol PRIVATE -Wall -Wextra -Wpedantic -Wconversion)

set(STEREOWALK_FIRMWARE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fw_rx.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fw_link.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fw_camera.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/link_crc16.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/link_cobs.c
  CACHE INTERNAL "The firmware's portable sources (every port builds these)")

add_library(stereowalk_firmware_host STATIC
  src/fw_rx.c src/fw_link.c src/fw_camera.c port/host/host_port.cpp)
target_include_directories(stereowalk_firmware_host PUBLIC include port/host/include)
target_link_libraries(stereowalk_firmware_host PUBLIC stereowalk_link_protocol stereowalk_regmap)
target_compile_options(stereowalk_firmware_host PRIVATE
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic -Wconversion -Wshadow>
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow>)

add_subdirectory(port/mcs51)
