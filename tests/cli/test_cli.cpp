// SPDX-License-Identifier: Apache-2.0
// The `stereowalk` binary as a user meets it: outputs, --json, and every bad-input case
// (one clear message, exit status 2, nothing written and nothing already there changed).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../common/run_command.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/io/pfm.hpp"
#include "stereowalk/io/ply.hpp"

namespace fs = std::filesystem;

namespace {

using stereowalk::test::CmdResult;

CmdResult run(const std::string& args) {
  return stereowalk::test::run_command(std::string(STEREOWALK_BIN) + " " + args);
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stereowalk_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A rendered pair shared by the tests (rendered once per test; cheap).
  fs::path scene() {
    const fs::path s = dir_ / "scene";
    const CmdResult r = run("render --scene default --out " + s.string());
    EXPECT_EQ(r.status, 0) << r.out;
    return s;
  }

  std::string write_file(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }

  // Runs a command that must fail with exit 2 and a message containing `expect`, leaving the
  // output directory exactly as it was (here: one sentinel file, untouched).
  void expect_rejected(const std::string& args, const std::string& expect) {
    const fs::path out = dir_ / "out";
    fs::create_directories(out);
    std::ofstream(out / "disparity.pfm") << "sentinel";
    const CmdResult r = run(args + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(expect), std::string::npos) << "message lacks '" << expect << "':\n" << r.out;
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++files;
    EXPECT_EQ(files, 1) << "partial output left by: " << args;
    std::ifstream in(out / "disparity.pfm");
    std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(content, "sentinel");
  }

  fs::path dir_;
};

TEST_F(CliTest, RenderThenMatchWritesEveryOutput) {
  const fs::path s = scene();
  for (const char* f : {"left.png", "right.png", "gt_disparity.pfm", "nonocc.png", "camera.yaml"})
    EXPECT_TRUE(fs::exists(s / f)) << f;
  const fs::path out = dir_ / "match";
  const CmdResult r = run("match " + (s / "left.png").string() + " " + (s / "right.png").string() +
                    " --out " + out.string() + " --json --repeat 3");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 352);
  EXPECT_EQ(j["height"], 288);
  EXPECT_GT(j["valid_fraction"].get<double>(), 0.3);
  EXPECT_GT(j["compute_ms"].get<double>(), 0.0);
  EXPECT_GT(j["opencv_stereobm_ms"].get<double>(), 0.0);
  for (const char* f : {"disparity.pfm", "disparity.png", "reliability.png", "flags.png", "overview.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto rel = stereowalk::io::read_luma(out / "reliability.png");
  EXPECT_EQ(rel.width(), 352);
}

TEST_F(CliTest, MinReliabilityZeroKeepsEveryComputedPixel) {
  const fs::path s = scene();
  const std::string pair = (s / "left.png").string() + " " + (s / "right.png").string();
  const CmdResult strict = run("match " + pair + " --out " + (dir_ / "a").string() + " --json");
  const CmdResult all = run("match " + pair + " --out " + (dir_ / "b").string() +
                      " --json --min-reliability 0");
  ASSERT_EQ(strict.status, 0) << strict.out;
  ASSERT_EQ(all.status, 0) << all.out;
  EXPECT_GT(nlohmann::json::parse(all.out)["valid_fraction"].get<double>(),
            nlohmann::json::parse(strict.out)["valid_fraction"].get<double>());
}

TEST_F(CliTest, MatchReadsColourPpmAndJpeg) {
  // Colour PPM (tsukuba) becomes luma; a JPEG copy of it gives nearly the same disparity.
  const fs::path data = fs::path(STEREOWALK_TEST_DATA) / "middlebury/tsukuba";
  for (const char* side : {"left", "right"}) {
    const cv::Mat colour = cv::imread((data / (std::string(side) + ".ppm")).string());
    ASSERT_FALSE(colour.empty());
    ASSERT_TRUE(cv::imwrite((dir_ / (std::string(side) + ".jpg")).string(), colour,
                            {cv::IMWRITE_JPEG_QUALITY, 95}));
  }
  const CmdResult ppm = run("match " + (data / "left.ppm").string() + " " +
                            (data / "right.ppm").string() + " --out " + (dir_ / "p").string() +
                            " --json");
  const CmdResult jpg = run("match " + (dir_ / "left.jpg").string() + " " +
                            (dir_ / "right.jpg").string() + " --out " + (dir_ / "j").string() +
                            " --json");
  ASSERT_EQ(ppm.status, 0) << ppm.out;
  ASSERT_EQ(jpg.status, 0) << jpg.out;
  const auto a = nlohmann::json::parse(ppm.out), b = nlohmann::json::parse(jpg.out);
  EXPECT_EQ(a["width"], 384);
  EXPECT_EQ(b["height"], 288);
  EXPECT_NEAR(a["valid_fraction"].get<double>(), b["valid_fraction"].get<double>(), 0.05);
}

TEST_F(CliTest, HelpOnEverySubcommand) {
  for (const char* sub : {"render", "match", "evaluate", "calibrate"}) {  // they write --out
    const CmdResult r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.out.find("--out"), std::string::npos) << sub << r.out;
  }
}

TEST_F(CliTest, MatchRejectsMissingFile) {
  const fs::path s = scene();
  expect_rejected("match " + (dir_ / "nope.png").string() + " " + (s / "right.png").string(),
                  "nope.png: no such file");
}

TEST_F(CliTest, MatchRejectsUndecodableFile) {
  const fs::path s = scene();
  const std::string bad = write_file("bad.png", "this is not an image");
  expect_rejected("match " + bad + " " + (s / "right.png").string(), "cannot decode");
}

TEST_F(CliTest, MatchRejectsDifferentSizes) {
  const fs::path s = scene();
  expect_rejected("match " + (s / "left.png").string() + " " +
                      (fs::path(STEREOWALK_TEST_DATA) / "middlebury/tsukuba/right.ppm").string(),
                  "differ in size");
}

TEST_F(CliTest, MatchRejectsImageSmallerThanWindow) {
  const std::string tiny = (dir_ / "tiny.pgm").string();
  std::ofstream(tiny, std::ios::binary) << "P5\n4 4\n255\n" << std::string(16, '\x40');
  expect_rejected("match " + tiny + " " + tiny, "smaller than");
}

TEST_F(CliTest, MatchRejectsRangeThatDoesNotFit) {
  const std::string narrow = (dir_ / "narrow.pgm").string();
  std::ofstream(narrow, std::ios::binary) << "P5\n40 40\n255\n" << std::string(1600, '\x40');
  const std::string cfg = write_file("c.json", R"({"disp_min": 40, "disp_max": 63})");
  expect_rejected("match " + narrow + " " + narrow + " --config " + cfg, "does not fit");
  // The offset moves the whole range: 30 + 0 leaves no column with three candidates either.
  const std::string offset = write_file("o.json", R"({"disp_offset": 30})");
  expect_rejected("match " + narrow + " " + narrow + " --config " + offset,
                  "DISP_OFFSET + DISP_MIN = 30 does not fit an image 40 pixels wide");
}

TEST_F(CliTest, MatchRejectsBadConfigValues) {
  const fs::path s = scene();
  const std::string pair = (s / "left.png").string() + " " + (s / "right.png").string();
  expect_rejected("match " + pair + " --config " + write_file("a.json", R"({"disp_max": 64})"),
                  "\"disp_max\" = 64 is outside its range 2..63");
  for (const char* key : {"disp_offset", "lr_max_diff"})
    expect_rejected("match " + pair + " --config " +
                        write_file(std::string(key) + ".json", "{\"" + std::string(key) + "\": 64}"),
                    "\"" + std::string(key) + "\" = 64 is outside its range 0..63");
  expect_rejected("match " + pair + " --config " + write_file("u.json", R"({"uniqueness": 256})"),
                  "\"uniqueness\" = 256 is outside its range 0..255");
  expect_rejected("match " + pair + " --config " + write_file("b.json", R"({"disp_min": 30, "disp_max": 31})"),
                  "DISP_MIN + 2");
  expect_rejected("match " + pair + " --config " + write_file("c.json", R"({"window": 8})"),
                  "5, 7, 9 or 11");
  expect_rejected("match " + pair + " --config " + write_file("d.json", R"({"gain": 3})"),
                  "\"gain\" is not a stereo parameter");
  expect_rejected("match " + pair + " --config " + write_file("e.json", R"({"score_min": "high"})"),
                  "must be an integer");
  expect_rejected("match " + pair + " --config " + write_file("f.json", "{disp_min: 1"),
                  "not valid JSON");
  expect_rejected("match " + pair + " --config " + (dir_ / "missing.json").string(),
                  "cannot open config file");
}

TEST_F(CliTest, MatchRejectsBadOptionValues) {
  const fs::path s = scene();
  const std::string pair = (s / "left.png").string() + " " + (s / "right.png").string();
  expect_rejected("match " + pair + " --min-reliability 300", "min-reliability");
  expect_rejected("match " + pair + " --repeat 0", "repeat");
}

TEST_F(CliTest, RenderRejectsBadArguments) {
  const CmdResult unknown = run("render --scene nowhere --out " + (dir_ / "r").string());
  EXPECT_EQ(unknown.status, 2) << unknown.out;
  EXPECT_NE(unknown.out.find("nowhere"), std::string::npos) << unknown.out;
  EXPECT_FALSE(fs::exists(dir_ / "r" / "left.png"));
  const CmdResult both = run("render --scene default --seed 3 --out " + (dir_ / "r").string());
  EXPECT_EQ(both.status, 2) << both.out;
  const CmdResult neither = run("render --out " + (dir_ / "r").string());
  EXPECT_EQ(neither.status, 2) << neither.out;
}

}  // namespace

