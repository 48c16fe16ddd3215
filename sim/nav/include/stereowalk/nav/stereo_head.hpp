// SPDX-License-Identifier: Apache-2.0
// The robot's stereo head as the closed navigation loop sees it: the simulated stereo board
// (sim/board) with the firmware as its microcontroller, the two camera sensors, and the FPGA:
// the model engine (bit-accurate C++) or the Verilated RTL (checked against the model every
// frame). Driven one camera frame at a time, because in a closed loop frame k's scene is known
// only once the host has consumed frame k-1 and the robot has moved.
//
//   StereoHead head({.engine = Engine::kRtl});                     // boot, one parameter commit
//   const scene::RenderedPair pair = scene::render(world, rig, kIdealSensor, seed);
//   HeadFrame out = head.process({pair.left, pair.right});          // one frame through the board
//   decoder.push(out.video);                                        // the host's Bt656Decoder
//
// Render the scene with an ideal scene::SensorModel (no noise, gain 1, offset 0): the board's
// camera sensors film it, and their response (gain, exposure, white balance, read noise) is
// theirs to add (camera_sensor.hpp). With the default SensorOptions the sensors are ideal too
// (reset registers: 1x gain, AGC and AWB off; neutral light; no read noise), so the FPGA sees
// the rendered pair unchanged.
//
// Frame numbers: the header of the k-th frame process() returns (k = 0, 1, ...) carries frame
// number k mod 2^16, the FPGA's count of frames before it (FRAME_COUNT; the board is fresh,
// and the configuration runs no frame). process() checks that and throws if it ever differs.
//
// Single instance: the firmware keeps its state in static C variables, so one board (one
// StereoHead, or any other board::Board) may exist at a time in a process.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "fw/fw.h"
#include "stereowalk/camera/camera_sensor.hpp"
#include "stereowalk/cosim/frames.hpp"
#include "stereowalk/hls/rectify.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/link/link_client.hpp"

namespace stereowalk::board {
class Board;
}

namespace stereowalk::nav {

enum class Engine { kModel, kRtl };

// "model", "rtl".
const char* engine_name(Engine engine);
// The names above; nullopt for anything else.
std::optional<Engine> parse_engine(std::string_view name);
// Whether this build can run `engine` (kRtl needs STEREOWALK_RTL).
bool engine_available(Engine engine);

struct StereoHeadSettings {
  Engine engine = Engine::kModel;
  // The RTL's random reset state and idle-input garbage, and the link's first sequence number:
  // the same seed gives the same run. (The cameras' read noise has its own seeds, below.)
  std::uint64_t seed = 1;
  hls::EngineParams params = hls::EngineParams::defaults();  // committed before the first frame
  camera::SensorOptions left_camera;   // defaults: ideal sensors (see above)
  camera::SensorOptions right_camera;
};

// One camera frame out of the head.
struct HeadFrame {
  // The bytes of the BT.656 stream that left the FPGA's video port for this frame, for the
  // host's own video::Bt656Decoder (one whole frame, nothing before or after it).
  std::vector<std::uint8_t> video;
  std::uint16_t frame_number = 0;  // in its header: k mod 2^16 for the k-th frame
  cosim::FramePair captured;       // what the camera sensors sent the FPGA
};

class StereoHead {
 public:
  // Builds the board, lets the firmware boot, checks the link (VERSION: the firmware answers
  // and reaches the FPGA) and commits `settings.params` (and the disparity output mode) in one
  // PARAM_COMMIT. Throws std::invalid_argument for parameters the engine cannot run or the RTL
  // in a build without it, std::runtime_error when the board cannot be built (another one
  // exists) or the link fails.
  explicit StereoHead(StereoHeadSettings settings);
  ~StereoHead();
  StereoHead(const StereoHead&) = delete;
  StereoHead& operator=(const StereoHead&) = delete;
  StereoHead(StereoHead&&) = delete;
  StereoHead& operator=(StereoHead&&) = delete;

  // One camera frame: `scene` is the rendered pair (the engine's size) that the sensors film;
  // the board runs until the frame's last video word is out. Throws std::invalid_argument for
  // a pair of the wrong size, std::runtime_error when the frame is not what it must be (an RTL
  // frame that differs from the model, no frame or a rejected one, another frame number or
  // parameters than committed): a loop must not go on with it. stats() counts it either way.
  HeadFrame process(const cosim::FramePair& scene);

  // Commits another parameter set over the link; the next frame uses it. Throws as the
  // constructor does.
  void set_params(const hls::EngineParams& params);
  // Raw cameras: `map` goes into the FPGA's map RAM through the link (MAP_WRITE into the back
  // buffer, then the swap) and RECT_CTRL.ENABLE is committed, so every frame that starts from
  // now on is rectified on the FPGA. Throws std::runtime_error when the link fails,
  // std::invalid_argument for a map of another image size.
  void upload_rectify_map(const hls::StereoRectifyMap& map);
  const hls::EngineParams& params() const { return params_; }
  Engine engine() const { return engine_; }

  struct Stats {
    std::uint64_t frames = 0;             // frames out of process() (as it returned them)
    std::uint64_t frames_mismatched = 0;  // RTL frames that differed from the model
    std::int64_t mismatches = 0;          // their differing pixels (0 with the model engine)
    std::uint64_t cycles = 0;             // FPGA clocks simulated, boot and link included
    std::uint64_t frame_cycles = 0;       // of those, in process()
    double clock_hz = 0;                  // the FPGA's clock (cycles / clock_hz: board time)
    double wall_seconds = 0;              // in process()
    double setup_wall_seconds = 0;        // in the constructor (board, boot, link)
    std::uint64_t video_bytes = 0;        // handed out in HeadFrame::video
    link::ClientCounters link;            // the host's requests, retries, timeouts
    fw_counters_t firmware{};             // the firmware's packets, CRC errors, NACKs, ...
    long host_framing_errors = 0;         // bytes the host's UART got without a stop bit
  };
  Stats stats() const;

 private:
  void commit(const hls::EngineParams& params);

  Engine engine_;
  hls::EngineParams params_;
  std::unique_ptr<board::Board> board_;
  std::unique_ptr<link::LinkClient> link_;
  std::uint16_t next_frame_number_ = 0;
  Stats stats_;
};

}  // namespace stereowalk::nav
