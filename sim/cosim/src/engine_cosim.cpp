// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/cosim/engine_cosim.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <optional>
#include <tuple>
#include <random>
#include <stdexcept>
#include <utility>

#include <verilated.h>
#include <verilated_fst_c.h>

#include "Vstereo_engine.h"
#include "stereowalk/board/fpga_registers.hpp"
#include "stereowalk/hls/rectify.hpp"
#include "stereowalk/rectification/rectify_map.hpp"
#include "stereowalk/cosim/mcu_bus_driver.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace stereowalk::cosim {

namespace rm = regmap;

EngineGeometry engine_geometry() {
  return {STEREOWALK_ENGINE_WIDTH, STEREOWALK_ENGINE_HEIGHT, STEREOWALK_ENGINE_WINDOW,
          STEREOWALK_ENGINE_UNITS};
}

std::vector<ScheduledWrite> parameter_writes(const hls::EngineParams& p, int mode, int frame,
                                             int pixel) {
  auto w = [&](const rm::FieldInfo& f, unsigned v) {
    return ScheduledWrite{frame, pixel, f.address, static_cast<std::uint8_t>(v << f.lsb)};
  };
  return {w(rm::kDispMin, p.disp_min),           w(rm::kDispMax, p.disp_max),
          w(rm::kDispOffset, p.disp_offset),     w(rm::kUniqueness, p.uniqueness),
          w(rm::kLrMaxDiff, p.lr_max_diff),      w(rm::kReliabilityMin, p.reliability_min),
          w(rm::kOutputMode, static_cast<unsigned>(mode))};
}

std::vector<ScheduledWrite> map_writes(const hls::StereoRectifyMap& map, bool enable, int frame,
                                       int pixel) {
  std::vector<ScheduledWrite> out;
  const auto w = [&](std::uint8_t address, unsigned v) {
    out.push_back({frame, pixel, address, static_cast<std::uint8_t>(v)});
  };
  for (int gy = 0; gy < map.left.rows; ++gy) {
    const auto at = static_cast<unsigned>(hls::rect_map_address(0, gy));
    w(rm::kMapAddrLo.address, at & 0xFFu);
    w(rm::kMapAddrHi.address, at >> 8);
    for (const char byte : rectification::map_row_bytes(map, gy))
      w(rm::kMapData.address, static_cast<unsigned char>(byte));
  }
  w(rm::kMapCtrlSwap.address, rm::kMapCtrlSwap.mask());
  w(rm::kRectCtrlEnable.address, enable ? rm::kRectCtrlEnable.mask() : 0u);
  return out;
}

namespace {

struct StartedFrame {
  std::int64_t input_index;  // counted over every start(), so that a report can tell its own
  std::uint64_t first_pixel_cycle;
  hls::EngineParams params;
  int mode;
  std::optional<hls::StereoRectifyMap> map;  // the frame's rectification (RECT_CTRL.ENABLE)
  bool abandoned = false;  // CTRL.SOFT_RESET came while the camera was sending it
};

struct DecodedFrame {
  video::VideoFrame frame;
  std::uint64_t cycle;  // the cycle of its last word
  int epoch;
};

hls::PixelOut pixel(const hls::DisparityFrame& f, int x, int y) {
  return {f.disparity16.at(x, y), f.reliability.at(x, y), f.flags.at(x, y)};
}

// Compares one decoded frame with what the model says it must be.
void compare(FrameReport& r, const video::VideoFrame& got, const hls::DisparityFrame& want) {
  const int w = want.flags.width(), h = want.flags.height();
  if (got.disparity.flags.width() != w || got.disparity.flags.height() != h) {
    r.mismatches = static_cast<std::int64_t>(w) * h;
    return;
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const hls::PixelOut a = pixel(got.disparity, x, y), b = pixel(want, x, y);
      if (a == b) continue;
      if (++r.mismatches <= 10) r.first_mismatches.push_back({x, y, a, b});
    }
}

}  // namespace

class EngineCosim::Impl {
 public:
  explicit Impl(CosimOptions o)
      : options_(std::move(o)), rng_(options_.seed), bus_(options_.bus_strobe_cycles),
        context_(std::make_unique<VerilatedContext>()) {
    context_->randReset(2);  // every register and RAM word starts random
    context_->randSeed(static_cast<int>(options_.seed & 0x7fffffff));
    if (!options_.trace_path.empty()) context_->traceEverOn(true);
    top_ = std::make_unique<Vstereo_engine>(context_.get());
    if (!options_.trace_path.empty()) {
      trace_ = std::make_unique<VerilatedFstC>();
      top_->trace(trace_.get(), 99);
      trace_->open(options_.trace_path.c_str());
      if (!trace_->isOpen()) throw std::runtime_error("cannot open trace file " + options_.trace_path);
    }
    top_->clk_i = 0;
    top_->rst_ni = 0;
    idle_inputs();
    top_->eval();
    for (int i = 0; i < 4; ++i) cycle();
    top_->rst_ni = 1;
    for (int i = 0; i < 4; ++i) cycle();
  }

