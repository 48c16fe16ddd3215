// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/link/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace stereowalk::link {
namespace {

speed_t termios_speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return 0;
  }
}

std::runtime_error error(const std::string& device, const std::string& what) {
  return std::runtime_error("serial device " + device + ": " + what + ": " +
                            std::strerror(errno));
}

}  // namespace

SerialPort::SerialPort(const std::string& device, int baud) : device_(device) {
  const speed_t speed = termios_speed(baud);
  if (speed == 0)
    throw std::runtime_error("serial device " + device + ": baud rate " + std::to_string(baud) +
                             " is not supported (9600 ... 921600)");
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) throw error(device, "cannot open");
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const auto e = error(device, "not a terminal");
    ::close(fd_);
    throw e;
  }
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_cflag |= CLOCAL | CREAD | CS8;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const auto e = error(device, "cannot configure");
    ::close(fd_);
    throw e;
  }
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

void SerialPort::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw error(device_, "write failed");
    }
    done += static_cast<std::size_t>(n);
  }
}

std::size_t SerialPort::read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = static_cast<int>((timeout.count() + 999) / 1000);
  const int r = ::poll(&p, 1, ms);
  if (r < 0) {
    if (errno == EINTR) return 0;
    throw error(device_, "poll failed");
  }
  if (r == 0) return 0;
  const ssize_t n = ::read(fd_, out.data(), out.size());
  if (n < 0) {
    if (errno == EINTR || errno == EAGAIN) return 0;
    throw error(device_, "read failed");
  }
  return static_cast<std::size_t>(n);
}

std::chrono::microseconds SerialPort::now() const {
  return std::chrono::duration_cast<std::chrono::microseconds>(
      std::chrono::steady_clock::now().time_since_epoch());
}

}  // namespace stereowalk::link
