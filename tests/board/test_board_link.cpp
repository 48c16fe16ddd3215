// SPDX-License-Identifier: Apache-2.0
// The serial parameter link end to end on the simulated board: the host's client talks over a
// 115200-baud UART to the firmware, which drives the Verilated FPGA's bus pins and the camera
// sensors' SCCB bus, while frames stream through the FPGA and are checked against the model.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../common/rectify_maps.hpp"
#include "../common/test_seed.hpp"
#include "stereowalk/board/board.hpp"
#include "stereowalk/board/fpga_registers.hpp"
#include "stereowalk/link/link_client.hpp"
#include "stereowalk/link/link_protocol.h"
#include "stereowalk/rectification/map_upload.hpp"
#include "stereowalk/regmap/camera_regs.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace {

namespace board = stereowalk::board;
namespace cosim = stereowalk::cosim;
namespace hls = stereowalk::hls;
namespace link = stereowalk::link;
namespace rm = stereowalk::regmap;
namespace cam = stereowalk::regmap::camera;
using stereowalk::test::smooth_grid;
using stereowalk::test::test_seed;

cosim::FramePair rendered(std::uint64_t seed) {
  const auto rig = stereowalk::scene::make_head_rig();
  const auto pair =
      stereowalk::scene::render(stereowalk::scene::make_random_scene(seed), rig, {}, seed, 2);
  return {pair.left, pair.right};
}

// Each test runs on the board with the model engine and, in a build with the RTL, with the
// Verilated FPGA.
class BoardLink : public ::testing::TestWithParam<board::FpgaKind> {
 protected:
  board::BoardOptions quick_board(std::uint64_t seed) const {
    board::BoardOptions o;
    o.fpga = GetParam();
    o.engine.seed = seed;
    return o;
  }
};

std::vector<board::FpgaKind> fpga_kinds() {
  std::vector<board::FpgaKind> k{board::FpgaKind::kModel};
  if (board::rtl_available()) k.push_back(board::FpgaKind::kRtl);
  return k;
}

double mean(const stereowalk::Plane<std::uint8_t>& p) {
  double s = 0;
  for (int y = 0; y < p.height(); ++y)
    for (int x = 0; x < p.width(); ++x) s += p.at(x, y);
  return s / (static_cast<double>(p.width()) * p.height());
}

// A disparity range and reliability thresholds committed through the link in the middle of a
// run change the next frame the RTL computes, which matches the model with the new set bit for
// bit; the frames before keep the old set.
TEST_P(BoardLink, CommittedParametersReachTheNextFrameBitExact) {
  const std::uint64_t seed = test_seed(61);
  board::Board b(quick_board(seed));
  link::LinkClient client(b);
  const auto frame = rendered(seed);
  b.start_frames(3, [&](int) { return frame; });
  b.run_until_frames_started(1);
  hls::EngineParams p = hls::EngineParams::defaults();
  p.disp_min = 6;
  p.disp_max = 44;
  p.disp_offset = 3;
  p.uniqueness = 40;
  p.reliability_min = 40;
  p.lr_max_diff = 2;
  const std::vector<std::pair<std::uint8_t, std::uint8_t>> set = {
      {rm::kDispMin.address, p.disp_min},     {rm::kDispMax.address, p.disp_max},
      {rm::kDispOffset.address, p.disp_offset}, {rm::kUniqueness.address, p.uniqueness},
      {rm::kReliabilityMin.address, p.reliability_min}, {rm::kLrMaxDiff.address, p.lr_max_diff}};
  client.commit(set);
  const cosim::CosimReport r = b.finish_frames();
  ASSERT_TRUE(r.ok()) << r.mismatches() << " mismatches, " << r.frames.size() << " of "
                      << r.frames_expected << " frames";
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(r.frames[0].frame.header.params, hls::EngineParams::defaults());
  EXPECT_EQ(r.frames.back().frame.header.params, p);
  EXPECT_NE(r.frames[0].frame.disparity.flags, r.frames.back().frame.disparity.flags);
  // CTRL.PARAM_HOLD is released, nothing was refused.
  EXPECT_EQ(client.read_register(rm::kCtrlEnable.address), rm::kCtrlEnable.mask());
  EXPECT_EQ(client.read_register(rm::kStatusInFrame.address) & rm::kStatusParamsRejected.mask(), 0);
}

