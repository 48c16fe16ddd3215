// SPDX-License-Identifier: Apache-2.0
// The stereo FPGA as the simulated board sees it: a clock, the microcontroller's bus cycles,
// the camera stream and what comes out of the video port. Two of them:
//   make_model_fpga  the register block as software (FpgaRegisters) and the bit-accurate model
//                    (hls::compute_disparity) behind the same video encoder the host decodes;
//                    fast, no Verilator
//   make_rtl_fpga    the Verilated RTL (cosim::EngineCosim), every frame checked against the
//                    model (only with STEREOWALK_RTL)
// Both take bus cycles of the same length and start a frame only with the bus idle, so the
// firmware sees the same registers on either.
#pragma once

#include <cstdint>
#include <memory>

#include "stereowalk/cosim/frames.hpp"

namespace stereowalk::board {

class Fpga {
 public:
  virtual ~Fpga() = default;
  virtual void step() = 0;  // one clock
  // Up to n clocks at once when nothing would happen in them but time passing (no bus cycle,
  // no frame event): the same state as that many step()s. Returns how many (0: step() now).
  virtual std::uint64_t skip(std::uint64_t n) = 0;
  virtual std::uint64_t cycle() const = 0;
  virtual void queue_bus_write(std::uint8_t address, std::uint8_t value) = 0;
  virtual void queue_bus_read(std::uint8_t address) = 0;
  virtual bool bus_idle() const = 0;
  virtual std::uint8_t take_read() = 0;  // the oldest completed read
  virtual void start(int frames, cosim::FrameSource source) = 0;
  virtual bool camera_done() const = 0;
  virtual int frames_started() const = 0;
  // The remaining frames, and every frame's report. start() may follow finish() again: the
  // FPGA runs on (registers, frame counter), each report covers its own start().
  virtual cosim::CosimReport finish() = 0;
  // Every byte of the video port from now on also goes to `sink` (empty: none).
  virtual void set_video_sink(cosim::VideoSink sink) = 0;
};

// Clocks of one MOVX cycle on the bus (McuBusDriver's default timing: gap 2, setup 1,
// strobe 8, hold 1).
inline constexpr int kBusCycleClocks = 12;

// The engine's synthesis parameters, as the WINDOW and NUM_UNITS registers report them (CMake
// STEREOWALK_WINDOW, STEREOWALK_ENGINE_UNITS): the RTL's and the model engine's alike.
struct EngineShape {
  int window = 0;
  int num_units = 0;
  int width = 0;   // the image size the engine takes (CMake STEREOWALK_ENGINE_WIDTH/HEIGHT)
  int height = 0;
};
EngineShape engine_shape();

std::unique_ptr<Fpga> make_model_fpga(const cosim::CosimOptions& options);
bool rtl_available();
// Throws std::logic_error when the build has no RTL.
std::unique_ptr<Fpga> make_rtl_fpga(const cosim::CosimOptions& options);

}  // namespace stereowalk::board
