// SPDX-License-Identifier: Apache-2.0
/* Consistent Overhead Byte Stuffing (Cheshire and Baker, 1999): no 0x00 in the encoded bytes,
 * so 0x00 can end a frame. */
#include "stereowalk/link/link_protocol.h"

uint8_t link_cobs_encode(const uint8_t *in, uint8_t length, uint8_t *out) {
  uint8_t code_at = 0; /* where the current run's code byte goes */
  uint8_t o = 1;
  uint8_t code = 1;
  uint8_t i;
  for (i = 0; i < length; ++i) {
    if (in[i] == 0u) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    } else {
      out[o++] = in[i];
      if (++code == 0xFFu) { /* a full run of 254 bytes: a code byte without a zero */
        out[code_at] = code;
        code_at = o++;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  return o;
}

uint8_t link_cobs_decode(uint8_t *buffer, uint8_t length) {
  uint8_t i = 0;
  uint8_t o = 0;
  while (i < length) {
    const uint8_t code = buffer[i++];
    uint8_t k;
    if (code == 0u) return LINK_COBS_ERROR; /* a delimiter inside the frame */
    for (k = 1; k < code; ++k) {
      if (i >= length) return LINK_COBS_ERROR;
      buffer[o++] = buffer[i++];
    }
    if (code != 0xFFu && i < length) buffer[o++] = 0u;
  }
  return o;
}
