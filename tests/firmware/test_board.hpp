// SPDX-License-Identifier: Apache-2.0
// The firmware's test double of the stereo board (header-only: tests/firmware, tests/link and the
// libFuzzer target of scripts/fuzz_firmware.sh use it):
//
//   TestBoard     a HostHal: the FPGA's registers as board::FpgaRegisters (window 7, 64 units),
//                 two fake SCCB camera sensors, the UART's sent bytes, a millisecond counter
//                 the test advances
//   feed          bytes into the firmware as the UART interrupt delivers them, a main-loop pass
//                 after each
//   encode_frame  a decoded packet -> its COBS frame with the 0x00 delimiter
//   request       SEQ CMD LEN PAYLOAD CRC (LEN = the payload's size unless given)
//   parse_responses  the firmware's sent bytes -> responses, each checked (COBS, CRC, LEN)
//   register_dump every FPGA register (peek, no side effects) + every register of both sensors
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "stereowalk/board/fpga_registers.hpp"
#include "stereowalk/firmware/host_port.hpp"
#include "stereowalk/link/link_protocol.h"
#include "stereowalk/regmap/camera_regs.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace stereowalk::fwtest {

using Bytes = std::vector<std::uint8_t>;

// A camera sensor on the SCCB bus, from regmap/camera_regs.toml: acknowledges the mapped
// registers only, keeps the bits of rw fields (ro fields keep their reset value, w1p bits read
// 0), and CTRL.SOFT_RESET puts every register back to its reset value and silences the sensor
// for 1 ms. Time is the board's whole milliseconds since power-up (32 bits: the firmware's
// 16-bit counter wraps, the sensor's time does not); the reset may have happened at the end of
// its millisecond, so the sensor stays silent until 2 have begun.
class FakeSensor {
 public:
  FakeSensor() { reset(); }

  void reset() {
    regs_.fill(0);
    for (const auto& f : regmap::camera::kFields)
      if (f.access != regmap::Access::kWrite1Pulse)
        regs_[f.address] = static_cast<std::uint8_t>(regs_[f.address] | (f.reset << f.lsb));
  }

  static bool mapped(std::uint8_t reg) {
    for (const auto& r : regmap::camera::kRegisters)
      if (r.address == reg) return true;
    return false;
  }

  bool answering(std::uint32_t now) const {
    return present && !(silent_ && now - reset_at_ < 2u);
  }

  bool write(std::uint8_t reg, std::uint8_t value, std::uint32_t now) {
    if (!answering(now) || !mapped(reg)) return false;
    ++writes;
    bool soft_reset = false;
    for (const auto& f : regmap::camera::kFields) {
      if (f.address != reg) continue;
      if (f.access == regmap::Access::kReadWrite)
        regs_[reg] = static_cast<std::uint8_t>((regs_[reg] & ~f.mask()) | (value & f.mask()));
      else if (f.access == regmap::Access::kWrite1Pulse && (value & f.mask()) != 0u)
        soft_reset = true;
    }
    if (soft_reset) {
      reset();
      silent_ = true;
      reset_at_ = now;
    }
    return true;
  }

  bool read(std::uint8_t reg, std::uint8_t& value, std::uint32_t now) {
    if (!answering(now) || !mapped(reg)) return false;
    ++reads;
    value = regs_[reg];
    return true;
  }

  std::uint8_t peek(std::uint8_t reg) const { return regs_[reg]; }
  void poke(std::uint8_t reg, std::uint8_t value) { regs_[reg] = value; }

  bool present = true;  // false: never acknowledges (not fitted, bus stuck)
  int writes = 0;       // acknowledged transfers
  int reads = 0;

 private:
  std::array<std::uint8_t, 256> regs_{};
  bool silent_ = false;
  std::uint32_t reset_at_ = 0;
};

class TestBoard : public firmware::HostHal {
 public:
  TestBoard() : fpga(7, 64) {}

