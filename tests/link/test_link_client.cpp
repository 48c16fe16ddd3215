// SPDX-License-Identifier: Apache-2.0
// link::LinkClient over a faulty line to the firmware (its host build on the firmware tests'
// TestBoard): lost responses and corrupted requests are retried with the same SEQ and executed
// once; BUSY is retried with a new SEQ after a wait; stray frames are skipped; a dead line ends
// in LinkTimeout after the configured retries.
#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "../firmware/test_board.hpp"
#include "stereowalk/link/link_client.hpp"
#include "stereowalk/link/link_protocol.h"
#include "stereowalk/regmap/camera_regs.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace {

namespace link = stereowalk::link;
namespace rm = stereowalk::regmap;
namespace cam = stereowalk::regmap::camera;
using stereowalk::fwtest::Bytes;
using stereowalk::fwtest::TestBoard;
using stereowalk::Error;
using stereowalk::ErrorKind;
using stereowalk::error_kind_name;

// The host's end of a line to the firmware, 1 ms per exchange; time passes by the reads'
// timeouts when nothing comes. Faults are decided per frame, in order of sending.
class FaultyLine final : public link::ByteStream {
 public:
  explicit FaultyLine(TestBoard& board) : board_(board), fw_(board) {}

  void write(std::span<const std::uint8_t> bytes) override {
    for (const std::uint8_t b : bytes) {
      pending_.push_back(b);
      if (b != LINK_FRAME_DELIMITER) continue;
      Bytes frame(pending_.begin(), pending_.end());
      pending_.clear();
      if (frame.size() > 1) {  // a request (not the client's leading delimiter)
        ++requests_seen;
        if (corrupt_request && corrupt_request(requests_seen)) frame[frame.size() / 2] ^= 0x10;
        if (rewrite_request) frame = rewrite_request(requests_seen, frame);
      }
      for (const std::uint8_t x : frame) {
        fw_.uart_rx(x, false);
        fw_.poll();
      }
    }
    // What the firmware answered, frame by frame, through the faults.
    Bytes frame;
    for (const std::uint8_t x : board_.tx) {
      frame.push_back(x);
      if (x != LINK_FRAME_DELIMITER) continue;
      ++responses_sent;
      if (!(drop_response && drop_response(responses_sent))) {
        if (inject_before) in_.insert(in_.end(), inject_before->begin(), inject_before->end());
        in_.insert(in_.end(), frame.begin(), frame.end());
      }
      frame.clear();
    }
    board_.tx.clear();
  }

  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override {
    if (in_.empty()) {
      now_ += timeout;
      board_.now = static_cast<std::uint16_t>(now_.count() / 1000);
      return 0;
    }
    now_ += std::chrono::milliseconds(1);
    board_.now = static_cast<std::uint16_t>(now_.count() / 1000);
    std::size_t n = 0;
    while (n < out.size() && !in_.empty()) {
      out[n++] = in_.front();
      in_.pop_front();
    }
    return n;
  }
  std::chrono::microseconds now() const override { return now_; }

  std::function<bool(int)> corrupt_request;  // by request number, from 1
  std::function<bool(int)> drop_response;    // by response number, from 1
  std::function<Bytes(int, const Bytes&)> rewrite_request;  // (number, encoded frame)
  const Bytes* inject_before = nullptr;      // a frame put on the line before every response
  int requests_seen = 0;
  int responses_sent = 0;
  stereowalk::firmware::Firmware& firmware() { return fw_; }

 private:
  TestBoard& board_;
  stereowalk::firmware::Firmware fw_;
  Bytes pending_;
  std::deque<std::uint8_t> in_;
  std::chrono::microseconds now_{0};
};

TEST(LinkClient, TypedCommandsOverACleanLine) {
  TestBoard board;
  FaultyLine line(board);
  link::LinkClient client(line);
  const link::VersionInfo v = client.version();
  EXPECT_EQ(v.protocol, static_cast<int>(LINK_PROTOCOL_VERSION));
  EXPECT_EQ(v.engine_id, rm::kBlockId);
  EXPECT_EQ(v.engine_registers, static_cast<int>(rm::kRegisters.size()));
  EXPECT_EQ(client.ping(Bytes{0, 1, 2, 0}), (Bytes{0, 1, 2, 0}));
  client.write_register(rm::kScratch.address, 0xA5);
  EXPECT_EQ(client.read_register(rm::kScratch.address), 0xA5);
  client.write_block(rm::kDispOffset.address, Bytes{5, 100, 20});
  EXPECT_EQ(client.read_block(rm::kDispOffset.address, 3), (Bytes{5, 100, 20}));
  const std::vector<std::pair<std::uint8_t, std::uint8_t>> set = {{rm::kDispMin.address, 3},
                                                                   {rm::kDispMax.address, 33}};
  client.commit(set);
  EXPECT_EQ(board.fpga.peek(rm::kDispMax.address), 33);
  client.write_camera(1, cam::kGain.address, 40);
  EXPECT_EQ(client.read_camera(1, cam::kGain.address), 40);
  EXPECT_EQ(client.read_camera(0, cam::kGain.address), cam::kGain.reset);
  const link::LinkStatus s = client.status();
  EXPECT_EQ(s.nacks, 0);
  EXPECT_EQ(s.crc_errors, 0);
  EXPECT_EQ(client.counters().retries, 0);
  try {
    client.write_register(rm::kStatusInFrame.address, 1);
    ADD_FAILURE() << "a write to STATUS was accepted";
  } catch (const link::LinkNack& e) {
    EXPECT_EQ(e.status(), LINK_NACK_READ_ONLY);
    EXPECT_EQ(e.kind(), ErrorKind::kLink);  // caught as stereowalk::Error by the kind
  }
  EXPECT_THROW(client.write_register(rm::kDispMax.address, 64), link::LinkNack);
}

