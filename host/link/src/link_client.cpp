// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/link/link_client.hpp"

#include <algorithm>
#include <array>
#include <random>

#include "stereowalk/link/link_protocol.h"

namespace stereowalk::link {
namespace {

std::uint16_t u16(const std::vector<std::uint8_t>& p, std::size_t at) {
  return static_cast<std::uint16_t>(p[at] | (p[at + 1] << 8));
}

std::string command_name(std::uint8_t cmd) {
  switch (cmd) {
    case LINK_CMD_PING: return "PING";
    case LINK_CMD_VERSION: return "VERSION";
    case LINK_CMD_REG_READ: return "REG_READ";
    case LINK_CMD_REG_WRITE: return "REG_WRITE";
    case LINK_CMD_BLOCK_READ: return "BLOCK_READ";
    case LINK_CMD_BLOCK_WRITE: return "BLOCK_WRITE";
    case LINK_CMD_CAM_READ: return "CAM_READ";
    case LINK_CMD_CAM_WRITE: return "CAM_WRITE";
    case LINK_CMD_PARAM_COMMIT: return "PARAM_COMMIT";
    case LINK_CMD_STATUS: return "STATUS";
    default: return "command " + std::to_string(cmd);
  }
}

}  // namespace

bool Response::ok() const { return status == LINK_OK; }

std::string status_name(std::uint8_t status) {
  switch (status) {
    case LINK_OK: return "OK";
    case LINK_NACK_BAD_CRC: return "BAD_CRC";
    case LINK_NACK_BAD_LENGTH: return "BAD_LENGTH";
    case LINK_NACK_UNKNOWN_COMMAND: return "UNKNOWN_COMMAND";
    case LINK_NACK_BAD_ADDRESS: return "BAD_ADDRESS";
    case LINK_NACK_READ_ONLY: return "READ_ONLY";
    case LINK_NACK_OUT_OF_RANGE: return "OUT_OF_RANGE";
    case LINK_NACK_BUSY: return "BUSY";
    case LINK_NACK_DEVICE: return "DEVICE";
    default: {
      static constexpr char kHex[] = "0123456789ABCDEF";
      return std::string("0x") + kHex[status >> 4] + kHex[status & 15];
    }
  }
}

LinkNack::LinkNack(std::uint8_t cmd, std::uint8_t status)
    : Error(ErrorKind::kLink, command_name(cmd) + " refused: " + status_name(status)),
      status_(status) {}

std::vector<std::uint8_t> encode_request(std::uint8_t seq, std::uint8_t cmd,
                                         std::span<const std::uint8_t> payload) {
  if (payload.size() > LINK_PAYLOAD_MAX)
    throw std::invalid_argument("link request payload of " + std::to_string(payload.size()) +
                                " bytes, at most " + std::to_string(LINK_PAYLOAD_MAX));
  std::vector<std::uint8_t> packet{seq, cmd, static_cast<std::uint8_t>(payload.size())};
  packet.insert(packet.end(), payload.begin(), payload.end());
  const std::uint16_t crc = link_crc16(packet.data(), static_cast<std::uint8_t>(packet.size()));
  packet.push_back(static_cast<std::uint8_t>(crc >> 8));
  packet.push_back(static_cast<std::uint8_t>(crc));
  std::vector<std::uint8_t> out(packet.size() + 2);
  const std::uint8_t n =
      link_cobs_encode(packet.data(), static_cast<std::uint8_t>(packet.size()), out.data());
  out.resize(n);
  out.push_back(LINK_FRAME_DELIMITER);
  return out;
}

LinkClient::LinkClient(ByteStream& stream, ClientOptions options)
    : stream_(stream), options_(options),
      // Not 1 every time: a new client whose first request equals the last one of the client
      // before, within the firmware's retry window, would be taken for its retry.
      next_seq_(options.first_seq ? *options.first_seq
                                  : static_cast<std::uint8_t>(std::random_device{}())) {}

bool LinkClient::next_frame(std::vector<std::uint8_t>& frame, bool& decoded,
                            std::chrono::microseconds deadline) {
  for (;;) {
    auto end = std::find(rx_.begin(), rx_.end(), LINK_FRAME_DELIMITER);
    while (end == rx_.begin() && !rx_.empty()) {  // idle delimiters
      rx_.erase(rx_.begin());
      end = std::find(rx_.begin(), rx_.end(), LINK_FRAME_DELIMITER);
    }
    if (end != rx_.end()) {
      frame.assign(rx_.begin(), end);
      rx_.erase(rx_.begin(), end + 1);
      decoded = frame.size() <= LINK_ENCODED_MAX;
      if (decoded) {
        const std::uint8_t n =
            link_cobs_decode(frame.data(), static_cast<std::uint8_t>(frame.size()));
        decoded = n != LINK_COBS_ERROR;
        if (decoded) frame.resize(n);
      }
      return true;
    }
    const std::chrono::microseconds left = deadline - stream_.now();
    if (left.count() <= 0) return false;
    std::array<std::uint8_t, 256> buffer{};
    const std::size_t n = stream_.read(buffer, left);
    rx_.insert(rx_.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(n));
  }
}

Response LinkClient::transact(std::uint8_t cmd, std::span<const std::uint8_t> payload) {
  ++counters_.requests;
  std::uint8_t seq = next_seq_++;
  std::vector<std::uint8_t> request = encode_request(seq, cmd, payload);
  for (int attempt = 0;; ++attempt) {
    if (attempt > 0) ++counters_.retries;
    // A delimiter first: it ends whatever partial frame the firmware may hold (noise, a cut
    // packet), so this request is never glued to it.
    const std::uint8_t delimiter = LINK_FRAME_DELIMITER;
    stream_.write(std::span(&delimiter, 1));
    stream_.write(request);
    std::vector<std::uint8_t> frame;
    bool decoded = false;
    bool answered = false;
    Response r;
    // One deadline for the attempt: stray frames on the line do not extend it.
    const std::chrono::microseconds deadline = stream_.now() + options_.timeout;
    while (next_frame(frame, decoded, deadline)) {
      if (!decoded || frame.size() < LINK_RESPONSE_HEADER + LINK_CRC_BYTES ||
          link_crc16(frame.data(), static_cast<std::uint8_t>(frame.size())) != 0 ||
          frame[LINK_OFFSET_SEQ] != seq ||
          frame[LINK_OFFSET_CMD] != (cmd | LINK_RESPONSE_FLAG) ||
          frame[LINK_OFFSET_RESPONSE_LEN] != frame.size() - LINK_RESPONSE_HEADER - LINK_CRC_BYTES) {
        ++counters_.discarded;  // noise, or the late answer to an earlier attempt
        continue;
      }
      r.seq = seq;
      r.cmd = cmd;
      r.status = frame[LINK_OFFSET_STATUS];
      r.payload.assign(frame.begin() + LINK_RESPONSE_HEADER, frame.end() - LINK_CRC_BYTES);
      answered = true;
      break;
    }
    if (!answered) {
      ++counters_.timeouts;
      if (attempt >= options_.retries)
        throw LinkTimeout(command_name(cmd) + ": no valid response after " +
                          std::to_string(attempt + 1) + " attempts");
      continue;  // same SEQ: if the firmware executed it, it answers again
    }
    // BAD_CRC and BAD_LENGTH: the request arrived damaged (the firmware did not remember it),
    // the same SEQ again; BUSY: later, with a new SEQ.
    if ((r.status == LINK_NACK_BAD_CRC || r.status == LINK_NACK_BAD_LENGTH ||
         r.status == LINK_NACK_BUSY) &&
        attempt < options_.retries) {
      if (r.status == LINK_NACK_BUSY) {
        // The firmware remembers the BUSY answer for this SEQ: a new SEQ, after a wait.
        const std::chrono::microseconds until = stream_.now() + options_.busy_wait;
        std::array<std::uint8_t, 64> sink{};
        while (stream_.now() < until) {
          const std::size_t n = stream_.read(sink, until - stream_.now());
          rx_.insert(rx_.end(), sink.begin(), sink.begin() + static_cast<std::ptrdiff_t>(n));
        }
        seq = next_seq_++;
        request = encode_request(seq, cmd, payload);
      }
      continue;
    }
    return r;
  }
}

Response LinkClient::expect_ok(std::uint8_t cmd, std::span<const std::uint8_t> payload) {
  Response r = transact(cmd, payload);
  if (!r.ok()) throw LinkNack(cmd, r.status);
  return r;
}

std::vector<std::uint8_t> LinkClient::ping(std::span<const std::uint8_t> bytes) {
  return expect_ok(LINK_CMD_PING, bytes).payload;
}

VersionInfo LinkClient::version() {
  const Response r = expect_ok(LINK_CMD_VERSION, {});
  if (r.payload.size() != LINK_VERSION_PAYLOAD)
    throw std::runtime_error("VERSION: " + std::to_string(r.payload.size()) + " bytes");
  const auto& p = r.payload;
  return {p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]};
}