namespace {

// `stereowalk link --engine model` (in every build, also without the RTL): the firmware on the
// board with the model engine; responses, refusals and the dump.
// The calibration workflow: checkerboard pairs by the real cameras, calibrate, camera.yaml.
TEST_F(CliTest, CheckerboardThenCalibrate) {
  const fs::path boards = dir_ / "boards";
  const CmdResult r = run("render --checkerboard --poses 8 --seed 3 --out " + boards.string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* f : {"left_000.png", "right_000.png", "left_007.png", "right_007.png",
                        "true_camera.yaml"})
    EXPECT_TRUE(fs::exists(boards / f)) << f;
  const fs::path yaml = dir_ / "cal" / "camera.yaml";
  const CmdResult c = run("calibrate --images " + boards.string() +
                          " --pattern 9x6 --square 0.03 --json --out " + yaml.string());
  ASSERT_EQ(c.status, 0) << c.out;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_EQ(j["pairs"], 8);
  EXPECT_LT(j["stereo_rms_px"].get<double>(), 0.3);
  EXPECT_NEAR(j["rectified"]["baseline_m"].get<double>(), 0.05, 0.0005);
  std::ifstream in(yaml);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"fx:", "baseline:", "left_distortion:", "rect_right_projection:",
                          "reprojection_error:"})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  const CmdResult human = run("calibrate --images " + boards.string() + " --out " + yaml.string());
  EXPECT_EQ(human.status, 0) << human.out;
  EXPECT_NE(human.out.find("stereo: RMS"), std::string::npos) << human.out;
  for (const char* bad : {"--pattern 9by6", "--focal 300", "--scene default"}) {
    const CmdResult r2 = run(std::string("render --checkerboard ") + bad + " --out " +
                             (dir_ / "bad").string());
    EXPECT_EQ(r2.status, 2) << bad << "\n" << r2.out;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << bad;
  }
}

