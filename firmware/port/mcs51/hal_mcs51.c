// SPDX-License-Identifier: Apache-2.0
/* fw/fw_hal.h for an 8052 at 11.0592 MHz (SDCC, --model-small): one machine cycle is 12 clocks,
 * 1.085 us.
 *
 *   FPGA      the stereo engine's registers on the external bus at 0x8000 + address (MOVX;
 *             the FPGA decodes A15; the board's 1 KiB of external RAM sits at 0x0000, its
 *             first page the UART's receive FIFO)
 *   UART      115200 8N1, mode 1, timer 2 as the baud generator (RCAP2 = 0xFFFD:
 *             11059200 / (32 * 3) = 115200 exactly); received by interrupt, sent polled
 *   timer 0   the 1 kHz tick of hal_millis (mode 1, reloaded in its interrupt)
 *   P1.0/P1.1 SCCB SIO_C/SIO_D, bit-banged, open drain (port 1's weak pull-ups plus the bus's)
 *
 * Interrupts, high priority: the UART (serial) and the tick (timer 0); low: timer 2, which
 * software requests to hand received bytes to fw_uart_rx_isr (see the UART section) and
 * which hal_irq_disable masks. fw_uart_rx_isr is the one firmware function an interrupt
 * calls, and only that interrupt calls it; fw_rx.c is compiled with --nooverlay, so no local
 * of a function there shares RAM with the main loop's. */
#include <8052.h>
#include <stdint.h>

#include "fw/fw_hal.h"
#include "fw/fw.h"
#include "hal_mcs51.h"

/* ---- FPGA --------------------------------------------------------------------------------- */

#define FPGA_BASE 0x8000u
static __xdata __at(FPGA_BASE) volatile uint8_t fpga[256];

uint8_t hal_fpga_read(uint8_t address) { return fpga[address]; }

void hal_fpga_write(uint8_t address, uint8_t value) { fpga[address] = value; }

/* ---- Timer 0: milliseconds ---------------------------------------------------------------- */

/* 11059200 / 12 / 1000 = 921.6 machine cycles per millisecond: 922, 0.04 % slow. */
#define T0_PERIOD 922u
#define T0_RELOAD ((uint16_t)(0u - T0_PERIOD))
/* The interrupt starts a few cycles after the overflow, TL0 counting on from 0 meanwhile (less
 * than 100 cycles even behind the serial interrupt, the only one that can delay it). Adding
 * the reload's low byte to TL0 keeps those cycles, so the latency does not stretch the
 * period, and TH0 can simply be loaded (no carry: TL0 + 0x67 < 0x100). T0_READ_WRITE: the
 * count TL0 gains between the ADD that reads it and the MOV that writes it back. */
#define T0_READ_WRITE 1u

static volatile uint16_t millis;

void hal_mcs51_timer0_isr(void) __interrupt(HAL_MCS51_TIMER0_IRQ) {
  TL0 = (uint8_t)(TL0 + (uint8_t)(T0_RELOAD + T0_READ_WRITE));
  TH0 = (uint8_t)(T0_RELOAD >> 8);
  ++millis;
}

uint16_t hal_millis(void) {
  uint16_t now;
  ET0 = 0; /* both bytes of one count: the tick may not fall between them */
  now = millis;
  ET0 = 1;
  return now;
}

/* ---- UART ------------------------------------------------------------------------------- */

/* A byte takes 80 machine cycles at 115200 baud (8 per bit), and the receiver drops the next
 * one if RI is still set when it completes. An interrupt that called fw_uart_rx_isr itself
 * would take about 110: SDCC saves all of bank 0, B, DPTR and PSW (14 pushes, 14 pops) around
 * any call from an interrupt. So the serial interrupt (high priority; about 50 cycles, RI
 * cleared after 30) only moves SBUF into this FIFO and requests the timer 2 interrupt by
 * setting TF2 (timer 2 runs as the baud generator, in which mode the hardware never sets
 * TF2); that one, at low priority and masked by hal_irq_disable (ET2), hands the bytes to
 * fw_uart_rx_isr, about 50 cycles each. Together that is more than the 80 a byte takes: in a
 * burst at the full line rate the bytes pile up here and the main loop waits (s51: 20 to 30
 * of a 40-byte request's bytes at a time). A request is at most LINK_ENCODED_MAX + 1 = 40
 * bytes and the host sends the next one after the answer; a whole page takes bursts of some
 * hundreds (the firmware's own ring, 64 bytes, is the limit for a host that does not wait).
 *
 * The page is pdata (MOVX @R0, the high address byte from P2, as fast as internal RAM through
 * @R0), and its indices are bytes that wrap at its end by themselves. */
