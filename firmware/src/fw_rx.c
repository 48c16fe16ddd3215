// SPDX-License-Identifier: Apache-2.0
/* UART receive: the interrupt fills a ring buffer; the main loop assembles frames up to each
 * 0x00 delimiter and hands them to fw_link. A frame that had a UART error, lost a byte to a
 * full ring, or grew past LINK_ENCODED_MAX is dropped whole, and reception resumes clean at
 * the next delimiter. */
#include "fw_internal.h"

#define RING_MASK (FW_RX_RING_SIZE - 1u)
#if (FW_RX_RING_SIZE & RING_MASK) != 0 || FW_RX_RING_SIZE > 128u
#error "FW_RX_RING_SIZE must be a power of two, at most 128"
#endif

FW_XDATA fw_counters_t fw_counters;

/* Written by the interrupt only: ring_head, the data and the error bits at ring_head. */
static FW_XDATA volatile uint8_t ring[FW_RX_RING_SIZE];
static FW_XDATA volatile uint8_t ring_error[FW_RX_RING_SIZE / 8u]; /* a bit per entry */
static volatile uint8_t ring_head; /* next entry the interrupt writes */
static volatile uint8_t ring_tail; /* next entry the main loop reads */

static FW_XDATA uint8_t frame[LINK_ENCODED_MAX];
static uint8_t frame_length;
static uint8_t frame_dropped; /* skip everything up to the next delimiter */

void fw_init(void) {
  uint8_t i;
  hal_irq_disable();
  ring_head = 0;
  ring_tail = 0;
  for (i = 0; i < FW_RX_RING_SIZE / 8u; ++i) ring_error[i] = 0;
  hal_irq_enable();
  frame_length = 0;
  frame_dropped = 0;
  fw_counters.packets = 0;
  fw_counters.crc_errors = 0;
  fw_counters.framing_errors = 0;
  fw_counters.overruns = 0;
  fw_counters.nacks = 0;
  fw_counters.retries = 0;
  fw_link_init();
  fw_camera_init();
}

static void mark_error(uint8_t index) {
  ring_error[index >> 3] |= (uint8_t)(1u << (index & 7u));
}

void fw_uart_rx_isr(uint8_t byte, uint8_t error) {
  const uint8_t next = (uint8_t)((ring_head + 1u) & RING_MASK);
  if (next == ring_tail) {
    /* Full: the byte is lost; the frame of the newest entry is dropped instead. */
    ++fw_counters.overruns;
    mark_error((uint8_t)((ring_head - 1u) & RING_MASK));
    return;
  }
  ring[ring_head] = byte;
  if (error) mark_error(ring_head);
  ring_head = next;
}

void fw_get_counters(fw_counters_t *out) {
  hal_irq_disable(); /* the interrupt counts overruns */
  *out = fw_counters;
  hal_irq_enable();
}

static void take_byte(uint8_t byte, uint8_t error) {
  if (error) {
    if (!frame_dropped) ++fw_counters.framing_errors;
    frame_dropped = 1;
    frame_length = 0;
    return; /* an errored byte is never a delimiter */
  }
  if (byte == LINK_FRAME_DELIMITER) {
    if (!frame_dropped && frame_length > 0u) fw_link_handle(frame, frame_length);
    frame_length = 0;
    frame_dropped = 0;
    return;
  }
  if (frame_dropped) return;
  if (frame_length == LINK_ENCODED_MAX) {
    ++fw_counters.framing_errors; /* oversized */
    frame_dropped = 1;
    frame_length = 0;
    return;
  }
  frame[frame_length++] = byte;
}

void fw_poll(void) {
  uint8_t worked = 0;
  for (;;) {
    uint8_t byte, error, bit;
    hal_irq_disable();
    if (ring_tail == ring_head) {
      hal_irq_enable();
      break;
    }
    byte = ring[ring_tail];
    bit = (uint8_t)(1u << (ring_tail & 7u));
    error = (uint8_t)(ring_error[ring_tail >> 3] & bit);
    ring_error[ring_tail >> 3] &= (uint8_t)~bit;
    ring_tail = (uint8_t)((ring_tail + 1u) & RING_MASK);
    hal_irq_enable();
    take_byte(byte, error);
    worked = 1;
  }
  fw_camera_poll();
  fw_link_poll();
  if (!worked) hal_idle();
}
