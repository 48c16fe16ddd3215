// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the firmware's receive path and command dispatch on the test board, with
// the oracle of fuzz_link.hpp. Built by scripts/fuzz_firmware.sh (clang, -fsanitize=fuzzer);
// without FUZZ_LINK_LIBFUZZER only run_fuzz_input() (for fuzz_link_replay.cpp).
#include "fuzz_link.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "stereowalk/regmap/stereo_regs.h"
#include "test_board.hpp"

namespace stereowalk::fwtest {
namespace {

[[noreturn]] void fail(const std::string& what, const Bytes& input) {
  std::fprintf(stderr, "fuzz_link oracle: %s\ninput (%zu bytes):", what.c_str(), input.size());
  for (const std::uint8_t b : input) std::fprintf(stderr, " %02x", b);
  std::fprintf(stderr, "\n");
  std::abort();
}

bool known_command(std::uint8_t cmd) {
  switch (cmd) {
    case LINK_CMD_PING: case LINK_CMD_VERSION: case LINK_CMD_REG_READ: case LINK_CMD_REG_WRITE:
    case LINK_CMD_BLOCK_READ: case LINK_CMD_BLOCK_WRITE: case LINK_CMD_CAM_READ:
    case LINK_CMD_CAM_WRITE: case LINK_CMD_PARAM_COMMIT: case LINK_CMD_STATUS:
    case LINK_CMD_MAP_WRITE:
      return true;
    default:
      return false;
  }
}

// Could frame f have produced response r? `previous` is the response sent before r (a retry
// sends it again).
bool answers(const Frame& f, const Response& r, const Response* previous) {
  switch (f.kind) {
    case Frame::kLost:
      return false;
    case Frame::kShort:
      return r.status == LINK_NACK_BAD_LENGTH && r.seq == f.seq() &&
             r.cmd == (f.cmd() | LINK_RESPONSE_FLAG);
    case Frame::kBadCrc:
      return r.status == LINK_NACK_BAD_CRC && r.seq == f.seq() &&
             r.cmd == (f.cmd() | LINK_RESPONSE_FLAG);
    case Frame::kValid:
      if (previous != nullptr && r.frame == previous->frame) return true;  // a retry
      if (r.seq != f.seq() || r.cmd != (f.cmd() | LINK_RESPONSE_FLAG)) return false;
      if (r.status == LINK_NACK_BAD_CRC) return false;
      if (r.status == LINK_OK) return known_command(f.cmd());
      if (r.status == LINK_NACK_UNKNOWN_COMMAND) return !known_command(f.cmd());
      return true;
  }
  return false;
}

}  // namespace

FuzzOutcome run_fuzz_input(const std::uint8_t* data, std::size_t size) {
  FuzzOutcome out;
  if (size == 0) return out;
  const Bytes input(data, data + size);
  const std::uint8_t config = data[0];
  const Bytes stream(data + 1, data + size);
  static constexpr std::size_t kPollEvery[] = {1, 5, 31, 97};
  static constexpr std::uint16_t kMsPerPoll[] = {0, 1, 2, 7};
  const std::size_t poll_every = kPollEvery[config & 3u];
  const std::uint16_t ms_per_poll = kMsPerPoll[(config >> 2) & 3u];
  const bool uart_errors = (config & 0x20u) != 0;
  const bool frames_run = (config & 0x80u) != 0;

  TestBoard board;
  board.sensors[1].present = (config & 0x10u) == 0;
  board.idle_advance_ms = (config & 0x40u) ? 1 : 0;
  const Bytes before = register_dump(board);
  bool errored = false;
  fw_counters_t counters{};
  {
    firmware::Firmware fw(board);
    auto poll = [&] {
      fw.poll();
      board.now += ms_per_poll;
      if (frames_run && board.fpga.frame_start()) board.fpga.frame_done();
    };
    for (std::size_t i = 0; i < stream.size(); ++i) {
      const bool error = uart_errors && i % 61 == 60;
      errored = errored || error;
      fw.uart_rx(stream[i], error);
      if ((i + 1) % poll_every == 0) poll();
    }
    poll();
    counters = fw.counters();
  }
  const Bytes after = register_dump(board);

  const ParsedResponses parsed = parse_responses(board.tx);
  if (!parsed.ok()) fail("a bad response: " + parsed.error, input);
  const auto frames = split_frames(stream);
  out.frames = static_cast<int>(frames.size());
  bool write_request = false;
  int lost = 0, bad_crc = 0;
  for (const Frame& f : frames) {
    out.valid += f.kind == Frame::kValid;
    lost += f.kind == Frame::kLost;
    bad_crc += f.kind == Frame::kBadCrc;
    write_request = write_request || (f.kind == Frame::kValid && is_write_command(f.cmd()));
  }
  const auto& rs = parsed.responses;
  out.responses = static_cast<int>(rs.size());
  for (const Response& r : rs) out.acks += r.status == LINK_OK;

  // The responses answer a subsequence of the frames, in order (greedy matching is exact for
  // a per-element predicate); all of them when no byte was lost.
  const bool lossless = !errored && counters.overruns == 0;
  std::size_t f = 0;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const Response* previous = i > 0 ? &rs[i - 1] : nullptr;
    for (;;) {
      if (f == frames.size())
        fail("response " + std::to_string(i) + " answers no frame of the input", input);
      const Frame& fr = frames[f++];
      if (answers(fr, rs[i], previous)) break;
      if (lossless && fr.kind != Frame::kLost)
        fail("frame " + std::to_string(f - 1) + " got a wrong answer or none", input);
    }
  }
  if (lossless) {
    for (; f < frames.size(); ++f)
      if (frames[f].kind != Frame::kLost) fail("a frame at the end got no answer", input);
    // The counters say what the frames were. A trailing unfinished frame may have been
    // counted oversized already.
    std::size_t tail = 0;
    for (auto it = stream.rbegin(); it != stream.rend() && *it != LINK_FRAME_DELIMITER; ++it) ++tail;
    const int oversized_tail = tail > LINK_ENCODED_MAX ? 1 : 0;
    if (counters.framing_errors != lost + oversized_tail)
      fail("framing_errors " + std::to_string(counters.framing_errors) + ", expected " +
               std::to_string(lost + oversized_tail), input);
    if (counters.crc_errors != bad_crc) fail("crc_errors does not match the frames", input);
  }

  Bytes after_cmp = after;
  Bytes before_cmp = before;
  if (frames_run) {  // frame starts clear PARAMS_PENDING and may set PARAMS_REJECTED
    after_cmp[STEREO_REG_STATUS] = before_cmp[STEREO_REG_STATUS] = 0;
    after_cmp[STEREO_REG_FRAME_COUNT_LO] = before_cmp[STEREO_REG_FRAME_COUNT_LO] = 0;
    after_cmp[STEREO_REG_FRAME_COUNT_HI] = before_cmp[STEREO_REG_FRAME_COUNT_HI] = 0;
  }
  out.registers_changed = after_cmp != before_cmp;
  if (out.registers_changed && !write_request)
    fail("the registers changed without a write request with a correct CRC", input);
  return out;
}

}  // namespace stereowalk::fwtest

#ifdef FUZZ_LINK_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  stereowalk::fwtest::run_fuzz_input(data, size);
  return 0;
}
#endif
