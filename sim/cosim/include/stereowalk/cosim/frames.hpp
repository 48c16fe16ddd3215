// SPDX-License-Identifier: Apache-2.0
// What goes into the stereo FPGA and what comes out, for the co-simulation of the RTL
// (engine_cosim.hpp) and the simulated board's model engine (sim/board): input frames, camera
// timing, and the per-frame report of the decoded video stream. No Verilator needed.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/video/bt656.hpp"

namespace stereowalk::cosim {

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
  std::int64_t mismatches() const {
    std::int64_t n = 0;
    for (const auto& f : frames) n += f.mismatches;
    return n;
  }
  // Every expected frame decoded, no mismatch, headers right.
  bool ok() const {
    if (static_cast<int>(frames.size()) != frames_expected) return false;
    for (const auto& f : frames)
      if (f.mismatches != 0 || !f.header_ok) return false;
    return true;
  }
};

// Supplies input frame k when the camera starts sending it (so that a camera model can apply
// the sensor settings of that moment).
using FrameSource = std::function<FramePair(int k)>;

// Takes the bytes of the video port as they leave it (sample 0 of a word first), for a host
// that decodes the stream itself.
using VideoSink = std::function<void(std::span<const std::uint8_t> bytes)>;

}  // namespace stereowalk::cosim
