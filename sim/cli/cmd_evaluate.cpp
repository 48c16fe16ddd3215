// SPDX-License-Identifier: Apache-2.0
// `stereowalk evaluate`: the model and OpenCV's StereoBM / StereoSGBM against ground truth, on
// one pair or on every scene of a data set folder (with the engine's sparsification).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "engine_config.hpp"
#include "stereowalk/eval/metrics.hpp"
#include "stereowalk/eval/opencv_baselines.hpp"
#include "stereowalk/eval/sparsification.hpp"
#include "stereowalk/eval/sparsification_plot.hpp"
#include "stereowalk/eval/stereo_dataset.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/io/io_error.hpp"
#include "stereowalk/io/pfm.hpp"

namespace stereowalk::cli {

namespace {

struct EvaluateOptions {
  std::filesystem::path left, right, truth, mask, config, out, dataset;
  double truth_scale = 1.0;
  bool json = false;
};


nlohmann::json metrics_json(const eval::DisparityMetrics& m) {
  return {{"bad1", m.bad1},         {"bad2", m.bad2},         {"density", m.density},
          {"bad1_all", m.bad1_all}, {"rms_subpixel", m.rms},  {"scored", m.scored},
          {"estimated", m.estimated}};
}

void run_single_pair(const EvaluateOptions& o, const EngineConfig& config) {
  const Plane<std::uint8_t> left = io::read_luma(o.left);
  const Plane<std::uint8_t> right = io::read_luma(o.right);
  const Plane<float> truth = eval::load_truth(o.truth, o.truth_scale);
  Plane<std::uint8_t> mask;
  if (!o.mask.empty()) mask = eval::load_mask(o.mask);
  if (left.width() != right.width() || left.height() != right.height() ||
      truth.width() != left.width() || truth.height() != left.height() ||
      (!mask.empty() && (mask.width() != left.width() || mask.height() != left.height())))
    throw InputError("images, ground truth and mask must all have the same size");
  if (auto problem = config.params.check(left.width(), left.height(), config.window))
    throw InputError(o.left.string() + ": " + *problem);

  const hls::EngineParams& p = config.params;
  const SearchedRange range = searched_range(p);
  const eval::BaselineOptions bo{range.min, kBaselineDisparities, kBaselineBlock};
  const auto model = hls::compute_disparity(left, right, p, config.window);
  const std::pair<const char*, Plane<float>> methods[] = {
      {"model", hls::disparity_to_float(model)},
      {"opencv_stereobm", eval::stereo_bm(left, right, bo)},
      {"opencv_stereosgbm", eval::stereo_sgbm(left, right, bo)}};
  if (!o.out.empty()) {
    io::OutputSet outputs(o.out);
    for (const auto& [name, disparity] : methods)
      outputs.add(std::string(name) + ".pfm", [&](const auto& path) { io::write_pfm(path, disparity); });
    outputs.commit();
  }
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, disparity] : methods) {
    const eval::DisparityMetrics m =
        eval::evaluate_disparity(disparity, truth, mask, static_cast<float>(range.max));
    j[name] = {{"bad1", m.bad1}, {"bad2", m.bad2}, {"density", m.density},
               {"bad1_all", m.bad1_all}, {"rms_subpixel", m.rms}, {"scored", m.scored}};
    if (!o.json)
      std::printf("%-18s bad-1 %6.2f%%  bad-2 %6.2f%%  density %6.2f%%  sub-pixel RMS %.3f px\n",
                  name, 100 * m.bad1, 100 * m.bad2, 100 * m.density, m.rms);
  }
  if (o.json) std::printf("%s\n", j.dump().c_str());
}

// ---- Data set mode ----

const char* const kMethods[] = {"engine", "opencv_stereobm", "opencv_stereosgbm"};
const char* const kMethodNames[] = {"engine", "StereoBM", "StereoSGBM"};

