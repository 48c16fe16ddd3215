// SPDX-License-Identifier: Apache-2.0
/* The 8051 port's own interface: its start-up and its interrupt service routines. SDCC puts
 * an ISR's vector into the image only when the file with main() sees its prototype, so
 * main.c includes this header. */
#ifndef FW_HAL_MCS51_H
#define FW_HAL_MCS51_H

/* Interrupt numbers (vector address = 8 * n + 3), as TF0_VECTOR and SI0_VECTOR in 8051.h. */
#define HAL_MCS51_TIMER0_IRQ 1
#define HAL_MCS51_SERIAL_IRQ 4
#define HAL_MCS51_TIMER2_IRQ 5 /* requested by software: see hal_mcs51_forward_isr */

/* Timer 0 (1 kHz tick), the UART (timer 2 baud generator, 115200 8N1) and the SCCB pins.
 * Leaves EA off, and ET2 (hal_irq_enable) for fw_init() to turn on. */
void hal_mcs51_init(void);

void hal_mcs51_timer0_isr(void) __interrupt(HAL_MCS51_TIMER0_IRQ);
void hal_mcs51_serial_isr(void) __interrupt(HAL_MCS51_SERIAL_IRQ);
void hal_mcs51_forward_isr(void) __interrupt(HAL_MCS51_TIMER2_IRQ);

#endif /* FW_HAL_MCS51_H */
