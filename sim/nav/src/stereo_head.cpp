// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/nav/stereo_head.hpp"

#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

#include "stereowalk/board/board.hpp"
#include "stereowalk/board/fpga.hpp"
#include "stereowalk/rectification/map_upload.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"
#include "stereowalk/video/bt656.hpp"

namespace stereowalk::nav {

namespace rm = regmap;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

board::FpgaKind fpga_kind(Engine engine) {
  return engine == Engine::kRtl ? board::FpgaKind::kRtl : board::FpgaKind::kModel;
}

void check_params(const hls::EngineParams& p) {
  const board::EngineShape shape = board::engine_shape();
  if (auto problem = p.check(shape.width, shape.height, shape.window))
    throw std::invalid_argument("stereo head: parameters the engine cannot run: " + *problem);
}

// The register writes of a parameter set and the disparity output mode (what
// cosim::parameter_writes gives, which only builds with the RTL have).
std::vector<std::pair<std::uint8_t, std::uint8_t>> parameter_set(const hls::EngineParams& p) {
  auto w = [](const rm::FieldInfo& f, unsigned v) {
    return std::pair{f.address, static_cast<std::uint8_t>(v << f.lsb)};
  };
  std::vector<std::pair<std::uint8_t, std::uint8_t>> writes;
  for (const auto& f : hls::kEngineParamFields) writes.push_back(w(*f.info, p.*f.member));
  writes.push_back(w(rm::kOutputMode, video::kModeDisparity));
  return writes;
}

std::string describe(const hls::PixelOut& p) {
  return "disparity16 " + std::to_string(p.disparity16) + " reliability " +
         std::to_string(p.reliability) + " flags " + std::to_string(p.flags);
}

}  // namespace

const char* engine_name(Engine engine) {
  switch (engine) {
    case Engine::kModel: return "model";
    case Engine::kRtl: return "rtl";
  }
  return "?";
}

std::optional<Engine> parse_engine(std::string_view name) {
  for (const Engine e : {Engine::kModel, Engine::kRtl})
    if (name == engine_name(e)) return e;
  return std::nullopt;
}

bool engine_available(Engine engine) {
  return engine == Engine::kModel || board::rtl_available();
}

StereoHead::StereoHead(StereoHeadSettings settings)
    : engine_(settings.engine), params_(settings.params) {
  const auto t0 = Clock::now();
  if (!engine_available(engine_))
    throw std::invalid_argument(
        "stereo head: engine rtl needs a build with the Verilated RTL (configure with "
        "-DSTEREOWALK_RTL=ON); engine model runs in any build");
  check_params(params_);

  board::BoardOptions bo;
  bo.fpga = fpga_kind(engine_);
  bo.engine.seed = settings.seed;
  bo.left_camera = settings.left_camera;
  bo.right_camera = settings.right_camera;
  bo.keep_video = true;  // the host decodes the stream itself
  stats_.clock_hz = bo.clock_hz;
  try {
    board_ = std::make_unique<board::Board>(std::move(bo));
  } catch (const std::logic_error& e) {
    // The firmware's static state allows one board per process (host_port.hpp).
    throw std::runtime_error(std::string("stereo head: cannot build the board (one StereoHead "
                                         "or board::Board at a time): ") + e.what());
  }
  // The firmware boots in the Firmware constructor (fw_init); it then waits for the host.
  link::ClientOptions lo;
  lo.first_seq = static_cast<std::uint8_t>(settings.seed);  // no random_device: reproducible
  link_ = std::make_unique<link::LinkClient>(*board_, lo);
  try {
    const link::VersionInfo v = link_->version();
    if (v.engine_id != rm::kBlockId)
      throw std::runtime_error("the firmware reads engine ID " + std::to_string(v.engine_id) +
                               ", the stereo engine's is " + std::to_string(rm::kBlockId));
    commit(params_);
  } catch (const std::runtime_error& e) {  // LinkTimeout, LinkNack and the above
    throw std::runtime_error(std::string("stereo head: configuring the engine over the serial "
                                         "link failed: ") + e.what());
  }
  stats_.setup_wall_seconds = seconds_since(t0);
}