// A camera gain set through the link changes the images the FPGA sees from the next frame on
// (twice the gain: twice the signal, below saturation), and the RTL still matches the model.
TEST_P(BoardLink, CameraGainChangesTheImages) {
  const std::uint64_t seed = test_seed(62);
  board::Board b(quick_board(seed));
  link::LinkClient client(b);
  const auto frame = rendered(seed);
  b.start_frames(2, [&](int) { return frame; });
  b.run_until_frames_started(1);
  for (std::uint8_t s = 0; s < 2; ++s) client.write_camera(s, cam::kGain.address, 32);
  EXPECT_EQ(client.read_camera(1, cam::kGain.address), 32);
  const cosim::CosimReport r = b.finish_frames();
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(b.captured().size(), 2u);
  const auto& before = b.captured()[0].left;
  const auto& after = b.captured()[1].left;
  EXPECT_EQ(before, frame.left);  // reset gain, neutral light: the scene as rendered
  long doubled = 0, dark = 0;
  for (int y = 0; y < before.height(); ++y)
    for (int x = 0; x < before.width(); ++x) {
      if (before.at(x, y) >= 120 || before.at(x, y) == 0) continue;
      ++dark;
      doubled += after.at(x, y) == 2 * before.at(x, y);
    }
  EXPECT_GT(dark, 1000);
  EXPECT_EQ(doubled, dark);
  EXPECT_GT(mean(after), 1.5 * mean(before));
}

// The registers the RTL shows through the firmware equal the software model of the register
// block after the same writes (FpgaRegisters, which the firmware tests and the model engine
// use), including refused writes that must change nothing.
TEST_P(BoardLink, RegisterDumpMatchesTheRegisterModel) {
  const std::uint64_t seed = test_seed(63);
  board::Board b(quick_board(seed));
  link::LinkClient client(b);
  board::FpgaRegisters model(board::engine_shape().window, board::engine_shape().num_units);
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 12; ++i) {
    const auto address = static_cast<std::uint8_t>(rng() % rm::kRegisters.size());
    const auto value = static_cast<std::uint8_t>(rng());
    const link::Response resp =
        client.transact(LINK_CMD_REG_WRITE, std::vector<std::uint8_t>{address, value});
    if (resp.ok()) model.write(address, value);
    else EXPECT_TRUE(resp.status == LINK_NACK_READ_ONLY || resp.status == LINK_NACK_OUT_OF_RANGE)
        << link::status_name(resp.status);
  }
  const auto dump = client.read_block(0, static_cast<std::uint8_t>(rm::kRegisters.size()));
  for (const auto& r : rm::kRegisters) {
    if (r.address == rm::kFrameCountHi.address) continue;  // latched by the LO read
    EXPECT_EQ(int{dump[r.address]}, int{model.read(r.address)}) << r.name;
  }
}