// The engine's extra numbers on one scene or on all of them together.
struct EngineRanking {
  eval::Sparsification sparsification;
  long stereobm_pixels = 0;  // pixels StereoBM estimated (scored ones)
  double taken = 0.0;        // engine pixels taken at StereoBM's density
  double bad1_at_stereobm_density = 0.0;
  bool engine_short = false;  // fewer engine pixels with a disparity than StereoBM's
};

EngineRanking rank_engine(const std::vector<eval::ScoredEstimate>& estimates,
                          long stereobm_pixels) {
  EngineRanking r;
  r.sparsification = eval::sparsify(estimates);
  r.stereobm_pixels = stereobm_pixels;
  const auto available = static_cast<long>(estimates.size());
  r.engine_short = available < stereobm_pixels;
  r.taken = static_cast<double>(std::min(available, stereobm_pixels));
  r.bad1_at_stereobm_density = eval::rank_by_confidence(estimates).bad_rate_of_top(r.taken);
  return r;
}

nlohmann::json engine_json(const eval::DisparityMetrics& m, const EngineRanking& r) {
  nlohmann::json j = metrics_json(m);
  const eval::Sparsification& s = r.sparsification;
  j["sparsification"] = {{"pixels", s.pixels},     {"fraction", s.fraction},
                         {"curve", s.curve},       {"oracle", s.oracle},
                         {"area", s.area},         {"oracle_area", s.oracle_area},
                         {"ratio", s.ratio()}};
  j["at_stereobm_density"] = {{"stereobm_pixels", r.stereobm_pixels},
                              {"pixels", static_cast<long>(r.taken)},
                              {"bad1", r.bad1_at_stereobm_density},
                              {"engine_short", r.engine_short}};
  return j;
}

// StereoBM's point: its bad-1 where the engine keeps as many pixels as StereoBM estimated.
eval::SparsificationPanel panel(const std::string& title, const EngineRanking& r,
                                const eval::DisparityMetrics& stereobm) {
  const eval::Sparsification& s = r.sparsification;
  return {title, s.fraction, s.curve, s.oracle,
          s.pixels > 0 ? static_cast<double>(r.stereobm_pixels) / static_cast<double>(s.pixels)
                       : std::numeric_limits<double>::quiet_NaN(),
          stereobm.bad1};
}

struct SceneResult {
  std::string name;
  int width = 0, height = 0;
  eval::DisparityMetrics metrics[3];
  EngineRanking engine;
};

std::string percent(double v, int decimals = 2) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f%%", decimals, 100.0 * v);
  return b;
}

void print_row(const std::string& scene, int method, const eval::DisparityMetrics& m,
               const EngineRanking* r) {
  std::printf("%-12s %-11s %7s %7s %7s %7.3f", scene.c_str(), kMethodNames[method],
              percent(m.bad1).c_str(), percent(m.bad2).c_str(), percent(m.density, 1).c_str(),
              m.rms);
  if (r != nullptr) {
    const eval::Sparsification& s = r->sparsification;
    std::printf("  %7s %7s %6.2f  %7s%s", percent(s.area).c_str(), percent(s.oracle_area).c_str(),
                s.ratio(), percent(r->bad1_at_stereobm_density).c_str(),
                r->engine_short ? "*" : "");
  }
  std::printf("\n");
}

