# SPDX-License-Identifier: Apache-2.0
# The firmware (firmware/src through port/host) on a test board: the link protocol, every
# command, and what bad input gets. The libFuzzer target (fuzz_link.cpp) needs clang and is built
# by scripts/fuzz_firmware.sh; here its harness replays the seed corpus (fuzz_corpus/) under the
# same oracle with the project's compiler.
# The FPGA's registers as software (board::FpgaRegisters): their own library where sim/board
# has one, else in stereowalk_board.
if(TARGET stereowalk_fpga_registers)
  set(_fw_test_fpga stereowalk_fpga_registers)
else()
  set(_fw_test_fpga stereowalk_board)
endif()

add_executable(test_firmware_link test_firmware_link.cpp)
target_link_libraries(test_firmware_link PRIVATE stereowalk_firmware_host ${_fw_test_fpga}
  stereowalk_link_protocol GTest::gtest_main stereowalk_test_warnings)
gtest_discover_tests(test_firmware_link TEST_PREFIX "firmware." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS firmware)

add_executable(fuzz_link_replay fuzz_link.cpp fuzz_link_replay.cpp)
target_link_libraries(fuzz_link_replay PRIVATE stereowalk_firmware_host ${_fw_test_fpga}
  stereowalk_link_protocol stereowalk_test_warnings)
add_test(NAME firmware.fuzz_corpus_replay
         COMMAND fuzz_link_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus)
set_tests_properties(firmware.fuzz_corpus_replay PROPERTIES LABELS firmware TIMEOUT 60)