TEST_F(CliTest, CalibrateRejectsBadInput) {
  const fs::path yaml = dir_ / "out" / "camera.yaml";
  const auto rejected = [&](const std::string& args, const std::string& expect) {
    const CmdResult r = run("calibrate " + args + " --out " + yaml.string());
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(expect), std::string::npos) << "message lacks '" << expect << "':\n"
                                                     << r.out;
    EXPECT_FALSE(fs::exists(yaml)) << "written by: " << args;
  };
  const fs::path empty = dir_ / "empty";
  fs::create_directories(empty);
  rejected("--images " + (dir_ / "nowhere").string(), (dir_ / "nowhere").string());
  rejected("--images " + empty.string(), "no image pairs");
  rejected("--images " + empty.string() + " --pattern 9by6", "--pattern '9by6'");
  // Pairs without a board: a rendered scene's images under calibration names.
  const fs::path s = scene();
  const fs::path pairs = dir_ / "pairs";
  fs::create_directories(pairs);
  for (int i = 0; i < 6; ++i) {
    fs::copy_file(s / "left.png", pairs / ("left_00" + std::to_string(i) + ".png"));
    fs::copy_file(s / "right.png", pairs / ("right_00" + std::to_string(i) + ".png"));
  }
  rejected("--images " + pairs.string(), "not found in pairs 000");
  fs::remove(pairs / "right_003.png");
  rejected("--images " + pairs.string(), "left_003.png has no partner");
}

TEST_F(CliTest, RenderWithRealCameras) {
  const fs::path out = dir_ / "real";
  const CmdResult r = run("render --scene default --real-cameras --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* f : {"left.png", "gt_disparity.pfm", "camera.yaml", "rect_gt_disparity.pfm",
                        "rect_gt_depth.pfm", "rect_nonocc.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "camera.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("rect_left_projection:"), std::string::npos);
  EXPECT_NE(text.find("camera_pitch:"), std::string::npos);
  const CmdResult focal =
      run("render --scene default --real-cameras --focal 300 --out " + (dir_ / "f").string());
  EXPECT_EQ(focal.status, 2) << focal.out;
  EXPECT_FALSE(fs::exists(dir_ / "f"));
}

