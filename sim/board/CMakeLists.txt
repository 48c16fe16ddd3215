# SPDX-License-Identifier: Apache-2.0
# The simulated stereo board.
#   stereowalk_fpga_registers  the FPGA's register block as software (FpgaRegisters): the
#                              co-simulation's expectation of the RTL, the firmware tests' FPGA
#   stereowalk_board           the Board: the firmware (port/host) as its microcontroller, a
#                              bit-level UART, the camera sensors, and the FPGA: the model
#                              engine always, the Verilated RTL with STEREOWALK_RTL
add_library(stereowalk_fpga_registers STATIC src/fpga_registers.cpp)
target_include_directories(stereowalk_fpga_registers PUBLIC include)
target_link_libraries(stereowalk_fpga_registers PUBLIC stereowalk_hls stereowalk_regmap
                      PRIVATE stereowalk_warnings)

add_library(stereowalk_board STATIC src/uart.cpp src/board.cpp src/model_fpga.cpp src/rtl_fpga.cpp)
target_include_directories(stereowalk_board PUBLIC include)
target_link_libraries(stereowalk_board
  PUBLIC stereowalk_fpga_registers stereowalk_cosim_types stereowalk_camera stereowalk_link
         stereowalk_firmware_host
  PRIVATE stereowalk_video stereowalk_warnings)
# The model engine's registers read what the RTL's would (WINDOW, NUM_UNITS).
target_compile_definitions(stereowalk_board PRIVATE STEREOWALK_ENGINE_UNITS=${STEREOWALK_ENGINE_UNITS}
  STEREOWALK_ENGINE_WIDTH=${STEREOWALK_ENGINE_WIDTH} STEREOWALK_ENGINE_HEIGHT=${STEREOWALK_ENGINE_HEIGHT})
if(STEREOWALK_RTL)
  target_link_libraries(stereowalk_board PRIVATE stereowalk_cosim)
  target_compile_definitions(stereowalk_board PRIVATE STEREOWALK_HAS_RTL=1)
endif()
