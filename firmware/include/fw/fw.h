// SPDX-License-Identifier: Apache-2.0
/* The stereo board's microcontroller firmware: the serial parameter link to the main CPU
 * (stereowalk/link/link_protocol.h), the FPGA's registers and the camera sensors' registers.
 *
 *   fw_init();                       once, after reset
 *   for (;;) fw_poll();              the main loop
 *   fw_uart_rx_isr(byte, error);     from the UART receive interrupt
 *
 * C99 for an 8-bit CPU: no heap, no recursion, fixed buffers, 8- and 16-bit types. All state
 * is static: one firmware per program (the host port runs one board at a time). */
#ifndef FW_FW_H
#define FW_FW_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FW_VERSION_MAJOR 1u
#define FW_VERSION_MINOR 0u

/* Receive ring buffer, in bytes (a power of two). */
#define FW_RX_RING_SIZE 64u

/* Clears every counter, buffer and the retry memory; touches no hardware register. */
void fw_init(void);

/* Takes what the UART received; executes and answers every complete packet. Calls hal_idle()
 * when there was nothing to do. */
void fw_poll(void);

/* One received byte; `error` non-zero when the UART saw a framing error (no stop bit). Safe
 * to call from an interrupt that fw_poll's hal_irq_disable() holds off. */
void fw_uart_rx_isr(uint8_t byte, uint8_t error);

/* The link's counters (as LINK_CMD_STATUS reports them). */
typedef struct {
  uint16_t packets;        /* requests executed (retries answered again not counted) */
  uint16_t crc_errors;
  uint16_t framing_errors; /* COBS errors, oversized frames, UART framing errors */
  uint16_t overruns;       /* bytes lost because the receive ring was full */
  uint16_t nacks;
  uint16_t retries;        /* requests answered again without executing them */
} fw_counters_t;

void fw_get_counters(fw_counters_t *out);

#ifdef __cplusplus
}
#endif

#endif /* FW_FW_H */