// Garbage on the line (not a frame, a frame with a bad CRC, an unknown command) is answered
// with a NACK or not at all, changes no register, and the next request works.
TEST_P(BoardLink, GarbageOnTheLineChangesNothing) {
  const std::uint64_t seed = test_seed(64);
  board::Board b(quick_board(seed));
  link::LinkClient client(b);
  const auto before = client.read_block(0, static_cast<std::uint8_t>(rm::kRegisters.size()));
  std::vector<std::uint8_t> bad_crc =
      link::encode_request(9, LINK_CMD_REG_WRITE, std::vector<std::uint8_t>{rm::kScratch.address, 7});
  bad_crc[bad_crc.size() - 2] ^= 0x40;
  std::mt19937_64 rng(seed);
  std::vector<std::uint8_t> noise(50);
  for (auto& n : noise) n = static_cast<std::uint8_t>(rng() | 1);  // no delimiter inside
  noise.push_back(0);
  for (const auto& bytes : {noise, bad_crc,
                            link::encode_request(10, 0x7E, std::vector<std::uint8_t>{1, 2})}) {
    for (const auto& reply : client.send_raw(bytes, std::chrono::milliseconds(10))) {
      ASSERT_TRUE(reply.crc_ok);
      EXPECT_NE(reply.frame[LINK_OFFSET_STATUS], LINK_OK);
    }
  }
  EXPECT_EQ(client.ping(std::vector<std::uint8_t>{0, 1, 0}), (std::vector<std::uint8_t>{0, 1, 0}));
  EXPECT_EQ(client.read_block(0, static_cast<std::uint8_t>(rm::kRegisters.size())), before);
  const link::LinkStatus s = client.status();
  EXPECT_GE(s.crc_errors + s.framing_errors, 2);
  EXPECT_EQ(client.counters().timeouts, 0);
}

// The rectification map goes through the link (MAP_WRITE via the firmware) into the buffer that
// is not active: map A while the camera is idle, swapped in with the first frame; map B while
// frames run on A. Every frame is bit for bit the model on the camera's images rectified
// through A (the frames that started before B's swap) or B (after), never anything else; the
// frames before B's swap outnumber the one that started before the upload. On the RTL board
// the co-simulation also checks every pixel against its register mirror's prediction.
TEST_P(BoardLink, RectificationMapsUploadedWhileFramesRun) {
  const std::uint64_t seed = test_seed(66);
  board::BoardOptions o = quick_board(seed);
  o.baud = 1'000'000;  // the map's 3.5 KB in about 50 ms: a dozen frames
  board::Board b(o);
  link::LinkClient client(b);
  const auto shape = board::engine_shape();
  const int w = shape.width, h = shape.height;
  const hls::StereoRectifyMap map_b{smooth_grid(w, h, -4.0, 0.0), smooth_grid(w, h, -3.5, 1.5)};
  const hls::StereoRectifyMap map_a{smooth_grid(w, h, 3.0, -2.0), smooth_grid(w, h, 2.5, 0.75)};
  stereowalk::rectification::upload_map(client, map_a, w, h);
  EXPECT_EQ(client.read_register(rm::kRectStatusSwapPending.address),
            rm::kRectStatusSwapPending.mask());
  stereowalk::rectification::set_rectification(client, true);
  EXPECT_EQ(client.read_register(rm::kRectBandRows.address), hls::kRectDefaultBandRows);

  const auto frame = rendered(seed);
  constexpr int kFrames = 40;
  b.start_frames(kFrames, [&](int) { return frame; });
  b.run_until_frames_started(1);
  stereowalk::rectification::upload_map(client, map_b, w, h);
  const std::size_t started_during_upload = b.captured().size();
  ASSERT_LT(started_during_upload, static_cast<std::size_t>(kFrames))
      << "the frames ended before the upload: they must run through it";
  const cosim::CosimReport r = b.finish_frames();
  ASSERT_TRUE(r.ok()) << r.mismatches() << " mismatches, " << r.frames.size() << " of "
                      << r.frames_expected << " frames";
  ASSERT_EQ(r.frames.size(), static_cast<std::size_t>(kFrames));

  const auto expected = [&](const cosim::FramePair& in, const hls::StereoRectifyMap& map,
                            const hls::EngineParams& params) {
    return hls::compute_disparity(hls::rectify(in.left, map.left),
                                  hls::rectify(in.right, map.right), params);
  };
  const cosim::FramePair& in = b.captured()[0];  // the same scene, noise-free sensors
  const hls::DisparityFrame with_a = expected(in, map_a, r.frames[0].params);
  const hls::DisparityFrame with_b = expected(in, map_b, r.frames[0].params);
  const auto same = [](const stereowalk::video::VideoFrame& f, const hls::DisparityFrame& d) {
    return f.disparity.disparity16 == d.disparity16 && f.disparity.flags == d.flags &&
           f.disparity.reliability == d.reliability;
  };
  int on_a = 0, on_b = 0;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    EXPECT_TRUE(b.captured()[k].left == in.left && b.captured()[k].right == in.right) << k;
    const bool a = same(r.frames[k].frame, with_a), bb = same(r.frames[k].frame, with_b);
    ASSERT_TRUE(a || bb) << "frame " << k << " is neither map's";
    ASSERT_FALSE(a && on_b > 0) << "frame " << k << " went back to map A";
    on_a += a;
    on_b += bb;
  }
  std::cout << on_a << " frames on map A, " << on_b << " on map B (" << started_during_upload
            << " had started when map B's swap was requested)\n";
  EXPECT_GE(on_a, 2);
  EXPECT_GE(on_b, 1);
  EXPECT_GE(static_cast<std::size_t>(on_a) + 1, started_during_upload);
  EXPECT_EQ(client.read_register(rm::kRectStatusSwapPending.address), 0);
}