  ~Impl() {
    // Verilator 5.006 unregisters the model's scopes (--assert makes some) from the thread's
    // current context, not the model's: with two models alive, destroying the first would reach
    // into the second's (freed) context.
    Verilated::threadContextp(context_.get());
    top_->final();
    if (trace_) trace_->close();
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  CosimReport run(const std::vector<FramePair>& frames, const std::vector<ScheduledWrite>& writes);

  void start(int frames, FrameSource source, const std::vector<ScheduledWrite>& writes);
  void step();
  bool camera_done() const { return !feed_.active; }
  int frames_started() const { return feed_.k + (feed_.i > 0 ? 1 : 0); }
  CosimReport finish();
  void queue_bus_write(std::uint8_t address, std::uint8_t value) {
    bus_.queue_write(address, value);
    registers_.write(address, value);
  }
  void queue_bus_read(std::uint8_t address) { bus_.queue_read(address); }
  bool bus_idle() const { return bus_.idle(); }
  std::uint8_t take_read() {
    if (next_read_ >= bus_.completed_reads().size())
      throw std::logic_error("EngineCosim::take_read: no completed read");
    const std::uint8_t v = bus_.completed_reads()[next_read_++];
    if (next_read_ == bus_.completed_reads().size()) {
      bus_.clear_reads();
      next_read_ = 0;
    }
    return v;
  }
  std::uint64_t cycle_count() const { return cycle_; }
  void set_video_sink(VideoSink sink) { video_sink_ = std::move(sink); }

  std::uint8_t read_register(std::uint8_t address) {
    while (!bus_.idle()) idle_cycle();
    const std::size_t before = bus_.completed_reads().size();
    bus_.queue_read(address);
    while (!bus_.idle()) idle_cycle();
    const std::uint8_t v = bus_.completed_reads().back();
    if (before == 0) bus_.clear_reads();
    return v;
  }

 private:
  // Garbage on every camera input while not valid: the engine must ignore it.
  void idle_inputs() {
    top_->cam_valid_i = 0;
    top_->cam_frame_start_i = rng_() & 1;
    top_->cam_line_start_i = rng_() & 1;
    top_->cam_left_i = rng_() & 0xff;
    top_->cam_right_i = rng_() & 0xff;
  }
  void idle_cycle() {
    idle_inputs();
    cycle();
  }

  // One clock: inputs set before it are sampled at the rising edge; the video word and bus
  // data are read after it. A scheduled reset pulls rst_ni low between edges.
  void cycle() {
    bus_.drive(*top_);
    if (options_.reset_at >= 0 && cycle_ == static_cast<std::uint64_t>(options_.reset_at)) {
      top_->rst_ni = 0;
      reset_until_ = cycle_ + static_cast<std::uint64_t>(std::max(1, options_.reset_cycles));
      in_reset_ = true;
    }
    const bool dump = trace_ && cycle_ >= options_.trace_start &&
                      cycle_ - options_.trace_start < options_.trace_cycles;
    top_->eval();
    if (dump) trace_->dump(context_->time());
    context_->timeInc(1);
    top_->clk_i = 1;
    top_->eval();
    if (dump) trace_->dump(context_->time());
    context_->timeInc(1);
    if (top_->video_valid_o) {
      const std::uint32_t w = top_->video_data_o;
      const std::array<std::uint8_t, 4> b{
          static_cast<std::uint8_t>(w), static_cast<std::uint8_t>(w >> 8),
          static_cast<std::uint8_t>(w >> 16), static_cast<std::uint8_t>(w >> 24)};
      decoder_.push(b);
      if (video_sink_) video_sink_(b);
      while (auto f = decoder_.next_frame()) decoded_.push_back({std::move(*f), cycle_, epoch_});
    }
    bus_.sample(*top_);
    top_->clk_i = 0;
    top_->eval();
    ++cycle_;
    if (in_reset_ && cycle_ >= reset_until_) {
      top_->rst_ni = 1;
      in_reset_ = false;
      // A new epoch: the engine numbers frames from 0 again, and leaves reset two edges later.
      ++epoch_;
      epoch_start_ = cycle_ + 2;
      registers_ = board::FpgaRegisters(STEREOWALK_ENGINE_WINDOW, STEREOWALK_ENGINE_UNITS);
      started_.emplace_back();
    }
  }

  // Puts the writes due at (frame, pixel) on the bus; the mirror follows at once (frame starts
  // wait for the bus, so no frame starts while a write is under way).
  void start_due_writes(int frame, int pixel) {
    while (next_write_ < writes_.size()) {
      const ScheduledWrite& w = writes_[next_write_];
      if (w.frame > frame || (w.frame == frame && w.pixel > pixel)) break;
      bus_.queue_write(w.address, w.value);
      registers_.write(w.address, w.value);
      // A soft reset in mid-frame abandons the frame being sent: it never comes out whole.
      if (w.address == regmap::kCtrlSoftReset.address &&
          (w.value & regmap::kCtrlSoftReset.mask()) != 0 && feed_.active && feed_.i > 0 &&
          !started_[epoch_].empty())
        started_[epoch_].back().abandoned = true;
      ++next_write_;
    }
  }

  void feed_step();
  FrameReport report_frame(const DecodedFrame& d, const std::vector<FramePair>& frames);

  // The camera: where it is in its frames, as a state machine one cycle per step.
  struct Feed {
    bool active = false;
    int frames = 0;
    int k = 0;             // frame being sent
    int i = 0;             // its next pixel (raster index)
    bool prepared = false; // writes, blanking and stall of pixel i are done
    int blank_left = 0;
    bool holding = false;  // pixel i is on the inputs, waiting for cam_ready_o
  };
  Feed feed_;
  std::int64_t inputs_before_ = 0;       // input frames of the earlier start()s
  std::uint64_t rejected_before_ = 0;    // the decoder's rejections before this start()
  int start_epoch_ = 0;                  // the epoch at this start()
  std::size_t started_before_ = 0;       // and how many frames it had started then
  FrameSource source_;
  std::vector<FramePair> frames_;  // as the source supplied them
  std::size_t next_read_ = 0;
  std::chrono::steady_clock::time_point t0_;
  std::uint64_t cycle0_ = 0;

  CosimOptions options_;
  std::mt19937_64 rng_;
  McuBusDriver<Vstereo_engine> bus_;
  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Vstereo_engine> top_;
  std::unique_ptr<VerilatedFstC> trace_;
  video::Bt656Decoder decoder_;
  VideoSink video_sink_;
  // What the registers must hold, from the writes as they go on the bus (frame starts wait
  // for the bus, so none falls inside a write): the parameters each frame must use.
  board::FpgaRegisters registers_{STEREOWALK_ENGINE_WINDOW, STEREOWALK_ENGINE_UNITS};
  std::vector<ScheduledWrite> writes_;
  std::size_t next_write_ = 0;
  std::uint64_t cycle_ = 0;
  bool in_reset_ = false;
  std::uint64_t reset_until_ = 0;
  int epoch_ = 0;
  std::uint64_t epoch_start_ = 0;
  // Per epoch, by frame number (mod 2^16: FRAME_COUNT's width), over every start().
  std::vector<std::vector<StartedFrame>> started_{1};
  std::vector<DecodedFrame> decoded_;
  std::vector<std::tuple<std::int64_t, hls::EngineParams, hls::DisparityFrame,
                         std::optional<hls::StereoRectifyMap>>>
      model_cache_;
};

// One cycle of the camera: the writes due at its pixel, blanking before a line (and between
// frames), random stalls, a frame start only with the bus idle, then the pixel on the inputs
// until the engine takes it (cam_ready_o before the rising edge).
void EngineCosim::Impl::feed_step() {
  Feed& f = feed_;
  if (!f.active) {
    idle_cycle();
    return;
  }
  const EngineGeometry g = engine_geometry();
  if (!f.holding) {
    if (!f.prepared) {
      start_due_writes(f.k, f.i);
      if (f.i % g.width == 0)
        f.blank_left = f.i == 0 ? (f.k == 0 && inputs_before_ == 0 ? 0 : options_.frame_blanking)
                                : options_.line_blanking;
      f.prepared = true;
    }
    if (f.blank_left > 0) {
      --f.blank_left;
      idle_cycle();
      return;
    }
    std::bernoulli_distribution stall(options_.stall_prob);
    if (options_.stall_prob > 0 && stall(rng_)) {
      idle_cycle();
      return;
    }
    if (f.i == 0 && !bus_.idle()) {  // a frame never starts during a register write
      idle_cycle();
      return;
    }
    if (f.i == 0 && static_cast<int>(frames_.size()) == f.k) frames_.push_back(source_(f.k));
    f.holding = true;
  }
  const FramePair& fr = frames_[static_cast<std::size_t>(f.k)];
  const int x = f.i % g.width, y = f.i / g.width;
  top_->cam_valid_i = 1;
  top_->cam_frame_start_i = f.i == 0;
  top_->cam_line_start_i = x == 0;
  top_->cam_left_i = fr.left.at(x, y);
  top_->cam_right_i = fr.right.at(x, y);
  top_->eval();
  const bool ready = top_->cam_ready_o != 0;
  const bool counts = ready && !in_reset_ && cycle_ >= epoch_start_;
  const std::uint64_t c = cycle_;
  cycle();
  if (f.i == 0 && counts && registers_.frame_start())
    started_[epoch_].push_back({inputs_before_ + f.k, c, registers_.active_params(),
                                registers_.active_mode(), registers_.frame_map(g.width, g.height)});
  if (!ready) return;
  f.holding = false;
  f.prepared = false;
  if (++f.i == g.width * g.height) {
    f.i = 0;
    if (++f.k == f.frames) {
      f.active = false;
      start_due_writes(f.frames, 0);
    }
  }
}

FrameReport EngineCosim::Impl::report_frame(const DecodedFrame& d,
                                            const std::vector<FramePair>& frames) {
  const EngineGeometry g = engine_geometry();
  FrameReport r;
  r.frame = d.frame;
  r.frame_number = d.frame.header.frame_number;
  r.mode = d.frame.header.mode;
  r.last_word_cycle = d.cycle;
  const auto& epoch = started_[d.epoch];
  // The latest started frame with this number (the counter wraps at 2^16).
  constexpr std::size_t kWrap = std::size_t{1} << 16;
  std::size_t at = r.frame_number;
  if (at < epoch.size()) at += (epoch.size() - 1 - at) / kWrap * kWrap;
  const std::int64_t local =
      at < epoch.size() ? epoch[at].input_index - inputs_before_ : std::int64_t{-1};
  if (local < 0 || local >= static_cast<std::int64_t>(frames.size())) {
    // A frame the engine says it started but the camera never sent (in this start()):
    // everything is wrong.
    r.header_ok = false;
    r.mismatches = static_cast<std::int64_t>(g.width) * g.height;
    return r;
  }
  const StartedFrame& s = epoch[at];
  r.input_index = static_cast<int>(local);
  r.params = s.params;
  r.first_pixel_cycle = s.first_pixel_cycle;
  const video::FrameHeader& h = d.frame.header;
  r.header_ok = h.params == s.params && h.mode == s.mode && h.width == g.width &&
                h.height == g.height && h.window == g.window;
  // What the matcher sees: the camera's frame, rectified through the frame's map if it has one.
  FramePair in = frames[static_cast<std::size_t>(local)];
  if (s.map) {
    const int band = registers_.band_rows();
    in.left = hls::rectify(in.left, s.map->left, band);
    in.right = hls::rectify(in.right, s.map->right, band);
  }
  if (s.mode == video::kModeDisparity) {
    auto it = std::find_if(model_cache_.begin(), model_cache_.end(), [&](const auto& c) {
      return std::get<0>(c) == s.input_index && std::get<1>(c) == s.params &&
             std::get<3>(c) == s.map;
    });
    if (it == model_cache_.end()) {
      model_cache_.emplace_back(s.input_index, s.params,
                                hls::compute_disparity(in.left, in.right, s.params, g.window),
                                s.map);
      it = std::prev(model_cache_.end());
    }
    compare(r, d.frame, std::get<2>(*it));
  } else if (s.mode == video::kModeTestPattern) {
    video::FrameHeader want = h;
    want.frame_number = r.frame_number;
    compare(r, d.frame, video::test_pattern(want));
  } else {
    const auto& luma = d.frame.luma;
    if (luma.width() != g.width || luma.height() != g.height) {
      r.mismatches = static_cast<std::int64_t>(g.width) * g.height;
    } else {
      for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
          const int want = std::clamp<int>(in.left.at(x, y), 1, 254);
          if (luma.at(x, y) == want) continue;
          if (++r.mismatches <= 10)
            r.first_mismatches.push_back({x, y, {luma.at(x, y), 0, 0},
                                          {static_cast<std::uint16_t>(want), 0, 0}});
        }
    }
  }
  return r;
}

