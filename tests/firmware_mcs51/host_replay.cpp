// SPDX-License-Identifier: Apache-2.0
// The host build of the firmware (stereowalk_firmware_host) on a recorded request stream, for
// firmware.mcs51_s51_replay, which runs the SDCC image on the same stream in s51 and compares.
//
//   firmware_mcs51_host_replay --fpga-image   the FPGA's 256 bytes at reset, one hex line
//   firmware_mcs51_host_replay REQUESTS.hex   a line per exchange: the firmware's answer, hex
//
// The board is the one s51 simulates: the FPGA is plain RAM that starts as --fpga-image (the
// replay writes the same bytes at 0x8000 in s51's external RAM; registers keep what is written,
// nothing else changes them), and no sensor answers on SCCB. REQUESTS.hex is
// gen_requests.py's format: the bytes of an exchange on a line, hex, '#' starts a comment. Each
// byte goes in as the UART interrupt would deliver it, then the main loop runs until it idles.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "stereowalk/firmware/host_port.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;

// Every register at its reset value (ro fields too: the FPGA drives them, here RAM holds them).
Bytes fpga_reset_image() {
  Bytes image(256, 0);
  for (const auto& f : stereowalk::regmap::kFields) {
    image[f.address] = static_cast<std::uint8_t>(image[f.address] | (f.reset << f.lsb));
  }
  return image;
}

class BoardHal : public stereowalk::firmware::HostHal {
 public:
  Bytes fpga = fpga_reset_image();
  Bytes sent;
  bool idled = false;
  std::uint16_t ms = 0;

  std::uint8_t fpga_read(std::uint8_t address) override { return fpga[address]; }
  void fpga_write(std::uint8_t address, std::uint8_t value) override { fpga[address] = value; }
  void uart_send(std::uint8_t byte) override { sent.push_back(byte); }
  bool sccb_write(std::uint8_t, std::uint8_t, std::uint8_t) override { return false; }
  bool sccb_read(std::uint8_t, std::uint8_t, std::uint8_t&) override { return false; }
  std::uint16_t millis() override { return ms; }
  void idle() override {
    idled = true;
    ++ms;
  }
};

std::string hex(const Bytes& bytes) {
  std::string s;
  char b[4];
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::snprintf(b, sizeof b, i ? " %02x" : "%02x", bytes[i]);
    s += b;
  }
  return s;
}

bool parse_line(const std::string& line, Bytes& out) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::string word;
  out.clear();
  while (in >> word) {
    std::size_t used = 0;
    unsigned long v = 0;
    try {
      v = std::stoul(word, &used, 16);
    } catch (const std::exception&) {
      return false;
    }
    if (used != word.size() || v > 0xFF) return false;
    out.push_back(static_cast<std::uint8_t>(v));
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " --fpga-image | REQUESTS.hex\n";
    return 2;
  }
  const std::string arg = argv[1];
  if (arg == "--fpga-image") {
    std::cout << hex(fpga_reset_image()) << '\n';
    return 0;
  }
  std::ifstream file(arg);
  if (!file) {
    std::cerr << "cannot read " << arg << '\n';
    return 2;
  }
  BoardHal hal;
  stereowalk::firmware::Firmware fw(hal);
  std::string line;
  Bytes request;
  int number = 0;
  while (std::getline(file, line)) {
    ++number;
    if (!parse_line(line, request)) {
      std::cerr << arg << ':' << number << ": not hex bytes\n";
      return 2;
    }
    if (request.empty()) continue;
    hal.sent.clear();
    for (const std::uint8_t byte : request) {
      fw.uart_rx(byte, false);
      hal.idled = false;
      for (int pass = 0; !hal.idled; ++pass) {
        if (pass == 1000) {
          std::cerr << arg << ':' << number << ": the firmware does not idle\n";
          return 1;
        }
        fw.poll();
      }
    }
    std::cout << hex(hal.sent) << '\n';
  }
  return 0;
}
