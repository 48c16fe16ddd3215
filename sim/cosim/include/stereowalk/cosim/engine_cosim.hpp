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

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/video/bt656.hpp"

namespace stereowalk::cosim {

// The engine as verilated (its synthesis parameters).
struct EngineGeometry {
  int width = 0;
  int height = 0;
  int window = 0;
  int num_units = 0;
};
EngineGeometry engine_geometry();

struct CosimOptions {
  std::uint64_t seed = 1;       // stalls, garbage on idle inputs, randomized reset values
  double stall_prob = 0.0;      // probability that the camera pauses before a pixel
  int line_blanking = 8;        // cycles without valid between the lines of a frame
  int frame_blanking = 64;      // cycles without valid between frames
  std::int64_t reset_at = -1;   // cycle at which rst_ni is pulsed low (asynchronously), or -1
  int reset_cycles = 4;         // how long it stays low
  std::string trace_path;       // FST waveform file, or empty
  std::uint64_t trace_start = 0;      // first cycle in the waveform
  std::uint64_t trace_cycles = 10000; // cycles in the waveform (about 10 kB each)
  int bus_strobe_cycles = 8;    // /RD, /WR low time of the microcontroller
};

struct FramePair {
  Plane<std::uint8_t> left;
  Plane<std::uint8_t> right;
};

// A register write by the microcontroller, started when the camera reaches pixel `pixel`
// (raster index) of input frame `frame`; frame -1 means before the first frame.
struct ScheduledWrite {
  int frame = -1;
  int pixel = 0;
  std::uint8_t address = 0;
  std::uint8_t value = 0;
};

struct PixelMismatch {
  int x = 0;
  int y = 0;
  hls::PixelOut rtl;
  hls::PixelOut model;
};

struct FrameReport {
  int input_index = -1;           // the input frame this output frame was computed from
  std::uint16_t frame_number = 0; // from the frame header
  int mode = 0;
  hls::EngineParams params{};     // the parameters the frame should have used
  bool header_ok = true;          // header parameters equal the expected ones
  std::int64_t mismatches = 0;    // pixels that differ from the model
  std::vector<PixelMismatch> first_mismatches;  // up to 10
  std::uint64_t first_pixel_cycle = 0;  // the frame's first pixel entered the engine
  std::uint64_t last_word_cycle = 0;    // its last video word left the engine
  std::uint64_t cycles() const { return last_word_cycle - first_pixel_cycle + 1; }
  video::VideoFrame frame;        // as decoded
};

struct CosimReport {
  std::vector<FrameReport> frames;  // every decoded frame, in order
  int frames_sent = 0;
  int frames_expected = 0;          // frames that should come out (not cut by a reset)
  std::uint64_t frames_rejected = 0;  // by the video decoder
  std::string last_rejection;
  std::uint64_t cycles = 0;
  double seconds = 0.0;             // wall time of the simulation loop
  std::int64_t mismatches() const;
  bool ok() const;                  // every expected frame decoded, no mismatch, headers right
};

// Supplies input frame k when the camera starts sending it (so that a camera model can apply
// the sensor settings of that moment).
using FrameSource = std::function<FramePair(int k)>;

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
  // writes as they are queued).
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

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// The register writes that set `params` (and the output mode) before the first frame.
std::vector<ScheduledWrite> parameter_writes(const hls::EngineParams& params, int mode = 0,
                                             int frame = -1, int pixel = 0);

}  // namespace stereowalk::cosim