void EngineCosim::Impl::start(int frames, FrameSource source,
                              const std::vector<ScheduledWrite>& writes) {
  if (feed_.active) throw std::logic_error("EngineCosim::start: the camera is still sending");
  writes_ = writes;
  std::stable_sort(writes_.begin(), writes_.end(), [](const auto& a, const auto& b) {
    return std::pair{a.frame, a.pixel} < std::pair{b.frame, b.pixel};
  });
  next_write_ = 0;
  decoded_.clear();
  // The engine runs on from the last start(): its frame numbers (and epochs) continue.
  inputs_before_ += feed_.frames;
  rejected_before_ = decoder_.frames_rejected();
  start_epoch_ = epoch_;
  started_before_ = started_[epoch_].size();
  model_cache_.clear();
  frames_.clear();
  source_ = std::move(source);
  t0_ = std::chrono::steady_clock::now();
  cycle0_ = cycle_;
  feed_ = Feed{};
  feed_.frames = frames;
  feed_.active = frames > 0;
  start_due_writes(-1, 0);
  if (!feed_.active) start_due_writes(0, 0);
}

void EngineCosim::Impl::step() { feed_step(); }

CosimReport EngineCosim::Impl::finish() {
  while (feed_.active) feed_step();
  const EngineGeometry g = engine_geometry();
  CosimReport report;
  report.frames_sent = feed_.frames;
  // Frames that must come out: all started in the current epoch, and those of earlier epochs
  // that did (a reset cuts the rest).
  auto expected = [&] {
    const std::size_t ours = epoch_ == start_epoch_ ? started_before_ : 0;
    int n = 0;
    for (std::size_t i = ours; i < started_[epoch_].size(); ++i)
      if (!started_[epoch_][i].abandoned) ++n;
    for (const auto& d : decoded_)
      if (d.epoch != epoch_) ++n;
    return n;
  };
  auto decoded_now = [&] { return static_cast<int>(decoded_.size()); };
  // The last frame's output follows its input by a few rows; allow a whole frame and more.
  const std::uint64_t deadline =
      cycle_ + 2 * static_cast<std::uint64_t>(g.width + 2) * (g.height + 1) + 10000;
  while (cycle_ < deadline && (decoded_now() < expected() || !bus_.idle())) idle_cycle();
  for (int i = 0; i < 16; ++i) idle_cycle();  // anything unexpected still coming
  decoder_.end_of_stream();

  report.frames_expected = expected();
  report.cycles = cycle_ - cycle0_;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  for (const auto& d : decoded_) report.frames.push_back(report_frame(d, frames_));
  report.frames_rejected = decoder_.frames_rejected() - rejected_before_;
  if (report.frames_rejected > 0) report.last_rejection = decoder_.last_rejection();
  return report;
}

