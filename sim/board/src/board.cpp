// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/board/board.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "stereowalk/firmware/host_port.hpp"
#include "stereowalk/link/link_protocol.h"
#include "stereowalk/video/bt656.hpp"

namespace stereowalk::board {

// The firmware's hardware, in board time: every call that takes time on the real board ticks
// the clock for as long, and the UART interrupt fires within it.
class Board::Hal final : public firmware::HostHal {
 public:
  explicit Hal(Board& b) : b_(b) {}
  std::uint8_t fpga_read(std::uint8_t address) override {
    b_.fpga_->queue_bus_read(address);
    while (!b_.fpga_->bus_idle()) b_.tick();
    return b_.fpga_->take_read();
  }
  void fpga_write(std::uint8_t address, std::uint8_t value) override {
    b_.fpga_->queue_bus_write(address, value);
    while (!b_.fpga_->bus_idle()) b_.tick();
  }
  void uart_send(std::uint8_t byte) override {
    while (b_.mcu_tx_.busy()) b_.tick();  // the previous byte's TI
    b_.mcu_tx_.send(byte);
  }
  // start, device address, register, data (each with its ACK bit), stop
  bool sccb_write(std::uint8_t device, std::uint8_t reg, std::uint8_t value) override {
    wait_bits(2 + 3 * 9);
    camera::CameraSensor* s = sensor(device);
    return s && s->sccb_write(reg, value, seconds());
  }
  // a 2-phase write of the register address, then a 2-phase read
  bool sccb_read(std::uint8_t device, std::uint8_t reg, std::uint8_t& value) override {
    wait_bits(2 * (2 + 2 * 9));
    camera::CameraSensor* s = sensor(device);
    return s && s->sccb_read(reg, value, seconds());
  }
  std::uint16_t millis() override {
    return static_cast<std::uint16_t>(static_cast<std::uint64_t>(seconds() * 1000.0) & 0xFFFFu);
  }
  void idle() override {
    b_.ticks(static_cast<std::uint64_t>(b_.options_.idle_cycles));
  }

 private:
  double seconds() const { return static_cast<double>(b_.cycle()) / b_.options_.clock_hz; }
  void wait_bits(int bits) {
    const auto n = static_cast<std::uint64_t>(bits * b_.options_.clock_hz / b_.options_.sccb_hz);
    b_.ticks(n);
  }
  camera::CameraSensor* sensor(std::uint8_t device) {
    for (unsigned n = 0; n < LINK_CAMERA_COUNT; ++n)
      if (device == LINK_CAMERA_SCCB_ADDRESS(n)) return &b_.cameras_[n];
    return nullptr;  // nobody on the bus answers
  }
  Board& b_;
};

namespace {
double cycles_per_bit(const BoardOptions& o) {
  if (!(o.clock_hz > 0) || o.baud <= 0 || !(o.sccb_hz > 0) || o.idle_cycles < 1)
    throw std::invalid_argument("board: clock, baud rate, SCCB rate and idle cycles must be positive");
  return o.clock_hz / o.baud;
}
}  // namespace

Board::Board(BoardOptions options)
    : options_(std::move(options)),
      fpga_(options_.fpga == FpgaKind::kRtl ? make_rtl_fpga(options_.engine)
                                            : make_model_fpga(options_.engine)),
      cameras_{camera::CameraSensor(options_.left_camera),
               camera::CameraSensor(options_.right_camera)},
      host_tx_(cycles_per_bit(options_)),
      mcu_rx_(cycles_per_bit(options_)),
      mcu_tx_(cycles_per_bit(options_)),
      host_rx_(cycles_per_bit(options_)),
      hal_(std::make_unique<Hal>(*this)),
      firmware_(std::make_unique<firmware::Firmware>(*hal_)) {
  // The board never moves (no copy, no move), so the FPGA may hold on to `this`.
  if (options_.keep_video)
    fpga_->set_video_sink([this](std::span<const std::uint8_t> bytes) {
      // A frame's worth at once rather than growing (and faulting in) a byte vector by halves.
      if (video_.capacity() == 0) {
        const EngineShape s = engine_shape();
        video_.reserve(video::frame_bytes(s.width, s.height));
      }
      video_.insert(video_.end(), bytes.begin(), bytes.end());
    });
}

Board::~Board() = default;

std::uint64_t Board::cycle() const { return fpga_->cycle(); }

std::uint64_t Board::cycles(std::chrono::microseconds t) const {
  return static_cast<std::uint64_t>(static_cast<double>(t.count()) * 1e-6 * options_.clock_hz);
}

std::chrono::microseconds Board::now() const {
  return std::chrono::microseconds(
      static_cast<std::int64_t>(static_cast<double>(cycle()) * 1e6 / options_.clock_hz));
}

void Board::tick() {
  fpga_->step();
  if (const auto b = mcu_rx_.tick(host_tx_.tick())) firmware_->uart_rx(b->value, b->framing_error);
  if (const auto b = host_rx_.tick(mcu_tx_.tick())) {
    if (b->framing_error) ++line_.host_framing_errors;
    else host_in_.push_back(b->value);
  }
}

// The model engine spends most clocks counting down a frame's pixels with the UART quiet: those
// go at once (a frame's ~100k clocks cost microseconds, not milliseconds). The state is the
// same as after n tick()s.
void Board::ticks(std::uint64_t n) {
  while (n > 0) {
    if (!host_tx_.busy() && !mcu_tx_.busy() && mcu_rx_.idle() && host_rx_.idle()) {
      if (const std::uint64_t k = fpga_->skip(n); k > 0) {
        n -= k;
        continue;
      }
    }
    tick();
    --n;
  }
}

template <class Done>
void Board::run_until(std::uint64_t cycle_limit, Done done) {
  while (cycle() < cycle_limit && !done()) firmware_->poll();
}

void Board::write(std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) host_tx_.send(b);
}

