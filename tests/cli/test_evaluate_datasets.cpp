// SPDX-License-Identifier: Apache-2.0
// `stereowalk evaluate --dataset` on both real data sets in tests/data (slow: every scene through
// the engine, StereoBM and StereoSGBM), with the register defaults. Checks that every number in
// evaluate.json is eval::evaluate_disparity on the files it wrote, then the engine's goals against
// StereoBM: on every scene bad-1 no higher at a density at most 0.02 lower, and a lower bad-1 at
// StereoBM's density; over the 16 scenes pooled, bad-1 at most 0.75 times StereoBM's at no lower
// density. Prints the table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../common/run_command.hpp"
#include "engine_config.hpp"
#include "stereowalk/eval/metrics.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/io/pfm.hpp"

namespace fs = std::filesystem;

namespace {

namespace eval = stereowalk::eval;
namespace io = stereowalk::io;
using stereowalk::Plane;

// The scales as the data's READMEs give them (not read from dataset.yaml: that is under test).
double truth_scale(const std::string& set, const std::string& scene) {
  if (set == "middlebury-2005-2006") return 3.0;
  if (scene == "tsukuba") return 16.0;
  if (scene == "venus") return 8.0;
  return 4.0;
}

void check_metrics(const nlohmann::json& j, const eval::DisparityMetrics& m,
                   const std::string& what) {
  EXPECT_EQ(j["scored"].get<long>(), m.scored) << what;
  EXPECT_EQ(j["estimated"].get<long>(), m.estimated) << what;
  EXPECT_DOUBLE_EQ(j["bad1"].get<double>(), m.bad1) << what;
  EXPECT_DOUBLE_EQ(j["bad2"].get<double>(), m.bad2) << what;
  EXPECT_DOUBLE_EQ(j["density"].get<double>(), m.density) << what;
  EXPECT_DOUBLE_EQ(j["bad1_all"].get<double>(), m.bad1_all) << what;
  EXPECT_NEAR(j["rms_subpixel"].get<double>(), m.rms, 1e-12) << what;
  EXPECT_GT(m.density, 0.0) << what;
  EXPECT_LE(m.density, 1.0) << what;
}

// The goals' inputs of one scene, read from evaluate.json.
struct SceneFigures {
  std::string name;
  double bad1 = 0, density = 0, bm_bad1 = 0, bm_density = 0, bad1_at_bm_density = 0;
  long scored = 0, estimated = 0, bm_scored = 0, bm_estimated = 0;
};

SceneFigures figures(const std::string& set, const nlohmann::json& s) {
  const auto& e = s["engine"];
  const auto& bm = s["opencv_stereobm"];
  return {set + "/" + s["name"].get<std::string>(), e["bad1"].get<double>(),
          e["density"].get<double>(), bm["bad1"].get<double>(), bm["density"].get<double>(),
          e["at_stereobm_density"]["bad1"].get<double>(), e["scored"].get<long>(),
          e["estimated"].get<long>(), bm["scored"].get<long>(), bm["estimated"].get<long>()};
}

void print_table(const std::vector<SceneFigures>& rows) {
  std::printf("%-32s %8s %8s | %8s %8s | %s\n", "scene", "bad-1", "density", "BM bad-1",
              "BM dens.", "bad-1 at BM density");
  for (const SceneFigures& r : rows)
    std::printf("%-32s %7.2f%% %7.1f%% | %7.2f%% %7.1f%% | %7.2f%%\n", r.name.c_str(),
                100 * r.bad1, 100 * r.density, 100 * r.bm_bad1, 100 * r.bm_density,
                100 * r.bad1_at_bm_density);
}

// Per scene: bad-1 <= StereoBM's at a density >= StereoBM's - 0.02, and bad-1 at StereoBM's
// density < StereoBM's bad-1.
void expect_scene_goals(const SceneFigures& r) {
  EXPECT_LE(r.bad1, r.bm_bad1) << r.name << ": bad-1 above StereoBM's";
  EXPECT_GE(r.density, r.bm_density - 0.02)
      << r.name << ": density more than 0.02 below StereoBM's";
  EXPECT_LT(r.bad1_at_bm_density, r.bm_bad1) << r.name << ": at StereoBM's density";
}

// `evaluate --dataset` on one set, every number checked against the files it wrote; the scenes'
// figures.
std::vector<SceneFigures> evaluate_set(const std::string& set) {
  std::vector<SceneFigures> rows;
  const fs::path data = fs::path(STEREOWALK_TEST_DATA) / set;
  const fs::path out = fs::temp_directory_path() / ("stereowalk_evaluate_" + set);
  fs::remove_all(out);
  const stereowalk::test::CmdResult r = stereowalk::test::run_command(
      std::string(STEREOWALK_BIN) + " evaluate --dataset " + data.string() + " --out " +
      out.string());
  std::cout << r.out;
  EXPECT_EQ(r.status, 0) << r.out;
  if (r.status != 0) return rows;
  std::ifstream in(out / "evaluate.json");
  const nlohmann::json j = nlohmann::json::parse(in);

  std::vector<std::string> folders;
  for (const auto& e : fs::directory_iterator(data))
    if (e.is_directory()) folders.push_back(e.path().filename().string());
  std::sort(folders.begin(), folders.end());
  std::vector<std::string> names;
  for (const auto& s : j["scenes"]) names.push_back(s["name"]);
  EXPECT_EQ(names, folders) << "every scene, sorted by name";

  const float max_truth = static_cast<float>(
      stereowalk::cli::searched_range(stereowalk::hls::EngineParams::defaults()).max);
  const char* methods[] = {"engine", "opencv_stereobm", "opencv_stereosgbm"};
  std::vector<eval::DisparityMetrics> per_method[3];
  for (const auto& s : j["scenes"]) {
    const std::string name = s["name"];
    const fs::path dir = data / name;
    const fs::path gt_path = fs::exists(dir / "gt.png") ? dir / "gt.png" : dir / "gt.pgm";
    const Plane<std::uint16_t> raw = io::read_gray16(gt_path);
    Plane<float> truth(raw.width(), raw.height(), std::numeric_limits<float>::infinity());
    const double scale = truth_scale(set, name);
    for (int y = 0; y < raw.height(); ++y)
      for (int x = 0; x < raw.width(); ++x)
        if (raw.at(x, y) != 0) truth.at(x, y) = static_cast<float>(raw.at(x, y) / scale);
    const Plane<std::uint16_t> m16 = io::read_gray16(dir / "nonocc.png");
    Plane<std::uint8_t> mask(m16.width(), m16.height());
    for (int y = 0; y < m16.height(); ++y)
      for (int x = 0; x < m16.width(); ++x) mask.at(x, y) = m16.at(x, y) != 0 ? 255 : 0;
    for (int m = 0; m < 3; ++m) {
      const Plane<float> d = io::read_pfm(out / name / (std::string(methods[m]) + ".pfm"));
      const eval::DisparityMetrics want = eval::evaluate_disparity(d, truth, mask, max_truth);
      check_metrics(s[methods[m]], want, set + "/" + name + " " + methods[m]);
      per_method[m].push_back(want);
    }
    const auto& e = s["engine"];
    EXPECT_LE(e["sparsification"]["oracle_area"].get<double>(),
              e["sparsification"]["area"].get<double>())
        << name;
    EXPECT_GE(e["sparsification"]["pixels"].get<long>(), e["estimated"].get<long>()) << name;
    EXPECT_EQ(e["at_stereobm_density"]["stereobm_pixels"], s["opencv_stereobm"]["estimated"]);
    const double at_bm = e["at_stereobm_density"]["bad1"].get<double>();
    EXPECT_GE(at_bm, 0.0) << name;
    EXPECT_LE(at_bm, 1.0) << name;
    EXPECT_TRUE(fs::exists(out / name / "engine.png")) << name;
    rows.push_back(figures(set, s));
  }
  for (int m = 0; m < 3; ++m)
    check_metrics(j["total"][methods[m]], eval::pool(per_method[m]),
                  set + " TOTAL " + methods[m]);
  const auto& sp = j["total"]["engine"]["sparsification"];
  EXPECT_LE(sp["oracle_area"].get<double>(), sp["area"].get<double>());
  for (std::size_t i = 0; i < sp["curve"].size(); ++i)
    EXPECT_LE(sp["oracle"][i].get<double>(), sp["curve"][i].get<double>() + 1e-12);
  EXPECT_TRUE(fs::exists(out / "sparsification.png"));
  fs::remove_all(out);
  return rows;
}

void expect_set_goals(const std::string& set, std::size_t scenes) {
  const std::vector<SceneFigures> rows = evaluate_set(set);
  print_table(rows);
  EXPECT_EQ(rows.size(), scenes);
  for (const SceneFigures& r : rows) expect_scene_goals(r);
}

TEST(EvaluateDataset, Middlebury2001And2003EverySceneBeatsStereoBM) {
  expect_set_goals("middlebury", 4);
}

TEST(EvaluateDataset, Middlebury2005And2006EverySceneBeatsStereoBM) {
  expect_set_goals("middlebury-2005-2006", 12);
}

TEST(EvaluateDataset, SixteenScenesPooledHaveAtMost75PercentOfStereoBMsBadPixels) {
  // Pooled over the 16 scenes from the per-scene counts (bad-1 pixels = bad1 * estimated), not a
  // mean of ratios and not the command's per-set totals: every scored pixel weighs the same.
  std::vector<SceneFigures> rows = evaluate_set("middlebury");
  const std::vector<SceneFigures> more = evaluate_set("middlebury-2005-2006");
  rows.insert(rows.end(), more.begin(), more.end());
  ASSERT_EQ(rows.size(), 16u);
  long scored = 0, estimated = 0, bad = 0, bm_scored = 0, bm_estimated = 0, bm_bad = 0;
  for (const SceneFigures& r : rows) {
    scored += r.scored;
    estimated += r.estimated;
    bad += std::lround(r.bad1 * static_cast<double>(r.estimated));
    bm_scored += r.bm_scored;
    bm_estimated += r.bm_estimated;
    bm_bad += std::lround(r.bm_bad1 * static_cast<double>(r.bm_estimated));
  }
  const double bad1 = static_cast<double>(bad) / static_cast<double>(estimated);
  const double density = static_cast<double>(estimated) / static_cast<double>(scored);
  const double bm_bad1 = static_cast<double>(bm_bad) / static_cast<double>(bm_estimated);
  const double bm_density = static_cast<double>(bm_estimated) / static_cast<double>(bm_scored);
  print_table(rows);
  std::printf("%-32s %7.2f%% %7.1f%% | %7.2f%% %7.1f%% | bad-1 ratio %.3f (goal <= 0.75)\n",
              "POOLED (16 scenes)", 100 * bad1, 100 * density, 100 * bm_bad1, 100 * bm_density,
              bad1 / bm_bad1);
  EXPECT_EQ(scored, bm_scored);  // the same pixels are scored for both
  EXPECT_LE(bad1, 0.75 * bm_bad1);
  EXPECT_GE(density, bm_density);
}

}  // namespace