CosimReport EngineCosim::Impl::run(const std::vector<FramePair>& frames,
                                   const std::vector<ScheduledWrite>& writes) {
  const EngineGeometry g = engine_geometry();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    if (f.left.width() != g.width || f.left.height() != g.height || f.right.width() != g.width ||
        f.right.height() != g.height)
      throw std::invalid_argument("frame " + std::to_string(i) + " is " +
                                  std::to_string(f.left.width()) + "x" +
                                  std::to_string(f.left.height()) + ", the engine takes " +
                                  std::to_string(g.width) + "x" + std::to_string(g.height));
  }
  start(static_cast<int>(frames.size()),
        [&frames](int k) { return frames[static_cast<std::size_t>(k)]; }, writes);
  while (!bus_.idle()) idle_cycle();
  return finish();
}

EngineCosim::EngineCosim(CosimOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
EngineCosim::~EngineCosim() = default;

CosimReport EngineCosim::run(const std::vector<FramePair>& frames,
                             const std::vector<ScheduledWrite>& writes) {
  return impl_->run(frames, writes);
}

std::uint8_t EngineCosim::read_register(std::uint8_t address) {
  return impl_->read_register(address);
}

void EngineCosim::start(int frames, FrameSource source, const std::vector<ScheduledWrite>& writes) {
  impl_->start(frames, std::move(source), writes);
}
void EngineCosim::step() { impl_->step(); }
bool EngineCosim::camera_done() const { return impl_->camera_done(); }
int EngineCosim::frames_started() const { return impl_->frames_started(); }
CosimReport EngineCosim::finish() { return impl_->finish(); }
void EngineCosim::queue_bus_write(std::uint8_t address, std::uint8_t value) {
  impl_->queue_bus_write(address, value);
}
void EngineCosim::queue_bus_read(std::uint8_t address) { impl_->queue_bus_read(address); }
bool EngineCosim::bus_idle() const { return impl_->bus_idle(); }
std::uint8_t EngineCosim::take_read() { return impl_->take_read(); }
std::uint64_t EngineCosim::cycle() const { return impl_->cycle_count(); }
void EngineCosim::set_video_sink(VideoSink sink) { impl_->set_video_sink(std::move(sink)); }

}  // namespace stereowalk::cosim
