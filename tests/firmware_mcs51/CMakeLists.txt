# SPDX-License-Identifier: Apache-2.0
# The 8051 image (firmware/port/mcs51): its size against the budget, and its answers to a
# recorded request stream in the s51 simulator against the host build's (s51_replay.py).
# requests.hex is gen_requests.py's output (python3 gen_requests.py > requests.hex).

# requests.hex must be what gen_requests.py makes of the protocol header and the register maps
# today. On failure: python3 tests/firmware_mcs51/gen_requests.py > tests/firmware_mcs51/requests.hex
add_test(NAME firmware.mcs51_requests_up_to_date
         COMMAND ${Python3_EXECUTABLE} -c
                 "import subprocess,sys; a=subprocess.run([sys.executable,sys.argv[1]],capture_output=True,check=True).stdout; b=open(sys.argv[2],'rb').read(); sys.exit(0 if a==b else 'requests.hex is stale: regenerate it with gen_requests.py')"
                 ${CMAKE_CURRENT_SOURCE_DIR}/gen_requests.py ${CMAKE_CURRENT_SOURCE_DIR}/requests.hex)
set_tests_properties(firmware.mcs51_requests_up_to_date PROPERTIES LABELS firmware)

add_executable(firmware_mcs51_host_replay host_replay.cpp)
target_link_libraries(firmware_mcs51_host_replay PRIVATE stereowalk_firmware_host
  stereowalk_regmap stereowalk_test_warnings)

if(NOT STEREOWALK_MCS51_IHX)
  # No sdcc: the tests report a skip (scripts/deps.sh installs sdcc and sdcc-ucsim).
  foreach(_test firmware.mcs51_budget firmware.mcs51_s51_replay)
    add_test(NAME ${_test} COMMAND ${Python3_EXECUTABLE} -c
             "print('SKIP: sdcc not found, no 8051 image'); raise SystemExit(77)")
    set_tests_properties(${_test} PROPERTIES SKIP_RETURN_CODE 77 LABELS firmware)
  endforeach()
  return()
endif()

add_test(NAME firmware.mcs51_budget COMMAND ${STEREOWALK_MCS51_SIZE_REPORT_COMMAND})
set_tests_properties(firmware.mcs51_budget PROPERTIES LABELS firmware)

# s51 is looked up again when the test runs when it was missing here: it skips (77) only then.
find_program(STEREOWALK_S51 s51)
set(_s51 s51)
if(STEREOWALK_S51)
  set(_s51 ${STEREOWALK_S51})
endif()
add_test(NAME firmware.mcs51_s51_replay
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/s51_replay.py
                 --s51 ${_s51} --ihx ${STEREOWALK_MCS51_IHX} --map ${STEREOWALK_MCS51_MAP}
                 --mem ${STEREOWALK_MCS51_MEM}
                 --host-replay $<TARGET_FILE:firmware_mcs51_host_replay>
                 --requests ${CMAKE_CURRENT_SOURCE_DIR}/requests.hex
                 --stack-reserve ${STEREOWALK_MCS51_STACK_RESERVE})
set_tests_properties(firmware.mcs51_s51_replay PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60
                     LABELS firmware)
