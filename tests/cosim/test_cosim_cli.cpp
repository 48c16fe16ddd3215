// SPDX-License-Identifier: Apache-2.0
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

// Raw frames of the real cameras through the RTL's rectifier (the map written over the bus):
// every pixel the model's. (Through the firmware's MAP_WRITE: tests/board, at 1 Mbaud; at
// 115200 baud the upload is half a second of board time, a minute of Verilator.)
TEST_F(CosimCli, RectifiesWithCamera) {
  const fs::path raw = dir_ / "raw";
  ASSERT_EQ(run("render --scene default --real-cameras --out " + raw.string()).status, 0);
  const std::string camera = " --camera " + (raw / "camera.yaml").string();
  const auto r = run("cosim " + (raw / "left.png").string() + " " + (raw / "right.png").string() +
                     camera + " --frames 2 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["mismatches"], 0);
  EXPECT_LT(j["rectification"]["grid_max_error_px"].get<double>(), 0.05);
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

namespace {

fs::path write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

// `stereowalk link`: every response printed, refused commands named, the register dump at the
// end shows what took effect and what did not; exit 1 when something was refused.
TEST_F(CosimCli, LinkScriptPrintsResponsesAndTheDump) {
  const fs::path ok = write_file(dir_ / "ok.link",
                                 "# a comment\n"
                                 "version\n"
                                 "write SCRATCH 0x5a\n"
                                 "write ctrl_param_hold 0\n"
                                 "commit DISP_MIN=4 DISP_MAX=40\n"
                                 "camera GAIN 32\n"
                                 "camera right AWB_RED 80\n"
                                 "status\n");
  auto r = run("link --script " + ok.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["refused"], 0);
  EXPECT_EQ(j["responses"].size(), 7u);
  EXPECT_EQ(j["registers"]["fpga"]["SCRATCH"], 0x5a);
  EXPECT_EQ(j["registers"]["fpga"]["DISP_MAX"], 40);
  EXPECT_EQ(j["registers"]["cameras"]["left"]["GAIN"], 32);
  EXPECT_EQ(j["registers"]["cameras"]["left"]["AWB_RED"], 64);
  EXPECT_EQ(j["registers"]["cameras"]["right"]["AWB_RED"], 80);

  const fs::path bad = write_file(dir_ / "bad.link",
                                  "write STATUS 1\n"
                                  "write DISP_MAX 64\n"
                                  "camera EXPOSURE 0\n"
                                  "commit DISP_MIN=40 DISP_MAX=30\n"
                                  "commit SCRATCH=1\n"
                                  "raw 02 7e 00 00\n");
  r = run("link --script " + bad.string());
  EXPECT_EQ(r.status, 1) << r.out;
  for (const char* want : {"1: write STATUS 1 -> NACK READ_ONLY",
                           "2: write DISP_MAX 64 -> NACK OUT_OF_RANGE",
                           "3: camera EXPOSURE 0 -> NACK OUT_OF_RANGE",
                           "4: commit DISP_MIN=40 DISP_MAX=30 -> NACK OUT_OF_RANGE",
                           "5: commit SCRATCH=1 -> NACK BAD_ADDRESS", "fpga   DISP_MAX         0x3f",
                           "camera left  EXPOSURE   0x80"})
    EXPECT_NE(r.out.find(want), std::string::npos) << want << "\n" << r.out;
}

TEST_F(CosimCli, LinkScriptErrorsNameTheLine) {
  const fs::path bad = write_file(dir_ / "typo.link", "version\nwrite DISP_MAXX 3\n");
  auto r = run("link --script " + bad.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("typo.link:2:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("DISP_MAXX"), std::string::npos) << r.out;
  r = run("link --script " + (dir_ / "missing.link").string());
  EXPECT_EQ(r.status, 2) << r.out;
  r = run("link --script " + write_file(dir_ / "v.link", "write SCRATCH 256\n").string());
  EXPECT_EQ(r.status, 2) << r.out;
}

// `stereowalk cosim --link-script`: parameters set through the firmware while frames run; the
// RTL still matches the model frame by frame, and the last frame has the new set.
TEST_F(CosimCli, CosimWithALinkScript) {
  const fs::path s = write_file(dir_ / "run.link",
                                "wait-frames 1\n"
                                "commit DISP_MIN=2 DISP_MAX=30 RELIABILITY_MIN=50\n");
  const auto r = run("cosim --seed 8 --frames 2 --json --link-script " + s.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mismatches"], 0);
  EXPECT_EQ(j["frames"], 2);
  EXPECT_EQ(j["link_refused"], 0);
}

}  // namespace