static __pdata volatile uint8_t rx_fifo[256];
static volatile uint8_t rx_in;  /* next entry to fill; written by the serial interrupt only */
static volatile uint8_t rx_out; /* next entry to hand on; by the forwarding interrupt only */
/* A byte arrived with the FIFO full: the byte that lands at rx_lost_at, the next one after
 * the loss, is handed on as a framing error, so the firmware drops the frame it is in (a lost
 * delimiter merges two). */
static volatile __bit rx_lost;
static __idata volatile uint8_t rx_lost_at;

/* Cleared by the serial interrupt when TI says the byte in SBUF went out. */
static volatile __bit tx_busy;

/* Framing: the 8051 has no framing-error flag. Mode 1 with SM2 = 1 leaves RI clear (and SBUF
 * as it was) when the stop bit is 0, so a byte without its stop bit is dropped, and the
 * firmware sees a byte missing: its frame fails the CRC or the COBS check (counted there);
 * fw_uart_rx_isr is never told of a framing error. (With SM2 = 0, RB8 would hold the stop bit;
 * the s51 simulator does not model RB8 in mode 1.) No overrun flag either: a byte that
 * completes while RI is still set is lost the same way, which the FIFO above prevents. */
void hal_mcs51_serial_isr(void) __interrupt(HAL_MCS51_SERIAL_IRQ) {
  if (RI) {
    const uint8_t in = rx_in;
    const uint8_t next = (uint8_t)(in + 1u);
    if (next != rx_out) {
      rx_fifo[in] = SBUF;
      rx_in = next;
    } else if (!rx_lost) {
      rx_lost_at = in;
      rx_lost = 1;
    }
    RI = 0;
    TF2 = 1;
  }
  if (TI) {
    TI = 0;
    tx_busy = 0;
  }
}

void hal_mcs51_forward_isr(void) __interrupt(HAL_MCS51_TIMER2_IRQ) {
  TF2 = 0; /* before looking: a byte that arrives after the last look sets it again */
  while (rx_out != rx_in) {
    const uint8_t out = rx_out;
    uint8_t error = 0;
    if (rx_lost && out == rx_lost_at) {
      rx_lost = 0;
      error = 1;
    }
    rx_out = (uint8_t)(out + 1u);
    fw_uart_rx_isr(rx_fifo[out], error);
  }
}

/* TI belongs to the serial interrupt (it shares the vector with RI: left set, it would re-enter
 * the interrupt after every instruction), which hal_irq_disable leaves on, so the wait is on
 * tx_busy. */
void hal_uart_send(uint8_t byte) {
  tx_busy = 1;
  SBUF = byte;
  while (tx_busy) {
  }
}

void hal_irq_disable(void) { ET2 = 0; }

void hal_irq_enable(void) { ET2 = 1; }

/* Idle mode: the CPU stops until an interrupt; the UART and the timers run on. A byte that
 * arrives between fw_poll's last look at the ring and this is taken at the next interrupt: the
 * next byte or the tick, at most 1 ms later. */
void hal_idle(void) { PCON |= IDL; }

/* ---- SCCB ------------------------------------------------------------------------------- */

/* Open drain on the quasi-bidirectional port: writing 1 releases the line (it reads what the
 * bus holds), writing 0 pulls it low. An absent sensor never pulls SIO_D low: every byte is
 * NACKed and the bus stays idle-high. */
#define SIO_C P1_0
#define SIO_D P1_1

/* hal_sccb_write and hal_sccb_read call no function: SDCC then overlays their parameters
 * and locals with other such functions' instead of giving them internal RAM of their own,
 * which the small model has little of. Hence the macros.
 *
 * Timing, in machine cycles (1.085 us) of the code SDCC 4.2 generates, as s51's VCD output
 * of P1 shows it: SIO_C high for 4 or more (SCCB_HALF and the SETB/CLR or the sample), low for
 * 3 or more (setting up the next bit, the loop); 8 to 10 a bit in a byte, 90 to 115 kHz. SCCB
 * asks for at least 0.6 us high and 1.3 us low (it runs at up to 400 kHz). */
#define SCCB_HALF() __asm__("nop\n\tnop\n\tnop")

#define SCCB_START()                                                                           \
  do {                                                                                         \
    SIO_D = 1;                                                                                 \
    SIO_C = 1;                                                                                 \
    SCCB_HALF();                                                                               \
    SIO_D = 0; /* SIO_D falls while SIO_C is high */                                           \
    SCCB_HALF();                                                                               \
    SIO_C = 0;                                                                                 \
  } while (0)

