// SPDX-License-Identifier: Apache-2.0
// The model engine on the board: FpgaRegisters for the register block, hls::compute_disparity
// for the datapath, video::encode_frame for the output port and the host's decoder behind it.
// Frames take the RTL's time (one pixel per clock, the camera's blanking); the output of a
// frame appears when its last pixel is in, or, rectified (hls::rectify with the frame's map
// first), once the rectifier has sent its last rows (reach + 1 rows at a pixel a clock).
#include <algorithm>
#include <deque>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "stereowalk/board/fpga.hpp"
#include "stereowalk/board/fpga_registers.hpp"
#include "stereowalk/hls/rectify.hpp"
#include "stereowalk/video/bt656.hpp"

namespace stereowalk::board {
namespace {

class ModelFpga final : public Fpga {
 public:
  explicit ModelFpga(const cosim::CosimOptions& o) : options_(o) {}

  void step() override {
    ++cycle_;
    step_bus();
    step_camera();
  }
  std::uint64_t skip(std::uint64_t n) override {
    // Only the camera's countdown (pixels, blanking) or nothing at all runs meanwhile.
    if (!bus_.empty()) return 0;
    const std::uint64_t k =
        frames_left_ == 0 ? n : std::min<std::uint64_t>(n, static_cast<std::uint64_t>(wait_));
    cycle_ += k;
    if (frames_left_ > 0) wait_ -= static_cast<long>(k);
    return k;
  }
  std::uint64_t cycle() const override { return cycle_; }
  void queue_bus_write(std::uint8_t a, std::uint8_t v) override { bus_.push_back({false, a, v}); }
  void queue_bus_read(std::uint8_t a) override { bus_.push_back({true, a, 0}); }
  bool bus_idle() const override { return bus_.empty(); }
  std::uint8_t take_read() override {
    if (reads_.empty()) throw std::logic_error("model FPGA: no completed read");
    const std::uint8_t v = reads_.front();
    reads_.pop_front();
    return v;
  }
  void start(int frames, cosim::FrameSource source) override {
    if (frames_left_ > 0) throw std::logic_error("model FPGA: the camera is still sending");
    source_ = std::move(source);
    frames_left_ = frames;
    started_ = 0;
    next_input_ = 0;
    report_ = cosim::CosimReport{};
    report_.frames_sent = frames;
    // The FPGA runs on from an earlier start(): the frame blanking after its last frame stays.
    start_cycle_ = cycle_;
    rejected_before_ = decoder_.frames_rejected();
  }
  bool camera_done() const override { return frames_left_ == 0; }
  int frames_started() const override { return started_; }
  void set_video_sink(cosim::VideoSink sink) override { sink_ = std::move(sink); }
  cosim::CosimReport finish() override {
    while (!camera_done()) step();
    report_.frames_expected = static_cast<int>(report_.frames.size());
    report_.cycles = cycle_ - start_cycle_;
    report_.frames_rejected = decoder_.frames_rejected() - rejected_before_;
    if (report_.frames_rejected > 0) report_.last_rejection = decoder_.last_rejection();
    return report_;
  }

 private:
  struct BusCycle {
    bool read;
    std::uint8_t address, value;
  };
  void step_bus() {
    if (bus_.empty()) return;
    if (++bus_clock_ < kBusCycleClocks) return;
    bus_clock_ = 0;
    const BusCycle c = bus_.front();
    bus_.pop_front();
    if (c.read) reads_.push_back(registers_.read(c.address));
    else registers_.write(c.address, c.value);
  }

  int frame_clocks(const cosim::FramePair& f) const {
    return f.left.width() * f.left.height() + f.left.height() * options_.line_blanking;
  }

  void step_camera() {
    if (frames_left_ == 0) return;
    if (wait_ > 0) {
      --wait_;
      return;
    }
    if (!in_frame_) {
      if (!bus_.empty()) return;  // a frame never starts during a register write
      current_ = source_(next_input_);
      in_frame_ = true;
      first_pixel_cycle_ = cycle_;
      wait_ = frame_clocks(current_);
      ++started_;
      // The header's status is STATUS in the cycle the RTL starts the frame: IN_FRAME already
      // set, the other bits (PARAMS_PENDING, PARAMS_REJECTED) from before this frame's commit.
      status_ = static_cast<std::uint8_t>(
          (registers_.peek(regmap::kStatusInFrame.address) | regmap::kStatusInFrame.mask()) & 0x7F);
      enabled_ = registers_.frame_start();
      params_ = registers_.active_params();
      mode_ = registers_.active_mode();
      map_ = enabled_ ? registers_.frame_map(current_.left.width(), current_.left.height())
                      : std::nullopt;
      if (map_)
        wait_ += static_cast<long>(hls::rect_band_reach(registers_.band_rows()) + 1) *
                 current_.left.width();
      return;
    }
    // The frame's last pixel is in: its output.
    if (enabled_) emit();
    in_frame_ = false;
    ++next_input_;
    --frames_left_;
    wait_ = options_.frame_blanking;
  }

  void emit() {
    video::VideoFrame v;
    v.header.frame_number = registers_.frame_count();
    v.header.status = status_;
    v.header.mode = static_cast<std::uint8_t>(mode_);
    v.header.width = current_.left.width();
    v.header.height = current_.left.height();
    v.header.params = params_;
    if (map_) {
      current_.left = hls::rectify(current_.left, map_->left, registers_.band_rows());
      current_.right = hls::rectify(current_.right, map_->right, registers_.band_rows());
    }
    if (mode_ == video::kModeLuma) v.luma = current_.left;
    else if (mode_ == video::kModeDisparity)
      v.disparity = hls::compute_disparity(current_.left, current_.right, params_, v.header.window);
    const std::vector<std::uint8_t> bytes = video::encode_frame(v);
    if (sink_) sink_(bytes);
    decoder_.push(bytes);
    registers_.frame_done();
    while (auto f = decoder_.next_frame()) {
      cosim::FrameReport& r = report_.frames.emplace_back();
      r.input_index = next_input_;
      r.params = params_;
      r.mode = mode_;
      r.first_pixel_cycle = first_pixel_cycle_;
      r.last_word_cycle = cycle_;
      r.frame_number = f->header.frame_number;
      r.frame = std::move(*f);
    }
  }

  cosim::CosimOptions options_;
  FpgaRegisters registers_{engine_shape().window, engine_shape().num_units};
  std::uint64_t cycle_ = 0;
  std::deque<BusCycle> bus_;
  int bus_clock_ = 0;
  std::deque<std::uint8_t> reads_;
  cosim::FrameSource source_;
  int frames_left_ = 0, started_ = 0, next_input_ = 0;
  std::uint64_t start_cycle_ = 0, first_pixel_cycle_ = 0, rejected_before_ = 0;
  cosim::VideoSink sink_;
  long wait_ = 0;
  bool in_frame_ = false, enabled_ = false;
  cosim::FramePair current_;
  std::optional<hls::StereoRectifyMap> map_;  // the frame's rectification, if any
  hls::EngineParams params_;
  int mode_ = 0;
  std::uint8_t status_ = 0;  // the frame's header status
  video::Bt656Decoder decoder_;
  cosim::CosimReport report_;
};

}  // namespace

EngineShape engine_shape() {
  return {hls::kDefaultWindow, STEREOWALK_ENGINE_UNITS, STEREOWALK_ENGINE_WIDTH,
          STEREOWALK_ENGINE_HEIGHT};
}

std::unique_ptr<Fpga> make_model_fpga(const cosim::CosimOptions& options) {
  return std::make_unique<ModelFpga>(options);
}

}  // namespace stereowalk::board
