// SPDX-License-Identifier: Apache-2.0
// The stereo head of the navigation loop: rendered scenes through the simulated board (firmware,
// serial link, camera sensors, FPGA) one frame at a time. The model engine's frames are the
// model's bit for bit; the Verilated RTL's (builds with STEREOWALK_RTL) are the model engine's.
#include <cstdint>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/board/board.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/nav/stereo_head.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"
#include "stereowalk/video/bt656.hpp"

namespace {

namespace board = stereowalk::board;
namespace cosim = stereowalk::cosim;
namespace hls = stereowalk::hls;
namespace nav = stereowalk::nav;
namespace scene = stereowalk::scene;
namespace video = stereowalk::video;
using stereowalk::test::test_seed;

// As the loop should render for the head: an ideal sensor model (the board's sensors add the
// response), 2x2 supersampling to keep the test quick.
cosim::FramePair rendered(std::uint64_t seed) {
  scene::SensorModel ideal;
  ideal.noise_sigma = 0.0;
  ideal.right_gain = 1.0;
  ideal.right_offset = 0.0;
  ideal.supersample = 2;
  const auto pair =
      scene::render(scene::make_random_scene(seed), scene::make_head_rig(), ideal, seed, 2);
  return {pair.left, pair.right};
}

// The one frame of a frame's video bytes, as the host decodes it.
video::VideoFrame decode_one(const std::vector<std::uint8_t>& bytes) {
  video::Bt656Decoder decoder;
  decoder.push(bytes);
  decoder.end_of_stream();
  EXPECT_EQ(decoder.frames_rejected(), 0u) << decoder.last_rejection();
  EXPECT_EQ(decoder.bytes_skipped(), 0u);  // nothing but the frame
  std::optional<video::VideoFrame> f = decoder.next_frame();
  if (!f) throw std::runtime_error("no frame decoded");
  EXPECT_FALSE(decoder.next_frame().has_value());
  return std::move(*f);
}

void expect_same(const hls::DisparityFrame& got, const hls::DisparityFrame& want) {
  EXPECT_EQ(got.disparity16, want.disparity16);
  EXPECT_EQ(got.reliability, want.reliability);
  EXPECT_EQ(got.flags, want.flags);
}

TEST(StereoHead, EngineNames) {
  for (const nav::Engine e : {nav::Engine::kModel, nav::Engine::kRtl})
    EXPECT_EQ(nav::parse_engine(nav::engine_name(e)), e);
  EXPECT_FALSE(nav::parse_engine("verilator").has_value());
  EXPECT_TRUE(nav::engine_available(nav::Engine::kModel));
  EXPECT_EQ(nav::engine_available(nav::Engine::kRtl), board::rtl_available());
}

// A closed loop on the model engine: each scene chosen from the previous frame's output. Every
// frame's video decodes (by the host) to hls::compute_disparity of what the sensors filmed, which
// with the default (ideal) sensors is the rendered pair itself; frame numbers count from 0.
TEST(StereoHead, ModelEngineFramesAreTheModelsInAClosedLoop) {
  const std::uint64_t seed = test_seed(71);
  nav::StereoHeadSettings settings;
  settings.seed = seed;
  nav::StereoHead head(settings);
  std::uint64_t next_scene = seed;
  for (std::uint16_t k = 0; k < 3; ++k) {
    const cosim::FramePair in = rendered(next_scene);
    const nav::HeadFrame out = head.process(in);
    EXPECT_EQ(out.frame_number, k);
    EXPECT_EQ(out.video.size(), video::frame_bytes(in.left.width(), in.left.height()));
    EXPECT_EQ(out.captured.left, in.left);  // ideal sensors: the scene as rendered
    EXPECT_EQ(out.captured.right, in.right);
    const video::VideoFrame f = decode_one(out.video);
    EXPECT_EQ(f.header.frame_number, k);
    EXPECT_EQ(f.header.params, hls::EngineParams::defaults());
    expect_same(f.disparity, hls::compute_disparity(in.left, in.right, head.params()));
    // The robot moves on: the next scene depends on this output.
    next_scene = seed + 1 + f.disparity.flags.at(f.disparity.flags.width() / 2, 100);
  }
  const nav::StereoHead::Stats s = head.stats();
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.mismatches, 0);
  EXPECT_GT(s.frame_cycles, 3u * 352 * 288);
  EXPECT_GT(s.cycles, s.frame_cycles);  // boot and the commit
  EXPECT_GE(s.link.requests, 2);        // VERSION, PARAM_COMMIT
  EXPECT_EQ(s.link.timeouts, 0);
  EXPECT_EQ(s.firmware.crc_errors, 0);
  EXPECT_EQ(s.host_framing_errors, 0);
  std::cout << "model engine: " << 1e3 * s.wall_seconds / static_cast<double>(s.frames)
            << " ms per frame, setup " << 1e3 * s.setup_wall_seconds << " ms\n";
}

