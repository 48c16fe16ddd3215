// SPDX-License-Identifier: Apache-2.0
// The main CPU's side of the serial parameter link (firmware/include/stereowalk/link/
// link_protocol.h, docs/serial-link.md): requests with sequence numbers, responses matched to
// them, timeouts and retries.
//
//   LinkClient link(stream);
//   link.write_register(STEREO_REG_SCRATCH, 0x5A);
//   link.commit({{STEREO_REG_DISP_MIN, 4}, {STEREO_REG_DISP_MAX, 40}});   // one atomic set
//   link.write_camera(0, CAMERA_REG_GAIN, 32);
//
// A retry after a timeout or a damaged request (BAD_CRC, BAD_LENGTH) reuses the sequence
// number, so the firmware answers it again without executing it twice; BUSY is retried with a
// new one after a wait. After the last retry: LinkTimeout, or the last NACK.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "stereowalk/error.hpp"
#include "stereowalk/link/byte_stream.hpp"

namespace stereowalk::link {

struct ClientOptions {
  std::chrono::microseconds timeout{20000};    // for a response (115200 baud: ~3.5 ms a packet)
  int retries = 3;                             // after a timeout, a bad CRC or BUSY
  std::chrono::microseconds busy_wait{1500};   // before retrying a BUSY request
  std::optional<std::uint8_t> first_seq;       // default: random
};

struct Response {
  std::uint8_t seq = 0;
  std::uint8_t cmd = 0;     // the request's command (without the response flag)
  std::uint8_t status = 0;  // LINK_OK or a LINK_NACK_* code
  std::vector<std::uint8_t> payload;
  bool ok() const;
};

// The name of a STATUS code: "OK", "BAD_CRC", ... ("0x42" for an unknown one).
std::string status_name(std::uint8_t status);

// A NACK where the caller wanted an ACK.
class LinkNack : public Error {
 public:
  LinkNack(std::uint8_t cmd, std::uint8_t status);
  std::uint8_t status() const { return status_; }

 private:
  std::uint8_t status_;
};

// No valid response after every retry.
class LinkTimeout : public Error {
 public:
  explicit LinkTimeout(const std::string& message) : Error(ErrorKind::kLink, message) {}
};

struct VersionInfo {
  int protocol = 0, firmware_major = 0, firmware_minor = 0;
  int engine_id = 0, engine_version = 0, payload_max = 0;
  int engine_registers = 0, camera_registers = 0;
};

struct LinkStatus {
  std::uint8_t engine_status = 0;
  std::uint16_t frame_count = 0;
  std::uint16_t packets = 0, crc_errors = 0, framing_errors = 0, overruns = 0, nacks = 0,
                retries = 0;
};

// What the client itself saw.
struct ClientCounters {
  long requests = 0;
  long retries = 0;
  long timeouts = 0;
  long discarded = 0;  // frames that were not the awaited response (bad CRC, other SEQ)
};

class LinkClient {
 public:
  explicit LinkClient(ByteStream& stream, ClientOptions options = {});

  // One request, retried as the options say; the response may be a NACK. Throws LinkTimeout.
  Response transact(std::uint8_t cmd, std::span<const std::uint8_t> payload = {});

  // Typed commands: throw LinkNack on a NACK.
  std::vector<std::uint8_t> ping(std::span<const std::uint8_t> bytes);
  VersionInfo version();
  std::uint8_t read_register(std::uint8_t address);
  void write_register(std::uint8_t address, std::uint8_t value);
  std::vector<std::uint8_t> read_block(std::uint8_t address, std::uint8_t count);
  void write_block(std::uint8_t address, std::span<const std::uint8_t> values);
  // Bytes into the FPGA's map RAM (the buffer not active) from byte `offset` on, in requests of
  // up to LINK_PAYLOAD_MAX - 2 bytes.
  void write_map(std::uint16_t offset, std::span<const std::uint8_t> bytes);
  std::uint8_t read_camera(std::uint8_t sensor, std::uint8_t reg);
  void write_camera(std::uint8_t sensor, std::uint8_t reg, std::uint8_t value);
  // The set as one atomic commit; returns FRAME_COUNT when it was written.
  std::uint16_t commit(std::span<const std::pair<std::uint8_t, std::uint8_t>> set);
  LinkStatus status();

  // Sends bytes as they are (no framing) and collects every response frame that arrives
  // within `wait`, undecodable ones included as they came (raw).
  struct RawReply {
    std::vector<std::uint8_t> frame;  // COBS-decoded (empty if it did not decode)
    bool decoded = false;
    bool crc_ok = false;
  };
  std::vector<RawReply> send_raw(std::span<const std::uint8_t> bytes,
                                 std::chrono::microseconds wait);

  const ClientCounters& counters() const { return counters_; }

 private:
  // The next complete frame (up to a delimiter) before `deadline` (the stream's clock),
  // COBS-decoded; false when the deadline passed.
  bool next_frame(std::vector<std::uint8_t>& frame, bool& decoded,
                  std::chrono::microseconds deadline);
  Response expect_ok(std::uint8_t cmd, std::span<const std::uint8_t> payload);

  ByteStream& stream_;
  ClientOptions options_;
  std::uint8_t next_seq_;
  std::vector<std::uint8_t> rx_;  // bytes after the last delimiter
  ClientCounters counters_;
};

// The request packet, COBS-encoded, with its delimiter (for tests, raw scripts and tools).
std::vector<std::uint8_t> encode_request(std::uint8_t seq, std::uint8_t cmd,
                                         std::span<const std::uint8_t> payload);

}  // namespace stereowalk::link