StereoHead::~StereoHead() = default;

void StereoHead::commit(const hls::EngineParams& params) {
  const auto set = parameter_set(params);
  link_->commit(set);
}

void StereoHead::upload_rectify_map(const hls::StereoRectifyMap& map) {
  const board::EngineShape shape = board::engine_shape();
  try {
    // Into the back buffer with the swap requested (the next frame start takes it), then the
    // enable committed on its own: that frame is rectified.
    rectification::upload_map(*link_, map, shape.width, shape.height);
    rectification::set_rectification(*link_, true);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("stereo head: uploading the rectification map over the "
                                         "serial link failed: ") + e.what());
  }
}

void StereoHead::set_params(const hls::EngineParams& params) {
  check_params(params);
  try {
    commit(params);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("stereo head: committing parameters over the serial "
                                         "link failed: ") + e.what());
  }
  params_ = params;
}

HeadFrame StereoHead::process(const cosim::FramePair& scene) {
  const auto t0 = Clock::now();
  const std::uint64_t c0 = board_->cycle();
  const cosim::CosimReport report = board_->run_frame(scene);  // invalid_argument: wrong size
  HeadFrame out;
  out.video = board_->take_video();
  out.captured = board_->captured().front();
  stats_.frame_cycles += board_->cycle() - c0;
  stats_.wall_seconds += seconds_since(t0);
  stats_.video_bytes += out.video.size();

  const std::string which = "stereo head (" + std::string(engine_name(engine_)) + "): frame " +
                            std::to_string(next_frame_number_) + ": ";
  if (report.frames.size() != 1)
    throw std::runtime_error(
        which + std::to_string(report.frames.size()) + " frames came out of the video port, " +
        "not 1" +
        (report.frames_rejected > 0 ? " (the decoder rejected one: " + report.last_rejection + ")"
                                    : std::string()));
  const cosim::FrameReport& f = report.frames.front();
  if (f.mismatches > 0 || !f.header_ok) {
    ++stats_.frames_mismatched;
    stats_.mismatches += f.mismatches;
    std::string detail = std::to_string(f.mismatches) + " pixels differ from the model";
    if (!f.first_mismatches.empty()) {
      const cosim::PixelMismatch& m = f.first_mismatches.front();
      detail += ", first at (" + std::to_string(m.x) + ", " + std::to_string(m.y) + "): rtl " +
                describe(m.rtl) + ", model " + describe(m.model);
    }
    if (!f.header_ok) detail += "; the header's parameters are not the frame's";
    throw std::runtime_error(which + "the RTL's output is not the model's (" + detail +
                             "): the trajectory would diverge");
  }
  const video::FrameHeader& h = f.frame.header;
  if (h.mode != video::kModeDisparity || h.params != params_)
    throw std::runtime_error(which + "the engine ran output mode " + std::to_string(h.mode) +
                             " with " + hls::describe(h.params) + ", not disparity with the "
                             "committed " + hls::describe(params_));
  if (f.frame_number != next_frame_number_)
    throw std::runtime_error(which + "the header carries frame number " +
                             std::to_string(f.frame_number) +
                             ": the engine skipped or repeated a frame");
  out.frame_number = f.frame_number;
  ++next_frame_number_;  // wraps with the 16-bit counter
  ++stats_.frames;
  return out;
}

StereoHead::Stats StereoHead::stats() const {
  Stats s = stats_;
  s.cycles = board_->cycle();
  s.link = link_->counters();
  s.firmware = board_->firmware_counters();
  s.host_framing_errors = board_->line_counters().host_framing_errors;
  return s;
}

}  // namespace stereowalk::nav
