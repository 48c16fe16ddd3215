// SPDX-License-Identifier: Apache-2.0
// `stereowalk match`: run the stereo engine on an image pair and write its outputs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "camera_option.hpp"
#include "commands.hpp"
#include "engine_config.hpp"
#ifdef STEREOWALK_HAS_RTL
#include "stereowalk/cosim/engine_cosim.hpp"
#endif
#include "stereowalk/eval/metrics.hpp"
#include "stereowalk/eval/opencv_baselines.hpp"
#include "stereowalk/hls/rectify.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/io/pfm.hpp"

namespace stereowalk::cli {

namespace {

struct MatchOptions {
  std::filesystem::path left, right, out, config, ground_truth, camera;
  int min_reliability = -1;
  int repeat = 1;
  int threads = 0;
  std::string engine = "model";
  bool json = false;
};

// One frame through the Verilated engine RTL (parameters, and the rectification map if any,
// written over its bus), as decoded from its video stream. Its own check against the model
// must pass.
hls::DisparityFrame run_rtl(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                            const EngineConfig& config, const hls::StereoRectifyMap* map) {
#ifndef STEREOWALK_HAS_RTL
  (void)left;
  (void)right;
  (void)config;
  (void)map;
  throw InputError("--engine rtl: this build has no RTL (configured with -DSTEREOWALK_RTL=OFF)");
#else
  const cosim::EngineGeometry g = cosim::engine_geometry();
  if (left.width() != g.width || left.height() != g.height)
    throw InputError("--engine rtl: the engine RTL is built for " + std::to_string(g.width) + "x" +
                     std::to_string(g.height) + " images, these are " +
                     std::to_string(left.width()) + "x" + std::to_string(left.height()) +
                     " (--engine model takes any size)");
  if (config.window != g.window)
    throw InputError("--engine rtl: the engine RTL is built with window " +
                     std::to_string(g.window) + ", the configuration asks for " +
                     std::to_string(config.window));
  cosim::EngineCosim sim(cosim::CosimOptions{});
  std::vector<cosim::ScheduledWrite> writes = cosim::parameter_writes(config.params);
  if (map) {
    const auto rect = cosim::map_writes(*map);
    writes.insert(writes.end(), rect.begin(), rect.end());
  }
  const cosim::CosimReport report = sim.run({{left, right}}, writes);
  if (!report.ok() || report.frames.size() != 1)
    throw std::runtime_error("the engine RTL's frame differs from the model (" +
                             std::to_string(report.mismatches()) + " pixels; run stereowalk "
                             "cosim on these images for details)");
  return report.frames.front().frame.disparity;
#endif
}

template <typename F>
double median_ms(int repeat, F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

void run_match(const MatchOptions& o) {
  // Everything is read and checked before anything is written.
  const EngineConfig config = o.config.empty() ? EngineConfig{} : load_engine_config(o.config);
  const Plane<std::uint8_t> left = io::read_luma(o.left);
  const Plane<std::uint8_t> right = io::read_luma(o.right);
  if (left.width() != right.width() || left.height() != right.height())
    throw InputError("images differ in size: " + o.left.string() + " is " +
                     std::to_string(left.width()) + "x" + std::to_string(left.height()) + ", " +
                     o.right.string() + " is " + std::to_string(right.width()) + "x" +
                     std::to_string(right.height()));
  if (auto problem = config.params.check(left.width(), left.height(), config.window))
    throw InputError(o.left.string() + ": " + *problem);
  std::optional<CameraRectification> rect;
  if (!o.camera.empty()) rect = load_camera_rectification(o.camera, left.width(), left.height());
  std::optional<Plane<float>> truth;
  if (!o.ground_truth.empty()) {
    truth = io::read_pfm(o.ground_truth);
    if (truth->width() != left.width() || truth->height() != left.height())
      throw InputError(o.ground_truth.string() + ": ground truth size differs from the images");
  }

  // With --camera the engine rectifies first (the model: hls::rectify, the RTL's stage; the
  // RTL: its rectifier, the map written over the bus), and is timed with it.
  hls::DisparityFrame frame;
  Plane<std::uint8_t> rect_left, rect_right;
  const double compute_ms = median_ms(o.repeat, [&] {
    if (o.engine == "rtl") {
      frame = run_rtl(left, right, config, rect ? &rect->fit.map : nullptr);
      return;
    }
    if (rect) {
      rect_left = hls::rectify(left, rect->fit.map.left);
      rect_right = hls::rectify(right, rect->fit.map.right);
    }
    frame = hls::compute_disparity(rect ? rect_left : left, rect ? rect_right : right,
                                   config.params, config.window, o.threads);
  });
  if (rect && o.engine == "rtl") {  // the images the RTL matched, for the outputs
    rect_left = hls::rectify(left, rect->fit.map.left);
    rect_right = hls::rectify(right, rect->fit.map.right);
  }
  // What the matcher saw: the overview shows it.
  const Plane<std::uint8_t>& seen = rect ? rect_left : left;
  std::optional<double> stereobm_ms;
  if (o.repeat > 1) {
    // OpenCV's StereoBM on the same images from the same first disparity, same number of runs.
    const SearchedRange range = searched_range(config.params);
    eval::StereoBmRunner bm(left.width(), left.height(),
                            {range.min, kBaselineDisparities, kBaselineBlock});
    stereobm_ms = median_ms(o.repeat, [&] { bm.compute(left, right); });
  }

  const Plane<float> disparity = hls::disparity_to_float(frame, o.min_reliability);
  long valid = 0;
  for (int y = 0; y < disparity.height(); ++y)
    for (int x = 0; x < disparity.width(); ++x) valid += std::isfinite(disparity.at(x, y));
  const double valid_fraction = double(valid) / double(disparity.size());
  // How many pixels carry each flag: why pixels were rejected.
  const std::pair<const char*, std::uint8_t> flag_names[] = {
      {"valid", hls::kFlagValid},           {"lr_mismatch", hls::kFlagLrMismatch},
      {"ambiguous", hls::kFlagAmbiguous},   {"border", hls::kFlagBorder},
      {"range_edge", hls::kFlagRangeEdge},  {"truncated", hls::kFlagTruncated}};
  nlohmann::json flag_counts = nlohmann::json::object();
  for (const auto& [name, bit] : flag_names) {
    long n = 0;
    for (int y = 0; y < frame.flags.height(); ++y)
      for (int x = 0; x < frame.flags.width(); ++x) n += (frame.flags.at(x, y) & bit) != 0;
    flag_counts[name] = n;
  }

  // Side by side for a quick look: left image, false-colour disparity, reliability.
  // Colours span the disparities present (up to the 99.5th percentile, so that a few outliers
  // do not compress the scale), so a near scene does not look uniformly blue.
  std::vector<float> finite;
  for (int y = 0; y < disparity.height(); ++y)
    for (int x = 0; x < disparity.width(); ++x)
      if (std::isfinite(disparity.at(x, y))) finite.push_back(disparity.at(x, y));
  float max_disparity = 1.0f;
  if (!finite.empty()) {
    const auto k = finite.begin() + static_cast<std::ptrdiff_t>(finite.size() * 995 / 1000);
    std::nth_element(finite.begin(), k, finite.end());
    max_disparity = std::max(max_disparity, *k);
  }
  const Plane<io::Rgb> colour = io::colorize_disparity(disparity, max_disparity);
  Plane<io::Rgb> overview(3 * left.width(), left.height());
  for (int y = 0; y < left.height(); ++y)
    for (int x = 0; x < left.width(); ++x) {
      const std::uint8_t l = seen.at(x, y), r = frame.reliability.at(x, y);
      overview.at(x, y) = {l, l, l};
      overview.at(x + left.width(), y) = colour.at(x, y);
      overview.at(x + 2 * left.width(), y) = {r, r, r};
    }

  io::OutputSet outputs(o.out);
  outputs.add("disparity.pfm", [&](const auto& p) { io::write_pfm(p, disparity); });
  outputs.add("disparity.png", [&](const auto& p) { io::write_png(p, colour); });
  outputs.add("overview.png", [&](const auto& p) { io::write_png(p, overview); });
  outputs.add("reliability.png", [&](const auto& p) { io::write_png(p, frame.reliability); });
  outputs.add("flags.png", [&](const auto& p) { io::write_png(p, frame.flags); });
  if (rect) {
    outputs.add("rectified_left.png", [&](const auto& p) { io::write_png(p, rect_left); });
    outputs.add("rectified_right.png", [&](const auto& p) { io::write_png(p, rect_right); });
  }
  outputs.commit();

  std::optional<eval::DisparityMetrics> m;
  if (truth)
    m = eval::evaluate_disparity(disparity, *truth, {},
                                 static_cast<float>(searched_range(config.params).max));

  if (o.json) {
    nlohmann::json j = {{"width", left.width()},
                        {"height", left.height()},
                        {"window", config.window},
                        {"engine", o.engine},
                        {"disp_min", config.params.disp_min},
                        {"disp_max", config.params.disp_max},
                        {"valid_fraction", valid_fraction},
                        {"compute_ms", compute_ms},
                        {"repeat", o.repeat},
                        {"flag_counts", flag_counts},
                        {"out", o.out.string()}};
    if (stereobm_ms) {
      j["opencv_stereobm_ms"] = *stereobm_ms;
      j["speed_ratio_vs_stereobm"] = *stereobm_ms / compute_ms;
    }
    if (rect) j["rectification"] = rectification_json(*rect);
    if (m) j["ground_truth"] = {{"bad1", m->bad1}, {"bad2", m->bad2}, {"density", m->density},
                                {"rms_subpixel", m->rms}};
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("match: %s engine, %dx%d, window %d, disparities %d..%d: %.1f%% valid, %.2f ms "
              "per frame (median of %d)\n",
              o.engine.c_str(), left.width(), left.height(), config.window, config.params.disp_min,
              config.params.disp_max, 100.0 * valid_fraction, compute_ms, o.repeat);
  if (stereobm_ms)
    std::printf("match: OpenCV StereoBM on the same images: %.2f ms per frame (model is %.2fx "
                "its speed)\n",
                *stereobm_ms, *stereobm_ms / compute_ms);
  if (rect)
    std::printf("match: rectified through %s's calibration: the engine's grid is %.3f px from "
                "OpenCV's map at most, rows up to %d away (the band reaches %d)\n",
                o.camera.string().c_str(), rect->fit.max_error_px(), rect->fit.vertical_reach(),
                hls::rect_band_reach(hls::kRectDefaultBandRows));
  if (m)
    std::printf("match: against %s: bad-1 %.2f%%, bad-2 %.2f%%, density %.1f%%, sub-pixel RMS "
                "%.3f px\n",
                o.ground_truth.string().c_str(), 100 * m->bad1, 100 * m->bad2, 100 * m->density,
                m->rms);
  std::printf("match: wrote disparity.pfm, disparity.png, reliability.png, flags.png, "
              "overview.png%s to %s\n",
              rect ? ", rectified_left.png, rectified_right.png" : "", o.out.string().c_str());
}

}  // namespace

void add_match_command(CLI::App& app) {
  auto opts = std::make_shared<MatchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "match", "Run the stereo engine (bit-accurate model, or its RTL in Verilator) on a pair");
  cmd->add_option("LEFT", opts->left, "Left image (PNG, PGM, PPM or JPEG; colour becomes luma)")
      ->required();
  cmd->add_option("RIGHT", opts->right, "Right image, same size")->required();
  cmd->add_option("--out", opts->out, "Output directory")->required();
  cmd->add_option("--config", opts->config,
                  "JSON file of stereo parameters (register names in lower case, and window)");
  cmd->add_option("--min-reliability", opts->min_reliability,
                  "Keep every computed pixel with at least this reliability (0 keeps all); "
                  "default: pixels flagged valid")
      ->check(CLI::Range(0, 255));
  cmd->add_option("--repeat", opts->repeat,
                  "Run the compute N times and report the median; N > 1 also times OpenCV "
                  "StereoBM on the same images")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--engine", opts->engine,
                  "model (default): the C++ model; rtl: the Verilated RTL, same outputs (the "
                  "engine's image size only, slower)")
      ->check(CLI::IsMember({"model", "rtl"}));
  cmd->add_option("--threads", opts->threads, "Threads (0 = all cores)")->check(CLI::Range(0, 256));
  cmd->add_option("--ground-truth", opts->ground_truth,
                  "Ground-truth disparity PFM: also print bad-1, bad-2, density, sub-pixel RMS");
  cmd->add_option("--camera", opts->camera,
                  "camera.yaml with a calibration (stereowalk calibrate): the images are raw, "
                  "the engine rectifies them first (its grid and bilinear stage); without it "
                  "they must be rectified already");
  cmd->add_flag("--json", opts->json, "Print one JSON line instead of text");
  cmd->callback([opts] { run_match(*opts); });
}

}  // namespace stereowalk::cli
