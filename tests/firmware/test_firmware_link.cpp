// SPDX-License-Identifier: Apache-2.0
// The firmware (firmware/src, host port) on a test board: every command's ACK and payload, and
// what bad input gets: for valid packets, every single-byte corruption and truncation of the
// encoded frame, wrong LEN, bad CRCs, unknown commands, read-only and out-of-range writes each
// get the right NACK (or no answer where the framing is lost, then a clean resynchronization),
// and the registers stay as they were. Retries, UART framing errors, receive-ring overruns,
// the sensors' restart after SOFT_RESET and a sensor that does not answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../common/test_seed.hpp"
#include "stereowalk/regmap/camera_regs.h"
#include "stereowalk/regmap/stereo_regs.h"
#include "test_board.hpp"

namespace stereowalk::fwtest {
namespace {

namespace rm = regmap;
namespace cam = regmap::camera;

std::string hex(const Bytes& b) {
  std::ostringstream s;
  for (std::size_t i = 0; i < b.size(); ++i)
    s << (i ? " " : "") << std::hex << std::setw(2) << std::setfill('0') << unsigned{b[i]};
  return s.str();
}

// ---- CRC-16/CCITT-FALSE -------------------------------------------------------------------

std::uint16_t crc_bitwise(const Bytes& data) {
  std::uint16_t crc = 0xFFFF;
  for (const std::uint8_t byte : data) {
    crc = static_cast<std::uint16_t>(crc ^ (byte << 8));
    for (int i = 0; i < 8; ++i)
      crc = static_cast<std::uint16_t>((crc & 0x8000u) ? (crc << 1) ^ 0x1021u : crc << 1);
  }
  return crc;
}

TEST(LinkCrc, CheckValue) {
  const std::string check = "123456789";
  const Bytes b(check.begin(), check.end());
  EXPECT_EQ(link_crc16(b.data(), static_cast<std::uint8_t>(b.size())), 0x29B1);
  EXPECT_EQ(link_crc16(nullptr, 0), 0xFFFF);
  std::uint16_t crc = 0xFFFF;
  for (const std::uint8_t byte : b) crc = link_crc16_update(crc, byte);
  EXPECT_EQ(crc, 0x29B1);
}

TEST(LinkCrc, MatchesBitwiseDefinitionAndPacketsCheckToZero) {
  std::mt19937_64 rng(test::test_seed(0xC5C16));
  for (int t = 0; t < 2000; ++t) {
    Bytes d(rng() % 256);
    for (auto& x : d) x = static_cast<std::uint8_t>(rng());
    const std::uint16_t crc = link_crc16(d.data(), static_cast<std::uint8_t>(d.size()));
    ASSERT_EQ(crc, crc_bitwise(d)) << hex(d);
    if (d.size() <= 253) {
      const Bytes p = with_crc(d);
      EXPECT_EQ(link_crc16(p.data(), static_cast<std::uint8_t>(p.size())), 0u) << hex(p);
    }
  }
}

// ---- COBS -----------------------------------------------------------------------------------

// Textbook COBS (Cheshire and Baker): a code byte per run of at most 254 non-zero bytes.
Bytes cobs_reference(const Bytes& in) {
  Bytes out{0};
  std::size_t code_at = 0;
  std::uint8_t code = 1;
  for (const std::uint8_t byte : in) {
    if (byte == 0) {
      out[code_at] = code;
      code_at = out.size();
      out.push_back(0);
      code = 1;
      continue;
    }
    out.push_back(byte);
    if (++code == 0xFF) {
      out[code_at] = code;
      code_at = out.size();
      out.push_back(0);
      code = 1;
    }
  }
  out[code_at] = code;
  return out;
}

void expect_round_trip(const Bytes& in) {
  std::vector<std::uint8_t> out(300, 0xEE);
  const std::uint8_t n = link_cobs_encode(in.data(), static_cast<std::uint8_t>(in.size()), out.data());
  const Bytes ref = cobs_reference(in);
  ASSERT_EQ(n, ref.size()) << "length " << in.size() << ": " << hex(in);
  ASSERT_EQ(Bytes(out.begin(), out.begin() + n), ref) << hex(in);
  EXPECT_EQ(out[n], 0xEE) << "wrote past its count";
  EXPECT_EQ(std::count(out.begin(), out.begin() + n, 0), 0) << "a zero in the encoded bytes";
  const std::uint8_t m = link_cobs_decode(out.data(), n);
  ASSERT_NE(m, LINK_COBS_ERROR) << hex(ref);
  ASSERT_EQ(Bytes(out.begin(), out.begin() + m), in) << hex(ref);
}

TEST(LinkCobs, RandomRoundTrips) {
  std::mt19937_64 rng(test::test_seed(0xC0B5));
  for (const double zeros : {0.0, 0.004, 0.05, 0.3, 1.0}) {
    for (int len = 0; len <= 253; ++len) {
      for (int rep = 0; rep < 4; ++rep) {
        Bytes d(static_cast<std::size_t>(len));
        for (auto& x : d)
          x = std::uniform_real_distribution<>(0, 1)(rng) < zeros
                  ? 0
                  : static_cast<std::uint8_t>(1 + rng() % 255);
        expect_round_trip(d);
      }
    }
  }
}

TEST(LinkCobs, LongRuns) {
  // Runs of 252 and 253 non-zero bytes (one code byte each), 254 bytes with one zero anywhere
  // (255 encoded bytes, the most a uint8_t count holds).
  for (int run : {252, 253}) {
    expect_round_trip(Bytes(static_cast<std::size_t>(run), 0xFF));
    Bytes d(static_cast<std::size_t>(run), 0x01);
    d.push_back(0);
    expect_round_trip(d);
  }
  for (int zero_at = 0; zero_at < 254; ++zero_at) {
    Bytes d(254, 0x5A);
    d[static_cast<std::size_t>(zero_at)] = 0;
    expect_round_trip(d);
  }
  // A full 254-byte run (code 0xFF: no zero after it) as the decoder meets it, in the longest
  // frame a uint8_t length holds (255 bytes). Encoding it would take 256 bytes (a final code
  // byte), which link_cobs_encode's uint8_t count cannot say: its contract is length < 254.
  Bytes frame{0xFF};
  for (int i = 0; i < 254; ++i) frame.push_back(static_cast<std::uint8_t>(1 + i % 255));
  const Bytes expected(frame.begin() + 1, frame.end());
  Bytes buf = frame;
  ASSERT_EQ(link_cobs_decode(buf.data(), 255), 254);
  EXPECT_EQ(Bytes(buf.begin(), buf.begin() + 254), expected);
  // One byte short of its run: an error.
  Bytes short_run(frame.begin(), frame.begin() + 254);
  EXPECT_EQ(link_cobs_decode(short_run.data(), 254), LINK_COBS_ERROR);
}

TEST(LinkCobs, DecodeErrorsAndEdges) {
  Bytes past_end{0x05, 0x11, 0x22};  // promises 4 bytes, has 2
  EXPECT_EQ(link_cobs_decode(past_end.data(), 3), LINK_COBS_ERROR);
  Bytes zero_inside{0x02, 0x11, 0x00, 0x01};
  EXPECT_EQ(link_cobs_decode(zero_inside.data(), 4), LINK_COBS_ERROR);
  Bytes code_only{0x01};  // an empty packet
  EXPECT_EQ(link_cobs_decode(code_only.data(), 1), 0);
  Bytes one_zero{0x01, 0x01};  // a zero between two empty runs
  EXPECT_EQ(link_cobs_decode(one_zero.data(), 2), 1);
  EXPECT_EQ(one_zero[0], 0);
  Bytes ff_in_short_frame{0xFF, 0x11, 0x22};  // what the firmware sees of a 0xFF code byte
  EXPECT_EQ(link_cobs_decode(ff_in_short_frame.data(), 3), LINK_COBS_ERROR);
}

// ---- The firmware on the test board ------------------------------------------------------

constexpr std::uint8_t kKnownCommands[] = {
    LINK_CMD_PING,       LINK_CMD_VERSION,    LINK_CMD_REG_READ,  LINK_CMD_REG_WRITE,
    LINK_CMD_BLOCK_READ, LINK_CMD_BLOCK_WRITE, LINK_CMD_CAM_READ, LINK_CMD_CAM_WRITE,
    LINK_CMD_PARAM_COMMIT, LINK_CMD_STATUS, LINK_CMD_MAP_WRITE};

std::size_t camera_dump_index(unsigned sensor, std::uint8_t reg) {
  for (std::size_t i = 0; i < cam::kRegisters.size(); ++i)
    if (cam::kRegisters[i].address == reg) return rm::kRegisters.size() + sensor * cam::kRegisters.size() + i;
  return SIZE_MAX;
}
std::size_t fpga_dump_index(std::uint8_t address) {
  for (std::size_t i = 0; i < rm::kRegisters.size(); ++i)
    if (rm::kRegisters[i].address == address) return i;
  return SIZE_MAX;
}

// What a register map says of writing v at addr: the status, and the bits that are stored.
template <class Fields>
std::uint8_t map_write_status(const Fields& fields, std::uint8_t addr, std::uint8_t v,
                              std::uint8_t& stored_mask) {
  bool mapped = false;
  std::uint8_t writable = 0;
  stored_mask = 0;
  for (const auto& f : fields) {
    if (f.address != addr) continue;
    mapped = true;
    if (f.access != rm::Access::kReadOnly) writable = static_cast<std::uint8_t>(writable | f.mask());
    if (f.access == rm::Access::kReadWrite) stored_mask = static_cast<std::uint8_t>(stored_mask | f.mask());
  }
  if (!mapped) return LINK_NACK_BAD_ADDRESS;
  if (writable == 0) return LINK_NACK_READ_ONLY;
  if ((v & ~writable) != 0) return LINK_NACK_OUT_OF_RANGE;
  for (const auto& f : fields) {
    if (f.address != addr || f.access != rm::Access::kReadWrite) continue;
    const unsigned fv = (v & f.mask()) >> f.lsb;
    if (fv < f.min || fv > f.max) return LINK_NACK_OUT_OF_RANGE;
  }
  return LINK_OK;
}

bool map_shadowed(std::uint8_t addr) {
  for (const auto& f : rm::kFields)
    if (f.address == addr && f.shadowed) return true;
  return false;
}

class FirmwareLink : public ::testing::Test {
 protected:
  // Each byte as the UART interrupt delivers it, then one pass of the main loop.
  void feed(const Bytes& bytes) { fwtest::feed(fw, bytes); }

