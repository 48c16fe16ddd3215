// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_bt656_formatter.sv at 40x24, window 5, a 64-deep FIFO: many more frames, flushes
// and replaced frames per second, and a FIFO that fills. Testbench: bt656_formatter_tb.hpp.
#define STEREOWALK_TB_SUITE Bt656FormatterSmall
#include "bt656_formatter_tb.hpp"
