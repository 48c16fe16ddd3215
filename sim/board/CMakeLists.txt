# The simulated stereo board.
#   stereowalk_fpga_registers  the FPGA's register block as software (FpgaRegisters): the
#                              co-simulation's expectation of the RTL, the firmware tests' FPGA
#   stereowalk_board           the UART line; with STEREOWALK_RTL the Board itself: the firmware
#                              (port/host) as its microcontroller, the camera sensors and the
#                              Verilated FPGA
add_library(stereowalk_fpga_registers STATIC src/fpga_registers.cpp)
target_include_directories(stereowalk_fpga_registers PUBLIC include)
target_link_libraries(stereowalk_fpga_registers PUBLIC stereowalk_hls stereowalk_regmap
                      PRIVATE stereowalk_warnings)

add_library(stereowalk_board STATIC src/uart.cpp)
target_include_directories(stereowalk_board PUBLIC include)
target_link_libraries(stereowalk_board PUBLIC stereowalk_fpga_registers PRIVATE stereowalk_warnings)
if(STEREOWALK_RTL)
  target_sources(stereowalk_board PRIVATE src/board.cpp)
  target_link_libraries(stereowalk_board
    PUBLIC stereowalk_cosim stereowalk_camera stereowalk_link stereowalk_firmware_host)
endif()
