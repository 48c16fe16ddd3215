// SPDX-License-Identifier: Apache-2.0
// `stereowalk cosim`: the Verilated engine RTL against the model, frame by frame.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "board_script_host.hpp"
#include "camera_option.hpp"
#include "commands.hpp"
#include "engine_config.hpp"
#include "link_script.hpp"
#include "stereowalk/board/board.hpp"
#include "stereowalk/link/link_client.hpp"
#include "stereowalk/cosim/engine_cosim.hpp"
#include "stereowalk/rectification/map_upload.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk::cli {

namespace {

struct CosimCliOptions {
  std::optional<std::uint64_t> seed;
  std::filesystem::path left, right, config, trace, link_script, camera;
  int frames = 1;
  double stall_prob = 0.0;
  std::int64_t reset_at = -1;
  int line_blanking = 8;
  int frame_blanking = 64;
  std::uint64_t trace_start = 0;
  std::uint64_t trace_cycles = 10000;
  bool json = false;
};

std::vector<cosim::FramePair> input_frames(const CosimCliOptions& o,
                                           const cosim::EngineGeometry& g) {
  std::vector<cosim::FramePair> frames;
  if (o.seed) {
    scene::CameraRig rig = scene::make_head_rig();
    // With --camera the scenes are filmed by the simulator's real (distorted) cameras, the raw
    // images the calibration is for.
    if (!o.camera.empty()) rig.real = scene::RealCameras{};
    if (rig.width != g.width || rig.height != g.height)
      throw InputError("the scene camera is " + std::to_string(rig.width) + "x" +
                       std::to_string(rig.height) + ", the engine " + std::to_string(g.width) +
                       "x" + std::to_string(g.height));
    for (int k = 0; k < o.frames; ++k) {
      const std::uint64_t s = *o.seed + static_cast<std::uint64_t>(k);
      const auto pair = scene::render(scene::make_random_scene(s), rig, {}, s);
      frames.push_back({pair.left, pair.right});
    }
    return frames;
  }
  const Plane<std::uint8_t> left = io::read_luma(o.left);
  const Plane<std::uint8_t> right = io::read_luma(o.right);
  for (const auto& [path, img] : {std::pair{&o.left, &left}, std::pair{&o.right, &right}})
    if (img->width() != g.width || img->height() != g.height)
      throw InputError(path->string() + " is " + std::to_string(img->width()) + "x" +
                       std::to_string(img->height()) + ", the engine RTL takes " +
                       std::to_string(g.width) + "x" + std::to_string(g.height));
  for (int k = 0; k < o.frames; ++k) frames.push_back({left, right});
  return frames;
}

int run_cosim(const CosimCliOptions& o) {
  const cosim::EngineGeometry g = cosim::engine_geometry();
  const EngineConfig config = o.config.empty() ? EngineConfig{} : load_engine_config(o.config);
  if (config.window != g.window)
    throw InputError("the engine RTL is built with window " + std::to_string(g.window) + ", " +
                     o.config.string() + " asks for " + std::to_string(config.window));
  if (auto problem = config.params.check(g.width, g.height, g.window)) throw InputError(*problem);
  const std::vector<cosim::FramePair> frames = input_frames(o, g);
  std::optional<CameraRectification> rect;
  if (!o.camera.empty()) rect = load_camera_rectification(o.camera, g.width, g.height);

  cosim::CosimOptions co;
  co.seed = o.seed.value_or(1);
  co.stall_prob = o.stall_prob;
  co.line_blanking = o.line_blanking;
  co.frame_blanking = o.frame_blanking;
  co.reset_at = o.reset_at;
  co.trace_path = o.trace.string();
  co.trace_start = o.trace_start;
  co.trace_cycles = o.trace_cycles;
  cosim::CosimReport report;
  nlohmann::json link_responses;
  int link_refused = 0;
  if (o.link_script.empty()) {
    cosim::EngineCosim sim(co);
    std::vector<cosim::ScheduledWrite> writes = cosim::parameter_writes(config.params);
    if (rect) {
      const auto map = cosim::map_writes(rect->fit.map);
      writes.insert(writes.end(), map.begin(), map.end());
    }
    report = sim.run(frames, writes);
  } else {
    // The frames stream through the simulated board while the host's client applies the
    // script through the firmware; the configuration goes first, as one commit.
    const std::vector<ScriptCommand> script = load_link_script(o.link_script);
    board::BoardOptions bo;
    bo.engine = co;
    board::Board board(bo);
    link::LinkClient client(board);
    if (!o.config.empty()) {
      std::vector<std::pair<std::uint8_t, std::uint8_t>> set;
      for (const auto& w : cosim::parameter_writes(config.params)) set.emplace_back(w.address, w.value);
      client.commit(set);
    }
    if (rect) {  // through the firmware: MAP_WRITEs, the swap, RECT_CTRL.ENABLE committed
      rectification::upload_map(client, rect->fit.map, g.width, g.height);
      rectification::set_rectification(client, true);
    }
    board.start_frames(static_cast<int>(frames.size()),
                       [&frames](int k) { return frames[static_cast<std::size_t>(k)]; });
    BoardScriptHost host(board);
    const ScriptResult r = run_link_script(script, client, host, !o.json);
    link_responses = r.responses;
    link_refused = r.refused;
    report = board.finish_frames();
  }

  const double active = static_cast<double>(g.width) * g.height;
  double cycles_sum = 0;
  for (const auto& f : report.frames) cycles_sum += static_cast<double>(f.cycles());
  const auto decoded = static_cast<double>(report.frames.size());
  const double cycles_per_frame = report.frames.empty() ? 0.0 : cycles_sum / decoded;
  const double fps = report.seconds > 0 ? decoded / report.seconds : 0.0;
  const double speed = report.seconds > 0 ? static_cast<double>(report.cycles) / report.seconds : 0;
  const bool ok = report.ok() && link_refused == 0;

  if (o.json) {
    nlohmann::json per_frame = nlohmann::json::array();
    for (const auto& f : report.frames) {
      nlohmann::json m = nlohmann::json::array();
      for (const auto& p : f.first_mismatches)
        m.push_back({{"x", p.x}, {"y", p.y},
                     {"rtl", {p.rtl.disparity16, p.rtl.reliability, p.rtl.flags}},
                     {"model", {p.model.disparity16, p.model.reliability, p.model.flags}}});
      per_frame.push_back({{"frame_number", f.frame_number}, {"input", f.input_index},
                           {"mismatches", f.mismatches}, {"header_ok", f.header_ok},
                           {"cycles", f.cycles()}, {"first_mismatches", m}});
    }
    nlohmann::json j = {
        {"frames", report.frames.size()},
        {"frames_sent", report.frames_sent},
        {"frames_expected", report.frames_expected},
        {"frames_rejected", report.frames_rejected},
        {"mismatches", report.mismatches()},
        {"cycles_per_frame", cycles_per_frame},
        {"active_pixels", g.width * g.height},
        {"cycles_per_pixel", cycles_per_frame / active},
        {"num_units", g.num_units},
        {"sim_cycles", report.cycles},
        {"sim_seconds", report.seconds},
        {"sim_cycles_per_second", speed},
        {"sim_frames_per_second", fps},
        {"ok", ok},
        {"per_frame", per_frame}};
    if (rect) j["rectification"] = rectification_json(*rect);
    if (!o.link_script.empty()) {
      j["link_responses"] = link_responses;
      j["link_refused"] = link_refused;
    }
    std::printf("%s\n", j.dump().c_str());
  } else {
    if (rect)
      std::printf("cosim: rectified through %s (grid %.3f px from OpenCV's map at most, rows up "
                  "to %d away)\n",
                  o.camera.string().c_str(), rect->fit.max_error_px(), rect->fit.vertical_reach());
    for (const auto& f : report.frames) {
      std::printf("cosim: frame %u (input %d, mode %d): %lld mismatches%s, %llu cycles "
                  "(%.3f per pixel)\n",
                  f.frame_number, f.input_index, f.mode, static_cast<long long>(f.mismatches),
                  f.header_ok ? "" : ", header parameters wrong",
                  static_cast<unsigned long long>(f.cycles()),
                  static_cast<double>(f.cycles()) / active);
      for (const auto& p : f.first_mismatches)
        std::printf("cosim:   (%d, %d): rtl disparity16 %u reliability %u flags 0x%02x, model "
                    "%u %u 0x%02x\n",
                    p.x, p.y, p.rtl.disparity16, p.rtl.reliability, p.rtl.flags,
                    p.model.disparity16, p.model.reliability, p.model.flags);
    }
    if (report.frames_rejected > 0)
      std::printf("cosim: the video decoder rejected %llu frame(s), last: %s\n",
                  static_cast<unsigned long long>(report.frames_rejected),
                  report.last_rejection.c_str());
    std::printf("cosim: %zu of %d expected frames decoded, %lld mismatching pixels; %llu cycles "
                "in %.2f s (%.0f cycles/s, %.2f frames/s)\n",
                report.frames.size(), report.frames_expected,
                static_cast<long long>(report.mismatches()),
                static_cast<unsigned long long>(report.cycles), report.seconds, speed, fps);
    if (!o.trace.empty())
      std::printf("cosim: waveform of cycles %llu..%llu in %s\n",
                  static_cast<unsigned long long>(o.trace_start),
                  static_cast<unsigned long long>(o.trace_start + o.trace_cycles - 1),
                  o.trace.string().c_str());
  }
  return ok ? 0 : 1;
}

}  // namespace

