// SPDX-License-Identifier: Apache-2.0
/* Shared between the firmware's source files; not part of its interface. */
#ifndef FW_INTERNAL_H
#define FW_INTERNAL_H

#include <stdint.h>

#include "fw/fw.h"
#include "fw/fw_hal.h"
#include "stereowalk/link/link_protocol.h"

/* Module state the main loop and the interrupt share or that is not hot lives in external RAM:
 * the 8051's 128 bytes of directly addressable RAM go to SDCC's locals. */
extern FW_XDATA fw_counters_t fw_counters;

/* fw_link.c: executes one decoded frame (any length up to LINK_ENCODED_MAX) and answers it. */
void fw_link_init(void);
void fw_link_handle(FW_XDATA uint8_t *packet, uint8_t length);
void fw_link_poll(void); /* every main-loop pass: forgets a remembered answer past its window */

/* fw_camera.c: sensor register access; each returns LINK_OK or a NACK code. */
void fw_camera_init(void);
void fw_camera_poll(void); /* every main-loop pass: ends restarts that are over */
uint8_t fw_camera_read(uint8_t sensor, uint8_t reg, uint8_t *value);
uint8_t fw_camera_write(uint8_t sensor, uint8_t reg, uint8_t value);

#endif /* FW_INTERNAL_H */
