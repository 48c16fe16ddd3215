# SPDX-License-Identifier: Apache-2.0
# Co-simulation of the engine RTL (Verilator) against the model.

# ---- stereowalk_cosim_bus: the 8051 bus driver (header-only) ------------------------------------
# McuBusDriver<Top> (include/stereowalk/cosim/mcu_bus_driver.hpp) drives a Verilated model's
# mcu_* pins with MOVX reads and writes, timed as rtl/stereo_mcu_bus.sv requires.
add_library(stereowalk_cosim_bus INTERFACE)
add_library(stereowalk::cosim_bus ALIAS stereowalk_cosim_bus)
target_include_directories(stereowalk_cosim_bus INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# ---- end of stereowalk_cosim_bus -----------------------------------------------------------------

# stereowalk_cosim_types: frames in, camera timing, reports out (include/stereowalk/cosim/
# frames.hpp), shared by the co-simulation and the board's model engine; no Verilator.
add_library(stereowalk_cosim_types INTERFACE)
target_include_directories(stereowalk_cosim_types INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stereowalk_cosim_types INTERFACE stereowalk_hls stereowalk_video)

# ---- stereowalk_cosim: the Verilated engine, driven and checked against the model -------------
if(NOT STEREOWALK_RTL)
  return()
endif()
# The engine's synthesis parameters: STEREOWALK_ENGINE_WIDTH/HEIGHT/UNITS (top CMakeLists.txt).
set(_engine_params -GWidth=${STEREOWALK_ENGINE_WIDTH} -GHeight=${STEREOWALK_ENGINE_HEIGHT}
    -GWindow=${STEREOWALK_WINDOW} -GNumUnits=${STEREOWALK_ENGINE_UNITS})

# The verilated engine (see stereowalk_verilated_library). Randomized X and reset values (the
# harness seeds them) so that nothing depends on an uninitialized register; --assert checks the
# RTL's assertions in every co-simulation.
# STEREOWALK_VERILATOR_THREADS > 1 builds a multi-threaded model (Verilator --threads).
set(STEREOWALK_VERILATOR_THREADS 1 CACHE STRING "Threads of the verilated engine model")
# Verilator 5.006 finds too little independent work in this design for two threads and says
# so (UNOPTTHREADS); the model is still built, for measuring.
set(_engine_threads)
set(_engine_thread_args)
if(STEREOWALK_VERILATOR_THREADS GREATER 1)
  set(_engine_threads THREADS ${STEREOWALK_VERILATOR_THREADS})
  set(_engine_thread_args -Wno-UNOPTTHREADS)
endif()
stereowalk_verilated_library(stereowalk_engine_rtl)
add_dependencies(stereowalk_engine_rtl stereowalk_regs_rtl)
verilate(stereowalk_engine_rtl
  PREFIX Vstereo_engine
  TOP_MODULE stereo_engine
  SOURCES ${STEREOWALK_RTL_DIR}/lint.vlt ${STEREOWALK_ENGINE_SOURCES}
  INCLUDE_DIRS ${STEREOWALK_HW_TABLES_DIR}
  TRACE_FST
  ${_engine_threads}
  # The waveform leaves out RAM contents (arrays over 64 words); the rest is ~10 kB a cycle,
  # so the harness dumps a window of cycles.
  VERILATOR_ARGS -Wall --assert --x-assign unique --x-initial unique -O3 --trace-max-array 64
                 ${_engine_thread_args} ${_engine_params})

add_library(stereowalk_cosim STATIC src/engine_cosim.cpp)
target_include_directories(stereowalk_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stereowalk_cosim
  PUBLIC stereowalk_cosim_types
  PRIVATE stereowalk_engine_rtl stereowalk_cosim_bus stereowalk_regmap stereowalk_fpga_registers
          stereowalk_rectification stereowalk_warnings)
target_compile_definitions(stereowalk_cosim PRIVATE
  STEREOWALK_ENGINE_WIDTH=${STEREOWALK_ENGINE_WIDTH}
  STEREOWALK_ENGINE_HEIGHT=${STEREOWALK_ENGINE_HEIGHT}
  STEREOWALK_ENGINE_WINDOW=${STEREOWALK_WINDOW}
  STEREOWALK_ENGINE_UNITS=${STEREOWALK_ENGINE_UNITS})