void add_cosim_command(CLI::App& app) {
  auto opts = std::make_shared<CosimCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "cosim", "Run the engine RTL (Verilator) and compare every pixel with the model");
  auto* seed = cmd->add_option("--seed", opts->seed,
                               "Render random scenes SEED, SEED+1, ... as the input frames");
  auto* left = cmd->add_option("LEFT", opts->left, "Left image (the engine's size)");
  auto* right = cmd->add_option("RIGHT", opts->right, "Right image");
  left->needs(right);
  right->needs(left);
  seed->excludes(left);
  cmd->add_option("--frames", opts->frames, "Frames to stream (default 1)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--stall-prob", opts->stall_prob,
                  "Probability that the camera pauses before a pixel")
      ->check(CLI::Range(0.0, 0.99));
  cmd->add_option("--reset-at", opts->reset_at, "Pulse the reset low at this clock cycle")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  cmd->add_option("--line-blanking", opts->line_blanking,
                  "Camera clocks without a pixel between lines (default 8)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--frame-blanking", opts->frame_blanking,
                  "Camera clocks without a pixel between frames (default 64)")
      ->check(CLI::Range(0, 10000000));
  cmd->add_option("--config", opts->config, "JSON file of stereo parameters, written over the bus");
  cmd->add_option("--camera", opts->camera,
                  "camera.yaml with a calibration: its rectification map is written into the "
                  "engine's map RAM and frames are rectified (with --seed the scenes are filmed "
                  "by the simulator's real cameras)");
  cmd->add_option("--trace", opts->trace,
                  "Write an FST waveform (GTKWave opens it); no RAM contents, ~10 kB per cycle");
  cmd->add_option("--trace-start", opts->trace_start, "First cycle in the waveform (default 0)");
  cmd->add_option("--trace-cycles", opts->trace_cycles,
                  "Cycles in the waveform (default 10000)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
  cmd->add_option("--link-script", opts->link_script,
                  "Apply a link script through the firmware while the frames run (see `link`)");
  cmd->add_flag("--json", opts->json, "Print one JSON line");
  cmd->callback([opts] {
    if (!opts->seed && opts->left.empty()) throw CLI::RequiredError("--seed or LEFT RIGHT");
    // Exit status 1: the RTL and the model disagree (or frames are missing).
    if (run_cosim(*opts) != 0) throw CLI::RuntimeError(1);
  });
}

}  // namespace stereowalk::cli
