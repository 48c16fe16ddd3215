// SPDX-License-Identifier: Apache-2.0
// A UART line, 8N1, at the bit level in clock cycles: a transmitter that drives the line and a
// receiver that samples it in the middle of each bit, as the 8051's and the host's UARTs do.
// Bit edges fall at round(k * clock_hz / baud) cycles after the start bit, so a byte takes
// exactly 10 bit times on average whatever the ratio.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

namespace stereowalk::board {

class UartTransmitter {
 public:
  explicit UartTransmitter(double cycles_per_bit);
  bool busy() const { return bit_ >= 0 || !queue_.empty(); }
  bool sending() const { return bit_ >= 0; }  // a byte is on the line now
  void send(std::uint8_t byte) { queue_.push_back(byte); }
  // The line level for this cycle (1 = idle/mark).
  int tick();

 private:
  double cycles_per_bit_;
  std::deque<std::uint8_t> queue_;
  std::uint16_t frame_ = 0;  // start, 8 data LSB first, stop
  int bit_ = -1;             // bit on the line, -1 when idle
  std::uint64_t cycle_in_frame_ = 0;
};

struct UartByte {
  std::uint8_t value = 0;
  bool framing_error = false;  // the stop bit was 0
};

class UartReceiver {
 public:
  explicit UartReceiver(double cycles_per_bit);
  // Samples the line for one cycle; a byte when its stop bit has been sampled.
  std::optional<UartByte> tick(int level);
  // tick(1) would change nothing (no byte coming in, the line seen high).
  bool idle() const { return !receiving_ && line_was_high_; }

 private:
  double cycles_per_bit_;
  bool receiving_ = false;
  bool line_was_high_ = true;
  std::uint64_t since_start_ = 0;
  int next_sample_ = 0;  // bit index sampled next (0 start, 1..8 data, 9 stop)
  std::uint16_t bits_ = 0;
};

}  // namespace stereowalk::board