// Parameters other than the reset values reach the engine through the commit (header and
// output), and set_params changes the next frame; noisy sensors change what the FPGA sees,
// and the output is the model's of that.
TEST(StereoHead, CommittedParametersAndNoisySensors) {
  const std::uint64_t seed = test_seed(72);
  nav::StereoHeadSettings settings;
  settings.seed = seed;
  settings.params.disp_min = 2;
  settings.params.disp_max = 40;
  settings.params.reliability_min = 30;
  settings.left_camera.read_noise = 1.5;
  settings.left_camera.seed = seed;
  settings.right_camera.read_noise = 1.5;
  settings.right_camera.seed = seed + 1;
  nav::StereoHead head(settings);
  const cosim::FramePair in = rendered(seed);
  for (int k = 0; k < 2; ++k) {
    if (k == 1) {
      hls::EngineParams p = settings.params;
      p.uniqueness = 120;
      head.set_params(p);
    }
    const nav::HeadFrame out = head.process(in);
    EXPECT_NE(out.captured.left, in.left);
    const video::VideoFrame f = decode_one(out.video);
    EXPECT_EQ(f.header.params, head.params());
    expect_same(f.disparity,
                hls::compute_disparity(out.captured.left, out.captured.right, head.params()));
  }
  EXPECT_EQ(head.params().uniqueness, 120);
}

TEST(StereoHead, RefusesWhatItCannotRun) {
  nav::StereoHeadSettings bad;
  bad.params.disp_max = 1;  // below disp_min + 2
  EXPECT_THROW(nav::StereoHead{bad}, std::invalid_argument);
  if (!board::rtl_available()) {
    nav::StereoHeadSettings rtl;
    rtl.engine = nav::Engine::kRtl;
    EXPECT_THROW(nav::StereoHead{rtl}, std::invalid_argument);
  }
  nav::StereoHead head(nav::StereoHeadSettings{});
  // One board at a time (the firmware's state is static).
  EXPECT_THROW(nav::StereoHead{nav::StereoHeadSettings{}}, std::runtime_error);
  const stereowalk::Plane<std::uint8_t> small(64, 48);
  EXPECT_THROW(head.process({small, small}), std::invalid_argument);
  // Still usable, and the failed frame did not count.
  EXPECT_EQ(head.process(rendered(5)).frame_number, 0);
}

// Board::run_frame again and again gives what one start_frames batch gives.
TEST(StereoHead, BoardRunFrameEqualsABatch) {
  const std::uint64_t seed = test_seed(73);
  std::vector<cosim::FramePair> in;
  for (std::uint64_t k = 0; k < 3; ++k) in.push_back(rendered(seed + k));
  board::BoardOptions o;
  o.fpga = board::FpgaKind::kModel;
  o.engine.seed = seed;
  std::vector<video::VideoFrame> batch;
  {
    board::Board b(o);
    b.start_frames(3, [&](int k) { return in[static_cast<std::size_t>(k)]; });
    const cosim::CosimReport r = b.finish_frames();
    ASSERT_TRUE(r.ok());
    for (const auto& f : r.frames) batch.push_back(f.frame);
  }
  ASSERT_EQ(batch.size(), 3u);
  board::Board b(o);
  for (std::size_t k = 0; k < 3; ++k) {
    const cosim::CosimReport r = b.run_frame(in[k]);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r.frames.size(), 1u);
    EXPECT_EQ(r.frames[0].input_index, 0);
    EXPECT_EQ(r.frames[0].frame_number, k);
    EXPECT_EQ(r.frames[0].frame.header, batch[k].header);
    expect_same(r.frames[0].frame.disparity, batch[k].disparity);
    EXPECT_TRUE(b.take_video().empty());  // keep_video is off
  }
}

#if STEREOWALK_TEST_RTL
// The Verilated RTL through the head, frame by frame (the board checks each frame against the
// model; a mismatch would throw), gives the model engine's video stream byte for byte.
TEST(StereoHead, RtlFramesAreTheModelEnginesBitForBit) {
  const std::uint64_t seed = test_seed(74);
  const std::vector<cosim::FramePair> in = {rendered(seed), rendered(seed + 1)};
  nav::StereoHeadSettings settings;
  settings.seed = seed;
  std::vector<nav::HeadFrame> model;
  {
    nav::StereoHead head(settings);
    for (const auto& f : in) model.push_back(head.process(f));
  }
  settings.engine = nav::Engine::kRtl;
  nav::StereoHead head(settings);
  for (std::size_t k = 0; k < in.size(); ++k) {
    const nav::HeadFrame rtl = head.process(in[k]);
    EXPECT_EQ(rtl.frame_number, k);
    const video::VideoFrame a = decode_one(rtl.video);
    const video::VideoFrame b = decode_one(model[k].video);
    EXPECT_EQ(a.header, b.header);
    expect_same(a.disparity, b.disparity);
    EXPECT_TRUE(rtl.video == model[k].video) << "frame " << k << ": the streams differ";
  }
  const nav::StereoHead::Stats s = head.stats();
  EXPECT_EQ(s.frames, 2u);
  EXPECT_EQ(s.frames_mismatched, 0u);
  EXPECT_EQ(s.mismatches, 0);
  std::cout << "rtl engine: " << s.wall_seconds / static_cast<double>(s.frames)
            << " s per frame, setup " << s.setup_wall_seconds << " s\n";
}
#endif

}  // namespace
