// SPDX-License-Identifier: Apache-2.0
/* CRC-16/CCITT-FALSE without a table: the byte-at-a-time form of the 0x1021 polynomial (a few
 * shifts and XORs per byte, so an 8051 keeps up with 115200 baud and needs no code table). */
#include "stereowalk/link/link_protocol.h"

uint16_t link_crc16_update(uint16_t crc, uint8_t byte) {
  uint8_t x = (uint8_t)((crc >> 8) ^ byte);
  x ^= (uint8_t)(x >> 4);
  return (uint16_t)((uint16_t)(crc << 8) ^ (uint16_t)((uint16_t)x << 12) ^
                    (uint16_t)((uint16_t)x << 5) ^ (uint16_t)x);
}

uint16_t link_crc16(const uint8_t *data, uint8_t length) {
  uint16_t crc = 0xFFFFu;
  uint8_t i;
  for (i = 0; i < length; ++i) crc = link_crc16_update(crc, data[i]);
  return crc;
}
