// SPDX-License-Identifier: Apache-2.0
// Co-simulation of the stereo FPGA (rtl/stereo_engine.sv, Verilated): streams image pairs into
// its camera port (optional random stalls and camera blanking), drives its microcontroller bus,
// captures its BT.656-style video stream and decodes it with the host's decoder
// (host/video), and checks every pixel against the bit-accurate model.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stereowalk/cosim/frames.hpp"
#include "stereowalk/hls/rectify.hpp"

namespace stereowalk::cosim {

// The engine as verilated (its synthesis parameters).
struct EngineGeometry {
  int width = 0;
  int height = 0;
  int window = 0;
  int num_units = 0;
};
EngineGeometry engine_geometry();

class EngineCosim {
 public:
  explicit EngineCosim(CosimOptions options);
  ~EngineCosim();
  EngineCosim(const EngineCosim&) = delete;
  EngineCosim& operator=(const EngineCosim&) = delete;

  // Streams the frames through the engine and returns what came out, checked against the model
  // (parameters as the register writes set them at each frame's start).
  CosimReport run(const std::vector<FramePair>& frames,
                  const std::vector<ScheduledWrite>& writes = {});

  // Bus read of a register after run() (the engine keeps running idle meanwhile).
  std::uint8_t read_register(std::uint8_t address);

  // ---- Step by step, for a bus master outside (the firmware on the simulated board) --------
  //   sim.start(n, source);                 // the camera will send n frames
  //   while (!sim.camera_done()) { sim.step(); ... queue_bus_*, bus_idle(), take_read() }
  //   CosimReport r = sim.finish();         // waits for the last outputs and checks them
  // A frame start waits while a bus cycle is queued or running (the expected registers follow the
  // writes as they are queued). start() may follow finish() any number of times: the engine
  // runs on (its frame numbers continue), each report covers the frames of its own start()
  // (input_index counts from 0 in each).
  void start(int frames, FrameSource source, const std::vector<ScheduledWrite>& writes = {});
  void step();  // one clock cycle (the camera idles, with garbage on its inputs, when done)
  bool camera_done() const;
  int frames_started() const;  // input frames whose first pixel the engine has taken
  CosimReport finish();
  void queue_bus_write(std::uint8_t address, std::uint8_t value);
  void queue_bus_read(std::uint8_t address);
  bool bus_idle() const;
  std::uint8_t take_read();  // the oldest completed read (throws if there is none)
  std::uint64_t cycle() const;
  // Every byte of the video port from now on also goes to `sink` (empty: none).
  void set_video_sink(VideoSink sink);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// The register writes that set `params` (and the output mode) before the first frame.
std::vector<ScheduledWrite> parameter_writes(const hls::EngineParams& params, int mode = 0,
                                             int frame = -1, int pixel = 0);
// The bus writes that put `map` into the map RAM's back buffer (MAP_ADDR_LO/HI, MAP_DATA per
// byte, node row by node row), swap it in at the next frame start (MAP_CTRL.SWAP) and set
// RECT_CTRL.ENABLE: what the firmware's MAP_WRITEs and a parameter commit come to.
std::vector<ScheduledWrite> map_writes(const hls::StereoRectifyMap& map, bool enable = true,
                                       int frame = -1, int pixel = 0);

}  // namespace stereowalk::cosim