  std::vector<Response> responses() {
    const ParsedResponses p = parse_responses(board.tx);
    board.tx.clear();
    EXPECT_TRUE(p.ok()) << p.error;
    return p.responses;
  }

  // One request, one response with its SEQ and CMD.
  Response transact(std::uint8_t cmd, const Bytes& payload = {}) {
    const std::uint8_t seq = next_seq++;
    return transact_packet(request(seq, cmd, payload));
  }
  Response transact_packet(const Bytes& packet) {
    feed(encode_frame(packet));
    const auto rs = responses();
    if (rs.size() != 1) {
      ADD_FAILURE() << rs.size() << " responses to " << hex(packet);
      return Response{0, 0, 0xFF, {}, {}};
    }
    EXPECT_EQ(rs[0].seq, packet[0]) << hex(packet);
    EXPECT_EQ(rs[0].cmd, packet[1] | LINK_RESPONSE_FLAG) << hex(packet);
    return rs[0];
  }
  std::uint8_t status_of(std::uint8_t cmd, const Bytes& payload = {}) {
    return transact(cmd, payload).status;
  }

  // A PING with a fresh SEQ and a payload with a zero gets its echo: the link is in step.
  void expect_in_step(const std::string& context) {
    const std::uint8_t seq = next_seq++;
    const Bytes payload{seq, 0x00, 0xA5, static_cast<std::uint8_t>(~seq)};
    feed(encode_frame(request(seq, LINK_CMD_PING, payload)));
    const auto rs = responses();
    ASSERT_EQ(rs.size(), 1u) << "no resynchronization after " << context;
    EXPECT_EQ(rs[0].seq, seq) << context;
    EXPECT_EQ(rs[0].status, LINK_OK) << context;
    EXPECT_EQ(rs[0].payload, payload) << context;
  }

  TestBoard board;
  firmware::Firmware fw{board};
  std::uint8_t next_seq = 1;
};

TEST_F(FirmwareLink, PingEchoesItsPayload) {
  for (const Bytes& payload : {Bytes{}, Bytes{0x00}, Bytes{0xFF, 0x00, 0x00, 0x01},
                               Bytes(LINK_PAYLOAD_MAX, 0x00), Bytes(LINK_PAYLOAD_MAX, 0xFE)}) {
    const Response r = transact(LINK_CMD_PING, payload);
    EXPECT_EQ(r.status, LINK_OK);
    EXPECT_EQ(r.payload, payload) << hex(payload);
  }
  EXPECT_EQ(fw.counters().packets, 5);
  EXPECT_EQ(fw.counters().nacks, 0);
}

TEST_F(FirmwareLink, Version) {
  const Response r = transact(LINK_CMD_VERSION);
  EXPECT_EQ(r.status, LINK_OK);
  EXPECT_EQ(r.payload, (Bytes{LINK_PROTOCOL_VERSION, FW_VERSION_MAJOR, FW_VERSION_MINOR,
                              rm::kBlockId, rm::kBlockVersion, LINK_PAYLOAD_MAX,
                              static_cast<std::uint8_t>(rm::kRegisters.size()),
                              static_cast<std::uint8_t>(cam::kRegisters.size())}));
  EXPECT_EQ(r.payload.size(), LINK_VERSION_PAYLOAD);
  EXPECT_EQ(r.payload[3], 0x53);
}

TEST_F(FirmwareLink, RegisterReadAndWrite) {
  for (const auto& reg : rm::kRegisters) {
    const Response r = transact(LINK_CMD_REG_READ, {reg.address});
    EXPECT_EQ(r.status, LINK_OK) << reg.name;
    EXPECT_EQ(r.payload, Bytes{board.fpga.peek(reg.address)}) << reg.name;
  }
  EXPECT_EQ(transact(LINK_CMD_REG_READ, {STEREO_REG_WINDOW}).payload, Bytes{7});
  EXPECT_EQ(transact(LINK_CMD_REG_READ, {STEREO_REG_NUM_UNITS}).payload, Bytes{64});
  for (unsigned a = rm::kRegisters.size(); a < 256; ++a)
    EXPECT_EQ(status_of(LINK_CMD_REG_READ, {static_cast<std::uint8_t>(a)}), LINK_NACK_BAD_ADDRESS);

  const Response w = transact(LINK_CMD_REG_WRITE, {STEREO_REG_SCRATCH, 0x5A});
  EXPECT_EQ(w.status, LINK_OK);
  EXPECT_TRUE(w.payload.empty());
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0x5A);
  EXPECT_EQ(transact(LINK_CMD_REG_READ, {STEREO_REG_SCRATCH}).payload, Bytes{0x5A});
}

// Every address and value: ACK and exactly the register's writable bits stored, or the map's
// NACK (BAD_ADDRESS, READ_ONLY, OUT_OF_RANGE) and nothing changed.
TEST_F(FirmwareLink, RegisterWriteFollowsTheMapForEveryAddressAndValue) {
  int acks = 0;
  for (unsigned a = 0; a < 256; ++a) {
    for (unsigned v = 0; v < 256; ++v) {
      const auto addr = static_cast<std::uint8_t>(a);
      const auto value = static_cast<std::uint8_t>(v);
      std::uint8_t stored = 0;
      const std::uint8_t want = map_write_status(rm::kFields, addr, value, stored);
      Bytes expect = register_dump(board);
      if (want == LINK_OK) {
        expect[fpga_dump_index(addr)] = static_cast<std::uint8_t>(value & stored);
        if (map_shadowed(addr))
          expect[fpga_dump_index(rm::kStatusParamsPending.address)] |= rm::kStatusParamsPending.mask();
        // RECT_CTRL.SWAP (w1p) requests a swap: pending until a frame starts (none does here).
        if (addr == rm::kMapCtrlSwap.address && (value & rm::kMapCtrlSwap.mask()) != 0)
          expect[fpga_dump_index(rm::kRectStatusSwapPending.address)] |=
              rm::kRectStatusSwapPending.mask();
      }
      const std::size_t writes = board.fpga_writes.size();
      ASSERT_EQ(status_of(LINK_CMD_REG_WRITE, {addr, value}), want) << "addr " << a << " value " << v;
      ASSERT_EQ(register_dump(board), expect) << "addr " << a << " value " << v;
      ASSERT_EQ(board.fpga_writes.size(), writes + (want == LINK_OK ? 1u : 0u));
      acks += want == LINK_OK;
    }
  }
  // CTRL 8, DISP_MIN 62, DISP_MAX 62, DISP_OFFSET 64, UNIQUENESS 256, LR_MAX_DIFF 64,
  // RELIABILITY_MIN 256, OUTPUT_MODE 3, SCRATCH 256, RECT_CTRL 4, MAP_ADDR_LO 256, MAP_ADDR_HI 32,
  // MAP_DATA 256
  EXPECT_EQ(acks, 8 + 62 + 62 + 64 + 256 + 64 + 256 + 3 + 256 + 4 + 256 + 32 + 256);
}

TEST_F(FirmwareLink, BlockRead) {
  for (int i = 0; i < 0x1234; ++i) board.fpga.frame_done();
  const Response r = transact(LINK_CMD_BLOCK_READ, {0x00, static_cast<std::uint8_t>(rm::kRegisters.size())});
  ASSERT_EQ(r.status, LINK_OK);
  Bytes expect;
  for (const auto& reg : rm::kRegisters) expect.push_back(board.fpga.peek(reg.address));
  EXPECT_EQ(expect[STEREO_REG_FRAME_COUNT_HI], 0x12) << "read in order: LO latched HI";
  EXPECT_EQ(r.payload, expect);
  EXPECT_EQ(r.payload[STEREO_REG_FRAME_COUNT_LO], 0x34);

  EXPECT_EQ(transact(LINK_CMD_BLOCK_READ, {STEREO_REG_SCRATCH, 1}).payload, Bytes{0});
  EXPECT_EQ(transact(LINK_CMD_BLOCK_READ, {STEREO_REG_WINDOW, 2}).payload, (Bytes{7, 64}));
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_READ, {0x00, 0}), LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_READ, {0x00, LINK_PAYLOAD_MAX + 1}), LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_READ, {0x00}), LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_READ, {0x00, 1, 1}), LINK_NACK_BAD_LENGTH);
  const auto last = static_cast<std::uint8_t>(rm::kRegisters.size() - 1);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_READ, {last, 2}), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_READ,
                      {0x00, static_cast<std::uint8_t>(rm::kRegisters.size() + 1)}),
            LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_READ, {0xFF, 1}), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_READ, {0xF0, LINK_PAYLOAD_MAX}), LINK_NACK_BAD_ADDRESS);
}