// Raw images of the real cameras matched with --camera (their true calibration): the engine
// rectifies first and comes close to the rectified truth; without it the raw pair is wrong
// nearly everywhere. A camera.yaml without a calibration is refused.
TEST_F(CliTest, MatchRectifiesRawImagesWithCamera) {
  const fs::path s = dir_ / "real";
  ASSERT_EQ(run("render --scene default --real-cameras --out " + s.string()).status, 0);
  const std::string pair = (s / "left.png").string() + " " + (s / "right.png").string() +
                           " --ground-truth " + (s / "rect_gt_disparity.pfm").string();
  const fs::path out = dir_ / "m";
  const CmdResult r = run("match " + pair + " --camera " + (s / "camera.yaml").string() +
                          " --json --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["rectification"]["grid_max_error_px"].get<double>(), 0.05);
  EXPECT_LE(j["rectification"]["vertical_reach"].get<int>(),
            j["rectification"]["band_reach"].get<int>());
  EXPECT_LT(j["ground_truth"]["bad1"].get<double>(), 0.05);
  for (const char* f : {"rectified_left.png", "rectified_right.png", "disparity.pfm"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const CmdResult raw = run("match " + pair + " --json --out " + (dir_ / "raw").string());
  ASSERT_EQ(raw.status, 0) << raw.out;
  EXPECT_GT(nlohmann::json::parse(raw.out)["ground_truth"]["bad1"].get<double>(), 0.5);

  // The map file the FPGA loads: header and 23 x 19 nodes of 8 bytes.
  const CmdResult map = run("rectify-map --camera " + (s / "camera.yaml").string() + " --out " +
                            (dir_ / "rectify.map").string() + " --json");
  ASSERT_EQ(map.status, 0) << map.out;
  EXPECT_EQ(fs::file_size(dir_ / "rectify.map"), 14u + 23u * 19u * 8u);
  EXPECT_LT(nlohmann::json::parse(map.out)["left"]["max_error_px"].get<double>(), 0.05);

  const fs::path ideal = scene();  // its camera.yaml describes rectified input
  expect_rejected("match " + pair + " --camera " + (ideal / "camera.yaml").string(),
                  "no calibration");
  expect_rejected("match " + pair + " --camera " + (dir_ / "none.yaml").string(), "none.yaml");
}

TEST_F(CliTest, LinkOnTheModelBoard) {
  const std::string script = write_file("s.link",
                                        "commit DISP_MIN=5 DISP_MAX=45\n"
                                        "write SCRATCH 7\n"
                                        "write OUTPUT_MODE 3\n"
                                        "camera left GAIN 48\n");
  const CmdResult r = run("link --engine model --json --script " + script);
  EXPECT_EQ(r.status, 1) << r.out;  // OUTPUT_MODE 3 is out of range
  const auto j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(j["refused"], 1);
  EXPECT_EQ(j["responses"][2]["status"], "OUT_OF_RANGE");
  EXPECT_EQ(j["registers"]["fpga"]["DISP_MIN"], 5);
  EXPECT_EQ(j["registers"]["fpga"]["OUTPUT_MODE"], 0);
  EXPECT_EQ(j["registers"]["fpga"]["SCRATCH"], 7);
  EXPECT_EQ(j["registers"]["cameras"]["left"]["GAIN"], 48);
  EXPECT_EQ(j["registers"]["cameras"]["right"]["GAIN"], 16);
  EXPECT_EQ(j["engine"], "model");
  const CmdResult bad = run("link --engine model --script " + write_file("b.link", "frobnicate\n"));
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("b.link:1:"), std::string::npos) << bad.out;
  // Numbers are decimal (a leading zero is no octal) or 0x hexadecimal.
  const CmdResult num = run("link --engine model --json --script " +
                            write_file("n.link", "write SCRATCH 010\nwrite DISP_OFFSET 0x1F\n"
                                                 "write UNIQUENESS 08\n"));
  ASSERT_EQ(num.status, 0) << num.out;
  const auto n = nlohmann::json::parse(num.out.substr(0, num.out.find('\n')));
  EXPECT_EQ(n["registers"]["fpga"]["SCRATCH"], 10);
  EXPECT_EQ(n["registers"]["fpga"]["DISP_OFFSET"], 31);
  EXPECT_EQ(n["registers"]["fpga"]["UNIQUENESS"], 8);
  for (const char* v : {"1e3", "0x", "-1", "0x1FF", "12a"}) {
    const CmdResult refused = run("link --engine model --script " +
                                  write_file("v.link", std::string("write SCRATCH ") + v + "\n"));
    EXPECT_EQ(refused.status, 2) << v << "\n" << refused.out;
  }
}

// render -> match -> floor: the plane the renderer's camera.yaml says (0.45 m, 30 degrees).
TEST_F(CliTest, FloorOfAMatchedScene) {
  const fs::path s = scene();
  const fs::path m = dir_ / "match";
  ASSERT_EQ(run("match " + (s / "left.png").string() + " " + (s / "right.png").string() +
                " --out " + m.string()).status, 0);
  const fs::path ply = dir_ / "cloud" / "points.ply";
  fs::create_directories(ply.parent_path());
  const CmdResult r = run("floor --disparity " + (m / "disparity.pfm").string() +
                          " --reliability " + (m / "reliability.png").string() + " --camera " +
                          (s / "camera.yaml").string() + " --ply " + ply.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["source"], "extracted");
  EXPECT_NEAR(j["camera_height_m"].get<double>(), 0.45, 0.005);
  EXPECT_NEAR(j["camera_pitch_deg"].get<double>(), 30.0, 0.5);
  EXPECT_NEAR(j["camera_roll_deg"].get<double>(), 0.0, 0.5);
  EXPECT_GT(j["inlier_fraction"].get<double>(), 0.5);
  EXPECT_GT(j["classes"]["obstacle"].get<long>(), 1000);  // the default scene's boxes
  ASSERT_TRUE(fs::exists(ply));
  const auto cloud = stereowalk::io::read_ply(ply);
  EXPECT_EQ(static_cast<long>(cloud.size()), j["points"].get<long>());

  // The text form says the same.
  const CmdResult text = run("floor --disparity " + (m / "disparity.pfm").string() +
                             " --camera " + (s / "camera.yaml").string());
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("camera over it: height 0.4"), std::string::npos) << text.out;
}

TEST_F(CliTest, FloorRejectsBadInput) {
  const fs::path s = scene();
  const fs::path m = dir_ / "match";
  ASSERT_EQ(run("match " + (s / "left.png").string() + " " + (s / "right.png").string() +
                " --out " + m.string()).status, 0);
  const std::string disparity = " --disparity " + (m / "disparity.pfm").string();
  const std::string camera = " --camera " + (s / "camera.yaml").string();
  const auto rejected = [&](const std::string& args, const std::string& expect) {
    const CmdResult r = run("floor" + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(expect), std::string::npos) << "message lacks '" << expect << "':\n"
                                                     << r.out;
  };
  rejected(camera, "--disparity");
  rejected(disparity, "--camera");
  rejected(disparity + " --camera " + (dir_ / "none.yaml").string(), "none.yaml");
  rejected(" --disparity " + (s / "left.png").string() + camera, "left.png");
  rejected(disparity + camera + " --reliability " + (dir_ / "none.png").string(), "none.png");
  rejected(disparity + camera + " --min-reliability 300", "min-reliability");
  // A disparity image of another size than the camera's.
  const std::string small = write_file("small.yaml",
      "%YAML:1.0\nimage_width: 100\nimage_height: 80\nfx: 200\nfy: 200\ncx: 50\ncy: 40\n"
      "baseline: 0.05\n");
  rejected(disparity + " --camera " + small, "disparity.pfm");
  const std::string half = write_file("half.yaml",
      "%YAML:1.0\nimage_width: 352\nimage_height: 288\nfx: 200\nfy: 200\ncx: 175.5\n"
      "cy: 143.5\nbaseline: 0.05\ncamera_height: 0.45\n");
  rejected(disparity + " --camera " + half, "camera_pitch");
  // The PLY is not written when the input is refused, and an existing one is left alone.
  const fs::path ply = dir_ / "keep.ply";
  std::ofstream(ply) << "sentinel";
  rejected(disparity + " --camera " + small + " --ply " + ply.string(), "disparity.pfm");
  std::ifstream in(ply);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()),
            "sentinel");
}