std::size_t Board::read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) {
  run_until(cycle() + cycles(timeout), [&] { return !host_in_.empty(); });
  std::size_t n = 0;
  while (n < out.size() && !host_in_.empty()) {
    out[n++] = host_in_.front();
    host_in_.pop_front();
  }
  return n;
}

void Board::start_frames(int n, std::function<cosim::FramePair(int)> scene) {
  captured_.clear();
  fpga_->start(n, [this, scene = std::move(scene)](int k) {
    const cosim::FramePair in = scene(k);
    cosim::FramePair seen{cameras_[0].capture(in.left), cameras_[1].capture(in.right)};
    captured_.push_back(seen);
    return seen;
  });
}

void Board::run_for(std::chrono::microseconds t) {
  run_until(cycle() + cycles(t), [] { return false; });
}

void Board::run_until_frames_started(int n) {
  run_until(std::numeric_limits<std::uint64_t>::max(),
            [&] { return fpga_->frames_started() >= n || fpga_->camera_done(); });
}

cosim::CosimReport Board::finish_frames() {
  run_until(std::numeric_limits<std::uint64_t>::max(), [&] { return fpga_->camera_done(); });
  return fpga_->finish();
}

cosim::CosimReport Board::run_frame(const cosim::FramePair& scene) {
  if (!fpga_->camera_done())
    throw std::logic_error("board: run_frame while frames of start_frames are still running");
  // Checked here, not when the FPGA asks for the frame: that happens inside the firmware's
  // main loop (C code), which an exception must not cross.
  const EngineShape shape = engine_shape();
  for (const auto* image : {&scene.left, &scene.right})
    if (image->width() != shape.width || image->height() != shape.height)
      throw std::invalid_argument("board: a " + std::to_string(image->width()) + "x" +
                                  std::to_string(image->height()) + " image, the engine takes " +
                                  std::to_string(shape.width) + "x" +
                                  std::to_string(shape.height));
  start_frames(1, [&scene](int) { return scene; });
  return finish_frames();
}

std::vector<std::uint8_t> Board::take_video() { return std::exchange(video_, {}); }

camera::CameraSensor& Board::camera(int index) {
  if (index < 0 || index > 1) throw std::out_of_range("board: camera index " + std::to_string(index));
  return cameras_[static_cast<std::size_t>(index)];
}

fw_counters_t Board::firmware_counters() const { return firmware_->counters(); }

}  // namespace stereowalk::board