TEST_F(FirmwareLink, BlockWriteChecksEverythingFirst) {
  const Bytes params{5, 40, 0, 200, 1, 255, 2};  // DISP_MIN .. OUTPUT_MODE
  Bytes payload{STEREO_REG_DISP_MIN};
  payload.insert(payload.end(), params.begin(), params.end());
  const Response r = transact(LINK_CMD_BLOCK_WRITE, payload);
  EXPECT_EQ(r.status, LINK_OK);
  EXPECT_TRUE(r.payload.empty());
  for (std::size_t i = 0; i < params.size(); ++i)
    EXPECT_EQ(board.fpga.peek(static_cast<std::uint8_t>(STEREO_REG_DISP_MIN + i)), params[i]);
  EXPECT_TRUE(board.fpga.peek(STEREO_REG_STATUS) & STEREO_STATUS_PARAMS_PENDING_MASK);

  // One bad value anywhere: refused, and nothing at all written (the others differ from what
  // the registers hold, so a partial write would show).
  const Bytes before = register_dump(board);
  const std::size_t writes = board.fpga_writes.size();
  const Bytes other{6, 41, 1, 201, 2, 254, 1};
  const std::pair<std::size_t, std::uint8_t> illegal[] = {{0, 62}, {0, 0x40}, {1, 1},
                                                          {1, 0x80}, {6, 3}, {6, 0x11}};
  for (const auto& [at, value] : illegal) {
    Bytes p{STEREO_REG_DISP_MIN};
    p.insert(p.end(), other.begin(), other.end());
    p[1 + at] = value;
    EXPECT_EQ(status_of(LINK_CMD_BLOCK_WRITE, p), LINK_NACK_OUT_OF_RANGE) << hex(p);
  }
  // Spanning a read-only register, past the map, too short.
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_WRITE, {STEREO_REG_OUTPUT_MODE, 1, 0, 0}), LINK_NACK_READ_ONLY);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_WRITE, {STEREO_REG_CTRL, 1, 0}), LINK_NACK_READ_ONLY);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_WRITE,
                      {static_cast<std::uint8_t>(rm::kRegisters.size() - 1), 1, 2}),
            LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_WRITE, {0xFF, 1}), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_WRITE, {STEREO_REG_SCRATCH}), LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(register_dump(board), before);
  EXPECT_EQ(board.fpga_writes.size(), writes);

  // The whole map as it reads, from address 0: it spans read-only registers.
  Bytes all{0x00};
  for (const auto& reg : rm::kRegisters) all.push_back(board.fpga.peek(reg.address));
  EXPECT_EQ(status_of(LINK_CMD_BLOCK_WRITE, all), LINK_NACK_READ_ONLY);
  EXPECT_EQ(board.fpga_writes.size(), writes);
}

TEST_F(FirmwareLink, CameraReadAndWrite) {
  for (std::uint8_t s = 0; s < LINK_CAMERA_COUNT; ++s) {
    for (const auto& reg : cam::kRegisters) {
      const Response r = transact(LINK_CMD_CAM_READ, {s, reg.address});
      EXPECT_EQ(r.status, LINK_OK) << reg.name;
      EXPECT_EQ(r.payload, Bytes{board.sensors[s].peek(reg.address)}) << reg.name;
    }
  }
  EXPECT_EQ(transact(LINK_CMD_CAM_READ, {1, CAMERA_REG_CHIP_ID}).payload, Bytes{0x76});
  EXPECT_EQ(transact(LINK_CMD_CAM_READ, {0, CAMERA_REG_GAIN}).payload, Bytes{16});

  const Response w = transact(LINK_CMD_CAM_WRITE, {1, CAMERA_REG_GAIN, 64});
  EXPECT_EQ(w.status, LINK_OK);
  EXPECT_TRUE(w.payload.empty());
  EXPECT_EQ(board.sensors[1].peek(CAMERA_REG_GAIN), 64);
  EXPECT_EQ(board.sensors[0].peek(CAMERA_REG_GAIN), 16);
  EXPECT_EQ(transact(LINK_CMD_CAM_READ, {1, CAMERA_REG_GAIN}).payload, Bytes{64});

  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {2, 0}), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {0xFF, 0}), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {0, CAMERA_REG_COUNT}), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {0}), LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {2, CAMERA_REG_GAIN, 64}), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {0, CAMERA_REG_GAIN}), LINK_NACK_BAD_LENGTH);
}

// Every sensor, register and value, as for the FPGA's registers.
TEST_F(FirmwareLink, CameraWriteFollowsTheMapForEveryRegisterAndValue) {
  int acks = 0;
  std::vector<std::uint8_t> regs;
  for (unsigned r = 0; r < 16; ++r) regs.push_back(static_cast<std::uint8_t>(r));
  regs.push_back(0x80);
  regs.push_back(0xFF);
  for (std::uint8_t s = 0; s <= LINK_CAMERA_COUNT; ++s) {
    for (const std::uint8_t reg : regs) {
      for (unsigned v = 0; v < 256; ++v) {
        const auto value = static_cast<std::uint8_t>(v);
        std::uint8_t stored = 0;
        std::uint8_t want = s < LINK_CAMERA_COUNT ? map_write_status(cam::kFields, reg, value, stored)
                                                  : LINK_NACK_BAD_ADDRESS;
        Bytes expect = register_dump(board);
        if (want == LINK_OK) {
          if (reg == CAMERA_REG_CTRL && (value & CAMERA_CTRL_SOFT_RESET_MASK)) {
            for (const auto& f : cam::kFields)
              if (f.access != rm::Access::kWrite1Pulse) expect[camera_dump_index(s, f.address)] = 0;
            for (const auto& f : cam::kFields)
              if (f.access != rm::Access::kWrite1Pulse)
                expect[camera_dump_index(s, f.address)] |= static_cast<std::uint8_t>(f.reset << f.lsb);
          } else {
            expect[camera_dump_index(s, reg)] = static_cast<std::uint8_t>(value & stored);
          }
        }
        ASSERT_EQ(status_of(LINK_CMD_CAM_WRITE, {s, reg, value}), want)
            << "sensor " << int{s} << " reg " << int{reg} << " value " << v;
        ASSERT_EQ(register_dump(board), expect)
            << "sensor " << int{s} << " reg " << int{reg} << " value " << v;
        board.now += 2;  // past any restart
        acks += want == LINK_OK;
      }
    }
  }
  // per sensor: CTRL 8 (bits 0, 1, 7), GAIN 113, EXPOSURE 255, AWB 2 x 240, AGC_TARGET 225
  EXPECT_EQ(acks, 2 * (8 + 113 + 255 + 2 * 240 + 225));
}