TEST_F(CliTest, EvaluateFloorWritesTheFigure) {
  const fs::path out = dir_ / "eval";
  const CmdResult r = run("evaluate-floor --scenes 2 --out " + out.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenes"], 2);
  EXPECT_EQ(j["bands"].size(), 4u);
  EXPECT_LT(j["extracted"]["worst_normal_deg"].get<double>(),
            j["kinematics"]["worst_normal_deg"].get<double>());
  EXPECT_TRUE(fs::exists(out / "floor_histograms.png"));
  const auto png = cv::imread((out / "floor_histograms.png").string());
  EXPECT_EQ(png.cols, 3 * 420);
  std::ifstream in(out / "floor_evaluation.json");
  const auto full = nlohmann::json::parse(in);
  EXPECT_EQ(full["per_scene"].size(), 2u);
  const CmdResult bad = run("evaluate-floor --scenes 0");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--scenes"), std::string::npos) << bad.out;
}

TEST_F(CliTest, PlanOnMovingAiAndMapServerMaps) {
  const std::string data = std::string(STEREOWALK_TEST_DATA) + "/movingai/";
  // Every problem of a scenario at its optimal length (exit 0), with totals.
  const CmdResult scen = run("plan --map " + data + "arena.map --scen " + data +
                             "arena.map.scen --no-potential --json");
  ASSERT_EQ(scen.status, 0) << scen.out.substr(0, 2000);
  const auto j = nlohmann::json::parse(scen.out);
  EXPECT_EQ(j["total"]["problems"], 160);
  EXPECT_EQ(j["total"]["mismatches"], 0);
  EXPECT_EQ(j["problems"].size(), 160u);
  EXPECT_NEAR(j["problems"][2]["length"].get<double>(), 3.41421, 1e-4);

  // One path with the potential, drawn.
  const fs::path png = dir_ / "plan.png";
  const CmdResult one = run("plan --map " + data + "den312d.map --start 10,10 --goal 50,70 --png " +
                            png.string() + " --json");
  ASSERT_EQ(one.status, 0) << one.out;
  const auto p = nlohmann::json::parse(one.out);
  EXPECT_EQ(p["status"], "found");
  EXPECT_LE(p["waypoint_length"].get<double>(), p["length"].get<double>());
  EXPECT_TRUE(fs::exists(png));

  // A map_server map in metres: a 2 m x 2 m room with a wall in the middle, the goal behind it.
  std::ofstream(dir_ / "room.pgm", std::ios::binary) << [] {
    std::string pgm = "P5\n50 50\n255\n";
    for (int row = 0; row < 50; ++row)
      for (int col = 0; col < 50; ++col)
        pgm += static_cast<char>((col == 25 && row > 10) ? 0 : 254);
    return pgm;
  }();
  const std::string yaml = write_file("room.yaml",
      "image: room.pgm\nresolution: 0.04\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const CmdResult room = run("plan --map " + yaml + " --start 0.3,0.3 --goal 1.7,0.3 --json");
  ASSERT_EQ(room.status, 0) << room.out;
  const auto r = nlohmann::json::parse(room.out);
  EXPECT_EQ(r["status"], "found");
  EXPECT_GT(r["length"].get<double>(), 2.5);  // around the wall's top end, not through it

  // Unreachable: exit 1 with a clear status.
  const CmdResult boxed = run("plan --map " + data + "arena.map --start 1,11 --goal 0,0 --json");
  EXPECT_EQ(boxed.status, 1) << boxed.out;
  EXPECT_NE(boxed.out.find("goal_blocked"), std::string::npos) << boxed.out;
}

TEST_F(CliTest, PlanRejectsBadInput) {
  const std::string data = std::string(STEREOWALK_TEST_DATA) + "/movingai/";
  const auto rejected = [&](const std::string& args, const std::string& expect) {
    const CmdResult r = run("plan " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(expect), std::string::npos) << "message lacks '" << expect << "':\n"
                                                     << r.out;
  };
  rejected("--start 1,1 --goal 2,2", "--map");
  rejected("--map " + (dir_ / "none.map").string() + " --start 1,1 --goal 2,2", "none.map");
  rejected("--map " + data + "arena.map --start 1x1 --goal 2,2", "--start");
  rejected("--map " + data + "arena.map --goal 2,2", "--start");
  rejected("--map " + data + "arena.map --start 900,1 --goal 2,2", "outside the map");
  rejected("--map " + data + "arena.map --scen " + data + "den312d.map.scen", "map");
  rejected("--map " + data + "arena.map --start 1,11 --goal 2,2 --d0 -1", "--d0");
  rejected("--map " + data + "arena.map.scen --start 1,1 --goal 2,2", ".yaml");
  rejected("--map " + data + "arena.map --start 1,11 --goal 4294967299,0", "--goal");
  const std::string scen =
      write_file("bad.scen", "version 1\n0\tarena.map\t49\t49\t1\t11\t60\t2\t9\n");
  rejected("--map " + data + "arena.map --scen " + scen, "outside the map");
}

// The main job, a few steps of it: every output file, the metrics line, exit 1 (not reached).
TEST_F(CliTest, NavWritesEveryOutput) {
  const fs::path out = dir_ / "nav";
  const CmdResult r =
      run("nav --world robodex --max-steps 2 --snapshot-every 10 --out " + out.string() + " --json");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("\"status\":\"max_steps\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"collisions\":0"), std::string::npos) << r.out;
  for (const char* f : {"metrics.json", "trajectory.csv", "map.yaml", "map.pgm", "map.png", "world.png",
                        "run.avi", "snapshots/grid_00010.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // A Motion-JPEG AVI: RIFF ... AVI, and nothing left under a temporary name.
  std::ifstream avi(out / "run.avi", std::ios::binary);
  char head[12] = {};
  avi.read(head, sizeof head);
  EXPECT_EQ(std::string(head, 4), "RIFF");
  EXPECT_EQ(std::string(head + 8, 4), "AVI ");
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  std::ifstream yaml(out / "map.yaml");
  std::string first;
  std::getline(yaml, first);
  EXPECT_EQ(first, "image: map.pgm");
  std::ifstream csv(out / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("frame,true_x,true_y,true_yaw", 0), 0u) << header;
}

TEST_F(CliTest, NavRejectsBadInput) {
  expect_rejected("nav --world no_such_world", "no_such_world");
  expect_rejected("nav --world " + write_file("bad.yaml", "%YAML:1.0\n---\ngoal: [1, 0]\n"),
                  "'start'");
  expect_rejected("nav --engine gpu", "--engine");
  expect_rejected("nav --max-steps 0", "--max-steps");
}

}  // namespace

namespace {

// `evaluate --dataset` on a small data set made here: two scenes cropped from tests/data
// (tsukuba as PPM with a per-scene scale of 16, cones as PNG with the file's scale of 4).
class EvaluateDatasetTest : public CliTest {
 protected:
  // Crops rows y0.., columns x0.. (w x h) of a Middlebury scene into dir/name. right_w: the
  // right image's width (!= w makes a scene of mismatched sizes).
  static void crop_scene(const fs::path& from, const fs::path& to, const std::string& ext,
                         int x0, int y0, int w, int h, int right_w = 0) {
    fs::create_directories(to);
    const auto crop = [&](const std::string& in, const std::string& out, int flags, int width) {
      const cv::Mat m = cv::imread((from / in).string(), flags);
      ASSERT_FALSE(m.empty()) << from / in;
      ASSERT_TRUE(cv::imwrite((to / out).string(), m(cv::Rect(x0, y0, width, h)).clone()));
    };
    crop("left" + ext, "left" + ext, cv::IMREAD_UNCHANGED, w);
    crop("right" + ext, "right" + ext, cv::IMREAD_UNCHANGED, right_w > 0 ? right_w : w);
    crop("gt.pgm", "gt.pgm", cv::IMREAD_GRAYSCALE, w);
    crop("nonocc.png", "nonocc.png", cv::IMREAD_GRAYSCALE, w);
  }

  fs::path make_dataset(const std::string& name, const std::string& yaml =
                            "scale: 4\nscenes: {tsukuba: {scale: 16}}\n") {
    const fs::path set = dir_ / name;
    const fs::path data(STEREOWALK_TEST_DATA);
    crop_scene(data / "middlebury/cones", set / "cones", ".png", 150, 100, 200, 150);
    crop_scene(data / "middlebury/tsukuba", set / "tsukuba", ".ppm", 100, 60, 200, 150);
    if (!yaml.empty()) std::ofstream(set / "dataset.yaml") << yaml;
    return set;
  }
};

TEST_F(EvaluateDatasetTest, ScoresEveryScene) {
  const fs::path set = make_dataset("set");
  const fs::path out = dir_ / "out";
  const CmdResult r = run("evaluate --dataset " + set.string() + " --json --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);  // nothing but the JSON on stdout
  ASSERT_EQ(j["scenes"].size(), 2u);
  EXPECT_EQ(j["scenes"][0]["name"], "cones");
  EXPECT_EQ(j["scenes"][1]["name"], "tsukuba");
  long scored = 0, bm_estimated = 0;
  for (const auto& s : j["scenes"]) {
    for (const char* m : {"engine", "opencv_stereobm", "opencv_stereosgbm"}) {
      const double density = s[m]["density"].get<double>();
      EXPECT_GT(density, 0.0) << s["name"] << " " << m;
      EXPECT_LE(density, 1.0) << s["name"] << " " << m;
      EXPECT_EQ(s[m]["scored"], s["engine"]["scored"]) << "every method on the same pixels";
    }
    scored += s["engine"]["scored"].get<long>();
    bm_estimated += s["opencv_stereobm"]["estimated"].get<long>();
    const auto& sp = s["engine"]["sparsification"];
    ASSERT_EQ(sp["curve"].size(), 20u);
    for (std::size_t i = 0; i < 20; ++i)
      EXPECT_LE(sp["oracle"][i].get<double>(), sp["curve"][i].get<double>() + 1e-12);
    EXPECT_LE(sp["oracle_area"].get<double>(), sp["area"].get<double>());
    // At q = 1 every pixel with a disparity counts: at least the VALID ones.
    EXPECT_GE(sp["pixels"].get<long>(), s["engine"]["estimated"].get<long>());
    EXPECT_EQ(s["engine"]["at_stereobm_density"]["stereobm_pixels"],
              s["opencv_stereobm"]["estimated"]);
  }
  EXPECT_EQ(j["total"]["engine"]["scored"].get<long>(), scored);
  EXPECT_EQ(j["total"]["engine"]["at_stereobm_density"]["stereobm_pixels"].get<long>(),
            bm_estimated);
  for (const char* f : {"sparsification.png", "evaluate.json", "cones/engine.pfm",
                        "cones/engine.png", "cones/opencv_stereobm.pfm",
                        "cones/opencv_stereosgbm.pfm", "tsukuba/engine.pfm"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "evaluate.json");
  EXPECT_EQ(nlohmann::json::parse(in), j);
  EXPECT_FALSE(cv::imread((out / "sparsification.png").string()).empty());
  EXPECT_EQ(stereowalk::io::read_luma(out / "cones" / "engine.png").width(), 200);

  // The single-pair mode on one scene of it gives the same numbers (same range and window).
  const fs::path c = set / "cones";
  const CmdResult one = run("evaluate " + (c / "left.png").string() + " " +
                            (c / "right.png").string() + " --truth " + (c / "gt.pgm").string() +
                            " --truth-scale 4 --mask " + (c / "nonocc.png").string() + " --json");
  ASSERT_EQ(one.status, 0) << one.out;
  const auto p = nlohmann::json::parse(one.out);
  EXPECT_EQ(p["model"]["bad1"], j["scenes"][0]["engine"]["bad1"]);
  EXPECT_EQ(p["model"]["density"], j["scenes"][0]["engine"]["density"]);
  EXPECT_EQ(p["opencv_stereobm"]["bad1"], j["scenes"][0]["opencv_stereobm"]["bad1"]);
  EXPECT_EQ(p["opencv_stereosgbm"]["rms_subpixel"],
            j["scenes"][0]["opencv_stereosgbm"]["rms_subpixel"]);

  // A PFM ground truth is taken as is: tsukuba's gt / 16 as gt.pfm gives the same numbers.
  const fs::path t = set / "tsukuba";
  const cv::Mat gt = cv::imread((t / "gt.pgm").string(), cv::IMREAD_GRAYSCALE);
  stereowalk::Plane<float> pfm(gt.cols, gt.rows, std::numeric_limits<float>::infinity());
  for (int y = 0; y < gt.rows; ++y)
    for (int x = 0; x < gt.cols; ++x)
      if (gt.at<std::uint8_t>(y, x) != 0)
        pfm.at(x, y) = static_cast<float>(gt.at<std::uint8_t>(y, x) / 16.0);
  stereowalk::io::write_pfm(t / "gt.pfm", pfm);
  fs::remove(t / "gt.pgm");
  const CmdResult again = run("evaluate --dataset " + set.string() + " --json");
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_EQ(nlohmann::json::parse(again.out)["scenes"][1]["engine"], j["scenes"][1]["engine"]);

  // The table.
  const CmdResult table = run("evaluate --dataset " + set.string());
  ASSERT_EQ(table.status, 0) << table.out;
  for (const char* s : {"cones", "tsukuba", "TOTAL", "StereoBM", "StereoSGBM"})
    EXPECT_NE(table.out.find(s), std::string::npos) << s << "\n" << table.out;
  std::cout << table.out;
}

TEST_F(EvaluateDatasetTest, RejectsBadDatasets) {
  const fs::path no_yaml = make_dataset("no_yaml", "");
  expect_rejected("evaluate --dataset " + no_yaml.string(), "no_yaml/dataset.yaml: no such file");
  expect_rejected("evaluate --dataset " + make_dataset("neg", "scale: -3\n").string(),
                  "neg/dataset.yaml: 'scale' must be a positive number, not -3");
  expect_rejected("evaluate --dataset " + make_dataset("word", "scale: three\n").string(),
                  "word/dataset.yaml: 'scale' must be a positive number, not 'three'");
  expect_rejected("evaluate --dataset " +
                      make_dataset("over", "scale: 4\nscenes: {tsukuba: {scale: 0}}\n").string(),
                  "over/dataset.yaml: 'scenes.tsukuba.scale' must be a positive number");
  expect_rejected("evaluate --dataset " +
                      make_dataset("ghost", "scale: 4\nscenes: {venus: {scale: 8}}\n").string(),
                  "ghost/dataset.yaml: 'scenes.venus': no scene folder");
  expect_rejected("evaluate --dataset " + make_dataset("typo", "scael: 4\n").string(),
                  "typo/dataset.yaml: 'scael' is not a key");
  expect_rejected("evaluate --dataset " + make_dataset("syntax", "scale: [4\n").string(),
                  "syntax/dataset.yaml: not valid YAML: line 1");
  expect_rejected("evaluate --dataset " + make_dataset("noscale", "scenes: {tsukuba: {scale: 16}}\n").string(),
                  "noscale/dataset.yaml: no 'scale' for scene 'cones'");

  const fs::path no_mask = make_dataset("no_mask");
  fs::remove(no_mask / "cones" / "nonocc.png");
  expect_rejected("evaluate --dataset " + no_mask.string(), "no_mask/cones/nonocc.png: no such file");

  const fs::path sizes = make_dataset("sizes");
  crop_scene(fs::path(STEREOWALK_TEST_DATA) / "middlebury/tsukuba", sizes / "tsukuba", ".ppm", 100,
             60, 200, 150, 180);
  expect_rejected("evaluate --dataset " + sizes.string(),
                  "sizes/tsukuba/right.ppm: 180x150 pixels, but left.ppm is 200x150");

  expect_rejected("evaluate --dataset " + (dir_ / "nowhere").string(), "nowhere: no such directory");
  const fs::path c = make_dataset("both") / "cones";
  expect_rejected("evaluate --dataset " + (dir_ / "both").string() + " " + (c / "left.png").string() +
                      " " + (c / "right.png").string(),
                  "no LEFT with it");
  expect_rejected("evaluate " + (c / "left.png").string(), "needs LEFT RIGHT --truth");
}

}  // namespace