// The first response is lost: the retry carries the same SEQ, the firmware answers it again
// without executing it a second time.
TEST(LinkClient, LostResponseIsRetriedAndExecutedOnce) {
  TestBoard board;
  FaultyLine line(board);
  line.drop_response = [](int n) { return n == 1; };
  link::LinkClient client(line);
  client.write_block(rm::kScratch.address, Bytes{0x77});
  EXPECT_EQ(client.counters().timeouts, 1);
  EXPECT_EQ(client.counters().retries, 1);
  int writes_to_scratch = 0;
  for (const auto& [a, v] : board.fpga_writes) writes_to_scratch += a == rm::kScratch.address;
  EXPECT_EQ(writes_to_scratch, 1);
  const fw_counters_t c = line.firmware().counters();
  EXPECT_EQ(c.packets, 1);
  EXPECT_EQ(c.retries, 1);
}

// A request corrupted on the way gets BAD_CRC; the client sends it again (same SEQ) and it runs.
TEST(LinkClient, CorruptedRequestIsRetried) {
  TestBoard board;
  FaultyLine line(board);
  line.corrupt_request = [](int n) { return n == 1; };
  link::LinkClient client(line);
  client.write_register(rm::kScratch.address, 0x42);
  EXPECT_EQ(board.fpga.peek(rm::kScratch.address), 0x42);
  EXPECT_EQ(client.counters().retries, 1);
  EXPECT_EQ(line.firmware().counters().crc_errors + line.firmware().counters().framing_errors, 1);
}

// A request whose LEN arrives wrong with a valid CRC (a delimiter lost to noise can do that)
// gets BAD_LENGTH, which the firmware does not remember: the client's retry (same SEQ) runs.
TEST(LinkClient, DamagedLengthIsRetried) {
  TestBoard board;
  FaultyLine line(board);
  line.rewrite_request = [](int n, const Bytes& frame) {
    if (n != 1) return frame;
    Bytes packet(frame.begin(), frame.end() - 1);
    packet.resize(link_cobs_decode(packet.data(), static_cast<std::uint8_t>(packet.size())));
    packet.resize(packet.size() - LINK_CRC_BYTES);
    packet[LINK_OFFSET_REQUEST_LEN] = static_cast<std::uint8_t>(packet[LINK_OFFSET_REQUEST_LEN] + 1);
    return stereowalk::fwtest::encode_frame(stereowalk::fwtest::with_crc(packet));
  };
  link::LinkClient client(line);
  client.write_register(rm::kScratch.address, 0x5C);
  EXPECT_EQ(board.fpga.peek(rm::kScratch.address), 0x5C);
  EXPECT_EQ(client.counters().retries, 1);
  EXPECT_EQ(line.firmware().counters().packets, 1);
}

// A camera restarting after SOFT_RESET answers BUSY; the client waits and asks again with a
// new SEQ (the old one would be answered BUSY again from the retry memory).
TEST(LinkClient, BusyIsRetriedWithANewSequenceNumberAfterAWait) {
  TestBoard board;
  FaultyLine line(board);
  link::ClientOptions o;
  o.busy_wait = std::chrono::milliseconds(3);
  link::LinkClient client(line, o);
  client.write_camera(0, cam::kCtrlAgcEn.address, cam::kCtrlSoftReset.mask());
  EXPECT_EQ(client.read_camera(0, cam::kGain.address), cam::kGain.reset);
  EXPECT_GE(client.counters().retries, 1);
  EXPECT_GE(line.firmware().counters().nacks, 1);
}

// Stray frames on the line (noise, another SEQ) are skipped; a dead line ends in LinkTimeout.
TEST(LinkClient, StrayFramesAreSkippedAndADeadLineTimesOut) {
  TestBoard board;
  FaultyLine line(board);
  const Bytes stray = link::encode_request(0xEE, LINK_CMD_PING | LINK_RESPONSE_FLAG, Bytes{1});
  line.inject_before = &stray;
  link::LinkClient client(line);
  EXPECT_EQ(client.read_register(rm::kId.address), rm::kBlockId);
  EXPECT_GE(client.counters().discarded, 1);
  line.inject_before = nullptr;
  line.drop_response = [](int) { return true; };
  link::ClientOptions o;
  o.retries = 2;
  link::LinkClient dead(line, o);
  try {
    (void)dead.status();
    ADD_FAILURE() << "a dead line answered";
  } catch (const Error& e) {
    EXPECT_NE(dynamic_cast<const link::LinkTimeout*>(&e), nullptr) << e.what();
    EXPECT_EQ(e.kind(), ErrorKind::kLink);
    EXPECT_STREQ(error_kind_name(e.kind()), "link");
  }
  EXPECT_EQ(dead.counters().timeouts, 3);
}

}  // namespace