TEST_F(FirmwareLink, ParamCommitWritesUnderHoldAndAnswersFrameCount) {
  for (int i = 0; i < 0x1234; ++i) board.fpga.frame_done();
  board.fpga.write(STEREO_REG_CTRL, 0);  // ENABLE off: the commit must leave it off
  board.fpga_writes.clear();
  const Bytes pairs{STEREO_REG_DISP_MIN,   8, STEREO_REG_DISP_MAX,        40,
                    STEREO_REG_UNIQUENESS,  0, STEREO_REG_OUTPUT_MODE,     1,
                    STEREO_REG_DISP_OFFSET, 9, STEREO_REG_RELIABILITY_MIN, 77};
  const Response r = transact(LINK_CMD_PARAM_COMMIT, pairs);
  ASSERT_EQ(r.status, LINK_OK);
  EXPECT_EQ(r.payload, (Bytes{0x34, 0x12}));
  for (std::size_t i = 0; i < pairs.size(); i += 2)
    EXPECT_EQ(board.fpga.peek(pairs[i]), pairs[i + 1]) << int{pairs[i]};
  // Hold on, the set, hold off; nothing else touched.
  ASSERT_EQ(board.fpga_writes.size(), pairs.size() / 2 + 2);
  EXPECT_EQ(board.fpga_writes.front(),
            std::make_pair(std::uint8_t{STEREO_REG_CTRL}, std::uint8_t{STEREO_CTRL_PARAM_HOLD_MASK}));
  for (std::size_t i = 0; i < pairs.size(); i += 2)
    EXPECT_EQ(board.fpga_writes[1 + i / 2], std::make_pair(pairs[i], pairs[i + 1]));
  EXPECT_EQ(board.fpga_writes.back(), std::make_pair(std::uint8_t{STEREO_REG_CTRL}, std::uint8_t{0}));
  EXPECT_EQ(board.fpga.peek(STEREO_REG_CTRL), 0) << "PARAM_HOLD released, ENABLE left alone";

  board.fpga.write(STEREO_REG_CTRL, STEREO_CTRL_ENABLE_MASK);
  ASSERT_TRUE(board.fpga.frame_start());
  // LR_MAX_DIFF keeps its reset value.
  EXPECT_EQ(board.fpga.active_params(),
            (hls::EngineParams{9, 8, 40, 0, static_cast<std::uint8_t>(rm::kLrMaxDiff.reset), 77}));
  EXPECT_EQ(board.fpga.active_mode(), 1);
}

// Frame starts between the commit's bus writes (the engine does not wait for the MCU): each
// takes the old set or the whole new one, never a mix.
TEST_F(FirmwareLink, ParamCommitIsTakenWholeByFrameStarts) {
  const hls::EngineParams old_params = board.fpga.active_params();
  const hls::EngineParams new_params{1, 10, 50, 2, 3, 4};
  const Bytes pairs{STEREO_REG_DISP_MIN,   10, STEREO_REG_DISP_MAX,    50, STEREO_REG_DISP_OFFSET, 1,
                    STEREO_REG_UNIQUENESS,  2, STEREO_REG_LR_MAX_DIFF,  3,
                    STEREO_REG_RELIABILITY_MIN, 4};
  std::vector<hls::EngineParams> seen;
  board.after_fpga_write = [&] {
    ASSERT_TRUE(board.fpga.frame_start());
    board.fpga.frame_done();
    seen.push_back(board.fpga.active_params());
  };
  const Response r = transact(LINK_CMD_PARAM_COMMIT, pairs);
  EXPECT_EQ(r.status, LINK_OK);
  ASSERT_EQ(seen.size(), pairs.size() / 2 + 2);
  for (std::size_t i = 0; i < seen.size(); ++i)
    EXPECT_TRUE(seen[i] == old_params || seen[i] == new_params) << "frame " << i << " took a mix";
  EXPECT_EQ(seen.back(), new_params);
  EXPECT_FALSE(board.fpga.peek(STEREO_REG_STATUS) & STEREO_STATUS_PARAMS_REJECTED_MASK);
  // FRAME_COUNT read after the release: every frame so far.
  EXPECT_EQ(r.payload, (Bytes{static_cast<std::uint8_t>(seen.size()), 0}));
}

TEST_F(FirmwareLink, ParamCommitRefusals) {
  const Bytes before = register_dump(board);
  // Not a parameter: writable but not shadowed, read-only, unmapped.
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_SCRATCH, 1}), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_CTRL, 1}), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_NUM_UNITS, 64}), LINK_NACK_READ_ONLY);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_ID, 0x53}), LINK_NACK_READ_ONLY);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {static_cast<std::uint8_t>(rm::kRegisters.size()), 0}),
            LINK_NACK_BAD_ADDRESS);
  // ... after good pairs: the whole set refused.
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_UNIQUENESS, 1, STEREO_REG_STATUS, 0}),
            LINK_NACK_READ_ONLY);
  // Ranges, and DISP_MAX >= DISP_MIN + 2 with the registers it leaves alone (MAX 63 now).
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_DISP_MIN, 62}), LINK_NACK_OUT_OF_RANGE);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_OUTPUT_MODE, 3}), LINK_NACK_OUT_OF_RANGE);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_DISP_OFFSET, 64}), LINK_NACK_OUT_OF_RANGE);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_LR_MAX_DIFF, 64}), LINK_NACK_OUT_OF_RANGE);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_DISP_MIN, 20, STEREO_REG_DISP_MAX, 21}),
            LINK_NACK_OUT_OF_RANGE);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_DISP_MAX, 21, STEREO_REG_DISP_MIN, 20}),
            LINK_NACK_OUT_OF_RANGE);
  // Lengths: none, odd.
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {}), LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_UNIQUENESS}), LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_UNIQUENESS, 1, STEREO_REG_LR_MAX_DIFF}),
            LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(register_dump(board), before);
  EXPECT_TRUE(board.fpga_writes.empty());

  // DISP_MIN 61 fits DISP_MAX 63; then DISP_MAX 62 alone does not fit DISP_MIN 61.
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_DISP_MIN, 61}), LINK_OK);
  const Bytes after = register_dump(board);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_DISP_MAX, 62}), LINK_NACK_OUT_OF_RANGE);
  EXPECT_EQ(register_dump(board), after);
  // 16 pairs is the most (LINK_PAYLOAD_MAX bytes): accepted.
  Bytes sixteen;
  for (int i = 0; i < 16; ++i) {
    sixteen.push_back(STEREO_REG_UNIQUENESS);
    sixteen.push_back(static_cast<std::uint8_t>(i));
  }
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, sixteen), LINK_OK);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_UNIQUENESS), 15);
}

TEST_F(FirmwareLink, StatusReportsEngineAndCounters) {
  for (int i = 0; i < 300; ++i) board.fpga.frame_done();
  transact(LINK_CMD_PING, {1});                                         // packet 1
  EXPECT_EQ(status_of(LINK_CMD_REG_WRITE, {STEREO_REG_ID, 0}), LINK_NACK_READ_ONLY);  // 2, nack 1
  Bytes bad = request(next_seq++, LINK_CMD_PING, {2});
  bad.back() ^= 0x01;
  EXPECT_EQ(transact_packet(bad).status, LINK_NACK_BAD_CRC);           // crc 1, nack 2
  feed({0x05, 0x01, 0x00});                                             // COBS error: framing 1
  EXPECT_TRUE(responses().empty());
  feed({0x01, 0x00});                                                   // empty packet: nack 3
  EXPECT_EQ(responses().size(), 1u);
  const Bytes ping = encode_frame(request(next_seq++, LINK_CMD_PING, {3}));
  feed(ping);                                                           // packet 3
  feed(ping);                                                           // retry 1
  EXPECT_EQ(responses().size(), 2u);
  fw.uart_rx(0x11, false);
  fw.uart_rx(0x22, true);                                               // framing 2
  feed({0x00});
  for (int i = 0; i < 70; ++i) fw.uart_rx(0x01, false);                 // 63 fit: overruns 7
  fw.poll();                                                            // framing 3 (dropped)
  feed({0x00});
  EXPECT_TRUE(responses().empty());
  board.fpga.write(STEREO_REG_DISP_MIN, 1);                             // PARAMS_PENDING

  const Response r = transact(LINK_CMD_STATUS);                         // packet 4
  ASSERT_EQ(r.status, LINK_OK);
  ASSERT_EQ(r.payload.size(), LINK_STATUS_PAYLOAD);
  EXPECT_EQ(r.payload, (Bytes{STEREO_STATUS_PARAMS_PENDING_MASK, 300 & 0xFF, 300 >> 8,
                              4, 0, 1, 0, 3, 0, 7, 0, 3, 0, 1, 0}));
  const fw_counters_t c = fw.counters();
  EXPECT_EQ(c.packets, 4);
  EXPECT_EQ(c.crc_errors, 1);
  EXPECT_EQ(c.framing_errors, 3);
  EXPECT_EQ(c.overruns, 7);
  EXPECT_EQ(c.nacks, 3);
  EXPECT_EQ(c.retries, 1);
  EXPECT_EQ(status_of(LINK_CMD_STATUS, {0}), LINK_NACK_BAD_LENGTH);
}

