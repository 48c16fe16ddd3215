// SPDX-License-Identifier: Apache-2.0
// A byte stream to the stereo board: the simulated board (sim/board) or a serial device
// (SerialPort). Timeouts are in the stream's own time: simulated time for the simulated board.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>

namespace stereowalk::link {

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
  // Waits until at least one byte is there or `timeout` has passed; returns the bytes read
  // (0 on timeout).
  virtual std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) = 0;
  // The stream's clock (the timeouts' time base).
  virtual std::chrono::microseconds now() const = 0;
};

}  // namespace stereowalk::link
