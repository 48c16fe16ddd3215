# SPDX-License-Identifier: Apache-2.0
# Formal proofs of the RTL (scripts/formal.sh: Yosys's SMT flow, yosys-smtbmc with z3), each by
# k-induction, and for each seeded bug (STEREOWALK_FORMAL_BUG_<NAME>) a check that the proof
# then fails: none is vacuous. Label `formal`; each takes seconds.
find_program(STEREOWALK_YOSYS yosys)
find_program(STEREOWALK_YOSYS_SMTBMC yosys-smtbmc)
find_program(STEREOWALK_Z3 z3)
if(NOT STEREOWALK_YOSYS OR NOT STEREOWALK_YOSYS_SMTBMC OR NOT STEREOWALK_Z3)
  message(STATUS "tests/formal: yosys, yosys-smtbmc or z3 not found (scripts/deps.sh installs "
                 "them): the formal proofs are not registered")
  return()
endif()

# Each proof and the seeded bugs that must break it.
set(_formal_bugs_result_fifo FIFO_FULL FIFO_EMPTY FIFO_POP FIFO_STALL FIFO_ORDER)
set(_formal_bugs_regs BUS_STROBE RO_WRITE RO_READ PARAM_SHADOW PARAM_HOLD PARAM_WHOLE PARAM_GAP
    PENDING)
set(_formal_script ${PROJECT_SOURCE_DIR}/scripts/formal.sh)
foreach(_proof result_fifo regs)
  add_test(NAME formal.${_proof}
    COMMAND ${_formal_script} -g ${STEREOWALK_HW_TABLES_DIR}
            -o ${CMAKE_CURRENT_BINARY_DIR}/${_proof} ${_proof})
  set_tests_properties(formal.${_proof} PROPERTIES LABELS formal TIMEOUT 120)
  foreach(_bug IN LISTS _formal_bugs_${_proof})
    add_test(NAME formal.${_proof}.bug.${_bug}
      COMMAND ${_formal_script} -g ${STEREOWALK_HW_TABLES_DIR}
              -o ${CMAKE_CURRENT_BINARY_DIR}/${_proof}-${_bug} ${_proof} ${_bug})
    set_tests_properties(formal.${_proof}.bug.${_bug} PROPERTIES LABELS formal TIMEOUT 120)
  endforeach()
endforeach()
