// SPDX-License-Identifier: Apache-2.0
// A serial device (termios) as a ByteStream: raw mode, 8N1, no flow control.
#pragma once

#include <string>

#include "stereowalk/link/byte_stream.hpp"

namespace stereowalk::link {

class SerialPort final : public ByteStream {
 public:
  // Throws std::runtime_error naming the device when it cannot be opened or configured, or the
  // baud rate is not one termios knows.
  SerialPort(const std::string& device, int baud);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  void write(std::span<const std::uint8_t> bytes) override;
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override;
  std::chrono::microseconds now() const override;

 private:
  std::string device_;
  int fd_ = -1;
};

}  // namespace stereowalk::link
