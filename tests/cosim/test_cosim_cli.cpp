// `stereowalk cosim` and `stereowalk match --engine rtl` as a user meets them.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/run_command.hpp"

namespace fs = std::filesystem;

namespace {

stereowalk::test::CmdResult run(const std::string& args) {
  return stereowalk::test::run_command(std::string(STEREOWALK_BIN) + " " + args);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class CosimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stereowalk_cosim_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CosimCli, JsonLineHasTheFigures) {
  const auto r = run("cosim --seed 3 --json --stall-prob 0.05");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"frames", "mismatches", "cycles_per_frame", "active_pixels",
                          "sim_cycles_per_second", "per_frame"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["frames"], 1);
  EXPECT_EQ(j["mismatches"], 0);
  EXPECT_EQ(j["active_pixels"], 352 * 288);
  EXPECT_GT(j["cycles_per_frame"].get<double>(), 352.0 * 288);
}

TEST_F(CosimCli, TextReportAndWaveform) {
  const fs::path fst = dir_ / "w.fst";
  const auto r = run("cosim --seed 4 --trace " + fst.string() + " --trace-cycles 200");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("0 mismatches"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cycles/s"), std::string::npos) << r.out;
  EXPECT_GT(fs::file_size(fst), 1000u);
}

TEST_F(CosimCli, BadInputIsRefused) {
  const fs::path data = fs::path(STEREOWALK_TEST_DATA) / "middlebury" / "tsukuba";
  const auto size = run("cosim " + (data / "left.ppm").string() + " " + (data / "right.ppm").string());
  EXPECT_EQ(size.status, 2) << size.out;
  EXPECT_NE(size.out.find("384x288"), std::string::npos) << size.out;
  const auto none = run("cosim");
  EXPECT_EQ(none.status, 2) << none.out;
  const auto both = run("cosim --seed 1 " + (data / "left.ppm").string() + " x");
  EXPECT_EQ(both.status, 2) << both.out;
  const auto rtl = run("match " + (data / "left.ppm").string() + " " + (data / "right.ppm").string() +
                       " --engine rtl --out " + (dir_ / "m").string());
  EXPECT_EQ(rtl.status, 2) << rtl.out;
  EXPECT_FALSE(fs::exists(dir_ / "m"));
}

// The RTL's outputs are the model's, file for file.
TEST_F(CosimCli, MatchOnTheRtlEqualsTheModel) {
  const fs::path s = dir_ / "scene";
  ASSERT_EQ(run("render --seed 11 --out " + s.string()).status, 0);
  const std::string pair = (s / "left.png").string() + " " + (s / "right.png").string();
  const auto model = run("match " + pair + " --out " + (dir_ / "model").string());
  const auto rtl = run("match " + pair + " --engine rtl --out " + (dir_ / "rtl").string());
  ASSERT_EQ(model.status, 0) << model.out;
  ASSERT_EQ(rtl.status, 0) << rtl.out;
  for (const char* f : {"disparity.pfm", "disparity.png", "reliability.png", "flags.png",
                        "overview.png"})
    EXPECT_EQ(slurp(dir_ / "model" / f), slurp(dir_ / "rtl" / f)) << f;
}

}  // namespace