std::uint8_t LinkClient::read_register(std::uint8_t address) {
  const std::array<std::uint8_t, 1> p{address};
  const Response r = expect_ok(LINK_CMD_REG_READ, p);
  if (r.payload.size() != 1) throw std::runtime_error("REG_READ: a payload of the wrong size");
  return r.payload[0];
}

void LinkClient::write_register(std::uint8_t address, std::uint8_t value) {
  const std::array<std::uint8_t, 2> p{address, value};
  expect_ok(LINK_CMD_REG_WRITE, p);
}

std::vector<std::uint8_t> LinkClient::read_block(std::uint8_t address, std::uint8_t count) {
  const std::array<std::uint8_t, 2> p{address, count};
  Response r = expect_ok(LINK_CMD_BLOCK_READ, p);
  if (r.payload.size() != count) throw std::runtime_error("BLOCK_READ: a payload of the wrong size");
  return std::move(r.payload);
}

void LinkClient::write_block(std::uint8_t address, std::span<const std::uint8_t> values) {
  std::vector<std::uint8_t> p{address};
  p.insert(p.end(), values.begin(), values.end());
  expect_ok(LINK_CMD_BLOCK_WRITE, p);
}

void LinkClient::write_map(std::uint16_t offset, std::span<const std::uint8_t> bytes) {
  constexpr std::size_t kChunk = LINK_PAYLOAD_MAX - 2u;
  for (std::size_t at = 0; at < bytes.size(); at += kChunk) {
    const std::size_t n = std::min(kChunk, bytes.size() - at);
    const auto start = static_cast<std::uint16_t>(offset + at);
    std::vector<std::uint8_t> p{static_cast<std::uint8_t>(start & 0xFFu),
                                static_cast<std::uint8_t>(start >> 8)};
    p.insert(p.end(), bytes.begin() + static_cast<std::ptrdiff_t>(at),
             bytes.begin() + static_cast<std::ptrdiff_t>(at + n));
    expect_ok(LINK_CMD_MAP_WRITE, p);
  }
}

