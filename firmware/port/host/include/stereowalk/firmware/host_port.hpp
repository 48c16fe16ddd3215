// SPDX-License-Identifier: Apache-2.0
// The firmware compiled for the host (firmware/src, unchanged): its hardware abstraction
// (fw/fw_hal.h) forwarded to a HostHal, for co-simulation (sim/board), unit tests and fuzzing.
//
//   struct MyHal : HostHal { ... };
//   MyHal hal;
//   Firmware fw(hal);          // fw_init(); binds the HAL
//   fw.uart_rx(byte, false);   // what the UART interrupt does
//   fw.poll();                 // one pass of the main loop
//
// The firmware keeps its state in static variables, as 8-bit firmware does: one Firmware may
// exist at a time (a second throws std::logic_error).
#pragma once

#include <cstdint>

#include "fw/fw.h"

namespace stereowalk::firmware {

// What the board provides. Calls that take time on the real board (bus cycles, UART bytes,
// SCCB transfers, idling) let simulated time pass, and the UART interrupt may fire meanwhile.
class HostHal {
 public:
  virtual ~HostHal() = default;
  virtual std::uint8_t fpga_read(std::uint8_t address) = 0;
  virtual void fpga_write(std::uint8_t address, std::uint8_t value) = 0;
  virtual void uart_send(std::uint8_t byte) = 0;
  // true when the sensor acknowledged
  virtual bool sccb_write(std::uint8_t device, std::uint8_t reg, std::uint8_t value) = 0;
  virtual bool sccb_read(std::uint8_t device, std::uint8_t reg, std::uint8_t& value) = 0;
  virtual std::uint16_t millis() = 0;
  virtual void idle() = 0;
};

class Firmware {
 public:
  explicit Firmware(HostHal& hal);
  ~Firmware();
  Firmware(const Firmware&) = delete;
  Firmware& operator=(const Firmware&) = delete;

  void poll();
  // The UART receive interrupt. While the main loop has interrupts off (never across a HAL
  // call), the byte waits and is delivered when they come back on, as on the 8051.
  void uart_rx(std::uint8_t byte, bool framing_error);
  fw_counters_t counters() const;
};

}  // namespace stereowalk::firmware