// MAP_WRITE: the pointer, then one MAP_DATA write per byte, into the buffer that is not
// active; after RECT_CTRL.SWAP and a frame start the frame's map holds the bytes.
TEST_F(FirmwareLink, MapWriteFillsTheBackBufferThroughThePointer) {
  Bytes payload{0x10, 0x01};  // offset 0x0110: node (2, 1), left sx first
  for (int i = 0; i < 16; ++i) payload.push_back(static_cast<std::uint8_t>(0xA0 + i));
  board.fpga_writes.clear();
  EXPECT_EQ(status_of(LINK_CMD_MAP_WRITE, payload), LINK_OK);
  ASSERT_EQ(board.fpga_writes.size(), 18u);
  EXPECT_EQ(board.fpga_writes[0], std::pair(std::uint8_t{STEREO_REG_MAP_ADDR_LO}, std::uint8_t{0x10}));
  EXPECT_EQ(board.fpga_writes[1], std::pair(std::uint8_t{STEREO_REG_MAP_ADDR_HI}, std::uint8_t{0x01}));
  for (std::size_t i = 2; i < 18; ++i)
    EXPECT_EQ(board.fpga_writes[i], std::pair(std::uint8_t{STEREO_REG_MAP_DATA}, payload[i])) << i;
  // Nothing is active yet: the frame passes through (ENABLE 0) and then reads buffer 0.
  EXPECT_EQ(status_of(LINK_CMD_REG_WRITE, {STEREO_REG_MAP_CTRL, STEREO_MAP_CTRL_SWAP_MASK}),
            LINK_OK);
  EXPECT_NE(board.fpga.peek(STEREO_REG_RECT_STATUS) & STEREO_RECT_STATUS_SWAP_PENDING_MASK, 0);
  EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_RECT_CTRL, STEREO_RECT_CTRL_ENABLE_MASK}),
            LINK_OK);
  ASSERT_TRUE(board.fpga.frame_start());
  EXPECT_EQ(board.fpga.peek(STEREO_REG_RECT_STATUS),
            STEREO_RECT_STATUS_ACTIVE_MAP_MASK);  // swapped, nothing pending
  const auto map = board.fpga.frame_map(352, 288);
  ASSERT_TRUE(map.has_value());
  EXPECT_EQ(static_cast<std::uint16_t>(map->left.x_at(2, 1)), 0xA1A0);
  EXPECT_EQ(static_cast<std::uint16_t>(map->left.y_at(2, 1)), 0xA3A2);
  EXPECT_EQ(static_cast<std::uint16_t>(map->right.x_at(2, 1)), 0xA5A4);
  EXPECT_EQ(static_cast<std::uint16_t>(map->right.y_at(2, 1)), 0xA7A6);
  EXPECT_EQ(static_cast<std::uint16_t>(map->left.x_at(3, 1)), 0xA9A8);
  EXPECT_EQ(static_cast<std::uint16_t>(map->right.y_at(3, 1)), 0xAFAE);
}

TEST_F(FirmwareLink, MapWriteRefusals) {
  const unsigned map_bytes = (STEREO_MAP_ADDR_HI_MAX + 1u) << 8;  // 8 KiB
  const auto at = [](unsigned offset, std::size_t count) {
    Bytes p(2 + count, 0x5A);
    p[0] = static_cast<std::uint8_t>(offset);
    p[1] = static_cast<std::uint8_t>(offset >> 8);
    return p;
  };
  board.fpga_writes.clear();
  EXPECT_EQ(status_of(LINK_CMD_MAP_WRITE, {}), LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(status_of(LINK_CMD_MAP_WRITE, {0x00, 0x00}), LINK_NACK_BAD_LENGTH);
  EXPECT_EQ(status_of(LINK_CMD_MAP_WRITE, at(map_bytes - 3, 4)), LINK_NACK_BAD_ADDRESS);
  EXPECT_EQ(status_of(LINK_CMD_MAP_WRITE, at(0xFFFF, 1)), LINK_NACK_BAD_ADDRESS);
  EXPECT_TRUE(board.fpga_writes.empty()) << "a refused request wrote nothing";
  EXPECT_EQ(status_of(LINK_CMD_MAP_WRITE, at(map_bytes - 30, LINK_PAYLOAD_MAX - 2)), LINK_OK);
  EXPECT_EQ(status_of(LINK_CMD_MAP_WRITE, at(0, 1)), LINK_OK);
  EXPECT_EQ(board.fpga_writes.size(), 2u + 30u + 3u);
}

TEST_F(FirmwareLink, EachCommandChecksItsLength) {
  const Bytes before = register_dump(board);
  const struct {
    std::uint8_t cmd;
    Bytes payload;
  } cases[] = {
      {LINK_CMD_VERSION, {0}},
      {LINK_CMD_REG_READ, {}},
      {LINK_CMD_REG_READ, {0, 0}},
      {LINK_CMD_REG_WRITE, {STEREO_REG_SCRATCH}},
      {LINK_CMD_REG_WRITE, {STEREO_REG_SCRATCH, 1, 2}},
      {LINK_CMD_BLOCK_READ, {}},
      {LINK_CMD_BLOCK_WRITE, {}},
      {LINK_CMD_MAP_WRITE, {0x00, 0x00}},
      {LINK_CMD_CAM_READ, {0, 3, 0}},
      {LINK_CMD_CAM_WRITE, {0, 3, 64, 0}},
      {LINK_CMD_CAM_WRITE, {}},
      {LINK_CMD_STATUS, {1, 2}},
  };
  for (const auto& c : cases)
    EXPECT_EQ(status_of(c.cmd, c.payload), LINK_NACK_BAD_LENGTH) << int{c.cmd} << ": " << hex(c.payload);
  EXPECT_EQ(register_dump(board), before);
  EXPECT_TRUE(board.fpga_writes.empty());
}

// ---- Bad input ---------------------------------------------------------------------------

// Feeds a stream that is not a valid request and checks what comes back against what the
// protocol says of its frames: no answer where the framing is lost, NACK BAD_LENGTH for a
// packet too short for a CRC, NACK BAD_CRC; the counters; the registers unchanged; then the
// link is in step. A frame that decodes to a packet with a correct CRC is printed: when its
// LEN does not match it must get NACK BAD_LENGTH like any such packet; when it does, it is a
// valid request (the firmware may rightly execute it) and is returned for the caller to report.
class BadInput : public FirmwareLink {
 protected:
  void SetUp() override { baseline = register_dump(board); }

  std::vector<Bytes> check(Bytes stream, const std::string& context) {
    std::vector<Bytes> valid;
    if (stream.empty() || stream.back() != LINK_FRAME_DELIMITER)
      stream.push_back(LINK_FRAME_DELIMITER);  // the host's resynchronization after a timeout
    const auto frames = split_frames(stream);
    const fw_counters_t c0 = fw.counters();
    feed(stream);
    const auto rs = responses();
    std::size_t next = 0;
    unsigned lost = 0, bad_crc = 0, nacks = 0, crc_ok = 0;
    for (const Frame& f : frames) {
      if (f.kind == Frame::kLost) {
        ++lost;
        continue;
      }
      if (next >= rs.size()) {
        ADD_FAILURE() << context << ": no answer to " << hex(f.packet);
        return valid;
      }
      const Response& r = rs[next++];
      EXPECT_EQ(r.seq, f.seq()) << context;
      EXPECT_EQ(r.cmd, f.cmd() | LINK_RESPONSE_FLAG) << context;
      ++nacks;
      if (f.kind == Frame::kShort) {
        EXPECT_EQ(r.status, LINK_NACK_BAD_LENGTH) << context;
      } else if (f.kind == Frame::kBadCrc) {
        EXPECT_EQ(r.status, LINK_NACK_BAD_CRC) << context;
        ++bad_crc;
      } else {
        ++crc_ok;
        const bool len_matches = f.packet[LINK_OFFSET_REQUEST_LEN] + LINK_REQUEST_MIN == f.packet.size();
        std::cout << context << ": decodes to a packet with a correct CRC: " << hex(f.packet)
                  << (len_matches ? " (a valid request)" : " (LEN does not match)") << "\n";
        if (len_matches) {
          valid.push_back(f.packet);
        } else {
          EXPECT_EQ(r.status, LINK_NACK_BAD_LENGTH) << context;
        }
      }
    }
    EXPECT_EQ(next, rs.size()) << context << ": more answers than frames";
    for (std::size_t i = next; i < rs.size(); ++i)
      EXPECT_NE(rs[i].status, LINK_OK) << context << ": an ACK of something not sent";
    crc_valid += crc_ok;
    const fw_counters_t c1 = fw.counters();
    if (valid.empty()) {
      EXPECT_EQ(c1.packets, c0.packets) << context;
      EXPECT_EQ(c1.crc_errors, c0.crc_errors + bad_crc) << context;
      EXPECT_EQ(c1.framing_errors, c0.framing_errors + lost) << context;
      EXPECT_EQ(c1.nacks, c0.nacks + nacks) << context;
      EXPECT_EQ(register_dump(board), baseline) << context;
    }
    expect_in_step(context);
    return valid;
  }

  Bytes baseline;
  int crc_valid = 0;  // frames with a correct CRC (and a LEN that does not match) so far
};

// Write requests (so that "the registers unchanged" says something), with zeros inside so
// that the frames have several COBS code bytes.
std::vector<Bytes> write_requests() {
  return {
      request(0x21, LINK_CMD_REG_WRITE, {STEREO_REG_SCRATCH, 0xA5}),
      request(0x00, LINK_CMD_CAM_WRITE, {0, CAMERA_REG_GAIN, 0x40}),
      request(0x7F, LINK_CMD_PARAM_COMMIT,
              {STEREO_REG_DISP_MIN, 4, STEREO_REG_LR_MAX_DIFF, 0, STEREO_REG_OUTPUT_MODE, 2}),
      request(0xFE, LINK_CMD_BLOCK_WRITE, {STEREO_REG_DISP_MIN, 0, 33, 0, 0, 0, 0, 1}),
  };
}

// The requests really write: sent intact, each changes the registers.
TEST_F(BadInput, TheCorruptedRequestsWrite) {
  for (const Bytes& req : write_requests()) {
    const Bytes before = register_dump(board);
    EXPECT_EQ(transact_packet(req).status, LINK_OK) << hex(req);
    EXPECT_NE(register_dump(board), before) << hex(req);
  }
}

TEST_F(BadInput, EverySingleByteCorruption) {
  int cases = 0;
  std::vector<Bytes> valid;
  for (const Bytes& req : write_requests()) {
    const Bytes frame = encode_frame(req);
    for (std::size_t pos = 0; pos < frame.size(); ++pos) {
      for (unsigned v = 0; v < 256; ++v) {
        if (v == frame[pos]) continue;
        Bytes bad = frame;
        bad[pos] = static_cast<std::uint8_t>(v);
        const auto got = check(bad, hex(req) + " byte " + std::to_string(pos) + " = " +
                                        std::to_string(v));
        valid.insert(valid.end(), got.begin(), got.end());
        ++cases;
        if (HasFatalFailure() || HasFailure()) return;
      }
    }
  }
  std::cout << cases << " corruptions, " << crc_valid << " decoded to a packet with a correct "
            << "CRC but a LEN that does not match, " << valid.size() << " to a valid request\n";
  EXPECT_TRUE(valid.empty()) << "CRC-16 and LEN let a single-byte corruption through";
  // The delimiter turned into 01, then the host's delimiter: the packet gains a trailing zero,
  // to which a CRC without a final XOR is blind (the CRC of packet + CRC is 0, and stays 0).
  // Only LEN tells; one such case per request.
  EXPECT_EQ(crc_valid, static_cast<int>(write_requests().size()));
  EXPECT_GT(fw.counters().crc_errors, 1000);
  EXPECT_GT(fw.counters().framing_errors, 10);
}

TEST_F(BadInput, EveryTruncation) {
  for (const Bytes& req : write_requests()) {
    const Bytes frame = encode_frame(req);
    // The encoded frame cut short (and ended by the delimiter)...
    for (std::size_t k = 0; k + 1 < frame.size(); ++k) {
      Bytes cut(frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(k));
      cut.push_back(LINK_FRAME_DELIMITER);
      EXPECT_TRUE(check(cut, hex(req) + " encoded cut to " + std::to_string(k)).empty());
    }
    // ... the packet cut short, then encoded...
    for (std::size_t k = 0; k < req.size(); ++k) {
      const Bytes cut(req.begin(), req.begin() + static_cast<std::ptrdiff_t>(k));
      EXPECT_TRUE(check(encode_frame(cut), hex(req) + " cut to " + std::to_string(k)).empty());
    }
    // ... and the frame cut before its delimiter, the next request running into it.
    const Bytes next = encode_frame(request(0x99, LINK_CMD_REG_WRITE, {STEREO_REG_SCRATCH, 0x5A}));
    for (std::size_t k = 1; k + 1 < frame.size(); ++k) {
      Bytes open(frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(k));
      open.insert(open.end(), next.begin(), next.end());
      EXPECT_TRUE(check(open, hex(req) + " unfinished at " + std::to_string(k)).empty());
    }
  }
}

TEST_F(BadInput, EmptyFramesAreIgnored) {
  feed({0x00, 0x00, 0x00});
  EXPECT_TRUE(board.tx.empty());
  EXPECT_EQ(fw.counters().framing_errors, 0);
  expect_in_step("empty frames");
}

TEST_F(BadInput, BadCrc) {
  for (const Bytes& req : write_requests()) {
    for (int bit = 0; bit < 16; ++bit) {
      Bytes bad = req;
      bad[bad.size() - 1 - static_cast<std::size_t>(bit / 8)] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      EXPECT_TRUE(check(encode_frame(bad), hex(bad)).empty());
    }
    Bytes swapped = req;  // sent least significant byte first
    std::swap(swapped[swapped.size() - 1], swapped[swapped.size() - 2]);
    EXPECT_TRUE(check(encode_frame(swapped), hex(swapped)).empty());
    Bytes none(req.begin(), req.end() - 2);  // no CRC at all
    EXPECT_TRUE(check(encode_frame(none), hex(none)).empty());
  }
  EXPECT_EQ(fw.counters().crc_errors, 4 * 18);
}

TEST_F(BadInput, LenNotMatchingThePacket) {
  for (unsigned len = 0; len < 256; ++len) {
    if (len == 2) continue;
    const Response r = transact_packet(request_with_len(
        next_seq++, LINK_CMD_REG_WRITE, static_cast<std::uint8_t>(len), {STEREO_REG_SCRATCH, 0x99}));
    EXPECT_EQ(r.status, LINK_NACK_BAD_LENGTH) << "LEN " << len;
  }
  // A payload longer than LINK_PAYLOAD_MAX with a matching LEN: refused while the frame fits
  // the receiver (LINK_ENCODED_MAX encoded bytes: one byte more), lost beyond.
  const std::size_t longest = LINK_ENCODED_MAX - 1 - LINK_REQUEST_MIN;  // decoded payload
  ASSERT_EQ(longest, LINK_PAYLOAD_MAX + 1);
  for (const Bytes& payload : {Bytes(longest, 0x11), Bytes(longest, 0x00)}) {
    const Bytes req = request(next_seq++, LINK_CMD_PING, payload);
    ASSERT_EQ(encode_frame(req).size() - 1, LINK_ENCODED_MAX);
    EXPECT_EQ(transact_packet(req).status, LINK_NACK_BAD_LENGTH);
  }
  const std::uint16_t framing = fw.counters().framing_errors;
  for (std::size_t n = longest + 1; n <= 250; n += 61) {
    const Bytes req = request(next_seq++, LINK_CMD_PING, Bytes(n, 0x11));
    ASSERT_GT(encode_frame(req).size() - 1, LINK_ENCODED_MAX);
    EXPECT_TRUE(check(encode_frame(req), "oversized " + std::to_string(n)).empty());
  }
  EXPECT_GT(fw.counters().framing_errors, framing);
  EXPECT_EQ(register_dump(board), baseline);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0);
}

