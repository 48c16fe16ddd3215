// SPDX-License-Identifier: Apache-2.0
// The simulated stereo board: the firmware (firmware/src, built for the host) runs as the
// microcontroller; its bus cycles drive the FPGA's microcontroller bus (the Verilated RTL's
// pins, or the model engine's register block: see fpga.hpp); its UART runs
// at a real baud rate against the host's end of the line (this class, a link::ByteStream); its
// SCCB transfers reach two camera sensor models, which film the rendered scene before the FPGA
// sees it. One clock: the FPGA's (27 MHz by default, the BT.656 clock); everything else is
// timed in its cycles.
//
//   Board board;                                   // one at a time (the firmware is static C)
//   link::LinkClient link(board);                  // the host, over the simulated UART
//   board.start_frames(4, [&](int k) { return scene_pair(k); });
//   link.commit({{STEREO_REG_DISP_MAX, 40}});      // while frames run
//   cosim::CosimReport r = board.finish_frames();  // RTL: every frame checked against the model
//
// Or one frame at a time, when the next scene depends on this frame's output (a closed loop):
//   cosim::CosimReport r = board.run_frame(scene_pair_now);  // again and again
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "fw/fw.h"
#include "stereowalk/board/uart.hpp"
#include "stereowalk/camera/camera_sensor.hpp"
#include "stereowalk/board/fpga.hpp"
#include "stereowalk/cosim/frames.hpp"
#include "stereowalk/link/byte_stream.hpp"

namespace stereowalk::firmware {
class Firmware;
}

namespace stereowalk::board {

enum class FpgaKind { kRtl, kModel };

struct BoardOptions {
  FpgaKind fpga = FpgaKind::kRtl;  // kRtl needs a build with STEREOWALK_RTL
  double clock_hz = 27e6;
  int baud = 115200;
  double sccb_hz = 100e3;
  int idle_cycles = 64;            // one pass of the firmware's main loop with nothing to do
  cosim::CosimOptions engine;      // camera blanking and stalls, seeds, waveform
  camera::SensorOptions left_camera;
  camera::SensorOptions right_camera;
  // Keep the bytes that leave the FPGA's video port, for take_video() (a host that decodes the
  // stream itself). Off, they only go into the frame reports, decoded (no memory per frame).
  bool keep_video = false;
};

// What the host's UART saw that was not a byte.
struct LineCounters {
  long host_framing_errors = 0;
};

class Board final : public link::ByteStream {
 public:
  explicit Board(BoardOptions options = {});
  ~Board() override;
  Board(const Board&) = delete;
  Board& operator=(const Board&) = delete;

  // The host's end of the UART. read() lets simulated time pass (the firmware runs, frames
  // stream) until a byte arrives or the timeout is over.
  void write(std::span<const std::uint8_t> bytes) override;
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override;
  std::chrono::microseconds now() const override;

  // The cameras film scene(k) (the renderer's pair, before the sensors) for frames 0..n-1, as
  // the FPGA asks for them; each frame is captured with the sensor registers of its start.
  void start_frames(int n, std::function<cosim::FramePair(int)> scene);
  void run_for(std::chrono::microseconds t);
  void run_until_frames_started(int n);  // frames whose first pixel the FPGA has taken
  cosim::CosimReport finish_frames();    // the rest of the frames; with the RTL each
                                         // checked against the model (the model engine's
                                         // frames are the model's: nothing to check)
  const std::vector<cosim::FramePair>& captured() const { return captured_; }

  // One frame, for a closed loop: start_frames(1, ...) and finish_frames(), as often as wanted.
  // The cameras film `scene`, the FPGA computes it, and the board runs until the frame's last
  // video word is out (with the RTL: and checked against the model). The FPGA keeps its
  // registers and frame counter from frame to frame; captured() holds this frame. Throws
  // std::invalid_argument for a pair that is not the engine's size (engine_shape()),
  // std::logic_error while start_frames() frames are still running.
  cosim::CosimReport run_frame(const cosim::FramePair& scene);
  // The video port's bytes since the last call, in order (BoardOptions::keep_video; else
  // always empty).
  std::vector<std::uint8_t> take_video();

  camera::CameraSensor& camera(int index);
  std::uint64_t cycle() const;
  fw_counters_t firmware_counters() const;
  const LineCounters& line_counters() const { return line_; }

 private:
  class Hal;
  void tick();
  void ticks(std::uint64_t n);  // n of them, skipping those in which nothing happens
  template <class Done>
  void run_until(std::uint64_t cycle_limit, Done done);
  std::uint64_t cycles(std::chrono::microseconds t) const;

  BoardOptions options_;
  std::unique_ptr<Fpga> fpga_;
  std::array<camera::CameraSensor, 2> cameras_;
  UartTransmitter host_tx_;
  UartReceiver mcu_rx_;
  UartTransmitter mcu_tx_;
  UartReceiver host_rx_;
  std::deque<std::uint8_t> host_in_;
  LineCounters line_;
  std::vector<cosim::FramePair> captured_;
  std::vector<std::uint8_t> video_;
  std::unique_ptr<Hal> hal_;
  std::unique_ptr<firmware::Firmware> firmware_;
};

}  // namespace stereowalk::board
