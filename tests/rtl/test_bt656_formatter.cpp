// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_bt656_formatter.sv at the engine's size (352x288, the build's window, 2048-deep
// FIFO): the testbench is bt656_formatter_tb.hpp, the sizes come from tests/rtl/CMakeLists.txt.
#define STEREOWALK_TB_SUITE Bt656Formatter
#include "bt656_formatter_tb.hpp"