TEST_F(BadInput, UnknownCommands) {
  int unknown = 0;
  for (unsigned cmd = 0; cmd < 256; ++cmd) {
    if (std::find(std::begin(kKnownCommands), std::end(kKnownCommands), cmd) != std::end(kKnownCommands))
      continue;
    for (const Bytes& payload : {Bytes{}, Bytes{STEREO_REG_SCRATCH, 0x77}}) {
      const Response r = transact(static_cast<std::uint8_t>(cmd), payload);
      EXPECT_EQ(r.status, LINK_NACK_UNKNOWN_COMMAND) << cmd;
      EXPECT_TRUE(r.payload.empty());
    }
    ++unknown;
  }
  EXPECT_EQ(unknown, 245);
  EXPECT_EQ(register_dump(board), baseline);
  EXPECT_TRUE(board.fpga_writes.empty());
}

TEST_F(BadInput, WritesToReadOnlyRegisters) {
  int read_only = 0;
  for (const auto& reg : rm::kRegisters) {
    std::uint8_t stored = 0;
    if (map_write_status(rm::kFields, reg.address, 0, stored) != LINK_NACK_READ_ONLY) continue;
    ++read_only;
    for (const std::uint8_t v : {std::uint8_t{0}, board.fpga.peek(reg.address), std::uint8_t{0xFF}}) {
      EXPECT_EQ(status_of(LINK_CMD_REG_WRITE, {reg.address, v}), LINK_NACK_READ_ONLY) << reg.name;
      EXPECT_EQ(status_of(LINK_CMD_BLOCK_WRITE, {reg.address, v}), LINK_NACK_READ_ONLY) << reg.name;
      EXPECT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {reg.address, v}), LINK_NACK_READ_ONLY) << reg.name;
    }
  }
  EXPECT_EQ(read_only, 9);  // ID VERSION STATUS FRAME_COUNT_LO/HI WINDOW NUM_UNITS RECT_STATUS
                            // RECT_BAND_ROWS
  for (const auto& reg : cam::kRegisters) {
    std::uint8_t stored = 0;
    if (map_write_status(cam::kFields, reg.address, 0, stored) != LINK_NACK_READ_ONLY) continue;
    ++read_only;
    for (std::uint8_t s = 0; s < LINK_CAMERA_COUNT; ++s)
      EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {s, reg.address, board.sensors[s].peek(reg.address)}),
                LINK_NACK_READ_ONLY) << reg.name;
  }
  EXPECT_EQ(read_only, 9 + 3);  // CHIP_ID VERSION MEAN_LUMA
  EXPECT_EQ(register_dump(board), baseline);
  EXPECT_TRUE(board.fpga_writes.empty());
  EXPECT_EQ(board.sensors[0].writes + board.sensors[1].writes, 0);
}

