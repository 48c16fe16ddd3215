// The model engine on the board: FpgaRegisters for the register block, hls::compute_disparity
// for the datapath, video::encode_frame for the output port and the host's decoder behind it.
// Frames take the RTL's time (one pixel per clock, the camera's blanking); the output of a
// frame appears when its last pixel is in.
#include <deque>
#include <stdexcept>

#include "stereowalk/board/fpga.hpp"
#include "stereowalk/board/fpga_registers.hpp"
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
    wait_ = 0;
    in_frame_ = false;
  }
  bool camera_done() const override { return frames_left_ == 0; }
  int frames_started() const override { return started_; }
  cosim::CosimReport finish() override {
    while (!camera_done()) step();
    report_.frames_expected = static_cast<int>(report_.frames.size());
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
      wait_ = frame_clocks(current_);
      ++started_;
      enabled_ = registers_.frame_start();
      params_ = registers_.active_params();
      mode_ = registers_.active_mode();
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
    v.header.status = static_cast<std::uint8_t>(registers_.peek(regmap::kStatusInFrame.address) & 0x7F);
    v.header.mode = static_cast<std::uint8_t>(mode_);
    v.header.width = current_.left.width();
    v.header.height = current_.left.height();
    v.header.params = params_;
    if (mode_ == video::kModeLuma) v.luma = current_.left;
    else if (mode_ == video::kModeDisparity)
      v.disparity = hls::compute_disparity(current_.left, current_.right, params_, v.header.window);
    decoder_.push(video::encode_frame(v));
    registers_.frame_done();
    cosim::FrameReport r;
    r.input_index = next_input_;
    r.params = params_;
    r.mode = mode_;
    while (auto f = decoder_.next_frame()) {
      r.frame_number = f->header.frame_number;
      r.frame = std::move(*f);
      report_.frames.push_back(r);
    }
    report_.frames_rejected = decoder_.frames_rejected();
    report_.cycles = cycle_;
  }

  cosim::CosimOptions options_;
  FpgaRegisters registers_{engine_shape().window, engine_shape().num_units};
  std::uint64_t cycle_ = 0;
  std::deque<BusCycle> bus_;
  int bus_clock_ = 0;
  std::deque<std::uint8_t> reads_;
  cosim::FrameSource source_;
  int frames_left_ = 0, started_ = 0, next_input_ = 0;
  long wait_ = 0;
  bool in_frame_ = false, enabled_ = false;
  cosim::FramePair current_;
  hls::EngineParams params_;
  int mode_ = 0;
  video::Bt656Decoder decoder_;
  cosim::CosimReport report_;
};

}  // namespace

EngineShape engine_shape() { return {hls::kDefaultWindow, STEREOWALK_ENGINE_UNITS}; }

std::unique_ptr<Fpga> make_model_fpga(const cosim::CosimOptions& options) {
  return std::make_unique<ModelFpga>(options);
}

}  // namespace stereowalk::board
