// geometry::StereoCamera: camera.yaml as the renderer writes it, refused files, and points from
// disparity against the renderer's ground truth (its depth map and its world points).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/io/io_error.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace {

namespace fs = std::filesystem;
namespace geometry = stereowalk::geometry;
namespace scene = stereowalk::scene;

class StereoCameraFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stereowalk_geometry_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(StereoCameraFile, TheRenderersFileReadsBack) {
  const scene::CameraRig rig = scene::make_head_rig(0.52, 0.4);
  scene::write_camera_yaml(dir_ / "camera.yaml", rig, 0.52, 0.4);
  const geometry::StereoCamera c = geometry::read_camera_yaml(dir_ / "camera.yaml");
  EXPECT_EQ(c.image_width, rig.width);
  EXPECT_EQ(c.image_height, rig.height);
  EXPECT_DOUBLE_EQ(c.fx, rig.fx);
  EXPECT_DOUBLE_EQ(c.fy, rig.fy);
  EXPECT_DOUBLE_EQ(c.cx, rig.cx);
  EXPECT_DOUBLE_EQ(c.cy, rig.cy);
  EXPECT_DOUBLE_EQ(c.baseline, rig.baseline);
  ASSERT_TRUE(c.camera_height && c.camera_pitch);
  EXPECT_DOUBLE_EQ(*c.camera_height, 0.52);
  EXPECT_DOUBLE_EQ(*c.camera_pitch, 0.4);
}

TEST_F(StereoCameraFile, PriorsAreOptional) {
  geometry::StereoCamera c;
  c.fx = 410.5;
  c.cx = 170.25;
  geometry::write_camera_yaml(dir_ / "c.yaml", c);
  const geometry::StereoCamera back = geometry::read_camera_yaml(dir_ / "c.yaml");
  EXPECT_DOUBLE_EQ(back.fx, 410.5);
  EXPECT_DOUBLE_EQ(back.cx, 170.25);
  EXPECT_FALSE(back.camera_height);
  EXPECT_FALSE(back.camera_pitch);
}

TEST_F(StereoCameraFile, BadFilesAreRefusedNamingTheProblem) {
  const std::string good = "%YAML:1.0\n---\nimage_width: 352\nimage_height: 288\nfx: 200.\n"
                           "fy: 200.\ncx: 175.5\ncy: 143.5\nbaseline: 0.05\n";
  EXPECT_NO_THROW(geometry::read_camera_yaml(write("good.yaml", good)));
  auto expect_refused = [&](const std::string& name, const std::string& text,
                            const std::string& message) {
    try {
      geometry::read_camera_yaml(write(name, text));
      ADD_FAILURE() << name << " was accepted";
    } catch (const stereowalk::io::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  auto without = [&](const std::string& key) {
    std::string t = good;
    t.erase(t.find(key + ":"), t.find('\n', t.find(key + ":")) - t.find(key + ":") + 1);
    return t;
  };
  expect_refused("nofx.yaml", without("fx"), "missing key 'fx'");
  expect_refused("nobase.yaml", without("baseline"), "missing key 'baseline'");
  expect_refused("text.yaml", good + "camera_height: high\n", "'camera_height' is not a number");
  expect_refused("zero.yaml", good.substr(0, good.find("baseline")) + "baseline: 0.\n",
                 "baseline must be positive");
  expect_refused("width.yaml", "%YAML:1.0\n---\nimage_width: 35.5\n", "not a whole number");
  expect_refused("pp.yaml", good.substr(0, good.find("cx:")) + "cx: 400.\ncy: 143.5\nbaseline: 0.05\n",
                 "principal point");
  expect_refused("pitch.yaml", good + "camera_pitch: 2.\n", "camera_pitch must be within");
  expect_refused("garbage.yaml", "\x01\x02 not yaml [", "");
  try {
    geometry::read_camera_yaml(dir_ / "missing.yaml");
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const stereowalk::io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos);
  }
}

// Ground truth in, ground truth out: the renderer's true disparity, quantized to the engine's
// 1/16 px, back-projected, lands on the renderer's depth (within the quantization) and on the
// world points the renderer computes.
TEST(DisparityToPoints, MatchesTheRenderersGroundTruth) {
  const scene::CameraRig rig = scene::make_head_rig();
  const scene::RenderedPair pair = scene::render(scene::make_scene("default"), rig, {}, 1, 2);
  const geometry::StereoCamera camera = scene::stereo_camera(rig, 0.45, 0.5);
  stereowalk::hls::DisparityFrame f{stereowalk::Plane<std::uint16_t>(rig.width, rig.height),
                                    stereowalk::Plane<std::uint8_t>(rig.width, rig.height),
                                    stereowalk::Plane<std::uint8_t>(rig.width, rig.height)};
  long expected = 0;
  for (int v = 0; v < rig.height; ++v)
    for (int u = 0; u < rig.width; ++u) {
      const float d = pair.gt_disparity.at(u, v);
      if (!std::isfinite(d) || d < 1.0f || d > 63.0f) continue;
      f.disparity16.at(u, v) = static_cast<std::uint16_t>(std::lround(d * 16.0));
      f.reliability.at(u, v) = static_cast<std::uint8_t>((u + v) % 200 + 1);
      f.flags.at(u, v) = stereowalk::hls::kFlagValid;
      ++expected;
    }
  ASSERT_GT(expected, rig.width * rig.height / 2);
  const auto points = geometry::disparity_to_points(f, camera);
  ASSERT_EQ(static_cast<long>(points.size()), expected);
  double worst = 0;  // the largest world-position error, in units of its rounding bound
  for (const auto& p : points) {
    const double z = pair.gt_depth.at(p.u, p.v);
    const double d = pair.gt_disparity.at(p.u, p.v);
    // 1/32 px of rounding in disparity is dz = z * (1/32) / d.
    EXPECT_NEAR(p.position.z(), z, z / (32.0 * d) + 1e-4) << p.u << "," << p.v;
    const Eigen::Vector3d world = scene::world_point(rig, p.u, p.v, z);
    const Eigen::Vector3d mine = rig.world_from_left * p.position.cast<double>();
    // The same rounding moves the point along its ray by |ray| / (32 d).
    const double bound = p.position.cast<double>().norm() / (32.0 * d) + 1e-4;
    worst = std::max(worst, (world - mine).norm() / bound);
    EXPECT_EQ(p.reliability, f.reliability.at(p.u, p.v));
  }
  EXPECT_LE(worst, 1.0);  // disparity quantization only
  // Reliability threshold and invalid pixels.
  const auto reliable = geometry::disparity_to_points(f, camera, 150);
  EXPECT_LT(reliable.size(), points.size());
  for (const auto& p : reliable) EXPECT_GE(p.reliability, 150);
  f.flags = stereowalk::Plane<std::uint8_t>(rig.width, rig.height);
  EXPECT_TRUE(geometry::disparity_to_points(f, camera).empty());
  geometry::StereoCamera other = camera;
  other.image_width = 320;
  EXPECT_THROW(geometry::disparity_to_points(f, other), std::invalid_argument);
}

}  // namespace