// ---- Retries -------------------------------------------------------------------------------

TEST_F(FirmwareLink, RetryGetsTheSameAnswerAndIsNotExecutedAgain) {
  const Bytes write = encode_frame(request(7, LINK_CMD_BLOCK_WRITE, {STEREO_REG_SCRATCH, 0x11}));
  feed(write);
  const auto first = responses();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].status, LINK_OK);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0x11);
  board.fpga.write(STEREO_REG_SCRATCH, 0x22);  // something else changed it meanwhile
  const std::size_t writes = board.fpga_writes.size();

  feed(write);  // the host missed the answer
  const auto again = responses();
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].frame, first[0].frame);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0x22) << "executed twice";
  EXPECT_EQ(board.fpga_writes.size(), writes);
  EXPECT_EQ(fw.counters().packets, 1);
  EXPECT_EQ(fw.counters().retries, 1);

  // A new SEQ with the same content is a new request.
  EXPECT_EQ(transact_packet(request(8, LINK_CMD_BLOCK_WRITE, {STEREO_REG_SCRATCH, 0x11})).status, LINK_OK);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0x11);
  // The same SEQ with other content (another CRC) too.
  EXPECT_EQ(transact_packet(request(8, LINK_CMD_BLOCK_WRITE, {STEREO_REG_SCRATCH, 0x33})).status, LINK_OK);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0x33);
  EXPECT_EQ(fw.counters().packets, 3);

  // A NACK is answered again, counted once.
  const Bytes ro = encode_frame(request(9, LINK_CMD_REG_WRITE, {STEREO_REG_ID, 0}));
  feed(ro);
  feed(ro);
  const auto nacks = responses();
  ASSERT_EQ(nacks.size(), 2u);
  EXPECT_EQ(nacks[0].status, LINK_NACK_READ_ONLY);
  EXPECT_EQ(nacks[0].frame, nacks[1].frame);
  EXPECT_EQ(fw.counters().nacks, 1);
  EXPECT_EQ(fw.counters().retries, 2);

  // STATUS retried: the same (now stale) answer.
  const Bytes status = encode_frame(request(10, LINK_CMD_STATUS));
  feed(status);
  feed(status);
  const auto st = responses();
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0].frame, st[1].frame);
  EXPECT_EQ(fw.counters().retries, 3);
  EXPECT_EQ(fw.counters().packets, 5);
}

// The host client's path (host/link): X executed, its answer lost; the retry of X corrupted on
// the way (BAD_CRC) or cut short by noise; X again, same SEQ. A bad frame is not a request:
// the retry memory still holds X, which must not run a second time.
// (Found by this test: the NACKs of bad frames used to overwrite the remembered response.)
TEST_F(FirmwareLink, RetryAfterABadFrameIsStillARetry) {
  const Bytes x = request(7, LINK_CMD_BLOCK_WRITE, {STEREO_REG_SCRATCH, 0x11});
  Bytes corrupted = x;
  corrupted.back() ^= 0x40;
  // BAD_CRC; too short; LEN not the frame's (with a valid CRC, as noise on a delimiter can make)
  const Bytes wrong_len = request_with_len(7, LINK_CMD_BLOCK_WRITE, 3, {STEREO_REG_SCRATCH, 0x11});
  const Bytes noise[] = {encode_frame(corrupted), Bytes{0x02, 0x07, 0x00}, encode_frame(wrong_len)};
  for (const Bytes& bad : noise) {
    feed(encode_frame(x));
    const auto first = responses();
    ASSERT_EQ(first.size(), 1u);
    board.fpga.write(STEREO_REG_SCRATCH, 0x22);  // changed since: a second run would show
    const std::size_t writes = board.fpga_writes.size();
    const std::uint16_t packets = fw.counters().packets;
    feed({0x00});  // the client's delimiter before each attempt
    feed(bad);
    const auto nack = responses();
    ASSERT_EQ(nack.size(), 1u);
    EXPECT_NE(nack[0].status, LINK_OK);
    feed({0x00});
    feed(encode_frame(x));
    const auto again = responses();
    ASSERT_EQ(again.size(), 1u);
    EXPECT_EQ(again[0].frame, first[0].frame) << hex(bad);
    EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0x22) << "executed twice after " << hex(bad);
    EXPECT_EQ(board.fpga_writes.size(), writes);
    EXPECT_EQ(fw.counters().packets, packets);
    // The next request is new.
    EXPECT_EQ(transact(LINK_CMD_PING).status, LINK_OK);
  }
}

// The retry memory lasts LINK_RETRY_WINDOW_MS: the same request later (a new host that starts
// with the same SEQ) is executed again.
TEST_F(FirmwareLink, RetryMemoryExpires) {
  const Bytes x = request(9, LINK_CMD_BLOCK_WRITE, {STEREO_REG_SCRATCH, 0x31});
  feed(encode_frame(x));
  ASSERT_EQ(responses().size(), 1u);
  board.fpga.write(STEREO_REG_SCRATCH, 0x22);
  board.now += LINK_RETRY_WINDOW_MS - 1;
  feed(encode_frame(x));
  ASSERT_EQ(responses().size(), 1u);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0x22) << "a retry inside the window ran";
  board.now += 1;
  feed({0x00});  // a pass of the main loop after the window
  feed(encode_frame(x));
  ASSERT_EQ(responses().size(), 1u);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0x31) << "the request after the window did not run";
  EXPECT_EQ(fw.counters().retries, 1);
}

// A host that holds the parameters itself (CTRL.PARAM_HOLD by REG_WRITE) to stage a larger
// update keeps the hold through a PARAM_COMMIT.
TEST_F(FirmwareLink, ParamCommitKeepsTheHostsHold) {
  ASSERT_EQ(status_of(LINK_CMD_REG_WRITE,
                      {STEREO_REG_CTRL, STEREO_CTRL_ENABLE_MASK | STEREO_CTRL_PARAM_HOLD_MASK}),
            LINK_OK);
  ASSERT_EQ(status_of(LINK_CMD_PARAM_COMMIT, {STEREO_REG_DISP_MAX, 30}), LINK_OK);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_CTRL), STEREO_CTRL_ENABLE_MASK | STEREO_CTRL_PARAM_HOLD_MASK);
  ASSERT_TRUE(board.fpga.frame_start());
  EXPECT_EQ(board.fpga.active_params().disp_max, STEREO_DISP_MAX_RESET) << "taken under the hold";
}

TEST_F(FirmwareLink, CameraWriteRetryIsNotSentToTheSensorAgain) {
  const Bytes reset = encode_frame(request(3, LINK_CMD_CAM_WRITE, {0, CAMERA_REG_CTRL, 0x80}));
  feed(reset);
  board.now += 5;
  feed(reset);
  const auto rs = responses();
  ASSERT_EQ(rs.size(), 2u);
  EXPECT_EQ(rs[0].status, LINK_OK);
  EXPECT_EQ(rs[0].frame, rs[1].frame);
  EXPECT_EQ(board.sensors[0].writes, 1);
  // Had it been executed again the sensor would be restarting: it answers.
  EXPECT_EQ(transact(LINK_CMD_CAM_READ, {0, CAMERA_REG_CHIP_ID}).status, LINK_OK);
}

// ---- UART errors and overruns ------------------------------------------------------------

TEST_F(FirmwareLink, UartFramingErrorDropsTheFrame) {
  const Bytes frame = encode_frame(request(next_seq++, LINK_CMD_REG_WRITE, {STEREO_REG_SCRATCH, 0x42}));
  for (std::size_t i = 0; i < frame.size(); ++i) {
    fw.uart_rx(frame[i], i == 3);  // a byte without its stop bit, mid-frame
    fw.poll();
  }
  EXPECT_TRUE(responses().empty());
  EXPECT_EQ(fw.counters().framing_errors, 1);
  EXPECT_EQ(fw.counters().packets, 0);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0);
  expect_in_step("UART framing error");

  // Several errored bytes in one frame: one framing error.
  for (std::size_t i = 0; i < frame.size(); ++i) {
    fw.uart_rx(frame[i], i >= 2 && i <= 4);
    fw.poll();
  }
  EXPECT_TRUE(responses().empty());
  EXPECT_EQ(fw.counters().framing_errors, 2);
  expect_in_step("UART framing errors");

  // An errored delimiter is no delimiter: that frame and the next run together, dropped; the
  // host's lone delimiter after its timeout resynchronizes.
  for (std::size_t i = 0; i < frame.size(); ++i) fw.uart_rx(frame[i], i + 1 == frame.size());
  fw.poll();
  feed(encode_frame(request(next_seq++, LINK_CMD_PING, {1})));
  for (const auto& r : responses()) EXPECT_NE(r.status, LINK_OK);
  feed({0x00});
  expect_in_step("an errored delimiter");
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0);
}

