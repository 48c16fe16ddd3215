// `stereowalk evaluate --dataset` on both real data sets in tests/data (slow: every scene through
// the engine, StereoBM and StereoSGBM). Prints the table; checks what must hold whatever the
// engine's accuracy: every scene there, densities in (0, 1], the oracle's sparsification area at
// most the engine's, and every number equal to eval::evaluate_disparity on the files it wrote.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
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

void evaluate_set(const std::string& set) {
  const fs::path data = fs::path(STEREOWALK_TEST_DATA) / set;
  const fs::path out = fs::temp_directory_path() / ("stereowalk_evaluate_" + set);
  fs::remove_all(out);
  const stereowalk::test::CmdResult r = stereowalk::test::run_command(
      std::string(STEREOWALK_BIN) + " evaluate --dataset " + data.string() + " --out " +
      out.string());
  std::cout << r.out;
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream in(out / "evaluate.json");
  const nlohmann::json j = nlohmann::json::parse(in);

  std::vector<std::string> folders;
  for (const auto& e : fs::directory_iterator(data))
    if (e.is_directory()) folders.push_back(e.path().filename().string());
  std::sort(folders.begin(), folders.end());
  std::vector<std::string> names;
  for (const auto& s : j["scenes"]) names.push_back(s["name"]);
  ASSERT_EQ(names, folders) << "every scene, sorted by name";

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
}

TEST(EvaluateDataset, Middlebury2001And2003) { evaluate_set("middlebury"); }

TEST(EvaluateDataset, Middlebury2005And2006) { evaluate_set("middlebury-2005-2006"); }

}  // namespace