void run_dataset(const EvaluateOptions& o, const EngineConfig& config) {
  const std::vector<eval::StereoSceneFiles> files = eval::read_stereo_dataset(o.dataset);
  // Every file is read and checked before anything is computed or written.
  std::vector<eval::StereoScene> scenes;
  for (const auto& f : files) {
    scenes.push_back(eval::load_stereo_scene(f));
    const auto& left = scenes.back().left;
    if (auto problem = config.params.check(left.width(), left.height(), config.window))
      throw InputError(f.left.string() + ": " + *problem);
  }

  const hls::EngineParams& p = config.params;
  const SearchedRange range = searched_range(p);
  const auto max_truth = static_cast<float>(range.max);
  const eval::BaselineOptions bo{range.min, kBaselineDisparities, kBaselineBlock};

  std::unique_ptr<io::OutputSet> outputs;
  if (!o.out.empty()) outputs = std::make_unique<io::OutputSet>(o.out);
  std::vector<SceneResult> results;
  std::vector<eval::DisparityMetrics> per_method[3];
  std::vector<eval::ScoredEstimate> all_estimates;
  std::vector<eval::SparsificationPanel> panels;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const eval::StereoScene& s = scenes[i];
    const hls::DisparityFrame frame = hls::compute_disparity(s.left, s.right, p, config.window);
    const Plane<float> disparity[3] = {hls::disparity_to_float(frame),
                                       eval::stereo_bm(s.left, s.right, bo),
                                       eval::stereo_sgbm(s.left, s.right, bo)};
    SceneResult r;
    r.name = files[i].name;
    r.width = s.left.width();
    r.height = s.left.height();
    for (int m = 0; m < 3; ++m) {
      r.metrics[m] = eval::evaluate_disparity(disparity[m], s.truth, s.mask, max_truth);
      per_method[m].push_back(r.metrics[m]);
    }
    const std::vector<eval::ScoredEstimate> estimates =
        eval::engine_estimates(frame, s.truth, s.mask, max_truth);
    r.engine = rank_engine(estimates, r.metrics[1].estimated);
    all_estimates.insert(all_estimates.end(), estimates.begin(), estimates.end());
    panels.push_back(panel(r.name, r.engine, r.metrics[1]));
    if (outputs) {
      for (int m = 0; m < 3; ++m)
        outputs->add(r.name + "/" + kMethods[m] + ".pfm",
                     [&](const auto& path) { io::write_pfm(path, disparity[m]); });
      const Plane<io::Rgb> colour =
          io::colorize_disparity(disparity[0], static_cast<float>(range.max));
      outputs->add(r.name + "/engine.png", [&](const auto& path) { io::write_png(path, colour); });
    }
    results.push_back(std::move(r));
  }

  eval::DisparityMetrics total[3];
  for (int m = 0; m < 3; ++m) total[m] = eval::pool(per_method[m]);
  const EngineRanking total_engine = rank_engine(all_estimates, total[1].estimated);
  panels.push_back(panel("TOTAL", total_engine, total[1]));

  nlohmann::json j;
  j["dataset"] = o.dataset.string();
  j["config"] = o.config.empty() ? "register defaults" : o.config.string();
  j["window"] = config.window;
  j["searched_range"] = {range.min, range.max};
  j["baselines"] = {{"min_disparity", bo.min_disparity},
                    {"num_disparities", bo.num_disparities},
                    {"block_size", bo.block_size}};
  j["scenes"] = nlohmann::json::array();
  for (const SceneResult& r : results) {
    nlohmann::json s = {{"name", r.name}, {"width", r.width}, {"height", r.height}};
    s["engine"] = engine_json(r.metrics[0], r.engine);
    s["opencv_stereobm"] = metrics_json(r.metrics[1]);
    s["opencv_stereosgbm"] = metrics_json(r.metrics[2]);
    j["scenes"].push_back(s);
  }
  j["total"] = {{"engine", engine_json(total[0], total_engine)},
                {"opencv_stereobm", metrics_json(total[1])},
                {"opencv_stereosgbm", metrics_json(total[2])}};
  const std::string text = j.dump();

  if (outputs) {
    const std::string title = "sparsification of " + o.dataset.filename().string() +
                              ": bad-1 among the engine's most confident pixels";
    outputs->add("sparsification.png", [&](const auto& path) {
      eval::write_sparsification_png(path, title, panels,
                                     "StereoBM's bad-1 at its density (x: its pixel count / "
                                     "the engine's)");
    });
    outputs->add("evaluate.json", [&](const auto& path) {
      std::ofstream out(path);
      out << text << "\n";
      if (!out) throw io::IoError(path, "write failed");
    });
    outputs->commit();
  }

  if (o.json) {
    std::printf("%s\n", text.c_str());
    return;
  }
  std::printf("evaluate: %s, %zu scenes; engine window %d, disparities %d..%d (true disparities "
              "up to %d px scored); StereoBM and StereoSGBM: block %d, %d disparities from %d\n",
              o.dataset.string().c_str(), results.size(), config.window, range.min, range.max,
              range.max, bo.block_size, bo.num_disparities, bo.min_disparity);
  std::printf("%-12s %-11s %7s %7s %7s %7s  %7s %7s %6s  %7s\n", "scene", "method", "bad-1",
              "bad-2", "density", "RMS px", "spars.", "oracle", "ratio", "@BM den");
  bool any_short = total_engine.engine_short;
  for (const SceneResult& r : results) {
    for (int m = 0; m < 3; ++m)
      print_row(m == 0 ? r.name : "", m, r.metrics[m], m == 0 ? &r.engine : nullptr);
    any_short = any_short || r.engine.engine_short;
  }
  for (int m = 0; m < 3; ++m)
    print_row(m == 0 ? "TOTAL" : "", m, total[m], m == 0 ? &total_engine : nullptr);
  std::printf("spars.: the engine's sparsification area (mean bad-1 among its top 5%%, 10%%, "
              "..., 100%% by confidence);\noracle: the same, ranked by true error; ratio: "
              "spars. / oracle;\n@BM den: the engine's bad-1 among as many of its most "
              "confident pixels as StereoBM estimated\n");
  if (any_short)
    std::printf("* the engine has fewer pixels with a disparity than StereoBM estimated: all of "
                "them are taken\n");
  if (outputs)
    std::printf("evaluate: wrote sparsification.png, evaluate.json and SCENE/{engine.pfm, "
                "engine.png, opencv_stereobm.pfm, opencv_stereosgbm.pfm} to %s\n",
                o.out.string().c_str());
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto opts = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Score the model, OpenCV StereoBM and StereoSGBM against ground truth: one pair "
      "(LEFT RIGHT --truth), or every scene of a data set folder (--dataset)");
  CLI::Option* left = cmd->add_option("LEFT", opts->left, "Left image");
  CLI::Option* right = cmd->add_option("RIGHT", opts->right, "Right image");
  CLI::Option* truth = cmd->add_option(
      "--truth", opts->truth, "Ground-truth disparity: PFM, or PGM/PNG with --truth-scale");
  CLI::Option* scale =
      cmd->add_option("--truth-scale", opts->truth_scale,
                      "Divide PGM/PNG ground truth by this (0 = unknown)")
          ->check(CLI::PositiveNumber);
  CLI::Option* mask = cmd->add_option(
      "--mask", opts->mask, "Score only pixels where this image is nonzero (nonocc.png)");
  cmd->add_option("--dataset", opts->dataset,
                  "A folder of scenes (SCENE/left, right, gt, nonocc) with a dataset.yaml: "
                  "every scene, a total, and the engine's sparsification");
  cmd->add_option("--config", opts->config, "JSON file of stereo parameters");
  cmd->add_option("--out", opts->out,
                  "Also write each method's disparity as METHOD.pfm here (--dataset: "
                  "SCENE/METHOD.pfm, SCENE/engine.png, sparsification.png, evaluate.json)");
  cmd->add_flag("--json", opts->json, "Print one JSON line");
  cmd->callback([=] {
    if (!opts->dataset.empty()) {
      for (const CLI::Option* single : {left, right, truth, scale, mask})
        if (single->count() > 0)
          throw InputError("--dataset reads each scene's images, truth and mask from its folder: "
                           "no " + single->get_name() + " with it");
    } else if (left->count() == 0 || right->count() == 0 || truth->count() == 0) {
      throw InputError("evaluate needs LEFT RIGHT --truth FILE, or --dataset DIR");
    }
    const EngineConfig config =
        opts->config.empty() ? EngineConfig{} : load_engine_config(opts->config);
    if (opts->dataset.empty())
      run_single_pair(*opts, config);
    else
      run_dataset(*opts, config);
  });
}

}  // namespace stereowalk::cli
