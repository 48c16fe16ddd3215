// SPDX-License-Identifier: Apache-2.0
// The Verilated RTL on the board (cosim::EngineCosim, stepped).
#include <stdexcept>
#include <utility>

#include "stereowalk/board/fpga.hpp"

#ifdef STEREOWALK_HAS_RTL
#include "stereowalk/cosim/engine_cosim.hpp"
#endif

namespace stereowalk::board {

#ifdef STEREOWALK_HAS_RTL
namespace {
class RtlFpga final : public Fpga {
 public:
  explicit RtlFpga(const cosim::CosimOptions& o) : sim_(o) {}
  void step() override { sim_.step(); }
  std::uint64_t skip(std::uint64_t) override { return 0; }  // the RTL's every clock counts
  std::uint64_t cycle() const override { return sim_.cycle(); }
  void queue_bus_write(std::uint8_t a, std::uint8_t v) override { sim_.queue_bus_write(a, v); }
  void queue_bus_read(std::uint8_t a) override { sim_.queue_bus_read(a); }
  bool bus_idle() const override { return sim_.bus_idle(); }
  std::uint8_t take_read() override { return sim_.take_read(); }
  void start(int frames, cosim::FrameSource source) override { sim_.start(frames, std::move(source)); }
  bool camera_done() const override { return sim_.camera_done(); }
  int frames_started() const override { return sim_.frames_started(); }
  cosim::CosimReport finish() override { return sim_.finish(); }
  void set_video_sink(cosim::VideoSink sink) override { sim_.set_video_sink(std::move(sink)); }

 private:
  cosim::EngineCosim sim_;
};
}  // namespace

bool rtl_available() { return true; }
std::unique_ptr<Fpga> make_rtl_fpga(const cosim::CosimOptions& options) {
  return std::make_unique<RtlFpga>(options);
}
#else
bool rtl_available() { return false; }
std::unique_ptr<Fpga> make_rtl_fpga(const cosim::CosimOptions&) {
  throw std::logic_error("this build has no RTL (configured with STEREOWALK_RTL=OFF)");
}
#endif

}  // namespace stereowalk::board