// More than the ring holds arrives while the main loop is busy: the frame that lost bytes is
// dropped and counted, what came whole before it is answered, and once the main loop has
// caught up the next frame is fine (no resynchronization needed).
TEST_F(FirmwareLink, RingOverrunDropsTheFrameThatLostBytes) {
  const Bytes a = encode_frame(request(1, LINK_CMD_PING, Bytes(20, 0xAA)));
  const Bytes b = encode_frame(request(2, LINK_CMD_BLOCK_WRITE,
                                       {STEREO_REG_DISP_MIN, 1, 9, 9, 9, 9, 9, 0}));
  // C's payload is zeros: its frame is a row of 01 code bytes, so that without the bytes the
  // overrun took it would still be valid COBS (and get a NACK BAD_CRC instead of no answer).
  const Bytes c = encode_frame(request(3, LINK_CMD_PING, Bytes(20, 0x00)));
  const Bytes d = encode_frame(request(4, LINK_CMD_REG_WRITE, {STEREO_REG_SCRATCH, 0x42}));
  const std::size_t c_early = 23;  // of C's bytes arrive with A and B
  const std::size_t burst = a.size() + b.size() + c_early;
  ASSERT_GT(burst, FW_RX_RING_SIZE);
  ASSERT_LT(c_early + 1, c.size());
  for (std::size_t i = FW_RX_RING_SIZE - 1 - a.size() - b.size(); i < c_early; ++i)
    ASSERT_EQ(c[i], 0x01) << "the bytes lost are zeros of the payload";
  for (const std::uint8_t x : a) fw.uart_rx(x, false);
  for (const std::uint8_t x : b) fw.uart_rx(x, false);
  for (std::size_t i = 0; i < c_early; ++i) fw.uart_rx(c[i], false);
  EXPECT_EQ(fw.counters().overruns, burst - (FW_RX_RING_SIZE - 1));
  fw.poll();
  for (std::size_t i = c_early; i < c.size(); ++i) {
    fw.uart_rx(c[i], false);
    fw.poll();
  }
  feed(d);
  const auto rs = responses();
  ASSERT_EQ(rs.size(), 3u);
  EXPECT_EQ(rs[0].seq, 1);
  EXPECT_EQ(rs[0].payload, Bytes(20, 0xAA));
  EXPECT_EQ(rs[1].seq, 2);
  EXPECT_EQ(rs[1].status, LINK_OK);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_DISP_MAX), 9);
  EXPECT_EQ(rs[2].seq, 4) << "C lost bytes and must not be answered";
  EXPECT_EQ(rs[2].status, LINK_OK);
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0x42);
  EXPECT_EQ(fw.counters().framing_errors, 1);
  EXPECT_EQ(fw.counters().packets, 3);
}

// The overrun took a delimiter: that frame and the next run together and are dropped; the
// host's lone delimiter after its timeout resynchronizes.
TEST_F(FirmwareLink, RingOverrunThatLostADelimiter) {
  const Bytes a = encode_frame(request(1, LINK_CMD_PING, Bytes(32, 0x77)));
  const Bytes a2 = encode_frame(request(2, LINK_CMD_PING, Bytes(32, 0x78)));
  const Bytes w = encode_frame(request(3, LINK_CMD_REG_WRITE, {STEREO_REG_SCRATCH, 0x42}));
  ASSERT_GT(a.size() + a2.size(), FW_RX_RING_SIZE);
  for (const std::uint8_t x : a) fw.uart_rx(x, false);
  for (const std::uint8_t x : a2) fw.uart_rx(x, false);  // its end, delimiter included, lost
  EXPECT_EQ(fw.counters().overruns, a.size() + a2.size() - (FW_RX_RING_SIZE - 1));
  fw.poll();
  feed(w);
  const auto rs = responses();
  ASSERT_GE(rs.size(), 1u);
  EXPECT_EQ(rs[0].seq, 1);
  EXPECT_EQ(rs[0].status, LINK_OK);
  for (std::size_t i = 1; i < rs.size(); ++i) EXPECT_NE(rs[i].status, LINK_OK) << int{rs[i].seq};
  EXPECT_EQ(board.fpga.peek(STEREO_REG_SCRATCH), 0);
  feed({0x00});
  expect_in_step("an overrun that lost a delimiter");
}

// ---- The sensors ---------------------------------------------------------------------------

TEST_F(FirmwareLink, SensorBusyAfterSoftReset) {
  board.now = 1000;
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {0, CAMERA_REG_GAIN, 99}), LINK_OK);
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {0, CAMERA_REG_CTRL, CAMERA_CTRL_SOFT_RESET_MASK}), LINK_OK);
  EXPECT_EQ(board.sensors[0].peek(CAMERA_REG_GAIN), 16);
  const int reads = board.sensors[0].reads;
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {0, CAMERA_REG_GAIN}), LINK_NACK_BUSY);
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {0, CAMERA_REG_GAIN, 20}), LINK_NACK_BUSY);
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {1, CAMERA_REG_GAIN}), LINK_OK) << "the other sensor";
  board.now = 1001;
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {0, CAMERA_REG_GAIN}), LINK_NACK_BUSY);
  EXPECT_EQ(board.sensors[0].reads, reads) << "asked a restarting sensor";
  board.now = 1002;
  const Response r = transact(LINK_CMD_CAM_READ, {0, CAMERA_REG_GAIN});
  EXPECT_EQ(r.status, LINK_OK);
  EXPECT_EQ(r.payload, Bytes{16});
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {0, CAMERA_REG_GAIN, 20}), LINK_OK);
  EXPECT_EQ(board.sensors[0].peek(CAMERA_REG_GAIN), 20);
}

TEST_F(FirmwareLink, SensorBusyAcrossTheMillisecondCounterWrap) {
  board.now = 0xFFFF;
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {1, CAMERA_REG_CTRL, 0x81}), LINK_OK);
  board.now = 0x10000;  // hal_millis() 0
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {1, CAMERA_REG_CTRL}), LINK_NACK_BUSY);
  board.now = 0x10001;
  const Response r = transact(LINK_CMD_CAM_READ, {1, CAMERA_REG_CTRL});
  EXPECT_EQ(r.status, LINK_OK);
  EXPECT_EQ(r.payload, Bytes{0}) << "the reset cleared AGC_EN";
}

// A sensor reset long ago is not restarting, whatever the 16-bit millisecond counter says.
// (Found by this test: the flag used to be cleared only by the next access to that sensor, so
// one counter period, 65.536 s, after the reset the sensor was BUSY again.)
TEST_F(FirmwareLink, SensorNotBusyAgainWhenTheCounterComesRound) {
  board.now = 1000;
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {0, CAMERA_REG_CTRL, CAMERA_CTRL_SOFT_RESET_MASK}), LINK_OK);
  for (int i = 0; i < 65536 / 8; ++i) {  // the main loop idles along: 8 ms a pass
    board.now += 8;
    fw.poll();
  }
  ASSERT_EQ(board.millis(), 1000);
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {0, CAMERA_REG_CHIP_ID}), LINK_OK);
}

TEST_F(FirmwareLink, SensorNotAnswering) {
  board.sensors[1].present = false;
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {1, CAMERA_REG_CHIP_ID}), LINK_NACK_DEVICE);
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {1, CAMERA_REG_GAIN, 32}), LINK_NACK_DEVICE);
  EXPECT_EQ(board.sensors[1].peek(CAMERA_REG_GAIN), 16);
  // The map's checks come before the bus.
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {1, CAMERA_REG_GAIN, 200}), LINK_NACK_OUT_OF_RANGE);
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {1, CAMERA_REG_CHIP_ID, 0}), LINK_NACK_READ_ONLY);
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {0, CAMERA_REG_CHIP_ID}), LINK_OK) << "the other sensor";
  board.sensors[1].present = true;
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {1, CAMERA_REG_CHIP_ID}), LINK_OK);
  // A soft reset that the sensor does not acknowledge starts no restart.
  board.sensors[1].present = false;
  EXPECT_EQ(status_of(LINK_CMD_CAM_WRITE, {1, CAMERA_REG_CTRL, 0x80}), LINK_NACK_DEVICE);
  board.sensors[1].present = true;
  EXPECT_EQ(status_of(LINK_CMD_CAM_READ, {1, CAMERA_REG_CHIP_ID}), LINK_OK);
}

TEST_F(FirmwareLink, IdleWhenNothingArrived) {
  board.idle_advance_ms = 1;
  fw.poll();
  fw.poll();
  EXPECT_EQ(board.idle_calls, 2);
  EXPECT_EQ(board.now, 2);
  fw.uart_rx(0x00, false);
  fw.poll();
  EXPECT_EQ(board.idle_calls, 2) << "worked: no idle";
}

}  // namespace
}  // namespace stereowalk::fwtest
