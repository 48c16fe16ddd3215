# SPDX-License-Identifier: Apache-2.0
# The simulated board end to end: the host's link client over the UART, the firmware as the
# microcontroller, the FPGA (the model engine; with STEREOWALK_RTL also the Verilated RTL) and
# the camera sensors.
add_executable(test_board_link test_board_link.cpp)
target_link_libraries(test_board_link PRIVATE stereowalk_board stereowalk_scene stereowalk_regmap
                      stereowalk_rectification
                      GTest::gtest_main stereowalk_test_warnings)
# COST: the RTL board's map upload test takes ~30 s; started early it overlaps short tests.
gtest_discover_tests(test_board_link TEST_PREFIX board. DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 COST 20)