INSTANTIATE_TEST_SUITE_P(Fpga, BoardLink, ::testing::ValuesIn(fpga_kinds()),
                         [](const auto& param_info) {
                           return param_info.param == board::FpgaKind::kRtl ? "Rtl" : "Model";
                         });

// The same exchanges on both boards: the same responses, byte for byte, the same register
// dump, at the same board time (the model's register block is the RTL's, cycle for cycle on
// the bus).
TEST(BoardLinkCrossCheck, ModelAndRtlBoardsAnswerAlike) {
  if (!board::rtl_available()) GTEST_SKIP() << "this build has no RTL";
  const std::uint64_t seed = test_seed(65);
  auto run = [&](board::FpgaKind kind) {
    board::BoardOptions o;
    o.fpga = kind;
    o.engine.seed = seed;
    board::Board b(o);
    link::LinkClient client(b);
    std::mt19937_64 rng(seed);
    std::vector<link::Response> out;
    for (int i = 0; i < 16; ++i) {
      const auto address = static_cast<std::uint8_t>(rng() % (rm::kRegisters.size() + 2));
      const auto value = static_cast<std::uint8_t>(rng());
      out.push_back(client.transact(LINK_CMD_REG_WRITE, std::vector<std::uint8_t>{address, value}));
      out.push_back(client.transact(LINK_CMD_REG_READ, std::vector<std::uint8_t>{address}));
    }
    out.push_back(client.transact(LINK_CMD_PARAM_COMMIT,
                                  std::vector<std::uint8_t>{rm::kDispMin.address, 8,
                                                            rm::kDispMax.address, 50}));
    out.push_back(client.transact(
        LINK_CMD_BLOCK_READ,
        std::vector<std::uint8_t>{0, static_cast<std::uint8_t>(rm::kRegisters.size())}));
    out.push_back(client.transact(LINK_CMD_STATUS));
    return std::pair{out, b.now()};
  };
  const auto [model, model_time] = run(board::FpgaKind::kModel);
  const auto [rtl, rtl_time] = run(board::FpgaKind::kRtl);
  ASSERT_EQ(model.size(), rtl.size());
  for (std::size_t i = 0; i < model.size(); ++i) {
    EXPECT_EQ(model[i].status, rtl[i].status) << "exchange " << i;
    EXPECT_EQ(model[i].payload, rtl[i].payload) << "exchange " << i;
  }
  EXPECT_NEAR(static_cast<double>(model_time.count()), static_cast<double>(rtl_time.count()), 5.0);
}

}  // namespace
