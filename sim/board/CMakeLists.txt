# The simulated stereo board (stereowalk_board): the FPGA's register block as software
# (FpgaRegisters) and the UART line, always; with STEREOWALK_RTL also the Board itself, with
# the firmware (port/host) as its microcontroller, the camera sensors and the Verilated FPGA.
add_library(stereowalk_board STATIC src/fpga_registers.cpp src/uart.cpp)
target_include_directories(stereowalk_board PUBLIC include)
target_link_libraries(stereowalk_board PUBLIC stereowalk_hls stereowalk_regmap
                      PRIVATE stereowalk_warnings)
if(STEREOWALK_RTL)
  target_sources(stereowalk_board PRIVATE src/board.cpp)
  target_link_libraries(stereowalk_board
    PUBLIC stereowalk_cosim stereowalk_camera stereowalk_link stereowalk_firmware_host)
endif()
