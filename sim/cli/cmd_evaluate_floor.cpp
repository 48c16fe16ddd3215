// SPDX-License-Identifier: Apache-2.0
// `stereowalk evaluate-floor`: the floor extraction against ground truth over random scenes with
// miscalibrated joint sensors, as the paper's figure 7 (histograms of floor pixels' distance
// from the plane by range), beside the kinematics-only plane.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "stereowalk/eval/floor_evaluation.hpp"
#include "stereowalk/eval/histogram_plot.hpp"
#include "stereowalk/io/atomic_file.hpp"
#include "stereowalk/io/io_error.hpp"

namespace stereowalk::cli {

namespace {

struct EvaluateFloorOptions {
  int scenes = 20;
  std::uint64_t seed = 1;
  double calibration_error_deg = 2.0;
  int steps = 3;
  std::filesystem::path out;
  bool json = false;
};

double median_abs(std::vector<double> v) {
  if (v.empty()) return 0.0;
  for (double& x : v) x = std::abs(x);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void run_evaluate_floor(const EvaluateFloorOptions& o) {
  eval::FloorEvaluationOptions eo;
  eo.scenes = o.scenes;
  eo.seed = o.seed;
  eo.calibration_error_rad = o.calibration_error_deg * std::numbers::pi / 180.0;
  eo.steps = o.steps;
  const eval::FloorEvaluation e = eval::evaluate_floor(eo);

  // Plane errors: worst and mean over the scenes, extracted and kinematics-only.
  struct Summary {
    double worst_normal = 0, mean_normal = 0, worst_height = 0, mean_height = 0;
  } ex, kin;
  int extracted_scenes = 0;
  for (const auto& s : e.scenes) {
    for (auto [sum, err] : {std::pair{&ex, s.extracted}, std::pair{&kin, s.kinematics}}) {
      sum->worst_normal = std::max(sum->worst_normal, err.normal_deg);
      sum->mean_normal += err.normal_deg / static_cast<double>(e.scenes.size());
      sum->worst_height = std::max(sum->worst_height, std::abs(err.height_mm));
      sum->mean_height += std::abs(err.height_mm) / static_cast<double>(e.scenes.size());
    }
    extracted_scenes += s.source == "extracted";
  }

  nlohmann::json j = {{"scenes", o.scenes},
                      {"seed", o.seed},
                      {"calibration_error_deg", o.calibration_error_deg},
                      {"extracted_scenes", extracted_scenes}};
  const auto plane_json = [](const Summary& s) {
    return nlohmann::json{{"worst_normal_deg", s.worst_normal}, {"mean_normal_deg", s.mean_normal},
                          {"worst_height_mm", s.worst_height}, {"mean_height_mm", s.mean_height}};
  };
  j["extracted"] = plane_json(ex);
  j["kinematics"] = plane_json(kin);
  nlohmann::json bands = nlohmann::json::array();
  for (std::size_t b = 0; b < eval::kFloorBands.size(); ++b)
    bands.push_back({{"range", eval::kFloorBands[b].name},
                     {"limit_mm", eval::kFloorBands[b].limit * 1000},
                     {"pixels", e.extracted[b].size()},
                     {"within_extracted", e.within(b, true)},
                     {"within_kinematics", e.within(b, false)},
                     {"median_abs_mm_extracted", median_abs(e.extracted[b]) * 1000},
                     {"median_abs_mm_kinematics", median_abs(e.kinematics[b]) * 1000}});
  j["bands"] = bands;

  if (!o.out.empty()) {
    std::vector<eval::HistogramPanel> panels;
    for (std::size_t b = 0; b < 3; ++b) {  // the paper's three ranges
      eval::HistogramPanel p;
      p.title = std::string("floor pixels at ") + eval::kFloorBands[b].name;
      p.lo = -0.05;
      p.hi = 0.05;
      p.bins = 50;
      p.tick = 0.01;
      p.series = {{"extracted plane", e.extracted[b], 60, 110, 200},
                  {"kinematics only", e.kinematics[b], 220, 60, 40}};
      panels.push_back(std::move(p));
    }
    io::OutputSet outputs(o.out);
    outputs.add("floor_histograms.png",
                [&](const auto& path) { eval::write_histogram_png(path, panels); });
    outputs.add("floor_evaluation.json", [&](const auto& path) {
      nlohmann::json full = j;
      nlohmann::json per_scene = nlohmann::json::array();
      for (const auto& s : e.scenes)
        per_scene.push_back({{"source", s.source},
                             {"note", s.note},
                             {"points", s.points},
                             {"inlier_fraction", s.inlier_fraction},
                             {"extracted_normal_deg", s.extracted.normal_deg},
                             {"extracted_height_mm", s.extracted.height_mm},
                             {"kinematics_normal_deg", s.kinematics.normal_deg},
                             {"kinematics_height_mm", s.kinematics.height_mm}});
      full["per_scene"] = per_scene;
      std::FILE* f = std::fopen(path.c_str(), "w");
      if (f == nullptr) throw io::IoError(path, "cannot open for writing");
      const std::string text = full.dump(2) + "\n";
      const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
      if (std::fclose(f) != 0 || !ok) throw io::IoError(path, "write failed");
    });
    outputs.commit();
  }

  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("evaluate-floor: %d random scenes, joint sensors off by +-%.1f deg, seed %llu\n",
              o.scenes, o.calibration_error_deg, static_cast<unsigned long long>(o.seed));
  std::printf("  the Hough plane was the floor in %d of %d frames (the others: the prior, refined on "
              "the points where that explains more of them)\n",
              extracted_scenes, o.scenes);
  std::printf("  %-16s %16s %16s %16s %16s\n", "plane", "normal worst", "normal mean",
              "height worst", "height mean");
  for (auto [name, s] : {std::pair{"extracted", ex}, std::pair{"kinematics only", kin}})
    std::printf("  %-16s %12.3f deg %12.3f deg %13.1f mm %13.1f mm\n", name, s.worst_normal,
                s.mean_normal, s.worst_height, s.mean_height);
  std::printf("  %-10s %9s %10s %22s %22s\n", "range", "pixels", "limit", "within: extracted",
              "within: kinematics");
  for (std::size_t b = 0; b < eval::kFloorBands.size(); ++b)
    std::printf("  %-10s %9zu %7.0f mm %21.2f%% %21.2f%%\n", eval::kFloorBands[b].name,
                e.extracted[b].size(), eval::kFloorBands[b].limit * 1000,
                100 * e.within(b, true), 100 * e.within(b, false));
  if (!o.out.empty())
    std::printf("  wrote floor_histograms.png and floor_evaluation.json to %s\n",
                o.out.string().c_str());
}

}  // namespace

void add_evaluate_floor_command(CLI::App& app) {
  auto opts = std::make_shared<EvaluateFloorOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate-floor",
      "Floor extraction against ground truth over random scenes (the paper's figure 7)");
  cmd->add_option("--scenes", opts->scenes, "Random scenes, one frame each")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--seed", opts->seed, "Seed of the scenes and the robot");
  cmd->add_option("--calibration-error", opts->calibration_error_deg,
                  "Each joint sensor's offset, +- degrees")
      ->check(CLI::Range(0.0, 20.0));
  cmd->add_option("--steps", opts->steps, "Steps the robot walks before each frame")
      ->check(CLI::Range(0, 20));
  cmd->add_option("--out", opts->out,
                  "Write floor_histograms.png (figure 7) and floor_evaluation.json here");
  cmd->add_flag("--json", opts->json, "Print one JSON line");
  cmd->callback([opts] { run_evaluate_floor(*opts); });
}

}  // namespace stereowalk::cli