  std::uint8_t fpga_read(std::uint8_t address) override {
    ++fpga_reads;
    return fpga.read(address);
  }
  void fpga_write(std::uint8_t address, std::uint8_t value) override {
    fpga_writes.emplace_back(address, value);
    fpga.write(address, value);
    if (after_fpga_write) after_fpga_write();
  }
  void uart_send(std::uint8_t byte) override { tx.push_back(byte); }
  bool sccb_write(std::uint8_t device, std::uint8_t reg, std::uint8_t value) override {
    FakeSensor* s = sensor_at(device);
    return s != nullptr && s->write(reg, value, now);
  }
  bool sccb_read(std::uint8_t device, std::uint8_t reg, std::uint8_t& value) override {
    FakeSensor* s = sensor_at(device);
    return s != nullptr && s->read(reg, value, now);
  }
  std::uint16_t millis() override { return static_cast<std::uint16_t>(now); }
  void idle() override {
    ++idle_calls;
    now += idle_advance_ms;
  }

  FakeSensor* sensor_at(std::uint8_t device) {
    for (unsigned i = 0; i < LINK_CAMERA_COUNT; ++i)
      if (device == LINK_CAMERA_SCCB_ADDRESS(i)) return &sensors[i];
    return nullptr;
  }

  board::FpgaRegisters fpga;
  std::array<FakeSensor, LINK_CAMERA_COUNT> sensors{};
  Bytes tx;                                                   // what the firmware sent
  std::vector<std::pair<std::uint8_t, std::uint8_t>> fpga_writes;  // every bus write, in order
  std::function<void()> after_fpga_write;  // e.g. a frame start between two bus cycles
  long fpga_reads = 0;
  std::uint32_t now = 0;  // ms since power-up, the test advances it; hal_millis() = its low 16 bits
  std::uint16_t idle_advance_ms = 0;
  long idle_calls = 0;
};

// Every FPGA register (without the FRAME_COUNT latch side effect of a bus read) and every
// register of both sensors.
inline Bytes register_dump(const TestBoard& b) {
  Bytes d;
  for (const auto& r : regmap::kRegisters) d.push_back(b.fpga.peek(r.address));
  for (const auto& s : b.sensors)
    for (const auto& r : regmap::camera::kRegisters) d.push_back(s.peek(r.address));
  return d;
}

// ---- Building requests -------------------------------------------------------------------

inline Bytes with_crc(Bytes packet) {
  const std::uint16_t crc =
      link_crc16(packet.data(), static_cast<std::uint8_t>(packet.size()));
  packet.push_back(static_cast<std::uint8_t>(crc >> 8));
  packet.push_back(static_cast<std::uint8_t>(crc & 0xFFu));
  return packet;
}

// SEQ CMD LEN PAYLOAD CRC with an explicit LEN (which may lie).
inline Bytes request_with_len(std::uint8_t seq, std::uint8_t cmd, std::uint8_t len,
                              const Bytes& payload) {
  Bytes p{seq, cmd, len};
  p.insert(p.end(), payload.begin(), payload.end());
  return with_crc(std::move(p));
}

inline Bytes request(std::uint8_t seq, std::uint8_t cmd, const Bytes& payload = {}) {
  return request_with_len(seq, cmd, static_cast<std::uint8_t>(payload.size()), payload);
}

// COBS with the delimiter; `decoded` must be shorter than 254 bytes.
inline Bytes encode_frame(const Bytes& decoded) {
  std::array<std::uint8_t, 256> out{};
  const std::uint8_t n =
      link_cobs_encode(decoded.data(), static_cast<std::uint8_t>(decoded.size()), out.data());
  Bytes f(out.begin(), out.begin() + n);
  f.push_back(LINK_FRAME_DELIMITER);
  return f;
}

inline void feed(firmware::Firmware& fw, const Bytes& bytes) {
  for (const std::uint8_t b : bytes) {
    fw.uart_rx(b, false);
    fw.poll();
  }
}

// ---- Reading responses and frames --------------------------------------------------------

struct Response {
  std::uint8_t seq = 0;
  std::uint8_t cmd = 0;  // with LINK_RESPONSE_FLAG
  std::uint8_t status = 0;
  Bytes payload;
  Bytes frame;  // the bytes on the wire, delimiter included
};

struct ParsedResponses {
  std::vector<Response> responses;
  std::string error;  // empty when every response was well formed
  bool ok() const { return error.empty(); }
};

