// SPDX-License-Identifier: Apache-2.0
/* What a port of the firmware provides (port/host for co-simulation, tests and fuzzing,
 * port/mcs51 for a real 8051). The firmware touches hardware only through these. */
#ifndef FW_HAL_H
#define FW_HAL_H

#include <stdint.h>

/* Memory classes: on the 8051 the buffers live in external RAM and the tables in code memory;
 * elsewhere these are empty. */
#if defined(__SDCC_mcs51)
#define FW_XDATA __xdata
#define FW_CODE __code
#else
#define FW_XDATA
#define FW_CODE
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The stereo FPGA's register block (regmap/stereo_regs.toml) on the external bus. */
uint8_t hal_fpga_read(uint8_t address);
void hal_fpga_write(uint8_t address, uint8_t value);

/* Sends one byte on the UART; returns when the transmitter has taken it. */
void hal_uart_send(uint8_t byte);

/* SCCB (I2C-like) register access to the camera sensor at 7-bit address `device`.
 * Return 1 when the sensor acknowledged every byte, 0 otherwise (*value is then 0xFF). */
uint8_t hal_sccb_write(uint8_t device, uint8_t reg, uint8_t value);
uint8_t hal_sccb_read(uint8_t device, uint8_t reg, uint8_t *value);

/* A free-running millisecond counter (wraps at 65536). */
uint16_t hal_millis(void);

/* Interrupts off and on around the main loop's share of the receive ring buffer. */
void hal_irq_disable(void);
void hal_irq_enable(void);

/* Called when the main loop has nothing to do (the 8051 port idles the CPU until the next
 * interrupt; the host port lets simulated time pass). */
void hal_idle(void);

#ifdef __cplusplus
}
#endif

#endif /* FW_HAL_H */