#define SCCB_STOP()                                                                            \
  do {                                                                                         \
    SIO_D = 0;                                                                                 \
    SCCB_HALF();                                                                               \
    SIO_C = 1;                                                                                 \
    SCCB_HALF();                                                                               \
    SIO_D = 1; /* SIO_D rises while SIO_C is high */                                           \
    SCCB_HALF();                                                                               \
  } while (0)

/* One byte, most significant bit first, then the ninth bit: the sensor acknowledges by pulling
 * SIO_D low; `ack` becomes 0 if it does not. */
#define SCCB_PUT(byte, ack)                                                                    \
  do {                                                                                         \
    uint8_t i_, b_ = (byte);                                                                   \
    for (i_ = 8; i_ != 0u; --i_) {                                                             \
      SIO_D = (b_ & 0x80u) ? 1 : 0;                                                            \
      b_ = (uint8_t)(b_ << 1);                                                                 \
      SIO_C = 1;                                                                               \
      SCCB_HALF();                                                                             \
      SIO_C = 0;                                                                               \
    }                                                                                          \
    SIO_D = 1; /* released for the acknowledge */                                              \
    SIO_C = 1;                                                                                 \
    SCCB_HALF();                                                                               \
    if (SIO_D) (ack) = 0;                                                                      \
    SIO_C = 0;                                                                                 \
  } while (0)

/* 3-phase write: ID address (write), sub-address, data; a NACK ends it early. */
uint8_t hal_sccb_write(uint8_t device, uint8_t reg, uint8_t value) {
  uint8_t ack = 1;
  SCCB_START();
  SCCB_PUT((uint8_t)(device << 1), ack);
  if (ack) SCCB_PUT(reg, ack);
  if (ack) SCCB_PUT(value, ack);
  SCCB_STOP();
  return ack;
}

/* 2-phase write (ID address, sub-address), then 2-phase read: ID address with the read bit,
 * then eight bits from the sensor and the master's NACK (SIO_D left high) that ends the read. */
uint8_t hal_sccb_read(uint8_t device, uint8_t reg, uint8_t *value) {
  uint8_t ack = 1, i, byte = 0;
  *value = 0xFFu;
  SCCB_START();
  SCCB_PUT((uint8_t)(device << 1), ack);
  if (ack) SCCB_PUT(reg, ack);
  SCCB_STOP();
  if (!ack) return 0;
  SCCB_START();
  SCCB_PUT((uint8_t)(device << 1 | 1u), ack);
  if (ack) {
    SIO_D = 1;
    for (i = 8; i != 0u; --i) {
      SIO_C = 1;
      SCCB_HALF();
      byte = (uint8_t)(byte << 1 | (SIO_D ? 1u : 0u));
      SIO_C = 0;
    }
    SIO_C = 1; /* SIO_D still released: NACK */
    SCCB_HALF();
    SIO_C = 0;
    *value = byte;
  }
  SCCB_STOP();
  return ack;
}

/* ---- Start-up ----------------------------------------------------------------------------- */

void hal_mcs51_init(void) {
  EA = 0;
  SIO_C = 1; /* the bus idles released */
  SIO_D = 1;

  millis = 0;
  TMOD = (uint8_t)((TMOD & (uint8_t)~T0_MASK) | T0_M0); /* timer 0: mode 1, 16-bit, timer */
  TH0 = (uint8_t)((0u - T0_PERIOD) >> 8);
  TL0 = (uint8_t)(0u - T0_PERIOD);
  ET0 = 1;
  TR0 = 1;

  /* P2 is the high address byte of MOVX @R0: the FIFO's page. SDCC's start-up sets it when
   * it clears pdata, but leaves 0xFF (the FPGA's half of the bus) if it initializes xdata. */
  __asm__("mov _P2,#(s_PSEG >> 8)");
  rx_in = 0;
  rx_out = 0;
  rx_lost = 0;
  tx_busy = 0;
  SCON = 0x70u; /* mode 1 (8 data bits, variable baud), SM2 (a stop bit or no byte), REN */
  RCAP2H = 0xFFu;
  RCAP2L = 0xFDu;
  TH2 = 0xFFu;
  TL2 = 0xFDu;
  T2CON = 0x34u; /* RCLK, TCLK: timer 2 clocks both directions; TR2 */
  /* High priority: the UART (its interrupt must clear RI within 80 cycles) and the tick (it
   * delays a received byte by at most its own 24 cycles, and is never a millisecond late
   * behind the forwarding interrupt's long runs). Low: the forwarding interrupt, ET2, which
   * fw_init's hal_irq_enable turns on. */
  PS = 1;
  PT0 = 1;
  PT2 = 0;
  ES = 1;
}