// Splits at 0x00 and checks each response: COBS, header, LEN <= LINK_PAYLOAD_MAX, LEN matching
// the frame, a NACK with LEN 0, the CRC, and nothing after the last delimiter.
inline ParsedResponses parse_responses(const Bytes& tx) {
  ParsedResponses out;
  Bytes frame;
  for (const std::uint8_t byte : tx) {
    frame.push_back(byte);
    if (byte != LINK_FRAME_DELIMITER) continue;
    Bytes buf(frame.begin(), frame.end() - 1);
    Response r;
    r.frame = frame;
    frame.clear();
    if (buf.empty() || buf.size() > LINK_ENCODED_MAX) {
      out.error = "response frame of " + std::to_string(buf.size()) + " encoded bytes";
      return out;
    }
    const std::uint8_t n = link_cobs_decode(buf.data(), static_cast<std::uint8_t>(buf.size()));
    if (n == LINK_COBS_ERROR) {
      out.error = "response frame is not valid COBS";
      return out;
    }
    if (n < LINK_RESPONSE_HEADER + LINK_CRC_BYTES) {
      out.error = "response of " + std::to_string(n) + " bytes";
      return out;
    }
    if (link_crc16(buf.data(), n) != 0u) {
      out.error = "response with a bad CRC";
      return out;
    }
    r.seq = buf[LINK_OFFSET_SEQ];
    r.cmd = buf[LINK_OFFSET_CMD];
    r.status = buf[LINK_OFFSET_STATUS];
    const unsigned len = buf[LINK_OFFSET_RESPONSE_LEN];
    if ((r.cmd & LINK_RESPONSE_FLAG) == 0u) {
      out.error = "response CMD without the response flag";
      return out;
    }
    if (len > LINK_PAYLOAD_MAX || len + LINK_RESPONSE_HEADER + LINK_CRC_BYTES != n) {
      out.error = "response LEN " + std::to_string(len) + " in a packet of " +
                  std::to_string(n) + " bytes";
      return out;
    }
    if (r.status != LINK_OK && len != 0u) {
      out.error = "NACK with a payload";
      return out;
    }
    r.payload.assign(buf.begin() + LINK_RESPONSE_HEADER, buf.begin() + LINK_RESPONSE_HEADER + len);
    out.responses.push_back(std::move(r));
  }
  if (!frame.empty()) out.error = "response bytes after the last delimiter";
  return out;
}

// What the protocol says a receiver makes of a byte stream (no UART errors or overruns): the
// frames between delimiters, each decoded. kLost: no answer (oversized, not COBS); kShort: too
// short for a CRC (NACK BAD_LENGTH); kBadCrc; kValid: a packet with a correct CRC.
struct Frame {
  enum Kind { kLost, kShort, kBadCrc, kValid } kind = kLost;
  Bytes packet;  // decoded
  std::uint8_t seq() const { return packet.size() > 0 ? packet[LINK_OFFSET_SEQ] : 0; }
  std::uint8_t cmd() const { return packet.size() > 1 ? packet[LINK_OFFSET_CMD] : 0; }
};

inline Frame classify_frame(const Bytes& encoded) {
  Frame f;
  if (encoded.size() > LINK_ENCODED_MAX) return f;
  Bytes buf = encoded;
  const std::uint8_t n = link_cobs_decode(buf.data(), static_cast<std::uint8_t>(buf.size()));
  if (n == LINK_COBS_ERROR) return f;
  buf.resize(n);
  f.packet = buf;
  if (n < LINK_REQUEST_MIN)
    f.kind = Frame::kShort;
  else if (link_crc16(buf.data(), n) != 0u)
    f.kind = Frame::kBadCrc;
  else
    f.kind = Frame::kValid;
  return f;
}

// The non-empty frames of a byte stream; the bytes after the last delimiter (an unfinished
// frame) are left out.
inline std::vector<Frame> split_frames(const Bytes& stream) {
  std::vector<Frame> frames;
  Bytes cur;
  for (const std::uint8_t byte : stream) {
    if (byte != LINK_FRAME_DELIMITER) {
      cur.push_back(byte);
      continue;
    }
    if (!cur.empty()) frames.push_back(classify_frame(cur));
    cur.clear();
  }
  return frames;
}

// A request command that writes registers (the only ones that may change register_dump).
inline bool is_write_command(std::uint8_t cmd) {
  return cmd == LINK_CMD_REG_WRITE || cmd == LINK_CMD_BLOCK_WRITE || cmd == LINK_CMD_CAM_WRITE ||
         cmd == LINK_CMD_PARAM_COMMIT || cmd == LINK_CMD_MAP_WRITE;
}

}  // namespace stereowalk::fwtest
