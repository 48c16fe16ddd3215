// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/board/uart.hpp"

#include <cmath>
#include <stdexcept>

namespace stereowalk::board {

namespace {
std::uint64_t at(double cycles_per_bit, double bits) {
  return static_cast<std::uint64_t>(std::llround(cycles_per_bit * bits));
}
}  // namespace

UartTransmitter::UartTransmitter(double cycles_per_bit) : cycles_per_bit_(cycles_per_bit) {
  if (!(cycles_per_bit >= 4.0))
    throw std::invalid_argument("UART: fewer than 4 clock cycles per bit");
}

int UartTransmitter::tick() {
  if (bit_ < 0) {
    if (queue_.empty()) return 1;
    frame_ = static_cast<std::uint16_t>((queue_.front() << 1) | (1u << 9));  // start 0, stop 1
    queue_.pop_front();
    bit_ = 0;
    cycle_in_frame_ = 0;
  }
  const int level = (frame_ >> bit_) & 1;
  ++cycle_in_frame_;
  if (cycle_in_frame_ >= at(cycles_per_bit_, bit_ + 1)) {
    if (++bit_ == 10) bit_ = -1;
  }
  return level;
}

UartReceiver::UartReceiver(double cycles_per_bit) : cycles_per_bit_(cycles_per_bit) {
  if (!(cycles_per_bit >= 4.0))
    throw std::invalid_argument("UART: fewer than 4 clock cycles per bit");
}

std::optional<UartByte> UartReceiver::tick(int level) {
  if (!receiving_) {
    if (level == 0 && line_was_high_) {  // the falling edge of a start bit
      receiving_ = true;
      since_start_ = 0;
      next_sample_ = 0;
      bits_ = 0;
    }
    line_was_high_ = level != 0;
    if (!receiving_) return std::nullopt;
  }
  ++since_start_;
  if (since_start_ < at(cycles_per_bit_, next_sample_ + 0.5)) return std::nullopt;
  bits_ = static_cast<std::uint16_t>(bits_ | (level << next_sample_));
  if (next_sample_ == 0 && level != 0) {  // a glitch, not a start bit
    receiving_ = false;
    line_was_high_ = true;
    return std::nullopt;
  }
  if (++next_sample_ < 10) return std::nullopt;
  receiving_ = false;
  line_was_high_ = level != 0;  // after a framing error, wait for the line to go high
  return UartByte{static_cast<std::uint8_t>(bits_ >> 1), level == 0};
}

}  // namespace stereowalk::board
