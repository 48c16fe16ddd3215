// SPDX-License-Identifier: Apache-2.0
/* The stereo board's microcontroller: an 8052 at 11.0592 MHz (SDCC, --model-small). */
#include <8052.h>

#include "fw/fw.h"
#include "hal_mcs51.h"

void main(void) {
  hal_mcs51_init();
  fw_init();
  EA = 1;
  for (;;) fw_poll();
}