std::uint8_t LinkClient::read_camera(std::uint8_t sensor, std::uint8_t reg) {
  const std::array<std::uint8_t, 2> p{sensor, reg};
  const Response r = expect_ok(LINK_CMD_CAM_READ, p);
  if (r.payload.size() != 1) throw std::runtime_error("CAM_READ: a payload of the wrong size");
  return r.payload[0];
}

void LinkClient::write_camera(std::uint8_t sensor, std::uint8_t reg, std::uint8_t value) {
  const std::array<std::uint8_t, 3> p{sensor, reg, value};
  expect_ok(LINK_CMD_CAM_WRITE, p);
}

std::uint16_t LinkClient::commit(std::span<const std::pair<std::uint8_t, std::uint8_t>> set) {
  std::vector<std::uint8_t> p;
  for (const auto& [address, value] : set) {
    p.push_back(address);
    p.push_back(value);
  }
  const Response r = expect_ok(LINK_CMD_PARAM_COMMIT, p);
  if (r.payload.size() != 2) throw std::runtime_error("PARAM_COMMIT: a payload of the wrong size");
  return u16(r.payload, 0);
}

LinkStatus LinkClient::status() {
  const Response r = expect_ok(LINK_CMD_STATUS, {});
  if (r.payload.size() != LINK_STATUS_PAYLOAD)
    throw std::runtime_error("STATUS: a payload of the wrong size");
  const auto& p = r.payload;
  return {p[0],        u16(p, 1),  u16(p, 3),  u16(p, 5),
          u16(p, 7),   u16(p, 9),  u16(p, 11), u16(p, 13)};
}

std::vector<LinkClient::RawReply> LinkClient::send_raw(std::span<const std::uint8_t> bytes,
                                                       std::chrono::microseconds wait) {
  stream_.write(bytes);
  std::vector<RawReply> replies;
  std::vector<std::uint8_t> frame;
  bool decoded = false;
  const std::chrono::microseconds deadline = stream_.now() + wait;
  while (next_frame(frame, decoded, deadline)) {
    RawReply r;
    r.decoded = decoded;
    r.crc_ok = decoded && frame.size() >= LINK_CRC_BYTES + 1 &&
               link_crc16(frame.data(), static_cast<std::uint8_t>(frame.size())) == 0;
    r.frame = frame;
    replies.push_back(std::move(r));
  }
  return replies;
}

}  // namespace stereowalk::link
